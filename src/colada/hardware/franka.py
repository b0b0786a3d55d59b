"""The Franka FR3 behind the same observe/step interface as the simulated kitchen.

Binding: **franky-control** (`pip install franky-control`, imported as `franky`). Why it and not
panda-python: franky ships manylinux wheels on PyPI (no build against libfranka on the lab
machine), supports the FR3 as well as the Panda, and its motions are asynchronous and
replannable in real time (Ruckig), so a new end-effector target every policy step preempts the
previous one smoothly at the robot's own 1 kHz; it also exposes the FR3's collision reflex
thresholds (`set_collision_behavior`), a global dynamics factor, and the full `RobotState`
(external torque estimates, contact and collision flags) that `danger()` reads. panda-python's
PyPI wheels target one libfranka version (others come from its GitHub releases) and its Cartesian
control is a lower-level impedance loop we would have to tune ourselves.

Layers: `Arm` is the small device protocol (read a state, command a pose, joints or gripper);
`FrankyArm` implements it with franky and nothing else touches the SDK; `DryRunArm` implements
it with the FR3's kinematics and no robot (rehearsals, tests). `FrankaScene` holds all logic:
the action mapping, its own hard limits (step length, leash, workspace box, joint limits), the
policy-rate clock and `danger()`. `RealRobotEnv` wraps a scene as a Gymnasium `SkillEnv`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import gymnasium as gym
import numpy as np

from colada.envs.base import EnvOptions, SkillEnv, TaskSpec
from colada.errors import EnvError, HardwareError
from colada.hardware.config import HOME_JOINTS, LabConfig, RobotConfig
from colada.hardware.kinematics import (
    FR3_DQ_MAX,
    FR3_Q_MAX,
    FR3_Q_MIN,
    forward_kinematics,
)
from colada.hardware.rate import Clock, MonotonicClock, RateController
from colada.hardware.realsense import CameraRig, SyncReport

JOINT_MARGIN = 0.02  # rad kept clear of the FR3's joint limits
WORKSPACE_SLACK = 0.01  # m outside the box before danger() reports it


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


# Grippers of lost connections. Destroying a franky `Gripper` whose command is in flight hangs
# (about 60 s when the connection died: libfranka waits out the reply; for good when it did not),
# so such a one is parked here instead, never destroyed mid-command.
_PARKED_GRIPPERS: list[Any] = []


def _franky():
    try:
        import franky
    except ModuleNotFoundError:
        raise HardwareError(
            "the Franka adapter needs franky-control (pip install 'colada[hardware]' or franky-control)"
        ) from None
    except ImportError as e:  # the wheel's libfranka does not load
        raise HardwareError(f"franky-control is installed but does not load ({e})") from None
    return franky


class FrankyArm:
    """An FR3 (or Panda) through franky. Every SDK call of the project is in this class.

    Every SDK failure (franky's `NetworkException`, `ControlException`, ... and the bare
    `RuntimeError`s it raises after a lost connection) becomes one `HardwareError` naming the
    robot and the call; after one, `connect()` again (the scene's `reconnect()`) starts afresh.
    `realtime=False` lets franky run without a real-time kernel (a simulator, a bench test);
    a real arm wants True.
    """

    def __init__(
        self,
        ip: str,
        gripper_speed: float = 0.05,
        gripper_force: float = 20.0,
        max_width: float = 0.08,
        *,
        realtime: bool = True,
    ) -> None:
        self.ip = ip
        self.gripper_speed, self.gripper_force, self.max_width = (
            gripper_speed,
            gripper_force,
            max_width,
        )
        self.realtime = realtime
        self._robot: Any = None
        self._gripper: Any = None
        self._lost = False  # a call failed: the connection may be gone
        self._grip_future: Any = None  # the gripper command in flight, if any

    def _call(self, what: str, fn: Any, *args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except HardwareError:
            raise
        except Exception as e:  # franky's exceptions derive from Exception, some are RuntimeError
            self._lost = True
            raise HardwareError(
                f"Franka at {self.ip}: {what} failed: {e.__class__.__name__}: {e}"
            ) from None

    def connect(self) -> None:
        franky = _franky()
        mode = franky.RealtimeConfig.Enforce if self.realtime else franky.RealtimeConfig.Ignore
        # franky raises its own NetworkException, IncompatibleVersionException, RealtimeException
        try:
            self._robot = franky.Robot(self.ip, realtime_config=mode)
            self._gripper = franky.Gripper(self.ip)
        except Exception as e:
            self._robot = self._gripper = None
            raise HardwareError(
                f"cannot reach the Franka at {self.ip}: {e.__class__.__name__}: {e}"
            ) from None

    @property
    def connected(self) -> bool:
        return self._robot is not None

    def _need(self) -> Any:
        if self._robot is None:
            raise HardwareError(f"Franka at {self.ip}: not connected (call connect() first)")
        return self._robot

    def configure(self, dynamics_factor: float, torques: list[float], forces: list[float]) -> None:
        robot = self._need()

        def apply() -> None:
            robot.relative_dynamics_factor = dynamics_factor
            robot.set_collision_behavior(torques, forces)

        self._call("configure", apply)

    def read(self) -> ArmReading:
        robot = self._need()
        s = self._call("reading the state", lambda: robot.state)
        has_errors = self._call("reading the error state", lambda: robot.has_errors)
        width = self._call("reading the gripper", lambda: self._gripper.width)
        pose = s.O_T_EE
        return ArmReading(
            ee_pos=np.asarray(pose.translation, dtype=np.float64).ravel(),
            ee_quat=np.asarray(pose.quaternion, dtype=np.float64).ravel(),
            q=np.asarray(s.q, dtype=np.float64).ravel(),
            dq=np.asarray(s.dq, dtype=np.float64).ravel(),
            tau_ext=np.asarray(s.tau_ext_hat_filtered, dtype=np.float64).ravel(),
            joint_contact=np.asarray(s.joint_contact, dtype=np.float64).ravel(),
            joint_collision=np.asarray(s.joint_collision, dtype=np.float64).ravel(),
            cartesian_collision=np.asarray(s.cartesian_collision, dtype=np.float64).ravel(),
            gripper_width=float(width),
            errors=str(s.current_errors) if has_errors else None,
            q_d=np.asarray(s.q_d, dtype=np.float64).ravel(),
        )

    def ee_motion(self, position: np.ndarray, quat_xyzw: np.ndarray) -> Any:
        """The franky motion to an absolute fingertip pose (built without a robot)."""
        franky = _franky()
        target = franky.Affine(
            translation=np.asarray(position, dtype=np.float64),
            quaternion=np.asarray(quat_xyzw, dtype=np.float64),
        )
        return franky.CartesianMotion(target, franky.ReferenceType.Absolute)

    def joint_motion(self, q: np.ndarray) -> Any:
        """The franky motion to absolute joint angles (built without a robot)."""
        return _franky().JointMotion(np.asarray(q, dtype=np.float64))

    def move_ee(self, position: np.ndarray, quat_xyzw: np.ndarray) -> None:
        # Asynchronous: the next step's target preempts this one, replanned by franky (Ruckig).
        robot = self._need()
        motion = self.ee_motion(position, quat_xyzw)
        self._call("a Cartesian motion", robot.move, motion, asynchronous=True)

    def move_joints(self, q: np.ndarray, wait: bool = False, timeout_s: float = 30.0) -> None:
        robot = self._need()
        self._call("a joint motion", robot.move, self.joint_motion(q), asynchronous=True)
        if wait and not self._call("waiting for a motion", robot.join_motion, timeout_s):
            raise HardwareError(f"Franka at {self.ip}: a joint motion did not end in {timeout_s:g} s")

    def wait(self, timeout_s: float = 30.0) -> None:
        """Wait until the running motion has reached its target."""
        if not self._call("waiting for a motion", self._need().join_motion, timeout_s):
            raise HardwareError(f"Franka at {self.ip}: a motion did not end in {timeout_s:g} s")

    def set_gripper(self, close: bool) -> None:
        if close:
            self.grasp(wait=False)
        else:
            self.move_gripper(self.max_width, wait=False)

    def _gripper_idle(self, timeout_s: float = 10.0) -> Any:
        """The gripper, once its previous command has ended. franky runs one gripper command at
        a time: a second one issued, or the Gripper destroyed, while one is in flight hangs."""
        if self._gripper is None:
            raise HardwareError(f"Franka at {self.ip}: not connected (call connect() first)")
        future, self._grip_future = self._grip_future, None
        if future is not None and not self._call("a gripper command", future.wait, timeout_s):
            raise HardwareError(f"Franka at {self.ip}: a gripper command did not end in {timeout_s:g} s")
        return self._gripper

    def move_gripper(self, width: float, *, wait: bool = True, timeout_s: float = 10.0) -> bool:
        """Open or close the fingers to `width` (m); with `wait`, whether the move succeeded."""
        gripper = self._gripper_idle(timeout_s)
        future = self._call("a gripper move", gripper.move_async, float(width), self.gripper_speed)
        if not wait:
            self._grip_future = future
            return True
        return self._finish(future, "a gripper move", timeout_s)

    def grasp(self, width: float = 0.0, *, wait: bool = True, timeout_s: float = 10.0) -> bool:
        """Grasp with the configured force; with `width` 0 (the default) "anything": tolerances
        span the whole stroke. With `wait`, whether the hand holds something within them."""
        gripper = self._gripper_idle(timeout_s)
        future = self._call(
            "a grasp",
            gripper.grasp_async,
            float(width),
            self.gripper_speed,
            self.gripper_force,
            epsilon_inner=float(width),
            epsilon_outer=self.max_width,
        )
        if not wait:
            self._grip_future = future
            return True
        return self._finish(future, "a grasp", timeout_s)

    def _finish(self, future: Any, what: str, timeout_s: float) -> bool:
        if not self._call(what, future.wait, timeout_s):
            raise HardwareError(f"Franka at {self.ip}: {what} did not end in {timeout_s:g} s")
        return bool(self._call(what, future.get))

    def recover(self) -> None:
        robot = self._need()
        if self._call("reading the error state", lambda: robot.has_errors):
            self._call("error recovery", robot.recover_from_errors)

    def stop(self) -> None:
        """Stop the running motion now (the arm brakes on its motion generator's limits)."""
        if self._robot is None:
            return
        robot = self._robot
        self._call("stopping", robot.stop)
        # The stopped motion ends in franky's "Move command preempted" ControlException, raised
        # by the next join/move; collect it here, where it is expected.
        try:
            robot.join_motion(1.0)
        except Exception as e:
            if "preempted" not in str(e).lower():
                raise HardwareError(
                    f"Franka at {self.ip}: stopping failed: {e.__class__.__name__}: {e}"
                ) from None

    def close(self) -> None:
        """Stop and drop the connection; a lost connection is not an error here."""
        try:
            self.stop()
        except HardwareError:
            pass
        if not self._lost and self._gripper is not None:
            try:
                self._gripper_idle()
            except HardwareError:
                pass
        if (self._lost or self._grip_future is not None) and self._gripper is not None:
            _PARKED_GRIPPERS.append(self._gripper)
        self._robot = self._gripper = self._grip_future = None  # franky closes its sockets
        self._lost = False


def position_jacobian(q: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """d(fingertip position)/dq, 3x7, by central differences of the forward kinematics."""
    J = np.zeros((3, 7))
    for j in range(7):
        dq = np.zeros(7)
        dq[j] = eps
        J[:, j] = (forward_kinematics(q + dq)[:3, 3] - forward_kinematics(q - dq)[:3, 3]) / (
            2 * eps
        )
    return J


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
            ee_quat=_quat_xyzw(T[:3, :3]),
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


def _quat_xyzw(R: np.ndarray) -> np.ndarray:
    """A rotation matrix as a unit quaternion (x, y, z, w)."""
    w = np.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2
    x = np.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2
    y = np.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2
    z = np.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2
    x = np.copysign(x, R[2, 1] - R[1, 2])
    y = np.copysign(y, R[0, 2] - R[2, 0])
    z = np.copysign(z, R[1, 0] - R[0, 1])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)


def _rotvec_matrix(v: np.ndarray) -> np.ndarray:
    """The rotation matrix of a rotation vector (Rodrigues)."""
    theta = float(np.linalg.norm(v))
    if theta < 1e-12:
        return np.eye(3)
    k = np.asarray(v, dtype=np.float64) / theta
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def _matrix_rotvec(R: np.ndarray) -> np.ndarray:
    """The rotation vector of a rotation matrix (angles below pi)."""
    c = np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)
    theta = float(np.arccos(c))
    if theta < 1e-9:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * theta / (2 * np.sin(theta))


def pose_ik(
    q0: np.ndarray, position: np.ndarray, rotation: np.ndarray, iters: int = 30
) -> np.ndarray:
    """Joint angles near `q0` putting the fingertips at `position` with orientation `rotation`
    (damped least squares on the FR3's forward kinematics, joint limits respected)."""
    q = np.asarray(q0, dtype=np.float64).copy()
    lo, hi = FR3_Q_MIN + JOINT_MARGIN, FR3_Q_MAX - JOINT_MARGIN
    for _ in range(iters):
        T = forward_kinematics(q)
        err = np.concatenate([position - T[:3, 3], _matrix_rotvec(rotation @ T[:3, :3].T)])
        if np.linalg.norm(err) < 1e-6:
            break
        J = np.zeros((6, 7))
        for j in range(7):
            dq = np.zeros(7)
            dq[j] = 1e-6
            Tp, Tm = forward_kinematics(q + dq), forward_kinematics(q - dq)
            J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / 2e-6
            J[3:, j] = _matrix_rotvec(Tp[:3, :3] @ Tm[:3, :3].T) / 2e-6
        q = np.clip(q + J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(6), err), lo, hi)
    return q


