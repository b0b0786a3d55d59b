"""PNG plots of a benchmark's results (matplotlib, Agg backend: no display needed)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from colada.bench.tables import NAMES


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _bars(ax: Any, groups: list[str], series: dict[str, list[tuple[float, float]]]) -> None:
    import numpy as np

    x = np.arange(len(groups))
    width = 0.8 / max(1, len(series))
    for i, (label, vals) in enumerate(series.items()):
        means = [100 * m for m, _ in vals]
        errs = [100 * s for _, s in vals]
        offset = (i - (len(series) - 1) / 2) * width
        bars = ax.bar(
            x + offset, means, width, yerr=errs if any(errs) else None, capsize=3, label=label
        )
        ax.bar_label(bars, fmt="%.0f", fontsize=7)  # zero bars stay readable
    ax.set_xticks(x, groups, rotation=15, ha="right")
    ax.legend(fontsize=8)


def _val(stat: dict[str, Any] | None) -> tuple[float, float]:
    if not stat or stat.get("mean") is None:
        return 0.0, 0.0
    return float(stat["mean"]), float(stat["se"] or 0.0)


def plot_success(res: dict[str, Any], path: Path) -> Path:
    """Success per policy: pretrained before fine-tuning, then per regime pretrained/fine-tuned/overall."""
    plt = _pyplot()
    policies = res["policies"]
    regimes = sorted({r for p in policies.values() for r in p["finetuned"]}, key=int)
    groups = ["pretrained (before)"]
    for r in regimes:
        groups += [f"pretrained ({r})", f"fine-tuned ({r})", f"overall ({r})"]
    series = {}
    for name, p in policies.items():
        vals = [_val(p["pretrained_before"])]
        for r in regimes:
            vals += [
                _val(p["pretrained_by_regime"][r]),
                _val(p["finetuned"][r]),
                _val(p["overall"][r]),
            ]
        series[NAMES.get(name, name)] = vals
    fig, ax = plt.subplots(figsize=(max(6, 1.3 * len(groups)), 4))
    _bars(ax, groups, series)
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 105)
    ax.set_title(f"{res['suite']} ({res['preset']}): success per policy and regime")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_forgetting(res: dict[str, Any], path: Path) -> Path:
    """Forgetting per policy and regime (success right after learning minus at the end)."""
    plt = _pyplot()
    policies = res["policies"]
    regimes = sorted({r for p in policies.values() for r in p["finetuned"]}, key=int)
    series = {
        NAMES.get(n, n): [_val(p["forgetting_by_regime"][r]) for r in regimes]
        for n, p in policies.items()
    }
    fig, ax = plt.subplots(figsize=(6, 4))
    _bars(ax, [f"{r} demos" for r in regimes], series)
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_ylabel("forgetting (percentage points)")
    ax.set_title(f"{res['suite']} ({res['preset']}): forgetting")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write_plots(res: dict[str, Any], out: Path) -> list[Path]:
    """success.png and forgetting.png in `out`."""
    return [plot_success(res, out / "success.png"), plot_forgetting(res, out / "forgetting.png")]
