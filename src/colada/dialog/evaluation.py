"""Exact-sequence accuracy of a planner on labelled dialogs.

Two labelled sets: dialogs of several turns (data/utterances.yaml, the planners' tests) and the
evaluation set of single utterances (data/planner_eval.yaml plus the Whisper transcripts in
data/planner_asr.yaml), split once into a development and a held-out half by a hash of the text.
A case passes when the plan after its last turn, matched to the case's library, is exactly the
expected sequence: the right skills in the right order, and each step no library skill covers
flagged unknown and holding the expected words ("?drizzle honey" is met by "drizzle some honey
on it": which words a person used for a step the robot lacks is theirs, not the label's).

A step the robot is unsure of carries a `candidate` skill, and the dialog asks about it ("When
you said "add nant cheese", do you mean add cheese?") before it reads the plan back. The
strict figures take the plan as planned, each such step an unknown one; `answered` is the plan
after a truthful person answered each question (`answer_questions`), which is the plan the
robot goes on with: the steps it still flags unknown are the ones it will ask to be taught.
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
from colada.dialog.steps import word_stem
from colada.errors import ConfigError


@dataclass(frozen=True)
class CaseResult:
    """One labelled dialog: what was expected, what came out."""

    id: str
    expected: tuple[str, ...]
    got: tuple[str, ...]
    kind: str = ""
    text: str = ""
    answered: tuple[str, ...] = ()  # the plan after the robot's questions were answered
    asked: int = 0  # questions "do you mean <skill>?" the robot asked
    yes: int = 0  # of them, answered yes

    @property
    def ok(self) -> bool:
        return _same(self.expected, self.got)

    @property
    def ok_answered(self) -> bool:
        return _same(self.expected, self.answered)


def _same(expected: Sequence[str], got: Sequence[str]) -> bool:
    return len(expected) == len(got) and all(label_matches(e, g) for e, g in zip(expected, got))


def _label_words(label: str, inflections: bool = False) -> set[str]:
    words = re.findall(r"[a-z0-9]+", label.lower())
    return {word_stem(w) for w in words} if inflections else set(words)


def label_matches(expected: str, got: str, inflections: bool = False) -> bool:
    """A skill label equals; an unknown label "?words" is met by an unknown step holding them
    (`inflections`: in any inflection, "?toasted" by "toast the whole thing")."""
    if expected.startswith("?") and got.startswith("?"):
        return _label_words(expected[1:], inflections) <= _label_words(got[1:], inflections)
    return expected == got


def unknown_flag_counts(
    results: Sequence[CaseResult], answered: bool = False, inflections: bool = False
) -> tuple[int, int, int, int]:
    """(unknown steps flagged, flags that are an expected unknown step, expected, dropped).

    Each expected unknown step pairs with at most one flagged step holding its words; an
    expected one left without a pair is dropped (the person's step vanished or became a skill).
    `answered`: count the plans after the robot's questions were answered (CaseResult.answered).
    `inflections`: a step's words may differ from the label's by inflection (the planner says
    "I want it toasted" as "toast it"); the exact-sequence figures never use it.
    """
    flagged = right = expected = 0
    for r in results:
        got = [g for g in (r.answered if answered else r.got) if g.startswith("?")]
        want = [e for e in r.expected if e.startswith("?")]
        flagged, expected = flagged + len(got), expected + len(want)
        for e in want:
            hit = next((g for g in got if label_matches(e, g, inflections)), None)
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
    `split` ("dev" or "heldout") and `batch` (the batch a case was written in; 0 for those
    written before batches were numbered). A transcript's half is that of the sentence that
    was spoken, so two voices saying one sentence never straddle the halves."""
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
                "batch": int(case.get("batch", 0)),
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


def answer_questions(
    expected: Sequence[str], steps: Sequence[PlanStep]
) -> tuple[tuple[str, ...], int, int]:
    """(labels after answering, questions asked, answered yes): a truthful person's answers.

    The robot asks "do you mean <candidate>?" about each step that carries a candidate, in plan
    order. The person says yes when they meant that skill and the plan still lacks it (the
    expected sequence holds it more often than the plan does) and the step is not one of the
    unknown steps they did mean ("add bacon" is bacon, whatever it is close to); else no, and
    the step stays unknown, as in the dialog (DialogManager._answer_candidate).
    """
    labels = list(plan_labels(steps))
    wanted = [e for e in expected if e.startswith("?")]
    asked = yes = 0
    for i, step in enumerate(steps):
        if step.skill is not None or step.candidate is None:
            continue
        asked += 1
        meant_unknown = any(label_matches(e, labels[i]) for e in wanted)
        if not meant_unknown and list(expected).count(step.candidate) > labels.count(
            step.candidate
        ):
            labels[i] = step.candidate
            yes += 1
    return tuple(labels), asked, yes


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
        grounded = grounders[key].ground(plan)
        answered, asked, yes = answer_questions(case["expect"], grounded)
        results.append(
            CaseResult(
                str(case["id"]),
                tuple(case["expect"]),
                plan_labels(grounded),
                str(case.get("kind", "")),
                " / ".join(case["turns"]),
                answered,
                asked,
                yes,
            )
        )
    accuracy = sum(r.ok for r in results) / len(results) if results else 0.0
    return accuracy, results
