"""Whole sessions with the simulated user, one per agent, in the real kitchen scene.

The default run trains tiny models (a few steps), so these check the agents' behaviour - who
is asked what, what is learned, what persists - not the policies' skill. The slow test runs
the demo's real recipe and checks the sandwich gets made.
"""

from __future__ import annotations

import json

import pytest

from colada.agents.demo import DemoOptions, run_demo
from colada.cli import main

TINY = dict(pretrain_steps=20, pretrain_demos=2, learn_steps=10, demos=2)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("colada-cache")


def session(cache, agent, **kw):
    # ham-and-cheese: its unknown step (spreading) comes second, so later steps follow it.
    return run_demo(
        DemoOptions(
            agent=agent, cache=cache, device="cpu", scenario="ham-and-cheese", **{**TINY, **kw}
        )
    ).to_json()


def step(record, skill):
    return next(s for s in record["steps"] if s["skill"] == skill)


def test_colada_learns_the_unknown_skill_and_remembers_it(cache):
    first = session(cache, "colada", fresh=True)
    assert first["phase"] == 1
    assert first["plan"] == [
        "place-bottom-bread",
        "spread-butter",
        "add-ham",
        "add-cheese",
        "place-top-bread",
        "cut-sandwich",
    ]
    assert first["unknown_skills"] == ["spread-butter"] and first["learned_skills"] == [
        "spread-butter"
    ]
    assert first["interruptions"] == 1
    assert [e["kind"] for e in first["interruption_events"]] == ["demonstrate"]
    assert step(first, "spread-butter")["outcome"] == "robot"
    said = " ".join(u["text"] for u in first["transcript"] if u["speaker"] == "robot")
    assert (
        "teach me" in said
        and "Demonstration 2 of 2" in said
        and "I have learned to spread butter" in said
    )
    assert 0 < first["task_time_s"] < first["total_time_s"]

    second = session(cache, "colada")
    assert second["phase"] == 2
    assert (
        second["interruptions"] == 0
        and second["unknown_skills"] == []
        and second["learned_skills"] == []
    )
    assert all(s["outcome"] == "robot" for s in second["steps"])
    assert second["total_time_s"] < first["total_time_s"]


def test_inverse_semantics_asks_once_per_unknown_step_in_both_phases(cache):
    for phase in (1, 2):
        record = session(cache, "inverse-semantics", fresh=phase == 1)
        assert record["phase"] == phase
        assert record["interruptions"] == 1 and record["learned_skills"] == []
        assert record["interruption_events"][0]["kind"] == "do-step"
        spread = step(record, "spread-butter")
        assert (
            spread["outcome"] == "human"
        )  # its success depends on the steps before (tiny policies here)


def test_inarticulate_fails_the_unknown_step_without_asking(cache):
    record = session(cache, "inarticulate", fresh=True)
    assert record["interruptions"] == 0
    spread = step(record, "spread-butter")
    assert spread["outcome"] == "failed" and not spread["success"]
    assert not record["task_success"]


def test_demo_cli_writes_the_design_json(cache, tmp_path, capsys):
    out = tmp_path / "session.json"
    code = main(
        [
            "demo",
            "--agent",
            "inarticulate",
            "--scenario",
            "veggie",
            "--cache",
            str(cache),
            "--fresh",
            "--pretrain-steps",
            "20",
            "--pretrain-demos",
            "2",
            "--device",
            "cpu",
            "--json",
            str(out),
            "--quiet",
        ]
    )
    assert code == 0
    data = json.loads(out.read_text())
    for key in (
        "agent",
        "domain",
        "plan",
        "unknown_skills",
        "learned_skills",
        "interruptions",
        "total_time_s",
        "task_time_s",
        "task_success",
        "steps",
        "transcript",
    ):
        assert key in data
    assert data["plan"] == [
        "place-bottom-bread",
        "add-lettuce",
        "add-tomato",
        "add-cheese",
        "place-top-bread",
    ]
    assert {"speaker", "text", "t"} <= set(data["transcript"][0])
    assert "task success" in capsys.readouterr().out


