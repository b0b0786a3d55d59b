"""`colada chat --speech-in`: spoken turns from WAV files, through whisper, the planner and the
dialog, to a confirmed plan; the robot's turns come out as speech files."""

from __future__ import annotations

import json

from colada.cli import main
from colada.speech import write_wav


def test_chat_from_wav_turns_confirms_the_spoken_plan(piper, tmp_path, capsys):
    turns = []
    for i, text in enumerate(
        ["Bread, then cheese, then another slice of bread.", "Yes, that's right."]
    ):
        audio, sr = piper.synthesize(text)
        path = tmp_path / f"turn{i}.wav"
        write_wav(path, audio, sr)
        turns.append(str(path))
    out_dir = tmp_path / "robot"
    code = main(["chat", "--dialog-only", "--speech-in", *turns, "--speech-out", str(out_dir)])
    assert code == 0
    out = capsys.readouterr().out
    plan = json.loads(out[out.index("{") :])
    assert [s["skill"] for s in plan["steps"]] == [
        "place-bottom-bread",
        "add-cheese",
        "place-top-bread",
    ]
    assert len(list(out_dir.glob("*.wav"))) >= 3  # the robot spoke its turns
