"""The evaluation contract: no evaluation starts from a layout a demonstration was recorded from.

Checked on the seeds themselves, on the seeds each path really uses (recording, `colada eval`,
the benchmarks' sources), and on the layouts those seeds produce in real scenes.
"""

from __future__ import annotations

import ast
import itertools
import json
from pathlib import Path

import numpy as np
import pytest

from colada.cli import main
from colada.data.episodes import read_episodes
from colada.envs import EnvOptions, get_suite, make_env
from colada.envs.record import record_demos
from colada.envs.rollout import evaluate, expert_policy
from colada.envs.seeds import PURPOSES, RANGES, layout_seed, layout_seeds, purpose_of
from colada.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]
# Scripts and modules that start episodes themselves: every benchmark, the agents, the CLI.
SEEDED_SOURCES = sorted(
    [
        *(ROOT / "benchmarks").glob("*.py"),
        *(ROOT / "src/colada/agents").glob("*.py"),
        *(ROOT / "src/colada/commands").glob("*.py"),
    ]
)
# Those that evaluate no policy and learn nothing, so no layout of theirs can leak into training.
NOT_EVALUATING = {
    "bench_render.py": "times rendering of one scene",
    "render_kitchen.py": "renders the docs picture of a sandwich",
}


def test_purposes_own_disjoint_ranges_whatever_the_base_seeds():
    spans = list(RANGES.values())
    assert all(a.stop <= b.start for a, b in itertools.pairwise(spans))
    assert spans[-1].stop <= 2**31 - 1  # Meta-World and numpy take it
    drawn = {p: set() for p in PURPOSES}
    for base in (0, 1, 2, 7, 1000, 2**31, -1):
        for task in ("", "push", "add-tomato"):
            for p in PURPOSES:
                seeds = layout_seeds(p, base, 50, task=task)
                assert all(s in RANGES[p] and purpose_of(s) == p for s in seeds)
                drawn[p].update(seeds)
    assert not drawn["record"] & drawn["evaluate"]
    assert not drawn["record"] & drawn["session"] and not drawn["evaluate"] & drawn["session"]
    assert len(drawn["record"]) == 7 * 3 * 50  # every (base, task, index) its own layout


def test_seeds_are_deterministic_and_depend_on_seed_task_and_index():
    assert layout_seeds("record", 3, 4, task="push") == layout_seeds("record", 3, 4, task="push")
    assert (
        layout_seeds("record", 3, 2, task="push", start=2)
        == layout_seeds("record", 3, 4, task="push")[2:]
    )
    assert layout_seed("record", 3, 0, task="push") != layout_seed("record", 4, 0, task="push")
    assert layout_seed("record", 3, 0, task="push") != layout_seed("record", 3, 0, task="pull")
    with pytest.raises(ConfigError, match="unknown seed purpose 'train'"):
        layout_seed("train", 0, 0)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="index must be >= 0"):
        layout_seed("record", 0, -1)
    with pytest.raises(ConfigError, match="outside every layout range"):
        purpose_of(2**31 - 1)


def _first_states(suite: str, task: str, seeds: list[int]) -> list[np.ndarray]:
    env = make_env(suite, task, EnvOptions())
    try:
        return [env.reset(seed=s)[0]["state"].copy() for s in seeds]
    finally:
        env.close()


def _assert_no_shared_layout(recorded: list[np.ndarray], evaluated: list[np.ndarray]) -> None:
    for a in evaluated:
        for b in recorded:
            assert not np.allclose(a, b, atol=1e-6), (
                "an evaluation layout equals a recording layout"
            )


@pytest.mark.parametrize(("suite", "task"), [("mw-rlb15", "push"), ("mw-goal10", "reach")])
def test_metaworld_recordings_and_evaluations_start_from_different_layouts(suite, task):
    demos = record_demos(suite, task, 3, seed=0)
    recorded = [ep.seed for ep in demos.episodes]
    res = evaluate(expert_policy, suite, [task], 3, seed=0, max_steps=1)["skills"][task]
    assert {purpose_of(s) for s in recorded} == {"record"} and not set(recorded) & set(res["seeds"])
    # The episode file's first states are the recorded layouts; rebuilding them from the stored
    # seeds proves the seed in the file is the one the episode started from.
    firsts = [ep.obs["state"][0] for ep in demos.episodes]
    for a, b in zip(firsts, _first_states(suite, task, recorded)):
        np.testing.assert_array_equal(a, b)
    _assert_no_shared_layout(firsts, _first_states(suite, task, res["seeds"]))


