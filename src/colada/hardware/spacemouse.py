"""The 3Dconnexion SpaceMouse through pyspacemouse, as a `SpaceMouseSource` for teleop.

pyspacemouse's `read()` processes one HID report per call, and the device sends reports far
faster than the policy rate, so each tick drains every pending report and keeps the latest
axes. A button press is latched until the next tick, so a click shorter than one tick still
counts. The mapping to actions is `colada.teleop.spacemouse.SpaceMouseTeleop`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from colada.errors import HardwareError
from colada.hardware.config import SpaceMouseConfig
from colada.teleop.spacemouse import SpaceMouseEvent, SpaceMouseTeleop

MAX_REPORTS_PER_TICK = 512


def drain(read: Callable[[], Any], max_reads: int = MAX_REPORTS_PER_TICK) -> SpaceMouseEvent | None:
    """Read until no new report arrives; the latest axes, with buttons pressed at any report.

    `read()` returns a pyspacemouse-like state (t, x, y, z, roll, pitch, yaw, buttons); a report
    is new when its `t` changed. Returns None if the device has never reported.
    """
    state = read()
    last_t = state.t
    pressed = [int(b) for b in state.buttons]
    for _ in range(max_reads - 1):
        state = read()
        if state.t == last_t:
            break
        last_t = state.t
        buttons = [int(b) for b in state.buttons]
        pressed = [max(p, b) for p, b in zip(pressed, buttons)] + buttons[len(pressed) :]
    if state.t < 0:  # pyspacemouse's initial state: nothing received yet
        return None
    return SpaceMouseEvent(
        t=float(state.t),
        x=float(state.x),
        y=float(state.y),
        z=float(state.z),
        roll=float(state.roll),
        pitch=float(state.pitch),
        yaw=float(state.yaw),
        buttons=tuple(pressed),
    )


class PySpaceMouseSource:
    """A SpaceMouse opened with pyspacemouse in non-blocking mode (Z-up axes: x right,
    y away from the operator, z up)."""

    def __init__(self, device: str | None = None) -> None:
        self.device = device
        self._dev: Any = None

    def open(self) -> None:
        try:
            import pyspacemouse
        except ModuleNotFoundError:
            raise HardwareError(
                "the SpaceMouse needs pyspacemouse (pip install 'colada[hardware]' or pyspacemouse)"
            ) from None
        except OSError as e:  # hidapi's shared library is missing
            raise HardwareError(
                f"pyspacemouse cannot load hidapi ({e}); apt install libhidapi-hidraw0"
            ) from None
        try:
            self._dev = pyspacemouse.open(
                device=self.device,
                nonblocking=True,
                axis_convention=pyspacemouse.AxisConvention.HID_Z_UP,
            )
        except (RuntimeError, ValueError, OSError) as e:
            name = self.device or "any SpaceMouse"
            raise HardwareError(
                f"cannot open {name}: {e} (is it plugged in, and is /dev/hidraw* readable?)"
            ) from None

    def read(self) -> SpaceMouseEvent | None:
        if self._dev is None:
            raise HardwareError("SpaceMouse: read() before open()")
        return drain(self._dev.read)

    def close(self) -> None:
        if self._dev is not None:
            self._dev.close()
            self._dev = None


def open_spacemouse_teleop(config: SpaceMouseConfig) -> SpaceMouseTeleop:
    """A `SpaceMouseTeleop` on the configured device (opened by the teleop's `start()`)."""
    return SpaceMouseTeleop(PySpaceMouseSource(config.device), config.mapping(), config.buttons())
