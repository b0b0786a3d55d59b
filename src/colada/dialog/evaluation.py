"""Exact-sequence accuracy of a planner on labelled dialogs (data/utterances.yaml).

A case passes when the plan after its last turn, matched to the case's library, is exactly the
expected sequence: the right skills in the right order, and each step no library skill covers
flagged unknown with the expected text.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from colada.dialog.domain import Domain, load_domain
from colada.dialog.grounding import PlanGrounder, PlanStep
from colada.dialog.plan import PLAN, Planner, StepIntent
from colada.errors import ConfigError


@dataclass(frozen=True)
class CaseResult:
    """One labelled dialog: what was expected, what came out."""

    id: str
    expected: tuple[str, ...]
    got: tuple[str, ...]

    @property
    def ok(self) -> bool:
        return self.expected == self.got


def load_cases(path: str | Path | None = None, heldout: bool = False) -> list[dict[str, Any]]:
    """The labelled dialogs: the shipped set, its held-out part (`heldout`), or the file `path`."""
    if path is None:
        where = "utterances_heldout.yaml" if heldout else "utterances.yaml"
        text = (resources.files("colada.dialog") / "data" / where).read_text("utf-8")
    else:
        text, where = Path(path).read_text("utf-8"), str(path)
    raw = yaml.safe_load(text) or {}
    cases = raw.get("cases")
    if not isinstance(cases, list):
        raise ConfigError(f"{where}: expected a 'cases' list")
    for i, case in enumerate(cases):
        for key in ("id", "domain", "turns", "expect"):
            if key not in case:
                raise ConfigError(f"{where} cases[{i}]: missing field '{key}'")
    return cases


def plan_labels(steps: Sequence[PlanStep]) -> tuple[str, ...]:
    """A plan as labels: skill names, "?<text>" for unknown steps."""
    return tuple(s.skill if s.skill is not None else "?" + s.text for s in steps)


def library_of(domain: Domain, spec: Any) -> dict[str, str]:
    """A case's library: all domain skills, a list of them, or a name -> description mapping."""
    if spec is None:
        return domain.descriptions()
    if isinstance(spec, Mapping):
        return {str(k): str(v) for k, v in spec.items()}
    return {name: domain.descriptions()[name] for name in spec}


def run_dialog(planner: Planner, turns: Sequence[str]) -> list[StepIntent]:
    """The plan after feeding `turns` to `planner` one at a time."""
    plan: list[StepIntent] = []
    history: list[tuple[str, str]] = []
    for turn in turns:
        result = planner.interpret(turn, plan, history)
        history.append(("user", turn))
        if result.act == PLAN:
            plan = list(result.steps)
    return plan


def evaluate(
    cases: Sequence[Mapping[str, Any]],
    make_planner: Callable[[Domain], Planner],
    threshold: float | None = None,
) -> tuple[float, list[CaseResult]]:
    """(accuracy, per-case results) of the planner `make_planner(domain)` builds."""
    results = []
    planners: dict[str, Planner] = {}
    grounders: dict[tuple, PlanGrounder] = {}
    for case in cases:
        domain = load_domain(case["domain"])
        if domain.name not in planners:
            planners[domain.name] = make_planner(domain)
        plan = run_dialog(planners[domain.name], case["turns"])
        library = library_of(domain, case.get("library"))
        key = (domain.name, tuple(sorted(library.items())))
        if key not in grounders:
            kwargs = {} if threshold is None else {"threshold": threshold}
            grounders[key] = PlanGrounder(domain, library, **kwargs)
        grounder = grounders[key]
        results.append(
            CaseResult(str(case["id"]), tuple(case["expect"]), plan_labels(grounder.ground(plan)))
        )
    accuracy = sum(r.ok for r in results) / len(results) if results else 0.0
    return accuracy, results
