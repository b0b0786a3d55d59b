"""Planning a benchmark run: a suite's folds and the (policy, fold) cells of a preset."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from colada.bench.presets import BenchPreset
from colada.envs import get_suite
from colada.errors import ConfigError

# Suites with more than one action space (EnvOptions.control), their default first.
CONTROLS: dict[str, tuple[str, ...]] = {"kitchen": ("joint", "ee")}


def check_control(suite: str, control: str | None) -> None:
    """ConfigError unless `control` is None or one of the suite's action spaces."""
    if control is None or control in CONTROLS.get(suite, ()):
        return
    if suite not in CONTROLS:
        known = "; ".join(f"{s}: {', '.join(c)}" for s, c in CONTROLS.items())
        raise ConfigError(
            f"suite '{suite}' has one action space; a control mode applies to {known}"
        )
    raise ConfigError(
        f"suite '{suite}' has no control mode '{control}' (known: {', '.join(CONTROLS[suite])})"
    )


def suite_folds(suite: str) -> list[tuple[str, ...]]:
    """The suite's folds; a suite without folds (cw10) gets 5 folds of every 5th task."""
    spec = get_suite(suite)
    if spec.folds:
        return [tuple(f) for f in spec.folds]
    names = spec.task_names
    parts = min(5, len(names))
    return [tuple(names[k::parts]) for k in range(parts)]


@dataclass(frozen=True)
class Cell:
    """One (policy, fold) unit of work and the tasks it trains on."""

    suite: str
    policy: str
    fold: int
    pretrain_tasks: tuple[str, ...]
    held_out: tuple[str, ...]

    @property
    def name(self) -> str:
        return f"{self.policy}_fold{self.fold}"


def plan_cells(suite: str, preset: BenchPreset, policies: Sequence[str]) -> list[Cell]:
    """Every cell of a run, fold-major."""
    for p in policies:
        if p not in preset.recipes:
            raise ConfigError(
                f"unknown policy '{p}' for the benchmark (known: {', '.join(preset.recipes)})"
            )
    check_control(suite, preset.control)
    spec = get_suite(suite)
    folds = suite_folds(suite)
    chosen = preset.folds or tuple(range(1, len(folds) + 1))
    cells = []
    for k in chosen:
        if not 1 <= k <= len(folds):
            raise ConfigError(
                f"suite '{suite}' has folds 1..{len(folds)}, preset '{preset.name}' asks for {k}"
            )
        held = folds[k - 1][: preset.max_heldout_tasks]
        others = [t for t in spec.task_names if t not in folds[k - 1]]
        if preset.max_pretrain_tasks is not None:
            # The shortest episodes first (stable in suite order): the cheapest to roll out.
            others = sorted(others, key=lambda t: spec.task(t).max_steps)[
                : preset.max_pretrain_tasks
            ]
            others = [t for t in spec.task_names if t in others]
        if not others:
            raise ConfigError(f"suite '{suite}' fold {k} leaves no task to pretrain on")
        cells += [Cell(suite, p, k, tuple(others), tuple(held)) for p in policies]
    return cells
