"""The FR3 adapter's logic: kinematics, hard limits, the scene on a dry-run arm, the env."""

from __future__ import annotations

import numpy as np
import pytest

from colada.envs.base import TaskSpec
from colada.errors import EnvError, HardwareError
from colada.hardware import (
    FR3_Q_MAX,
    FR3_Q_MIN,
    FR3_READY,
    CameraRig,
    DryRunArm,
    FrankaScene,
    FrankyArm,
    ManualClock,
    RealRobotEnv,
    SyntheticCamera,
    example_config_path,
    forward_kinematics,
    limit_ee_step,
    limit_joint_step,
    load_lab_config,
)
from colada.hardware.config import RobotConfig
from colada.teleop import ReplaySpaceMouse, SpaceMouseTeleop, record_teleop_demo


@pytest.fixture
def lab():
    return load_lab_config(example_config_path())


def _robot(lab, **changes) -> RobotConfig:
    return RobotConfig.model_validate({**lab.robot.model_dump(), **changes})


def _ee(lab) -> RobotConfig:
    """The lab's arm in end-effector delta mode (the shipped file's default is joint positions)."""
    return _robot(lab, control="ee_delta")


def _scene(
    robot: RobotConfig, rig: CameraRig | None = None, clock: ManualClock | None = None, **arm_kw
):
    clock = clock or ManualClock()
    arm = DryRunArm(clock, start_q=np.asarray(robot.home_joints), **arm_kw)
    return FrankaScene(robot, arm, rig, clock=clock), arm, clock


def test_forward_kinematics_of_the_ready_pose():
    T = forward_kinematics(FR3_READY)
    np.testing.assert_allclose(T[:3, 3], [0.3069, 0.0, 0.4869], atol=2e-4)
    np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-6)  # fingers point down
    np.testing.assert_allclose(
        forward_kinematics(np.zeros(7))[:3, 3], [0.088, 0, 0.8226], atol=1e-4
    )


def test_ee_limits_speed_leash_and_box(lab):
    cfg = lab.robot
    here = np.array([0.4, 0.0, 0.3])
    out, lim = limit_ee_step(here + np.array([0.1, 0, 0]), here, here, cfg)
    assert lim == ["speed"] and np.linalg.norm(out - here) == pytest.approx(cfg.max_step_m)
    far_prev = here + np.array([0.03, 0, 0])  # the target already leads by the whole leash
    out, lim = limit_ee_step(far_prev + np.array([0.01, 0, 0]), here, far_prev, cfg)
    assert "leash" in lim and out[0] == pytest.approx(here[0] + cfg.leash_m)
    edge = np.array([0.4, 0.0, 0.015])
    out, lim = limit_ee_step(edge + np.array([0, 0, -0.01]), edge, edge, cfg)
    assert lim == ["workspace"] and out[2] == pytest.approx(cfg.workspace.low[2])


def test_joint_limits_speed_limits_and_box(lab):
    cfg = _robot(lab, control="joint_position")
    q0 = np.asarray(cfg.home_joints)
    q, lim = limit_joint_step(q0 + 0.2, q0, cfg)
    assert "speed" in lim and np.allclose(np.abs(q - q0), cfg.max_joint_step_rad)
    at_limit = q0.copy()
    at_limit[3] = FR3_Q_MAX[3] - 0.03
    q, lim = limit_joint_step(at_limit + np.eye(7)[3] * 0.05, at_limit, cfg)
    assert "joint_limits" in lim and q[3] <= FR3_Q_MAX[3] - 0.02 + 1e-12
    # Tight box around home: a shoulder move that drops the hand out of it is shortened.
    tight = _robot(lab, workspace={"low": [0.28, -0.05, 0.478], "high": [0.33, 0.05, 0.51]})
    q, lim = limit_joint_step(q0 + np.eye(7)[1] * 0.05, q0, tight)
    assert "workspace" in lim and tight.workspace.contains(forward_kinematics(q)[:3, 3])
    assert 0 < q[1] - q0[1] < 0.05  # shortened, not refused
    # No fraction of a step that leaves the box at once is allowed: the arm stays put.
    q, lim = limit_joint_step(
        q0 + np.eye(7)[1] * 0.05,
        q0,
        _robot(lab, workspace={"low": [0.28, -0.05, 0.4865], "high": [0.33, 0.05, 0.51]}),
    )
    assert lim[-1] == "workspace" and np.array_equal(q, q0)


