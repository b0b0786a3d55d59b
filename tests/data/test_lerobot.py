"""LeRobotDataset v3.0 folders: the round trip, learning from one, and one clear error per defect.

These run on COLADA's own environment (pyarrow + PyAV). test_lerobot_peer.py checks the same
folders against LeRobot's own code, in LeRobot's venv.
"""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from colada.cli import main
from colada.data.episodes import EpisodeFile, read_episodes, write_episodes
from colada.data.formats import load_episode_file
from colada.data.lerobot import (
    INFO_PATH,
    frame_error,
    read_lerobot,
    within_frame_tolerance,
    write_lerobot,
)
from colada.errors import EpisodeError

# Frames go through AV1 (yuv420p, crf 30, LeRobot's defaults): lossy; the tolerance the module
# states (colada.data.lerobot.FRAME_TOLERANCE) is what the round trip is held to.
close_frames = within_frame_tolerance


@pytest.fixture
def demo_file(episodes) -> EpisodeFile:
    eps = episodes(0.0, n=3, T=20, cameras=("front", "wrist"))
    for i, e in enumerate(eps):
        e.success = i != 1
    return EpisodeFile(
        eps,
        suite="mw-rlb15",
        task="door-close",
        skill="door-close",
        description="close the door",
        control="ee_delta",
        fps=20.0,
    )


def test_round_trip_same_arrays_frames_within_tolerance(tmp_path, demo_file):
    write_lerobot(tmp_path / "ds", demo_file)
    back = read_lerobot(tmp_path / "ds")
    assert (back.suite, back.task, back.skill, back.description, back.control, back.fps) == (
        "mw-rlb15",
        "door-close",
        "door-close",
        "close the door",
        "ee_delta",
        20.0,
    )
    assert back.cameras == ["front", "wrist"] and len(back.episodes) == 3
    for a, b in zip(demo_file.episodes, back.episodes):
        np.testing.assert_array_equal(a.obs["state"], b.obs["state"])
        np.testing.assert_array_equal(a.actions, b.actions)
        assert (a.success, a.seed) == (b.success, b.seed)
        for cam in ("front", "wrist"):
            assert b.obs[f"{cam}_rgb"].dtype == np.uint8
            assert close_frames(a.obs[f"{cam}_rgb"], b.obs[f"{cam}_rgb"]), frame_error(
                a.obs[f"{cam}_rgb"], b.obs[f"{cam}_rgb"]
            )
    # LeRobot's own layout: one row per frame, the task as text, every episode in one mp4.
    info = json.loads((tmp_path / "ds" / INFO_PATH).read_text())
    assert info["codebase_version"] == "v3.0" and info["total_frames"] == 60 and info["fps"] == 20
    assert info["features"]["observation.images.front"]["dtype"] == "video"
    table = pq.read_table(tmp_path / "ds/data/chunk-000/file-000.parquet")
    assert table.num_rows == 60 and {"observation.state", "action", "task_index"} <= set(
        table.column_names
    )
    tasks = pq.read_table(tmp_path / "ds/meta/tasks.parquet")  # pandas reads the text as its index
    assert tasks.column("__index_level_0__").to_pylist() == ["close the door"]
    assert b"index_columns" in tasks.schema.metadata[b"pandas"]
    assert load_episode_file(tmp_path / "ds").cameras == []  # state-only readers decode no video


def test_export_and_import_through_the_cli(tmp_path, demo_file, capsys):
    src = write_episodes(tmp_path / "d.hdf5", demo_file)
    assert main(["export", "--data", str(src), "--to", "lerobot", str(tmp_path / "ds")]) == 0
    assert (
        main(
            ["export", "--data", str(tmp_path / "ds"), "--to", "hdf5", str(tmp_path / "back.hdf5")]
        )
        == 0
    )
    back = read_episodes(tmp_path / "back.hdf5")
    assert back.description == "close the door" and back.cameras == ["front", "wrist"]
    for a, b in zip(demo_file.episodes, back.episodes):
        np.testing.assert_array_equal(a.actions, b.actions)
        np.testing.assert_array_equal(a.obs["state"], b.obs["state"])
        assert close_frames(a.obs["front_rgb"], b.obs["front_rgb"])
    assert "wrote 3 episodes" in capsys.readouterr().out
    # A second export onto the dataset needs --overwrite, then replaces it whole.
    assert main(["export", "--data", str(src), "--to", "lerobot", str(tmp_path / "ds")]) == 2
    assert (
        main(["export", "--data", str(src), "--to", "lerobot", str(tmp_path / "ds"), "--overwrite"])
        == 0
    )
    assert read_lerobot(tmp_path / "ds").description == "close the door"


