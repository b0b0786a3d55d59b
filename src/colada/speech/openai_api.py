"""OpenAI-compatible speech services (the seed's setup): `/audio/transcriptions` and `/audio/speech`.

An option, never the default. The base URL and key come from the arguments or from
OPENAI_BASE_URL / OPENAI_API_KEY; any server speaking the same protocol works.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from colada.errors import SpeechError
from colada.speech.audio import as_mono_float32, wav_bytes
from colada.speech.base import Transcript, register_stt, register_tts
from colada.speech.vocabulary import Vocabulary

OPENAI_URL = "https://api.openai.com/v1"
SPEECH_PCM_RATE = 24_000  # the API's "pcm" format: raw 16-bit little-endian mono at 24 kHz


class _Client:
    def __init__(self, base_url: str | None, api_key: str | None, timeout_s: float):
        import httpx

        self.base_url = (base_url or os.environ.get("OPENAI_BASE_URL") or OPENAI_URL).rstrip("/")
        key = api_key if api_key is not None else os.environ.get("OPENAI_API_KEY")
        if not key and self.base_url == OPENAI_URL:
            raise SpeechError(
                "the OpenAI speech API needs a key: set OPENAI_API_KEY or pass api_key"
            )
        headers = {"Authorization": f"Bearer {key}"} if key else {}
        self._http = httpx.Client(base_url=self.base_url, headers=headers, timeout=timeout_s)
        self._httpx = httpx

    def post(self, path: str, **kwargs: Any) -> Any:
        url = f"{self.base_url}{path}"
        try:
            resp = self._http.post(path, **kwargs)
        except self._httpx.TimeoutException as e:
            raise SpeechError(f"{url}: no answer within {self._http.timeout.read} s") from e
        except self._httpx.HTTPError as e:
            raise SpeechError(f"{url}: cannot reach the server ({type(e).__name__}: {e})") from e
        if resp.status_code != 200:
            body = resp.text.strip().replace("\n", " ")[:200]
            raise SpeechError(f"{url}: HTTP {resp.status_code}: {body}")
        return resp


@register_stt("openai")
class OpenAISTT:
    """POST /audio/transcriptions with a WAV file; the domain's phrases go in `prompt`."""

    name = "openai"

    def __init__(
        self,
        model: str = "whisper-1",
        vocabulary: Vocabulary | Sequence[str] = (),
        language: str = "en",
        base_url: str | None = None,
        api_key: str | None = None,
        timeout_s: float = 30.0,
    ):
        self._client = _Client(base_url, api_key, timeout_s)
        vocab = vocabulary if isinstance(vocabulary, Vocabulary) else Vocabulary.of(vocabulary)
        self.model, self.language, self.prompt = model, language, vocab.whisper_prompt()

    def transcribe(self, audio: np.ndarray, sample_rate: int) -> Transcript:
        audio = as_mono_float32(audio)
        duration = len(audio) / sample_rate
        data = {"model": self.model, "language": self.language, "response_format": "json"}
        if self.prompt:
            data["prompt"] = self.prompt
        files = {"file": ("speech.wav", wav_bytes(audio, sample_rate), "audio/wav")}
        resp = self._client.post("/audio/transcriptions", data=data, files=files)
        try:
            body = resp.json()
            text = body["text"]
        except (ValueError, KeyError, TypeError) as e:
            raise SpeechError(
                f"{self._client.base_url}/audio/transcriptions: expected JSON with a 'text' field, "
                f"got {resp.text[:80]!r}"
            ) from e
        if not isinstance(text, str):
            raise SpeechError(
                f"{self._client.base_url}/audio/transcriptions: 'text' is not a string"
            )
        text = text.strip()
        # The plain JSON format carries no scores: a non-empty answer counts as confident.
        return Transcript(text, 1.0 if text else 0.0, duration, self.name, None)


@register_tts("openai")
class OpenAITTS:
    """POST /audio/speech asking for raw PCM (no container to parse)."""

    name = "openai"

    def __init__(
        self,
        model: str = "tts-1",
        voice: str = "alloy",
        base_url: str | None = None,
        api_key: str | None = None,
        timeout_s: float = 30.0,
    ):
        self._client = _Client(base_url, api_key, timeout_s)
        self.model, self.voice = model, voice

    def synthesize(self, text: str) -> tuple[np.ndarray, int]:
        if not text.strip():
            raise SpeechError("openai speech: nothing to say (empty text)")
        payload = {
            "model": self.model,
            "voice": self.voice,
            "input": text,
            "response_format": "pcm",
        }
        resp = self._client.post("/audio/speech", json=payload)
        raw = resp.content
        if len(raw) < 2 or len(raw) % 2:
            raise SpeechError(
                f"{self._client.base_url}/audio/speech: expected 16-bit PCM, got {len(raw)} bytes"
            )
        audio = np.frombuffer(raw, dtype="<i2").astype(np.float32) / 32767.0
        return audio, SPEECH_PCM_RATE
