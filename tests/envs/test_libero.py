"""LIBERO's own HDF5 files map onto COLADA episodes."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from colada.data.episodes import read_episodes, write_episodes
from colada.data.libero import is_libero_file, read_libero
from colada.errors import EpisodeError


def write_libero(path, lengths=(6, 4), *, drop: str | None = None) -> None:
    """A small file in LIBERO's schema (as its data collection writes it)."""
    rng = np.random.default_rng(0)
    with h5py.File(path, "w") as h5:
        data = h5.create_group("data")
        data.attrs["problem_info"] = json.dumps(
            {
                "problem_name": "libero_tabletop_manipulation",
                "language_instruction": "put the bowl on the plate",
            }
        )
        data.attrs["env_args"] = json.dumps(
            {"env_name": "Libero_Tabletop", "env_kwargs": {"control_freq": 20}}
        )
        data.attrs["bddl_file_name"] = "put_the_bowl_on_the_plate.bddl"
        for i, T in enumerate(lengths):
            g = data.create_group(f"demo_{i}")
            obs = g.create_group("obs")
            obs["agentview_rgb"] = rng.integers(0, 255, (T, 16, 16, 3), dtype=np.uint8)
            obs["eye_in_hand_rgb"] = rng.integers(0, 255, (T, 16, 16, 3), dtype=np.uint8)
            obs["joint_states"] = rng.normal(size=(T, 7))
            obs["gripper_states"] = rng.normal(size=(T, 2))
            obs["ee_pos"] = rng.normal(size=(T, 3))
            if drop:
                del obs[drop]
            g["actions"] = rng.uniform(-1, 1, (T, 7))
            g["dones"] = np.r_[np.zeros(T - 1), 1].astype(np.uint8)
            g["rewards"] = np.r_[np.zeros(T - 1), 1].astype(np.uint8)
            g.attrs["num_samples"] = T


def test_reads_a_libero_file_into_episodes(tmp_path):
    path = tmp_path / "put_the_bowl_on_the_plate_demo.hdf5"
    write_libero(path)
    assert is_libero_file(path)
    f = read_libero(path)
    assert len(f.episodes) == 2 and [len(e) for e in f.episodes] == [6, 4]
    assert f.state_dim == 9 and f.action_dim == 7
    assert f.cameras == ["agentview", "eye_in_hand"]
    assert f.description == "put the bowl on the plate" and f.skill == "put-the-bowl-on-the-plate"
    assert f.suite == "libero" and f.fps == 20.0
    with h5py.File(path) as h5:
        d0 = h5["data/demo_0/obs"]
        expect = np.concatenate([d0["joint_states"][()], d0["gripper_states"][()]], axis=1)
        np.testing.assert_allclose(f.episodes[0].obs["state"], expect.astype(np.float32))
        np.testing.assert_array_equal(f.episodes[0].obs["agentview_rgb"], d0["agentview_rgb"][()])
    assert f.episodes[0].obs["state"].dtype == np.float32 and f.episodes[0].success
    # What we read can be written and read back as a COLADA episode file.
    ours = write_episodes(tmp_path / "ours.hdf5", f)
    assert not is_libero_file(ours)
    back = read_episodes(ours)
    assert back.cameras == ["agentview", "eye_in_hand"] and back.description == f.description


def test_missing_gripper_states_names_file_demo_and_key(tmp_path):
    path = tmp_path / "bad_demo.hdf5"
    write_libero(path, drop="gripper_states")
    assert not is_libero_file(path)
    with pytest.raises(EpisodeError, match=r"bad_demo\.hdf5 demo_0/obs/gripper_states"):
        read_libero(path)


def test_not_hdf5_and_missing_file(tmp_path):
    junk = tmp_path / "junk.hdf5"
    junk.write_bytes(b"nope")
    assert not is_libero_file(junk)
    with pytest.raises(EpisodeError, match="not a readable HDF5"):
        read_libero(junk)
    with pytest.raises(EpisodeError, match="no such file"):
        read_libero(tmp_path / "absent.hdf5")


def test_description_falls_back_to_the_file_name(tmp_path):
    path = tmp_path / "KITCHEN_SCENE3_turn_on_the_stove_demo.hdf5"
    write_libero(path, lengths=(3,))
    with h5py.File(path, "a") as h5:
        del h5["data"].attrs["problem_info"]
    f = read_libero(path, load_images=False)
    assert f.description == "turn on the stove" and f.cameras == []
