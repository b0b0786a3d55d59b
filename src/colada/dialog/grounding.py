"""From planned steps to skills: each step matched to the robot's library, or flagged unknown.

The domain says what a step *is* (the planner recognized "add tomato"); the library says what
the robot *can do*. A recognized step matches its library skill by embedding similarity, with
the domain's other skills as distractors so that a step the library lacks stays unknown even
when a neighbour is similar ("add tomato" is not "add cheese"). A step outside the domain's
vocabulary ("add mustard") is matched only against skills the domain does not name (skills
learned later), so it is unknown until one is learned. When such a step still comes close to a
library skill (at least ASK_THRESHOLD: "add nant cheese", a speech-recognition slip, is 0.72
from "add cheese"), or when the planner found its words close to a domain skill's
(`StepIntent.near_skill`: "add bred" sounds like the bread), the step carries that skill as a
`candidate`, and the dialog asks "Do you mean add cheese?" instead of guessing either way.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from colada.dialog.domain import Domain
from colada.dialog.plan import StepIntent
from colada.skills.matching import DEFAULT_THRESHOLD, Embedder, Match, SkillMatcher

# Below this an unknown step is plainly unknown; from here up to a match, ask. Set on the dev
# half of the planner evaluation set (benchmarks/bench_planner.py): true unknown steps lie at
# 0.39-0.57 ("add bacon" 0.57), misheard or odd known ones at 0.66-0.75.
ASK_THRESHOLD = 0.6


@dataclass(frozen=True)
class PlanStep:
    """A plan step ready for an agent: text, library skill (None: unknown) and similarity."""

    text: str
    skill: str | None
    similarity: float
    domain_skill: str | None = None
    slots: Mapping[str, Any] = field(default_factory=dict)
    candidate: str | None = None  # an unknown step's near library skill, to ask about

    def to_json(self) -> dict[str, Any]:
        """The `plan --json` step: {"text", "skill", "similarity"} (+ "slots", "candidate":
        the skill the robot would ask about for an unknown step, or null)."""
        return {
            "text": self.text,
            "skill": self.skill,
            "similarity": round(float(self.similarity), 4),
            "slots": dict(self.slots),
            "candidate": self.candidate,
        }


class PlanGrounder:
    """Matches planned steps to the skills of a library (name -> description)."""

    def __init__(
        self,
        domain: Domain,
        skills: Mapping[str, str],
        threshold: float = DEFAULT_THRESHOLD,
        embedder: Embedder | None = None,
        ask_threshold: float = ASK_THRESHOLD,
    ):
        self.domain = domain
        self.ask_threshold = float(ask_threshold)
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
        # A step whose words come close to a domain skill's (a misheard "bred") asks about it.
        candidates = {
            i: steps[i].near_skill
            for i in outside
            if steps[i].near_skill in self.skills and matches[i].skill is None
        }
        if outside and self.skills:
            # Report how close an unknown step came to the library, and ask when it is close.
            sims = self._known.similarities([steps[i].text for i in outside])
            for row, i in enumerate(outside):
                j = int(sims[row].argmax())
                if matches[i].skill is None:
                    matches[i] = Match(steps[i].text, None, float(sims[row, j]))
                    if sims[row, j] >= self.ask_threshold and i not in candidates:
                        candidates[i] = names[j]
        return [
            PlanStep(
                s.text,
                matches[i].skill,
                matches[i].similarity,
                s.domain_skill,
                dict(s.slots),
                candidates.get(i),
            )
            for i, s in enumerate(steps)
        ]
