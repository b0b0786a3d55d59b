"""`colada transcribe`: prints the text; bad files and names exit 2 with one line."""

from __future__ import annotations

import json

import pytest

from colada.cli import main
from colada.speech import normalize_words, write_wav


@pytest.fixture(scope="module")
def request_wav(tmp_path_factory, say):
    audio, rate = say("Add the lettuce, then put the top bread on.")
    return write_wav(tmp_path_factory.mktemp("wav") / "request.wav", audio, rate)


def test_transcribe_prints_the_text(request_wav, capsys):
    args = [
        "transcribe",
        str(request_wav),
        "--phrase",
        "add lettuce",
        "--phrase",
        "put the top bread on",
    ]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert normalize_words(out) == normalize_words("add the lettuce then put the top bread on")


def test_transcribe_json_with_pocketsphinx_and_a_phrase_file(
    request_wav, kitchen_phrases, tmp_path, capsys
):
    phrases = tmp_path / "phrases.txt"
    phrases.write_text("\n".join(kitchen_phrases) + "\n")
    rc = main(
        [
            "transcribe",
            str(request_wav),
            "--backend",
            "pocketsphinx",
            "--phrases",
            str(phrases),
            "--json",
        ]
    )
    assert rc == 0
    result = json.loads(capsys.readouterr().out)
    assert result["backend"] == "pocketsphinx" and result["duration"] > 1.0
    assert normalize_words(result["text"]) == normalize_words(
        "add the lettuce then put the top bread on"
    )


def test_transcribe_errors_are_one_line(tmp_path, capsys):
    assert main(["transcribe", str(tmp_path / "nothing.wav")]) == 2
    err = capsys.readouterr().err
    assert (
        err.strip() == f"colada transcribe: error: {tmp_path / 'nothing.wav'}: no such audio file"
    )
    junk = tmp_path / "junk.wav"
    junk.write_bytes(b"\x00" * 100)
    assert main(["transcribe", str(junk)]) == 2
    err = capsys.readouterr().err
    assert "junk.wav: cannot read audio" in err and len(err.strip().splitlines()) == 1
    assert main(["transcribe", str(junk), "--phrases", str(tmp_path / "none.txt")]) == 2
    assert "none.txt: cannot read phrases" in capsys.readouterr().err
    assert main(["transcribe", str(junk), "--backend", "pocketsphinx", "--model", "x"]) == 2
    assert "--model applies to whisper" in capsys.readouterr().err