def test_teleoperated_takes_start_from_recording_layouts():
    from colada.teleop import ScriptedTeleop
    from colada.teleop.record import record_teleop_episodes

    env = make_env("mw-rlb15", "door-close", EnvOptions())
    try:
        takes = record_teleop_episodes(env, ScriptedTeleop(env), 2, env.task.max_steps, seed=0)
    finally:
        env.close()
    seeds = [ep.seed for ep in takes]
    assert seeds == layout_seeds("record", 0, 2, task="door-close")  # the expert succeeds at once
    evaluated = evaluate(expert_policy, "mw-rlb15", ["door-close"], 2, max_steps=1)["skills"][
        "door-close"
    ]["seeds"]
    assert not set(seeds) & set(evaluated)
    _assert_no_shared_layout(
        [ep.obs["state"][0] for ep in takes], _first_states("mw-rlb15", "door-close", evaluated)
    )


def test_kitchen_recordings_and_evaluations_start_from_different_layouts():
    # Through the suite's public API only: whatever the kitchen's state holds, a layout shows in it.
    task = get_suite("kitchen").task_names[0]
    record = layout_seeds("record", 0, 4, task=task)
    res = evaluate(expert_policy, "kitchen", [task], 4, seed=0, max_steps=1)["skills"][task]
    assert not set(record) & set(res["seeds"])
    _assert_no_shared_layout(
        _first_states("kitchen", task, record), _first_states("kitchen", task, res["seeds"])
    )


def test_colada_eval_never_evaluates_on_a_recorded_layout(tmp_path, capsys):
    data = tmp_path / "push.hdf5"
    assert (
        main(
            [
                "record",
                "--suite",
                "mw-rlb15",
                "--task",
                "push",
                "--episodes",
                "2",
                "--out",
                str(data),
            ]
        )
        == 0
    )
    lib = tmp_path / "lib"
    assert main(["pretrain", "--library", str(lib), "--data", f"push={data}", "--steps", "1"]) == 0
    out = tmp_path / "eval.json"
    assert (
        main(
            [
                "eval",
                "--library",
                str(lib),
                "--suite",
                "mw-rlb15",
                "--episodes",
                "3",
                "--max-steps",
                "2",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    capsys.readouterr()
    result = json.loads(out.read_text())["skills"]["push"]
    assert result["n"] == 3 and result["ci95"] == [0.0, pytest.approx(0.5615, abs=1e-4)]  # 0/3
    demos = read_episodes(data).episodes
    recorded = [ep.seed for ep in demos]
    assert {purpose_of(s) for s in result["seeds"]} == {"evaluate"}
    assert {purpose_of(s) for s in recorded} == {"record"} and not set(recorded) & set(
        result["seeds"]
    )
    _assert_no_shared_layout(
        [ep.obs["state"][0] for ep in demos], _first_states("mw-rlb15", "push", result["seeds"])
    )


def _seeded_calls(tree: ast.AST) -> list[ast.Call]:
    """Calls that start an episode from a seed: `x.reset(seed=...)` or `x.reset(<seed>)`."""
    calls = []
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "reset"
        ):
            if node.args or any(k.arg == "seed" for k in node.keywords):
                calls.append(node)
    return calls


def _helper_names(tree: ast.AST) -> set[str]:
    """Names bound to layout seeds: `s = layout_seed(...)`, `for s in layout_seeds(...)`."""

    def from_helper(value: ast.AST) -> bool:
        return isinstance(value, ast.Call) and getattr(value.func, "id", "") in (
            "layout_seed",
            "layout_seeds",
        )

    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and from_helper(node.value):
            names |= {t.id for t in node.targets if isinstance(t, ast.Name)}
        if isinstance(node, (ast.For, ast.comprehension)) and from_helper(node.iter):
            target = node.target
            names |= {n.id for n in ast.walk(target) if isinstance(n, ast.Name)}
    return names


@pytest.mark.parametrize("path", SEEDED_SOURCES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_benchmarks_agents_and_cli_draw_every_layout_from_the_seed_helper(path):
    """Code that resets a scene or an env itself must take the seed from envs/seeds.py
    (evaluate() and the recording functions already do); a raw number could be a recording's."""
    if path.name in NOT_EVALUATING:
        pytest.skip(NOT_EVALUATING[path.name])
    tree = ast.parse(path.read_text())
    allowed = _helper_names(tree)
    for call in _seeded_calls(tree):
        seed = next(
            (k.value for k in call.keywords if k.arg == "seed"), call.args[0] if call.args else None
        )
        ok = (isinstance(seed, ast.Name) and seed.id in allowed) or (
            isinstance(seed, ast.Call) and getattr(seed.func, "id", "") == "layout_seed"
        )
        assert ok, (
            f"{path.name}:{call.lineno}: reset() with a seed not drawn from colada.envs.seeds"
        )
