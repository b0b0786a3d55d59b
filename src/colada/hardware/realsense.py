"""RealSense cameras: one pyrealsense2 pipeline per serial, sampled together at the policy rate.

`CameraRig.grab()` drains every camera's queue, keeps the newest frame of each, checks that none
is older than `max_age_ms` and that they lie within `max_skew_ms` of one another (waiting up to
one frame period for a lagging camera), and returns the policy's pictures with a `SyncReport`.
The SDK calls live in `RealSenseCamera` alone; the rig works on any `FrameSource`
(`SyntheticCamera` and `ReplayCamera`, recorded frames played back, need no device).

Timestamps: RealSense D400 cameras stamp frames in the "global time" domain, which librealsense
keeps aligned with the host clock, so skew between cameras and age against `time.time()` are
both meaningful. A camera that reports another domain is refused.
"""

from __future__ import annotations

import itertools
import os
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from colada.errors import HardwareError
from colada.hardware.config import CameraDevice, CamerasConfig
from colada.hardware.frames import ChannelOrder, to_policy_image
from colada.hardware.rate import Clock


@dataclass(frozen=True)
class Frame:
    """One color frame as the camera gave it."""

    image: np.ndarray  # uint8 [H, W, 3]
    timestamp_s: float
    number: int
    order: ChannelOrder = "rgb"


class FrameSource(Protocol):
    """A camera: `poll()` returns the next queued frame, or None when the queue is empty."""

    serial: str

    def start(self) -> None: ...

    def poll(self) -> Frame | None: ...

    def stop(self) -> None: ...


class WallClock:
    """Host wall-clock time, the domain RealSense global timestamps live in."""

    def now(self) -> float:
        return time.time()

    def sleep(self, seconds: float) -> None:
        if seconds > 0:
            time.sleep(seconds)


def _pyrealsense():
    try:
        import pyrealsense2 as rs
    except ModuleNotFoundError:
        raise HardwareError(
            "RealSense cameras need pyrealsense2 (pip install 'colada[hardware]' or pyrealsense2)"
        ) from None
    return rs


def list_realsense_serials() -> list[str]:
    """Serial numbers of the RealSense devices connected now."""
    rs = _pyrealsense()
    return [d.get_info(rs.camera_info.serial_number) for d in rs.context().query_devices()]


class RealSenseCamera:
    """A color stream of one RealSense, by serial number."""

    def __init__(self, serial: str, width: int = 640, height: int = 480, fps: int = 30) -> None:
        self.serial = serial
        self.width, self.height, self.fps = width, height, fps
        self._pipe = None

    def start(self) -> None:
        rs = _pyrealsense()
        found = list_realsense_serials()
        if self.serial not in found:
            raise HardwareError(
                f"RealSense {self.serial} is not connected (found: {', '.join(found) or 'none'})"
            )
        pipe = rs.pipeline()
        cfg = rs.config()
        cfg.enable_device(self.serial)
        cfg.enable_stream(rs.stream.color, self.width, self.height, rs.format.rgb8, self.fps)
        try:
            pipe.start(cfg)
        except RuntimeError as e:
            raise HardwareError(
                f"RealSense {self.serial}: cannot stream color {self.width}x{self.height} at {self.fps} fps ({e})"
            ) from None
        self._pipe = pipe

    def poll(self) -> Frame | None:
        if self._pipe is None:
            raise HardwareError(f"RealSense {self.serial}: poll() before start()")
        rs = _pyrealsense()
        frames = self._pipe.poll_for_frames()
        if not frames:
            return None
        color = frames.get_color_frame()
        if not color:
            return None
        if color.get_frame_timestamp_domain() != rs.timestamp_domain.global_time:
            raise HardwareError(
                f"RealSense {self.serial}: frames are not in the global time domain "
                "(enable global_time_enabled on the RGB sensor)"
            )
        # Copy: librealsense reuses the frame's buffer once the frame object is released.
        image = np.asanyarray(color.get_data()).copy()
        return Frame(image, color.get_timestamp() / 1000.0, int(color.get_frame_number()), "rgb")

    def stop(self) -> None:
        if self._pipe is not None:
            self._pipe.stop()
            self._pipe = None


