"""The simulated participant's mind: how they behave on the distraction task, how a session went
for them, and the questionnaire and ranking answers that follow from it."""

from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Any

from colada.errors import StudyError
from colada.study.questionnaires import (
    DESCRIPTORS,
    GODSPEED,
    NEGATIVE_DESCRIPTORS,
    TLX_KEYS,
    TLX_PAIRS,
)


@dataclass(frozen=True)
class ParticipantModel:
    """How a simulated participant behaves on the distraction task."""

    typing_wpm: float = 35.0
    words_per_email: int = 60
    answer_latency_s: float = 8.0
    walk_back_s: float = 10.0
    break_every_s: float = 1500.0  # mean time on task between breaks
    break_s: float = 60.0
    noise: float = 0.6  # spread of questionnaire answers

    def __post_init__(self) -> None:
        if self.typing_wpm <= 0 or self.words_per_email <= 0:
            raise StudyError("ParticipantModel: typing_wpm and words_per_email must be > 0")
        if (
            min(self.answer_latency_s, self.walk_back_s, self.break_s, self.noise) < 0
            or self.break_every_s <= 0
        ):
            raise StudyError("ParticipantModel: latencies, break lengths and noise must be >= 0")


DEFAULT_PARTICIPANT = ParticipantModel()


def opinion(record: dict[str, Any]) -> float:
    """How well a session went for the participant, in about -1..+1.

    Success matters most; being asked (knowing the robot knows what it cannot do) helps; time
    spent helping costs.
    """
    total = float(record["total_time_s"]) or 1.0
    burden = sum(e["t_end"] - e["t_start"] for e in record["interruption_events"]) / total
    asked = 1.0 if record["interruption_events"] or record.get("learned_skills") else 0.0
    return (0.7 if record["task_success"] else -0.8) + 0.25 * asked - 0.5 * burden


def questionnaire_answers(
    u: float, burden: float, rng: random.Random, noise: float
) -> dict[str, dict[str, Any]]:
    """NASA-TLX, SUS and Godspeed responses of a participant whose opinion is `u`."""

    def likert(mean: float) -> int:
        return int(min(5, max(1, round(mean + rng.gauss(0, noise)))))

    def rating(mean: float) -> float:
        return float(min(100, max(0, 5 * round((mean + rng.gauss(0, 12 * noise)) / 5))))

    tlx: dict[str, Any] = {
        "mental": rating(45 - 15 * u + 30 * burden),
        "physical": rating(20 + 60 * burden),
        "temporal": rating(40 + 20 * burden),
        "performance": rating(35 - 20 * u),
        "effort": rating(40 - 10 * u + 40 * burden),
        "frustration": rating(30 - 25 * u),
    }
    # Pairwise choices from a noisy ordering of the ratings: a consistent tournament.
    order = {k: tlx[k] + rng.gauss(0, 10) for k in TLX_KEYS}
    tlx["pairs"] = {f"{a}|{b}": (a if order[a] >= order[b] else b) for a, b in TLX_PAIRS}
    sus = {f"q{i}": likert(3 + 1.6 * u if i % 2 else 3 - 1.6 * u) for i in range(1, 11)}
    godspeed = {
        f"{name}_{i + 1}": likert(3 + 1.2 * u + (0.3 if name == "likeability" else 0.0))
        for name, items in GODSPEED
        for i in range(len(items))
    }
    return {"nasa_tlx": tlx, "sus": sus, "godspeed": godspeed}


def ranking_answers(opinions: dict[str, float], rng: random.Random) -> dict[str, dict[str, int]]:
    """Rank the agents on each descriptor by noisy opinion (best first; reversed for negatives)."""
    out = {}
    for d in DESCRIPTORS:
        noisy = {a: u + rng.gauss(0, 0.25) for a, u in opinions.items()}
        best_first = sorted(noisy, key=noisy.get, reverse=d not in NEGATIVE_DESCRIPTORS)  # type: ignore[arg-type]
        out[d] = {a: r + 1 for r, a in enumerate(best_first)}
    return out
