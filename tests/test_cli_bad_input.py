"""Every subcommand with wrong arguments: exit 2, one line on stderr, no traceback, disk untouched.

The cases run in-process through `colada.cli.main` (fast); a few run as the user would, in a
subprocess, so the exit status and the whole stderr are what a shell sees.
"""

from __future__ import annotations

import hashlib
import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from colada.cli import main

ROOT = "{root}"  # replaced by the case folder


@pytest.fixture(scope="module")
def root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder with one of each thing a user might point a command at."""
    from colada.data.episodes import Episode, EpisodeFile, write_episodes
    from colada.skills import SkillLibrary, policy_spec
    from colada.train import TrainConfig

    root = tmp_path_factory.mktemp("corpus")
    rng = np.random.default_rng(0)

    def episodes(offset: float, state_dim: int = 6) -> list[Episode]:
        out = []
        for _ in range(2):
            s = np.cumsum(rng.normal(scale=0.1, size=(16, state_dim)), axis=0).astype(np.float32)
            out.append(
                Episode(obs={"state": s}, actions=np.tanh(s[:, :3] + offset).astype(np.float32))
            )
        return out

    write_episodes(
        root / "reach.hdf5",
        EpisodeFile(episodes(0.0), skill="reach", task="reach", description="reach"),
    )
    write_episodes(
        root / "wide.hdf5", EpisodeFile(episodes(0.0, state_dim=9), skill="wide", task="wide")
    )
    spec = policy_spec(
        "act-lora",
        "cpu",
        6,
        3,
        d_model=32,
        n_heads=2,
        ff_dim=64,
        n_vae_layers=1,
        n_encoder_layers=1,
        n_decoder_layers=2,
        chunk_size=5,
    )
    lib = SkillLibrary.create(root / "lib", spec, device="cpu")
    lib.pretrain(
        {"reach": ("reach the goal", episodes(0.0))},
        train=TrainConfig(steps=2, batch_size=4),
        progress=False,
    )
    (root / "notes.txt").write_text("not an episode file\n")
    (root / "fake.hdf5").write_text("text, not HDF5\n")
    (root / "fake.wav").write_text("text, not audio\n")
    (root / "list.json").write_text("[1, 2, 3]\n")
    (root / "study.sqlite").write_text("not a database\n")
    (root / "out.json").mkdir()  # a folder where a file is wanted
    (root / "out.hdf5").mkdir()
    (root / "ds-v21" / "meta").mkdir(parents=True)  # a LeRobot dataset of the older layout
    (root / "ds-v21" / "meta" / "info.json").write_text('{"codebase_version": "v2.1", "fps": 10}\n')
    from colada.study.store import EventStore

    EventStore(root / "real.sqlite").close()
    return root


def snapshot(folder: Path) -> dict[str, str]:
    """Every path under `folder` with its content hash (folders: 'dir')."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(folder):
        for d in dirnames:
            out[os.path.relpath(os.path.join(dirpath, d), folder)] = "dir"
        for f in filenames:
            p = os.path.join(dirpath, f)
            out[os.path.relpath(p, folder)] = hashlib.sha256(Path(p).read_bytes()).hexdigest()
    return out


