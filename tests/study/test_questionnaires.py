"""Scoring rules checked against worked examples."""

from __future__ import annotations

import pytest

from colada.errors import StudyError
from colada.study.questionnaires import (
    GODSPEED,
    TLX_PAIRS,
    godspeed_item_keys,
    score_godspeed,
    score_nasa_tlx,
    score_ranking,
    score_sus,
)

AGENTS = ("colada", "inverse-semantics", "inarticulate")


def sus(items: list[int]) -> dict[str, int]:
    return {f"q{i + 1}": v for i, v in enumerate(items)}


@pytest.mark.parametrize(
    ("items", "score100", "centred"),
    [
        ([3] * 10, 50.0, 0.0),  # neutral everywhere
        ([5, 1] * 5, 100.0, 20.0),  # best possible
        ([1, 5] * 5, 0.0, -20.0),  # worst possible
        ([4, 2] * 5, 75.0, 10.0),  # (3*5 + 3*5) * 2.5
        ([5, 2, 4, 1, 4, 2, 5, 1, 4, 2], 85.0, 14.0),  # odd 4+3+3+4+3=17, even 3+4+3+4+3=17
    ],
)
def test_sus_worked_examples(items: list[int], score100: float, centred: float) -> None:
    s = score_sus(sus(items))
    assert s["sus"] == score100
    assert s["sus_centred"] == centred
    assert s["sus_centred"] == s["sus"] / 2.5 - 20


def test_sus_rejects_bad_items() -> None:
    with pytest.raises(StudyError, match="q10"):
        score_sus(sus([3] * 9))
    with pytest.raises(StudyError, match="q3"):
        score_sus(sus([3, 3, 6, 3, 3, 3, 3, 3, 3, 3]))
    with pytest.raises(StudyError, match="integer"):
        score_sus({**sus([3] * 10), "q1": 2.5})


def test_nasa_tlx_raw_and_weighted() -> None:
    ratings = {
        "mental": 70,
        "physical": 20,
        "temporal": 50,
        "performance": 30,
        "effort": 60,
        "frustration": 40,
    }
    # A transitive tournament: mental > effort > temporal > performance > frustration > physical,
    # so the weights are 5, 4, 3, 2, 1, 0.
    strength = {
        "mental": 5,
        "effort": 4,
        "temporal": 3,
        "performance": 2,
        "frustration": 1,
        "physical": 0,
    }
    pairs = {f"{a}|{b}": a if strength[a] > strength[b] else b for a, b in TLX_PAIRS}
    s = score_nasa_tlx({**ratings, "pairs": pairs})
    assert s["raw"] == pytest.approx(270 / 6)
    # (70*5 + 60*4 + 50*3 + 30*2 + 40*1 + 20*0) / 15 = 840 / 15
    assert s["weighted"] == pytest.approx(56.0)
    assert [s[f"weight_{k}"] for k in strength] == [5, 4, 3, 2, 1, 0]


def test_nasa_tlx_rejects_incomplete_pairs_and_out_of_range() -> None:
    ratings = dict.fromkeys(
        ("mental", "physical", "temporal", "performance", "effort", "frustration"), 50
    )
    pairs = {f"{a}|{b}": a for a, b in TLX_PAIRS}
    with pytest.raises(StudyError, match="15"):
        score_nasa_tlx({**ratings, "pairs": dict(list(pairs.items())[:14])})
    with pytest.raises(StudyError, match="chose"):
        score_nasa_tlx({**ratings, "pairs": {**pairs, "mental|physical": "effort"}})
    with pytest.raises(StudyError, match="effort"):
        score_nasa_tlx({**ratings, "effort": 101, "pairs": pairs})


def test_godspeed_subscales_are_item_means() -> None:
    assert [len(items) for _, items in GODSPEED] == [5, 6, 5, 5, 3]
    responses = dict.fromkeys(godspeed_item_keys(), 3)
    responses.update(animacy_1=5, animacy_2=5, animacy_3=1)  # animacy: 5+5+1+3+3+3 = 20
    responses.update(perceived_safety_1=1, perceived_safety_2=2, perceived_safety_3=3)
    s = score_godspeed(responses)
    assert s["animacy"] == pytest.approx(20 / 6)
    assert s["animacy_sum"] == 20
    assert s["perceived_safety"] == pytest.approx(2.0)
    assert s["likeability"] == 3.0
    with pytest.raises(StudyError, match="likeability_5"):
        score_godspeed({k: v for k, v in responses.items() if k != "likeability_5"})


def test_ranking_comparative_scores() -> None:
    # COLADA first on every positive word and last on every negative one -> +7; the agent
    # ranked last on positives and first on negatives -> -7; the middle one 0.
    positive = {"colada": 1, "inverse-semantics": 2, "inarticulate": 3}
    negative = {"colada": 3, "inverse-semantics": 2, "inarticulate": 1}
    responses = {d: positive for d in ("helpful", "useful", "efficient", "competent")}
    responses.update({d: negative for d in ("uncooperative", "inefficient", "incompetent")})
    s = score_ranking(responses, AGENTS)
    assert s == {
        "comparative_colada": 7.0,
        "comparative_inverse-semantics": 0.0,
        "comparative_inarticulate": -7.0,
    }
    # One swap on "helpful": colada 2nd, inverse-semantics 1st.
    responses["helpful"] = {"colada": 2, "inverse-semantics": 1, "inarticulate": 3}
    s = score_ranking(responses, AGENTS)
    assert s["comparative_colada"] == 6.0 and s["comparative_inverse-semantics"] == 1.0
    assert sum(s.values()) == 0.0
    with pytest.raises(StudyError, match="permutation"):
        score_ranking(
            {**responses, "useful": {"colada": 1, "inverse-semantics": 1, "inarticulate": 3}},
            AGENTS,
        )
