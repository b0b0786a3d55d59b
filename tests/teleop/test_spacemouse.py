"""The SpaceMouse mapping on a recorded session (tests/teleop/data/spacemouse_session.yaml)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from colada.errors import ConfigError
from colada.teleop import (
    ReplaySpaceMouse,
    SpaceMouseButtons,
    SpaceMouseEvent,
    SpaceMouseTeleop,
    TeleopError,
    replay_actions,
)

SESSION = Path(__file__).parent / "data" / "spacemouse_session.yaml"


def _session():
    rows = yaml.safe_load(SESSION.read_text())
    events = [{k: v for k, v in r.items() if k not in ("expect", "done")} for r in rows]
    return rows, events


def test_recorded_session_gives_the_expected_actions():
    rows, events = _session()
    teleop = SpaceMouseTeleop(ReplaySpaceMouse(events))
    teleop.start()
    for i, row in enumerate(rows):
        got = teleop.action({})
        if row["expect"] is None:
            assert got is None, f"tick {i}: expected hold, got {got}"
        else:
            assert got is not None, f"tick {i}: expected an action"
            np.testing.assert_allclose(got, row["expect"], atol=1e-6, err_msg=f"tick {i}")
        assert teleop.done == bool(row.get("done", False)), f"tick {i}"


def test_replay_actions_stops_at_done():
    _, events = _session()
    out = replay_actions(events)
    assert len(out) == len(events)
    assert sum(a is not None for a in out) == 7


def test_swapped_buttons_change_the_meaning():
    _, events = _session()
    out = replay_actions(events, buttons=SpaceMouseButtons(deadman=1, gripper=0))
    # With the right button as deadman, tick 1's left press (now "gripper") while the deadman
    # is released means "done": the session ends there without a single action.
    assert out == [None, None]


def test_start_resets_the_gripper_and_done():
    _, events = _session()
    teleop = SpaceMouseTeleop(ReplaySpaceMouse(events))
    teleop.start()
    for _ in events:
        teleop.action({})
    assert teleop.done
    teleop.start()
    assert not teleop.done and not teleop.gripper_closed


def test_exhausted_replay_reports_the_device_at_rest():
    src = ReplaySpaceMouse([{"t": 0.0, "x": 1.0, "buttons": [1, 0]}])
    assert src.read().x == 1.0
    rest = src.read()
    assert rest.x == 0.0 and rest.buttons == () and src.exhausted


def test_bad_events_and_buttons():
    with pytest.raises(TeleopError, match="needs 't'"):
        SpaceMouseEvent.from_dict({"x": 1.0})
    with pytest.raises(TeleopError, match="only"):
        SpaceMouseEvent.from_dict({"t": 0.0, "throttle": 1.0})
    with pytest.raises(ConfigError, match="different"):
        SpaceMouseButtons(deadman=1, gripper=1)
