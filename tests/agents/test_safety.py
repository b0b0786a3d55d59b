"""The safety monitor: stops a policy driving into the table before it strikes, and never
stops the scripted experts."""

from __future__ import annotations

import numpy as np
import pytest

from colada.agents.demo import kitchen_limits
from colada.agents.safety import SafetyLimits, SafetyMonitor
from colada.envs.kitchen import TABLE_Z, KitchenScene
from colada.errors import ConfigError, SafetyViolation


@pytest.fixture(scope="module")
def scene():
    s = KitchenScene()
    yield s
    s.close()


def dive(scene) -> np.ndarray:
    """Joint targets that drive the hand down and sideways (what an unstable policy did on the
    real arm)."""
    return scene.ee_action(np.array([0.3, 0.0, -1.0, 0.0]))


def test_a_dive_into_the_table_is_stopped_before_contact(scene):
    scene.reset(seed=3)
    monitor = SafetyMonitor.watching(scene, kitchen_limits())
    with pytest.raises(SafetyViolation) as stop:
        for _ in range(200):
            scene.step(monitor.check_action(dive(scene)))
            monitor.check_state()
    assert stop.value.kind == "workspace" and "safe height" in str(stop.value)
    assert scene.danger() is None  # stopped before anything struck the table
    assert scene.tcp()[2] >= TABLE_Z
    assert monitor.events and monitor.events[-1].kind == "workspace"


def test_without_the_monitor_the_same_dive_strikes_the_table(scene):
    scene.reset(seed=3)
    reasons = []
    for _ in range(200):
        scene.step(dive(scene))
        if scene.danger():
            reasons.append(scene.danger())
            break
    assert reasons, "the scene's danger detector must see the strike the monitor prevents"


@pytest.mark.parametrize("skill", ["place-bottom-bread", "add-cheese", "spread-butter"])
def test_experts_never_trip_the_monitor(scene, skill):
    from colada.envs import EnvOptions, make_env

    env = make_env("kitchen", skill, EnvOptions())
    for seed in range(3):
        env.reset(seed=seed)
        monitor = SafetyMonitor.watching(env.scene, kitchen_limits())
        done = False
        while not done:
            _, _, terminated, truncated, _ = env.step(monitor.check_action(env.expert_action()))
            monitor.check_state()
            done = terminated or truncated
    env.close()


def test_going_home_from_a_posture_a_policy_left_passes_the_monitor(scene):
    """The scripted go-home asks for joint targets the arm can execute: from a posture off the
    IK's (hand tilted, elbow off its rest, as a policy may leave it) its first raw IK solution
    jumped 0.2-0.35 rad, which the monitor would stop, and with it every later step."""
    from colada.agents.agent import go_home

    rng = np.random.default_rng(0)
    for seed in range(4):
        scene.reset(seed=seed)
        q = scene.joint_positions() + rng.normal(0.0, 0.15, 7)
        scene.data.qpos[scene._arm_qadr] = q
        scene.data.ctrl[:7] = q
        scene._settle(50)
        monitor = SafetyMonitor.watching(scene, kitchen_limits())
        assert go_home(scene, monitor) is None
        assert scene.home_action() is None  # it got there


def test_joint_targets_that_jump_or_have_the_wrong_shape_are_stopped(scene):
    scene.reset(seed=0)
    monitor = SafetyMonitor.watching(scene, kitchen_limits())
    hold = np.append(scene.joint_targets(), -1.0)
    monitor.check_action(hold)  # holding still is fine
    jump = hold.copy()
    jump[3] += 0.8
    with pytest.raises(SafetyViolation) as err:
        monitor.check_action(jump)
    assert err.value.kind == "joint-jump"
    with pytest.raises(SafetyViolation) as err:
        monitor.check_action(
            np.array([0.3, 0.0, -1.0, 0.0])
        )  # an end-effector action on a joint robot
    assert err.value.kind == "shape" and "8 finite floats" in str(err.value)


def test_size_nan_and_jerk_limits():
    limits = SafetyLimits(workspace_lo=(-1, -1, -1), workspace_hi=(1, 1, 1))
    monitor = SafetyMonitor(limits, position=lambda: np.zeros(3))
    with pytest.raises(SafetyViolation, match="NaN"):
        monitor.check_action(np.array([np.nan, 0, 0, 0]))
    with pytest.raises(SafetyViolation, match="exceeds"):
        monitor.check_action(np.array([5.0, 0, 0, 0]))
    monitor.reset()
    monitor.check_action(np.array([1.0, 1.0, 1.0, 0]))
    monitor.check_action(np.array([-1.0, -1.0, -1.0, 0]))
    with pytest.raises(SafetyViolation) as err:
        monitor.check_action(np.array([1.0, 1.0, 1.0, 0]))
    assert err.value.kind == "jerk"
    with pytest.raises(ConfigError, match="lo < hi"):
        SafetyLimits(workspace_lo=(0, 0, 1), workspace_hi=(1, 1, 0))
