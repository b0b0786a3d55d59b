"""Markdown tables laid out like the seed's Tables 7 (per policy) and 8 (per skill), in percent."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

NAMES = {"act-lora": "ACT-LoRA", "gmm-lora": "GMM-LoRA", "act": "ACT"}


def _pct(stat: dict[str, Any] | None, with_se: bool = True) -> str:
    if not stat or stat.get("mean") is None:
        return "-"
    text = f"{100 * stat['mean']:.2f}"
    if with_se:
        text += f" ± {100 * stat['se']:.2f}" if stat.get("se") is not None else " ± n/a"
    if stat.get("ci95"):
        lo, hi = stat["ci95"]
        text += f" [{100 * lo:.0f}, {100 * hi:.0f}] n={stat['episodes']}"
    return text


def _row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def summary_table(res: dict[str, Any]) -> str:
    """Table 7: pretrained skills, then fine-tuned and overall success per regime (largest first)."""
    policies = res["policies"]
    regimes = sorted({r for p in policies.values() for r in p["finetuned"]}, key=int, reverse=True)
    largest = regimes[0]
    head = ["Model", f"Pre-trained Skills ({largest} traj.)"]
    for r in regimes:
        head += [f"Fine-tune Skills ({r} traj.)", f"Overall Success Rate ({r} traj.)"]
    lines = [_row(head), _row(["---"] * len(head))]
    for name, p in policies.items():
        row = [NAMES.get(name, name), _pct(p["pretrained"])]
        for r in regimes:
            row += [_pct(p["finetuned"].get(r)), _pct(p["overall"].get(r))]
        lines.append(_row(row))
    return "\n".join(lines)


def continual_table(res: dict[str, Any]) -> str:
    """Forgetting and LIBERO's FWT / NBT / AUC per policy and regime (percent points)."""
    policies = res["policies"]
    regimes = sorted({r for p in policies.values() for r in p["finetuned"]}, key=int, reverse=True)
    head = ["Model", "Pre-trained before fine-tuning", "Forgetting"]
    for r in regimes:
        head += [f"Forgetting ({r})", f"FWT ({r})", f"NBT ({r})", f"AUC ({r})"]
    lines = [_row(head), _row(["---"] * len(head))]
    for name, p in policies.items():
        row = [NAMES.get(name, name), _pct(p["pretrained_before"]), _pct(p["forgetting"])]
        for r in regimes:
            lib = p["libero"][r]
            row += [
                _pct(p["forgetting_by_regime"][r]),
                _pct(lib["fwt"]),
                _pct(lib["nbt"]),
                _pct(lib["auc"]),
            ]
        lines.append(_row(row))
    return "\n".join(lines)


def skill_table(res: dict[str, Any]) -> str:
    """Table 8: one column per skill; pretrained rows (mean ± se over the folds that pretrained
    the skill, after the largest regime) and fine-tuned rows per regime (one model each)."""
    tasks = [t for t in res["tasks"] if any(t in p["per_skill"] for p in res["policies"].values())]
    policies = res["policies"]
    regimes = sorted({r for p in policies.values() for r in p["finetuned"]}, key=int, reverse=True)
    lines = [_row(["Model", *tasks]), _row(["---"] * (len(tasks) + 1))]
    blank = [""] * len(tasks)
    groups = [("pretrained", "before", "Pre-trained (right after pretraining)", True)]
    groups += [
        ("pretrained", r, f"Pre-trained (after fine-tuning, {r} traj.)", True) for r in regimes
    ]
    groups += [("finetuned", r, f"Fine-tuned ({r} traj.)", False) for r in regimes]
    for kind, key, title, with_se in groups:
        lines.append(_row([f"**{title}**", *blank]))
        for name, p in policies.items():
            row = [NAMES.get(name, name)]
            for t in tasks:
                row.append(_pct(p["per_skill"].get(t, {}).get(kind, {}).get(key), with_se))
            lines.append(_row(row))
    return "\n".join(lines)


def markdown(res: dict[str, Any]) -> str:
    """The whole tables.md."""
    folds = sorted({f for p in res["policies"].values() for f in p["folds"]})
    return (
        "\n\n".join(
            [
                f"# Continual-learning benchmark: {res['suite']} ({res['preset']} preset)",
                f"Success rates in percent, mean ± standard error over folds ({', '.join(map(str, folds))}); "
                "'n/a' where a single fold gives no standard error. Pooled rates also give the 95% Wilson "
                "interval over all their episodes [lo, hi] and the number of episodes n. Every evaluation "
                "starts from a layout no demonstration was recorded from.",
                "## Overall (like Table 7)",
                summary_table(res),
                "## Forgetting and LIBERO metrics",
                continual_table(res),
                "## Per skill (like Table 8)",
                skill_table(res),
            ]
        )
        + "\n"
    )


def control_table(runs: dict[str, dict[str, Any]]) -> str:
    """The seed's open question as one table: each policy's Table 7 figures under each control
    mode (`runs`: control mode -> that run's results.json), largest regime of each run."""
    modes = list(runs)
    head = ["Model", "Metric", *modes]
    lines = [_row(head), _row(["---"] * len(head))]
    policies = list(dict.fromkeys(p for res in runs.values() for p in res["policies"]))

    def regime(res: dict[str, Any]) -> str:
        return max((r for p in res["policies"].values() for r in p["finetuned"]), key=int)

    metrics = [
        ("Pre-trained skills", lambda p, r: p["pretrained"]),
        ("Fine-tune skills ({r} traj.)", lambda p, r: p["finetuned"].get(r)),
        ("Overall ({r} traj.)", lambda p, r: p["overall"].get(r)),
        ("Forgetting", lambda p, r: p["forgetting"]),
    ]
    for name in policies:
        for title, pick in metrics:
            row = [NAMES.get(name, name), title.format(r="/".join(regime(runs[m]) for m in modes))]
            for m in modes:
                p = runs[m]["policies"].get(name)
                row.append(_pct(pick(p, regime(runs[m]))) if p else "-")
            lines.append(_row(row))
    return "\n".join(lines)
