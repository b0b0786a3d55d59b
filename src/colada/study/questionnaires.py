"""Post-session questionnaires and their scoring rules.

- NASA-TLX: six 0-100 subscales; raw TLX is their mean; weighted TLX is sum(w_i r_i) / 15,
  where w_i counts how often subscale i won the 15 pairwise comparisons.
- SUS: ten 1-5 items; 0-100 score = 2.5 * (sum(odd - 1) + sum(5 - even)); the centred score
  sum(odd - 3) + sum(3 - even) lies in -20..+20, the range the seed's SUS values fit.
- Godspeed: 5-point semantic differentials; a subscale is the mean of its items (the sum is
  reported beside it, the form the seed's Table 5 values appear to take).
- Comparative ranking: each of seven descriptors ranks the three agents 1 (most) to 3 (least);
  an agent scores (2 - rank) on a positive descriptor and (rank - 2) on a negative one, so its
  comparative score lies in -7..+7 and the three scores of one participant sum to zero.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

from colada.errors import StudyError

TLX_SCALES: tuple[tuple[str, str, str], ...] = (
    ("mental", "Mental Demand", "How mentally demanding was the task?"),
    ("physical", "Physical Demand", "How physically demanding was the task?"),
    ("temporal", "Temporal Demand", "How hurried or rushed was the pace of the task?"),
    (
        "performance",
        "Performance",
        "How successful were you in accomplishing what you were asked to do? (0 = perfect, 100 = failure)",
    ),
    ("effort", "Effort", "How hard did you have to work to accomplish your level of performance?"),
    (
        "frustration",
        "Frustration",
        "How insecure, discouraged, irritated, stressed and annoyed were you?",
    ),
)
TLX_KEYS = tuple(k for k, _, _ in TLX_SCALES)
TLX_PAIRS: tuple[tuple[str, str], ...] = tuple(itertools.combinations(TLX_KEYS, 2))

SUS_ITEMS: tuple[str, ...] = (
    "I think that I would like to use this system frequently.",
    "I found the system unnecessarily complex.",
    "I thought the system was easy to use.",
    "I think that I would need the support of a technical person to be able to use this system.",
    "I found the various functions in this system were well integrated.",
    "I thought there was too much inconsistency in this system.",
    "I would imagine that most people would learn to use this system very quickly.",
    "I found the system very cumbersome to use.",
    "I felt very confident using the system.",
    "I needed to learn a lot of things before I could get going with this system.",
)

# (subscale, [(left anchor = 1, right anchor = 5), ...]) after Bartneck et al. (2009).
GODSPEED: tuple[tuple[str, tuple[tuple[str, str], ...]], ...] = (
    (
        "anthropomorphism",
        (
            ("Fake", "Natural"),
            ("Machinelike", "Humanlike"),
            ("Unconscious", "Conscious"),
            ("Artificial", "Lifelike"),
            ("Moving rigidly", "Moving elegantly"),
        ),
    ),
    (
        "animacy",
        (
            ("Dead", "Alive"),
            ("Stagnant", "Lively"),
            ("Mechanical", "Organic"),
            ("Artificial", "Lifelike"),
            ("Inert", "Interactive"),
            ("Apathetic", "Responsive"),
        ),
    ),
    (
        "likeability",
        (
            ("Dislike", "Like"),
            ("Unfriendly", "Friendly"),
            ("Unkind", "Kind"),
            ("Unpleasant", "Pleasant"),
            ("Awful", "Nice"),
        ),
    ),
    (
        "perceived_intelligence",
        (
            ("Incompetent", "Competent"),
            ("Ignorant", "Knowledgeable"),
            ("Irresponsible", "Responsible"),
            ("Unintelligent", "Intelligent"),
            ("Foolish", "Sensible"),
        ),
    ),
    (
        "perceived_safety",
        (("Anxious", "Relaxed"), ("Agitated", "Calm"), ("Quiescent", "Surprised")),
    ),
)
GODSPEED_SUBSCALES = tuple(name for name, _ in GODSPEED)

POSITIVE_DESCRIPTORS = ("helpful", "useful", "efficient", "competent")
NEGATIVE_DESCRIPTORS = ("uncooperative", "inefficient", "incompetent")
DESCRIPTORS = POSITIVE_DESCRIPTORS + NEGATIVE_DESCRIPTORS

INSTRUMENTS = ("nasa_tlx", "sus", "godspeed", "ranking")


def godspeed_item_keys() -> list[str]:
    """Response keys of the Godspeed form, e.g. `animacy_3` (1-based within its subscale)."""
    return [f"{name}_{i + 1}" for name, items in GODSPEED for i in range(len(items))]


def _number(responses: dict[str, Any], key: str, lo: float, hi: float, instrument: str) -> float:
    if key not in responses:
        raise StudyError(f"{instrument}: missing item {key!r}")
    value = responses[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise StudyError(
            f"{instrument}: item {key!r} is {value!r}, expected a number {lo:g}-{hi:g}"
        )
    if not lo <= value <= hi:
        raise StudyError(f"{instrument}: item {key!r} is {value!r}, expected {lo:g}-{hi:g}")
    return float(value)


def _likert(responses: dict[str, Any], key: str, instrument: str) -> int:
    value = _number(responses, key, 1, 5, instrument)
    if value != int(value):
        raise StudyError(f"{instrument}: item {key!r} is {value!r}, expected an integer 1-5")
    return int(value)


def _no_extra(responses: dict[str, Any], allowed: set[str], instrument: str) -> None:
    extra = sorted(set(responses) - allowed)
    if extra:
        raise StudyError(f"{instrument}: unexpected items {', '.join(map(repr, extra))}")


def score_nasa_tlx(responses: dict[str, Any]) -> dict[str, float]:
    """`responses`: one 0-100 rating per subscale key, and `pairs`: the 15 winners.

    `pairs` maps "a|b" (each of `TLX_PAIRS`) to the key chosen as the larger contributor.
    """
    _no_extra(responses, {*TLX_KEYS, "pairs"}, "nasa_tlx")
    ratings = {k: _number(responses, k, 0, 100, "nasa_tlx") for k in TLX_KEYS}
    pairs = responses.get("pairs")
    if not isinstance(pairs, dict):
        raise StudyError("nasa_tlx: 'pairs' must map 'a|b' to the chosen subscale for all 15 pairs")
    expected = {f"{a}|{b}" for a, b in TLX_PAIRS}
    if set(pairs) != expected:
        raise StudyError(f"nasa_tlx: 'pairs' has {len(pairs)} keys, expected the 15 'a|b' pairs")
    weights = dict.fromkeys(TLX_KEYS, 0)
    for key, winner in pairs.items():
        if winner not in key.split("|"):
            raise StudyError(f"nasa_tlx: pair {key!r} chose {winner!r}, expected one of the two")
        weights[winner] += 1
    scores: dict[str, float] = {f"{k}": ratings[k] for k in TLX_KEYS}
    scores.update({f"weight_{k}": float(w) for k, w in weights.items()})
    scores["raw"] = sum(ratings.values()) / len(ratings)
    scores["weighted"] = sum(weights[k] * ratings[k] for k in TLX_KEYS) / len(TLX_PAIRS)
    return scores


def score_sus(responses: dict[str, Any]) -> dict[str, float]:
    """`responses`: items `q1`..`q10`, each 1-5."""
    keys = [f"q{i}" for i in range(1, 11)]
    _no_extra(responses, set(keys), "sus")
    items = [_likert(responses, k, "sus") for k in keys]
    odd = sum(x - 1 for x in items[0::2])
    even = sum(5 - x for x in items[1::2])
    return {"sus": 2.5 * (odd + even), "sus_centred": float(odd + even - 20)}


def score_godspeed(responses: dict[str, Any]) -> dict[str, float]:
    """`responses`: items `<subscale>_<i>`, each 1-5 (left anchor 1, right anchor 5)."""
    _no_extra(responses, set(godspeed_item_keys()), "godspeed")
    scores: dict[str, float] = {}
    for name, items in GODSPEED:
        values = [_likert(responses, f"{name}_{i + 1}", "godspeed") for i in range(len(items))]
        scores[name] = sum(values) / len(values)
        scores[f"{name}_sum"] = float(sum(values))
    return scores


def score_ranking(responses: dict[str, Any], agents: tuple[str, ...]) -> dict[str, float]:
    """`responses`: for each descriptor, a map agent -> rank (a permutation of 1..len(agents)).

    Returns `comparative_<agent>` for each agent.
    """
    _no_extra(responses, set(DESCRIPTORS), "ranking")
    middle = (len(agents) + 1) / 2
    totals = dict.fromkeys(agents, 0.0)
    for descriptor in DESCRIPTORS:
        ranks = responses.get(descriptor)
        if not isinstance(ranks, dict) or set(ranks) != set(agents):
            raise StudyError(f"ranking: {descriptor!r} must rank exactly {', '.join(agents)}")
        values = list(ranks.values())
        # type() is int: True and 2.0 compare equal to ranks but are not answers to this form
        if any(type(v) is not int for v in values) or sorted(values) != list(
            range(1, len(agents) + 1)
        ):
            raise StudyError(
                f"ranking: {descriptor!r} ranks {values}, expected a permutation of 1..{len(agents)}"
            )
        sign = 1.0 if descriptor in POSITIVE_DESCRIPTORS else -1.0
        for agent, rank in ranks.items():
            totals[agent] += sign * (middle - rank)
    return {f"comparative_{a}": v for a, v in totals.items()}


def score(
    instrument: str, responses: dict[str, Any], agents: tuple[str, ...] = ()
) -> dict[str, float]:
    """Score one filled instrument; raises StudyError naming the bad item."""
    if instrument == "nasa_tlx":
        return score_nasa_tlx(responses)
    if instrument == "sus":
        return score_sus(responses)
    if instrument == "godspeed":
        return score_godspeed(responses)
    if instrument == "ranking":
        return score_ranking(responses, agents)
    raise StudyError(f"questionnaire {instrument!r}: expected one of {', '.join(INSTRUMENTS)}")
