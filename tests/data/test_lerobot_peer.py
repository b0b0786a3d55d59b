"""COLADA's LeRobot folders against LeRobot's own code (LeRobotDataset 0.4.4, in its own venv).

LeRobot cannot be installed beside COLADA (it pins torch < 2.11 and huggingface-hub < 0.36), so
it runs in a venv of its own and these tests drive it through tests/data/lerobot_peer.py. The
venv is $COLADA_LEROBOT_PYTHON, or one under ~/.cache/colada/peers (.ci/run makes a light one:
LeRobot without its dependencies, on this environment's torch); without one these tests skip,
and test_lerobot.py still checks the round trip on COLADA's side.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from colada.cli import main
from colada.data.episodes import EpisodeFile
from colada.data.lerobot import read_lerobot, write_lerobot
from colada.data.lerobot import within_frame_tolerance as close_frames
from colada.errors import EpisodeError

HERE = Path(__file__).resolve().parent
PEER = HERE / "lerobot_peer.py"
PEERS = Path("~/.cache/colada/peers").expanduser()
CANDIDATES = [
    os.environ.get("COLADA_LEROBOT_PYTHON", ""),
    str(PEERS / "lerobot-0.4.4-datasets/bin/python"),
    str(PEERS / "lerobot-0.4.4/bin/python"),
]


def _run(py: str, *args: str, home: Path) -> subprocess.CompletedProcess:
    env = {
        **os.environ,
        "OMP_NUM_THREADS": "1",
        "SVT_LOG": "1",
        "HF_HUB_OFFLINE": "1",
        "HF_HOME": str(home),
        "PYTHONPATH": "",
    }
    return subprocess.run(
        [py, str(PEER), *args], capture_output=True, text=True, env=env, timeout=300
    )


@pytest.fixture(scope="module")
def peer(tmp_path_factory) -> tuple[str, Path]:
    """LeRobot's Python, once it has written and decoded a video here."""
    home = tmp_path_factory.mktemp("hf-home")
    tried = []
    for py in filter(None, CANDIDATES):
        if not Path(py).exists():
            tried.append(f"{py}: absent")
            continue
        probe = _run(py, "probe", str(tmp_path_factory.mktemp("probe")), home=home)
        if probe.returncode == 0:
            return py, home
        tried.append(f"{py}: {(probe.stderr.strip().splitlines() or ['failed'])[-1]}")
    pytest.skip(
        "no LeRobot 0.4.4 venv that can write and decode video (set COLADA_LEROBOT_PYTHON or run "
        ".ci/run, which makes one); tried " + "; ".join(tried)
    )


def test_lerobot_reads_what_colada_exports(tmp_path, peer, episodes):
    py, home = peer
    eps = episodes(0.0, n=2, T=20, cameras=("front",))
    write_lerobot(tmp_path / "ds", EpisodeFile(eps, description="close the door", fps=20.0))
    done = _run(py, "read", str(tmp_path / "ds"), str(tmp_path / "read.npz"), home=home)
    assert done.returncode == 0, done.stderr[-2000:]
    meta = json.loads((tmp_path / "read.json").read_text())
    assert meta == {"tasks": ["close the door"], "fps": 20, "episodes": 2, "frames": 40}
    with np.load(tmp_path / "read.npz", allow_pickle=False) as got:
        for i, ep in enumerate(eps):
            np.testing.assert_array_equal(got[f"observation.state/{i}"], ep.obs["state"])
            np.testing.assert_array_equal(got[f"action/{i}"], ep.actions)
            assert close_frames(got[f"observation.images.front/{i}"], ep.obs["front_rgb"])


def test_a_dataset_lerobot_wrote_learns_a_skill(tmp_path, peer, episodes, spec):
    from colada.skills import SkillLibrary
    from colada.train import TrainConfig

    py, home = peer
    done = _run(py, "write", str(tmp_path / "push"), str(tmp_path / "made.npz"), home=home)
    assert done.returncode == 0, done.stderr[-2000:]
    data = read_lerobot(tmp_path / "push")
    assert (
        data.description == "push the block to the goal"
        and data.cameras == ["front"]
        and data.fps == 10
    )
    with np.load(tmp_path / "made.npz", allow_pickle=False) as made:
        for i, ep in enumerate(data.episodes):
            np.testing.assert_array_equal(ep.obs["state"], made[f"state_{i}"])
            np.testing.assert_array_equal(ep.actions, made[f"action_{i}"])
            assert close_frames(ep.obs["front_rgb"], made[f"front_{i}"])
    # A library whose policy sees the front camera learns the skill from the folder as it is.
    lib = SkillLibrary.create(tmp_path / "lib", spec(cameras=("front",)), device="cpu")
    lib.pretrain(
        {"reach": ("reach", episodes(0.0, n=2, cameras=("front",)))},
        train=TrainConfig(steps=2, batch_size=4),
        progress=False,
    )
    assert (
        main(
            [
                "learn",
                "--library",
                str(tmp_path / "lib"),
                "--skill",
                "push",
                "--data",
                str(tmp_path / "push"),
                "--steps",
                "3",
                "--device",
                "cpu",
            ]
        )
        == 0
    )
    lib = SkillLibrary.open(tmp_path / "lib", device="cpu")
    assert (
        lib.info("push").n_demos == 3
        and lib.info("push").description == "push the block to the goal"
    )
    policy = lib.policy("push")
    policy.reset()
    first = data.episodes[0]
    action = policy.act({"state": first.obs["state"][0], "front_rgb": first.obs["front_rgb"][0]})
    assert action.shape == (3,) and np.isfinite(action).all()


def test_image_features_and_one_task_of_several(tmp_path, peer):
    py, home = peer
    done = _run(py, "images", str(tmp_path / "drawer"), str(tmp_path / "made.npz"), home=home)
    assert done.returncode == 0, done.stderr[-2000:]
    with pytest.raises(
        EpisodeError, match=r"holds 2 tasks \('open the drawer', 'close the drawer'\)"
    ):
        read_lerobot(tmp_path / "drawer")
    data = read_lerobot(tmp_path / "drawer", task="close the drawer")
    assert len(data.episodes) == 1 and data.description == "close the drawer"
    with np.load(tmp_path / "made.npz", allow_pickle=False) as made:
        np.testing.assert_array_equal(data.episodes[0].obs["state"], made["state_1"])
        np.testing.assert_array_equal(
            data.episodes[0].obs["front_rgb"], made["front_1"]
        )  # PNG: lossless


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q", "-rs"]))