class SyntheticCamera:
    """A camera without a device: frames at `fps` on `clock`, a test pattern per frame.

    The picture is a horizontal gradient whose red channel is the frame number mod 256, with a
    white block in the top-left corner (so orientation is checkable). `phase_s` delays its first
    frame (cameras are not triggered together); `clock_offset_s` makes its timestamps read that
    much behind the host clock (a camera whose clock drifted); after `stall_after` frames it
    stops delivering (a camera unplugged).
    """

    def __init__(
        self,
        serial: str,
        clock: Clock,
        *,
        width: int = 64,
        height: int = 48,
        fps: float = 30.0,
        phase_s: float = 0.0,
        clock_offset_s: float = 0.0,
        stall_after: int | None = None,
        order: ChannelOrder = "rgb",
    ) -> None:
        self.serial = serial
        self.clock = clock
        self.width, self.height, self.period = width, height, 1.0 / fps
        self.phase_s = phase_s
        self.clock_offset_s = clock_offset_s
        self.stall_after = stall_after
        self.order: ChannelOrder = order
        self._next = 0.0
        self._n = 0

    def start(self) -> None:
        self._next = self.clock.now() + self.phase_s
        self._n = 0

    def pattern(self, number: int) -> np.ndarray:
        img = np.zeros((self.height, self.width, 3), np.uint8)
        img[..., 1] = np.linspace(0, 255, self.width, dtype=np.uint8)[None, :]
        img[..., 0] = number % 256
        img[: self.height // 4, : self.width // 4] = 255
        return img[..., ::-1].copy() if self.order == "bgr" else img

    def poll(self) -> Frame | None:
        if self.stall_after is not None and self._n >= self.stall_after:
            return None
        if self.clock.now() < self._next:
            return None
        frame = Frame(self.pattern(self._n), self._next - self.clock_offset_s, self._n, self.order)
        self._n += 1
        self._next += self.period
        return frame

    def stop(self) -> None:
        self._next = float("inf")


@dataclass(frozen=True)
class SyncReport:
    """How well one observation's frames line up."""

    timestamps_s: dict[str, float]
    frame_numbers: dict[str, int]
    skew_ms: float
    oldest_age_ms: float
    repeated: tuple[str, ...]  # roles whose frame did not change since the last grab


class CameraRig:
    """The lab's cameras by role, sampled together (see the module docstring)."""

    def __init__(
        self,
        sources: Mapping[str, FrameSource],
        config: CamerasConfig,
        *,
        clock: Clock | None = None,
    ) -> None:
        devices = {d.role: d for d in config.devices}
        missing = [r for r in sources if r not in devices]
        if missing:
            raise HardwareError(
                f"camera role '{missing[0]}' is not in the configuration ({', '.join(devices)})"
            )
        self.sources = dict(sources)
        self.devices: dict[str, CameraDevice] = {r: devices[r] for r in sources}
        self.config = config
        self.clock = clock or WallClock()
        self._latest: dict[str, Frame] = {}
        self._last_numbers: dict[str, int] = {}
        self.started = False

    @classmethod
    def from_config(cls, config: CamerasConfig) -> CameraRig:
        """A rig of real RealSense cameras, one per configured device."""
        sources = {
            d.role: RealSenseCamera(d.serial, config.width, config.height, config.fps)
            for d in config.devices
        }
        return cls(sources, config)

    @property
    def roles(self) -> tuple[str, ...]:
        return tuple(self.sources)

    def start(self) -> None:
        started: list[FrameSource] = []
        try:
            for src in self.sources.values():
                src.start()
                started.append(src)
        except Exception:
            for src in started:
                src.stop()
            raise
        self.started = True

    def stop(self) -> None:
        for src in self.sources.values():
            src.stop()
        self.started = False

    def _drain(self, role: str) -> None:
        src = self.sources[role]
        for _ in range(1000):  # bounded: a source that never empties is a bug, not a hang
            frame = src.poll()
            if frame is None:
                return
            self._latest[role] = frame

    def grab(self) -> tuple[dict[str, np.ndarray], SyncReport]:
        """The newest frame of every camera as `{"<role>_rgb": uint8 [S, S, 3]}`, plus a report."""
        if not self.started:
            raise HardwareError("camera rig: grab() before start()")
        for role in self.sources:
            self._drain(role)
        max_skew = self.config.max_skew_ms / 1000.0
        wait_until = self.clock.now() + 1.0 / self.config.fps
        while self._skew() > max_skew and self.clock.now() < wait_until:
            # A lagging camera's next frame is due within one period: wait for it briefly.
            self.clock.sleep(0.002)
            for role in self.sources:
                self._drain(role)
        now = self.clock.now()
        for role in self.sources:
            if role not in self._latest:
                raise HardwareError(
                    f"camera '{role}' ({self.sources[role].serial}) has delivered no frame"
                )
        ages = {r: now - f.timestamp_s for r, f in self._latest.items()}
        stale = max(ages, key=ages.__getitem__)
        if ages[stale] * 1000.0 > self.config.max_age_ms:
            raise HardwareError(
                f"camera '{stale}' ({self.sources[stale].serial}): newest frame is {ages[stale] * 1000:.0f} ms old "
                f"(limit cameras.max_age_ms = {self.config.max_age_ms:g})"
            )
        skew = self._skew()
        if skew > max_skew:
            raise HardwareError(
                f"cameras out of sync: frames {skew * 1000:.0f} ms apart (limit cameras.max_skew_ms = "
                f"{self.config.max_skew_ms:g})"
            )
        repeated = tuple(
            r for r, f in self._latest.items() if self._last_numbers.get(r) == f.number
        )
        self._last_numbers = {r: f.number for r, f in self._latest.items()}
        images = {}
        for role, frame in self._latest.items():
            dev = self.devices[role]
            images[f"{role}_rgb"] = to_policy_image(
                frame.image,
                self.config.image_size,
                order=frame.order,
                rotate=dev.rotate,
                flip=dev.flip,
                crop=self.config.crop,
            )
        report = SyncReport(
            timestamps_s={r: f.timestamp_s for r, f in self._latest.items()},
            frame_numbers={r: f.number for r, f in self._latest.items()},
            skew_ms=skew * 1000.0,
            oldest_age_ms=ages[stale] * 1000.0,
            repeated=repeated,
        )
        return images, report

    def _skew(self) -> float:
        if len(self._latest) < len(self.sources):
            return float("inf")
        ts = [f.timestamp_s for f in self._latest.values()]
        return max(ts) - min(ts)


class ReplayCamera:
    """Recorded frames of one camera played back on `clock`, as a live camera would deliver them.

    `folder` holds `timestamps.csv` (`number,t_s,file` per line: frame number, seconds from the
    recording's start, a PNG beside it) as `write_replay_frames` writes it. At `start()` the
    recording's time 0 is mapped to `clock.now()`; `poll()` then hands out each frame once its
    time has come, stamped in the clock's time, so the rig's age and skew checks apply. After the
    last frame it delivers nothing (the rig then reports it stale), or starts over with `loop`.
    """

    def __init__(self, folder: str | os.PathLike[str], clock: Clock, *, loop: bool = False) -> None:
        self.folder = Path(folder)
        index = self.folder / "timestamps.csv"
        if not index.is_file():
            raise HardwareError(f"{self.folder}: no timestamps.csv (a replay camera folder)")
        rows = []
        for i, line in enumerate(index.read_text(encoding="utf-8").splitlines()):
            if i == 0 and line.startswith("number"):
                continue
            parts = line.split(",")
            if len(parts) != 3:
                raise HardwareError(f"{index}: line {i + 1}: expected number,t_s,file")
            try:
                rows.append((int(parts[0]), float(parts[1]), parts[2].strip()))
            except ValueError:
                raise HardwareError(
                    f"{index}: line {i + 1}: number and t_s must be numbers"
                ) from None
        if not rows:
            raise HardwareError(f"{index}: no frames")
        if any(b[1] < a[1] for a, b in itertools.pairwise(rows)):
            raise HardwareError(f"{index}: timestamps go backwards")
        self.rows = rows
        self.serial = self.folder.name
        self.clock = clock
        self.loop = loop
        self._i = 0
        self._offset: float | None = None

    def start(self) -> None:
        self._i = 0
        self._offset = self.clock.now() - self.rows[0][1]

    def poll(self) -> Frame | None:
        if self._offset is None:
            raise HardwareError(f"replay camera {self.serial}: poll() before start()")
        if self._i >= len(self.rows):
            if not self.loop:
                return None
            span = (
                self.rows[-1][1]
                - self.rows[0][1]
                + (self.rows[1][1] - self.rows[0][1] if len(self.rows) > 1 else 0.0)
            )
            self._offset += span
            self._i = 0
        number, t, name = self.rows[self._i]
        if self.clock.now() < t + self._offset:
            return None
        self._i += 1
        from PIL import Image

        image = np.asarray(Image.open(self.folder / name).convert("RGB"))
        return Frame(image, t + self._offset, number, "rgb")

    def stop(self) -> None:
        self._offset = None


def write_replay_frames(folder: str | os.PathLike[str], images: np.ndarray, fps: float) -> Path:
    """Write uint8 [T, H, W, 3] frames as a replay camera folder (PNGs + timestamps.csv) at `fps`."""
    from PIL import Image

    imgs = np.asarray(images)
    if imgs.ndim != 4 or imgs.shape[-1] != 3 or imgs.dtype != np.uint8:
        raise HardwareError(f"frames must be uint8 [T, H, W, 3], got {imgs.dtype} {imgs.shape}")
    if fps <= 0:
        raise HardwareError(f"fps must be > 0, got {fps}")
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    lines = ["number,t_s,file"]
    for n, img in enumerate(imgs):
        name = f"{n:06d}.png"
        Image.fromarray(img).save(out / name)
        lines.append(f"{n},{n / fps:.6f},{name}")
    (out / "timestamps.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return out


def replay_rig(
    root: str | os.PathLike[str], config: CamerasConfig, clock: Clock | None = None
) -> CameraRig:
    """A rig of `ReplayCamera`s, one per configured role, from `root/<role>/` folders."""
    clock = clock or WallClock()
    sources = {d.role: ReplayCamera(Path(root) / d.role, clock) for d in config.devices}
    return CameraRig(sources, config, clock=clock)
