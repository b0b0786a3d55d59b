"""What a session records, and the clock it keeps.

Times follow the seed's Table 4: *total time* is the whole session, dialog and help included;
*task time* is the time the agent works on its own (executing skills, learning), i.e. the time
the person is free for the distraction task. An *interruption* is a request for the person's
help (do a step, give demonstrations); each one is logged with its start and end for the study
toolkit.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from colada.dialog.utterance import Utterance


class SessionClock:
    """Session time in seconds. Simulated actions advance it by their modelled duration; real
    computation (learning) advances it by its measured wall-clock time."""

    def __init__(self) -> None:
        self.now = 0.0
        self.autonomous = 0.0

    def advance(self, seconds: float, *, autonomous: bool = False) -> float:
        self.now += max(0.0, float(seconds))
        if autonomous:
            self.autonomous += max(0.0, float(seconds))
        return self.now

    def __call__(self) -> float:
        return self.now


@dataclass
class StepOutcome:
    """One plan step: who did it ("robot", "human" or "failed") and whether it succeeded."""

    skill: str
    text: str
    outcome: str
    success: bool
    known: bool
    steps: int = 0
    seconds: float = 0.0
    safety_stop: str | None = None

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class Interruption:
    kind: str  # "do-step" or "demonstrate"
    skill: str
    text: str
    t_start: float
    t_end: float = 0.0

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class SessionRecord:
    """The record of one session; `to_json()` is DESIGN.md's `demo --json` object."""

    agent: str
    domain: str
    scenario: str
    phase: int
    plan: list[str] = field(default_factory=list)
    unknown_skills: list[str] = field(default_factory=list)
    learned_skills: list[str] = field(default_factory=list)
    steps: list[StepOutcome] = field(default_factory=list)
    interruption_events: list[Interruption] = field(default_factory=list)
    transcript: list[Utterance] = field(default_factory=list)
    safety_events: list[dict[str, Any]] = field(default_factory=list)
    total_time_s: float = 0.0
    task_time_s: float = 0.0
    task_success: bool = False
    learning: dict[str, Any] = field(default_factory=dict)

    @property
    def interruptions(self) -> int:
        return len(self.interruption_events)

    def to_json(self) -> dict[str, Any]:
        return {
            "agent": self.agent,
            "domain": self.domain,
            "scenario": self.scenario,
            "phase": self.phase,
            "plan": list(self.plan),
            "unknown_skills": list(self.unknown_skills),
            "learned_skills": list(self.learned_skills),
            "interruptions": self.interruptions,
            "total_time_s": round(self.total_time_s, 2),
            "task_time_s": round(self.task_time_s, 2),
            "task_success": bool(self.task_success),
            "steps": [
                {
                    "skill": s.skill,
                    "outcome": s.outcome,
                    "success": bool(s.success),
                    "text": s.text,
                    "known": s.known,
                    "sim_steps": s.steps,
                    "seconds": round(s.seconds, 2),
                    "safety_stop": s.safety_stop,
                }
                for s in self.steps
            ],
            "interruption_events": [i.to_json() for i in self.interruption_events],
            "transcript": [
                {"speaker": u.speaker, "text": u.text, "t": round(u.t, 2), "kind": u.kind}
                for u in self.transcript
            ],
            "safety_events": list(self.safety_events),
            "learning": dict(self.learning),
        }