def test_learn_and_pretrain_take_a_lerobot_folder(tmp_path, episodes, spec):
    from colada.skills import SkillLibrary
    from colada.train import TrainConfig

    lib = SkillLibrary.create(tmp_path / "lib", spec(), device="cpu")
    lib.pretrain(
        {"reach": ("reach", episodes(0.0, n=2))},
        train=TrainConfig(steps=2, batch_size=4),
        progress=False,
    )
    write_lerobot(tmp_path / "push", EpisodeFile(episodes(0.5, n=2), description="push the block"))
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
                "2",
                "--device",
                "cpu",
            ]
        )
        == 0
    )
    assert SkillLibrary.open(tmp_path / "lib").info("push").description == "push the block"
    assert (
        main(
            [
                "pretrain",
                "--library",
                str(tmp_path / "lib2"),
                "--data",
                f"push={tmp_path / 'push'}",
                "--steps",
                "1",
                "--device",
                "cpu",
            ]
        )
        == 0
    )


def test_replacing_refuses_a_folder_that_is_not_a_dataset(tmp_path, demo_file):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me")
    with pytest.raises(EpisodeError, match="refusing to replace"):
        write_lerobot(tmp_path / "mine", demo_file, overwrite=True)
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep me"
    assert [p.name for p in tmp_path.iterdir()] == ["mine"]  # no temp folder left behind


def test_a_failed_rewrite_leaves_the_old_dataset(tmp_path, demo_file, monkeypatch):
    import colada.data.lerobot as lerobot

    write_lerobot(tmp_path / "ds", demo_file)
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))

    def disk_full(*_args, **_kw):  # the encoder dies halfway through the new dataset
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(lerobot, "_encode_video", disk_full)
    with pytest.raises(OSError, match="No space"):
        write_lerobot(tmp_path / "ds", demo_file, overwrite=True)
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before
    assert len(read_lerobot(tmp_path / "ds").episodes) == 3


def _remove(rel):
    def f(root):
        p = root / rel
        p.unlink()

    return f


def _drop_column(rel, column):
    def f(root):
        t = pq.read_table(root / rel)
        pq.write_table(t.drop_columns([column]), root / rel)

    return f


def _edit_info(change):
    def f(root):
        info = json.loads((root / INFO_PATH).read_text())
        change(info)
        (root / INFO_PATH).write_text(json.dumps(info))

    return f


BROKEN = [
    ("no-info", _remove(INFO_PATH), "has no meta/info.json"),
    (
        "info-not-json",
        lambda r: (r / INFO_PATH).write_text("{nope"),
        "info.json: is not valid JSON",
    ),
    ("v2.1", _edit_info(lambda i: i.update(codebase_version="v2.1")), "codebase_version is 'v2.1'"),
    ("no-action-feature", _edit_info(lambda i: i["features"].pop("action")), "no feature 'action'"),
    ("no-tasks", _remove("meta/tasks.parquet"), "has no meta/tasks.parquet"),
    (
        "no-episodes",
        _remove("meta/episodes/chunk-000/file-000.parquet"),
        "meta/episodes/chunk-*/file-*.parquet",
    ),
    (
        "no-data",
        _remove("data/chunk-000/file-000.parquet"),
        "has no data/chunk-000/file-000.parquet",
    ),
    (
        "no-action-column",
        _drop_column("data/chunk-000/file-000.parquet", "action"),
        "file-000.parquet: has no column 'action'",
    ),
    (
        "no-state-column",
        _drop_column("data/chunk-000/file-000.parquet", "observation.state"),
        "has no column 'observation.state'",
    ),
    (
        "no-video-column",
        _drop_column(
            "meta/episodes/chunk-000/file-000.parquet",
            "videos/observation.images.front/from_timestamp",
        ),
        "has no column 'videos/observation.images.front/from_timestamp'",
    ),
    (
        "no-video",
        _remove("videos/observation.images.front/chunk-000/file-000.mp4"),
        "has no videos/observation.images.front/chunk-000/file-000.mp4",
    ),
    (
        "video-not-video",
        lambda r: (r / "videos/observation.images.front/chunk-000/file-000.mp4").write_text("x"),
        "is not a readable video",
    ),
    (
        "data-not-parquet",
        lambda r: (r / "data/chunk-000/file-000.parquet").write_text("x"),
        "is not a readable parquet file",
    ),
]


