"""The one mean and standard error (colada.stats), for every n that can occur."""

from __future__ import annotations

import math

import numpy as np
import pytest

from colada.bench.metrics import policy_metrics
from colada.stats import mean_se


def test_no_values_have_no_mean_and_no_se() -> None:
    m = mean_se([])
    assert m.n == 0 and math.isnan(m.mean) and math.isnan(m.se)
    assert m.to_json() == {"mean": None, "se": None, "n": 0}
    assert m.fmt() == "n/a"


def test_one_value_has_a_mean_and_no_se() -> None:
    # One value says nothing about the spread: the SE is undefined, not 0.
    m = mean_se([0.5])
    assert m.mean == 0.5 and m.n == 1 and math.isnan(m.se)
    assert m.to_json() == {"mean": 0.5, "se": None, "n": 1}
    assert m.fmt() == "0.50 ± n/a"


def test_two_and_more_values_give_the_sample_se() -> None:
    m = mean_se([0.2, 0.4])
    assert m.mean == pytest.approx(0.3) and m.se == pytest.approx(0.1) and m.n == 2
    m = mean_se([2.0, 4.0, 6.0, 8.0])
    assert m.se == pytest.approx(np.std([2, 4, 6, 8], ddof=1) / 2)
    assert m.fmt() == "5.00 ± 1.29"


def test_the_benchmark_writes_an_undefined_se_as_null() -> None:
    cell = {
        "fold": 1,
        "pretrain_tasks": ["a"],
        "held_out": ["b"],
        "after_pretrain": {"a": 1.0},
        "regimes": {"5": {"steps": [{"b": 0.5}], "final": {"a": 0.8, "b": 0.5}}},
        "seconds": {},
    }
    entry = policy_metrics([cell], ["a", "b"])
    assert entry["forgetting"]["n"] == 1 and entry["forgetting"]["se"] is None
