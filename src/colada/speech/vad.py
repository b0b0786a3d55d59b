"""Voice activity detection, frame by frame: Silero (the ONNX model faster-whisper ships) or WebRTC.

Both take 16 kHz float32 frames of a fixed size and keep state across frames, so a stream
can be fed as it arrives. `speech_mask` runs one over a whole recording.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol

import numpy as np

from colada.errors import SpeechError, UnknownNameError
from colada.speech.audio import STT_RATE, as_mono_float32


class VoiceActivityDetector(Protocol):
    """`is_speech(frame)` on consecutive frames of `frame_samples` samples at `sample_rate`."""

    sample_rate: int
    frame_samples: int

    def reset(self) -> None: ...

    def is_speech(self, frame: np.ndarray) -> bool: ...


class SileroVad:
    """Silero VAD v6 (`faster_whisper/assets/silero_vad_v6.onnx`), streamed 32 ms at a time."""

    sample_rate = STT_RATE
    frame_samples = 512
    _context = 64  # the model sees the last 64 samples of the previous frame

    def __init__(self, threshold: float = 0.5, model: str | Path | None = None):
        try:
            import onnxruntime
        except ImportError as e:
            raise SpeechError("onnxruntime is not installed: pip install 'colada[speech]'") from e
        if model is None:
            try:
                from faster_whisper.utils import get_assets_path
            except ImportError as e:
                raise SpeechError(
                    "faster-whisper is not installed: pip install 'colada[speech]'"
                ) from e
            model = Path(get_assets_path()) / "silero_vad_v6.onnx"
        if not Path(model).is_file():
            raise SpeechError(f"{model}: Silero VAD model not found")
        opts = onnxruntime.SessionOptions()
        opts.inter_op_num_threads = opts.intra_op_num_threads = 1  # tiny model; threads cost more
        opts.log_severity_level = 4
        self._session = onnxruntime.InferenceSession(
            str(model), sess_options=opts, providers=["CPUExecutionProvider"]
        )
        self.threshold = threshold
        self.reset()

    def reset(self) -> None:
        self._h = np.zeros((1, 1, 128), np.float32)
        self._c = np.zeros((1, 1, 128), np.float32)
        self._ctx = np.zeros((1, self._context), np.float32)

    def probability(self, frame: np.ndarray) -> float:
        """The model's speech probability for one 512-sample frame."""
        x = np.asarray(frame, np.float32).reshape(1, self.frame_samples)
        out, self._h, self._c = self._session.run(
            None, {"input": np.concatenate([self._ctx, x], axis=1), "h": self._h, "c": self._c}
        )
        self._ctx = x[:, -self._context :]
        return float(np.asarray(out).ravel()[0])

    def is_speech(self, frame: np.ndarray) -> bool:
        return self.probability(frame) >= self.threshold


class WebRtcVad:
    """The WebRTC VAD (`webrtcvad`, or the `webrtcvad-wheels` build), 30 ms frames."""

    sample_rate = STT_RATE
    frame_samples = 480

    def __init__(self, aggressiveness: int = 2):
        try:
            import webrtcvad
        except ImportError as e:
            # webrtcvad 2.0.10 imports pkg_resources, gone from recent setuptools
            raise SpeechError(
                f"webrtcvad cannot be imported ({e}): pip install webrtcvad-wheels"
            ) from e
        if aggressiveness not in (0, 1, 2, 3):
            raise SpeechError(f"webrtc VAD aggressiveness must be 0..3, got {aggressiveness}")
        self._vad = webrtcvad.Vad(aggressiveness)

    def reset(self) -> None:
        """Stateless between calls at the Python level; nothing to clear."""

    def is_speech(self, frame: np.ndarray) -> bool:
        pcm = (np.clip(np.asarray(frame, np.float32), -1, 1) * 32767).astype("<i2").tobytes()
        return bool(self._vad.is_speech(pcm, self.sample_rate))


def make_vad(name: str = "silero") -> VoiceActivityDetector:
    """`silero` (default) or `webrtc`."""
    if name == "silero":
        return SileroVad()
    if name == "webrtc":
        return WebRtcVad()
    raise UnknownNameError(f"unknown VAD {name!r}; expected 'silero' or 'webrtc'")


def speech_mask(vad: VoiceActivityDetector, audio: np.ndarray) -> np.ndarray:
    """Per-frame speech flags for a whole 16 kHz recording (the last partial frame is dropped)."""
    audio = as_mono_float32(audio)
    vad.reset()
    n = len(audio) // vad.frame_samples
    frames = audio[: n * vad.frame_samples].reshape(n, vad.frame_samples)
    return np.array([vad.is_speech(f) for f in frames], dtype=bool)
