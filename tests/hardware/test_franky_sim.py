"""The adapter against franky-sim: a simulated FR3 serving Franka's protocol on loopback.

Everything here goes through `FrankyArm` -> franky-control -> TCP/UDP -> franky-sim's MuJoCo
FR3, as a real robot would be driven. Needs franky-control (the `hardware` extra; CI installs it).
Timing figures are printed by the check, never asserted against the clock.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from colada.errors import HardwareError
from colada.hardware import FrankaScene, FrankyArm, load_lab_config
from colada.hardware.check import run_robot_check, settle
from colada.hardware.config import sim_config_path
from colada.hardware.simulator import FrankySimServer, port_open

pytest.importorskip("franky")

pytestmark = pytest.mark.timeout(240)


@pytest.fixture(scope="module")
def sim_lab():
    return load_lab_config(sim_config_path())


@pytest.fixture(scope="module")
def server():
    with FrankySimServer("127.0.0.1") as s:
        yield s


def test_robot_check_passes_on_the_simulated_arm(server, sim_lab):
    report = run_robot_check(sim_lab, "127.0.0.1", stream_steps=20)
    failed = [f"{r.name}: {r.detail}" for r in report.rows if not r.ok]
    assert not failed, failed
    names = [r.name for r in report.rows]
    assert names == [
        "connect",
        "home",
        "joint stream",
        "latency",
        "ee delta",
        "gripper",
        "speed limit",
        "workspace limit",
        "safety stop",
        "reconnect",
        "shutdown",
    ]
    f = report.figures
    assert f["stream_settled_error_rad"] <= 0.02 and f["home_error_rad"] <= 0.01
    assert f["latency_command_ms_median"] > 0 and f["latency_motion_ms_median"] > 0
    assert f["control_rate_hz"] > 0  # figures, printed by the check; not timed here


def test_check_cli_against_a_closed_port_is_one_line_exit_2():
    assert not port_open("127.0.0.9")
    out = subprocess.run(
        [sys.executable, "-m", "colada.cli", "robot", "check", "--host", "127.0.0.9"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot reach the Franka at 127.0.0.9" in lines[0], out.stderr


def test_bad_check_arguments_are_one_line():
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "colada.cli",
            "robot",
            "check",
            "--host",
            "127.0.0.9",
            "--steps",
            "1",
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "--steps" in out.stderr


def test_reconnects_after_the_server_drops(sim_lab):
    host = "127.0.0.3"
    robot = sim_lab.robot.model_copy(update={"ip": host})
    home = np.asarray(robot.home_joints)
    s1 = FrankySimServer(host, start_q=home).start()
    scene = FrankaScene(robot, FrankyArm(host, realtime=False))
    s2 = None
    try:
        scene.reset(home=False)
        # The reset's gripper command must have ended: a franky Gripper with a command in flight
        # on a lost connection blocks ~60 s when destroyed (see _PARKED_GRIPPERS): at exit here.
        assert scene.arm.move_gripper(0.08)
        s1.kill()  # the cable is pulled: no goodbye
        with pytest.raises(HardwareError, match=r"Franka at 127\.0\.0\.3: .* failed"):
            scene.step(np.concatenate([home, [-1.0]]))
        s2 = FrankySimServer(host, start_q=home + np.eye(7)[0] * 0.1).start()
        obs = scene.reconnect()
        assert np.allclose(obs["state"][4:], home + np.eye(7)[0] * 0.1, atol=1e-3)  # the new arm
        target = home + np.eye(7)[0] * 0.12
        for _ in range(5):
            scene.step(np.concatenate([target, [-1.0]]))
        scene.arm.wait()
        assert abs(settle(scene.arm.read).q[0] - 0.12) < 0.005  # it moves again
    finally:
        scene.close()
        s1.stop()
        if s2 is not None:
            s2.stop()
    with pytest.raises(HardwareError, match="not connected"):
        scene.arm.read()


def test_the_server_refuses_a_taken_port_and_a_non_loopback_host(server):
    with pytest.raises(HardwareError, match=r"already listens on 127\.0\.0\.1:1337"):
        FrankySimServer("127.0.0.1").start()
    with pytest.raises(HardwareError, match="loopback"):
        FrankySimServer("172.16.0.2")


def _replay_config(sim_lab, host: str):
    """The simulated arm at the kitchen's rate (its episodes are 20 Hz), its box in the base
    frame (the kitchen's workspace, seen from the FR3's base), franky's dynamics factor 0.5."""
    from colada.hardware.config import RobotConfig

    return RobotConfig.model_validate(
        {
            **sim_lab.robot.model_dump(),
            "ip": host,
            "policy_hz": 20.0,
            "max_joint_step_rad": 0.1,
            "relative_dynamics_factor": 0.5,
            "workspace": {"low": [0.2, -0.4, 0.0], "high": [0.8, 0.4, 0.6]},
        }
    )