def limit_ee_step(
    target: np.ndarray, measured: np.ndarray, previous: np.ndarray, config: RobotConfig
) -> tuple[np.ndarray, list[str]]:
    """Apply the arm's hard limits to an end-effector target; returns it and what was limited.

    In order: the step from the previous target is at most `max_step_m` long (direction kept);
    the target leads the measured hand by at most `leash_m` per axis (a blocked arm never winds
    up a far-away target); the target lies in the workspace box.
    """
    limited: list[str] = []
    step = target - previous
    n = float(np.linalg.norm(step))
    if n > config.max_step_m:
        step *= config.max_step_m / n
        limited.append("speed")
    out = previous + step
    lead = out - measured
    if np.any(np.abs(lead) > config.leash_m):
        out = measured + np.clip(lead, -config.leash_m, config.leash_m)
        limited.append("leash")
    box = config.workspace
    if not box.contains(out):
        out = box.clip(out)
        limited.append("workspace")
    return out, limited


def limit_joint_step(
    q_target: np.ndarray, q_now: np.ndarray, config: RobotConfig
) -> tuple[np.ndarray, list[str]]:
    """Apply the joint-mode limits: per-step change, FR3 joint limits, then the workspace box.

    If the fingertips would leave the box, the step is shortened (halving, down to no motion)
    until they stay inside.
    """
    limited: list[str] = []
    step = q_target - q_now
    if np.any(np.abs(step) > config.max_joint_step_rad):
        step = np.clip(step, -config.max_joint_step_rad, config.max_joint_step_rad)
        limited.append("speed")
    q = np.clip(q_now + step, FR3_Q_MIN + JOINT_MARGIN, FR3_Q_MAX - JOINT_MARGIN)
    if not np.allclose(q, q_now + step):
        limited.append("joint_limits")
    box = config.workspace
    for frac in (1.0, 0.5, 0.25, 0.125):
        cand = q_now + frac * (q - q_now)
        if box.contains(forward_kinematics(cand)[:3, 3]):
            if frac < 1.0:
                limited.append("workspace")
            return cand, limited
    limited.append("workspace")
    return q_now.copy(), limited  # no step keeps the hand in the box: stay


