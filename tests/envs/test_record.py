"""Expert demonstrations: successful only, deterministic by seed, in the episode format."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from colada.data.episodes import read_episodes, write_episodes
from colada.envs import EnvOptions
from colada.envs.record import TooFewDemosError, cached_demos, record_demos
from colada.errors import ConfigError, UnknownNameError


def test_recorded_demos_are_successful_seeded_and_round_trip(tmp_path):
    opts = EnvOptions(cameras=("corner", "behindGripper"), image_size=32)
    demos = record_demos("mw-rlb15", "push", 2, opts, seed=5)
    assert len(demos.episodes) == 2
    assert (demos.suite, demos.task, demos.skill) == ("mw-rlb15", "push", "push")
    assert demos.description == "push the puck to the goal"
    assert demos.control == "ee_delta" and demos.fps == pytest.approx(80.0)
    for ep in demos.episodes:
        assert ep.success and ep.seed >= 0
        T = len(ep)
        assert ep.obs["state"].shape == (T, 21)
        assert ep.obs["corner_rgb"].shape == (T, 32, 32, 3)
        assert ep.actions.dtype == np.float32 and np.all(np.abs(ep.actions) <= 1)
    assert demos.episodes[0].seed != demos.episodes[1].seed

    # Same seed, no cameras: the same trajectories (rendering never touches the physics).
    again = record_demos("mw-rlb15", "push", 2, EnvOptions(), seed=5)
    for a, b in zip(demos.episodes, again.episodes):
        np.testing.assert_array_equal(a.actions, b.actions)
        np.testing.assert_array_equal(a.obs["state"], b.obs["state"])
    other = record_demos("mw-rlb15", "push", 1, EnvOptions(), seed=6)
    assert not np.array_equal(other.episodes[0].obs["state"][0], demos.episodes[0].obs["state"][0])

    path = write_episodes(tmp_path / "push.hdf5", demos)
    back = read_episodes(path)
    assert back.cameras == ["behindGripper", "corner"]
    assert back.description == demos.description and back.fps == pytest.approx(80.0)
    np.testing.assert_array_equal(back.episodes[1].actions, demos.episodes[1].actions)
    with h5py.File(path) as h5:
        params = json.loads(h5["data"].attrs["recording"])
    assert params["seed"] == 5 and params["options"]["cameras"] == ["corner", "behindGripper"]


def test_noise_keeps_clean_labels_and_changes_the_states():
    clean = record_demos("mw-rlb15", "door-close", 1, seed=2)
    noisy = record_demos("mw-rlb15", "door-close", 1, seed=2, noise=0.2)
    assert noisy.episodes[0].success
    assert not np.array_equal(
        clean.episodes[0].obs["state"][5:10], noisy.episodes[0].obs["state"][5:10]
    )


def test_too_few_successes_is_a_typed_error():
    with pytest.raises(TooFewDemosError, match="succeeded in 0 of 2"):
        record_demos("mw-rlb15", "push", 1, max_attempts=2, max_steps=5)


def test_bad_arguments():
    with pytest.raises(ConfigError, match="episodes"):
        record_demos("mw-rlb15", "push", 0)
    with pytest.raises(UnknownNameError):
        record_demos("mw-rlb15", "juggle", 1)
    with pytest.raises(UnknownNameError):
        record_demos("no-suite", "push", 1)


def test_cached_demos_reuses_a_matching_file_and_rerecords_a_broken_one(tmp_path):
    first = cached_demos(tmp_path, "mw-goal10", "reach", 1, EnvOptions(), seed=3)
    stamp = first.stat().st_mtime_ns
    again = cached_demos(tmp_path, "mw-goal10", "reach", 1, EnvOptions(), seed=3)
    assert again == first and again.stat().st_mtime_ns == stamp
    other = cached_demos(tmp_path, "mw-goal10", "reach", 1, EnvOptions(), seed=4)
    assert other != first
    first.write_bytes(b"not hdf5")
    fixed = cached_demos(tmp_path, "mw-goal10", "reach", 1, EnvOptions(), seed=3)
    assert fixed == first and len(read_episodes(fixed).episodes) == 1
