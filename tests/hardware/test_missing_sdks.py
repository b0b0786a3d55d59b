"""Without a vendor SDK, opening its device is a one-line HardwareError naming the package."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from colada.errors import HardwareError
from colada.hardware import FrankyArm, PySpaceMouseSource, RealSenseCamera, list_realsense_serials


@pytest.fixture
def no_sdks(monkeypatch):
    # None in sys.modules makes `import name` fail as if the package were not installed.
    for name in ("franky", "pyrealsense2", "pyspacemouse"):
        monkeypatch.setitem(sys.modules, name, None)


def test_franka_without_franky(no_sdks):
    with pytest.raises(HardwareError, match=r"needs franky-control \(pip install"):
        FrankyArm("172.16.0.2").connect()
    with pytest.raises(HardwareError, match="franky-control"):
        FrankyArm("172.16.0.2").joint_motion(np.zeros(7))


def test_cameras_without_pyrealsense2(no_sdks):
    with pytest.raises(HardwareError, match=r"need pyrealsense2"):
        RealSenseCamera("123456789012").start()
    with pytest.raises(HardwareError, match=r"need pyrealsense2"):
        list_realsense_serials()


def test_spacemouse_without_pyspacemouse(no_sdks):
    with pytest.raises(HardwareError, match=r"needs pyspacemouse"):
        PySpaceMouseSource().open()


def test_the_package_imports_without_any_sdk():
    import subprocess

    code = (
        "import sys\n"
        "for n in ('franky', 'pyrealsense2', 'pyspacemouse'): sys.modules[n] = None\n"
        "import colada.hardware, colada.teleop\n"
        "from colada.hardware import FrankaScene, example_config_path, load_lab_config\n"
        "scene = FrankaScene.from_config(load_lab_config(example_config_path()), dry_run=True)\n"
        "print(scene.reset()['state'].shape)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "(4,)"
