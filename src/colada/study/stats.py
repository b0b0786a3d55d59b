"""Paired comparisons as the seed reports them.

Shapiro-Wilk on the paired differences; if p > alpha, a paired t-test, otherwise a Wilcoxon
signed-rank test. Effect sizes: d_z = mean(d) / sd(d) for the t-test and the rank-biserial
correlation r = (W+ - W-) / (W+ + W-) for the Wilcoxon test (zero differences dropped, as
scipy's default zero_method does).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

from colada.errors import StudyError


@dataclass(frozen=True)
class PairedTest:
    """One paired comparison of condition a against condition b."""

    n: int
    mean_diff: float
    shapiro_w: float
    shapiro_p: float
    test: str  # "paired-t", "wilcoxon", or "none" (all differences zero)
    statistic: float
    p: float
    effect: str  # "d_z" or "rank_biserial"
    effect_size: float
    z: float = math.nan  # Wilcoxon only: normal-approximation Z, signed like W+ - W-

    def to_dict(self) -> dict[str, float | int | str]:
        return asdict(self)


def rank_biserial(d: np.ndarray) -> tuple[float, float, float]:
    """(W+, W-, r) over the nonzero differences, ranks averaged over ties."""
    d = d[d != 0]
    if d.size == 0:
        return 0.0, 0.0, 0.0
    ranks = stats.rankdata(np.abs(d))
    w_plus, w_minus = float(ranks[d > 0].sum()), float(ranks[d < 0].sum())
    return w_plus, w_minus, (w_plus - w_minus) / (w_plus + w_minus)


def paired_test(a: Sequence[float], b: Sequence[float], alpha: float = 0.05) -> PairedTest:
    """Compare paired samples `a` and `b` (same participants, same order)."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise StudyError(
            f"paired test: samples have shapes {x.shape} and {y.shape}, expected equal 1-D"
        )
    if x.size < 3:
        raise StudyError(f"paired test: {x.size} pairs, expected at least 3 (Shapiro-Wilk needs 3)")
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise StudyError("paired test: samples contain NaN or inf")
    d = x - y
    n = int(d.size)
    if np.all(d == d[0]):
        # Constant differences: normality is undefined and both tests degenerate. All-zero means
        # no difference (p = 1); a constant nonzero shift has no defined p or d_z (NaN).
        zero = bool(d[0] == 0)
        return PairedTest(
            n,
            float(d.mean()),
            math.nan,
            math.nan,
            "none",
            math.nan,
            1.0 if zero else math.nan,
            "d_z",
            0.0 if zero else math.nan,
        )
    w, p_norm = stats.shapiro(d)
    if p_norm > alpha:
        t = stats.ttest_rel(x, y)
        d_z = float(d.mean() / d.std(ddof=1))
        return PairedTest(
            n,
            float(d.mean()),
            float(w),
            float(p_norm),
            "paired-t",
            float(t.statistic),
            float(t.pvalue),
            "d_z",
            d_z,
        )
    res = stats.wilcoxon(x, y)
    # The seed reports Z for its Wilcoxon tests: scipy's normal approximation, signed by
    # direction (scipy's own sign follows the smaller rank sum, not the direction).
    z = abs(float(stats.wilcoxon(x, y, method="approx").zstatistic))
    _, _, r = rank_biserial(d)
    return PairedTest(
        n,
        float(d.mean()),
        float(w),
        float(p_norm),
        "wilcoxon",
        float(res.statistic),
        float(res.pvalue),
        "rank_biserial",
        r,
        math.copysign(z, r),
    )
