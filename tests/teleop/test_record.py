"""Recording teleoperated demonstrations in the real MuJoCo kitchen."""

from __future__ import annotations

import numpy as np
import pytest

from colada.data.episodes import EpisodeFile, read_episodes, write_episodes
from colada.envs.base import EnvOptions, make_env
from colada.errors import ConfigError
from colada.teleop import (
    KeyboardTeleop,
    RecordedKeys,
    ReplaySpaceMouse,
    ScriptedTeleop,
    SpaceMouseTeleop,
    TeleopError,
    TwistMapping,
    record_teleop_demo,
)

SKILL = "place-bottom-bread"


@pytest.fixture(scope="module")
def env():
    e = make_env("kitchen", SKILL)
    yield e
    e.close()


def test_scripted_teleop_records_a_successful_demo(env, tmp_path):
    teleop = ScriptedTeleop(env)
    ep = record_teleop_demo(env, teleop, max_steps=200, seed=5, tail_steps=2)
    assert ep.success and 10 < len(ep) < 200
    assert ep.obs["state"].shape == (len(ep), env.observation_space["state"].shape[0])
    assert ep.actions.shape == (len(ep), 8) and ep.seed == 5  # the FR3's joint targets + gripper
    assert teleop.time_cost_s == pytest.approx(20.0 + len(ep) / 10.0)
    path = write_episodes(
        tmp_path / "t.hdf5", EpisodeFile([ep], suite="kitchen", task=SKILL, skill=SKILL)
    )
    back = read_episodes(path)
    np.testing.assert_array_equal(back.episodes[0].actions, ep.actions)


def test_scripted_noise_is_the_envs_executed_and_not_recorded(env):
    # One noise semantics for every scripted demonstration (DART): the env perturbs what it
    # executes, the recorder keeps the clean action the teleoperator sent.
    noisy = make_env("kitchen", SKILL, EnvOptions(action_noise=0.5))
    a = record_teleop_demo(noisy, ScriptedTeleop(noisy), 30, seed=0)
    b = record_teleop_demo(noisy, ScriptedTeleop(noisy), 30, seed=0)
    clean = record_teleop_demo(env, ScriptedTeleop(env), 30, seed=0)
    targets = []
    for e in (env, noisy):  # the same first action, executed by each
        e.reset(seed=0)
        e.step(a.actions[0])
        targets.append(e.scene.joint_targets())
    noisy.close()
    np.testing.assert_array_equal(a.actions, b.actions)  # seeded by the take
    np.testing.assert_array_equal(a.actions[0], clean.actions[0])  # the expert's, unperturbed
    assert np.abs(targets[0] - targets[1]).max() > 1e-4  # executed perturbed
    assert np.all(np.abs(a.actions[:, -1]) <= 1.0)  # the gripper command stays in range
    assert 0.0 < np.abs(a.actions[:, :7] - clean.actions[:, :7]).max() < 0.1  # a shaky hand


def test_spacemouse_replay_moves_the_kitchen_hand():
    from colada.envs.kitchen import KitchenScene

    scene = KitchenScene()
    try:
        start = scene.tcp().copy()
        events = [{"t": 0.0, "buttons": [0, 0]}]  # held still first: not recorded
        events += [{"t": 0.1 * i, "x": 1.0, "z": 0.6, "buttons": [1, 0]} for i in range(1, 11)]
        events += [{"t": 2.0, "buttons": [0, 1]}]  # done
        teleop = SpaceMouseTeleop(ReplaySpaceMouse(events), TwistMapping())
        ep = record_teleop_demo(scene, teleop, max_steps=100)
        assert len(ep) == 10 and not ep.success
        moved = scene.tcp() - start
        assert moved[0] > 0.04 and moved[2] > 0.02 and abs(moved[1]) < 0.01
        # The device's twist was executed and recorded as the FR3's joint targets.
        assert ep.actions.shape == (10, 8) and ep.actions[0, -1] == -1.0
        assert np.abs(np.diff(ep.actions[:, :7], axis=0)).max() > 1e-3  # the targets moved
    finally:
        scene.close()


def test_keyboard_abort_raises(env):
    teleop = KeyboardTeleop(RecordedKeys([["w"], ["w"], ["q"]]))
    with pytest.raises(TeleopError, match="aborted"):
        record_teleop_demo(env, teleop, max_steps=50, seed=0)


def test_never_engaged_teleop_gives_a_clear_error(env):
    teleop = SpaceMouseTeleop(ReplaySpaceMouse([{"t": 0.0, "buttons": [0, 0]}] * 5))
    with pytest.raises(TeleopError, match="no actions"):
        record_teleop_demo(env, teleop, max_steps=5, seed=0, max_idle_ticks=3)


def test_bad_arguments(env):
    with pytest.raises(ConfigError, match="max_steps"):
        record_teleop_demo(env, ScriptedTeleop(env), 0)
    with pytest.raises(TeleopError, match="expert_action"):
        ScriptedTeleop(object())


def test_tick_is_called_every_tick(env):
    ticks: list[int] = []
    teleop = KeyboardTeleop(RecordedKeys([["w"], [" "], [" "], ["d"], ["\n"]]))
    ep = record_teleop_demo(env, teleop, 50, seed=0, tick=lambda: ticks.append(1))
    assert len(ep) == 3 and len(ticks) == 5  # the tick that re-engages records a still step


def test_no_reset_needs_an_observable_target(env):
    with pytest.raises(ConfigError, match="no observe"):
        record_teleop_demo(env, ScriptedTeleop(env), 5, reset=False)
