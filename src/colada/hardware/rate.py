"""A drift-free rate controller for the policy loop, with a real and a manual clock.

Deadlines are `start + k * period`, not "now + period", so small per-tick delays never add up.
A tick that overruns its deadline by a whole period or more skips the missed deadlines (the
loop does not try to catch up with a burst of zero-length ticks) and is counted as an overrun.
"""

from __future__ import annotations

import math
import time
from typing import Protocol

from colada.errors import ConfigError


class Clock(Protocol):
    """Seconds on a monotonic scale, and a way to wait."""

    def now(self) -> float: ...

    def sleep(self, seconds: float) -> None: ...


class MonotonicClock:
    """The process's monotonic clock."""

    def now(self) -> float:
        return time.monotonic()

    def sleep(self, seconds: float) -> None:
        if seconds > 0:
            time.sleep(seconds)


class ManualClock:
    """A clock that moves only when told: `sleep` advances it, `advance` simulates work.

    For replaying recorded sessions and for tests of timing logic without waiting.
    """

    def __init__(self, start: float = 0.0) -> None:
        self.t = float(start)
        self.slept: list[float] = []

    def now(self) -> float:
        return self.t

    def sleep(self, seconds: float) -> None:
        self.slept.append(float(seconds))
        if seconds > 0:
            self.t += float(seconds)

    def advance(self, seconds: float) -> None:
        if seconds < 0:
            raise ValueError(f"a clock cannot go back ({seconds} s)")
        self.t += float(seconds)


class RateController:
    """Call `sleep()` once per loop iteration to run the loop at `hz`."""

    def __init__(self, hz: float, clock: Clock | None = None) -> None:
        if not (math.isfinite(hz) and 0 < hz <= 1000):
            raise ConfigError(f"rate must be in (0, 1000] Hz, got {hz}")
        self.hz = float(hz)
        self.period = 1.0 / self.hz
        self.clock = clock or MonotonicClock()
        self.reset()

    def reset(self) -> None:
        """Start counting ticks from now (the first `sleep` returns one period from here)."""
        self._start = self.clock.now()
        self._k = 0
        self.ticks = 0
        self.overruns = 0
        self.last_lateness_s = 0.0

    @property
    def next_deadline(self) -> float:
        return self._start + (self._k + 1) * self.period

    def sleep(self) -> float:
        """Wait for the next deadline; returns the seconds waited (0 when late)."""
        now = self.clock.now()
        deadline = self.next_deadline
        self.ticks += 1
        if now <= deadline:
            self._k += 1
            self.last_lateness_s = 0.0
            wait = deadline - now
            self.clock.sleep(wait)
            return wait
        # Late: this tick starts now. Skip every deadline already missed.
        late = now - deadline
        self.last_lateness_s = late
        missed = int(late // self.period)
        if missed >= 1:
            self.overruns += 1
        self._k += 1 + missed
        return 0.0
