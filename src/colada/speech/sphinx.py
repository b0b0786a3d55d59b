"""pocketsphinx 5 speech to text, limited to the domain's language.

Three ways to say what may be heard, from the domain's phrases:
- "ngram" (default): a trigram language model trained on the phrases and phrase pairs, built
  at start-up with pocketsphinx's own ARPA builder. Word order is learned, yet any sequence of
  domain words stays possible.
- "grammar": a JSGF grammar of commands ([lead] phrase ([connector] phrase)* [tail] | answer).
  Exact commands are recognized well, but anything outside the grammar is forced into it.
- "general": the bundled general US-English model (no phrases needed; far less accurate).
Measured by benchmarks/bench_speech.py (20 kitchen requests, 4 synthetic voices): word error
ngram 17% overall (3% on piper's voice, 12-50% on espeak-ng's), grammar 54%, general 53%.
"""

from __future__ import annotations

import functools
import math
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from colada.errors import ConfigError, SpeechError
from colada.speech.audio import STT_RATE, as_mono_float32, resample
from colada.speech.base import Transcript, register_stt
from colada.speech.vocabulary import Vocabulary, normalize_words

MODES = ("ngram", "grammar", "general")
# Narrower beams than pocketsphinx's defaults (1e-48, 7e-29, 1e-48): with a small domain
# model they cost no accuracy and make decoding 2-8x faster.
_BEAMS = {"beam": 1e-30, "wbeam": 1e-20, "pbeam": 1e-30}


@functools.lru_cache(maxsize=1)
def _pronunciations() -> dict[str, list[str]]:
    """The bundled CMU dictionary: word -> its lines (alternates like "the(2)" included)."""
    from pocketsphinx import get_model_path

    entries: dict[str, list[str]] = {}
    path = Path(get_model_path()) / "en-us" / "cmudict-en-us.dict"
    with open(path, encoding="utf-8") as f:
        for line in f:
            head = line.split(" ", 1)[0]
            entries.setdefault(head.split("(", 1)[0], []).append(line)
    return entries


@register_stt("pocketsphinx")
class SphinxSTT:
    """pocketsphinx with the bundled en-us acoustic model and a model of the domain's language."""

    name = "pocketsphinx"
    # The lattice posterior swings (0.06 for one correct command, 0.9 for another), so it
    # cannot tell nonsense from speech; only empty results are refused.
    min_confidence = 0.0

    def __init__(self, vocabulary: Vocabulary | Sequence[str] = (), mode: str | None = None):
        try:
            from pocketsphinx import Decoder
        except ImportError as e:
            raise SpeechError("pocketsphinx is not installed: pip install 'colada[speech]'") from e
        vocab = vocabulary if isinstance(vocabulary, Vocabulary) else Vocabulary.of(vocabulary)
        mode = mode or ("ngram" if vocab.phrases else "general")
        if mode not in MODES:
            raise ConfigError(f"pocketsphinx mode must be one of {MODES}, got {mode!r}")
        if mode != "general" and not vocab.phrases:
            raise ConfigError(f"pocketsphinx mode {mode!r} needs the domain's phrases")
        self.mode = mode
        self.dropped_phrases: list[str] = []
        try:
            if mode == "general":
                self._decoder = Decoder(loglevel="FATAL", samprate=STT_RATE)
                return
            entries = _pronunciations()
            known = entries.__contains__
            if mode == "grammar":
                self._decoder = Decoder(loglevel="FATAL", samprate=STT_RATE, lm=None, **_BEAMS)
                grammar, self.dropped_phrases = vocab.jsgf(known=known)
                self._decoder.add_jsgf_string("domain", grammar)
                self._decoder.activate_search("domain")
                return
            kept = [p for p in vocab.phrases if all(known(w) for w in normalize_words(p))]
            self.dropped_phrases = [p for p in vocab.phrases if p not in kept]
            if not kept:
                raise ConfigError(
                    f"no phrase has all its words in pocketsphinx's dictionary: {vocab.phrases[:5]}"
                )
            self._decoder = self._ngram_decoder(Vocabulary(tuple(kept), vocab.answers), entries)
        except RuntimeError as e:
            raise SpeechError(f"pocketsphinx cannot start ({e})") from e

    @staticmethod
    def _ngram_decoder(vocab: Vocabulary, entries: dict[str, list[str]]):
        from pocketsphinx import Decoder
        from pocketsphinx.lm import ArpaBoLM

        sentences = vocab.corpus()
        words = {w for line in sentences for w in line.split()}
        lm = ArpaBoLM(text="\n".join(sentences), add_start=True, case="lower")
        lm.compute()
        with tempfile.TemporaryDirectory(prefix="colada-sphinx-") as tmp:
            arpa, dic = Path(tmp) / "domain.arpa", Path(tmp) / "domain.dict"
            with open(arpa, "w", encoding="utf-8") as f:
                lm.write(f)
            # Only the domain's words: with the full 135k-word dictionary an n-gram search
            # takes ~15 s to set up; with these, milliseconds.
            dic.write_text("".join(line for w in sorted(words) for line in entries[w]))
            return Decoder(
                loglevel="FATAL", samprate=STT_RATE, lm=str(arpa), dict=str(dic), **_BEAMS
            )

    def transcribe(self, audio: np.ndarray, sample_rate: int) -> Transcript:
        audio = as_mono_float32(audio)
        duration = len(audio) / sample_rate
        if sample_rate != STT_RATE:
            audio = resample(audio, sample_rate, STT_RATE)
        pcm = (np.clip(audio, -1.0, 1.0) * 32767).astype("<i2").tobytes()
        d = self._decoder
        d.start_utt()
        d.process_raw(pcm, full_utt=True)
        d.end_utt()
        hyp = d.hyp()
        if hyp is None or not hyp.hypstr.strip():
            return Transcript("", 0.0, duration, self.name, None)
        # The lattice posterior (hyp.prob) is a probability in [0, 1]; keep its log as well.
        logprob = math.log(hyp.prob) if hyp.prob > 0 else -math.inf
        return Transcript(hyp.hypstr.strip(), float(hyp.prob), duration, self.name, float(logprob))
