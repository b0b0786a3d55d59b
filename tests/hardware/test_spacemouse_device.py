"""Draining pyspacemouse-style HID states into one reading per tick."""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from colada.errors import HardwareError
from colada.hardware import (
    PySpaceMouseSource,
    drain,
    example_config_path,
    load_lab_config,
    open_spacemouse_teleop,
)


@dataclass
class HidState:
    """The fields pyspacemouse's SpaceMouseState carries."""

    t: float = -1.0
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    buttons: list[int] = field(default_factory=lambda: [0, 0])


class RecordedHid:
    """A recorded report stream: each read() applies the next report, as pyspacemouse does."""

    def __init__(self, reports: list[HidState]) -> None:
        self.reports = reports
        self.state = HidState()
        self.reads = 0

    def read(self) -> HidState:
        self.reads += 1
        if self.reports:
            self.state = self.reports.pop(0)
        return self.state


def test_drain_keeps_latest_axes_and_latches_a_short_click():
    hid = RecordedHid(
        [
            HidState(t=1.00, x=0.1, buttons=[1, 0]),
            HidState(t=1.01, x=0.2, buttons=[1, 1]),  # gripper clicked ...
            HidState(t=1.02, x=0.3, buttons=[1, 0]),  # ... and released within the same tick
        ]
    )
    ev = drain(hid.read)
    assert ev is not None and ev.x == pytest.approx(0.3) and ev.buttons == (1, 1)
    again = drain(hid.read)  # no new reports: the same axes, the click no longer latched
    assert again.x == pytest.approx(0.3) and again.buttons == (1, 0)


def test_drain_before_any_report_and_bounded_reads():
    assert drain(RecordedHid([]).read) is None
    hid = RecordedHid([HidState(t=float(i), y=i / 1000) for i in range(2000)])
    drain(hid.read, max_reads=100)
    assert hid.reads == 100


def test_source_misuse_and_missing_device():
    src = PySpaceMouseSource()
    with pytest.raises(HardwareError, match="before open"):
        src.read()
    pytest.importorskip("pyspacemouse")
    with pytest.raises(HardwareError, match=r"cannot open|hidapi"):
        src.open()


def test_teleop_from_the_lab_config():
    teleop = open_spacemouse_teleop(load_lab_config(example_config_path()).spacemouse)
    assert teleop.mapping.axes == ("+y", "-x", "+z") and teleop.buttons.deadman == 0
