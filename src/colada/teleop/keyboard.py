"""Keyboard teleoperation: terminal keys -> the same 6-DoF twist -> action as the SpaceMouse.

A terminal reports key presses but no releases, so a motion key moves the hand for the tick in
which it arrives; holding a key down relies on the terminal's auto-repeat for continuous motion.
Keys (device frame, x right, y away from the operator, z up, as the SpaceMouse's Z-up axes):

    w / up     +y        s / down   -y        d / right  +x        a / left  -x
    r          +z        f          -z        (capital letters: full speed)
    j / l      -/+ roll  i / k      +/- pitch  u / o    +/- yaw   (rotation, used when the
                                                                  mapping has rot_axes)
    g          toggle the gripper             space      clutch: engage / release (deadman)
    enter      demonstration finished         q / esc    abort the demonstration
"""

from __future__ import annotations

import os
import select
import sys
from collections.abc import Iterable, Sequence
from typing import Protocol

import numpy as np

from colada.errors import ConfigError
from colada.teleop.base import TeleopError, TwistMapping, twist_to_action

# Arrow keys arrive as three-byte escape sequences.
_ARROWS = {"\x1b[A": "up", "\x1b[B": "down", "\x1b[C": "right", "\x1b[D": "left"}
_MOTION = {
    "w": (1, 1.0),
    "up": (1, 1.0),
    "s": (1, -1.0),
    "down": (1, -1.0),
    "d": (0, 1.0),
    "right": (0, 1.0),
    "a": (0, -1.0),
    "left": (0, -1.0),
    "r": (2, 1.0),
    "f": (2, -1.0),
    "l": (3, 1.0),
    "j": (3, -1.0),
    "i": (4, 1.0),
    "k": (4, -1.0),
    "u": (5, 1.0),
    "o": (5, -1.0),
}
GRIPPER_KEY, CLUTCH_KEY = "g", " "
DONE_KEYS = ("\r", "\n")
ABORT_KEYS = ("q", "\x1b")


class KeySource(Protocol):
    """Where keys come from: everything pressed since the last call, in order."""

    def read_keys(self) -> list[str]: ...


def split_keys(data: str) -> list[str]:
    """Split raw terminal input into keys; arrow escape sequences become 'up', 'down', ..."""
    keys: list[str] = []
    i = 0
    while i < len(data):
        seq = data[i : i + 3]
        if seq in _ARROWS:
            keys.append(_ARROWS[seq])
            i += 3
        else:
            keys.append(data[i])
            i += 1
    return keys


class RecordedKeys:
    """A recorded key sequence: one list of keys per control tick (then no more keys)."""

    def __init__(self, ticks: Iterable[Sequence[str]]) -> None:
        self._ticks = [list(t) for t in ticks]
        self._i = 0

    def read_keys(self) -> list[str]:
        if self._i >= len(self._ticks):
            return []
        keys = self._ticks[self._i]
        self._i += 1
        return keys


class RawTerminal:
    """Non-blocking key reader on a terminal in cbreak mode (restored on `close`)."""

    def __init__(self, fd: int | None = None) -> None:
        import termios
        import tty

        self.fd = sys.stdin.fileno() if fd is None else fd
        if not os.isatty(self.fd):
            raise TeleopError("keyboard teleop needs an interactive terminal (stdin is not a tty)")
        self._termios = termios
        self._saved = termios.tcgetattr(self.fd)
        tty.setcbreak(self.fd)  # keys arrive one by one, unechoed; Ctrl-C still interrupts

    def read_keys(self) -> list[str]:
        chunks = []
        while select.select([self.fd], [], [], 0)[0]:
            data = os.read(self.fd, 64)
            if not data:
                break
            chunks.append(data.decode("utf-8", errors="ignore"))
        return split_keys("".join(chunks))

    def close(self) -> None:
        self._termios.tcsetattr(self.fd, self._termios.TCSADRAIN, self._saved)


class KeyboardTeleop:
    """Keys -> twist -> `twist_to_action`; space is the clutch (deadman), g toggles the gripper.

    `keys` defaults to a `RawTerminal` on stdin, opened by `start()`. The clutch starts engaged:
    while released, `action` returns None (hold still, nothing recorded).
    """

    def __init__(
        self,
        keys: KeySource | None = None,
        mapping: TwistMapping | None = None,
        *,
        speed: float = 0.5,
    ) -> None:
        if not 0.0 < speed <= 1.0:
            raise ConfigError(f"keyboard teleop: speed must be in (0, 1], got {speed}")
        self.mapping = mapping or TwistMapping(deadband=0.0)
        self.speed = float(speed)
        self._keys = keys
        self._owns_terminal = keys is None
        self.done = False
        self.aborted = False
        self.engaged = True
        self.gripper_closed = False

    def start(self) -> None:
        if self._keys is None:
            self._keys = RawTerminal()
        self.done = self.aborted = False
        self.engaged = True
        self.gripper_closed = False

    def twist(self, keys: Sequence[str]) -> np.ndarray:
        """The device twist the motion keys among `keys` ask for."""
        t = np.zeros(6)
        for key in keys:
            name = key.lower() if len(key) == 1 else key
            if name in _MOTION:
                axis, sign = _MOTION[name]
                mag = 1.0 if (len(key) == 1 and key.isupper()) else self.speed
                t[axis] = np.clip(t[axis] + sign * mag, -1.0, 1.0)
        return t

    def action(self, obs: dict[str, np.ndarray]) -> np.ndarray | None:
        if self._keys is None:
            raise TeleopError("keyboard teleop: call start() before action()")
        keys = self._keys.read_keys()
        for key in keys:
            if key in DONE_KEYS:
                self.done = True
            elif key in ABORT_KEYS:
                self.done = self.aborted = True
            elif key == CLUTCH_KEY:
                self.engaged = not self.engaged
            elif key.lower() == GRIPPER_KEY and self.engaged:
                self.gripper_closed = not self.gripper_closed
        if self.done or not self.engaged:
            return None
        return twist_to_action(self.twist(keys), self.gripper_closed, self.mapping)

    def stop(self) -> None:
        if self._owns_terminal and isinstance(self._keys, RawTerminal):
            self._keys.close()
            self._keys = None
