"""The one twist -> action mapping, shared by the keyboard and the SpaceMouse."""

from __future__ import annotations

import numpy as np
import pytest

from colada.errors import ConfigError
from colada.teleop import (
    KeyboardTeleop,
    RecordedKeys,
    ReplaySpaceMouse,
    SpaceMouseEvent,
    SpaceMouseTeleop,
    TeleopError,
    TwistMapping,
    apply_deadband,
    estimate_demo_time_s,
    twist_to_action,
)


def test_deadband_zeroes_small_values_and_is_continuous_at_its_edge():
    v = apply_deadband(np.array([0.05, -0.1, 0.1001, 0.55, -1.0, 2.0]), 0.1)
    assert v[0] == 0 and v[1] == 0
    assert 0 < v[2] < 1e-3  # starts from zero just past the edge, no jump
    assert v[3] == pytest.approx(0.5)
    assert v[4] == pytest.approx(-1.0) and v[5] == pytest.approx(1.0)  # clipped to full scale


def test_axis_remap_signs_scale_and_gripper():
    m = TwistMapping(axes=("+y", "-x", "+z"), deadband=0.0, scale=0.5)
    a = twist_to_action([0.4, 0.8, -0.2, 0.9, 0.9, 0.9], gripper_closed=True, mapping=m)
    assert a.dtype == np.float32
    np.testing.assert_allclose(a, [0.4, -0.2, -0.1, 1.0], atol=1e-6)
    b = twist_to_action([0, 0, 0, 0, 0, 0], gripper_closed=False, mapping=m)
    np.testing.assert_array_equal(b, [0, 0, 0, -1])


def test_scale_is_clipped_to_the_action_range():
    a = twist_to_action([1, -1, 1, 0, 0, 0], False, TwistMapping(deadband=0.0, scale=3.0))
    np.testing.assert_array_equal(a[:3], [1, -1, 1])


def test_rotation_axes_can_drive_translation():
    a = twist_to_action(
        [0, 0, 0, 0, 0, -0.5], False, TwistMapping(axes=("+x", "+y", "-yaw"), deadband=0.0)
    )
    assert a[2] == pytest.approx(0.5)


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(axes=("+x", "+x", "+z")), "twice"),
        (dict(axes=("+x", "+w", "+z")), r"axis '\+w'"),
        (dict(axes=("+x", "+y")), "3 device axes"),
        (dict(deadband=1.0), "deadband"),
        (dict(scale=0.0), "scale"),
    ],
)
def test_bad_mappings_are_config_errors(kwargs, needle):
    with pytest.raises(ConfigError, match=needle):
        TwistMapping(**kwargs)


@pytest.mark.parametrize("twist", [[0, 0, 0], [0, 0, np.nan, 0, 0, 0]])
def test_bad_twists_are_teleop_errors(twist):
    with pytest.raises(TeleopError, match="6 finite floats"):
        twist_to_action(twist, False, TwistMapping())


def test_keyboard_and_spacemouse_share_the_mapping():
    m = TwistMapping(axes=("+y", "-x", "+z"), deadband=0.1, scale=0.8)
    kb = KeyboardTeleop(RecordedKeys([["W", "a"], ["g", "r"]]), m, speed=0.5)
    kb.start()
    sm = SpaceMouseTeleop(
        ReplaySpaceMouse(
            [
                SpaceMouseEvent(t=0, x=-0.5, y=1.0, buttons=(1, 0)),
                SpaceMouseEvent(t=0.1, z=0.5, buttons=(1, 1)),
            ]
        ),
        m,
    )
    sm.start()
    for _ in range(2):
        np.testing.assert_array_equal(kb.action({}), sm.action({}))


def test_demo_time_estimate():
    assert estimate_demo_time_s(100, 10.0, 20.0) == pytest.approx(30.0)
    with pytest.raises(ConfigError):
        estimate_demo_time_s(10, 0.0, 1.0)
