"""Where audio comes from and goes to: a microphone or WAV files in, a sound card or files out.

An `AudioSource` delivers blocks of float32 mono samples. It can be muted: while muted it
drops what it captures, which is how the channel keeps the robot half duplex (it never hears
itself). `WavInput` plays the microphone's part from files, one file per user turn, for tests
and for people without a microphone.
"""

from __future__ import annotations

import collections
import os
import queue
import threading
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from colada.errors import MissingAudioPackage, SpeechError
from colada.speech.audio import STT_RATE, as_mono_float32, read_audio, resample, silence, write_wav


class AudioSource(Protocol):
    """Blocks of float32 mono audio at `sample_rate`."""

    sample_rate: int

    @property
    def exhausted(self) -> bool:
        """True when no further user turn can come (a file queue ran out)."""
        ...

    def mute(self) -> None:
        """Stop hearing: audio captured from now on is dropped."""
        ...

    def unmute(self) -> None:
        """Start hearing again; anything captured before this call is dropped."""
        ...

    def read(self, timeout_s: float) -> np.ndarray | None:
        """The next block; empty when none arrived within `timeout_s`; None when the input ended."""
        ...

    def close(self) -> None: ...


class StreamInput:
    """Audio pushed in by a producer (a sound card callback, a network stream), muted or not."""

    def __init__(self, sample_rate: int = STT_RATE, max_seconds: float = 120.0):
        self.sample_rate = sample_rate
        self._queue: queue.Queue[np.ndarray | None] = queue.Queue()
        self._muted = threading.Event()
        self._muted.set()  # deaf until the first listen: nothing is captured before it is asked for
        self._ended = False
        self._budget = int(max_seconds * sample_rate)  # bound memory if nobody reads
        self._held = 0
        self._lock = threading.Lock()

    @property
    def exhausted(self) -> bool:
        return self._ended and self._queue.empty()

    def push(self, block: np.ndarray) -> None:
        """Hand over captured samples; dropped while muted. Safe to call from any thread."""
        if self._muted.is_set():
            return
        block = np.asarray(block, dtype=np.float32).reshape(-1)
        with self._lock:
            if self._held + len(block) > self._budget:
                return
            self._held += len(block)
        self._queue.put(block.copy())

    def end(self) -> None:
        """Mark the end of the stream: `read` returns None once the queue drains."""
        self._ended = True
        self._queue.put(None)

    def mute(self) -> None:
        self._muted.set()

    def unmute(self) -> None:
        self._drain()
        self._muted.clear()

    def _drain(self) -> None:
        while True:
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                break
            if item is None:  # keep the end marker
                self._queue.put(None)
                break
        with self._lock:
            self._held = 0

    def read(self, timeout_s: float) -> np.ndarray | None:
        try:
            item = self._queue.get(timeout=timeout_s) if timeout_s > 0 else self._queue.get_nowait()
        except queue.Empty:
            return np.zeros(0, np.float32)
        if item is None:
            self._queue.put(None)  # stay ended for later reads
            return None
        with self._lock:
            self._held -= len(item)
        return item

    def close(self) -> None:
        self.mute()
        self._drain()


def _sounddevice() -> Any:
    try:
        import sounddevice as sd
    except ImportError as e:
        raise SpeechError("sounddevice is not installed: pip install 'colada[speech]'") from e
    except OSError as e:  # sounddevice raises it at import when libportaudio is not installed
        raise MissingAudioPackage(
            "PortAudio library", "libportaudio2", "the microphone and speaker", "or use WAV files"
        ) from e
    return sd


class Microphone(StreamInput):
    """The default (or a named) input device through sounddevice / PortAudio."""

    def __init__(
        self, sample_rate: int = STT_RATE, device: int | str | None = None, block_s: float = 0.032
    ):
        super().__init__(sample_rate)
        sd = _sounddevice()
        try:
            info = sd.query_devices(device, kind="input")
        except (sd.PortAudioError, ValueError) as e:
            raise SpeechError(
                f"no audio input device{f' {device!r}' if device is not None else ''} ({e}); "
                "pass WAV files instead of a microphone"
            ) from e
        self.device_name = str(info["name"])

        def callback(indata: np.ndarray, frames: int, t: Any, status: Any) -> None:
            self.push(indata[:, 0])

        try:
            self._stream = sd.InputStream(
                samplerate=sample_rate,
                channels=1,
                dtype="float32",
                device=device,
                blocksize=int(block_s * sample_rate),
                callback=callback,
            )
            self._stream.start()
        except (sd.PortAudioError, ValueError) as e:
            raise SpeechError(
                f"cannot open {self.device_name!r} at {sample_rate} Hz mono ({e})"
            ) from e

    def read(self, timeout_s: float) -> np.ndarray | None:
        block = super().read(timeout_s)
        if block is not None and block.size == 0 and not self._stream.active:
            raise SpeechError(f"microphone {self.device_name!r} stopped delivering audio")
        return block

    def close(self) -> None:
        super().close()
        self._stream.stop()
        self._stream.close()


