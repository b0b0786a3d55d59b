"""Audio as numbers: checking, resampling, WAV files, and the earcon.

Everything in `colada.speech` passes audio as float32 mono numpy arrays in [-1, 1] with an
explicit sample rate; this module is where other shapes and files become that.
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path

import numpy as np

from colada.errors import SpeechError
from colada.io import atomic_path

STT_RATE = 16_000  # what Whisper, pocketsphinx and both VADs expect


def as_mono_float32(audio: np.ndarray, where: str = "audio") -> np.ndarray:
    """Check `audio` and return it as float32 mono: 1-D, or 2-D [frames, channels] averaged.

    Integer PCM is scaled to [-1, 1]. Raises SpeechError for empty, non-finite or >2-D input.
    """
    a = np.asarray(audio)
    if a.size == 0:
        raise SpeechError(f"{where}: contains no samples")
    if np.issubdtype(a.dtype, np.integer):
        a = a.astype(np.float32) / float(np.iinfo(a.dtype).max)
    if a.ndim == 2:
        a = a.mean(axis=1)  # [frames, channels], as soundfile and sounddevice deliver it
    if a.ndim != 1:
        raise SpeechError(
            f"{where}: expected mono [frames] or [frames, channels] audio, got shape {a.shape}"
        )
    a = a.astype(np.float32, copy=False)
    if not np.isfinite(a).all():
        raise SpeechError(f"{where}: contains NaN or infinite samples")
    return a


def resample(audio: np.ndarray, rate_in: int, rate_out: int) -> np.ndarray:
    """Band-limited resampling (Kaiser-windowed sinc, 16 zero crossings), float32 mono.

    Written here rather than pulled from scipy/soxr: it is twenty lines and keeps the speech
    extra free of another compiled dependency. Quality is ample for speech recognition.
    """
    if rate_in <= 0 or rate_out <= 0:
        raise SpeechError(f"sample rates must be positive, got {rate_in} -> {rate_out}")
    audio = np.asarray(audio, dtype=np.float32)
    if rate_in == rate_out:
        return audio.copy()
    ratio = rate_out / rate_in
    scale = min(1.0, ratio)  # lower the cutoff when downsampling, to avoid aliasing
    cutoff = 0.5 * scale * 0.94
    half = int(np.ceil(16 / scale))
    offsets = np.arange(-half, half + 1)
    g = math.gcd(rate_in, rate_out)
    up, down = rate_out // g, rate_in // g  # output n sits at input position n * down / up
    n_out = (len(audio) * up) // down
    padded = np.concatenate([np.zeros(half, np.float32), audio, np.zeros(half + 1, np.float32)])

    def kernel(frac: np.ndarray) -> np.ndarray:
        x = frac[:, None] - offsets[None, :]  # distance from each tap, in input samples
        r = np.clip(x / (half + 1), -1.0, 1.0)
        window = np.i0(8.6 * np.sqrt(1.0 - r * r)) / np.i0(8.6)  # Kaiser, evaluated at x
        return (2 * cutoff * np.sinc(2 * cutoff * x) * window).astype(np.float32)

    # Positions repeat every `up` outputs: one kernel row per phase (polyphase table).
    table = kernel(np.arange(up) / up) if up <= 4096 else None
    out = np.empty(n_out, dtype=np.float32)
    step = 32_768  # bounds memory: step x (2 * half + 1) floats at a time
    for start in range(0, n_out, step):
        n = np.arange(start, min(n_out, start + step), dtype=np.int64)
        base, phase = np.divmod(n * down, up)
        h = table[phase] if table is not None else kernel(phase / up)
        out[start : start + len(n)] = (padded[base[:, None] + offsets[None, :] + half] * h).sum(
            axis=1
        )
    return out


def read_audio(
    path: str | os.PathLike[str], sample_rate: int | None = None
) -> tuple[np.ndarray, int]:
    """Read an audio file (WAV, FLAC, OGG) as float32 mono; resample when `sample_rate` is given.

    Raises SpeechError naming the file when it is missing, unreadable or empty.
    """
    import soundfile as sf

    path = Path(path)
    if not path.is_file():
        raise SpeechError(f"{path}: no such audio file")
    try:
        data, rate = sf.read(str(path), dtype="float32", always_2d=True)
    except (RuntimeError, sf.LibsndfileError) as e:  # LibsndfileError is a RuntimeError
        raise SpeechError(f"{path}: cannot read audio ({str(e).splitlines()[0]})") from e
    audio = as_mono_float32(data, where=str(path))
    if sample_rate is not None and rate != sample_rate:
        audio, rate = resample(audio, rate, sample_rate), sample_rate
    return audio, int(rate)


def wav_bytes(audio: np.ndarray, sample_rate: int) -> bytes:
    """`audio` as a 16-bit PCM WAV file in memory."""
    import soundfile as sf

    buf = io.BytesIO()
    sf.write(buf, as_mono_float32(audio), sample_rate, format="WAV", subtype="PCM_16")
    return buf.getvalue()


def write_wav(path: str | os.PathLike[str], audio: np.ndarray, sample_rate: int) -> Path:
    """Write `audio` as a 16-bit PCM WAV file, atomically."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_bytes(wav_bytes(audio, sample_rate))
    return path


def silence(seconds: float, sample_rate: int) -> np.ndarray:
    return np.zeros(int(round(seconds * sample_rate)), dtype=np.float32)


def earcon(kind: str = "listen", sample_rate: int = 22_050) -> np.ndarray:
    """A short two-note chime, synthesized: rising for "listen" (your turn), falling for "done".

    Two notes rather than one beep so it is told apart from other device sounds.
    """
    notes = {"listen": (660.0, 880.0), "done": (880.0, 660.0)}
    if kind not in notes:
        raise SpeechError(f"unknown earcon {kind!r}; expected one of {sorted(notes)}")
    parts = []
    n = int(0.09 * sample_rate)
    t = np.arange(n) / sample_rate
    fade = np.minimum(1.0, np.minimum(t, t[::-1]) / 0.01)  # 10 ms ramps: no clicks
    for freq in notes[kind]:
        parts.append(0.3 * np.sin(2 * np.pi * freq * t) * fade)
        parts.append(np.zeros(int(0.02 * sample_rate)))
    return np.concatenate(parts).astype(np.float32)