def test_scene_moves_and_never_leaves_the_box(lab):
    scene, arm, clock = _scene(_ee(lab))
    obs = scene.reset()
    assert obs["state"].shape == (4,) and obs["state"].dtype == np.float32
    np.testing.assert_allclose(obs["state"][:3], [0.3069, 0.0, 0.4869], atol=1e-3)
    assert obs["state"][3] == pytest.approx(1.0) and scene.danger() is None
    start = scene.tcp()
    for _ in range(20):
        obs, info = scene.step(np.array([1.0, 0.0, 0.0, -1.0]))
    assert scene.tcp()[0] - start[0] > 0.05
    assert clock.now() == pytest.approx(20 / lab.robot.policy_hz)  # paced at the policy rate
    rng = np.random.default_rng(0)
    low, high = scene.workspace
    for _ in range(150):
        obs, info = scene.step(rng.uniform(-1, 1, 4))
        assert np.all(scene.target >= low - 1e-9) and np.all(scene.target <= high + 1e-9)
        assert info["danger"] is None
    assert arm.dynamics_factor == lab.robot.relative_dynamics_factor  # Franka limits were set


def test_gripper_commands_only_on_change(lab):
    scene, arm, _ = _scene(_ee(lab))
    scene.reset()
    arm.commands.clear()
    for effort in (1.0, 1.0, 0.1, -0.1, -1.0, -1.0, 0.5):
        scene.step(np.array([0, 0, 0, effort]))
    grips = [c[1][0] for c in arm.commands if c[0] == "gripper"]
    assert grips == [1.0, 0.0, 1.0]
    assert scene.gripper_opening() == 0.0


def test_danger_from_external_torque_and_collision(lab):
    box = {"low": [0.25, -0.35, -0.06], "high": [0.70, 0.35, 0.55]}
    scene, _, _ = _scene(
        _robot(lab, workspace=box, max_speed_m_s=0.3, control="ee_delta"), table_z=0.0
    )
    scene.reset()
    reasons = []
    for _ in range(80):
        _, info = scene.step(np.array([0.0, 0.0, -1.0, -1.0]))
        reasons.append(info["danger"])
    hits = [r for r in reasons if r]
    assert hits, "pushing 6 cm into the table must be reported"
    assert any("external torque" in r for r in hits) and any("collision" in r for r in hits)


def test_joint_position_mode(lab):
    cfg = _robot(lab, control="joint_position", state_joints=True)
    scene, _, _ = _scene(cfg)
    obs = scene.reset()
    assert obs["state"].shape == (11,)
    q0 = np.asarray(cfg.home_joints)
    target = q0 + np.array([0.2, 0, 0, 0, 0, 0, 0])
    for _ in range(10):
        obs, _ = scene.step(np.concatenate([target, [-1.0]]))
    assert obs["state"][4] == pytest.approx(0.2, abs=0.01)  # joint 1 got there, step by step
    with pytest.raises(EnvError, match="8 finite floats"):
        scene.step(np.zeros(4))


def test_bad_actions_and_order(lab):
    scene, _, _ = _scene(_ee(lab))
    with pytest.raises(EnvError, match="reset"):
        scene.step(np.zeros(4))
    scene.reset()
    with pytest.raises(EnvError, match="4 finite floats"):
        scene.step(np.array([0, np.nan, 0, 0]))


def test_cameras_join_the_observation(lab):
    clock = ManualClock()
    cams = lab.cameras.model_copy(update={"image_size": 32})
    rig = CameraRig(
        {d.role: SyntheticCamera(d.serial, clock) for d in cams.devices}, cams, clock=clock
    )
    scene, _, _ = _scene(_ee(lab), rig=rig, clock=clock)
    clock.advance(0.1)
    obs = scene.reset()
    assert sorted(obs) == ["front_rgb", "state", "top_rgb", "wrist_rgb"]
    obs, _ = scene.step(np.zeros(4))
    assert obs["wrist_rgb"].shape == (32, 32, 3) and scene.last_sync is not None
    assert scene.last_sync.skew_ms < 34


