"""The safety monitor: every action is checked before it reaches the robot or the simulator.

Checks, in order: the action is finite and within size limits; the end-effector target it
commands stays inside the workspace box and above the surface under it (this is what stops a
policy driving into the table or the plate *before* it strikes); the commanded speed and jerk stay
within limits; and after the step, the scene's own danger detector (contact forces, objects
knocked off the table) has nothing to report.

Two kinds of action are understood. End-effector deltas [dx, dy, dz, gripper] (Meta-World,
the kitchen's "ee" mode) command `position() + xyz * action_scale`. Joint-position actions (the
kitchen's FR3 by default) are checked through the scene's kinematics: `target_of(action)` is
where they send the fingertips, `command()` where the fingertips are being sent now, and
`joint_jump(action)` the largest joint-target change they ask for. A violation raises `SafetyViolation`, is logged,
and the agent stops the skill and says why.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from colada.errors import ConfigError, EnvError, SafetyViolation

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SafetyLimits:
    """Limits on commanded end-effector motion (units of `action_scale` m per step) and, for
    joint-position actions, on joint-target jumps."""

    workspace_lo: tuple[float, float, float]
    workspace_hi: tuple[float, float, float]
    action_scale: float = 0.01  # metres of hand motion per unit of action
    max_action: float = 1.5  # per component; environments clip at 1, a policy far beyond is broken
    # Norm of the xyz command per step, in action units. Delta actions are clipped to [-1, 1]
    # per axis (norm <= 1.74), so the default only bites when a setup lowers it (e.g. a real arm
    # near people); joint-position control needs its own speed limit in the robot adapter.
    max_step: float = 1.75
    max_jerk: float = 3.5  # second difference of xyz commands; scripted experts peak at ~2.9
    max_joint_jump: float = 0.3  # rad a joint target may change in one step (the arm clips at 0.06)

    def __post_init__(self) -> None:
        lo, hi = np.asarray(self.workspace_lo), np.asarray(self.workspace_hi)
        if lo.shape != (3,) or hi.shape != (3,) or not (lo < hi).all():
            raise ConfigError(
                f"workspace box must have lo < hi in x, y, z; got {self.workspace_lo} .. {self.workspace_hi}"
            )
        for name in ("action_scale", "max_action", "max_step", "max_jerk", "max_joint_jump"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"safety limit {name} must be > 0, got {getattr(self, name)}")


@dataclass
class SafetyEvent:
    kind: str
    message: str
    step: int


@dataclass
class SafetyMonitor:
    """Checks actions against `limits`; `position()` gives the current end-effector position and
    `danger()` the scene's own detector (None when all is well)."""

    limits: SafetyLimits
    position: Callable[[], np.ndarray]
    danger: Callable[[], str | None] = lambda: None
    # Height of the fixed surface under a point (the table, a plate on it); commanded targets
    # must stay `clearance` above it. None: only the workspace box's floor.
    surface: Callable[[np.ndarray], float] | None = None
    clearance: float = 0.002
    # Joint-position actions (see the module's docstring); None: end-effector deltas.
    target_of: Callable[[np.ndarray], np.ndarray] | None = None
    command: Callable[[], np.ndarray] | None = None
    joint_jump: Callable[[np.ndarray], float] | None = None
    # Called at every violation, before it is raised: a real arm's `stop_motion` (an asynchronous
    # motion would otherwise go on to the last target while the agent reports the stop).
    on_stop: Callable[[], None] | None = None
    events: list[SafetyEvent] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.reset()

    @classmethod
    def watching(cls, scene: object, limits: SafetyLimits) -> SafetyMonitor:
        """A monitor on a scene's `tcp()`, `danger()` and (when it has one) `surface_height()`;
        a scene in joint-position control also gives `command_target`, `command_point` and
        `joint_jump`."""
        joints = getattr(scene, "control", None) in ("joint", "joint_position")
        return cls(
            limits,
            position=scene.tcp,
            danger=scene.danger,  # type: ignore[attr-defined]
            surface=getattr(scene, "surface_height", None),
            on_stop=getattr(scene, "stop_motion", None),
            target_of=scene.command_target if joints else None,  # type: ignore[attr-defined]
            command=scene.command_point if joints else None,  # type: ignore[attr-defined]
            joint_jump=scene.joint_jump if joints else None,
        )  # type: ignore[attr-defined]

    def reset(self) -> None:
        """Forget the previous commands (a new skill starts)."""
        self._prev: list[np.ndarray] = []
        self.steps = 0

    def _violation(self, kind: str, message: str) -> SafetyViolation:
        event = SafetyEvent(kind, message, self.steps)
        self.events.append(event)
        log.warning("safety stop at step %d (%s): %s", self.steps, kind, message)
        if self.on_stop is not None:
            self.on_stop()
        return SafetyViolation(kind, message)

    def check_action(self, action: np.ndarray) -> np.ndarray:
        """Validate an action before it is executed; returns it as float32."""
        lim = self.limits
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape[0] < 3:
            raise self._violation("shape", f"action has {a.shape[0]} values, expected at least xyz")
        if not np.isfinite(a).all():
            raise self._violation("non-finite", "the policy produced NaN or inf")
        if self.target_of is None:
            worst = float(np.abs(a).max())
            if worst > lim.max_action:
                raise self._violation(
                    "action-size", f"action component {worst:.2f} exceeds {lim.max_action}"
                )
            xyz = np.clip(a[:3], -1.0, 1.0)  # what the robot will actually execute
            target = np.asarray(self.position(), dtype=np.float64) + xyz * lim.action_scale
        else:
            if abs(a[-1]) > lim.max_action:
                raise self._violation(
                    "action-size", f"gripper command {a[-1]:.2f} exceeds {lim.max_action}"
                )
            try:
                jump = float(self.joint_jump(a)) if self.joint_jump else 0.0
                target = np.asarray(self.target_of(a), dtype=np.float64)
            except EnvError as e:  # the scene's own check of the action's shape
                raise self._violation("shape", str(e)) from None
            if jump > lim.max_joint_jump:
                raise self._violation(
                    "joint-jump",
                    f"a joint target jumps {jump:.2f} rad in one step (limit {lim.max_joint_jump})",
                )
            command = self.command() if self.command else self.position()
            xyz = (target - np.asarray(command, dtype=np.float64)) / lim.action_scale
        speed = float(np.linalg.norm(xyz))
        if speed > lim.max_step:
            raise self._violation(
                "speed",
                f"commanded {speed * lim.action_scale * 100:.1f} cm in one step exceeds {lim.max_step * lim.action_scale * 100:.1f} cm",
            )
        if len(self._prev) >= 2:
            jerk = float(np.linalg.norm(xyz - 2 * self._prev[-1] + self._prev[-2]))
            if jerk > lim.max_jerk:
                raise self._violation(
                    "jerk", f"command changed too abruptly ({jerk:.2f} > {lim.max_jerk})"
                )
        lo, hi = np.asarray(lim.workspace_lo), np.asarray(lim.workspace_hi)
        if self.surface is not None and target[2] < self.surface(target) + self.clearance:
            raise self._violation(
                "workspace",
                f"the hand would move below the safe height above the surface under it (target {np.round(target, 3).tolist()})",
            )
        if (target < lo).any() or (target > hi).any():
            axis = "xyz"[int(np.argmax(np.maximum(lo - target, target - hi)))]
            what = (
                "below the safe height above the table"
                if target[2] < lo[2]
                else f"outside the workspace in {axis}"
            )
            raise self._violation(
                "workspace", f"the hand would move {what} (target {np.round(target, 3).tolist()})"
            )
        self._prev = [*self._prev[-1:], xyz]
        self.steps += 1
        return a.astype(np.float32)

    def check_state(self) -> None:
        """After a step: the scene's danger detector must be quiet."""
        reason = self.danger()
        if reason:
            raise self._violation("danger", reason)
