"""The sandwich kitchen on the FR3: a real MuJoCo scene, the scripted experts, detectors, the suite."""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import pytest

from colada.envs import EnvOptions, get_suite, make_env
from colada.envs.kitchen import (
    ACTION_DIM,
    FOOD,
    PROPRIO_DIM,
    SANDWICHES,
    SKILL_NAMES,
    STATE_DIM,
    STATE_LAYOUT,
    TABLE_Z,
    TOOLS,
    WORKSPACE,
    KitchenScene,
    sandwich_layers,
    sandwich_success,
)
from colada.envs.kitchen.experts import run_sandwich, run_scripted, run_skill
from colada.envs.kitchen.scene import HOME, MAX_EE_STEP, MAX_JOINT_STEP
from colada.errors import EnvError, UnknownNameError
from colada.skills.build import state_overrides


def ee(scene: KitchenScene, dx: float, dy: float, dz: float, grip: float) -> np.ndarray:
    """A joint-position action that moves the commanded fingertips by (dx, dy, dz) cm."""
    return scene.ee_action(np.array([dx, dy, dz, grip]))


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
    assert STATE_LAYOUT[:PROPRIO_DIM] == (*(f"joint_{i}" for i in range(1, 8)), "gripper_width")
    lo, hi = scene.joint_limits()
    assert np.all(a[:7] > lo) and np.all(a[:7] < hi)
    wlo, whi = WORKSPACE
    assert np.all(scene.tcp() >= wlo) and np.all(scene.tcp() <= whi)
    assert scene.stack() == [] and scene.danger() is None


def test_the_state_does_not_depend_on_the_running_skill(scene: KitchenScene) -> None:
    # What a policy sees is the table, never which skill runs (the adapter must tell them apart).
    assert not [n for n in STATE_LAYOUT if n.startswith(("focus", "dest", "current"))]
    states = []
    for skill in ("add-tomato", "add-lettuce", "cut-sandwich"):
        scene.reset(7)
        scene.apply_by_person("place-bottom-bread")
        scene.start_skill(skill)
        states.append(scene.observe()["state"])
    np.testing.assert_array_equal(states[0], states[1])
    np.testing.assert_array_equal(states[0], states[2])
    tomato = STATE_LAYOUT.index("tomato_x")
    np.testing.assert_allclose(
        states[0][tomato : tomato + 3], scene.food_pos("tomato") - scene.tcp(), atol=1e-6
    )


def test_the_suite_tells_a_policy_where_each_object_block_lies() -> None:
    off, count, width = get_suite("kitchen").state_objects
    names = (*FOOD, *TOOLS)
    assert count == len(names) and width == 7
    for i, name in enumerate(names):
        block = STATE_LAYOUT[off + i * width : off + (i + 1) * width]
        assert block == tuple(f"{name}_{a}" for a in ("x", "y", "z", "qw", "qx", "qy", "qz"))
    # ACT gives each block a token; GMM-LoRA has no such field and gets nothing.
    assert state_overrides("act-lora", (off, count, width)) == {"state_objects": (off, count, 7)}
    assert state_overrides("gmm-lora", (off, count, width)) == {}


def test_joint_targets_move_the_arm_within_the_step_limit(scene: KitchenScene) -> None:
    scene.reset(0)
    q = scene.joint_targets()
    wrist = q.copy()
    wrist[6] += 0.5  # half a radian on the last joint, which moves the fingertips hardly at all
    scene.step(np.append(wrist, -1.0))
    np.testing.assert_allclose(scene.joint_targets(), q + np.eye(7)[6] * MAX_JOINT_STEP, atol=1e-9)
    start = scene.command_point()
    scene.step(np.append(q + 0.5, -1.0))  # half a radian on every joint: a big hand motion
    assert 0.002 < np.linalg.norm(scene.command_point() - start) <= MAX_EE_STEP + 1e-9
    scene.reset(0)
    start = scene.tcp()
    for _ in range(30):
        scene.step(ee(scene, 0.0, 0.0, 1.0, -1.0))  # 1 cm up per step
    assert scene.tcp()[2] - start[2] > 0.2
    np.testing.assert_allclose(scene.tcp()[:2], start[:2], atol=0.01)  # straight up, hand down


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


