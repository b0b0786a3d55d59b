"""The rules planner on the labelled dialogs, and skill matching by embeddings."""

from __future__ import annotations

from collections import Counter
from importlib import resources

import pytest
import yaml

from colada.dialog import RulesPlanner, load_domain
from colada.dialog.evaluation import evaluate, load_cases
from colada.dialog.steps import suggest_skill_name
from colada.errors import ConfigError, UnknownNameError
from colada.skills.matching import DEFAULT_THRESHOLD, SkillMatcher

KITCHEN = load_domain("kitchen")


def test_rules_exact_sequence_accuracy_at_least_90_percent():
    cases = load_cases()
    assert len(cases) >= 60
    # The set covers what the issue asks for: lists, repeats, unknown steps, partial libraries,
    # corrections/additions/removals and a second domain.
    kinds = Counter(c["id"][0] for c in cases)
    assert kinds["k"] >= 60 and kinds["m"] >= 5
    assert sum(any(str(x).startswith("?") for x in c["expect"]) for c in cases) >= 12
    assert sum(len(c["turns"]) > 1 for c in cases) >= 20
    accuracy, results = evaluate(cases, RulesPlanner)
    failures = [f"{r.id}: expected {r.expected}, got {r.got}" for r in results if not r.ok]
    assert accuracy >= 0.9, "\n".join(failures)


def test_missing_library_skill_is_unknown_with_canonical_text():
    from colada.dialog import PlanGrounder

    steps = RulesPlanner(KITCHEN).interpret("bread, spread butter, ham, bread", []).steps
    library = {k: v for k, v in KITCHEN.descriptions().items() if k != "spread-butter"}
    plan = PlanGrounder(KITCHEN, library).ground(steps)
    assert [(p.text, p.skill) for p in plan][1] == ("spread butter on the bread", None)
    assert suggest_skill_name(KITCHEN, plan[1].text) == "spread-butter"
    assert suggest_skill_name(KITCHEN, "add mustard") == "add-mustard"
    assert (
        suggest_skill_name(KITCHEN, "Toast the bread, please, on both sides!")
        == "toast-the-bread-please-on-both"
    )


def test_matcher_matches_paraphrases_and_rejects_unknown_steps():
    m = SkillMatcher(KITCHEN.descriptions())
    got = m.match(["add ham to the sandwich", "butter the bread", "add pickles"])
    assert got[0].skill == "add-ham" and got[0].similarity == pytest.approx(1.0, abs=1e-4)
    assert got[1].skill == "spread-butter"
    assert got[2].skill is None and got[2].similarity < DEFAULT_THRESHOLD


def test_distractor_keeps_a_missing_skill_unknown():
    library = {"add-cheese": "add cheese to the sandwich"}
    plain = SkillMatcher(library, threshold=0.7).match(["add tomato to the sandwich"])[0]
    guarded = SkillMatcher(
        library, threshold=0.7, distractors={"add-tomato": "add tomato to the sandwich"}
    ).match(["add tomato to the sandwich"])[0]
    assert plain.skill == "add-cheese"  # embeddings alone confuse neighbours...
    assert guarded.skill is None  # ...which is why the domain's other skills are distractors
    assert guarded.similarity == pytest.approx(plain.similarity)


def test_calibrated_threshold_accuracy_on_paraphrases():
    raw = yaml.safe_load(
        (resources.files("colada.skills") / "matching_paraphrases.yaml").read_text()
    )
    right = total = 0
    for group in raw["sets"]:
        m = SkillMatcher(group["skills"])
        texts = [t for t, _ in group["steps"]]
        for (_, label), got in zip(group["steps"], m.match(texts)):
            right += got.skill == label
            total += 1
    assert total >= 80
    assert right / total >= 0.84  # 0.845 measured by benchmarks/bench_matching.py


def test_matcher_rejects_bad_input():
    with pytest.raises(ConfigError, match="threshold"):
        SkillMatcher({"a": "b"}, threshold=2.0)
    with pytest.raises(ConfigError, match="description must be a string"):
        SkillMatcher({"a": 3})
    assert SkillMatcher({}).match(["anything"])[0].skill is None


def test_domains_load_and_fail_clearly(tmp_path):
    assert load_domain("machine-shop").name == "machine_shop"
    with pytest.raises(UnknownNameError, match="unknown domain 'pantry'"):
        load_domain("pantry")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nskills: {a: {terms: [a]}}\n")
    with pytest.raises(ConfigError, match=r"bad.yaml skills.a: missing field 'description'"):
        load_domain(bad)
    booly = tmp_path / "booly.yaml"
    booly.write_text("name: x\nskills: {}\nvocabulary: {fillers: [on]}\n")
    with pytest.raises(ConfigError, match="quote it"):
        load_domain(booly)
    twice = tmp_path / "twice.yaml"
    twice.write_text("name: x\nonce: [cut]\nskills: {a: {description: a, terms: [a]}}\n")
    with pytest.raises(ConfigError, match=r"twice\.yaml once: 'cut' is not a skill"):
        load_domain(twice)
    slips = tmp_path / "slips.yaml"
    slips.write_text(
        "name: x\nskills: {a: {description: a, terms: [a]}}\n"
        "vocabulary: {verbs: [add], misspellings: {bred: bread}}\n"
    )
    with pytest.raises(ConfigError, match=r"'bred' stands for 'bread', which is not one of"):
        load_domain(slips)
    slips.write_text("name: x\nskills: {}\nvocabulary: {misspellings: [bred]}\n")
    with pytest.raises(ConfigError, match="misspellings: expected a mapping"):
        load_domain(slips)
    makes = tmp_path / "makes.yaml"
    makes.write_text("name: x\nskills: {a: {description: a, terms: [a], makes: Holes}}\n")
    with pytest.raises(ConfigError, match=r"skills\.a\.makes: expected a list of lower-case words"):
        load_domain(makes)
    stands = tmp_path / "stands.yaml"
    stands.write_text("name: x\nskills: {}\nvocabulary: {stands: {things: bread}}\n")
    with pytest.raises(ConfigError, match=r"vocabulary\.stands: expected \{things: \[words\]"):
        load_domain(stands)
    assert load_domain("kitchen").stand_things == ("bread", "slice", "sandwich", "plate")


def test_slot_validators():
    shop = load_domain("machine_shop")
    material, shape, size = shop.skills["cut-metal"].slots
    assert material.validator.parse("it's aluminium") == ("aluminum", None)
    assert shape.validator.parse("purple")[0] is None
    assert size.validator.parse("a hundred and fifty millimeters") == (150.0, None)
    assert size.validator.parse("15 cm") == (150.0, None)
    assert size.validator.parse("2 mm")[1] == "expected a value from 5 to 600 mm"
    (screw,) = shop.skills["fasten-screws"].slots
    assert screw.validator.parse("use m4 screws") == ("M4", None)
    assert screw.validator.parse("the small ones")[0] is None
