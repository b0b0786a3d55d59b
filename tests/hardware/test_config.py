"""Lab configuration files: the shipped one loads; each bad field is named in the error."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from colada.errors import ConfigError
from colada.hardware import example_config_path, load_lab_config, parse_lab_config


def _example() -> dict:
    return yaml.safe_load(example_config_path().read_text())


def _write(tmp_path: Path, data: dict, name: str = "lab.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


def test_the_shipped_config_matches_the_seed_setup():
    lab = load_lab_config(example_config_path())
    assert lab.cameras.roles == ("front", "top", "wrist")
    assert lab.robot.control == "joint_position" and lab.robot.policy_hz == 10
    assert lab.robot.max_step_m == pytest.approx(0.015)
    assert (
        lab.robot.collision.torques() == [20.0] * 7 and lab.robot.collision.forces() == [30.0] * 6
    )
    assert lab.spacemouse.mapping().axes == ("+y", "-x", "+z")


def test_toml_is_accepted(tmp_path):
    p = tmp_path / "lab.toml"
    p.write_text(
        'name = "toml-lab"\n[robot]\nip = "franka.local"\ncontrol = "joint_position"\n'
        "[robot.workspace]\nlow = [0.2, -0.4, 0.0]\nhigh = [0.7, 0.4, 0.6]\n"
    )
    lab = load_lab_config(p)
    assert lab.robot.control == "joint_position" and lab.cameras.devices == []


def _set(d: dict, path: str, value) -> dict:
    keys = path.split(".")
    node = d
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = keys[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return d


@pytest.mark.parametrize(
    "path, value, needle",
    [
        ("robot.workspace.high", [0.2, 0.35, 0.55], "robot.workspace: high"),
        ("robot.ip", "not an ip!", "robot.ip: .*neither an IP address"),
        ("robot.control", "torque", "robot.control"),
        ("robot.policy_hz", 500, "robot.policy_hz"),
        ("robot.max_speed_m_s", 3.0, "robot.max_speed_m_s"),
        ("robot.home_joints", [0, 0, 0, 0, 0, 1.571, 0.785], r"robot.home_joints: .*joint 4"),
        ("robot.collision.torque_nm", [20.0, 20.0], "robot.collision.torque_nm: .*one number or 7"),
        ("robot.gripper.force_n", 500, "robot.gripper.force_n"),
        ("robot.leash_m", 0.005, "robot: .*leash_m"),
        ("robot.workspace.low", [0.25, -0.35, 0.5], "robot: home_joints put the fingertips"),
        ("cameras.fps", 25, "cameras.fps: .*not a RealSense color frame rate"),
        ("cameras.devices.1.serial", "000000000001", "cameras: two cameras share the serial"),
        ("cameras.devices.2.role", "front", "cameras: two cameras share the role"),
        ("cameras.devices.0.role", "Front View", r"cameras.devices\[0\].role"),
        ("cameras.devices.0.rotate", 45, r"cameras.devices\[0\].rotate"),
        ("spacemouse.axes", ["+y", "+y", "+z"], "spacemouse: .*twice"),
        ("spacemouse.gripper_button", 0, "spacemouse: .*different"),
        ("name", "", "name"),
    ],
)
def test_bad_fields_name_the_file_and_field(tmp_path, path, value, needle):
    p = _write(tmp_path, _set(_example(), path, value))
    with pytest.raises(ConfigError, match=f"^{p}: {needle}"):
        load_lab_config(p)


def test_unknown_fields_are_refused(tmp_path):
    data = _example()
    data["robot"]["max_sped_m_s"] = 0.1  # a typo must not fall back to the default
    with pytest.raises(ConfigError, match=r"robot.max_sped_m_s: Extra inputs"):
        load_lab_config(_write(tmp_path, data))


def test_unquoted_serial_is_explained(tmp_path):
    p = tmp_path / "lab.yaml"
    p.write_text(
        example_config_path().read_text().replace('serial: "000000000002"', "serial: 000000000002")
    )
    with pytest.raises(ConfigError, match=r"cameras.devices\[1\].serial: .*quote it"):
        load_lab_config(p)


def test_camera_rate_below_policy_rate(tmp_path):
    data = _set(_set(_example(), "cameras.fps", 6), "robot.policy_hz", 10)
    with pytest.raises(ConfigError, match=r"cameras.fps \(6\) must be >= robot.policy_hz"):
        load_lab_config(_write(tmp_path, data))


def test_file_level_errors(tmp_path):
    with pytest.raises(ConfigError, match="no such lab configuration file"):
        load_lab_config(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: [unclosed\n")
    with pytest.raises(ConfigError, match=r"bad.yaml: not valid YAML at line"):
        load_lab_config(bad)
    other = tmp_path / "lab.json"
    other.write_text("{}")
    with pytest.raises(ConfigError, match=r"expected a \.yaml"):
        load_lab_config(other)
    with pytest.raises(ConfigError, match="top level"):
        parse_lab_config(["a list"], "x.yaml")
    with pytest.raises(ConfigError, match=r"x.yaml: robot: Field required"):
        parse_lab_config({"name": "n"}, "x.yaml")
