"""`DryRunArm`: an FR3 without the robot, for rehearsals and tests."""

from __future__ import annotations

import numpy as np

from colada.hardware.arm import ArmReading
from colada.hardware.config import HOME_JOINTS
from colada.hardware.kinematics import (
    FR3_DQ_MAX,
    FR3_Q_MAX,
    FR3_Q_MIN,
    forward_kinematics,
    position_jacobian,
    quat_xyzw,
)
from colada.hardware.rate import Clock, MonotonicClock


class DryRunArm:
    """An FR3 without the robot: joint angles that follow commands within the joint speed limits.

    End-effector targets are reached by damped least-squares inverse kinematics on the FR3's
    forward kinematics (position only; orientation is left as it is), so joint angles, pose and
    limits stay consistent. A plane at `table_z` stands in for the table: reaching below it
    reports contact, a collision and an external torque proportional to the depth. Time comes
    from `clock`; motion happens on `read()`.
    """

    def __init__(
        self,
        clock: Clock | None = None,
        *,
        table_z: float = 0.0,
        dynamics_factor: float = 1.0,
        start_q: np.ndarray | None = None,
    ) -> None:
        self.clock = clock or MonotonicClock()
        self.table_z = table_z
        self.dynamics_factor = dynamics_factor
        self.q = np.array(start_q if start_q is not None else HOME_JOINTS)
        self._q_goal = self.q.copy()
        self._ee_goal: np.ndarray | None = None
        self._t = self.clock.now()
        self.width = 0.08
        self.closed = False
        self.torques: list[float] = [20.0] * 7
        self.connected = False
        self.commands: list[tuple[str, np.ndarray]] = []

    def connect(self) -> None:
        self.connected = True

    def configure(self, dynamics_factor: float, torques: list[float], forces: list[float]) -> None:
        self.dynamics_factor = dynamics_factor
        self.torques = list(torques)

    def _advance(self) -> None:
        now = self.clock.now()
        dt, self._t = max(0.0, now - self._t), now
        if self._ee_goal is not None:
            q = self.q.copy()
            for _ in range(20):
                err = self._ee_goal - forward_kinematics(q)[:3, 3]
                if np.linalg.norm(err) < 1e-5:
                    break
                J = position_jacobian(q)
                q = q + J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(3), err)
                q = np.clip(q, FR3_Q_MIN, FR3_Q_MAX)
            self._q_goal = q
        step = FR3_DQ_MAX * self.dynamics_factor * dt
        self.q = self.q + np.clip(self._q_goal - self.q, -step, step)
        self.width = 0.0 if self.closed else 0.08

    def read(self) -> ArmReading:
        self._advance()
        T = forward_kinematics(self.q)
        pos = T[:3, 3]
        depth = max(0.0, self.table_z - pos[2])
        touching = float(depth > 0)
        tau = np.zeros(7)
        tau[1] = 400.0 * depth  # pushing into the table loads the shoulder most
        return ArmReading(
            ee_pos=pos.copy(),
            ee_quat=quat_xyzw(T[:3, :3]),
            q=self.q.copy(),
            dq=np.zeros(7),
            tau_ext=tau,
            joint_contact=np.full(7, touching),
            joint_collision=np.full(7, float(np.any(np.abs(tau) > np.asarray(self.torques)))),
            cartesian_collision=np.zeros(6),
            gripper_width=self.width,
        )

    def move_ee(self, position: np.ndarray, quat_xyzw: np.ndarray) -> None:
        self._ee_goal = np.asarray(position, dtype=np.float64).copy()
        self.commands.append(("ee", self._ee_goal.copy()))

    def move_joints(self, q: np.ndarray, wait: bool = False) -> None:
        self._ee_goal = None
        self._q_goal = np.clip(np.asarray(q, dtype=np.float64), FR3_Q_MIN, FR3_Q_MAX)
        self.commands.append(("joints", self._q_goal.copy()))
        if wait:
            self.q = self._q_goal.copy()
            self._t = self.clock.now()

    def set_gripper(self, close: bool) -> None:
        self.closed = bool(close)
        self.commands.append(("gripper", np.array([float(close)])))

    def recover(self) -> None:
        """Nothing to recover from: the dry-run arm has no error state."""

    def stop(self) -> None:
        self._ee_goal = None
        self._q_goal = self.q.copy()

    def close(self) -> None:
        self.stop()
        self.connected = False
