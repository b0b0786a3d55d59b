"""Shared speech fixtures: each model loads once per session; clips are synthesized, never stored."""

from __future__ import annotations

import numpy as np
import pytest

from colada.errors import MissingSystemPackage, SpeechError

# The kitchen domain's skills as a user would name them, plus whole requests: the plain data
# the dialog part hands to speech (speech never imports dialog).
KITCHEN_PHRASES = [
    "place the bottom bread",
    "put the bread down",
    "add ham",
    "add the ham",
    "add cheese",
    "add the cheese",
    "add lettuce",
    "add the lettuce",
    "add tomato",
    "add the tomato",
    "spread butter",
    "spread the butter",
    "cut the sandwich",
    "place the top bread",
    "put the top bread on",
    "make me a sandwich",
    "make a ham and cheese sandwich",
    # the domain's skill descriptions, as colada.dialog's kitchen domain words them
    "place the bottom slice of bread on the plate",
    "add ham to the sandwich",
    "add cheese to the sandwich",
    "add lettuce to the sandwich",
    "add tomato to the sandwich",
    "spread butter on the bread",
    "cut the sandwich in half",
    "put the top slice of bread on the sandwich",
]


def _build(factory, **kwargs):
    try:
        return factory(**kwargs)
    except SpeechError as e:  # only when the package or program is truly absent
        pytest.skip(f"backend unavailable here: {e}")


def sound_devices():
    """sounddevice, or a skip that names the system package when PortAudio is not installed."""
    from colada.speech.devices import _sounddevice

    try:
        return _sounddevice()
    except MissingSystemPackage as e:
        pytest.skip(str(e))


def input_device_present() -> bool:
    sd = sound_devices()
    try:
        sd.query_devices(None, kind="input")
    except sd.PortAudioError:
        return False
    return True


@pytest.fixture(scope="session")
def kitchen_phrases() -> list[str]:
    return list(KITCHEN_PHRASES)


@pytest.fixture(scope="session")
def piper():
    from colada.speech import make_tts

    # no sampled noise: the same text gives the same audio, so every run hears the same clips
    return _build(make_tts, name="piper", noise_scale=0.0, noise_w_scale=0.0)


@pytest.fixture(scope="session")
def espeak():
    from colada.speech import make_tts

    return _build(make_tts, name="espeak")


@pytest.fixture(scope="session")
def whisper():
    from colada.speech import make_stt

    return _build(make_stt, name="whisper", vocabulary=KITCHEN_PHRASES)


@pytest.fixture(scope="session")
def sphinx():
    from colada.speech import make_stt

    return _build(make_stt, name="pocketsphinx", vocabulary=KITCHEN_PHRASES)


@pytest.fixture(scope="session")
def silero():
    from colada.speech import SileroVad

    return _build(SileroVad)


@pytest.fixture(scope="session")
def say(piper):
    """text -> (audio, rate) with piper, cached for the session."""
    cache: dict[str, tuple[np.ndarray, int]] = {}

    def synth(text: str) -> tuple[np.ndarray, int]:
        if text not in cache:
            cache[text] = piper.synthesize(text)
        return cache[text]

    return synth
