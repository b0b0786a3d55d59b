"""The domain's words, as plain data: a Whisper prompt and a pocketsphinx JSGF grammar.

`colada.speech` knows nothing of domains; the caller (the chat command, a test) passes the
phrases a user is likely to say (skill descriptions, commands, answers). From them come a
prompt that biases Whisper toward those words, and a grammar that limits pocketsphinx to
sequences of those phrases (with a bag-of-words fallback for anything else).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from colada.errors import ConfigError

# Words for turn-taking and sequencing that any spoken command may carry; not domain words.
CONNECTORS = ("and", "then", "and then", "after that", "next", "first", "finally", "now")
LEADS = (
    "please",
    "can you",
    "could you",
    "i want you to",
    "i would like you to",
    "i want",
    "i would like",
    "let's",
    "now",
    "first",
    "ok",
    "okay",
    "yes",
    "no",
)
TAILS = ("please", "thanks", "thank you", "now")
ANSWERS = ("yes", "no", "okay", "sure", "that's right", "that is right", "correct", "done", "stop")

_WORD = re.compile(r"[a-z0-9']+")


def normalize_words(text: str) -> list[str]:
    """Lowercase words without punctuation: the unit in which transcripts are compared."""
    text = text.lower().replace("-", " ").replace("’", "'")
    return [w.strip("'") for w in _WORD.findall(text) if w.strip("'")]


@dataclass(frozen=True)
class Vocabulary:
    """Phrases a user is likely to say in this domain (free text, any case or punctuation)."""

    phrases: tuple[str, ...] = ()
    answers: tuple[str, ...] = field(default=ANSWERS)

    def __post_init__(self) -> None:
        object.__setattr__(self, "phrases", tuple(p for p in self.phrases if normalize_words(p)))

    @classmethod
    def of(cls, phrases: Iterable[str]) -> Vocabulary:
        return cls(tuple(phrases))

    def words(self) -> list[str]:
        """Every distinct word of the phrases, connectors and answers, in first-seen order."""
        seen: dict[str, None] = {}
        for text in (*self.phrases, *CONNECTORS, *LEADS, *TAILS, *self.answers):
            for w in normalize_words(text):
                seen.setdefault(w, None)
        return list(seen)

    def whisper_prompt(self, max_chars: int = 600) -> str:
        """Phrases as short sentences, the way Whisper's decoder takes a prior context.

        A sentence list works better than a bare word list: given "ham, cheese, lettuce"
        Whisper starts inserting commas between nouns the user said with "and".
        """
        out: list[str] = []
        total = 0
        for p in dict.fromkeys(" ".join(normalize_words(p)) for p in self.phrases):
            s = p[:1].upper() + p[1:] + "."
            if total + len(s) + 1 > max_chars:
                break  # Whisper keeps only ~224 prompt tokens; the first phrases matter most
            out.append(s)
            total += len(s) + 1
        return " ".join(out)

    def corpus(self, max_pairs: int = 400) -> list[str]:
        """Sentences for a domain language model: each phrase, answers, and phrase pairs.

        Pairs joined by connectors ("add ham and then cut the sandwich") teach an n-gram model
        that commands follow one another; `max_pairs` bounds the corpus for large domains.
        """
        phrases = list(dict.fromkeys(" ".join(normalize_words(p)) for p in self.phrases))
        lines = [*phrases, *(" ".join(normalize_words(a)) for a in self.answers)]
        lines += [f"{lead} {p}" for lead in ("please", "can you", "now", "first") for p in phrases]
        pairs = [
            f"{a} {c} {b}"
            for i, a in enumerate(phrases)
            for b in phrases[i + 1 :] + phrases[:i]
            for c in ("and", "then", "and then")
        ]
        step = max(1, len(pairs) // max_pairs)
        return lines + pairs[::step][:max_pairs]

    def jsgf(
        self, known: Callable[[str], bool] | None = None, name: str = "colada"
    ) -> tuple[str, list[str]]:
        """A JSGF grammar: [lead] phrase ([connector] phrase)* [tail] | answer.

        No bag-of-words fallback: measured on synthetic speech it let pocketsphinx wander
        (3 of 9 commands right instead of 8 of 9, and 3x slower).

        `known(word)` says whether the recognizer's dictionary has a word; phrases with
        other words are left out (returned as the second value, so the caller can report them).
        """
        if not self.phrases:
            raise ConfigError("vocabulary has no phrases: a grammar needs at least one")
        known = known or (lambda _w: True)

        def keep(texts: Sequence[str]) -> tuple[list[str], list[str]]:
            good, bad = [], []
            for t in dict.fromkeys(" ".join(normalize_words(t)) for t in texts):
                (good if all(known(w) for w in t.split()) else bad).append(t)
            return good, bad

        phrases, dropped = keep(self.phrases)
        if not phrases:
            raise ConfigError(
                f"no phrase has all its words in the recognizer's dictionary: {dropped[:5]}"
            )
        connectors, _ = keep(CONNECTORS)
        leads, _ = keep(LEADS)
        tails, _ = keep(TAILS)
        answers, _ = keep(self.answers)
        alt = " | ".join
        grammar = (
            "#JSGF V1.0;\n"
            f"grammar {name};\n"
            "public <utterance> = <command> | <answer>;\n"
            "<command> = [<lead>+] <phrase> ([<connector>] <phrase>)* [<tail>];\n"
            f"<phrase> = {alt(phrases)};\n"
            f"<connector> = {alt(connectors)};\n"
            f"<lead> = {alt(leads)};\n"
            f"<tail> = {alt(tails)};\n"
            f"<answer> = {alt(answers)};\n"
        )
        return grammar, dropped