def test_a_tool_skill_starts_with_its_tool_fetched_and_its_put_back_is_scripted() -> None:
    env = make_env("kitchen", "cut-sandwich")
    env.reset(seed=0)
    scene = env.scene
    assert scene.held == "knife" and scene.tool_pos("knife")[2] > 0.15  # fetched, over its holder
    for _ in range(env.task.max_steps):
        _, _, terminated, truncated, info = env.step(env.expert_action())
        if terminated or truncated:
            break
    assert info["success"] and scene.track.cut and scene.held == "knife"
    assert run_scripted(scene, scene.home_action) > 0
    assert scene.tool_in_holder("knife") and scene.held is None
    env.close()


def test_spreading_shows_in_the_state_cell_by_cell() -> None:
    env = make_env("kitchen", "spread-butter")
    obs, _ = env.reset(seed=0)
    cells = [i for i, name in enumerate(STATE_LAYOUT) if name.startswith("spread_cell_")]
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
    assert env.scene.spread_coverage("bottom-bread") == pytest.approx(seen[-1].mean())
    # The spread took the spatula's butter: the next skill sees what its demonstrations saw
    # after a person's spreading, an unloaded spatula.
    loaded = STATE_LAYOUT.index("butter_loaded")
    assert obs["state"][loaded] == 0.0 and not env.scene.track.butter_loaded


def test_preconditions_vary_the_stack() -> None:
    env = make_env("kitchen", "add-cheese")
    stacks = []
    for seed in range(8):
        env.reset(seed=seed)
        stacks.append(env.scene.stack())
    env.close()
    assert all(s[0] == "bottom-bread" and "cheese" not in s for s in stacks)
    assert len({len(s) for s in stacks}) >= 2  # different stack heights


def test_preconditions_butter_like_a_robot_leaving_a_cell_or_two_bare() -> None:
    from colada.envs.kitchen.scene import SPREAD_DONE

    env = make_env("kitchen", "add-ham")
    covered = []
    for seed in range(16):
        env.reset(seed=seed)
        covered += [float(cells.mean()) for cells in env.scene.track.spread.values()]
    env.close()
    assert covered and min(covered) >= SPREAD_DONE  # still buttered (the stack says so)
    assert len(set(covered)) >= 2  # not always every cell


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
    hold = np.append(env.scene.joint_targets(), -1.0).astype(np.float32)
    for _ in range(30):
        _, _, terminated, _, info = env.step(hold)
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
    assert scene.held == "knife" and not sandwich_success(scene, "ham-and-cheese")  # knife in hand
    run_scripted(scene, scene.home_action)  # the scripted put-back
    assert scene.tool_in_holder("knife") and sandwich_success(scene, "ham-and-cheese")


def test_driving_the_hand_into_the_table_is_dangerous(scene: KitchenScene) -> None:
    scene.reset(0)
    for _ in range(14):  # off the plate, over bare table
        _, info = scene.step(ee(scene, 1.0, 0.0, 0.0, -1.0))
        assert info["danger"] is None
    reasons = []
    for _ in range(40):
        _, info = scene.step(ee(scene, 0.0, 0.0, -1.0, -1.0))
        reasons.append(info["danger"])
    hits = [r for r in reasons if r]
    assert hits and hits[-1].startswith("the hand struck the table")
    assert reasons[0] is None  # quiet until contact
    assert scene.tcp()[2] < TABLE_Z + 0.01
    scene.reset(0)
    over_plate = scene.plate_center() + np.array([0.0, 0.0, 0.15])
    for _ in range(40):
        scene.step(scene.action_for_point(over_plate, -1.0))
    for _ in range(40):
        _, info = scene.step(ee(scene, 0.0, 0.0, -1.0, -1.0))
    assert info["danger"] and "plate" in info["danger"]


def test_knocked_off_food_is_dangerous(scene: KitchenScene) -> None:
    scene.reset(0)
    assert scene.danger() is None
    scene._teleport("ham", np.array([0.9, 0.6, -0.2]))  # as if swept off the edge
    _, info = scene.step(ee(scene, 0.0, 0.0, 0.0, -1.0))
    assert info["danger"] == "the ham fell off the table"