class FrankaScene:
    """The FR3 as a scene: `observe()`, `step(action) -> (obs, info)`, `reset()`, `danger()`.

    Observations match the simulation's with object state off: `"state"` = [fingertip xyz (base
    frame, m), gripper opening in [0, 1]] (+ the 7 joint angles when `state_joints`), plus
    `"<role>_rgb"` per camera. Actions in `ee_delta` mode are the kitchen's 4 floats in [-1, 1]
    (displacement `action_scale_m` per unit, gripper effort); in `joint_position` mode 8 floats:
    7 absolute joint targets (rad) and the gripper effort. `step` first waits for the next tick
    of the policy-rate clock, so any loop that drives the scene runs at `policy_hz`.
    """

    def __init__(
        self,
        config: RobotConfig,
        arm: Arm,
        cameras: CameraRig | None = None,
        *,
        clock: Clock | None = None,
    ) -> None:
        self.config = config
        self.arm = arm
        self.rig = cameras
        self.rate = RateController(config.policy_hz, clock)
        self.cameras = cameras.roles if cameras is not None else ()
        self.control = config.control
        self.action_dim = 4 if config.control == "ee_delta" else 8
        self.state_dim = 4 + (7 if config.state_joints else 0)
        self._reading: ArmReading | None = None
        self._target: np.ndarray | None = None
        self._q_cmd: np.ndarray | None = None  # joint targets last sent (joint_position mode)
        self._quat: np.ndarray | None = None
        self._closed = False
        self.last_sync: SyncReport | None = None
        self.last_limited: list[str] = []
        self.connected = False

    @classmethod
    def from_config(cls, lab: LabConfig, *, dry_run: bool = False) -> FrankaScene:
        """The lab's arm and cameras (real ones; `dry_run` uses a `DryRunArm` and no cameras)."""
        r = lab.robot
        if dry_run:
            return cls(r, DryRunArm(start_q=np.asarray(r.home_joints)))
        arm = FrankyArm(
            r.ip, r.gripper.speed_m_s, r.gripper.force_n, r.gripper.max_width_m, realtime=r.realtime
        )
        rig = CameraRig.from_config(lab.cameras) if lab.cameras.devices else None
        return cls(r, arm, rig)

    # ---------------------------------------------------------------- life cycle
    def connect(self) -> None:
        """Connect, recover from errors, set Franka's own limits, start the cameras."""
        self.arm.connect()
        self.arm.recover()
        c = self.config
        self.arm.configure(c.relative_dynamics_factor, c.collision.torques(), c.collision.forces())
        if self.rig is not None and not self.rig.started:
            self.rig.start()
        self.connected = True

    def reset(self, home: bool = True) -> dict[str, np.ndarray]:
        """Recover from errors, drive to `home_joints` (when `home`), open the gripper."""
        if not self.connected:
            self.connect()
        self.arm.recover()
        if home:
            self.arm.move_joints(np.asarray(self.config.home_joints), wait=True)
        self.arm.set_gripper(False)
        self._closed = False
        self._reading = self.arm.read()
        self._target = self._reading.ee_pos.copy()
        self._q_cmd = self._reading.q.copy()
        self._quat = self._reading.ee_quat.copy()  # keep the hand's orientation, as in simulation
        self.rate.reset()
        return self.observe()

    def close(self) -> None:
        """Stop the arm, drop the connection, stop the cameras (safe to call twice)."""
        try:
            self.arm.close()
        finally:
            if self.rig is not None and self.rig.started:
                self.rig.stop()
            self.connected = False

    def reconnect(self, attempts: int = 5, wait_s: float = 1.0) -> dict[str, np.ndarray]:
        """After a lost connection: connect afresh (up to `attempts` tries, `wait_s` apart),
        recover, and hold where the arm is now (no homing: the person decides)."""
        self.arm.close()
        self.connected = False
        for attempt in range(attempts):
            try:
                self.connect()
                break
            except HardwareError:
                if attempt == attempts - 1:
                    raise
                self.rate.clock.sleep(wait_s)
        return self.reset(home=False)

    def stop_motion(self) -> None:
        """Stop the arm now and hold: what a safety stop calls (the running asynchronous motion
        would otherwise go on to the last target)."""
        self.arm.stop()
        r = self._read()
        self._target = r.ee_pos.copy()
        self._q_cmd = r.q.copy()

    # ----------------------------------------------------------------- reading
    def _read(self) -> ArmReading:
        self._reading = self.arm.read()
        return self._reading

    def tcp(self) -> np.ndarray:
        """The fingertip centre (base frame, m) at the last reading."""
        return (self._reading or self._read()).ee_pos.copy()

    def gripper_opening(self) -> float:
        r = self._reading or self._read()
        return float(np.clip(r.gripper_width / self.config.gripper.max_width_m, 0.0, 1.0))

    @property
    def workspace(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) corners of the box the fingertips must stay in, like the kitchen's."""
        return np.asarray(self.config.workspace.low), np.asarray(self.config.workspace.high)

    @property
    def max_step_m(self) -> float:
        return self.config.max_step_m

    @property
    def target(self) -> np.ndarray | None:
        """The end-effector target last commanded (None before `reset`)."""
        return None if self._target is None else self._target.copy()

    # --------------------------------------------------- teleoperation devices' deltas
    ee_rotation = True  # a device's rotation turns the hand (`ee_action` takes 7-D deltas)

    def ee_action(self, delta: np.ndarray) -> np.ndarray:
        """A device's end-effector delta as this scene's action: [dx, dy, dz, gripper] or, 6-D,
        [dx, dy, dz, rx, ry, rz, gripper] (rotation vector in units of `rotation_scale_rad`,
        base frame). In joint_position mode: joint targets from the last ones by inverse
        kinematics (position and orientation); in ee_delta mode the rotation is dropped."""
        d = np.asarray(delta, dtype=np.float64).ravel()
        if d.shape not in ((4,), (7,)) or not np.all(np.isfinite(d)):
            raise EnvError(f"an end-effector delta must be 4 or 7 finite floats, got shape {d.shape}")
        if self.control == "ee_delta":
            return d[[0, 1, 2, -1]]
        q0 = self._q_cmd if self._q_cmd is not None else (self._reading or self._read()).q
        T = forward_kinematics(q0)
        position = T[:3, 3] + np.clip(d[:3], -1.0, 1.0) * self.config.action_scale_m
        rotation = T[:3, :3]
        if d.shape == (7,):
            rotation = _rotvec_matrix(np.clip(d[3:6], -1.0, 1.0) * self.config.rotation_scale_rad) @ rotation
        return np.concatenate([pose_ik(q0, position, rotation), [float(np.clip(d[-1], -1.0, 1.0))]])

    # ------------------------------------------- joint-position actions, for the safety monitor
    def command_point(self) -> np.ndarray:
        """Where the fingertips are being sent: the last end-effector target, or the forward
        kinematics of the last joint targets."""
        if self._target is None:
            raise EnvError("FR3 scene: call reset() first")
        return self._target.copy()

    def command_target(self, action: np.ndarray) -> np.ndarray:
        """Where a joint-position `action` would send the fingertips, after the adapter's limits."""
        a = self._check_action(action)
        r = self._reading or self._read()
        q, _ = limit_joint_step(a[:7], r.q, self.config)
        return forward_kinematics(q)[:3, 3]

    def joint_jump(self, action: np.ndarray) -> float:
        """The largest change of a joint target (rad) `action` asks for, before the limits."""
        a = self._check_action(action)
        ref = self._q_cmd if self._q_cmd is not None else (self._reading or self._read()).q
        return float(np.abs(a[:7] - ref).max())

    def safety_parameters(self) -> dict[str, object]:
        """This arm's limits as keyword values for the agent's safety monitor (`SafetyLimits`):
        the workspace box, metres per action unit, and the longest step in action units."""
        lo, hi = self.workspace
        return {
            "workspace_lo": tuple(float(v) for v in lo),
            "workspace_hi": tuple(float(v) for v in hi),
            "action_scale": self.config.action_scale_m,
            "max_step": self.config.max_step_m / self.config.action_scale_m,
        }

    def state(self) -> np.ndarray:
        r = self._read()
        parts = [r.ee_pos, [self.gripper_opening()]]
        if self.config.state_joints:
            parts.append(r.q)
        return np.concatenate([np.asarray(p, dtype=np.float64).ravel() for p in parts]).astype(
            np.float32
        )

    def observe(self) -> dict[str, np.ndarray]:
        obs = {"state": self.state()}
        if self.rig is not None:
            images, self.last_sync = self.rig.grab()
            obs.update(images)
        return obs

    def danger(self) -> str | None:
        """A one-line reason when the arm is in a dangerous state (from its last reading)."""
        r = self._reading
        if r is None:
            return None
        if r.errors:
            return f"the FR3 reports errors: {r.errors}"
        for name, flags in (
            ("joint", r.joint_collision),
            ("Cartesian axis", r.cartesian_collision),
        ):
            hit = np.flatnonzero(np.asarray(flags) > 0)
            if hit.size:
                return f"the FR3 detected a collision ({name} {int(hit[0]) + 1})"
        j = int(np.argmax(np.abs(r.tau_ext)))
        if self.config.external_torque_estimate and abs(r.tau_ext[j]) > self.config.danger_torque_nm:
            return (
                f"external torque {abs(r.tau_ext[j]):.1f} N m on joint {j + 1} exceeds "
                f"danger_torque_nm {self.config.danger_torque_nm:g}"
            )
        if not self.config.workspace.contains(r.ee_pos, tol=WORKSPACE_SLACK):
            return f"the hand left the workspace box at {np.round(r.ee_pos, 3).tolist()}"
        return None

    # ---------------------------------------------------------------- stepping
    def _check_action(self, action: np.ndarray) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64).ravel()
        if a.shape != (self.action_dim,) or not np.all(np.isfinite(a)):
            raise EnvError(
                f"FR3 {self.control} action must be {self.action_dim} finite floats, got shape {a.shape}"
            )
        return a

    def hold(self) -> dict[str, np.ndarray]:
        """Stay where the hand is (deadman released), waiting for the next tick."""
        self.rate.sleep()
        r = self._read()
        self._target = r.ee_pos.copy()
        if self.control == "joint_position":
            self._q_cmd = r.q.copy()
            self.arm.move_joints(r.q)
        else:
            self.arm.move_ee(self._target, self._quat if self._quat is not None else r.ee_quat)
        return self.observe()

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, object]]:
        """Wait for the next tick, apply the limits, command the arm; returns (obs, info).

        info: "danger" (`danger()`), "limited" (which limits changed the command), "held" (None:
        the real scene tracks no objects), "success" False (a person judges success).
        """
        if not self.connected or self._target is None:
            raise EnvError("FR3 scene: call reset() before step()")
        a = self._check_action(action)
        self.rate.sleep()
        r = self._read()
        effort = float(np.clip(a[-1], -1.0, 1.0))
        if self.control == "ee_delta":
            delta = np.clip(a[:3], -1.0, 1.0) * self.config.action_scale_m
            target, limited = limit_ee_step(
                self._target + delta, r.ee_pos, self._target, self.config
            )
            self._target = target
            self.arm.move_ee(target, self._quat if self._quat is not None else r.ee_quat)
        else:
            q, limited = limit_joint_step(a[:7], r.q, self.config)
            self._q_cmd = q
            self._target = forward_kinematics(q)[:3, 3]
            self.arm.move_joints(q)
        g = self.config.gripper
        if effort > g.close_effort and not self._closed:
            self.arm.set_gripper(True)
            self._closed = True
        elif effort < g.open_effort and self._closed:
            self.arm.set_gripper(False)
            self._closed = False
        self.last_limited = limited
        obs = self.observe()
        return obs, {
            "danger": self.danger(),
            "limited": list(limited),
            "held": None,
            "success": False,
        }


