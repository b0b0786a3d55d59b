"""Round trip: kitchen requests spoken by piper, heard through the voice channel, planned.

speech (piper) -> WavInput -> VAD turn end -> Whisper -> `colada plan --json` -> skills.
The issue asks for the expected plan on at least 9 of 10 requests.
"""

from __future__ import annotations

import json

import pytest

from colada.speech import FileSpeaker, VoiceChannel, WavInput, normalize_words

REQUESTS = [
    ("Put the bottom bread on the plate.", ["place-bottom-bread"]),
    ("Add the ham.", ["add-ham"]),
    ("Add cheese and then lettuce.", ["add-cheese", "add-lettuce"]),
    ("Spread butter on the bread.", ["spread-butter"]),
    ("Add a slice of tomato.", ["add-tomato"]),
    ("Put the top bread on.", ["place-top-bread"]),
    ("Cut the sandwich in half.", ["cut-sandwich"]),
    (
        "First the bottom bread, then ham, then cheese.",
        ["place-bottom-bread", "add-ham", "add-cheese"],
    ),
    (
        "Spread the butter, add the ham, and cut it in half.",
        ["spread-butter", "add-ham", "cut-sandwich"],
    ),
    (
        "Put the bread down, then lettuce and tomato.",
        ["place-bottom-bread", "add-lettuce", "add-tomato"],
    ),
]


@pytest.fixture(scope="module")
def heard(whisper, piper, silero, say) -> list[str | None]:
    """What the robot heard for each request, through the full listening path."""
    turns = [say(text) for text, _ in REQUESTS]
    channel = VoiceChannel(
        whisper, piper, WavInput(turns), FileSpeaker(), silero, cue=lambda s: None
    )
    return [channel.listen() for _ in REQUESTS]


def test_speech_round_trip_words(heard):
    exact = [
        normalize_words(h or "") == normalize_words(text) for h, (text, _) in zip(heard, REQUESTS)
    ]
    assert sum(exact) >= 9, list(zip([t for t, _ in REQUESTS], heard))


def _plan(text: str, capsys) -> list[str | None]:
    from colada.cli import main

    capsys.readouterr()
    assert main(["plan", "--domain", "kitchen", "--text", text, "--json"]) == 0
    return [step["skill"] for step in json.loads(capsys.readouterr().out)["steps"]]


def test_speech_round_trip_plans(heard, capsys):
    pytest.importorskip("colada.dialog")
    # the planner gets the typed requests right, so any miss below is the speech path's
    typed = [_plan(text, capsys) == expected for text, expected in REQUESTS]
    assert all(typed), typed
    spoken = [_plan(h or "", capsys) == expected for h, (_, expected) in zip(heard, REQUESTS)]
    assert sum(spoken) >= 9, list(zip(heard, spoken))
