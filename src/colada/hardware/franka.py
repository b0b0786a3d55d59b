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

Layers, a file each: `Arm` (arm.py) is the small device protocol (read a state, command a pose,
joints or gripper); `FrankyArm` (franky_arm.py) implements it with franky and nothing else
touches the SDK; `DryRunArm` (dry_run.py) implements it with the FR3's kinematics
(kinematics.py, with the pose IK) and no robot (rehearsals, tests). This file's `FrankaScene`
holds all logic:
the action mapping, its own hard limits (step length, leash, workspace box, joint limits), the
policy-rate clock and `danger()`. `RealRobotEnv` wraps a scene as a Gymnasium `SkillEnv`.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from colada.envs.base import EnvOptions, SkillEnv, TaskSpec
from colada.errors import EnvError, HardwareError
from colada.hardware.arm import Arm, ArmReading
from colada.hardware.config import LabConfig, RobotConfig
from colada.hardware.dry_run import DryRunArm
from colada.hardware.franky_arm import FrankyArm
from colada.hardware.kinematics import (
    FR3_Q_MAX,
    FR3_Q_MIN,
    JOINT_MARGIN,
    forward_kinematics,
    pose_ik,
    rotvec_matrix,
)
from colada.hardware.rate import Clock, RateController
from colada.hardware.realsense import CameraRig, SyncReport

WORKSPACE_SLACK = 0.01  # m outside the box before danger() reports it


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
            raise EnvError(
                f"an end-effector delta must be 4 or 7 finite floats, got shape {d.shape}"
            )
        if self.control == "ee_delta":
            return d[[0, 1, 2, -1]]
        q0 = self._q_cmd if self._q_cmd is not None else (self._reading or self._read()).q
        T = forward_kinematics(q0)
        position = T[:3, 3] + np.clip(d[:3], -1.0, 1.0) * self.config.action_scale_m
        rotation = T[:3, :3]
        if d.shape == (7,):
            rotation = (
                rotvec_matrix(np.clip(d[3:6], -1.0, 1.0) * self.config.rotation_scale_rad)
                @ rotation
            )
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
        if (
            self.config.external_torque_estimate
            and abs(r.tau_ext[j]) > self.config.danger_torque_nm
        ):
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
