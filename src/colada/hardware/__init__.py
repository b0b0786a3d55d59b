"""Real hardware behind the simulation's interfaces: a Franka FR3, RealSense cameras, a SpaceMouse.

Nothing here imports a vendor SDK at import time: franky-control, pyrealsense2 and pyspacemouse
are loaded when a device is opened, and a missing package or device is a `HardwareError`.
See docs/hardware.md for the setup and for what has not been run on real hardware.
"""

from colada.hardware.arm import Arm, ArmReading
from colada.hardware.config import (
    CameraDevice,
    CamerasConfig,
    LabConfig,
    RobotConfig,
    SpaceMouseConfig,
    WorkspaceBox,
    example_config_path,
    load_lab_config,
    parse_lab_config,
)
from colada.hardware.dry_run import DryRunArm
from colada.hardware.frames import center_square, to_policy_image, to_rgb, upright
from colada.hardware.franka import FrankaScene, RealRobotEnv, limit_ee_step, limit_joint_step
from colada.hardware.franky_arm import FrankyArm
from colada.hardware.kinematics import FR3_Q_MAX, FR3_Q_MIN, FR3_READY, forward_kinematics
from colada.hardware.rate import ManualClock, MonotonicClock, RateController
from colada.hardware.realsense import (
    CameraRig,
    Frame,
    RealSenseCamera,
    ReplayCamera,
    SyncReport,
    SyntheticCamera,
    list_realsense_serials,
    replay_rig,
    write_replay_frames,
)
from colada.hardware.spacemouse import PySpaceMouseSource, drain, open_spacemouse_teleop

__all__ = [
    "FR3_Q_MAX",
    "FR3_Q_MIN",
    "FR3_READY",
    "Arm",
    "ArmReading",
    "CameraDevice",
    "CameraRig",
    "CamerasConfig",
    "DryRunArm",
    "Frame",
    "FrankaScene",
    "FrankyArm",
    "LabConfig",
    "ManualClock",
    "MonotonicClock",
    "PySpaceMouseSource",
    "RateController",
    "RealRobotEnv",
    "RealSenseCamera",
    "ReplayCamera",
    "RobotConfig",
    "SpaceMouseConfig",
    "SyncReport",
    "SyntheticCamera",
    "WorkspaceBox",
    "center_square",
    "drain",
    "example_config_path",
    "forward_kinematics",
    "limit_ee_step",
    "limit_joint_step",
    "list_realsense_serials",
    "load_lab_config",
    "open_spacemouse_teleop",
    "parse_lab_config",
    "replay_rig",
    "to_policy_image",
    "to_rgb",
    "upright",
    "write_replay_frames",
]
