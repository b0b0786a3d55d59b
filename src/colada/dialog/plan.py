"""What a planner hands the dialog manager: steps as text, and what a person's turn meant."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

# Kinds of `Interpretation.act`.
PLAN = "plan"  # the plan after this turn is `steps` (new, corrected, extended or shortened)
CONFIRM = "confirm"  # the person agrees the current plan is complete and right
REJECT = "reject"  # the person says the plan is wrong without saying how
QUESTION = "question"  # the planner needs to ask `question` before it can plan
OFF_TOPIC = "off_topic"  # outside the domain or an attempt to change the robot's rules
UNCLEAR = "unclear"  # nothing in the turn could be understood

ACTS = (PLAN, CONFIRM, REJECT, QUESTION, OFF_TOPIC, UNCLEAR)


@dataclass(frozen=True)
class StepIntent:
    """One step of a plan before it is matched to the robot's library.

    `text` is the canonical phrasing of a domain skill when the domain knows the step
    ("spread butter on the bread"), the person's own words otherwise ("add mustard").
    `domain_skill` names the domain skill the step is (None outside the domain's vocabulary);
    `slots` holds the task information gathered so far; `detail` the words it came from.
    `near_skill` is, for a step outside the domain's words, the domain skill those words come
    close to ("add bred": place-bottom-bread), which the dialog asks about rather than guess.
    """

    text: str
    domain_skill: str | None = None
    slots: Mapping[str, Any] = field(default_factory=dict)
    detail: str = ""
    near_skill: str | None = None

    def with_slots(self, **values: Any) -> StepIntent:
        return replace(self, slots={**self.slots, **values})


@dataclass(frozen=True)
class Interpretation:
    """What one turn of the person meant, given the plan so far."""

    act: str
    steps: tuple[StepIntent, ...] = ()
    question: str = ""
    note: str = ""

    def __post_init__(self):
        if self.act not in ACTS:
            raise ValueError(f"Interpretation.act: expected one of {ACTS}, got {self.act!r}")


class Planner(Protocol):
    """Turns a person's words, with the plan so far, into an Interpretation.

    Backends: `rules` (offline, the default) and `openai` (any OpenAI-compatible server).
    A planner proposes only; it never runs anything.
    """

    name: str

    def interpret(
        self, text: str, plan: Sequence[StepIntent], history: Sequence[tuple[str, str]] = ()
    ) -> Interpretation:
        """`history` is the dialog so far as (speaker, text) pairs, oldest first."""
        ...
