"""What every speech backend is: the `Transcript` record, the STT/TTS protocols, their registry.

Backends register by name with a small decorator (`@register_stt("whisper")`); `make_stt` /
`make_tts` build one by name. Backend modules import their third-party package inside the
constructor, so `import colada.speech` stays light and a missing package is a `SpeechError`
that says what to install, raised only when that backend is asked for.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar, runtime_checkable

import numpy as np

from colada.errors import UnknownNameError

# Modules that hold the built-in backends; imported on first lookup so registration happens.
_BUILTIN_MODULES = (
    "colada.speech.whisper",
    "colada.speech.sphinx",
    "colada.speech.openai_api",
    "colada.speech.piper_tts",
    "colada.speech.espeak",
)


@dataclass(frozen=True)
class Transcript:
    """What a speech-to-text backend heard.

    `confidence` is in [0, 1] (backend-specific: Whisper's exp(mean token log-probability),
    pocketsphinx's posterior); `duration` is the audio's length in seconds.
    """

    text: str
    confidence: float
    duration: float
    backend: str = ""
    avg_logprob: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "text": self.text,
            "confidence": self.confidence,
            "duration": self.duration,
            "backend": self.backend,
            "avg_logprob": self.avg_logprob,
        }


@runtime_checkable
class SpeechToText(Protocol):
    """Speech in, text out. `audio` is float32 mono in [-1, 1] at `sample_rate` Hz."""

    name: str

    def transcribe(self, audio: np.ndarray, sample_rate: int) -> Transcript: ...


@runtime_checkable
class TextToSpeech(Protocol):
    """Text in, speech out: float32 mono audio in [-1, 1] and its sample rate."""

    name: str

    def synthesize(self, text: str) -> tuple[np.ndarray, int]: ...


T = TypeVar("T")
_STT: dict[str, Callable[..., SpeechToText]] = {}
_TTS: dict[str, Callable[..., TextToSpeech]] = {}


def register_stt(name: str) -> Callable[[T], T]:
    """Class decorator: make a speech-to-text backend available as `make_stt(name)`."""

    def deco(factory: T) -> T:
        _STT[name] = factory  # type: ignore[assignment]
        return factory

    return deco


def register_tts(name: str) -> Callable[[T], T]:
    """Class decorator: make a text-to-speech backend available as `make_tts(name)`."""

    def deco(factory: T) -> T:
        _TTS[name] = factory  # type: ignore[assignment]
        return factory

    return deco


def _load_builtins() -> None:
    for module in _BUILTIN_MODULES:
        importlib.import_module(module)


def stt_backends() -> list[str]:
    """Names of the registered speech-to-text backends, default first."""
    _load_builtins()
    return sorted(_STT, key=lambda n: (n != "whisper", n))


def tts_backends() -> list[str]:
    """Names of the registered text-to-speech backends, default first."""
    _load_builtins()
    return sorted(_TTS, key=lambda n: (n != "piper", n))


def make_stt(name: str = "whisper", **options: Any) -> SpeechToText:
    """Build the speech-to-text backend `name` (whisper, pocketsphinx, openai)."""
    _load_builtins()
    if name not in _STT:
        raise UnknownNameError(
            f"unknown speech-to-text backend {name!r}; expected one of {stt_backends()}"
        )
    return _STT[name](**options)


def make_tts(name: str = "piper", **options: Any) -> TextToSpeech:
    """Build the text-to-speech backend `name` (piper, espeak, openai)."""
    _load_builtins()
    if name not in _TTS:
        raise UnknownNameError(
            f"unknown text-to-speech backend {name!r}; expected one of {tts_backends()}"
        )
    return _TTS[name](**options)
