"""A lab setup as one validated file: the robot, its limits and rates, the cameras, the SpaceMouse.

Files are YAML (`.yaml`/`.yml`) or TOML (`.toml`). Every field is checked on load; the first bad
one raises `ConfigError` naming the file and the field path, e.g.
`lab.yaml: robot.workspace.high: must exceed low on every axis`. Unknown fields are errors too
(a misspelt limit must never silently fall back to a default). Units: metres, seconds, radians,
newtons, newton-metres, hertz.
"""

from __future__ import annotations

import ipaddress
import os
import re
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from colada.errors import ConfigError
from colada.hardware.kinematics import FR3_Q_MAX, FR3_Q_MIN, forward_kinematics
from colada.teleop.base import TwistMapping
from colada.teleop.spacemouse import SpaceMouseButtons

Vec3 = tuple[float, float, float]
Positive = Annotated[float, Field(gt=0)]
_ROLE = re.compile(r"^[a-z][a-z0-9_]*$")
_HOST = re.compile(r"^[A-Za-z0-9]([A-Za-z0-9.-]*[A-Za-z0-9])?$")
REALSENSE_FPS = (6, 15, 30, 60, 90)
HOME_JOINTS = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)  # Franka's ready pose, rounded


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class WorkspaceBox(_Model):
    """The box (robot base frame, m) the fingertip centre must stay in."""

    low: Vec3
    high: Vec3

    @model_validator(mode="after")
    def _ordered(self) -> WorkspaceBox:
        if not all(h - lo >= 0.02 for lo, h in zip(self.low, self.high)):
            raise ValueError(
                f"high {list(self.high)} must exceed low {list(self.low)} by >= 0.02 m on every axis"
            )
        if any(abs(v) > 1.2 for v in (*self.low, *self.high)):
            raise ValueError("corners must lie within 1.2 m of the base (the FR3 reaches 0.855 m)")
        return self

    def contains(self, p: np.ndarray, tol: float = 0.0) -> bool:
        p = np.asarray(p, dtype=np.float64)
        return bool(
            np.all(p >= np.asarray(self.low) - tol) and np.all(p <= np.asarray(self.high) + tol)
        )

    def clip(self, p: np.ndarray) -> np.ndarray:
        return np.clip(np.asarray(p, dtype=np.float64), self.low, self.high)


class CollisionThresholds(_Model):
    """Franka's own contact/collision reflex thresholds (`set_collision_behavior`).

    One number applies to every joint (torque, N m) or Cartesian axis (force, N / N m); a list
    gives one per joint (7) or axis (6). Above them the robot's firmware stops the motion.
    """

    torque_nm: float | list[float] = 20.0
    force_n: float | list[float] = 30.0

    @field_validator("torque_nm", "force_n")
    @classmethod
    def _positive(cls, v: float | list[float], info) -> float | list[float]:
        n = 7 if info.field_name == "torque_nm" else 6
        vals = v if isinstance(v, list) else [v]
        if isinstance(v, list) and len(v) != n:
            raise ValueError(f"needs one number or {n}, got {len(v)}")
        if not all(0.5 <= x <= 100.0 for x in vals):
            raise ValueError(f"thresholds must lie in [0.5, 100], got {vals}")
        return v

    def torques(self) -> list[float]:
        return list(self.torque_nm) if isinstance(self.torque_nm, list) else [self.torque_nm] * 7

    def forces(self) -> list[float]:
        return list(self.force_n) if isinstance(self.force_n, list) else [self.force_n] * 6


class GripperConfig(_Model):
    """The Franka Hand: effort above `close_effort` closes (grasp), below `open_effort` opens."""

    max_width_m: float = Field(0.08, gt=0.0, le=0.1)
    speed_m_s: float = Field(0.05, gt=0.0, le=0.2)
    force_n: float = Field(20.0, gt=0.0, le=70.0)
    close_effort: float = Field(0.3, gt=0.0, le=1.0)
    open_effort: float = Field(-0.3, ge=-1.0, lt=0.0)


