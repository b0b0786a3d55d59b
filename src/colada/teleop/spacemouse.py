"""SpaceMouse teleoperation: device state -> twist -> deadband, scale, axis remap -> action.

The device itself is read by `colada.hardware.spacemouse` (pyspacemouse); this module holds the
mapping, which works on `SpaceMouseEvent`s from any source, so recorded event sequences replay
exactly. Buttons (3Dconnexion SpaceMouse Compact / Wireless: 0 = left, 1 = right by default):

* deadman: while held, the hand follows the twist; released, `action` returns None (hold still);
* gripper: a press while the deadman is held toggles the gripper;
* a gripper press while the deadman is released says the demonstration is finished.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from colada.errors import ConfigError
from colada.teleop.base import TeleopError, TwistMapping, twist_to_action


@dataclass(frozen=True)
class SpaceMouseEvent:
    """One reading: time (s), translation x, y, z and rotation roll, pitch, yaw in [-1, 1], buttons."""

    t: float
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    buttons: tuple[int, ...] = field(default_factory=tuple)

    @property
    def twist(self) -> np.ndarray:
        return np.array([self.x, self.y, self.z, self.roll, self.pitch, self.yaw], dtype=np.float64)

    def pressed(self, button: int) -> bool:
        return 0 <= button < len(self.buttons) and bool(self.buttons[button])

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> SpaceMouseEvent:
        """From a recorded event, e.g. `{"t": 0.1, "y": 0.6, "buttons": [1, 0]}`."""
        known = {"t", "x", "y", "z", "roll", "pitch", "yaw", "buttons"}
        extra = set(d) - known
        if extra or "t" not in d:
            raise TeleopError(
                f"spacemouse event needs 't' and only {sorted(known)}, got {sorted(d)}"
            )
        vals = {k: float(d[k]) for k in known - {"buttons"} if k in d}  # type: ignore[arg-type]
        buttons = tuple(int(b) for b in d.get("buttons", ()))  # type: ignore[union-attr]
        return cls(buttons=buttons, **vals)


class SpaceMouseSource(Protocol):
    """Anything that gives the device's latest state (None: no reading yet)."""

    def read(self) -> SpaceMouseEvent | None: ...


class ReplaySpaceMouse:
    """Recorded events, one per control tick; exhausted, it reports the device at rest."""

    def __init__(self, events: Iterable[SpaceMouseEvent | dict[str, object]]) -> None:
        self.events = [
            e if isinstance(e, SpaceMouseEvent) else SpaceMouseEvent.from_dict(e) for e in events
        ]
        self._i = 0

    def read(self) -> SpaceMouseEvent | None:
        if self._i < len(self.events):
            self._i += 1
            return self.events[self._i - 1]
        if not self.events:
            return None
        return SpaceMouseEvent(t=self.events[-1].t)

    @property
    def exhausted(self) -> bool:
        return self._i >= len(self.events)


@dataclass(frozen=True)
class SpaceMouseButtons:
    """Which button is the deadman and which toggles the gripper."""

    deadman: int = 0
    gripper: int = 1

    def __post_init__(self) -> None:
        if self.deadman < 0 or self.gripper < 0 or self.deadman == self.gripper:
            raise ConfigError(
                f"spacemouse buttons: deadman ({self.deadman}) and gripper ({self.gripper}) "
                "must be different button indices >= 0"
            )


class SpaceMouseTeleop:
    """SpaceMouse readings -> `twist_to_action`, with a deadman and a gripper toggle button."""

    def __init__(
        self,
        source: SpaceMouseSource,
        mapping: TwistMapping | None = None,
        buttons: SpaceMouseButtons | None = None,
    ) -> None:
        self.source = source
        self.mapping = mapping or TwistMapping()
        self.buttons = buttons or SpaceMouseButtons()
        self.done = False
        self.gripper_closed = False
        self._was_gripper = False

    def start(self) -> None:
        self.done = False
        self.gripper_closed = False
        self._was_gripper = False
        opener = getattr(self.source, "open", None)
        if callable(opener):
            opener()

    def step_event(self, event: SpaceMouseEvent | None) -> np.ndarray | None:
        """The action for one reading (the pure mapping `action` applies to the source)."""
        if event is None:
            return None
        deadman = event.pressed(self.buttons.deadman)
        grip = event.pressed(self.buttons.gripper)
        rising = grip and not self._was_gripper
        self._was_gripper = grip
        if rising and not deadman:
            self.done = True
        if rising and deadman:
            self.gripper_closed = not self.gripper_closed
        if self.done or not deadman:
            return None
        return twist_to_action(event.twist, self.gripper_closed, self.mapping)

    def action(self, obs: dict[str, np.ndarray]) -> np.ndarray | None:
        return self.step_event(self.source.read())

    def stop(self) -> None:
        closer = getattr(self.source, "close", None)
        if callable(closer):
            closer()


def replay_actions(
    events: Sequence[SpaceMouseEvent | dict[str, object]],
    mapping: TwistMapping | None = None,
    buttons: SpaceMouseButtons | None = None,
) -> list[np.ndarray | None]:
    """The action (or None) that each recorded event yields, in order, until done."""
    teleop = SpaceMouseTeleop(ReplaySpaceMouse(events), mapping, buttons)
    teleop.start()
    out: list[np.ndarray | None] = []
    for _ in events:
        out.append(teleop.action({}))
        if teleop.done:
            break
    return out
