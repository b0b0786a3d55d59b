"""The robot's help dialogs: ask the person to do a step, ask for demonstrations and guide them,
report learning progress and failures; and read the person's short replies ("done", "ready").

Turn-taking is explicit: every turn that expects an answer ends with `listening_cue()`.
"""

from __future__ import annotations

import re

from colada.dialog.utterance import INFO, LISTENING, QUESTION, ROBOT, Utterance

LISTENING_TEXT = "I'm listening."


def listening_cue() -> Utterance:
    """The turn-taking cue: from now on the robot takes the person's words."""
    return Utterance(ROBOT, LISTENING_TEXT, LISTENING)


def _ask(text: str) -> list[Utterance]:
    return [Utterance(ROBOT, text, QUESTION), listening_cue()]


def _info(text: str) -> list[Utterance]:
    return [Utterance(ROBOT, text, INFO)]


def _clause(step: str) -> str:
    return step.strip().rstrip(".!?")


def ask_person_to_do(step: str) -> list[Utterance]:
    """Inverse semantics: the robot cannot do `step` and asks the person to do it."""
    return _ask(
        f"I don't know how to {_clause(step)}. Could you please {_clause(step)} for me? "
        "Say 'done' when you have finished."
    )


def ask_for_demonstrations(step: str, n: int) -> list[Utterance]:
    """COLADA: ask to be taught `step` by `n` teleoperated demonstrations."""
    if n < 1:
        raise ValueError(f"ask_for_demonstrations: n must be >= 1, got {n}")
    times = "once" if n == 1 else f"{n} times"
    return _ask(
        f"I don't know how to {_clause(step)} yet. Could you teach me by guiding the arm "
        f"through it {times}? Say 'ready' when you want to start, or 'no' if you'd rather not."
    )


def demonstration_prompt(i: int, n: int) -> list[Utterance]:
    """Guide demonstration `i` of `n` (1-based)."""
    if not 1 <= i <= n:
        raise ValueError(f"demonstration_prompt: expected 1 <= i <= n, got i={i}, n={n}")
    return _ask(
        f"Demonstration {i} of {n}: please guide the arm through the whole step now. "
        "Say 'done' when you have finished."
    )


def demonstration_received(i: int, n: int) -> list[Utterance]:
    """Thank for demonstration `i` of `n`."""
    left = n - i
    more = f" {left} more to go." if left else " That was the last one."
    return _info(f"Thank you, I recorded demonstration {i} of {n}.{more}")


def learning_progress(skill: str, eta_s: float, fraction: float) -> list[Utterance]:
    """How far learning `skill` has come, and about how long is left."""
    pct = int(round(100 * min(max(fraction, 0.0), 1.0)))
    if pct >= 100:
        return _info(f"I have learned to {_clause(skill)}.")
    eta = max(0.0, float(eta_s))
    left = f"about {round(eta)} seconds" if eta < 90 else f"about {round(eta / 60)} minutes"
    return _info(f"I'm learning to {_clause(skill)}: {pct}% done, {left} left.")


def report_progress(i: int, n: int, step: str) -> list[Utterance]:
    """Say which step the robot is doing now."""
    return _info(f"Step {i} of {n}: I'll {_clause(step)}.")


def report_failure(step: str, reason: str) -> list[Utterance]:
    """A step failed: say what and why."""
    return _info(f"I couldn't {_clause(step)}: {_clause(reason)}.")


def report_safety_stop(step: str, reason: str) -> list[Utterance]:
    """A safety limit stopped a step: say so plainly."""
    return _info(f"I stopped while trying to {_clause(step)}, for safety: {_clause(reason)}.")


# Short replies to the help dialogs.
YES, NO, DONE, READY, SKIP, REPEAT, STOP, UNKNOWN = (
    "yes",
    "no",
    "done",
    "ready",
    "skip",
    "repeat",
    "stop",
    "unknown",
)
_REPLIES = (
    (STOP, r"\b(?:stop|halt|abort|emergency|freeze)\b"),
    (REPEAT, r"\b(?:repeat|say (?:that|it) again|come again|pardon|what did you say|sorry\?)"),
    (SKIP, r"\b(?:skip|never ?mind|forget it|move on|leave it)\b"),
    (
        DONE,
        r"\b(?:done|finished|i did it|it'?s (?:done|finished)|all set|completed?|there you go)\b",
    ),
    (NO, r"^(?:no|nope|nah|not now|i can'?t|i cannot|i don'?t want|i'?d rather not|i won'?t)\b"),
    (READY, r"\b(?:ready|let'?s (?:go|start|do it)|go ahead|start|begin|i'?m ready)\b"),
    (
        YES,
        r"^(?:yes|yeah|yep|yup|sure|ok|okay|alright|of course|certainly|fine|why not|i can|sounds good)\b",
    ),
)


def interpret_reply(text: str) -> str:
    """One of yes, no, done, ready, skip, repeat, stop or unknown."""
    t = re.sub(r"\s+", " ", text.lower().replace("’", "'")).strip(" .!")
    for kind, pattern in _REPLIES:
        if re.search(pattern, t):
            return kind
    return UNKNOWN