class RobotConfig(_Model):
    """The arm: address, control mode, rate and hard limits the adapter enforces itself."""

    ip: str
    # The seed's real robot and the FR3 kitchen take 7 joint targets + the gripper.
    control: Literal["ee_delta", "joint_position"] = "joint_position"
    policy_hz: float = Field(10.0, ge=1.0, le=100.0)
    action_scale_m: float = Field(0.01, gt=0.0, le=0.05)
    rotation_scale_rad: float = Field(0.05, gt=0.0, le=0.2)  # hand rotation per unit (6-D teleop)
    workspace: WorkspaceBox
    max_speed_m_s: float = Field(0.15, gt=0.0, le=1.0)
    max_joint_step_rad: float = Field(0.05, gt=0.0, le=0.3)
    leash_m: float = Field(0.03, gt=0.0, le=0.2)
    relative_dynamics_factor: float = Field(0.1, gt=0.0, le=1.0)
    home_joints: tuple[float, float, float, float, float, float, float] = HOME_JOINTS
    collision: CollisionThresholds = CollisionThresholds()
    danger_torque_nm: float = Field(12.0, gt=0.0, le=100.0)
    gripper: GripperConfig = GripperConfig()
    state_joints: bool = False
    # franky's real-time check: a lab PC wants PREEMPT_RT (True); a simulator or bench test not.
    realtime: bool = True
    # Whether the robot reports an external torque estimate (`tau_ext_hat_filtered`) that
    # danger() can read. A real FR3 does; franky-sim puts the commanded joint torques there
    # (gravity included, 20+ N m at rest), so its configuration turns the check off.
    external_torque_estimate: bool = True

    @field_validator("ip")
    @classmethod
    def _address(cls, v: str) -> str:
        try:
            ipaddress.ip_address(v)
        except ValueError:
            if not _HOST.match(v) or len(v) > 253:
                raise ValueError(f"'{v}' is neither an IP address nor a host name") from None
        return v

    @field_validator("home_joints")
    @classmethod
    def _home_in_limits(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        q = np.asarray(v)
        bad = np.where((q < FR3_Q_MIN) | (q > FR3_Q_MAX))[0]
        if bad.size:
            j = int(bad[0])
            raise ValueError(
                f"joint {j + 1} = {q[j]:.4f} rad is outside the FR3's [{FR3_Q_MIN[j]}, {FR3_Q_MAX[j]}]"
            )
        return v

    @model_validator(mode="after")
    def _consistent(self) -> RobotConfig:
        if self.max_speed_m_s / self.policy_hz < 1e-4:
            raise ValueError("max_speed_m_s / policy_hz allows less than 0.1 mm per step")
        if self.leash_m < self.action_scale_m:
            raise ValueError(
                f"leash_m ({self.leash_m}) must be >= action_scale_m ({self.action_scale_m})"
            )
        home = forward_kinematics(np.asarray(self.home_joints))[:3, 3]
        if not self.workspace.contains(home, tol=1e-6):
            raise ValueError(
                f"home_joints put the fingertips at {np.round(home, 3).tolist()}, outside the workspace box"
            )
        return self

    @property
    def max_step_m(self) -> float:
        """The longest end-effector displacement one policy step may command."""
        return self.max_speed_m_s / self.policy_hz


class CameraDevice(_Model):
    """One RealSense: its role (the observation key is `<role>_rgb`), serial and mounting."""

    role: str
    serial: str
    rotate: Literal[0, 90, 180, 270] = 0
    flip: bool = False

    @field_validator("role")
    @classmethod
    def _role(cls, v: str) -> str:
        if not _ROLE.match(v):
            raise ValueError(
                f"'{v}' must be lower-case letters, digits and '_' (it names '{v}_rgb')"
            )
        return v

    @field_validator("serial", mode="before")
    @classmethod
    def _serial(cls, v: object) -> str:
        s = str(v)
        if not re.fullmatch(r"[0-9A-Za-z]{6,20}", s):
            raise ValueError(
                f"'{s}' is not a RealSense serial number (6-20 letters/digits; quote it in YAML)"
            )
        return s


class CamerasConfig(_Model):
    """The camera rig: stream format, the policy's picture size, synchronization tolerances."""

    width: int = Field(640, ge=320, le=1920)
    height: int = Field(480, ge=180, le=1080)
    fps: int = 30
    image_size: int = Field(128, ge=16, le=1024)
    crop: Literal["center", "none"] = "center"
    max_skew_ms: float = Field(40.0, gt=0.0, le=1000.0)
    max_age_ms: float = Field(150.0, gt=0.0, le=5000.0)
    devices: list[CameraDevice] = []

    @field_validator("fps")
    @classmethod
    def _fps(cls, v: int) -> int:
        if v not in REALSENSE_FPS:
            raise ValueError(
                f"{v} is not a RealSense color frame rate ({', '.join(map(str, REALSENSE_FPS))})"
            )
        return v

    @model_validator(mode="after")
    def _unique(self) -> CamerasConfig:
        for what in ("role", "serial"):
            seen: set[str] = set()
            for d in self.devices:
                key = getattr(d, what)
                if key in seen:
                    raise ValueError(f"two cameras share the {what} '{key}'")
                seen.add(key)
        return self

    @property
    def roles(self) -> tuple[str, ...]:
        return tuple(d.role for d in self.devices)


class SpaceMouseConfig(_Model):
    """The SpaceMouse and the twist mapping it shares with keyboard teleoperation."""

    device: str | None = None  # a pyspacemouse device name; None opens the first one found
    axes: tuple[str, str, str] = ("+y", "-x", "+z")
    # The cap's rotations, remapped like its translations (tilt away = about the robot's +x...);
    # null keeps the hand's orientation (3-D teleop).
    rot_axes: tuple[str, str, str] | None = ("+pitch", "-roll", "+yaw")
    deadband: float = 0.1
    scale: float = 1.0
    deadman_button: int = 0
    gripper_button: int = 1

    @model_validator(mode="after")
    def _mapping_valid(self) -> SpaceMouseConfig:
        self.mapping()
        self.buttons()
        return self

    def mapping(self) -> TwistMapping:
        return TwistMapping(
            axes=self.axes, deadband=self.deadband, scale=self.scale, rot_axes=self.rot_axes
        )

    def buttons(self) -> SpaceMouseButtons:
        return SpaceMouseButtons(deadman=self.deadman_button, gripper=self.gripper_button)


class LabConfig(_Model):
    """One lab setup (see `configs/fr3_three_d435.yaml`)."""

    name: str = Field(min_length=1)
    robot: RobotConfig
    cameras: CamerasConfig = CamerasConfig()
    spacemouse: SpaceMouseConfig = SpaceMouseConfig()

    @model_validator(mode="after")
    def _rates(self) -> LabConfig:
        if self.cameras.devices and self.cameras.fps < self.robot.policy_hz:
            raise ValueError(
                f"cameras.fps ({self.cameras.fps}) must be >= robot.policy_hz ({self.robot.policy_hz})"
            )
        return self


def _where(loc: tuple[object, ...]) -> str:
    """A pydantic error location as a field path: ('cameras', 'devices', 1, 'serial') ->
    'cameras.devices[1].serial'."""
    out = ""
    for p in loc:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def _message(err: dict) -> str:
    msg = str(err.get("msg", "invalid"))
    return msg.removeprefix("Value error, ")


def parse_lab_config(data: object, source: str = "<config>") -> LabConfig:
    """Validate a parsed mapping; `ConfigError` names `source` and the first bad field."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"{source}: expected a mapping at the top level, got {type(data).__name__}"
        )
    try:
        return LabConfig.model_validate(data)
    except ValidationError as e:
        errors = e.errors()
        first = errors[0]
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise ConfigError(
            f"{source}: {_where(tuple(first['loc']))}: {_message(first)}{more}"
        ) from None


def load_lab_config(path: str | os.PathLike[str]) -> LabConfig:
    """Read and validate a lab configuration file (YAML or TOML)."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{p}: no such lab configuration file")
    text = p.read_text(encoding="utf-8")
    suffix = p.suffix.lower()
    if suffix in (".yaml", ".yml"):
        import yaml

        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            line = f" at line {mark.line + 1}" if mark is not None else ""
            raise ConfigError(f"{p}: not valid YAML{line}") from None
    elif suffix == ".toml":
        try:
            import tomllib
        except ModuleNotFoundError:  # Python 3.10
            raise ConfigError(f"{p}: TOML configs need Python >= 3.11; use YAML") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{p}: not valid TOML ({e})") from None
    else:
        raise ConfigError(f"{p}: expected a .yaml, .yml or .toml file")
    return parse_lab_config(data, str(p))


def example_config_path() -> Path:
    """The shipped configuration of the seed's setup: an FR3 with three D435 cameras."""
    return Path(__file__).parent / "configs" / "fr3_three_d435.yaml"


def sim_config_path() -> Path:
    """The shipped configuration of franky-sim's simulated FR3 on 127.0.0.1 (no cameras)."""
    return Path(__file__).parent / "configs" / "fr3_franky_sim.yaml"
