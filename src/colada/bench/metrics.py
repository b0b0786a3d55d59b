"""Benchmark metrics from cell results: success on pretrained, fine-tuned and all skills (mean and
standard error over folds), forgetting, LIBERO's FWT / NBT / AUC, and per-skill statistics.

Definitions (success rates in [0, 1]; K held-out tasks learned in order 1..K; c[k][t] is the
success on task k right after learning task t, t >= k):
- pretrained / finetuned / overall: mean final success over the pretrained, held-out, all skills
  of a fold. `pretrained` is reported after the largest regime (the seed's Table 7 convention),
  with `pretrained_before` (right after pretraining) and `pretrained_by_regime` beside it.
- forgetting: mean over all skills of (success right after the skill was pretrained or learned)
  - (success at the end); for held-out task k that is c[k][k] - c[k][K] (Continual World's F).
  Averaged over regimes per fold.
- LIBERO: FWT = mean_k c[k][k]; NBT = mean over k < K of mean_{t > k} (c[k][k] - c[k][t]);
  AUC = mean_k (c[k][k] + sum_{t > k} c[k][t]) / (K - k + 1).
- se: standard error over folds, sqrt(var / n) with ddof 1; null with a single fold.
- ci95: the 95% Wilson score interval of a success count (`wilson_interval`), the interval every
  success rate is reported with; `success_counts` pools a cell's episodes over skills for it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from colada.errors import ConfigError
from colada.stats import mean_se

Z95 = 1.959963984540054  # the standard normal's 97.5% quantile


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of `successes` out of `n` trials (95% by default).

    Unlike p +- z se it stays inside [0, 1] and is not zero-width at 0/n or n/n: 20/20 gives
    (0.839, 1.0), 0/20 gives (0.0, 0.161).
    """
    if n < 1:
        raise ConfigError(f"a success interval needs n >= 1 trials, got {n}")
    if not 0 <= successes <= n:
        raise ConfigError(f"successes must be in 0..{n}, got {successes}")
    p = successes / n
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    # At 0/n and n/n one bound is exactly 0 or 1; rounding would leave it a hair inside.
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


def rate(successes: int, n: int) -> dict[str, Any]:
    """{"success_rate", "n", "successes", "ci95": [lo, hi]} of a success count."""
    lo, hi = wilson_interval(successes, n)
    return {"success_rate": successes / n, "n": n, "successes": successes, "ci95": [lo, hi]}


def format_rate(successes: int, n: int) -> str:
    """ "0.85 [0.64, 0.95] (17/20)": a success rate with its 95% Wilson interval and n."""
    lo, hi = wilson_interval(successes, n)
    return f"{successes / n:.2f} [{lo:.2f}, {hi:.2f}] ({successes}/{n})"


def libero_metrics(c: Sequence[dict[str, float]], tasks: Sequence[str]) -> dict[str, float | None]:
    """FWT, NBT, AUC from `c[t][task]` (evaluations after learning step t, 0-based)."""
    K = len(tasks)
    if K == 0:
        return {"fwt": None, "nbt": None, "auc": None}
    diag = [c[k][tasks[k]] for k in range(K)]
    nbt_terms = [
        float(np.mean([diag[k] - c[t][tasks[k]] for t in range(k + 1, K)])) for k in range(K - 1)
    ]
    auc_terms = [
        (diag[k] + sum(c[t][tasks[k]] for t in range(k + 1, K))) / (K - k) for k in range(K)
    ]
    return {
        "fwt": float(np.mean(diag)),
        "nbt": float(np.mean(nbt_terms)) if nbt_terms else None,
        "auc": float(np.mean(auc_terms)),
    }


def fold_metrics(cell: dict[str, Any]) -> dict[str, Any]:
    """Per-regime metrics of one cell (one policy, one fold)."""
    pre, held = cell["pretrain_tasks"], cell["held_out"]
    out: dict[str, Any] = {
        "pretrained_before": float(np.mean([cell["after_pretrain"][t] for t in pre]))
    }
    for r, res in cell["regimes"].items():
        final, steps = res["final"], res["steps"]
        forgetting = [cell["after_pretrain"][t] - final[t] for t in pre]
        forgetting += [steps[k][t] - final[t] for k, t in enumerate(held)]
        out[r] = {
            "pretrained": float(np.mean([final[t] for t in pre])),
            "finetuned": float(np.mean([final[t] for t in held])),
            "overall": float(np.mean([final[t] for t in [*pre, *held]])),
            "forgetting": float(np.mean(forgetting)),
            **libero_metrics(steps, held),
        }
    return out


