"""The benchmark: metrics by hand, planning of cells, tables, and a tiny real run that resumes."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from colada.bench import PRESETS, get_preset, plan_cells, run_bench
from colada.bench.cells import suite_folds
from colada.bench.metrics import (
    fold_metrics,
    format_rate,
    libero_metrics,
    policy_metrics,
    wilson_interval,
)
from colada.cli import main
from colada.data.episodes import read_episodes
from colada.envs.seeds import purpose_of
from colada.errors import ConfigError
from colada.skills import SkillLibrary


def test_libero_metrics_by_hand():
    # c[t][k]: after learning step t (0-based) the success of the tasks learned so far.
    c = [{"a": 0.8}, {"a": 0.4, "b": 0.6}, {"a": 0.2, "b": 0.5, "c": 1.0}]
    m = libero_metrics(c, ["a", "b", "c"])
    assert m["fwt"] == pytest.approx((0.8 + 0.6 + 1.0) / 3)
    # NBT_a = mean(0.8-0.4, 0.8-0.2) = 0.5, NBT_b = 0.6-0.5 = 0.1; mean over k < K.
    assert m["nbt"] == pytest.approx((0.5 + 0.1) / 2)
    # AUC_a = (0.8+0.4+0.2)/3, AUC_b = (0.6+0.5)/2, AUC_c = 1.0
    assert m["auc"] == pytest.approx(((0.8 + 0.4 + 0.2) / 3 + 0.55 + 1.0) / 3)
    assert libero_metrics([{"a": 1.0}], ["a"])["nbt"] is None


def _cell(policy, fold, after, finals, steps):
    return {
        "policy": policy,
        "fold": fold,
        "pretrain_tasks": ["p1", "p2"],
        "held_out": ["h1", "h2"],
        "after_pretrain": after,
        "seconds": {},
        "regimes": {"5": {"final": finals, "steps": steps}},
    }


def test_forgetting_counts_pretrained_and_learned_skills():
    cell = _cell(
        "act",
        1,
        {"p1": 1.0, "p2": 0.5},
        {"p1": 0.0, "p2": 0.5, "h1": 0.2, "h2": 1.0},
        [{"h1": 0.6}, {"h1": 0.2, "h2": 1.0}],
    )
    m = fold_metrics(cell)["5"]
    assert (
        m["pretrained"] == 0.25 and m["finetuned"] == 0.6 and m["overall"] == pytest.approx(0.425)
    )
    assert m["forgetting"] == pytest.approx((1.0 + 0.0 + 0.4 + 0.0) / 4)
    two = policy_metrics(
        cells := [
            cell,
            _cell(
                "act",
                2,
                {"p1": 0.0, "p2": 0.0},
                {"p1": 0, "p2": 0, "h1": 0, "h2": 0},
                [{"h1": 0.0}, {"h1": 0, "h2": 0}],
            ),
        ],
        ["p1", "p2", "h1", "h2"],
    )
    assert two["forgetting"]["n"] == 2 and two["forgetting"]["mean"] == pytest.approx(0.35 / 2)
    assert two["per_skill"]["p1"]["pretrained"]["before"]["mean"] == 0.5
    assert two["finetuned"]["5"]["se"] is not None
    assert "ci95" not in two["finetuned"]["5"]  # no episode count, no interval

    # With 10 rollouts per skill: the held-out skills' final episodes pool to 12 of 40.
    pooled = policy_metrics(cells, ["p1", "p2", "h1", "h2"], rollouts=10)
    fine = pooled["finetuned"]["5"]
    assert fine["episodes"] == 40 and fine["ci95"] == pytest.approx(list(wilson_interval(12, 40)))
    assert (
        pooled["overall"]["5"]["episodes"] == 80 and pooled["pretrained_before"]["episodes"] == 40
    )
    assert pooled["pretrained_before"]["ci95"] == pytest.approx(list(wilson_interval(15, 40)))
    h2 = pooled["per_skill"]["h2"]["finetuned"]["5"]  # 10/10 and 0/10
    assert h2["episodes"] == 20 and h2["ci95"] == pytest.approx(list(wilson_interval(10, 20)))


def test_wilson_interval_by_hand():
    # (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n), z = 1.96: the textbook values.
    assert wilson_interval(17, 20) == pytest.approx((0.6396, 0.9476), abs=1e-4)
    assert wilson_interval(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    lo, hi = wilson_interval(20, 20)
    assert hi == 1.0 and lo == pytest.approx(0.8389, abs=1e-4)
    assert wilson_interval(0, 20)[0] == 0.0
    assert format_rate(17, 20) == "0.85 [0.64, 0.95] (17/20)"
    for bad in ((1, 0), (-1, 3), (4, 3)):
        with pytest.raises(ConfigError):
            wilson_interval(*bad)


def test_plan_cells_and_folds():
    quick = get_preset("quick", "mw-rlb15")
    cells = plan_cells("mw-rlb15", quick, ["act-lora", "act"])
    assert [c.name for c in cells] == ["act-lora_fold1", "act_fold1"]
    assert cells[0].held_out == ("door-close", "pick-place", "faucet-open")
    assert cells[0].pretrain_tasks == ("window-open", "push", "window-close")  # the 150-step tasks
    paper = plan_cells("mw-rlb15", PRESETS["paper"], ["act-lora"])
    assert len(paper) == 5 and all(len(c.pretrain_tasks) == 12 for c in paper)
    assert not set(paper[2].pretrain_tasks) & set(paper[2].held_out)
    assert [len(f) for f in suite_folds("cw10")] == [2] * 5  # no folds of its own
    assert get_preset("paper", "mw-goal10").recipes["gmm-lora"].model_preset == "libero"
    assert get_preset("paper", "mw-rlb15").cameras == ("corner", "gripperPOV")
    assert get_preset("paper", "kitchen").cameras == ("front", "wrist")
    with pytest.raises(ConfigError, match="unknown policy"):
        plan_cells("mw-rlb15", quick, ["bc"])
    with pytest.raises(ConfigError, match="unknown benchmark preset"):
        get_preset("huge", "mw-rlb15")


def _probe_actions(path, skill):
    lib = SkillLibrary.open(path, device="cpu")
    rng = np.random.default_rng(0)
    policy = lib.policy(skill)
    policy.reset()
    return np.stack(
        [policy.act({"state": rng.normal(size=lib.state_dim).astype(np.float32)}) for _ in range(5)]
    )


def test_tiny_run_writes_everything_forgets_nothing_with_adapters_and_resumes(tmp_path, capsys):
    out = tmp_path / "bench"
    res = run_bench("mw-rlb15", "tiny", out, policies=["act-lora", "act"], workers=1, threads=1)
    for name in ("results.json", "tables.md", "success.png", "forgetting.png", "README.md"):
        assert (out / name).stat().st_size > 0, name
    saved = json.loads((out / "results.json").read_text())
    assert saved["suite"] == "mw-rlb15" and saved["preset"] == "tiny"
    for p in ("act-lora", "act"):
        entry = saved["policies"][p]
        assert set(entry["pretrained"]) >= {"mean", "se"} and set(entry["forgetting"]) >= {
            "mean",
            "se",
        }
        assert set(entry["finetuned"]) == {"1", "2"} and set(entry["overall"]) == {"1", "2"}
        assert set(entry["per_skill"]) == {"door-close", "pick-place", "window-open"}
    assert res["policies"]["act-lora"]["forgetting"]["mean"] == 0.0
    # The structural reason: a pretrained skill acts bitwise the same after learning with
    # adapters, and differently after the act baseline's full fine-tuning.
    skill = "window-open"
    work = out / "work"
    np.testing.assert_array_equal(
        _probe_actions(work / "act-lora_fold1" / "pretrained", skill),
        _probe_actions(work / "act-lora_fold1" / "regime2", skill),
    )
    assert not np.array_equal(
        _probe_actions(work / "act_fold1" / "pretrained", skill),
        _probe_actions(work / "act_fold1" / "regime2", skill),
    )
    tables = (out / "tables.md").read_text()
    assert (
        "| ACT-LoRA |" in tables
        and "Fine-tune Skills (2 traj.)" in tables
        and "door-close" in tables
    )
    # Pooled rates carry their Wilson interval and episode count (tiny: 1 rollout per skill).
    overall = saved["policies"]["act-lora"]["overall"]["2"]
    assert (
        overall["episodes"] == 3
        and 0 <= overall["ci95"][0] <= overall["mean"] <= overall["ci95"][1] <= 1
    )
    assert "n=3" in tables

    # No evaluation started from a layout a demonstration was recorded from.
    recorded = {ep.seed for f in (out / "demos").glob("*.hdf5") for ep in read_episodes(f).episodes}
    for name in ("act-lora_fold1", "act_fold1"):
        cell = json.loads((out / "cells" / f"{name}.json").read_text())
        evaluated = {s for seeds in cell["eval_seeds"].values() for s in seeds}
        assert set(cell["eval_seeds"]) == {*cell["pretrain_tasks"], *cell["held_out"]}
        assert evaluated and recorded and not evaluated & recorded
        assert {purpose_of(s) for s in recorded} == {"record"}
        assert {purpose_of(s) for s in evaluated} == {"evaluate"}

    # A rerun skips finished cells; a lost cell file is recomputed from its saved stages.
    cells = out / "cells"
    stamp = os.stat(cells / "act-lora_fold1.json").st_mtime_ns
    (cells / "act_fold1.json").unlink()
    again = run_bench("mw-rlb15", "tiny", out, policies=["act-lora", "act"], workers=1, threads=1)
    assert again["run"]["resumed_cells"] == 1
    assert os.stat(cells / "act-lora_fold1.json").st_mtime_ns == stamp
    assert again["policies"]["act"] == res["policies"]["act"] | {
        "seconds": again["policies"]["act"]["seconds"]
    }
    with pytest.raises(ConfigError, match="other settings"):
        run_bench("mw-rlb15", "tiny", out, policies=["act-lora"], workers=1, threads=1)


def test_cli_runs_gmm_and_rejects_bad_arguments(tmp_path, capsys):
    assert (
        main(
            [
                "bench",
                "--suite",
                "mw-rlb15",
                "--preset",
                "tiny",
                "--policies",
                "gmm-lora",
                "--out",
                str(tmp_path / "b"),
                "--workers",
                "1",
                "--threads",
                "1",
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    assert "GMM-LoRA" in printed and "forgetting" in printed
    res = json.loads((tmp_path / "b" / "results.json").read_text())
    assert res["policies"]["gmm-lora"]["forgetting"]["mean"] == 0.0
    assert main(["bench", "--suite", "nope", "--preset", "tiny", "--out", str(tmp_path / "c")]) == 2
    assert "unknown suite 'nope'" in capsys.readouterr().err


@pytest.mark.slow
def test_ray_runs_cells_on_a_local_instance(tmp_path):
    # Ray 2.61 removed local_mode; a local single-node instance runs the same code path as a
    # cluster (tasks in Ray worker processes).
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        res = run_bench(
            "mw-rlb15",
            "tiny",
            tmp_path / "r",
            policies=["act-lora"],
            ray_address="local",
            threads=1,
        )
    finally:
        ray.shutdown()
    assert (tmp_path / "r" / "cells" / "act-lora_fold1.json").exists()
    assert res["policies"]["act-lora"]["forgetting"]["mean"] == 0.0


def test_control_table_sets_each_policy_beside_itself_under_each_control_mode():
    from colada.bench.tables import control_table

    def res(pre, fine):
        stat = lambda m: {"mean": m, "se": 0.01}  # noqa: E731
        entry = {
            "pretrained": stat(pre),
            "finetuned": {"5": stat(fine)},
            "overall": {"5": stat((pre + fine) / 2)},
            "forgetting": stat(0.0),
        }
        return {"policies": {"gmm-lora": entry}}

    table = control_table({"joint": res(0.1, 0.0), "ee": res(0.6, 0.4)}).splitlines()
    assert table[0] == "| Model | Metric | joint | ee |"
    assert table[2] == "| GMM-LoRA | Pre-trained skills | 10.00 ± 1.00 | 60.00 ± 1.00 |"
    assert table[3] == "| GMM-LoRA | Fine-tune skills (5/5 traj.) | 0.00 ± 1.00 | 40.00 ± 1.00 |"
    assert len(table) == 2 + 4
