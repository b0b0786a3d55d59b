"""Audio checks, resampling, WAV files, earcons, word error rate, vocabulary."""

from __future__ import annotations

import numpy as np
import pytest

from colada.errors import ConfigError, SpeechError
from colada.speech import Vocabulary, earcon, normalize_words, read_audio, resample, write_wav
from colada.speech.audio import as_mono_float32, wav_bytes
from colada.speech.wer import word_error_rate, word_errors


def test_resample_keeps_a_tone_and_removes_what_cannot_be_represented():
    rate = 22_050
    t = np.arange(rate) / rate
    tone = np.sin(2 * np.pi * 440 * t).astype(np.float32)
    out = resample(tone, rate, 16_000)
    assert out.dtype == np.float32 and len(out) == 16_000 * len(tone) // rate
    ref = np.sin(2 * np.pi * 440 * np.arange(len(out)) / 16_000)
    assert np.abs(out[200:-200] - ref[200:-200]).max() < 1e-3
    # 9 kHz is above the 8 kHz Nyquist limit of 16 kHz audio: it must be filtered, not aliased
    high = np.sin(2 * np.pi * 9000 * t).astype(np.float32)
    assert np.sqrt(np.mean(resample(high, rate, 16_000)[200:-200] ** 2)) < 1e-2
    up = resample(ref.astype(np.float32), 16_000, 48_000)
    assert len(up) == 3 * len(ref)


def test_as_mono_rejects_bad_audio_and_mixes_channels():
    with pytest.raises(SpeechError, match="no samples"):
        as_mono_float32(np.zeros(0))
    with pytest.raises(SpeechError, match="NaN"):
        as_mono_float32(np.array([0.0, np.nan]))
    with pytest.raises(SpeechError, match="shape"):
        as_mono_float32(np.zeros((2, 2, 2)))
    stereo = np.stack([np.ones(100), -np.ones(100) * 0.5], axis=1)
    assert np.allclose(as_mono_float32(stereo), 0.25)
    assert as_mono_float32(np.array([32767], np.int16))[0] == pytest.approx(1.0)


def test_wav_round_trip_and_clear_errors(tmp_path):
    audio = earcon("listen", 16_000)
    path = write_wav(tmp_path / "chime.wav", audio, 16_000)
    back, rate = read_audio(path)
    assert rate == 16_000 and np.abs(back - audio).max() < 1e-3
    back16, rate = read_audio(path, 8_000)
    assert rate == 8_000 and len(back16) == len(audio) // 2
    with pytest.raises(SpeechError, match="no such audio file"):
        read_audio(tmp_path / "missing.wav")
    (tmp_path / "junk.wav").write_bytes(b"RIFF not really a wave file")
    with pytest.raises(SpeechError, match=r"junk\.wav: cannot read audio"):
        read_audio(tmp_path / "junk.wav")
    empty = wav_bytes(np.zeros(1, np.float32), 16_000)[:44]  # a header and no samples
    (tmp_path / "empty.wav").write_bytes(empty)
    with pytest.raises(SpeechError, match=r"empty\.wav"):
        read_audio(tmp_path / "empty.wav")


def test_earcons_rise_and_fall():
    def pitch(x: np.ndarray, rate: int) -> float:
        spectrum = np.abs(np.fft.rfft(x))
        return float(np.argmax(spectrum) * rate / len(x))

    rate = 22_050
    up, down = earcon("listen", rate), earcon("done", rate)
    half = len(up) // 2
    assert pitch(up[:half], rate) < pitch(up[half:], rate)
    assert pitch(down[:half], rate) > pitch(down[half:], rate)
    assert np.abs(up).max() <= 0.31
    with pytest.raises(SpeechError, match="unknown earcon"):
        earcon("beep")


def test_word_error_rate():
    assert word_errors("Add the ham, please.", "add the ham please") == (0, 4)
    assert word_errors("add the ham", "add ham") == (1, 3)  # a deletion
    assert word_errors("add ham", "add the jam") == (2, 2)  # an insertion and a substitution
    assert word_error_rate([("a b c d", "a b c d"), ("a b", "a x")]) == pytest.approx(1 / 6)
    assert normalize_words("Top-bread’s ON!") == ["top", "bread's", "on"]


def test_vocabulary_prompt_and_grammar():
    vocab = Vocabulary.of(["Add ham", "cut the sandwich", "add ham", "  ", "spread the zorblax"])
    assert vocab.whisper_prompt() == "Add ham. Cut the sandwich. Spread the zorblax."
    grammar, dropped = vocab.jsgf(known=lambda w: w != "zorblax")
    assert dropped == ["spread the zorblax"]
    assert "<phrase> = add ham | cut the sandwich;" in grammar
    assert grammar.startswith("#JSGF V1.0;")
    with pytest.raises(ConfigError, match="no phrases"):
        Vocabulary().jsgf()
    with pytest.raises(ConfigError, match="dictionary"):
        Vocabulary.of(["zorblax"]).jsgf(known=lambda w: w != "zorblax")
