"""Turn-taking on real audio: half duplex, earcon and cue, VAD and push-to-talk ends, events."""

from __future__ import annotations

import io
import itertools
import threading

import numpy as np
import pytest

from colada.errors import ConfigError, SpeechError
from colada.speech import (
    LISTENING_CUE,
    FileSpeaker,
    Microphone,
    PushToTalk,
    SilenceEndpoint,
    StreamInput,
    TextChannel,
    VoiceChannel,
    WavInput,
    normalize_words,
    open_voice_channel,
    read_audio,
    resample,
    write_wav,
)

from .conftest import input_device_present


def channel(whisper, tts, source, silero, **kw):
    events, cues = [], []
    ch = VoiceChannel(whisper, tts, source, kw.pop("speaker", FileSpeaker()), silero,
                      on_event=events.append, cue=cues.append, **kw)  # fmt: skip
    return ch, events, cues


def test_a_turn_from_wav_files_with_earcon_cue_and_events(whisper, piper, silero, say, tmp_path):
    audio, rate = say("Add the tomato, then cut the sandwich.")
    wav = write_wav(tmp_path / "turn1.wav", audio, rate)
    speaker = FileSpeaker(tmp_path / "robot")
    ch, events, cues = channel(whisper, piper, WavInput([wav]), silero, speaker=speaker)
    ch.say("What should I make?")
    heard = ch.listen()
    assert normalize_words(heard) == normalize_words("add the tomato then cut the sandwich")
    assert [e.kind for e in events] == [
        "speak_start", "speak_end", "listen_start", "listen_end", "transcript",
    ]  # fmt: skip
    assert all(a.t <= b.t for a, b in itertools.pairwise(events))  # monotonic timestamps
    assert events[3].data["reason"] == "silence" and events[3].data["speech"] is True
    assert events[4].data["accepted"] is True and events[4].data["backend"] == "whisper"
    assert events[0].to_dict() == {
        "type": "speak_start", "t": events[0].t, "text": "What should I make?",
        "duration_s": events[0].data["duration_s"],
    }  # fmt: skip
    assert cues == ["robot: What should I make?", LISTENING_CUE]
    # the speaker got the robot's sentence, then the earcon (two notes, ~0.2 s)
    assert len(speaker.files) == 2 and 0.1 < speaker.durations[1] < 0.4
    robot, robot_rate = read_audio(speaker.files[0])
    assert normalize_words(whisper.transcribe(robot, robot_rate).text) == [
        "what", "should", "i", "make",
    ]  # fmt: skip
    with pytest.raises(EOFError):  # no more recorded turns: like input() at end of file
        ch.listen()


def test_half_duplex_drops_what_the_robot_hears_while_it_speaks(whisper, piper, silero, say):
    source = StreamInput(16_000)
    echo, _ = say("Add the ham.")
    user, rate = say("Spread the butter.")

    def push(audio: np.ndarray) -> None:  # the way a sound card callback delivers blocks
        audio = resample(audio, rate, 16_000)
        for i in range(0, len(audio), 512):
            source.push(audio[i : i + 512])

    def on_event(event) -> None:
        if event.kind == "speak_start":
            push(echo)  # the robot's own voice (or a user barging in) during its turn
        elif event.kind == "listen_start":
            push(user)
            push(np.zeros(rate * 2, np.float32))

    ch, _, _ = channel(whisper, piper, source, silero)
    ch.subscribe(on_event)
    ch.say("Anything else?")
    assert normalize_words(ch.listen()) == ["spread", "the", "butter"]  # no "ham"


def test_push_to_talk_ends_when_the_key_is_released(whisper, piper, silero, say):
    source = StreamInput(16_000)
    pressed, released = threading.Event(), threading.Event()
    audio, rate = say("Place the top bread.")

    def press() -> None:
        pressed.set()

    def on_event(event) -> None:
        if event.kind == "listen_start":
            assert pressed.is_set()  # recording starts only after the key goes down
            for block in np.array_split(resample(audio, rate, 16_000), 40):
                source.push(block)
            released.set()  # key up: no trailing silence needed

    ch, events, _ = channel(whisper, piper, source, silero,
                            turn_end=PushToTalk(press=press, release=released.wait))  # fmt: skip
    ch.subscribe(on_event)
    assert normalize_words(ch.listen()) == ["place", "the", "top", "bread"]
    ends = [e for e in events if e.kind == "listen_end"]
    assert ends[0].data["reason"] == "push_to_talk"