@pytest.mark.slow
def test_colada_makes_the_whole_sandwich_with_the_demo_recipe(tmp_path):
    record = run_demo(DemoOptions(agent="colada", cache=tmp_path, device="cpu")).to_json()
    assert record["scenario"] == "veggie" and record["learned_skills"] == ["add-tomato"]
    assert record["task_success"], record["steps"]
    again = run_demo(DemoOptions(agent="colada", cache=tmp_path, device="cpu")).to_json()
    assert again["interruptions"] == 0 and again["task_success"], again["steps"]


def test_the_shipped_libraries_stand_in_for_the_first_pretraining(tmp_path):
    from colada.agents.demo import (
        PRETRAIN_DEMOS,
        SHIPPED_LIBRARIES,
        VISION_PRETRAIN_DEMOS,
        pretrained_library,
    )
    from colada.envs.kitchen import CAMERAS, PROPRIO_DIM, STATE_DIM
    from colada.skills import SkillLibrary

    said: list[str] = []
    for vision in (False, True):
        path = pretrained_library(
            tmp_path,
            steps=None,
            demos=VISION_PRETRAIN_DEMOS if vision else PRETRAIN_DEMOS,
            seed=0,
            device="cpu",
            status=said.append,
            vision=vision,
        )
        assert (SHIPPED_LIBRARIES / path.name).is_dir() and "ships with COLADA" in said[-1]
        lib = SkillLibrary.open(path, device="cpu")  # every file checked against its sha256
        assert lib.names == [
            "place-bottom-bread",
            "add-ham",
            "add-cheese",
            "add-lettuce",
            "cut-sandwich",
            "place-top-bread",
        ]
        assert lib.state_dim == (PROPRIO_DIM if vision else STATE_DIM)
        assert lib.cameras == (CAMERAS if vision else ())
    manifest = json.loads((path / "manifest.json").read_text())
    assert manifest["base"]["backbone"] == "random, trained in pretraining"
    assert manifest["base"]["pretraining"]["object_state"] is False


def test_an_interrupted_first_pretraining_leaves_no_library_behind(tmp_path, monkeypatch):
    """A first run stopped while it pretrains must not leave a library a later run takes for the
    pretrained robot (the library exists before it trains); one that lacks a skill is rebuilt."""
    import colada.agents.demo as demo
    from colada.skills import SkillLibrary

    real = demo.pretrain_suite

    def interrupted(library, *args, **kwargs):
        real(library, *args, **kwargs)
        raise KeyboardInterrupt  # Ctrl-C at the last moment: the library is all there

    monkeypatch.setattr(demo, "pretrain_suite", interrupted)
    kw = dict(steps=3, demos=1, seed=0, device="cpu")
    with pytest.raises(KeyboardInterrupt):
        demo.pretrained_library(tmp_path, status=None, **kw)
    monkeypatch.undo()
    assert not [p for p in (tmp_path / "libraries").iterdir() if not p.name.endswith(".partial")]

    said: list[str] = []
    path = demo.pretrained_library(tmp_path, status=said.append, **kw)
    assert "first run: pretraining" in " ".join(said)
    assert not path.with_name(path.name + ".partial").exists()
    lib = SkillLibrary.open(path, device="cpu")
    assert "add-ham" in lib.names and "add-tomato" not in lib.names
    lib.remove("add-ham")
    said.clear()
    again = demo.pretrained_library(tmp_path, status=said.append, **kw)
    assert "rebuilding the pretrained library (it lacks add-ham)" in said
    assert "add-ham" in SkillLibrary.open(again, device="cpu").names


def test_a_session_of_the_robot_that_sees(tmp_path):
    """`colada demo --vision`: the shipped vision library, a skill learned from camera demos
    (features cached), and a video of what the three cameras saw."""
    import imageio.v2 as imageio

    video = tmp_path / "seen.gif"
    record = run_demo(
        DemoOptions(
            agent="colada",
            cache=tmp_path,
            device="cpu",
            vision=True,
            scenario="veggie",
            demos=2,
            learn_steps=10,
            video=video,
        )
    ).to_json()
    assert record["learned_skills"] == ["add-tomato"]
    assert step(record, "add-tomato")["outcome"] == "robot"
    frame = imageio.mimread(video, memtest=False)[0]
    assert frame.shape[:2] == (256, 3 * 256)  # front, top and wrist side by side
