"""Speech for COLADA: speech to text, text to speech, and turn-taking, offline by default.

Speech to text: `make_stt("whisper" | "pocketsphinx" | "openai", vocabulary=[...])`.
Text to speech: `make_tts("piper" | "espeak" | "openai")`.
Turn-taking: `VoiceChannel(stt, tts, source, speaker, vad)` with `say(text)` and
`listen() -> str | None`; `TextChannel` has the same two methods for the terminal.

This part knows nothing of the rest of COLADA: domain words come in as a list of phrases.
"""

from colada.speech.audio import earcon, read_audio, resample, wav_bytes, write_wav
from colada.speech.base import (
    SpeechToText,
    TextToSpeech,
    Transcript,
    make_stt,
    make_tts,
    register_stt,
    register_tts,
    stt_backends,
    tts_backends,
)
from colada.speech.channel import (
    LISTENING_CUE,
    PushToTalk,
    SilenceEndpoint,
    SpeechEvent,
    TextChannel,
    VoiceChannel,
    open_voice_channel,
)
from colada.speech.devices import (
    AudioSource,
    DeviceSpeaker,
    FileSpeaker,
    Microphone,
    Speaker,
    StreamInput,
    WavInput,
)
from colada.speech.vad import SileroVad, VoiceActivityDetector, WebRtcVad, make_vad, speech_mask
from colada.speech.vocabulary import Vocabulary, normalize_words
from colada.speech.wer import word_error_rate, word_errors

__all__ = [
    "LISTENING_CUE",
    "AudioSource",
    "DeviceSpeaker",
    "FileSpeaker",
    "Microphone",
    "PushToTalk",
    "SilenceEndpoint",
    "SileroVad",
    "Speaker",
    "SpeechEvent",
    "SpeechToText",
    "StreamInput",
    "TextChannel",
    "TextToSpeech",
    "Transcript",
    "Vocabulary",
    "VoiceActivityDetector",
    "VoiceChannel",
    "WavInput",
    "WebRtcVad",
    "earcon",
    "make_stt",
    "make_tts",
    "make_vad",
    "normalize_words",
    "open_voice_channel",
    "read_audio",
    "register_stt",
    "register_tts",
    "resample",
    "speech_mask",
    "stt_backends",
    "tts_backends",
    "wav_bytes",
    "word_error_rate",
    "word_errors",
    "write_wav",
]