@pytest.fixture
def dataset(tmp_path, episodes):
    root = tmp_path / "good"
    write_lerobot(
        root, EpisodeFile(episodes(0.0, n=2, T=8, cameras=("front",)), description="reach")
    )
    return root


@pytest.mark.parametrize("case,breaks,fragment", BROKEN, ids=[c[0] for c in BROKEN])
def test_bad_folder_one_line_error_naming_the_file(
    tmp_path, dataset, case, breaks, fragment, capsys
):
    import shutil

    root = tmp_path / "ds"
    shutil.copytree(dataset, root)
    breaks(root)
    with pytest.raises(EpisodeError, match=None) as err:
        read_lerobot(root)
    assert fragment in str(err.value) and "\n" not in str(err.value)
    code = main(["export", "--data", str(root), "--to", "hdf5", str(tmp_path / "out.hdf5")])
    line = capsys.readouterr().err
    assert code == 2 and fragment in line and line.count("\n") == 1 and "Traceback" not in line
    assert not (tmp_path / "out.hdf5").exists()


def test_missing_camera_and_multi_task_are_named(tmp_path, dataset):
    with pytest.raises(EpisodeError, match="has no camera 'top'"):
        read_lerobot(dataset, cameras=("top",))
    with pytest.raises(EpisodeError, match="has no episode of task 'fly'"):
        read_lerobot(dataset, task="fly")
    with pytest.raises(EpisodeError, match="no such folder"):
        read_lerobot(tmp_path / "nothing")


def test_record_writes_a_lerobot_folder(tmp_path, capsys):
    argv = [
        "record",
        "--suite",
        "mw-goal10",
        "--task",
        "reach",
        "--episodes",
        "1",
        "--cameras",
        "corner",
        "--size",
        "24",
        "--seed",
        "1",
    ]
    assert main([*argv, "--format", "lerobot", "--out", str(tmp_path / "reach")]) == 0
    assert "wrote 1 episodes" in capsys.readouterr().out
    assert main([*argv, "--out", str(tmp_path / "reach.hdf5")]) == 0
    lr, h5 = read_lerobot(tmp_path / "reach"), read_episodes(tmp_path / "reach.hdf5")
    assert (lr.suite, lr.skill, lr.description, lr.cameras) == (
        h5.suite,
        h5.skill,
        h5.description,
        ["corner"],
    )
    np.testing.assert_array_equal(lr.episodes[0].actions, h5.episodes[0].actions)
    np.testing.assert_array_equal(lr.episodes[0].obs["state"], h5.episodes[0].obs["state"])
    assert close_frames(lr.episodes[0].obs["corner_rgb"], h5.episodes[0].obs["corner_rgb"])
    assert main([*argv, "--format", "lerobot", "--out", str(tmp_path / "x.hdf5")]) == 2
    assert "writes a dataset folder" in capsys.readouterr().err


def test_odd_frame_sizes_are_refused_before_writing(tmp_path, episodes):
    eps = episodes(0.0, n=1, T=4, cameras=("front",), size=25)
    with pytest.raises(EpisodeError, match="front_rgb: camera 'front' frames are 25x25"):
        write_lerobot(tmp_path / "ds", EpisodeFile(eps))
    assert not (tmp_path / "ds").exists()
