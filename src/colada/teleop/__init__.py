"""Demonstration sources: the scripted expert, the keyboard and the SpaceMouse.

All three give the same 4-D action (end-effector displacement + gripper effort) through one
mapping, `twist_to_action`, and `record_teleop_demo` turns any of them into an `Episode`.
"""

from colada.teleop.base import (
    ACTION_DIM,
    POSE_ACTION_DIM,
    ScriptedTeleop,
    Teleoperator,
    TeleopError,
    TwistMapping,
    apply_deadband,
    estimate_demo_time_s,
    twist_to_action,
)
from colada.teleop.keyboard import KeyboardTeleop, RawTerminal, RecordedKeys, split_keys
from colada.teleop.record import record_teleop_demo
from colada.teleop.spacemouse import (
    ReplaySpaceMouse,
    SpaceMouseButtons,
    SpaceMouseEvent,
    SpaceMouseTeleop,
    replay_actions,
)

__all__ = [
    "ACTION_DIM",
    "POSE_ACTION_DIM",
    "KeyboardTeleop",
    "RawTerminal",
    "RecordedKeys",
    "ReplaySpaceMouse",
    "ScriptedTeleop",
    "SpaceMouseButtons",
    "SpaceMouseEvent",
    "SpaceMouseTeleop",
    "TeleopError",
    "Teleoperator",
    "TwistMapping",
    "apply_deadband",
    "estimate_demo_time_s",
    "record_teleop_demo",
    "replay_actions",
    "split_keys",
    "twist_to_action",
]
