"""`colada suites` and `colada record`: output, and bad arguments exit 2 with one line."""

from __future__ import annotations

import json

import pytest

from colada.cli import main
from colada.data.episodes import read_episodes


def test_suites_lists_all_and_one(capsys):
    assert main(["suites", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    rows = {r["name"]: r for r in out["suites"]}
    assert rows["mw-rlb15"]["tasks"] == 15 and rows["mw-rlb15"]["folds"] == 5
    assert main(["suites", "mw-goal10", "--json"]) == 0
    one = json.loads(capsys.readouterr().out)
    tasks = {t["name"]: t for t in one["tasks"]}
    assert tasks["stick-pull"]["fold"] == 1 and tasks["faucet-open"]["fold"] == 2
    assert tasks["reach"]["description"] == "reach for the far spot on the table"
    assert main(["suites", "mw-rlb15"]) == 0
    table = capsys.readouterr().out
    assert "door-close" in table and "close the door" in table


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--suite", "nope", "--task", "push", "--episodes", "1"], "unknown suite 'nope'"),
        (["--suite", "mw-rlb15", "--task", "fly", "--episodes", "1"], "no task 'fly'"),
        (["--suite", "mw-rlb15", "--task", "push", "--episodes", "0"], "--episodes must be >= 1"),
        (
            ["--suite", "mw-rlb15", "--task", "push", "--episodes", "1", "--cameras", "fisheye"],
            "no camera 'fisheye'",
        ),
        (
            ["--suite", "mw-rlb15", "--task", "push", "--episodes", "1", "--noise", "-1"],
            "action_noise",
        ),
    ],
)
def test_record_bad_arguments_exit_2_with_one_line(tmp_path, capsys, argv, message):
    code = main(["record", *argv, "--out", str(tmp_path / "x.hdf5")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and message in err
    assert not (tmp_path / "x.hdf5").exists()


def test_suites_unknown_exits_2(capsys):
    assert main(["suites", "nope"]) == 2
    assert "unknown suite" in capsys.readouterr().err


def test_record_writes_an_episode_file(tmp_path, capsys):
    out = tmp_path / "reach.hdf5"
    code = main(
        [
            "record",
            "--suite",
            "mw-goal10",
            "--task",
            "reach",
            "--episodes",
            "1",
            "--out",
            str(out),
            "--cameras",
            "corner",
            "--size",
            "24",
            "--seed",
            "1",
        ]
    )
    assert code == 0
    assert "wrote 1 episodes" in capsys.readouterr().out
    f = read_episodes(out)
    assert f.suite == "mw-goal10" and f.skill == "reach" and f.cameras == ["corner"]
    assert f.episodes[0].obs["corner_rgb"].shape[1:] == (24, 24, 3)
