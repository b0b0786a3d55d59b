"""evaluate(): success at any step, binomial standard error, workers, videos."""

from __future__ import annotations

import functools

import imageio.v2 as imageio
import numpy as np
import pytest

from colada.envs import EnvOptions
from colada.envs.rollout import evaluate, expert_policy
from colada.envs.seeds import layout_seeds
from colada.errors import ConfigError, UnknownNameError


class ConstantPolicy:
    """Pushes the hand in one direction: never solves a task."""

    def __init__(self, action: tuple[float, ...]) -> None:
        self.action = np.asarray(action, np.float32)
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        assert obs["state"].dtype == np.float32
        return self.action


def constant_policy(skill: str, action: tuple[float, ...] = (0.0, 0.0, 1.0, 0.0)) -> ConstantPolicy:
    return ConstantPolicy(action)


def test_expert_scores_one_and_a_useless_policy_zero():
    res = evaluate(expert_policy, "mw-rlb15", ["door-close"], 3, seed=1)
    r = res["skills"]["door-close"]
    assert res["suite"] == "mw-rlb15" and res["episodes"] == 3
    assert r["success_rate"] == 1.0 and r["stderr"] == 0.0 and r["n"] == 3
    assert all(0 < n < 150 for n in r["lengths"])  # ended at the first success
    assert r["seeds"] == layout_seeds("evaluate", 1, 3, task="door-close")

    bad = evaluate(constant_policy, "mw-rlb15", ["push"], 2, max_steps=20)
    b = bad["skills"]["push"]
    assert b["success_rate"] == 0.0 and b["lengths"] == [20, 20]


def test_stderr_is_the_binomial_standard_error():
    # Cut the expert off between its episode lengths, so some episodes succeed and some fail.
    full = evaluate(expert_policy, "mw-rlb15", ["door-close"], 4, seed=3)["skills"]["door-close"]
    lengths = sorted(full["lengths"])
    assert len(set(lengths)) > 1
    cut = lengths[len(lengths) // 2 - 1]
    res = evaluate(expert_policy, "mw-rlb15", ["door-close"], 4, seed=3, max_steps=cut)["skills"][
        "door-close"
    ]
    p = sum(n <= cut for n in full["lengths"]) / 4
    assert 0 < p < 1 and res["success_rate"] == pytest.approx(p)
    assert res["successes"] == [n <= cut for n in full["lengths"]]
    assert res["stderr"] == pytest.approx(np.sqrt(p * (1 - p) / 4))


def test_workers_give_the_same_results_as_one_process():
    one = evaluate(expert_policy, "mw-rlb15", ["door-close", "push"], 2, seed=9)
    # A functools.partial factory, as the skill library passes one, crosses the process boundary.
    two = evaluate(
        functools.partial(expert_policy), "mw-rlb15", ["door-close", "push"], 2, seed=9, workers=2
    )
    assert one["skills"] == two["skills"]


def test_videos_are_written_for_the_first_episodes(tmp_path):
    res = evaluate(
        expert_policy,
        "mw-rlb15",
        ["door-close"],
        2,
        video_dir=tmp_path,
        video_episodes=1,
        video_size=64,
    )
    videos = res["skills"]["door-close"]["videos"]
    assert len(videos) == 1 and "success" in videos[0]
    frames = [f for f in imageio.get_reader(videos[0])]  # list() trips on ffmpeg's len() = inf
    assert len(frames) >= 5 and frames[0].shape[:2] == (64, 64)
    assert np.asarray(frames[-1]).std() > 10


def test_bad_arguments_are_typed_errors(tmp_path):
    with pytest.raises(UnknownNameError):
        evaluate(expert_policy, "mw-rlb15", ["nope"], 1)
    with pytest.raises(ConfigError):
        evaluate(expert_policy, "mw-rlb15", ["push"], 0)
    with pytest.raises(UnknownNameError, match="camera"):
        evaluate(expert_policy, "mw-rlb15", ["push"], 1, video_dir=tmp_path, video_camera="fisheye")
    with pytest.raises(UnknownNameError):
        evaluate(expert_policy, "mw-rlb15", ["push"], 1, EnvOptions(cameras=("fisheye",)))
