"""The mean and its standard error, the one summary every part reports (bench, study, benchmarks).

The standard error is the sample standard deviation (ddof=1) over sqrt(n). It is undefined for
fewer than two values (one value says nothing about the spread) and the mean is undefined for
none: both are NaN then, never 0, so a table cannot show a single run as a certain one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MeanSE:
    """Mean and standard error of the mean of `n` values (NaN where undefined)."""

    mean: float
    se: float
    n: int

    def fmt(self, digits: int = 2) -> str:
        """`mean ± se`; "n/a" stands for what is undefined."""
        if self.n == 0:
            return "n/a"
        se = f"{self.se:.{digits}f}" if math.isfinite(self.se) else "n/a"
        return f"{self.mean:.{digits}f} ± {se}"

    def to_json(self) -> dict[str, float | int | None]:
        """{"mean", "se", "n"}, with null where undefined (JSON has no NaN)."""
        return {
            "mean": self.mean if math.isfinite(self.mean) else None,
            "se": self.se if math.isfinite(self.se) else None,
            "n": self.n,
        }


def mean_se(values: Sequence[float]) -> MeanSE:
    """Mean and standard error of `values`; the SE is NaN for fewer than two, the mean for none."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return MeanSE(math.nan, math.nan, 0)
    se = float(x.std(ddof=1) / math.sqrt(x.size)) if x.size > 1 else math.nan
    return MeanSE(float(x.mean()), se, int(x.size))
