"""The teleoperator contract and the one mapping from a 6-DoF twist to COLADA's 4-D action.

A teleoperator is polled once per control tick: `action(obs)` returns the action to execute, or
None when the operator's deadman is released (the robot holds still and nothing is recorded).
`done` turns True when the operator signals that the demonstration is finished.

Actions follow the kitchen's convention: 4 floats in [-1, 1], the first three an end-effector
displacement (0.01 m per unit in simulation, `action_scale_m` on the arm), the fourth gripper
effort (+1 closes, -1 opens). Rotations of the twist are read but not used: as in the simulated
kitchen, the hand keeps a fixed orientation (pointing down). A target whose own action is joint
positions (the kitchen's FR3) converts the delta with its `ee_action` when it is recorded.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from colada.errors import ColadaError, ConfigError

ACTION_DIM = 4
POSE_ACTION_DIM = 7  # with rotation: dx, dy, dz, rx, ry, rz (a rotation vector), gripper
TWIST_AXES = ("x", "y", "z", "roll", "pitch", "yaw")
GRIP_CLOSED, GRIP_OPEN = 1.0, -1.0


class TeleopError(ColadaError):
    """A teleoperation source failed or produced unusable input."""


@runtime_checkable
class Teleoperator(Protocol):
    """A source of demonstration actions, polled once per control tick."""

    done: bool

    def start(self) -> None:
        """Open the device and reset per-demonstration state (gripper open, not done)."""

    def action(self, obs: dict[str, np.ndarray]) -> np.ndarray | None:
        """The float32 [4] action for this tick, or None: deadman released, hold still."""

    def stop(self) -> None:
        """Release the device."""


def _parse_axis(spec: str, where: str) -> tuple[int, float]:
    s = spec.strip()
    sign = -1.0 if s.startswith("-") else 1.0
    name = s.lstrip("+-")
    if name not in TWIST_AXES:
        raise ConfigError(f"{where}: axis '{spec}' must be [+|-] one of {', '.join(TWIST_AXES)}")
    return TWIST_AXES.index(name), sign


@dataclass(frozen=True)
class TwistMapping:
    """How a device twist becomes an end-effector displacement.

    `axes[i]` names the device axis (with an optional sign) that drives action axis i (x, y, z
    of the robot or scene frame). `deadband` is applied per axis and the rest rescaled so that
    motion starts smoothly from zero at its edge; `scale` multiplies the result, which is then
    clipped to [-1, 1].
    """

    axes: tuple[str, str, str] = ("+x", "+y", "+z")
    deadband: float = 0.1
    scale: float = 1.0
    # Device axes driving the hand's rotation about the action frame's x, y, z; None: the hand
    # keeps its orientation and actions stay 4-D. With them, actions are 7-D (POSE_ACTION_DIM).
    rot_axes: tuple[str, str, str] | None = None

    def __post_init__(self) -> None:
        if len(self.axes) != 3:
            raise ConfigError(f"twist mapping: axes must name 3 device axes, got {list(self.axes)}")
        used = [_parse_axis(a, "twist mapping")[0] for a in self.axes]
        if len(set(used)) != 3:
            raise ConfigError(f"twist mapping: axes {list(self.axes)} use a device axis twice")
        if self.rot_axes is not None:
            if len(self.rot_axes) != 3:
                raise ConfigError(
                    f"twist mapping: rot_axes must name 3 device axes, got {list(self.rot_axes)}"
                )
            rot = [_parse_axis(a, "twist mapping")[0] for a in self.rot_axes]
            if len(set(rot)) != 3 or set(rot) & set(used):
                raise ConfigError(
                    f"twist mapping: rot_axes {list(self.rot_axes)} must use 3 device axes not in axes {list(self.axes)}"
                )
        if not 0.0 <= self.deadband < 1.0:
            raise ConfigError(f"twist mapping: deadband must be in [0, 1), got {self.deadband}")
        if not 0.0 < self.scale <= 10.0:
            raise ConfigError(f"twist mapping: scale must be in (0, 10], got {self.scale}")


def apply_deadband(values: np.ndarray, deadband: float) -> np.ndarray:
    """Zero inside +-deadband, linear from 0 at the edge to +-1 at full deflection."""
    v = np.clip(np.asarray(values, dtype=np.float64), -1.0, 1.0)
    if deadband <= 0:
        return v
    mag = np.maximum(np.abs(v) - deadband, 0.0) / (1.0 - deadband)
    return np.sign(v) * mag


def twist_to_action(
    twist: Sequence[float] | np.ndarray, gripper_closed: bool, mapping: TwistMapping
) -> np.ndarray:
    """The action for a 6-DoF device twist (x, y, z, roll, pitch, yaw in [-1, 1]): 4-D, or 7-D
    [dx, dy, dz, rx, ry, rz, gripper] when the mapping has `rot_axes`."""
    t = np.asarray(twist, dtype=np.float64).ravel()
    if t.shape != (6,) or not np.all(np.isfinite(t)):
        raise TeleopError(f"a twist must be 6 finite floats, got shape {t.shape}")
    t = apply_deadband(t, mapping.deadband)
    specs = (*mapping.axes, *(mapping.rot_axes or ()))
    out = np.empty(len(specs) + 1, dtype=np.float32)
    for i, spec in enumerate(specs):
        idx, sign = _parse_axis(spec, "twist mapping")
        out[i] = sign * t[idx] * mapping.scale
    out[:-1] = np.clip(out[:-1], -1.0, 1.0)
    out[-1] = GRIP_CLOSED if gripper_closed else GRIP_OPEN
    return out


def estimate_demo_time_s(steps: int, control_hz: float, setup_s: float) -> float:
    """Seconds a person spends on one teleoperated demonstration of `steps` ticks.

    Resetting the scene and getting ready (`setup_s`) plus driving at the control rate.
    """
    if control_hz <= 0:
        raise ConfigError(f"control_hz must be > 0, got {control_hz}")
    return float(setup_s + max(0, steps) / control_hz)


class ScriptedTeleop:
    """The scripted expert as a teleoperator (the simulated user's demonstrations).

    `source` is a `SkillEnv` (its `expert_action()`) or a `KitchenScene` (its
    `expert_action(skill)`); the expert's action is sent as it is. Every scripted demonstration
    has one noise semantics, the env's: make the env with `EnvOptions(action_noise=s)` and it
    executes each action perturbed (Meta-World all four components, the kitchen the commanded
    hand's horizontal position) while the recorder keeps the clean action the teleoperator sent
    (DART: the demonstrations show recoveries from perturbed states), exactly as
    `envs.record.record_demos` and the simulated users' takes do.
    It never releases a deadman; the recorder stops it at success or at its step limit.
    `time_cost_s` estimates what the last demonstration would have cost a person driving at
    `control_hz` with `setup_s` of preparation.
    """

    def __init__(
        self,
        source: object,
        *,
        skill: str | None = None,
        control_hz: float = 10.0,
        setup_s: float = 20.0,
    ) -> None:
        if not callable(getattr(source, "expert_action", None)):
            raise TeleopError(f"{type(source).__name__} has no expert_action() to teleoperate with")
        if control_hz <= 0 or setup_s < 0:
            raise ConfigError(
                f"scripted teleop: control_hz must be > 0 and setup_s >= 0, got {control_hz}, {setup_s}"
            )
        self.source = source
        self.skill = skill
        self.control_hz = float(control_hz)
        self.setup_s = float(setup_s)
        self.done = False
        self.steps = 0

    def start(self) -> None:
        self.done = False
        self.steps = 0

    def action(self, obs: dict[str, np.ndarray]) -> np.ndarray | None:
        expert = self.source.expert_action  # type: ignore[attr-defined]
        a = np.asarray(expert(self.skill) if self.skill else expert(), dtype=np.float64).ravel()
        self.steps += 1
        return a.astype(np.float32)

    def stop(self) -> None:
        self.done = True

    @property
    def time_cost_s(self) -> float:
        """Estimated seconds a person would have needed for the demonstration so far."""
        return estimate_demo_time_s(self.steps, self.control_hz, self.setup_s)
