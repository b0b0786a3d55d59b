"""Turn-taking: how the robot says things and takes the user's turn, by voice or by text.

A dialog loop is written once against `say(text)` and `listen() -> str | None`:
`TextChannel` prints and reads the terminal; `VoiceChannel` speaks and listens. `listen`
returns None when nothing usable was heard (the caller asks again) and raises EOFError when
no more input can come, just as `input()` does.

The voice protocol, after the seed's "tightly controlled" turn-taking:
- half duplex: the input is muted while the robot speaks and whatever it captured meanwhile is
  dropped, so the robot never hears itself;
- the robot signals its turn is over: a rising earcon and the cue "🎤 listening…";
- the user's turn ends after `silence_s` of silence (VAD) or when they release push-to-talk;
- every step is an event with a monotonic timestamp, for the study toolkit.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np

from colada.errors import ConfigError, SpeechError
from colada.speech.audio import earcon
from colada.speech.base import SpeechToText, TextToSpeech, Transcript
from colada.speech.devices import AudioSource, Speaker
from colada.speech.vad import VoiceActivityDetector
from colada.speech.vocabulary import normalize_words

LISTENING_CUE = "🎤 listening…"


@dataclass(frozen=True)
class SpeechEvent:
    """One turn-taking event: speak_start, speak_end, listen_start, listen_end or transcript."""

    kind: str
    t: float  # time.monotonic() seconds
    text: str | None = None
    data: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.kind, "t": self.t, "text": self.text, **self.data}


EventSink = Callable[[SpeechEvent], None]


@dataclass(frozen=True)
class SilenceEndpoint:
    """End the user's turn by voice activity: `silence_s` of quiet after speech.

    `no_speech_s`: give up (listen returns None) when no speech starts this long.
    `max_turn_s`: a turn is cut here whatever happens. `min_speech_s`: shorter bursts
    (a cough, a click) do not count as the start of speech.
    """

    silence_s: float = 0.8
    no_speech_s: float = 8.0
    max_turn_s: float = 20.0
    min_speech_s: float = 0.1

    def __post_init__(self) -> None:
        for name in ("silence_s", "no_speech_s", "max_turn_s", "min_speech_s"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"SilenceEndpoint.{name} must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True)
class PushToTalk:
    """End the user's turn by a key: `press()` blocks until they start, `release()` until they stop.

    The defaults read Enter from the terminal. `max_turn_s` still bounds the turn; `release`
    runs in a thread, so a turn cut at `max_turn_s` leaves it waiting for that key press.
    """

    press: Callable[[], object] = field(default=lambda: input("(press Enter to talk) "))
    release: Callable[[], object] = field(default=lambda: input("(press Enter when done) "))
    max_turn_s: float = 30.0


class TextChannel:
    """The terminal: the robot's lines are printed, the user's are read."""

    def __init__(self, out: TextIO | None = None, inp: TextIO | None = None, prompt: str = "you: "):
        self._out, self._inp, self.prompt = out, inp, prompt

    def say(self, text: str) -> None:
        print(f"robot: {text}", file=self._out or sys.stdout, flush=True)

    def listen(self) -> str | None:
        if self._inp is None:
            line = input(self.prompt)  # raises EOFError at the end of input, as wanted
        else:
            print(self.prompt, end="", file=self._out or sys.stdout, flush=True)
            line = self._inp.readline()
            if not line:
                raise EOFError("end of input")
        line = line.strip()
        return line or None

    def close(self) -> None:
        """Nothing to release."""


class VoiceChannel:
    """Speech out through `tts` and `speaker`, speech in through `source`, `vad` and `stt`.

    `min_confidence` defaults to the backend's own `min_confidence` attribute, else 0.
    Whisper's is 0.5: on 60 synthetic kitchen requests (3 voices) real speech scored
    0.51-0.99 (median 0.87-0.97), the same clips time-reversed (speech-like, meaningless)
    at most 0.56 (median 0.33-0.41); 55 of the 60 reversed clips are refused, no real one.
    """

    def __init__(
        self,
        stt: SpeechToText,
        tts: TextToSpeech,
        source: AudioSource,
        speaker: Speaker,
        vad: VoiceActivityDetector,
        turn_end: SilenceEndpoint | PushToTalk | None = None,
        on_event: EventSink | None = None,
        cue: Callable[[str], None] | None = None,
        min_confidence: float | None = None,
        clock: Callable[[], float] = time.monotonic,
        input_timeout_s: float = 5.0,
    ):
        if source.sample_rate != vad.sample_rate:
            raise ConfigError(
                f"audio source runs at {source.sample_rate} Hz but the VAD needs {vad.sample_rate} Hz"
            )
        self.stt, self.tts, self.source, self.speaker, self.vad = stt, tts, source, speaker, vad
        self.turn_end = turn_end or SilenceEndpoint()
        # Below this a transcript counts as unintelligible; each backend knows its own scale.
        self.min_confidence = (
            min_confidence
            if min_confidence is not None
            else float(getattr(stt, "min_confidence", 0.0))
        )
        self._sinks: list[EventSink] = [on_event] if on_event else []
        self._cue = cue or (lambda s: print(s, file=sys.stderr, flush=True))
        self._clock = clock
        self.input_timeout_s = input_timeout_s  # a live input that goes quiet this long is broken
        self.last_transcript: Transcript | None = None
        self.source.mute()

    def subscribe(self, sink: EventSink) -> None:
        """Add a receiver of turn-taking events (the study toolkit's event store, a log)."""
        self._sinks.append(sink)

    def _emit(self, kind: str, text: str | None = None, **data: Any) -> None:
        event = SpeechEvent(kind, self._clock(), text, data)
        for sink in self._sinks:
            sink(event)

    def _play(self, audio: np.ndarray, rate: int) -> None:
        self.source.mute()  # half duplex: deaf while sound comes out of the speaker
        self.speaker.play(audio, rate)

    def say(self, text: str) -> None:
        """Speak `text`; returns when it has been played. Input heard meanwhile is dropped."""
        self.source.mute()
        audio, rate = self.tts.synthesize(text)
        self._emit("speak_start", text, duration_s=len(audio) / rate)
        self._cue(f"robot: {text}")  # a caption while it speaks
        self._play(audio, rate)
        self._emit("speak_end", text)

    def listen(self) -> str | None:
        """Take the user's turn; the text heard, or None when nothing intelligible was said."""
        t = self.listen_transcript()
        return t.text if t is not None else None

    def listen_transcript(self) -> Transcript | None:
        """Like `listen`, with the backend's confidence and the audio's duration."""
        if self.source.exhausted:
            raise EOFError("no more audio input")
        if isinstance(self.turn_end, PushToTalk):
            self.turn_end.press()
        chime = earcon("listen", 22_050)
        self._play(chime, 22_050)
        self._cue(LISTENING_CUE)
        self.source.unmute()  # may raise EOFError (a file queue that ran out)
        self._emit(
            "listen_start", mode="push_to_talk" if isinstance(self.turn_end, PushToTalk) else "vad"
        )
        try:
            audio, span, reason = self._record()
        finally:
            self.source.mute()
        self._emit(
            "listen_end",
            reason=reason,
            audio_s=len(audio) / self.source.sample_rate,
            speech=span is not None,
        )
        if span is None:
            self.last_transcript = None
            self._emit("transcript", None, accepted=False, why="no speech")
            return None
        rate = self.source.sample_rate
        pad = int(0.3 * rate)  # keep the onset and the tail of the first/last words
        clip = audio[max(0, span[0] - pad) : min(len(audio), span[1] + pad)]
        started = self._clock()
        tr = self.stt.transcribe(clip, rate)
        self.last_transcript = tr
        accepted = bool(normalize_words(tr.text)) and tr.confidence >= self.min_confidence
        self._emit(
            "transcript",
            tr.text,
            accepted=accepted,
            confidence=tr.confidence,
            backend=tr.backend,
            latency_s=self._clock() - started,
            why=None
            if accepted
            else ("empty" if not normalize_words(tr.text) else "low confidence"),
        )
        return tr if accepted else None

    def _record(self) -> tuple[np.ndarray, tuple[int, int] | None, str]:
        """Read the turn; (audio, (first, last) speech sample or None, why the turn ended)."""
        rate = self.source.sample_rate
        n = self.vad.frame_samples
        ptt = self.turn_end if isinstance(self.turn_end, PushToTalk) else None
        released = threading.Event()
        if ptt is not None:
            threading.Thread(target=lambda: (ptt.release(), released.set()), daemon=True).start()
        endpoint = self.turn_end if isinstance(self.turn_end, SilenceEndpoint) else None
        max_samples = int(self.turn_end.max_turn_s * rate)
        self.vad.reset()
        blocks: list[np.ndarray] = []
        pending = np.zeros(0, np.float32)
        total = 0
        run = 0  # consecutive speech frames
        first = last = None
        reason = "max_turn"
        last_audio = time.monotonic()
        while total < max_samples:
            if released.is_set():
                block = self.source.read(0.0)  # take what is buffered, then stop
                if block is None or block.size == 0:
                    reason = "push_to_talk"
                    break
            else:
                block = self.source.read(min(1.0, self.input_timeout_s))
                if block is None:
                    reason = "end_of_input"
                    break
            if block.size == 0:
                if time.monotonic() - last_audio > self.input_timeout_s:
                    raise SpeechError(
                        f"the audio input sent nothing for {self.input_timeout_s:g} s"
                    )
                continue
            last_audio = time.monotonic()
            blocks.append(block)
            pending = np.concatenate([pending, block])
            while len(pending) >= n:
                frame, pending = pending[:n], pending[n:]
                start = total
                total += n
                if self.vad.is_speech(frame):
                    run += 1
                    if endpoint is None or run * n >= endpoint.min_speech_s * rate:
                        if first is None:
                            first = start - (run - 1) * n
                        last = total
                else:
                    run = 0
            if endpoint is not None:
                if first is None and total >= endpoint.no_speech_s * rate:
                    reason = "no_speech"
                    break
                if last is not None and total - last >= endpoint.silence_s * rate:
                    reason = "silence"
                    break
        audio = np.concatenate(blocks) if blocks else np.zeros(0, np.float32)
        span = (first, last) if first is not None and last is not None else None
        return audio, span, reason

    def close(self) -> None:
        self.source.close()


def open_voice_channel(
    vocabulary: Sequence[str] = (),
    stt: str = "whisper",
    tts: str = "piper",
    vad: str = "silero",
    inputs: Sequence[str | os.PathLike[str]] | None = None,
    output_dir: str | os.PathLike[str] | None = None,
    push_to_talk: bool = False,
    on_event: EventSink | None = None,
    cue: Callable[[str], None] | None = None,
) -> VoiceChannel:
    """A ready `VoiceChannel` from names, as `colada chat --speech` needs it.

    `inputs`: WAV files, one per user turn, instead of the microphone. `output_dir`: write the
    robot's speech there as WAV files instead of playing it (None with `inputs` given: discard
    it). Otherwise the default sound devices are used, with a SpeechError if there are none.
    """
    from colada.speech.base import make_stt, make_tts
    from colada.speech.devices import DeviceSpeaker, FileSpeaker, Microphone, WavInput
    from colada.speech.vad import make_vad

    detector = make_vad(vad)
    source: AudioSource = (
        WavInput(inputs, detector.sample_rate)
        if inputs is not None
        else Microphone(detector.sample_rate)
    )
    speaker: Speaker
    if output_dir is not None or inputs is not None:
        speaker = FileSpeaker(output_dir)
    else:
        speaker = DeviceSpeaker()
    return VoiceChannel(
        make_stt(stt, vocabulary=list(vocabulary)),
        make_tts(tts),
        source,
        speaker,
        detector,
        turn_end=PushToTalk() if push_to_talk else SilenceEndpoint(),
        on_event=on_event,
        cue=cue,
    )