def test_the_arm_pushes_food_it_runs_into(scene: KitchenScene) -> None:
    scene.reset(0)
    ham = scene.food_pos("ham")
    for goal in (
        ham + np.array([0.0, 0.07, 0.1]),
        ham + np.array([0.0, 0.07, 0.012]),
    ):  # closed hand down beside the ham
        for _ in range(60):
            scene.step(scene.action_for_point(goal, 1.0))
    assert scene.danger() is None and scene.held is None
    for _ in range(20):  # then sweeps along -y through where the ham lies
        scene.step(ee(scene, 0.0, -1.0, 0.0, 1.0))
    assert scene.food_pos("ham")[1] < ham[1] - 0.03  # pushed, not passed through


def test_a_grasp_needs_both_fingers_on_the_item(scene: KitchenScene) -> None:
    scene.reset(0)
    for _ in range(15):  # close the gripper in mid-air: nothing to hold
        scene.step(ee(scene, 0.0, 0.0, 0.0, 1.0))
    assert scene.held is None
    scene.reset(0)
    bread = scene.food_pos("bottom-bread")
    # Down beside the bread, one finger over it: closing touches it with one pad only.
    goal = bread + np.array([0.055, 0.0, 0.0105])
    for _ in range(120):
        scene.step(scene.action_for_point(goal, -1.0))
    for _ in range(20):
        scene.step(ee(scene, 0.0, 0.0, 0.0, 1.0))
    assert scene.held is None
    scene.reset(0)
    expert_until(scene, "place-bottom-bread", lambda: scene.held is not None, 200)
    assert scene.held == "bottom-bread"
    z0 = scene.food_pos("bottom-bread")[2]
    for _ in range(10):
        scene.step(ee(scene, 0.0, 0.0, 1.0, 1.0))
    assert scene.food_pos("bottom-bread")[2] > z0 + 0.03  # carried up with the hand
    for _ in range(25):
        scene.step(ee(scene, 0.0, 0.0, 0.0, -1.0))
    assert (
        scene.held is None and scene.food_pos("bottom-bread")[2] < z0 + 0.01
    )  # fell under physics


def test_a_tool_let_go_away_from_its_holder_falls(scene: KitchenScene) -> None:
    scene.reset(0)
    scene.apply_by_person("place-bottom-bread")
    scene.start_skill("cut-sandwich")
    expert_until(scene, "cut-sandwich", lambda: scene.held == "knife", 200)
    assert scene.held == "knife"
    for _ in range(12):
        scene.step(ee(scene, 0.0, -1.0, 0.5, 1.0))
    z = scene.tool_pos("knife")[2]
    for _ in range(40):
        scene.step(ee(scene, 0.0, 0.0, 0.0, -1.0))
    assert scene.held is None and not scene.tool_in_holder("knife")
    assert scene.tool_pos("knife")[2] < z - 0.03  # no teleport home: it dropped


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
    with pytest.raises(EnvError, match=f"{ACTION_DIM} finite floats"):
        scene.step(np.array([0.0, np.nan, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
    with pytest.raises(EnvError, match=f"{ACTION_DIM} finite floats"):
        scene.step(np.zeros(4))
    with pytest.raises(UnknownNameError, match="unknown kitchen control"):
        KitchenScene(control="torque")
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
    assert obs["state"].shape == (PROPRIO_DIM,)
    for cam in ("front", "wrist"):
        img = obs[f"{cam}_rgb"]
        assert img.shape == (32, 32, 3) and img.dtype == np.uint8 and img.std() > 1.0
        assert env.observation_space[f"{cam}_rgb"].contains(img)
    obs, *_ = env.step(env.expert_action())
    assert set(obs) == {"state", "front_rgb", "wrist_rgb"}
    assert env.scene.observe()["state"].shape == (PROPRIO_DIM,)  # a session's scene says the same
    env.close()
    scene = KitchenScene(object_state=False)
    full = KitchenScene()
    assert np.array_equal(scene.observe()["state"], full.observe()["state"][:PROPRIO_DIM])
    scene.close()
    full.close()


def test_end_effector_control_mode_runs_the_same_experts() -> None:
    env = make_env("kitchen", "add-tomato", options=EnvOptions(control="ee"))
    assert env.action_space.shape == (4,)
    env.reset(seed=1)
    for _ in range(env.task.max_steps):
        action = env.expert_action()
        assert action.shape == (4,) and np.all(np.abs(action) <= 1.0)
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    env.close()
    assert info["success"]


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