AudioItem = str | os.PathLike[str] | tuple[np.ndarray, int]


class WavInput:
    """A queue of recordings, one per user turn, standing in for a microphone.

    Each turn plays `lead_s` of silence, the recording, then `trail_s` of silence (so a VAD
    sees the turn end), then ends the turn (`read` returns None). Missing files fail at
    construction; unreadable ones fail when their turn comes, naming the file.
    """

    def __init__(
        self,
        items: Iterable[AudioItem] = (),
        sample_rate: int = STT_RATE,
        block_s: float = 0.032,
        lead_s: float = 0.3,
        trail_s: float = 1.5,
    ):
        self.sample_rate = sample_rate
        self._block = max(1, int(block_s * sample_rate))
        self._lead, self._trail = lead_s, trail_s
        self._pending: collections.deque[AudioItem] = collections.deque()
        self._turn: np.ndarray | None = None
        self._pos = 0
        for item in items:
            self.add(item)

    def add(self, item: AudioItem) -> None:
        """Queue one more user turn: a path to an audio file, or (samples, sample_rate)."""
        if not isinstance(item, tuple) and not Path(item).is_file():
            raise SpeechError(f"{item}: no such audio file")
        self._pending.append(item)

    @property
    def exhausted(self) -> bool:
        return not self._pending and self._turn is None

    @property
    def remaining(self) -> int:
        return len(self._pending)

    def mute(self) -> None:
        self._turn = None  # a turn cut short is not resumed

    def unmute(self) -> None:
        if not self._pending:
            raise EOFError("no more recorded user turns")
        item = self._pending.popleft()
        if isinstance(item, tuple):
            audio = as_mono_float32(item[0], where="recorded turn")
            if item[1] != self.sample_rate:
                audio = resample(audio, item[1], self.sample_rate)
        else:
            audio, _ = read_audio(item, self.sample_rate)
        sr = self.sample_rate
        self._turn = np.concatenate([silence(self._lead, sr), audio, silence(self._trail, sr)])
        self._pos = 0

    def read(self, timeout_s: float) -> np.ndarray | None:
        if self._turn is None or self._pos >= len(self._turn):
            self._turn = None
            return None
        block = self._turn[self._pos : self._pos + self._block]
        self._pos += len(block)
        return block

    def close(self) -> None:
        self._pending.clear()
        self._turn = None


class Speaker(Protocol):
    """Plays audio to the user; `play` returns when the sound has finished."""

    def play(self, audio: np.ndarray, sample_rate: int) -> None: ...


class DeviceSpeaker:
    """The default (or a named) output device through sounddevice / PortAudio."""

    def __init__(self, device: int | str | None = None):
        self._sd = _sounddevice()
        try:
            self._sd.query_devices(device, kind="output")
        except (self._sd.PortAudioError, ValueError) as e:
            raise SpeechError(
                f"no audio output device ({e}); write speech to WAV files instead"
            ) from e
        self.device = device

    def play(self, audio: np.ndarray, sample_rate: int) -> None:
        try:
            self._sd.play(as_mono_float32(audio), sample_rate, device=self.device, blocking=True)
        except self._sd.PortAudioError as e:
            raise SpeechError(f"cannot play audio ({e})") from e


class FileSpeaker:
    """Writes each utterance to `folder/NNN.wav` (or discards it when `folder` is None).

    `realtime=True` waits as long as the sound lasts, so turn timings match a live session.
    """

    def __init__(self, folder: str | os.PathLike[str] | None = None, realtime: bool = False):
        self.folder = Path(folder) if folder is not None else None
        self.realtime = realtime
        self.files: list[Path] = []
        self.durations: list[float] = []

    def play(self, audio: np.ndarray, sample_rate: int) -> None:
        audio = as_mono_float32(audio)
        seconds = len(audio) / sample_rate
        if self.folder is not None:
            self.files.append(
                write_wav(self.folder / f"{len(self.durations):03d}.wav", audio, sample_rate)
            )
        self.durations.append(seconds)
        if self.realtime:
            time.sleep(seconds)
