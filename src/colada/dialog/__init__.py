"""Dialog: from what a person says to a confirmed plan of skills, and the robot's help dialogs.

from colada.dialog import DialogManager, make_planner
dm = DialogManager("kitchen", skills=library_skills)    # name -> description
dm.start(); dm.hear("bread, ham, mustard, bread"); dm.hear("yes")
dm.plan      # [PlanStep(text, skill or None, similarity, ...)], confirmed when dm.confirmed
"""

from __future__ import annotations

from colada.dialog.domain import Domain, Slot, SlotValidator, available_domains, load_domain
from colada.dialog.grounding import PlanGrounder, PlanStep
from colada.dialog.help import (
    ask_for_demonstrations,
    ask_person_to_do,
    demonstration_prompt,
    demonstration_received,
    interpret_reply,
    learning_progress,
    listening_cue,
    report_failure,
    report_progress,
    report_safety_stop,
)
from colada.dialog.manager import DialogManager
from colada.dialog.plan import Interpretation, Planner, StepIntent
from colada.dialog.rules import RulesPlanner
from colada.dialog.utterance import Utterance
from colada.errors import UnknownNameError

PLANNERS = ("rules", "openai")


def make_planner(name: str, domain: Domain, llm_config=None) -> Planner:
    """A planner backend by name: "rules" (offline default) or "openai" (needs a server)."""
    if name == "rules":
        return RulesPlanner(domain)
    if name == "openai":
        from colada.dialog.llm import LLMConfig, OpenAIPlanner

        return OpenAIPlanner(domain, llm_config if llm_config is not None else LLMConfig.from_env())
    raise UnknownNameError(f"unknown planner {name!r}: expected one of {', '.join(PLANNERS)}")


__all__ = [
    "PLANNERS",
    "DialogManager",
    "Domain",
    "Interpretation",
    "PlanGrounder",
    "PlanStep",
    "Planner",
    "RulesPlanner",
    "Slot",
    "SlotValidator",
    "StepIntent",
    "Utterance",
    "ask_for_demonstrations",
    "ask_person_to_do",
    "available_domains",
    "demonstration_prompt",
    "demonstration_received",
    "interpret_reply",
    "learning_progress",
    "listening_cue",
    "load_domain",
    "make_planner",
    "report_failure",
    "report_progress",
    "report_safety_stop",
]
