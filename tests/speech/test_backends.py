"""Each offline backend on real synthesized speech: piper and espeak-ng out, Whisper and pocketsphinx in."""

from __future__ import annotations

import numpy as np
import pytest

from colada.errors import ConfigError, SpeechError, UnknownNameError
from colada.speech import (
    SpeechToText,
    TextToSpeech,
    WebRtcVad,
    make_stt,
    make_tts,
    normalize_words,
    resample,
    speech_mask,
    stt_backends,
    tts_backends,
)


def test_registries_list_the_defaults_first():
    assert stt_backends()[0] == "whisper" and {"pocketsphinx", "openai"} <= set(stt_backends())
    assert tts_backends()[0] == "piper" and {"espeak", "openai"} <= set(tts_backends())
    with pytest.raises(UnknownNameError, match="unknown speech-to-text backend 'vosk'"):
        make_stt("vosk")
    with pytest.raises(UnknownNameError, match="unknown text-to-speech backend"):
        make_tts("festival")


def test_tts_backends_give_float_mono_speech(piper, espeak):
    for tts in (piper, espeak):
        assert isinstance(tts, TextToSpeech)
        audio, rate = tts.synthesize("Spread the butter.")
        assert audio.dtype == np.float32 and audio.ndim == 1 and rate == 22_050
        assert 0.4 < len(audio) / rate < 4.0  # a short phrase, not silence and not a minute
        assert 0.05 < np.abs(audio).max() <= 1.0
        with pytest.raises(SpeechError, match="nothing to say"):
            tts.synthesize("   ")


def test_whisper_hears_piper_and_espeak(whisper, say, espeak):
    assert isinstance(whisper, SpeechToText)
    audio, rate = say("Add the lettuce and then cut the sandwich.")
    t = whisper.transcribe(audio, rate)
    assert normalize_words(t.text) == normalize_words("add the lettuce and then cut the sandwich")
    assert (
        t.backend == "whisper"
        and t.confidence > 0.5
        and t.duration == pytest.approx(len(audio) / rate)
    )
    audio, rate = espeak.synthesize("Add tomato and lettuce.")
    assert normalize_words(whisper.transcribe(audio, rate).text) == normalize_words(
        "add tomato and lettuce"
    )


def test_whisper_hears_nothing_in_silence_and_noise(whisper):
    rng = np.random.default_rng(0)
    noise = (0.2 * rng.standard_normal(32_000)).astype(np.float32)
    for audio in (np.zeros(32_000, np.float32), noise):
        t = whisper.transcribe(audio, 16_000)
        assert normalize_words(t.text) == [] or t.confidence < 0.5


def test_whisper_refuses_a_folder_that_is_not_a_model(tmp_path):
    with pytest.raises(SpeechError, match="not a CTranslate2 Whisper model folder"):
        make_stt("whisper", model=tmp_path)


def test_pocketsphinx_with_the_domain_language_model(sphinx, say):
    assert sphinx.mode == "ngram"
    audio, rate = say("Add the cheese, then spread the butter.")
    t = sphinx.transcribe(audio, rate)
    assert normalize_words(t.text) == normalize_words("add the cheese then spread the butter")
    assert t.backend == "pocketsphinx" and 0.0 < t.confidence <= 1.0


def test_pocketsphinx_command_grammar_and_its_limits(kitchen_phrases, say):
    stt = make_stt("pocketsphinx", vocabulary=kitchen_phrases, mode="grammar")
    audio, rate = say("Please add the ham and then cut the sandwich.")
    assert stt.transcribe(audio, rate).text == "please add the ham and then cut the sandwich"
    with pytest.raises(ConfigError, match="needs the domain's phrases"):
        make_stt("pocketsphinx", mode="grammar")
    with pytest.raises(ConfigError, match="mode must be one of"):
        make_stt("pocketsphinx", vocabulary=kitchen_phrases, mode="fsg")


def test_pocketsphinx_drops_phrases_outside_its_dictionary():
    stt = make_stt("pocketsphinx", vocabulary=["add ham", "add qwzxv"])
    assert stt.dropped_phrases == ["add qwzxv"]
    with pytest.raises(ConfigError, match="dictionary"):
        make_stt("pocketsphinx", vocabulary=["qwzxv"])


def test_piper_refuses_a_missing_voice(tmp_path):
    with pytest.raises(SpeechError, match=r"\.onnx file"):
        make_tts("piper", model=tmp_path / "voice.onnx")


def _assert_finds_speech(vad, say) -> None:
    audio, rate = say("Place the top bread.")
    clip = np.concatenate([np.zeros(16_000, np.float32), resample(audio, rate, 16_000)])
    mask = speech_mask(vad, clip)
    first_second = 16_000 // vad.frame_samples
    assert not mask[: first_second - 2].any()  # the leading second of silence
    assert mask[first_second:].mean() > 0.4


def test_silero_vad_finds_speech_and_not_silence(silero, say):
    _assert_finds_speech(silero, say)


def test_webrtc_vad_finds_speech_and_not_silence(say):
    pytest.importorskip("webrtcvad", reason="webrtcvad-wheels is not installed (optional VAD)")
    _assert_finds_speech(WebRtcVad(3), say)


def test_piper_without_noise_repeats_itself_exactly(piper):
    a, _ = piper.synthesize("Add the ham.")
    b, _ = piper.synthesize("Add the ham.")
    assert np.array_equal(a, b)