def test_real_robot_env_matches_the_sim_interface(lab):
    scene, _, _ = _scene(_ee(lab))
    env = RealRobotEnv(TaskSpec("place-bottom-bread", "put the bread down", max_steps=5), scene)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs) and env.action_space.shape == (4,)
    with pytest.raises(EnvError, match="no scripted expert"):
        env.expert_action()
    obs, r, term, trunc, info = env.step(np.zeros(4, np.float32))
    assert not term and not trunc and not info["success"] and r == 0.0
    env.mark_success()
    obs, r, term, _, info = env.step(np.zeros(4, np.float32))
    assert term and r == 1.0 and info["success"]
    with pytest.raises(HardwareError, match="no picture from camera 'front'"):
        env.render_camera("front")
    env.close()


def test_spacemouse_demo_on_the_dry_run_arm(lab):
    scene, _, clock = _scene(_ee(lab))
    scene.reset()
    events = [{"t": 0.0, "buttons": [0, 0]}] * 3  # deadman released: the arm holds, at the rate
    events += [{"t": 0.1 * i, "y": 1.0, "buttons": [1, 0]} for i in range(8)]
    events += [{"t": 2.0, "buttons": [0, 1]}]
    teleop = SpaceMouseTeleop(
        ReplaySpaceMouse(events), lab.spacemouse.mapping(), lab.spacemouse.buttons()
    )
    start = scene.tcp()
    ep = record_teleop_demo(scene, teleop, max_steps=50)
    assert len(ep) == 8 and ep.obs["state"].shape == (8, 4)
    # Axes "+y", "-x", "+z": pushing the cap away from the operator moves the hand along +x.
    assert scene.tcp()[0] - start[0] > 0.03 and abs(scene.tcp()[1] - start[1]) < 0.005
    assert clock.now() == pytest.approx(11 / lab.robot.policy_hz)  # 3 holds + 8 steps, paced


def test_franky_arm_without_connection(lab):
    arm = FrankyArm(lab.robot.ip)
    with pytest.raises(HardwareError, match="not connected"):
        arm.read()
    assert np.all(FR3_Q_MIN < FR3_Q_MAX)


def test_franky_motions_are_built_as_the_sdk_expects(lab):
    franky = pytest.importorskip("franky")
    arm = FrankyArm(lab.robot.ip)
    T = forward_kinematics(FR3_READY)
    from colada.hardware.kinematics import quat_xyzw

    m = arm.ee_motion(T[:3, 3], quat_xyzw(T[:3, :3]))
    assert (
        isinstance(m, franky.CartesianMotion) and m.reference_type == franky.ReferenceType.Absolute
    )
    pose = m.target.pose.end_effector_pose
    np.testing.assert_allclose(np.asarray(pose.translation).ravel(), T[:3, 3], atol=1e-9)
    np.testing.assert_allclose(np.asarray(pose.matrix)[:3, :3], T[:3, :3], atol=1e-6)
    j = arm.joint_motion(FR3_READY)
    assert isinstance(j, franky.JointMotion)
    np.testing.assert_allclose(np.asarray(j.target.position).ravel(), FR3_READY)


def test_safety_parameters_feed_the_agents_monitor(lab):
    from colada.agents.safety import SafetyLimits, SafetyMonitor

    scene, _, _ = _scene(_ee(lab))
    scene.reset()
    limits = SafetyLimits(**scene.safety_parameters())
    assert limits.max_step == pytest.approx(1.5) and limits.workspace_lo == (0.25, -0.35, 0.01)
    monitor = SafetyMonitor(limits, position=scene.tcp, danger=scene.danger)
    monitor.check_action(np.array([0.5, 0.0, 0.0, 1.0]))


def test_teleop_demo_through_the_real_robot_env_holds_at_the_rate(lab):
    scene, _, clock = _scene(_ee(lab))
    env = RealRobotEnv(TaskSpec("place-bottom-bread", "put the bread down"), scene)
    events = [{"t": 0.0, "buttons": [0, 0]}] * 4 + [{"t": 1.0, "z": 1.0, "buttons": [1, 0]}] * 2
    events += [{"t": 2.0, "buttons": [0, 1]}]
    teleop = SpaceMouseTeleop(ReplaySpaceMouse(events), lab.spacemouse.mapping())
    ep = record_teleop_demo(env, teleop, max_steps=20, seed=0)
    assert len(ep) == 2 and ep.seed == 0
    assert clock.now() == pytest.approx(6 / lab.robot.policy_hz)  # 4 holds + 2 steps, paced


