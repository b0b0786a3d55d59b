"""The drift-free rate controller, on a manual clock."""

from __future__ import annotations

import pytest

from colada.errors import ConfigError
from colada.hardware import ManualClock, MonotonicClock, RateController


def test_deadlines_do_not_drift_with_uneven_work():
    clock = ManualClock(100.0)
    rate = RateController(20.0, clock)
    work = [0.01, 0.049, 0.0, 0.03, 0.02] * 40  # all shorter than the 50 ms period
    for w in work:
        clock.advance(w)
        rate.sleep()
    # After N ticks the clock stands exactly at start + N periods: no accumulated error.
    assert clock.now() == pytest.approx(100.0 + len(work) * 0.05, abs=1e-9)
    assert rate.overruns == 0


def test_overrun_skips_missed_deadlines_and_keeps_the_phase():
    clock = ManualClock()
    rate = RateController(10.0, clock)
    clock.advance(0.02)
    assert rate.sleep() == pytest.approx(0.08)  # t = 0.1
    clock.advance(0.27)  # t = 0.37: deadlines 0.2 and 0.3 missed
    assert rate.sleep() == 0.0
    assert rate.overruns == 1 and rate.last_lateness_s == pytest.approx(0.17)
    clock.advance(0.01)
    rate.sleep()
    assert clock.now() == pytest.approx(0.4)  # back on the original grid, not 0.47


def test_slightly_late_tick_is_not_an_overrun():
    clock = ManualClock()
    rate = RateController(10.0, clock)
    clock.advance(0.12)
    assert rate.sleep() == 0.0 and rate.overruns == 0
    clock.advance(0.01)
    rate.sleep()
    assert clock.now() == pytest.approx(0.2)


def test_reset_restarts_the_grid():
    clock = ManualClock()
    rate = RateController(4.0, clock)
    rate.sleep()
    clock.advance(0.1)
    rate.reset()
    rate.sleep()
    assert clock.now() == pytest.approx(0.6) and rate.ticks == 1


@pytest.mark.parametrize("hz", [0.0, -5.0, float("nan"), 5000.0])
def test_bad_rates(hz):
    with pytest.raises(ConfigError, match="rate must be"):
        RateController(hz)


def test_manual_clock_never_goes_back_and_the_real_clock_moves():
    with pytest.raises(ValueError):
        ManualClock().advance(-1.0)
    c = MonotonicClock()
    t0 = c.now()
    c.sleep(0.001)
    assert c.now() > t0
