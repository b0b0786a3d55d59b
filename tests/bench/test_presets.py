"""Presets in the seed's terms: epochs per stage, static starts, overrides, and what reaches a run."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from colada.bench import PRESETS, get_preset, plan_cells, run_bench
from colada.bench.cells import check_control, suite_folds
from colada.bench.presets import with_overrides
from colada.bench.runner import command_line
from colada.cli import main
from colada.envs import get_suite
from colada.envs.rollout import evaluate, expert_policy
from colada.envs.seeds import layout_seeds, purpose_of
from colada.errors import ConfigError
from colada.skills.library import DEFAULT_RECIPES


def test_step_presets_keep_their_recipes_and_epoch_presets_turn_epochs_into_steps():
    quick = PRESETS["quick"]
    assert quick.pretrain_epochs is None and quick.learn_epochs is None
    act = quick.recipes["act-lora"]
    # Step-based presets train exactly their recipes' steps, whatever the data.
    assert quick.train_config(act, "pretrain", 12345).steps == 1200
    assert quick.train_config(act, "learn", 7, 5).steps == 400
    standard = PRESETS["standard"]
    rec = standard.recipes["gmm-lora"]
    # ceil(epochs * frames / batch): 6 epochs of 1000 frames at batch 32 -> 188 steps.
    assert standard.train_config(rec, "pretrain", 1000).steps == 188
    assert standard.train_config(rec, "learn", 300, 5).steps == 375  # 40 epochs
    with pytest.raises(ConfigError, match="no regime 20"):
        standard.train_config(rec, "learn", 300, 20)
    assert standard.observation == "state" and PRESETS["paper"].observation == "images"
    paper = PRESETS["paper"]
    assert paper.starts(5) == "static" and paper.starts(100) == "randomized"
    assert dict(zip(paper.regimes, paper.learn_epochs, strict=True)) == {100: 100, 5: 1000}


def test_overrides_follow_the_seeds_epoch_rule_and_reject_bad_values():
    paper = PRESETS["paper"]
    # The seed's RLBench schedule (1000 / 100 / 5 demonstrations for 10 / 100 / 1000 epochs)
    # follows from the preset's two listed regimes: demos x epochs kept, capped at 1000 epochs.
    seed = with_overrides(paper, demos=1000, regimes=(1000, 100, 5), rollouts=20)
    assert seed.regimes == (1000, 100, 5) and seed.learn_epochs == (10, 100, 1000)
    assert seed.pretrain_demos == 1000 and seed.static_regimes == (5,)
    assert with_overrides(paper, regimes=(50,)).static_regimes == ()
    standard = with_overrides(PRESETS["standard"], regimes=(5, 20), rollouts=3)
    assert standard.learn_epochs == (40, 10) and standard.rollouts == 3
    assert with_overrides(PRESETS["quick"]) is PRESETS["quick"]
    two = with_overrides(PRESETS["standard"], folds=(2, 4))
    assert [c.fold for c in plan_cells("mw-rlb15", two, ["act"])] == [2, 4]
    assert "--folds 2 4" in command_line("mw-rlb15", two, ("act",))
    blind = with_overrides(PRESETS["standard"], goal=False)
    assert not blind.goal and blind.object_state
    assert command_line("mw-rlb15", blind, ("act",)).endswith("--no-goal --policies act")
    assert PRESETS["kitchen"].demo_noise == 0.7 and PRESETS["standard"].demo_noise == 0.0
    # The kitchen trains ACT-LoRA as the demo does (the recipe its skills were measured with).
    kitchen = PRESETS["kitchen"].recipes["act-lora"]
    assert (kitchen.pretrain, kitchen.learn) == (
        DEFAULT_RECIPES["cpu"]["pretrain"],
        DEFAULT_RECIPES["cpu"]["learn"],
    )
    assert PRESETS["kitchen"].pretrain_epochs is None and PRESETS["kitchen"].learn_epochs is None
    for bad in ({"regimes": (5, 5)}, {"regimes": (0,)}, {"regimes": ()}, {"demos": 0}):
        with pytest.raises(ConfigError):
            with_overrides(PRESETS["standard"], **bad)
    with pytest.raises(ConfigError, match="static_regimes"):
        replace(PRESETS["standard"], static_regimes=(50,))
    with pytest.raises(ConfigError, match="one positive count per regime"):
        replace(PRESETS["standard"], learn_epochs=(1, 2))
    assert (
        command_line("mw-rlb15", standard, ("act-lora", "act", "gmm-lora"))
        == "colada bench --suite mw-rlb15 --preset standard --regimes 5 20 --rollouts 3"
    )


def test_a_folder_from_before_a_preset_field_existed_resumes_while_the_field_is_default(tmp_path):
    out = tmp_path / "b"
    run_bench("mw-rlb15", "tiny", out, policies=["act"], workers=1, threads=1)
    config = json.loads((out / "config.json").read_text())
    del config["preset"]["demo_noise"]  # as written before the field existed
    (out / "config.json").write_text(json.dumps(config))
    assert run_bench("mw-rlb15", "tiny", out, policies=["act"], workers=1)["run"]["resumed_cells"]
    noisy = replace(PRESETS["tiny"], demo_noise=0.1)
    with pytest.raises(ConfigError, match="other settings"):
        run_bench("mw-rlb15", noisy, out, policies=["act"], workers=1)


def test_standard_covers_every_fold_and_evaluates_only_unseen_layouts():
    standard = get_preset("standard", "mw-rlb15")
    cells = plan_cells("mw-rlb15", standard, ["act-lora", "act", "gmm-lora"])
    assert len(cells) == 15 and sorted({c.fold for c in cells}) == [1, 2, 3, 4, 5]
    held = [t for c in cells if c.policy == "act" for t in c.held_out]
    assert sorted(held) == sorted(get_suite("mw-rlb15").task_names)  # each task new once
    for c in cells:
        assert len(c.pretrain_tasks) == 6 and not set(c.pretrain_tasks) & set(c.held_out)
    # Every layout a standard run records from (all attempts the recorder may make) is apart
    # from every layout it evaluates on.
    n = max(standard.pretrain_demos, *standard.regimes)
    for task in get_suite("mw-rlb15").task_names:
        recorded = set(layout_seeds("record", standard.seed, 2 * n + 10, task=task))
        evaluated = set(layout_seeds("evaluate", standard.seed, standard.rollouts, task=task))
        assert len(evaluated) == standard.rollouts and not recorded & evaluated


def test_static_evaluation_starts_every_episode_from_one_unseen_layout():
    static = evaluate(expert_policy, "mw-rlb15", ["door-close"], 3, static=True, max_steps=5)
    seeds = static["skills"]["door-close"]["seeds"]
    assert len(seeds) == 3 and len(set(seeds)) == 1 and purpose_of(seeds[0]) == "evaluate"
    randomized = evaluate(expert_policy, "mw-rlb15", ["door-close"], 3, max_steps=5)
    assert randomized["skills"]["door-close"]["seeds"][0] == seeds[0]
    assert len(set(randomized["skills"]["door-close"]["seeds"])) == 3


def test_control_modes_are_the_kitchens_only():
    check_control("kitchen", "ee")
    check_control("mw-rlb15", None)
    with pytest.raises(ConfigError, match="no control mode 'osc'"):
        check_control("kitchen", "osc")
    with pytest.raises(ConfigError, match="one action space"):
        plan_cells("mw-rlb15", replace(PRESETS["tiny"], control="ee"), ["act"])
    kitchen = plan_cells("kitchen", replace(PRESETS["standard"], control="ee"), ["gmm-lora"])
    assert len(kitchen) == len(suite_folds("kitchen")) == 4


def test_cli_overrides_reach_the_run(tmp_path, capsys):
    out = tmp_path / "b"
    args = ["bench", "--suite", "mw-rlb15", "--preset", "tiny", "--policies", "act-lora"]
    args += ["--demos", "3", "--regimes", "1", "--rollouts", "2", "--out", str(out)]
    assert main([*args, "--workers", "1", "--threads", "1"]) == 0
    res = json.loads((out / "results.json").read_text())
    cfg = res["config"]
    assert (cfg["pretrain_demos"], cfg["regimes"], cfg["rollouts"]) == (3, [1], 2)
    assert set(res["policies"]["act-lora"]["finetuned"]) == {"1"}
    assert res["run"]["command"] == (
        "colada bench --suite mw-rlb15 --preset tiny --demos 3 --regimes 1 --rollouts 2 "
        "--policies act-lora"
    )
    cell = json.loads((out / "cells" / "act-lora_fold1.json").read_text())
    assert {len(s) for s in cell["eval_seeds"].values()} == {2}
    assert cell["regimes"]["1"]["starts"] == "randomized"
    assert res["run"]["command"] in (out / "README.md").read_text()
    assert main([*args[:-2], "--control", "ee", "--out", str(tmp_path / "c")]) == 2
    assert "one action space" in capsys.readouterr().err


def _without_timing(cell: dict) -> dict:
    timing = ("seconds", "cpu_seconds_this_invocation", "pid", "threads")
    out = {k: v for k, v in cell.items() if k not in timing}
    out["regimes"] = {
        r: {k: v for k, v in res.items() if k != "seconds"} for r, res in cell["regimes"].items()
    }
    return out


def test_cells_in_parallel_processes_give_the_serial_results(tmp_path):
    # Static starts for the 2-demonstration skills ride along: they reach the cells' seeds.
    tiny = replace(PRESETS["tiny"], static_regimes=(2,))
    kw = dict(policies=["act-lora", "act"], threads=1)
    run_bench("mw-rlb15", tiny, tmp_path / "serial", workers=1, **kw)
    parallel = run_bench("mw-rlb15", tiny, tmp_path / "parallel", workers=2, **kw)
    assert parallel["run"]["workers"] == 2
    for name in ("act-lora_fold1", "act_fold1"):
        a, b = (
            json.loads((tmp_path / d / "cells" / f"{name}.json").read_text())
            for d in ("serial", "parallel")
        )
        assert _without_timing(a) == _without_timing(b)
        assert a["pid"] != b["pid"]
        static = a["regimes"]["2"]["eval_seeds"]
        assert a["regimes"]["2"]["starts"] == "static"
        assert all(len(set(static[t])) == 1 for t in a["held_out"])
        assert len(set(a["regimes"]["1"]["eval_seeds"]["door-close"])) == 1  # tiny: 1 rollout


@pytest.mark.slow
def test_the_kitchen_runs_as_a_bench_suite_under_end_effector_control(tmp_path):
    from colada.envs.kitchen import EE_ACTION_DIM
    from colada.skills import SkillLibrary

    ee = replace(PRESETS["tiny"], control="ee")
    res = run_bench("kitchen", ee, tmp_path / "k", policies=["gmm-lora"], workers=1, threads=1)
    assert res["config"]["control"] == "ee" and res["policies"]["gmm-lora"]["folds"] == [1]
    lib = SkillLibrary.open(tmp_path / "k" / "work" / "gmm-lora_fold1" / "regime2", device="cpu")
    # The policies learned end-effector deltas [dx, dy, dz, gripper], not joint targets.
    assert lib.spec.config.action_dim == EE_ACTION_DIM
    assert set(lib.names) == {"place-bottom-bread", "add-ham", "cut-sandwich"}


def test_kitchen_cells_give_act_one_token_per_object_as_the_demo_does():
    from colada.bench.protocol import cell_spec
    from colada.envs.kitchen import ACTION_DIM, STATE_DIM, STATE_OBJECTS

    preset = PRESETS["kitchen"]
    assert preset.object_tokens
    cells = {c.policy: c for c in plan_cells("kitchen", preset, ["act-lora", "act", "gmm-lora"])}
    for policy in ("act-lora", "act"):
        spec = cell_spec(cells[policy], preset, STATE_DIM, ACTION_DIM)
        assert spec.config.state_objects == STATE_OBJECTS
    assert not hasattr(
        cell_spec(cells["gmm-lora"], preset, STATE_DIM, ACTION_DIM).config, "state_objects"
    )
    off = cell_spec(cells["act-lora"], replace(preset, object_tokens=False), STATE_DIM, ACTION_DIM)
    assert off.config.state_objects == ()
    # A suite whose state lists no objects (Meta-World) keeps one state token.
    mw = plan_cells("mw-rlb15", PRESETS["quick"], ["act-lora"])[0]
    assert cell_spec(mw, PRESETS["quick"], 39, 4).config.state_objects == ()
