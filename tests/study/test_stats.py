"""The paired tests checked against scipy on known data."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from colada.errors import StudyError
from colada.study.stats import paired_test, rank_biserial


def test_normal_differences_use_paired_t_with_dz() -> None:
    rng = np.random.default_rng(0)
    a = rng.normal(10, 2, 16)
    b = a - 1.0 + rng.normal(0, 1, 16)
    r = paired_test(a, b)
    d = a - b
    assert stats.shapiro(d).pvalue > 0.05
    assert r.test == "paired-t"
    assert r.statistic == pytest.approx(stats.ttest_rel(a, b).statistic)
    assert r.p == pytest.approx(stats.ttest_rel(a, b).pvalue)
    assert r.shapiro_w == pytest.approx(stats.shapiro(d).statistic)
    assert r.effect == "d_z"
    assert r.effect_size == pytest.approx(d.mean() / d.std(ddof=1))
    assert r.statistic == pytest.approx(r.effect_size * math.sqrt(16))  # t = d_z * sqrt(n)
    assert math.isnan(r.z)


def test_skewed_differences_use_wilcoxon_with_rank_biserial() -> None:
    # Known data: differences 1..15 plus one big outlier and one negative -> not normal.
    d = np.array([0.1, 0.2, 0.2, 0.3, 0.1, 0.4, 0.2, 0.3, 0.1, 0.2, -0.3, 9.0, 12.0, 0.2, 0.1, 0.3])
    b = np.linspace(1, 2, d.size)
    a = b + d
    r = paired_test(a, b)
    assert stats.shapiro(d).pvalue <= 0.05
    assert r.test == "wilcoxon"
    ref = stats.wilcoxon(a, b)
    assert r.statistic == pytest.approx(ref.statistic)
    assert r.p == pytest.approx(ref.pvalue)
    w_plus, w_minus, rb = rank_biserial(a - b)
    assert w_plus + w_minus == pytest.approx(d.size * (d.size + 1) / 2)  # no zeros here
    assert min(w_plus, w_minus) == pytest.approx(ref.statistic)
    assert r.effect == "rank_biserial" and r.effect_size == pytest.approx(rb)
    z = stats.wilcoxon(a, b, method="approx").zstatistic
    assert abs(r.z) == pytest.approx(abs(z)) and r.z > 0  # a > b mostly: positive Z
    assert r.effect_size == pytest.approx((w_plus - w_minus) / (w_plus + w_minus))


def test_rank_biserial_hand_example() -> None:
    # |d| ranks: 1 -> 1, 2 -> 2, 3 -> 3, 4 -> 4; the negative one has rank 2: W+ = 8, W- = 2.
    w_plus, w_minus, r = rank_biserial(np.array([1.0, -2.0, 3.0, 4.0, 0.0]))
    assert (w_plus, w_minus) == (8.0, 2.0)
    assert r == pytest.approx(0.6)


def test_degenerate_and_bad_input() -> None:
    same = paired_test([1, 2, 3, 4], [1, 2, 3, 4])
    assert same.test == "none" and same.p == 1.0 and same.effect_size == 0.0
    shifted = paired_test([2, 3, 4], [1, 2, 3])
    assert shifted.test == "none" and math.isnan(shifted.p)
    with pytest.raises(StudyError, match="at least 3"):
        paired_test([1, 2], [2, 3])
    with pytest.raises(StudyError, match="shapes"):
        paired_test([1, 2, 3], [1, 2])
    with pytest.raises(StudyError, match="NaN"):
        paired_test([1, 2, float("nan")], [1, 2, 3])