def pooled_rate(
    cells: Sequence[dict[str, Any]], regime: str, groups: Sequence[str], rollouts: int
) -> dict[str, Any]:
    """Final success pooled over every episode of the skills in `groups` ("pretrain_tasks",
    "held_out") of all cells: {"successes", "episodes", "ci95"} (Wilson)."""
    k = n = 0
    for c in cells:
        if regime not in c["regimes"]:
            continue
        for t in (t for g in groups for t in c[g]):
            k += round(c["regimes"][regime]["final"][t] * rollouts)
            n += rollouts
    return {"successes": k, "episodes": n, "ci95": list(wilson_interval(k, n)) if n else None}


def before_learning(cells: Sequence[dict[str, Any]], rollouts: int | None) -> dict[str, Any]:
    """Success of the pretrained skills right after pretraining: mean and se over folds, and
    with `rollouts` the Wilson interval over all their episodes."""
    stat = mean_se([fold_metrics(c)["pretrained_before"] for c in cells]).to_json()
    if rollouts:
        k = sum(
            round(c["after_pretrain"][t] * rollouts) for c in cells for t in c["pretrain_tasks"]
        )
        n = rollouts * sum(len(c["pretrain_tasks"]) for c in cells)
        stat.update(episodes=n, ci95=list(wilson_interval(k, n)) if n else None)
    return stat


def policy_metrics(
    cells: Sequence[dict[str, Any]], tasks: Sequence[str], rollouts: int | None = None
) -> dict[str, Any]:
    """The results.json entry of one policy from its cells (one per fold). With `rollouts`
    (episodes per skill and evaluation), pretrained/finetuned/overall carry a pooled Wilson
    interval (`ci95`) and their episode count beside the mean over folds."""
    folds = [fold_metrics(c) for c in cells]
    regimes = sorted({r for c in cells for r in c["regimes"]}, key=int)
    largest = regimes[-1]
    groups = {
        "pretrained": ("pretrain_tasks",),
        "finetuned": ("held_out",),
        "overall": ("pretrain_tasks", "held_out"),
    }

    def over(key: str, r: str) -> dict[str, Any]:
        stat = mean_se([f[r][key] for f in folds if r in f and f[r][key] is not None]).to_json()
        if rollouts and key in groups:
            pooled = pooled_rate(cells, r, groups[key], rollouts)
            stat.update(episodes=pooled["episodes"], ci95=pooled["ci95"])
        return stat

    def one_skill(values: list[float]) -> dict[str, Any]:
        # One skill's rates in several cells: its episodes pool into one Wilson interval.
        stat = mean_se(values).to_json()
        if rollouts and values:
            k, n = sum(round(v * rollouts) for v in values), rollouts * len(values)
            stat.update(episodes=n, ci95=list(wilson_interval(k, n)))
        return stat

    per_skill: dict[str, Any] = {}
    for task in tasks:
        entry: dict[str, Any] = {}
        pre_cells = [c for c in cells if task in c["pretrain_tasks"]]
        if pre_cells:
            entry["pretrained"] = {
                "before": one_skill([c["after_pretrain"][task] for c in pre_cells])
            }
            for r in regimes:
                entry["pretrained"][r] = one_skill(
                    [c["regimes"][r]["final"][task] for c in pre_cells if r in c["regimes"]]
                )
        held_cells = [c for c in cells if task in c["held_out"]]
        if held_cells:
            entry["finetuned"] = {
                r: one_skill(
                    [c["regimes"][r]["final"][task] for c in held_cells if r in c["regimes"]]
                )
                for r in regimes
            }
        if entry:
            per_skill[task] = entry
    forgetting_per_fold = [
        float(np.mean([f[r]["forgetting"] for r in regimes if r in f])) for f in folds
    ]
    return {
        "folds": sorted(c["fold"] for c in cells),
        "pretrained": over("pretrained", largest),
        "pretrained_before": before_learning(cells, rollouts),
        "pretrained_by_regime": {r: over("pretrained", r) for r in regimes},
        "finetuned": {r: over("finetuned", r) for r in regimes},
        "overall": {r: over("overall", r) for r in regimes},
        "forgetting": mean_se(forgetting_per_fold).to_json(),
        "forgetting_by_regime": {r: over("forgetting", r) for r in regimes},
        "libero": {r: {m: over(m, r) for m in ("fwt", "nbt", "auc")} for r in regimes},
        "per_skill": per_skill,
        "parameter_share": cells[0].get("parameter_share") if cells else None,
        "seconds": {str(c["fold"]): c["seconds"] for c in cells},
    }


def results(
    suite: str, preset: dict[str, Any], cells: Sequence[dict[str, Any]], tasks: Sequence[str]
) -> dict[str, Any]:
    """The whole results.json object (DESIGN.md's fields, and more)."""
    policies: dict[str, list[dict[str, Any]]] = {}
    for c in cells:
        policies.setdefault(c["policy"], []).append(c)
    return {
        "suite": suite,
        "preset": preset["name"],
        "config": preset,
        "tasks": list(tasks),
        "policies": {
            p: policy_metrics(sorted(cs, key=lambda c: c["fold"]), tasks, preset.get("rollouts"))
            for p, cs in policies.items()
        },
    }