def test_unintelligible_or_silent_turns_return_none_so_the_robot_asks_again(
    whisper, piper, silero, say
):
    speech, rate = say("Spread the butter on the bread, please.")
    backwards = resample(speech, rate, 16_000)[::-1].copy()  # sounds like speech, says nothing
    turns = [(backwards, 16_000), (np.zeros(16_000, np.float32), 16_000), (speech, rate)]
    ch, events, _ = channel(whisper, piper, WavInput(turns), silero)
    assert ch.listen() is None
    assert ch.last_transcript is not None and ch.last_transcript.confidence < 0.5
    assert ch.listen() is None  # silence: the VAD never heard speech
    assert normalize_words(ch.listen()) == normalize_words("spread the butter on the bread please")
    why = [e.data.get("why") for e in events if e.kind == "transcript"]
    assert why == ["low confidence", "no speech", None]


def test_no_speech_timeout_ends_a_silent_live_turn(whisper, piper, silero):
    source = StreamInput(16_000)

    def on_event(event) -> None:
        if event.kind == "listen_start":
            for _ in range(40):  # 1.3 s of room noise, longer than the no-speech limit
                source.push(np.full(512, 1e-4, np.float32))

    ch, events, _ = channel(whisper, piper, source, silero,
                            turn_end=SilenceEndpoint(no_speech_s=1.0))  # fmt: skip
    ch.subscribe(on_event)
    assert ch.listen() is None
    assert [e.data["reason"] for e in events if e.kind == "listen_end"] == ["no_speech"]


def test_a_live_input_that_goes_quiet_is_an_error(whisper, piper, silero):
    ch, _, _ = channel(whisper, piper, StreamInput(16_000), silero, input_timeout_s=0.3)
    with pytest.raises(SpeechError, match=r"sent nothing for 0\.3 s"):
        ch.listen()


def test_channel_settings_are_checked(whisper, piper, silero):
    with pytest.raises(ConfigError, match="44100 Hz but the VAD needs 16000 Hz"):
        VoiceChannel(whisper, piper, StreamInput(44_100), FileSpeaker(), silero)
    with pytest.raises(ConfigError, match="silence_s must be > 0"):
        SilenceEndpoint(silence_s=0)
    with pytest.raises(SpeechError, match="no such audio file"):
        WavInput(["/nonexistent/turn.wav"])


def test_an_unreadable_recording_fails_when_its_turn_comes(whisper, piper, silero, tmp_path):
    bad = tmp_path / "turn.wav"
    bad.write_bytes(b"not audio at all")
    ch, _, _ = channel(whisper, piper, WavInput([bad]), silero)
    with pytest.raises(SpeechError, match=r"turn\.wav: cannot read audio"):
        ch.listen()


def test_microphone_without_a_device_is_a_clear_error():
    if input_device_present():
        pytest.skip("this machine has an audio input device")
    with pytest.raises(SpeechError, match="no audio input device"):
        Microphone()


def test_text_channel_has_the_same_interface():
    out = io.StringIO()
    ch = TextChannel(out=out, inp=io.StringIO("make a sandwich\n\n"))
    ch.say("What would you like?")
    assert ch.listen() == "make a sandwich"
    assert ch.listen() is None  # an empty line: ask again
    with pytest.raises(EOFError):
        ch.listen()
    assert out.getvalue().startswith("robot: What would you like?\n")


def test_open_voice_channel_from_wav_files(kitchen_phrases, say, espeak, tmp_path):
    audio, rate = say("Yes, that is right.")
    wav = write_wav(tmp_path / "answer.wav", audio, rate)
    events = []
    ch = open_voice_channel(
        kitchen_phrases, tts="espeak", inputs=[wav], output_dir=tmp_path / "robot",
        on_event=events.append, cue=lambda s: None,
    )  # fmt: skip
    ch.say("Is that everything?")
    assert normalize_words(ch.listen()) == normalize_words("yes that is right")
    assert sorted(p.name for p in (tmp_path / "robot").iterdir()) == ["000.wav", "001.wav"]
    assert [e.kind for e in events][:2] == ["speak_start", "speak_end"]


def test_open_voice_channel_without_a_microphone_is_a_clear_error(kitchen_phrases):
    if input_device_present():
        pytest.skip("this machine has an audio input device")
    with pytest.raises(SpeechError, match=r"no audio input device.*WAV files"):
        open_voice_channel(kitchen_phrases)