class RealRobotEnv(SkillEnv):
    """A `FrankaScene` as a Gymnasium `SkillEnv` for one task: same spaces as the simulation.

    There is no scripted expert and no automatic success on the real robot: `expert_action`
    raises `EnvError`, and `mark_success()` (called when the person confirms) makes the next
    step report success and terminate. Episodes truncate at `task.max_steps`.
    """

    def __init__(
        self, task: TaskSpec, scene: FrankaScene, options: EnvOptions | None = None
    ) -> None:
        self.task = task
        self.scene = scene
        self.options = options or EnvOptions(cameras=scene.cameras)
        spaces: dict[str, gym.Space] = {
            "state": gym.spaces.Box(-np.inf, np.inf, (scene.state_dim,), np.float32)
        }
        size = scene.rig.config.image_size if scene.rig is not None else self.options.image_size
        for cam in scene.cameras:
            spaces[f"{cam}_rgb"] = gym.spaces.Box(0, 255, (size, size, 3), np.uint8)
        self.observation_space = gym.spaces.Dict(spaces)
        if scene.control == "ee_delta":
            self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        else:
            low = np.concatenate([FR3_Q_MIN, [-1.0]]).astype(np.float32)
            high = np.concatenate([FR3_Q_MAX, [1.0]]).astype(np.float32)
            self.action_space = gym.spaces.Box(low, high, (8,), np.float32)
        self.control = scene.control
        self.fps = scene.config.policy_hz
        self._steps = 0
        self._success = False
        self._last_obs: dict[str, np.ndarray] = {}

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict]:
        super().reset(seed=seed)
        home = True if options is None else bool(options.get("home", True))
        self._last_obs = self.scene.reset(home=home)
        self._steps = 0
        self._success = False
        return self._last_obs, {"success": False, "danger": self.scene.danger(), "held": None}

    def mark_success(self) -> None:
        """The person says the skill is done: the next step reports success."""
        self._success = True

    def observe(self) -> dict[str, np.ndarray]:
        self._last_obs = self.scene.observe()
        return self._last_obs

    def hold(self) -> dict[str, np.ndarray]:
        """Keep the arm's pose for one tick (teleoperation with the deadman released)."""
        self._last_obs = self.scene.hold()
        return self._last_obs

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool, dict]:
        obs, info = self.scene.step(action)
        self._last_obs = obs
        self._steps += 1
        info["success"] = self._success
        truncated = not self._success and self._steps >= self.task.max_steps
        return obs, float(self._success), self._success, truncated, info

    def expert_action(self) -> np.ndarray:
        raise EnvError(
            "the real robot has no scripted expert: demonstrate with the SpaceMouse or the keyboard"
        )

    def render_camera(self, camera: str, size: int | None = None) -> np.ndarray:
        key = f"{camera}_rgb"
        if key not in self._last_obs:
            raise HardwareError(
                f"no picture from camera '{camera}' (cameras: {', '.join(self.scene.cameras) or 'none'})"
            )
        img = self._last_obs[key]
        if size is not None and size != img.shape[0]:
            from colada.hardware.frames import resize

            img = resize(img, size, size)
        return img

    def close(self) -> None:
        self.scene.close()
