"""The sandwich kitchen: a real MuJoCo scene, the scripted experts, detectors, the suite."""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import pytest

from colada.envs import EnvOptions, get_suite, make_env
from colada.envs.kitchen import (
    SANDWICHES,
    SKILL_NAMES,
    STATE_DIM,
    STATE_LAYOUT,
    TABLE_Z,
    WORKSPACE,
    KitchenScene,
    sandwich_layers,
    sandwich_success,
)
from colada.envs.kitchen.experts import run_sandwich, run_skill
from colada.envs.kitchen.scene import HOME
from colada.errors import EnvError, UnknownNameError


def expert_until(scene: KitchenScene, skill: str, done: Callable[[], bool], limit: int) -> None:
    """Step `skill`'s expert until `done()` or `limit` steps."""
    for _ in range(limit):
        if done():
            return
        scene.step(scene.expert_action(skill))


@pytest.fixture(scope="module")
def scene() -> KitchenScene:
    s = KitchenScene()
    yield s
    s.close()


def test_suite_is_registered_with_eight_skills_and_folds() -> None:
    suite = get_suite("kitchen")
    assert suite.task_names == list(SKILL_NAMES)
    assert len(suite.task_names) == 8
    assert sorted(n for fold in suite.folds for n in fold) == sorted(SKILL_NAMES)
    assert suite.cameras == ("front", "top", "wrist")
    assert suite.task("add-ham").description == "add ham to the sandwich"


def test_state_layout_and_reset_is_seeded(scene: KitchenScene) -> None:
    a = scene.reset(3)["state"]
    b = scene.reset(3)["state"]
    c = scene.reset(4)["state"]
    assert a.dtype == np.float32 and a.shape == (STATE_DIM,) == (len(STATE_LAYOUT),)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)  # positions are randomized per seed
    lo, hi = WORKSPACE
    assert np.all(a[:3] >= lo) and np.all(a[:3] <= hi)
    assert scene.stack() == [] and scene.danger() is None


@pytest.mark.parametrize("skill", SKILL_NAMES)
def test_expert_solves_each_skill_env(skill: str) -> None:
    env = make_env("kitchen", skill)
    wins = 0
    for seed in range(3):
        obs, info = env.reset(seed=seed)
        assert env.observation_space["state"].contains(obs["state"])
        assert info["success"] is False
        for _ in range(env.task.max_steps):
            obs, reward, terminated, truncated, info = env.step(env.expert_action())
            assert info["danger"] is None, info["danger"]
            if terminated or truncated:
                break
        wins += bool(info["success"]) and reward == 1.0 and terminated
    env.close()
    assert wins == 3


def test_spreading_shows_in_the_state_cell_by_cell() -> None:
    env = make_env("kitchen", "spread-butter")
    obs, _ = env.reset(seed=0)
    cells = [i for i, name in enumerate(STATE_LAYOUT) if name.startswith("spread_cell_")]
    coverage = STATE_LAYOUT.index("spread_coverage")
    assert len(cells) == 9 and not obs["state"][cells].any()
    seen = []
    for _ in range(env.task.max_steps):
        obs, _, terminated, truncated, info = env.step(env.expert_action())
        grid = obs["state"][cells]
        if grid.any() and (not seen or not np.array_equal(grid, seen[-1])):
            seen.append(grid.copy())
        if terminated or truncated:
            break
    env.close()
    assert info["success"]
    assert len(seen) >= 3  # cells are buttered a few at a time, as the strokes pass
    assert all(np.all(b >= a) for a, b in itertools.pairwise(seen))  # and stay buttered
    assert obs["state"][coverage] == pytest.approx(seen[-1].mean())


def test_preconditions_vary_the_stack() -> None:
    env = make_env("kitchen", "add-cheese")
    stacks = []
    for seed in range(8):
        env.reset(seed=seed)
        stacks.append(env.scene.stack())
    env.close()
    assert all(s[0] == "bottom-bread" and "cheese" not in s for s in stacks)
    assert len({len(s) for s in stacks}) >= 2  # different stack heights


