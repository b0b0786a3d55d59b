"""Scenarios for sessions: what the person wants, how they say it, which skills are new.

A scenario names a sandwich of the kitchen, the person's opening request and any corrections
they make after the robot reads the plan back. `unknown` are the skills the robot's pretrained
library lacks, so the agents must handle them (COLADA learns them).
"""

from __future__ import annotations

from dataclasses import dataclass

from colada.errors import UnknownNameError


@dataclass(frozen=True)
class Scenario:
    name: str
    domain: str
    sandwich: str
    request: str
    corrections: tuple[str, ...] = ()
    unknown: tuple[str, ...] = ()
    description: str = ""


SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(
            name="ham-and-cheese",
            domain="kitchen",
            sandwich="ham-and-cheese",
            request=(
                "Could you make me a ham and cheese sandwich? Put a slice of bread on the plate, "
                "spread some butter on it, then add the ham, then the cheese, then put another "
                "slice of bread on top and cut it in half."
            ),
            unknown=("spread-butter",),
            description="the study's first sandwich; the robot has never spread butter",
        ),
        Scenario(
            name="veggie",
            domain="kitchen",
            sandwich="veggie",
            request="I'd like a veggie sandwich: bread first, then tomato, lettuce and cheese, and another slice of bread on top.",
            corrections=("No, the lettuce goes before the tomato.",),
            unknown=("add-tomato",),
            description="a correction during the dialog; the robot has never handled tomato",
        ),
    )
}

# Skills the demo's pretrained library leaves out: every scenario's unknown skills.
DEMO_UNKNOWN = tuple(sorted({s for sc in SCENARIOS.values() for s in sc.unknown}))
# `colada demo`'s scenario: the robot is taught "add tomato". On unseen layouts the learned skill
# succeeds 0.40 and the veggie sandwich made in sessions does not succeed yet (docs/kitchen.md,
# benchmarks/bench_kitchen_skills.py).
DEFAULT_SCENARIO = "veggie"


def get_scenario(name: str) -> Scenario:
    if name not in SCENARIOS:
        raise UnknownNameError(f"unknown scenario '{name}' (known: {', '.join(SCENARIOS)})")
    return SCENARIOS[name]
