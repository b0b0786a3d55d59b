"""Keyboard teleoperation on recorded key sequences."""

from __future__ import annotations

import os

import numpy as np
import pytest

from colada.errors import ConfigError
from colada.teleop import (
    KeyboardTeleop,
    RawTerminal,
    RecordedKeys,
    TeleopError,
    TwistMapping,
    split_keys,
)


def test_split_keys_decodes_arrows():
    assert split_keys("w\x1b[Aa\x1b[D ") == ["w", "up", "a", "left", " "]


def test_recorded_keys_drive_the_hand():
    keys = RecordedKeys(
        [["w"], ["W"], ["up", "d"], [], ["f", "f", "f"], ["g"], [" "], ["w"], [" "], ["\r"]]
    )
    kb = KeyboardTeleop(keys, TwistMapping(deadband=0.0), speed=0.5)
    kb.start()
    got = [kb.action({}) for _ in range(10)]
    np.testing.assert_allclose(got[0], [0, 0.5, 0, -1])
    np.testing.assert_allclose(got[1], [0, 1.0, 0, -1])  # capital: full speed
    np.testing.assert_allclose(got[2], [0.5, 0.5, 0, -1])
    np.testing.assert_allclose(got[3], [0, 0, 0, -1])  # engaged, no key: stay, keep recording
    np.testing.assert_allclose(got[4], [0, 0, -1.0, -1])  # repeated presses add up, clipped
    np.testing.assert_allclose(got[5], [0, 0, 0, 1])  # g closes the gripper
    assert got[6] is None and got[7] is None  # clutch released: hold still
    np.testing.assert_allclose(got[8], [0, 0, 0, 1])  # re-engaged, gripper still closed
    assert got[9] is None and kb.done and not kb.aborted


def test_abort_key():
    kb = KeyboardTeleop(RecordedKeys([["w"], ["q"]]))
    kb.start()
    assert kb.action({}) is not None
    assert kb.action({}) is None and kb.done and kb.aborted


def test_gripper_key_is_ignored_while_the_clutch_is_released():
    kb = KeyboardTeleop(RecordedKeys([[" ", "g"], [" "]]))
    kb.start()
    assert kb.action({}) is None
    np.testing.assert_allclose(kb.action({}), [0, 0, 0, -1])


def test_action_before_start_and_bad_speed():
    with pytest.raises(TeleopError, match="start"):
        KeyboardTeleop().action({})
    with pytest.raises(ConfigError, match="speed"):
        KeyboardTeleop(RecordedKeys([]), speed=0.0)


def test_raw_terminal_refuses_a_pipe():
    r, w = os.pipe()
    try:
        with pytest.raises(TeleopError, match="not a tty"):
            RawTerminal(r)
    finally:
        os.close(r)
        os.close(w)


def test_raw_terminal_reads_keys_from_a_pseudo_terminal():
    import pty

    leader, follower = pty.openpty()
    try:
        term = RawTerminal(follower)
        os.write(leader, b"wa\x1b[B")
        import time

        keys: list[str] = []
        for _ in range(50):  # the pty delivers asynchronously; poll briefly
            keys += term.read_keys()
            if len(keys) >= 3:
                break
            time.sleep(0.01)
        term.close()
        assert keys == ["w", "a", "down"]
    finally:
        os.close(leader)
        os.close(follower)