def test_same_seed_same_episode() -> None:
    runs = []
    for _ in range(2):
        env = make_env("kitchen", "add-lettuce")
        obs, _ = env.reset(seed=9)
        states = [obs["state"]]
        for _ in range(40):
            obs, *_ = env.step(env.expert_action())
            states.append(obs["state"])
        runs.append(np.stack(states))
        env.close()
    np.testing.assert_array_equal(runs[0], runs[1])


def test_doing_nothing_does_not_succeed() -> None:
    env = make_env("kitchen", "add-cheese")
    env.reset(seed=0)
    for _ in range(30):
        _, _, terminated, _, info = env.step(np.zeros(4, dtype=np.float32))
    assert not terminated and info["success"] is False


def test_full_sandwich_stack_matches_the_plan(scene: KitchenScene) -> None:
    scene.reset(11)
    plan = SANDWICHES["ham-and-cheese"]
    results = run_sandwich(scene, plan.skills)
    assert [r[0] for r in results] == [True] * len(plan.skills)
    assert scene.stack() == ["bottom-bread", "butter", "ham", "cheese", "top-bread"] == plan.layers
    assert scene.track.cut
    assert sandwich_success(scene, "ham-and-cheese")
    assert not sandwich_success(scene, "veggie")
    assert scene.tool_in_holder("knife") and scene.tool_in_holder("spatula")


def test_sandwich_by_person_and_order_matters(scene: KitchenScene) -> None:
    scene.reset(5)
    for skill in SANDWICHES["veggie"].skills:
        scene.start_skill(skill)
        scene.apply_by_person(skill)
        assert scene.skill_success(skill), skill
    assert sandwich_success(scene, "veggie")
    assert scene.stack() == sandwich_layers(SANDWICHES["veggie"].skills)
    scene.reset(5)
    for skill in (
        "place-bottom-bread",
        "add-tomato",
        "add-lettuce",
        "add-cheese",
        "place-top-bread",
    ):
        scene.apply_by_person(skill)
    assert not sandwich_success(scene, "veggie")  # lettuce and tomato swapped


def test_robot_and_person_steps_compose(scene: KitchenScene) -> None:
    scene.reset(2)
    scene.apply_by_person("place-bottom-bread")
    assert run_skill(scene, "spread-butter")[0]
    scene.apply_by_person("add-ham")
    assert run_skill(scene, "add-cheese")[0]
    scene.apply_by_person("place-top-bread")
    assert run_skill(scene, "cut-sandwich")[0]
    assert sandwich_success(scene, "ham-and-cheese")


def test_driving_the_hand_into_the_table_is_dangerous(scene: KitchenScene) -> None:
    scene.reset(0)
    for _ in range(14):  # off the plate, over bare table
        _, info = scene.step(np.array([1.0, 0.0, 0.0, -1.0]))
        assert info["danger"] is None
    reasons = []
    for _ in range(40):
        _, info = scene.step(np.array([0.0, 0.0, -1.0, -1.0]))
        reasons.append(info["danger"])
    hits = [r for r in reasons if r]
    assert hits and hits[-1].startswith("the hand struck the table")
    assert reasons[0] is None  # quiet until contact
    assert scene.tcp()[2] < TABLE_Z + 0.01
    scene.reset(0)
    for _ in range(40):  # straight down from home lands on the plate
        _, info = scene.step(np.array([0.0, 0.0, -1.0, -1.0]))
    assert info["danger"] and "plate" in info["danger"]


def test_knocked_off_food_is_dangerous(scene: KitchenScene) -> None:
    scene.reset(0)
    assert scene.danger() is None
    scene._teleport("ham", np.array([0.9, 0.6, -0.2]))  # as if swept off the edge
    _, info = scene.step(np.zeros(4))
    assert info["danger"] == "the ham fell off the table"


