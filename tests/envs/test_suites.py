"""The three Meta-World suites: registry, folds, descriptions, observations, seeding."""

from __future__ import annotations

import numpy as np
import pytest

from colada.envs import EnvOptions, get_suite, list_suites, make_env
from colada.errors import ConfigError, EnvError, UnknownNameError


def test_suites_registered_with_folds_covering_every_task_once():
    names = {s.name for s in list_suites()}
    assert {"mw-rlb15", "mw-goal10", "cw10"} <= names
    for name, n_tasks, n_folds in (("mw-rlb15", 15, 5), ("mw-goal10", 10, 5), ("cw10", 10, 0)):
        spec = get_suite(name)
        assert len(spec.tasks) == n_tasks
        assert len(spec.folds) == n_folds
        if spec.folds:
            in_folds = [t for fold in spec.folds for t in fold]
            assert sorted(in_folds) == sorted(spec.task_names)
    assert get_suite("mw-rlb15").fold(1) == ("door-close", "pick-place", "faucet-open")
    assert get_suite("mw-goal10").fold(5) == ("reach-wall", "stick-push")


def test_every_task_has_a_distinct_one_line_description():
    for spec in list_suites():
        if not spec.name.startswith(("mw-", "cw")):
            continue
        descriptions = [t.description for t in spec.tasks]
        assert len(set(descriptions)) == len(descriptions), spec.name
        for t in spec.tasks:
            assert (
                t.description
                and "\n" not in t.description
                and t.description == t.description.lower()
            )
            assert t.name == t.name.lower() and " " not in t.name
            assert 0 < t.max_steps <= 500


def test_unknown_names_and_cameras_are_typed_errors():
    with pytest.raises(UnknownNameError, match="unknown suite 'nope'"):
        get_suite("nope")
    with pytest.raises(UnknownNameError, match="no task 'fly'"):
        make_env("mw-rlb15", "fly")
    with pytest.raises(UnknownNameError, match="no camera 'fisheye'"):
        make_env("mw-rlb15", "push", EnvOptions(cameras=("fisheye",)))
    with pytest.raises(ConfigError):
        EnvOptions(image_size=4)


def test_state_layout_follows_the_options():
    full = make_env("mw-rlb15", "push", EnvOptions())
    proprio = make_env("mw-rlb15", "push", EnvOptions(object_state=False, goal=False))
    try:
        obs, _ = full.reset(seed=3)
        small, _ = proprio.reset(seed=3)
        assert obs["state"].dtype == np.float32 and obs["state"].shape == (21,)
        assert small["state"].shape == (4,)
        np.testing.assert_array_equal(obs["state"][:4], small["state"])  # hand xyz + gripper
        # goal is the last 3 values and equals the env's true goal (visible in mw-rlb15)
        np.testing.assert_allclose(obs["state"][-3:], full.goal_position, atol=1e-6)
        assert full.observation_space["state"].shape == (21,)
        assert full.action_space.shape == (4,)
        assert full.fps == pytest.approx(80.0)
    finally:
        full.close()
        proprio.close()


def test_seeded_resets_are_reproducible_and_vary_with_the_seed():
    a = make_env("mw-rlb15", "pick-place")
    b = make_env("mw-rlb15", "pick-place")
    try:
        oa, _ = a.reset(seed=11)
        ob, _ = b.reset(seed=11)
        np.testing.assert_array_equal(oa["state"], ob["state"])
        oc, _ = a.reset(seed=12)
        assert not np.allclose(oa["state"][4:7], oc["state"][4:7])  # the puck moved
        assert not np.allclose(oa["state"][-3:], oc["state"][-3:])  # and the goal
    finally:
        a.close()
        b.close()


def test_goal10_hides_a_fixed_shared_goal():
    goals = []
    for task in ("reach", "pick-place"):
        env = make_env("mw-goal10", task, EnvOptions(goal=True))
        try:
            objs = []
            for seed in (1, 2):
                obs, _ = env.reset(seed=seed)
                assert obs["state"].shape == (18,)  # goal omitted even when asked for
                goals.append(env.goal_position)
                objs.append(obs["state"][4:7])
            assert not np.allclose(objs[0], objs[1])  # objects still vary
        finally:
            env.close()
    for g in goals:
        np.testing.assert_allclose(g, (0.0, 0.85, 0.05), atol=1e-6)


def test_step_validates_actions_and_episode_end():
    env = make_env("mw-rlb15", "door-close")
    try:
        with pytest.raises(EnvError, match="reset"):
            env.step(np.zeros(4, np.float32))
        env.reset(seed=0)
        with pytest.raises(EnvError, match="4 floats"):
            env.step(np.zeros(3, np.float32))
        with pytest.raises(EnvError, match="NaN"):
            env.step(np.array([np.nan, 0, 0, 0], np.float32))
        truncated = False
        for _ in range(env.task.max_steps):
            _, _, _, truncated, _ = env.step(np.zeros(4, np.float32))
        assert truncated
        with pytest.raises(EnvError, match="ended"):
            env.step(np.zeros(4, np.float32))
    finally:
        env.close()


def test_every_builtin_suite_is_found_after_importing_one_directly():
    # A fresh interpreter that imports the kitchen first must still find the Meta-World suites.
    import subprocess
    import sys

    code = "import colada.envs.kitchen; from colada.envs import get_suite; print(get_suite('mw-rlb15').name)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip().endswith("mw-rlb15")
