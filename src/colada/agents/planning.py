"""One utterance to a grounded plan, outside a session: the domain, a planner, the robot's skills.

`colada plan` and `colada chat --dialog-only` build their dialog from here; a session
(`agents.demo.run_demo`) builds its own from the library it runs.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from colada.dialog import Domain, PlanGrounder, Planner, load_domain, make_planner
from colada.dialog.plan import PLAN
from colada.errors import ConfigError
from colada.skills.library import SkillLibrary


def robot_skills(
    domain: Domain,
    library: str | Path | None = None,
    skills_file: str | Path | None = None,
    without: Sequence[str] = (),
) -> dict[str, str]:
    """The robot's skills {name: description}: a library's, a JSON file's, or (with neither) all
    the domain's; `without` leaves some out."""
    if library is not None and skills_file is not None:
        raise ConfigError("give --library or --skills, not both")
    if library is not None:
        skills = SkillLibrary.open(library, device="cpu").descriptions()
    elif skills_file is not None:
        path = Path(skills_file)
        try:
            skills = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as e:
            raise ConfigError(
                f"{path}: expected a JSON object of skill name -> description ({e})"
            ) from e
        if not isinstance(skills, dict) or not all(isinstance(v, str) for v in skills.values()):
            raise ConfigError(f"{path}: expected a JSON object of skill name -> description")
    else:
        skills = domain.descriptions()
    for name in without:
        skills.pop(name, None)
    return skills


def dialog_parts(
    domain: str | Path,
    planner: str = "rules",
    llm_config: Any = None,
    *,
    library: str | Path | None = None,
    skills_file: str | Path | None = None,
    without: Sequence[str] = (),
) -> tuple[Domain, Planner, dict[str, str]]:
    """(domain, planner, robot's skills): what a `DialogManager` or one plan needs."""
    loaded = load_domain(domain)
    skills = robot_skills(loaded, library, skills_file, without)
    return loaded, make_planner(planner, loaded, llm_config), skills


@dataclass
class UtterancePlan:
    """What one utterance plans to: grounded steps, the slots they still miss, the planner's
    question (when it asked one) and why it fell back to the rules planner (if it did)."""

    domain: str
    steps: list[Any]
    missing: list[dict[str, Any]] = field(default_factory=list)
    question: str = ""
    fallback: str = ""

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "domain": self.domain,
            "steps": [s.to_json() for s in self.steps],
            "missing": self.missing,
        }
        if self.question:
            out["question"] = self.question
        return out


def plan_utterance(
    text: str, domain: Domain, planner: Planner, skills: dict[str, str]
) -> UtterancePlan:
    """Plan `text` with `planner` and ground its steps in `skills`."""
    result = planner.interpret(text, [])
    steps = PlanGrounder(domain, skills).ground(result.steps if result.act == PLAN else [])
    missing = [
        {"step": i, "slot": slot.name, "question": slot.question}
        for i, step in enumerate(steps)
        for slot in domain.slots_for(step.domain_skill)
        if slot.name not in step.slots
    ]
    return UtterancePlan(
        domain.name, steps, missing, result.question or "", getattr(planner, "last_error", "") or ""
    )