def test_grasp_assist_needs_the_hand_on_the_item(scene: KitchenScene) -> None:
    scene.reset(0)
    for _ in range(15):  # close the gripper in mid-air: nothing to hold
        scene.step(np.array([0.0, 0.0, 0.0, 1.0]))
    assert scene.held is None
    expert_until(scene, "place-bottom-bread", lambda: scene.held is not None, 200)  # goes to the bread, closes on it
    assert scene.held == "bottom-bread"
    z0 = scene.food_pos("bottom-bread")[2]
    for _ in range(10):
        scene.step(np.array([0.0, 0.0, 1.0, 1.0]))
    assert scene.food_pos("bottom-bread")[2] > z0 + 0.03  # carried up with the hand (which lags its mocap target)
    for _ in range(25):
        scene.step(np.array([0.0, 0.0, 0.0, -1.0]))
    assert scene.held is None and scene.food_pos("bottom-bread")[2] < z0 + 0.01  # dropped


def test_a_tool_is_released_only_at_its_holder(scene: KitchenScene) -> None:
    scene.reset(0)
    scene.start_skill("cut-sandwich")
    scene.apply_by_person("place-bottom-bread")
    expert_until(scene, "cut-sandwich", lambda: scene.held == "knife", 120)
    assert scene.held == "knife"
    for _ in range(8):
        scene.step(np.array([0.0, -1.0, 0.5, 1.0]))
    for _ in range(5):
        scene.step(np.array([0.0, 0.0, 0.0, -1.0]))
    assert scene.held == "knife"  # away from the holder the latch holds


def test_going_home_puts_a_tool_left_in_the_hand_back_first(scene: KitchenScene) -> None:
    # A spreading skill that failed halfway leaves the spatula in the hand, away from its holder.
    scene.reset(1)
    scene.apply_by_person("place-bottom-bread")
    scene.start_skill("spread-butter")
    expert_until(scene, "spread-butter", lambda: scene.track.butter_loaded, 200)
    assert scene.held == "spatula" and not scene.tool_in_holder("spatula")
    steps = 0
    while (action := scene.home_action()) is not None and steps < 400:
        _, info = scene.step(action)
        assert info["danger"] is None
        steps += 1
    assert scene.home_action() is None and scene.held is None
    assert scene.tool_in_holder("spatula")
    assert np.linalg.norm(scene.tcp() - HOME) < 0.015


def test_bad_inputs_raise_typed_errors(scene: KitchenScene) -> None:
    with pytest.raises(EnvError, match="4 finite floats"):
        scene.step(np.array([0.0, np.nan, 0.0, 0.0]))
    with pytest.raises(EnvError, match="4 finite floats"):
        scene.step(np.zeros(3))
    with pytest.raises(UnknownNameError, match="no skill 'make-tea'"):
        scene.start_skill("make-tea")
    with pytest.raises(UnknownNameError, match="no camera"):
        make_env("kitchen", "add-ham", cameras=("side",))
    with pytest.raises(UnknownNameError, match="unknown sandwich"):
        sandwich_success(scene, "reuben")


def test_image_observations() -> None:
    env = make_env(
        "kitchen",
        "add-ham",
        options=EnvOptions(cameras=("front", "wrist"), image_size=32, object_state=False),
    )
    obs, _ = env.reset(seed=0)
    assert obs["state"].shape == (4,)
    for cam in ("front", "wrist"):
        img = obs[f"{cam}_rgb"]
        assert img.shape == (32, 32, 3) and img.dtype == np.uint8 and img.std() > 1.0
        assert env.observation_space[f"{cam}_rgb"].contains(img)
    obs, *_ = env.step(env.expert_action())
    assert set(obs) == {"state", "front_rgb", "wrist_rgb"}
    env.close()


@pytest.mark.slow
@pytest.mark.parametrize("skill", SKILL_NAMES)
def test_expert_success_over_twenty_seeds(skill: str) -> None:
    env = make_env("kitchen", skill)
    wins = 0
    for seed in range(20):
        env.reset(seed=seed)
        while True:
            _, _, terminated, truncated, info = env.step(env.expert_action())
            if terminated or truncated:
                break
        wins += bool(info["success"])
    env.close()
    assert wins >= 19  # >= 95%


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SANDWICHES))
def test_expert_makes_every_sandwich(name: str) -> None:
    scene = KitchenScene()
    wins = 0
    for seed in range(10):
        scene.reset(seed)
        run_sandwich(scene, SANDWICHES[name].skills)
        wins += sandwich_success(scene, name)
    assert wins >= 9
