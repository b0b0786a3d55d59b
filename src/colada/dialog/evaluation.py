"""Exact-sequence accuracy of a planner on labelled dialogs.

Two labelled sets: dialogs of several turns (data/utterances.yaml, the planners' tests) and the
evaluation set of single utterances (data/planner_eval.yaml plus the Whisper transcripts in
data/planner_asr.yaml), split once into a development and a held-out half by a hash of the text.
A case passes when the plan after its last turn, matched to the case's library, is exactly the
expected sequence: the right skills in the right order, and each step no library skill covers
flagged unknown and holding the expected words ("?drizzle honey" is met by "drizzle some honey
on it": which words a person used for a step the robot lacks is theirs, not the label's).
"""

from __future__ import annotations

import hashlib
import re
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
    kind: str = ""
    text: str = ""

    @property
    def ok(self) -> bool:
        return len(self.expected) == len(self.got) and all(
            label_matches(e, g) for e, g in zip(self.expected, self.got)
        )


def _label_words(label: str) -> set[str]:
    return set(re.findall(r"[a-z0-9]+", label.lower()))


def label_matches(expected: str, got: str) -> bool:
    """A skill label equals; an unknown label "?words" is met by an unknown step holding them."""
    if expected.startswith("?") and got.startswith("?"):
        return _label_words(expected[1:]) <= _label_words(got[1:])
    return expected == got


def unknown_flag_counts(results: Sequence[CaseResult]) -> tuple[int, int, int, int]:
    """(unknown steps flagged, flags that are an expected unknown step, expected, dropped).

    Each expected unknown step pairs with at most one flagged step holding its words; an
    expected one left without a pair is dropped (the person's step vanished or became a skill).
    """
    flagged = right = expected = 0
    for r in results:
        got = [g for g in r.got if g.startswith("?")]
        want = [e for e in r.expected if e.startswith("?")]
        flagged, expected = flagged + len(got), expected + len(want)
        for e in want:
            hit = next((g for g in got if label_matches(e, g)), None)
            if hit is not None:
                got.remove(hit)
                right += 1
    return flagged, right, expected, expected - right


def split_of(text: str) -> str:
    """ "dev" or "heldout": fixed by a hash of the text, so no one chooses a case's half."""
    digest = hashlib.sha256(" ".join(text.lower().split()).encode("utf-8")).hexdigest()
    return "dev" if int(digest[:8], 16) % 2 == 0 else "heldout"


def load_eval_set() -> list[dict[str, Any]]:
    """The planner evaluation set: typed and transcribed utterances, aliases expanded, with
    `split` ("dev" or "heldout"). A transcript's half is that of the sentence that was spoken,
    so two voices saying one sentence never straddle the halves."""
    folder = resources.files("colada.dialog") / "data"
    raw = yaml.safe_load((folder / "planner_eval.yaml").read_text("utf-8"))
    aliases = raw.get("aliases") or {}
    entries = list(raw["cases"])
    asr = folder / "planner_asr.yaml"
    if asr.is_file():
        entries += yaml.safe_load(asr.read_text("utf-8"))["cases"]
    cases = []
    for i, case in enumerate(entries):
        names = aliases.get(case["domain"], {})
        expect = [e if str(e).startswith("?") else names.get(e, e) for e in case["expect"]]
        cases.append(
            {
                "id": f"{case['domain'][0]}{i:03d}",
                "domain": case["domain"],
                "kind": case.get("kind", ""),
                "text": case["text"],
                "turns": [case["text"]],
                "expect": expect,
                "split": split_of(case.get("spoken", case["text"])),
            }
        )
    return cases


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
            CaseResult(
                str(case["id"]),
                tuple(case["expect"]),
                plan_labels(grounder.ground(plan)),
                str(case.get("kind", "")),
                " / ".join(case["turns"]),
            )
        )
    accuracy = sum(r.ok for r in results) / len(results) if results else 0.0
    return accuracy, results
