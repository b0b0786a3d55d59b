"""Scripted experts solve their tasks (a fast subset; benchmarks/bench_experts.py does all)."""

from __future__ import annotations

import numpy as np
import pytest

from colada.envs import EnvOptions, make_env

# One easy task, the tasks whose variation ranges we fixed, and a hidden-goal one.
CASES = [
    ("mw-rlb15", "door-close"),
    ("mw-rlb15", "door-open"),
    ("mw-rlb15", "disassemble"),
    ("mw-goal10", "push"),
]


@pytest.mark.parametrize(("suite", "task"), CASES)
def test_expert_succeeds_on_seeded_episodes(suite, task):
    env = make_env(suite, task, EnvOptions(object_state=True))
    try:
        for seed in (101, 102):
            env.reset(seed=seed)
            success = False
            for _ in range(env.task.max_steps):
                action = env.expert_action()
                assert action.dtype == np.float32 and action.shape == (4,)
                assert np.all(np.abs(action) <= 1.0)
                _, _, _, truncated, info = env.step(action)
                if info["success"]:
                    success = True
                    break
                if truncated:
                    break
            assert success, f"{suite}/{task} seed {seed}"
    finally:
        env.close()


def test_doing_nothing_does_not_succeed():
    # The success signal must not be trivially true.
    env = make_env("mw-rlb15", "push")
    try:
        env.reset(seed=0)
        for _ in range(30):
            _, _, _, _, info = env.step(np.zeros(4, np.float32))
            assert not info["success"]
    finally:
        env.close()


def test_action_noise_perturbs_execution_deterministically():
    def final_state(noise: float, seed: int) -> np.ndarray:
        env = make_env("mw-rlb15", "push", EnvOptions(action_noise=noise))
        try:
            env.reset(seed=seed)
            for _ in range(20):
                obs, *_ = env.step(np.array([0.5, 0.0, 0.0, 0.0], np.float32))
            return obs["state"]
        finally:
            env.close()

    clean = final_state(0.0, 4)
    noisy = final_state(0.3, 4)
    assert not np.allclose(clean[:3], noisy[:3])
    np.testing.assert_array_equal(noisy, final_state(0.3, 4))
