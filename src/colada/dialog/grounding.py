"""From planned steps to skills: each step matched to the robot's library, or flagged unknown.

The domain says what a step *is* (the planner recognized "add tomato"); the library says what
the robot *can do*. A recognized step matches its library skill by embedding similarity, with
the domain's other skills as distractors so that a step the library lacks stays unknown even
when a neighbour is similar ("add tomato" is not "add cheese"). A step outside the domain's
vocabulary ("add mustard") is matched only against skills the domain does not name (skills
learned later), so it is unknown until one is learned.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from colada.dialog.domain import Domain
from colada.dialog.plan import StepIntent
from colada.skills.matching import DEFAULT_THRESHOLD, Embedder, Match, SkillMatcher


@dataclass(frozen=True)
class PlanStep:
    """A plan step ready for an agent: text, library skill (None: unknown) and similarity."""

    text: str
    skill: str | None
    similarity: float
    domain_skill: str | None = None
    slots: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The `plan --json` step: {"text", "skill", "similarity"} (+ "slots")."""
        return {
            "text": self.text,
            "skill": self.skill,
            "similarity": round(float(self.similarity), 4),
            "slots": dict(self.slots),
        }


class PlanGrounder:
    """Matches planned steps to the skills of a library (name -> description)."""

    def __init__(
        self,
        domain: Domain,
        skills: Mapping[str, str],
        threshold: float = DEFAULT_THRESHOLD,
        embedder: Embedder | None = None,
    ):
        self.domain = domain
        self.skills = dict(skills)
        absent = {k: v for k, v in domain.descriptions().items() if k not in self.skills}
        self._known = SkillMatcher(self.skills, threshold, embedder, distractors=absent)
        extra = {k: v for k, v in self.skills.items() if k not in domain.skills}
        self._extra = SkillMatcher(extra, threshold, embedder)

    def ground(self, steps: Sequence[StepIntent]) -> list[PlanStep]:
        """One PlanStep per step, in order."""
        matches: dict[int, Match] = {}
        names = list(self.skills)
        # A recognized step whose skill the library holds under the domain's name is that skill.
        same = [i for i, s in enumerate(steps) if s.domain_skill in self.skills]
        if same:
            sims = self._known.similarities([steps[i].text for i in same])
            for row, i in enumerate(same):
                skill = steps[i].domain_skill
                matches[i] = Match(steps[i].text, skill, float(sims[row, names.index(skill)]))
        inside = [i for i, s in enumerate(steps) if s.domain_skill is not None and i not in matches]
        outside = [i for i, s in enumerate(steps) if s.domain_skill is None]
        for idx, matcher in ((inside, self._known), (outside, self._extra)):
            for i, m in zip(idx, matcher.match([steps[i].text for i in idx])):
                matches[i] = m
        if outside and self.skills:
            # Report how close an unknown step came to the library, for the record.
            best = self._known.similarities([steps[i].text for i in outside]).max(axis=1)
            for i, b in zip(outside, best):
                if matches[i].skill is None:
                    matches[i] = Match(steps[i].text, None, float(b))
        return [
            PlanStep(s.text, matches[i].skill, matches[i].similarity, s.domain_skill, dict(s.slots))
            for i, s in enumerate(steps)
        ]