def test_a_kitchen_episode_replayed_on_the_simulated_arm_tracks_its_targets(sim_lab):
    from colada.envs.base import EnvOptions
    from colada.envs.record import record_demos
    from colada.hardware.replay import replay_joint_episode

    demos = record_demos("kitchen", "place-bottom-bread", 1, EnvOptions(), seed=0)
    actions = demos.episodes[0].actions
    assert actions.shape[1] == 8  # the kitchen's action: 7 joint targets + gripper
    host = "127.0.0.4"
    with FrankySimServer(host, start_q=actions[0, :7]):
        scene = FrankaScene(_replay_config(sim_lab, host), FrankyArm(host, realtime=False))
        try:
            report = replay_joint_episode(scene, actions)
        finally:
            scene.close()
    assert report.steps == len(actions) and report.start_error_rad <= 0.01
    assert report.settled_error_rad <= 0.02, report
    assert report.stream_error_rad < 0.3  # it lags while streaming, but follows


def test_cameras_to_policy_to_arm_on_replayed_kitchen_frames(sim_lab, tmp_path):
    """The whole robot loop: replayed camera frames (the kitchen's three cameras, recorded with
    the episode) -> a policy -> the simulated arm. The policy is the episode's own actions played
    open loop: what this checks is the loop's plumbing and timing, not a learned skill."""
    from colada.envs.base import EnvOptions
    from colada.envs.record import record_demos
    from colada.hardware import CamerasConfig, replay_rig, write_replay_frames
    from colada.hardware.config import CameraDevice

    roles = ("front", "top", "wrist")
    demos = record_demos(
        "kitchen", "place-bottom-bread", 1, EnvOptions(cameras=roles, image_size=32), seed=0
    )
    ep = demos.episodes[0]
    for role in roles:
        write_replay_frames(tmp_path / role, ep.obs[f"{role}_rgb"], demos.fps)
    cams = CamerasConfig(
        image_size=32,
        fps=30,
        devices=[CameraDevice(role=r, serial=f"00000{i}") for i, r in enumerate(roles)],
    )
    host = "127.0.0.6"
    with FrankySimServer(host, start_q=ep.actions[0, :7]):
        scene = FrankaScene(
            _replay_config(sim_lab, host),
            FrankyArm(host, realtime=False),
            replay_rig(tmp_path, cams),
        )
        try:
            obs = scene.reset(home=False)
            assert sorted(obs) == ["front_rgb", "state", "top_rgb", "wrist_rgb"]
            steps = iter(ep.actions)
            for k in range(len(ep.actions)):
                obs, _ = scene.step(next(steps))  # policy(obs): the recorded action
                n = scene.last_sync.frame_numbers["front"]
                assert abs(n - (k + 1)) <= 2, (k, n)  # frames keep pace with the policy's clock
                for role in roles:
                    assert np.array_equal(
                        obs[f"{role}_rgb"],
                        ep.obs[f"{role}_rgb"][scene.last_sync.frame_numbers[role]],
                    )
                assert scene.last_sync.skew_ms <= cams.max_skew_ms
            scene.arm.wait()
            r = settle(scene.arm.read)
            assert np.abs(r.q - ep.actions[-1, :7]).max() < 0.05  # streamed at 20 Hz, it follows
        finally:
            scene.close()
    assert not scene.rig.started
