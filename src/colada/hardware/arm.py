"""The small device protocol an arm implements for `FrankaScene`: read a state, command a pose,
joints or the gripper. `FrankyArm` (franky_arm.py) implements it with the robot's SDK,
`DryRunArm` (dry_run.py) with the FR3's kinematics and no robot."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np


@dataclass(frozen=True)
class ArmReading:
    """One robot state, in the base frame (m, rad, N m)."""

    ee_pos: np.ndarray
    ee_quat: np.ndarray  # x, y, z, w
    q: np.ndarray
    dq: np.ndarray
    tau_ext: np.ndarray  # estimated external joint torques
    joint_contact: np.ndarray = field(default_factory=lambda: np.zeros(7))
    joint_collision: np.ndarray = field(default_factory=lambda: np.zeros(7))
    cartesian_collision: np.ndarray = field(default_factory=lambda: np.zeros(6))
    gripper_width: float = 0.08
    errors: str | None = None
    q_d: np.ndarray | None = None  # the joint command the robot last received (None: unknown)


class Arm(Protocol):
    """What `FrankaScene` needs from a 7-joint arm with a parallel gripper."""

    def connect(self) -> None: ...

    def configure(
        self, dynamics_factor: float, torques: list[float], forces: list[float]
    ) -> None: ...

    def read(self) -> ArmReading: ...

    def move_ee(self, position: np.ndarray, quat_xyzw: np.ndarray) -> None:
        """Start moving the fingertip centre to a pose; preempts the running motion."""

    def move_joints(self, q: np.ndarray, wait: bool = False) -> None: ...

    def set_gripper(self, close: bool) -> None: ...

    def recover(self) -> None: ...

    def stop(self) -> None: ...

    def close(self) -> None: ...