# (id, argv with {root}, a fragment the one line must contain)
CASES = [
    # argument errors (argparse)
    ("no-such-command", ["teleport"], "invalid choice"),
    ("demo-bad-agent", ["demo", "--agent", "hal"], "invalid choice"),
    (
        "record-missing-out",
        ["record", "--suite", "mw-rlb15", "--task", "door-close", "--episodes", "1"],
        "--out",
    ),
    (
        "record-episodes-not-int",
        ["record", "--suite", "s", "--task", "t", "--episodes", "many", "--out", "a.hdf5"],
        "invalid int",
    ),
    ("bench-bad-preset", ["bench", "--suite", "mw-rlb15", "--preset", "huge"], "invalid choice"),
    (
        "pretrain-data-without-name",
        ["pretrain", "--library", "{root}/new", "--data", "{root}/reach.hdf5"],
        "NAME=FILE",
    ),
    (
        "transcribe-bad-backend",
        ["transcribe", "{root}/fake.wav", "--backend", "vosk"],
        "invalid choice",
    ),
    ("study-no-action", ["study"], "required"),
    ("robot-no-action", ["robot"], "required"),
    ("robot-steps-not-int", ["robot", "check", "--steps", "many"], "invalid int"),
    (
        "robot-lab-missing",
        ["robot", "check", "--lab", "{root}/no-lab.yaml"],
        "no such lab configuration file",
    ),
    (
        "robot-bad-host",
        ["robot", "check", "--host", "not a host!"],
        "neither an IP address nor a host name",
    ),
    ("study-port-not-int", ["study", "serve", "--port", "http"], "invalid int"),
    # destinations that cannot be written
    ("demo-json-is-a-folder", ["demo", "--json", "{root}/out.json"], "is a folder"),
    ("demo-json-under-a-file", ["demo", "--json", "{root}/notes.txt/out.json"], "is a file"),
    ("demo-video-is-a-folder", ["demo", "--video", "{root}/out.json"], "is a folder"),
    ("demo-cache-is-a-file", ["demo", "--cache", "{root}/notes.txt"], "is a file"),
    (
        "record-out-under-a-file",
        [
            "record",
            "--suite",
            "mw-rlb15",
            "--task",
            "door-close",
            "--episodes",
            "1",
            "--out",
            "{root}/notes.txt/door.hdf5",
        ],
        "is a file",
    ),
    (
        "record-out-is-a-folder",
        [
            "record",
            "--suite",
            "mw-rlb15",
            "--task",
            "door-close",
            "--episodes",
            "1",
            "--out",
            "{root}/out.hdf5",
        ],
        "is a folder",
    ),
    (
        "record-out-not-hdf5",
        [
            "record",
            "--suite",
            "mw-rlb15",
            "--task",
            "door-close",
            "--episodes",
            "1",
            "--out",
            "{root}/door.txt",
        ],
        ".hdf5",
    ),
    (
        "record-lerobot-out-is-hdf5",
        [
            "record",
            "--suite",
            "mw-rlb15",
            "--task",
            "door-close",
            "--episodes",
            "1",
            "--format",
            "lerobot",
            "--out",
            "{root}/door.hdf5",
        ],
        "writes a dataset folder",
    ),
    (
        "export-unknown-format",
        ["export", "--data", "{root}/reach.hdf5", "--to", "zarr", "{root}/z"],
        "unknown format 'zarr'",
    ),
    (
        "export-hdf5-not-hdf5",
        ["export", "--data", "{root}/reach.hdf5", "--to", "hdf5", "{root}/r.txt"],
        ".hdf5",
    ),
    (
        "export-to-existing-file",
        ["export", "--data", "{root}/reach.hdf5", "--to", "hdf5", "{root}/wide.hdf5"],
        "exists (--overwrite",
    ),
    (
        "record-lerobot-onto-a-folder-of-files",
        [
            "record",
            "--suite",
            "mw-rlb15",
            "--task",
            "door-close",
            "--episodes",
            "1",
            "--format",
            "lerobot",
            "--out",
            "{root}",
        ],
        "refusing to replace",
    ),
    (
        "export-lerobot-onto-a-file",
        ["export", "--data", "{root}/reach.hdf5", "--to", "lerobot", "{root}/notes.txt"],
        "is a file",
    ),
    (
        "export-missing-source",
        ["export", "--data", "{root}/none.hdf5", "--to", "lerobot", "{root}/ds"],
        "no such file",
    ),
    (
        "export-from-lerobot-v21",
        ["export", "--data", "{root}/ds-v21", "--to", "hdf5", "{root}/v21.hdf5"],
        "codebase_version is 'v2.1'",
    ),
    (
        "learn-folder-not-a-dataset",
        [
            "learn",
            "--library",
            "{root}/lib",
            "--skill",
            "push",
            "--data",
            "{root}/out.json",
            "--steps",
            "1",
        ],
        "out.json: has no meta/info.json",
    ),
    (
        "pretrain-lerobot-v21",
        ["pretrain", "--library", "{root}/new", "--data", "a={root}/ds-v21", "--steps", "1"],
        "v2.1",
    ),
    (
        "eval-json-is-a-folder",
        ["eval", "--library", "{root}/lib", "--suite", "mw-rlb15", "--json", "{root}/out.json"],
        "is a folder",
    ),
    (
        "eval-video-is-a-file",
        ["eval", "--library", "{root}/lib", "--suite", "mw-rlb15", "--video", "{root}/notes.txt"],
        "is a file",
    ),
    (
        "bench-out-is-a-file",
        ["bench", "--suite", "mw-rlb15", "--preset", "tiny", "--out", "{root}/notes.txt"],
        "is a file",
    ),
    (
        "pretrain-library-is-a-file",
        ["pretrain", "--library", "{root}/notes.txt", "--data", "a={root}/reach.hdf5"],
        "is a file",
    ),
    (
        "chat-speech-out-is-a-file",
        ["chat", "--dialog-only", "--speech-out", "{root}/notes.txt"],
        "is a file",
    ),
    (
        "study-analyze-out-is-a-file",
        ["study", "analyze", "--db", "{root}/real.sqlite", "--out", "{root}/notes.txt"],
        "is a file",
    ),
    ("study-serve-db-is-a-folder", ["study", "serve", "--db", "{root}/out.json"], "is a folder"),
    # empty text
    ("plan-empty-text", ["plan", "--text", ""], "--text: empty"),
    ("plan-blank-text", ["plan", "--text", "   \t "], "--text: empty"),
    (
        "learn-blank-skill",
        ["learn", "--library", "{root}/lib", "--skill", " ", "--data", "{root}/reach.hdf5"],
        "--skill: empty",
    ),
    (
        "learn-blank-description",
        [
            "learn",
            "--library",
            "{root}/lib",
            "--skill",
            "push",
            "--description",
            "",
            "--data",
            "{root}/reach.hdf5",
        ],
        "--description: empty",
    ),
    # bad files and names
    (
        "plan-unknown-domain",
        ["plan", "--domain", "moon_base", "--text", "make a sandwich"],
        "moon_base",
    ),
    (
        "plan-skills-not-an-object",
        ["plan", "--skills", "{root}/list.json", "--text", "add ham"],
        "list.json",
    ),
    (
        "plan-skills-missing",
        ["plan", "--skills", "{root}/none.json", "--text", "add ham"],
        "none.json",
    ),
    (
        "plan-library-and-skills",
        ["plan", "--library", "{root}/lib", "--skills", "{root}/list.json", "--text", "x"],
        "not both",
    ),
    (
        "record-unknown-suite",
        [
            "record",
            "--suite",
            "mw-nope",
            "--task",
            "x",
            "--episodes",
            "1",
            "--out",
            "{root}/a.hdf5",
        ],
        "mw-nope",
    ),
    (
        "record-unknown-task",
        [
            "record",
            "--suite",
            "mw-rlb15",
            "--task",
            "fly",
            "--episodes",
            "1",
            "--out",
            "{root}/a.hdf5",
        ],
        "fly",
    ),
    (
        "record-zero-episodes",
        [
            "record",
            "--suite",
            "mw-rlb15",
            "--task",
            "door-close",
            "--episodes",
            "0",
            "--out",
            "{root}/a.hdf5",
        ],
        "--episodes",
    ),
    (
        "pretrain-text-as-hdf5",
        ["pretrain", "--library", "{root}/new", "--data", "a={root}/fake.hdf5", "--steps", "1"],
        "fake.hdf5",
    ),
    (
        "pretrain-missing-data",
        ["pretrain", "--library", "{root}/new", "--data", "a={root}/none.hdf5", "--steps", "1"],
        "none.hdf5",
    ),
    (
        "pretrain-existing-library",
        ["pretrain", "--library", "{root}/lib", "--data", "a={root}/reach.hdf5", "--steps", "1"],
        "lib",
    ),
    (
        "learn-missing-library",
        ["learn", "--library", "{root}/nolib", "--skill", "push", "--data", "{root}/reach.hdf5"],
        "nolib",
    ),
    (
        "learn-existing-skill",
        [
            "learn",
            "--library",
            "{root}/lib",
            "--skill",
            "reach",
            "--data",
            "{root}/reach.hdf5",
            "--steps",
            "1",
        ],
        "reach",
    ),
    (
        "learn-wrong-state-size",
        [
            "learn",
            "--library",
            "{root}/lib",
            "--skill",
            "wide",
            "--data",
            "{root}/wide.hdf5",
            "--steps",
            "1",
        ],
        "wide",
    ),
    (
        "learn-text-as-hdf5",
        [
            "learn",
            "--library",
            "{root}/lib",
            "--skill",
            "push",
            "--data",
            "{root}/fake.hdf5",
            "--steps",
            "1",
        ],
        "fake.hdf5",
    ),
    (
        "eval-unknown-skill",
        [
            "eval",
            "--library",
            "{root}/lib",
            "--suite",
            "mw-rlb15",
            "--skills",
            "fly",
            "--episodes",
            "1",
        ],
        "fly",
    ),
    ("eval-missing-library", ["eval", "--library", "{root}/nolib", "--suite", "mw-rlb15"], "nolib"),
    ("bench-unknown-suite", ["bench", "--suite", "mw-nope", "--out", "{root}/bench"], "mw-nope"),
    ("library-ls-missing", ["library", "ls", "{root}/nolib"], "nolib"),
    ("library-ls-a-file", ["library", "ls", "{root}/notes.txt"], "notes.txt"),
    ("library-show-unknown-skill", ["library", "show", "{root}/lib", "fly"], "fly"),
    ("library-rm-unknown-skill", ["library", "rm", "{root}/lib", "fly"], "fly"),
    ("suites-unknown", ["suites", "mw-nope"], "mw-nope"),
    ("transcribe-missing-file", ["transcribe", "{root}/none.wav"], "none.wav"),
    ("transcribe-text-as-audio", ["transcribe", "{root}/fake.wav"], "fake.wav"),
    (
        "study-analyze-not-a-database",
        ["study", "analyze", "--db", "{root}/study.sqlite", "--out", "{root}/an"],
        "study.sqlite",
    ),
    (
        "study-simulate-existing-db",
        ["study", "simulate", "--db", "{root}/real.sqlite", "--out", "{root}/sim"],
        "real.sqlite",
    ),
    (
        "chat-speech-in-missing",
        [
            "chat",
            "--dialog-only",
            "--speech-in",
            "{root}/none.wav",
            "--stt",
            "pocketsphinx",
            "--tts",
            "espeak",
            "--vad",
            "webrtc",
        ],
        "none.wav",
    ),
    ("chat-unknown-domain", ["chat", "--dialog-only", "--domain", "moon_base"], "moon_base"),
]


