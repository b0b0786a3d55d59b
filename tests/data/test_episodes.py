"""Episode files: round trip and one clear, typed error per kind of defect."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from colada.cli import main
from colada.data.episodes import Episode, EpisodeFile, read_episodes, slug, write_episodes
from colada.errors import EpisodeError


def test_round_trip_keeps_arrays_and_attrs(tmp_path, episodes):
    eps = episodes(0.0, n=2, cameras=("front",))
    path = write_episodes(
        tmp_path / "d.hdf5",
        EpisodeFile(eps, suite="s", task="t", skill="k", description="do k", fps=12.5),
    )
    back = read_episodes(path)
    assert (back.suite, back.task, back.skill, back.description, back.fps) == (
        "s",
        "t",
        "k",
        "do k",
        12.5,
    )
    assert len(back.episodes) == 2 and back.cameras == ["front"]
    for a, b in zip(eps, back.episodes):
        np.testing.assert_array_equal(a.actions, b.actions)
        np.testing.assert_array_equal(a.obs["front_rgb"], b.obs["front_rgb"])
        assert b.obs["front_rgb"].dtype == np.uint8
    with h5py.File(path) as h5:
        assert h5["data"].attrs["schema_version"] == 1
        assert h5["data/demo_1"].attrs["num_samples"] == len(eps[1])
    state_only = read_episodes(path, cameras=(), load_images=False)
    assert state_only.cameras == []


def _write_raw(path, mutate):
    """Write a valid two-demo file with h5py, then let `mutate` break it."""
    with h5py.File(path, "w") as h5:
        data = h5.create_group("data")
        data.attrs["schema_version"] = 1
        for i in range(2):
            g = data.create_group(f"demo_{i}")
            g.create_dataset("obs/state", data=np.zeros((10, 4), np.float32))
            g.create_dataset("actions", data=np.zeros((10, 2), np.float32))
        mutate(h5)
    return path


def _replace(h5, key, value):
    del h5[key]
    h5[key] = value


CASES = {
    "nan action": (
        lambda h5: _replace(h5, "data/demo_1/actions", np.full((10, 2), np.nan, np.float32)),
        "demo_1/actions",
        "NaN",
    ),
    "inf state": (
        lambda h5: _replace(h5, "data/demo_0/obs/state", np.full((10, 4), np.inf, np.float32)),
        "demo_0/obs/state",
        "NaN or inf",
    ),
    "empty": (
        lambda h5: _replace(h5, "data/demo_0/actions", np.zeros((0, 2), np.float32)),
        "demo_0",
        "empty",
    ),
    "length mismatch": (
        lambda h5: _replace(h5, "data/demo_1/obs/state", np.zeros((7, 4), np.float32)),
        "demo_1/obs/state",
        "7 steps",
    ),
    "wrong rank": (
        lambda h5: _replace(h5, "data/demo_0/actions", np.zeros((10,), np.float32)),
        "demo_0/actions",
        "[T, A]",
    ),
    "int actions": (
        lambda h5: _replace(h5, "data/demo_0/actions", np.zeros((10, 2), np.int64)),
        "demo_0/actions",
        "float",
    ),
    "size mismatch": (
        lambda h5: _replace(h5, "data/demo_1/actions", np.zeros((10, 3), np.float32)),
        "demo_1/actions",
        "differs",
    ),
    "float images": (
        lambda h5: h5.create_dataset(
            "data/demo_0/obs/front_rgb", data=np.zeros((10, 8, 8, 3), np.float32)
        ),
        "front_rgb",
        "uint8",
    ),
    "no actions": (
        lambda h5: h5.__delitem__("data/demo_0/actions"),
        "demo_0/actions",
        "no actions",
    ),
    "no demos": (
        lambda h5: [h5.__delitem__(f"data/demo_{i}") for i in range(2)],
        "",
        "no demonstrations",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_defect_has_its_own_error(tmp_path, case):
    mutate, where, what = CASES[case]
    path = _write_raw(tmp_path / "bad.hdf5", mutate)
    with pytest.raises(EpisodeError) as err:
        read_episodes(path)
    message = str(err.value)
    assert str(path) in message and where in message and what in message
    assert "\n" not in message


def test_not_hdf5_and_missing_file(tmp_path):
    junk = tmp_path / "junk.hdf5"
    junk.write_bytes(b"not an hdf5 file at all")
    with pytest.raises(EpisodeError, match="not a readable HDF5"):
        read_episodes(junk)
    with pytest.raises(EpisodeError, match="no such file"):
        read_episodes(tmp_path / "missing.hdf5")


def test_write_refuses_bad_episodes_and_leaves_no_file(tmp_path):
    bad = Episode(
        obs={"state": np.zeros((3, 2), np.float32)}, actions=np.full((3, 1), np.nan, np.float32)
    )
    with pytest.raises(EpisodeError, match="NaN"):
        write_episodes(tmp_path / "x.hdf5", EpisodeFile([bad]))
    assert list(tmp_path.iterdir()) == []


def test_cli_reports_bad_file_in_one_line(tmp_path, capsys):
    path = _write_raw(tmp_path / "bad.hdf5", CASES["nan action"][0])
    code = main(
        ["pretrain", "--library", str(tmp_path / "lib"), "--data", f"x={path}", "--steps", "1"]
    )
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err and "demo_1/actions" in err


def test_one_slug_rule_names_skills_from_every_format():
    # LeRobot task texts, LIBERO instructions and skill names all become names this way.
    assert slug("Put the Bowl on the plate!") == "put-the-bowl-on-the-plate"
    assert slug("  pick_up  the café mug ") == "pick-up-the-caf-mug"
    assert slug("?!") == ""