def test_from_config_builds_the_real_devices_without_touching_them(lab):
    scene = FrankaScene.from_config(lab)
    assert isinstance(scene.arm, FrankyArm) and scene.arm.ip == "172.16.0.2"
    assert scene.cameras == ("front", "top", "wrist")
    assert [s.serial for s in scene.rig.sources.values()] == [
        "000000000001",
        "000000000002",
        "000000000003",
    ]
    assert isinstance(FrankaScene.from_config(lab, dry_run=True).arm, DryRunArm)


def test_six_dof_spacemouse_is_recorded_as_joint_targets_via_ik(lab):
    from colada.hardware.kinematics import matrix_rotvec

    # Dynamics factor 1: the dry-run arm keeps up with each step (at 0.1 it lags, each joint at
    # its own speed limit, and the limits clip a lagging arm's steps joint by joint).
    cfg = _robot(lab, control="joint_position", state_joints=True, relative_dynamics_factor=1.0)
    scene, _, _ = _scene(cfg)
    scene.reset()
    T0 = forward_kinematics(scene._reading.q)
    # Deadman held: push away (+x on the robot) and twist the cap (yaw); then grip, then done.
    events = [{"t": 0.1 * i, "y": 1.0, "yaw": 0.55, "buttons": [1, 0]} for i in range(10)]
    events += [
        {"t": 1.1, "buttons": [1, 1]},
        {"t": 1.2, "buttons": [1, 0]},
        {"t": 2.0, "buttons": [0, 1]},
    ]
    teleop = SpaceMouseTeleop(
        ReplaySpaceMouse(events), lab.spacemouse.mapping(), lab.spacemouse.buttons()
    )
    ep = record_teleop_demo(scene, teleop, max_steps=50)
    assert ep.actions.shape == (12, 8)  # 7 joint targets + gripper, the kitchen's action
    assert ep.actions[-1, 7] == 1.0 and ep.actions[0, 7] == -1.0  # the right button closed it
    T1 = forward_kinematics(ep.actions[-1, :7].astype(np.float64))
    moved = T1[:3, 3] - T0[:3, 3]
    # Deadband 0.1: full deflection stays 1.0 (10 x 1 cm along +x), 0.55 becomes 0.5 (10 x 0.025
    # rad of yaw); small enough steps that the adapter's joint speed limit does not bend the path.
    assert moved[0] == pytest.approx(0.10, abs=0.005) and np.abs(moved[1:]).max() < 0.005
    turn = matrix_rotvec(T1[:3, :3] @ T0[:3, :3].T)
    assert (
        turn[2] == pytest.approx(10 * 0.5 * cfg.rotation_scale_rad, abs=0.01)
        and np.abs(turn[:2]).max() < 0.01
    )
    assert np.abs(scene.tcp() - T1[:3, 3]).max() < 0.01  # and the arm went there


def test_keyboard_rotation_keys_turn_the_twist():
    from colada.teleop import KeyboardTeleop, RecordedKeys, TwistMapping

    mapping = TwistMapping(deadband=0.0, rot_axes=("+roll", "+pitch", "+yaw"))
    kb = KeyboardTeleop(RecordedKeys([["l"], ["I"], ["o", "w"]]), mapping, speed=0.5)
    kb.start()
    a1, a2, a3 = (kb.action({}) for _ in range(3))
    np.testing.assert_allclose(a1, [0, 0, 0, 0.5, 0, 0, -1])
    np.testing.assert_allclose(a2, [0, 0, 0, 0, 1.0, 0, -1])  # capital: full speed
    np.testing.assert_allclose(a3, [0, 0.5, 0, 0, 0, -0.5, -1])
    with pytest.raises(Exception, match="rot_axes"):
        TwistMapping(rot_axes=("+x", "+pitch", "+yaw"))  # x already drives a translation