def _argv(argv: list[str], root: Path) -> list[str]:
    return [a.replace(ROOT, str(root)) for a in argv]


@pytest.mark.parametrize("argv,fragment", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_and_exit_2(
    root: Path, argv: list[str], fragment: str, capsys, monkeypatch
) -> None:
    monkeypatch.chdir(root)  # relative paths land in the corpus folder, where the snapshot looks
    before = snapshot(root)
    rc = main(_argv(argv, root))
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert rc == 2, (rc, out, err)
    assert len(lines) == 1, err
    assert "Traceback" not in err and "Traceback" not in out
    assert lines[0].startswith("colada"), lines[0]
    assert fragment in lines[0], lines[0]
    assert snapshot(root) == before


def test_study_serve_on_a_port_in_use(root: Path, capsys) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        before = snapshot(root)
        rc = main(["study", "serve", "--port", str(port), "--db", str(root / "new.sqlite")])
    err = capsys.readouterr().err
    assert rc == 2 and err.strip().splitlines() == [
        f"colada study: error: cannot listen on 127.0.0.1:{port} (Address already in use)"
    ]
    assert snapshot(root) == before


def test_the_corpus_is_large_and_covers_every_subcommand() -> None:
    from colada.cli import COMMANDS

    assert len(CASES) >= 30
    assert set(COMMANDS) <= {c[1][0] for c in CASES}


@pytest.mark.parametrize(
    "argv,fragment",
    [
        (
            [
                "record",
                "--suite",
                "mw-rlb15",
                "--task",
                "door-close",
                "--episodes",
                "1",
                "--out",
                "{root}/notes.txt/door.hdf5",
            ],
            "notes.txt is a file",
        ),
        (["plan", "--text", ""], "--text: empty"),
        (["library", "ls"], "the following arguments are required: library"),
    ],
    ids=["record-out-under-a-file", "plan-empty-text", "library-missing-argument"],
)
def test_as_a_user_runs_it(root: Path, argv: list[str], fragment: str) -> None:
    before = snapshot(root)
    r = subprocess.run(
        [sys.executable, "-m", "colada.cli", *_argv(argv, root)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=root,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0] and "Traceback" not in r.stderr, r.stderr
    assert snapshot(root) == before
