"""One turn of speech in the dialog, as the transcript, speech output and study toolkit see it."""

from __future__ import annotations

from dataclasses import dataclass

ROBOT = "robot"
USER = "user"

# Kinds of robot utterance: `question` expects an answer, `listening` is the turn-taking cue
# that the robot now takes the person's words, `info` expects nothing.
INFO = "info"
QUESTION = "question"
LISTENING = "listening"
SPEECH = "speech"  # what the person said

KINDS = (INFO, QUESTION, LISTENING, SPEECH)


@dataclass(frozen=True)
class Utterance:
    """`speaker` is "robot" or "user"; `t` is seconds since the dialog started."""

    speaker: str
    text: str
    kind: str = INFO
    t: float = 0.0

    def __post_init__(self):
        if self.speaker not in (ROBOT, USER):
            raise ValueError(f"Utterance.speaker: expected 'robot' or 'user', got {self.speaker!r}")
        if self.kind not in KINDS:
            raise ValueError(f"Utterance.kind: expected one of {KINDS}, got {self.kind!r}")

    @property
    def expects_answer(self) -> bool:
        return self.kind in (QUESTION, LISTENING)

    def to_json(self) -> dict:
        return {
            "speaker": self.speaker,
            "text": self.text,
            "kind": self.kind,
            "t": round(self.t, 3),
        }
