"""The person on the other side of the dialog: simulated for unattended runs, or at a terminal.

`SimulatedUser` answers from a scenario, gives demonstrations as a simulated teleoperator (the
scripted expert with action noise, successful takes only, as a person would redo a botched
one), does a step itself when asked (the scene updated as if a person did it), and charges
each of these its time on the session clock.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

from colada.agents.scenarios import Scenario
from colada.agents.session import SessionClock
from colada.data.episodes import Episode
from colada.dialog.utterance import Utterance
from colada.envs import EnvOptions, get_suite
from colada.envs.record import TELEOP_NOISE, scripted_demonstration
from colada.teleop.base import Teleoperator
from colada.teleop.record import record_teleop_take

# Run seeds of the takes: a simulated user's `SIMULATED_TAKE_SEED + 1000 * seed + index`, a
# person's at a terminal `TERMINAL_TAKE_SEED + index` (each a recording-range layout seed's input).
SIMULATED_TAKE_SEED, TERMINAL_TAKE_SEED = 50_000, 60_000

# What the robot's last turn asked for (a hint a simulated person needs; a real one hears it).
REQUEST, CONFIRM, CLARIFY, TEACH, DEMO_DONE, STEP_DONE = (
    "request",
    "confirm",
    "clarify",
    "teach",
    "demo-done",
    "step-done",
)


class User(Protocol):
    def respond(self, said: Sequence[Utterance], expect: str) -> str: ...

    def demonstrate(self, skill: str, index: int, total: int) -> Episode | None: ...

    def do_step(self, skill: str) -> bool: ...


@dataclass(frozen=True)
class UserTiming:
    """How long a person takes (seconds). Defaults are modest guesses for a trained participant."""

    words_per_s: float = 2.5  # speaking rate, also used for the robot's speech
    think_s: float = 1.5  # before answering
    do_step_s: float = 30.0  # doing a sandwich step by hand
    demo_reset_s: float = 15.0  # putting the scene back before a demonstration
    teleop_step_s: float = 0.15  # one control step under SpaceMouse teleoperation

    def speech(self, text: str) -> float:
        return len(text.split()) / self.words_per_s


class SimulatedUser:
    """Answers the dialog from `scenario`; demonstrates and does steps in the simulator."""

    def __init__(
        self,
        scenario: Scenario,
        clock: SessionClock,
        *,
        suite: str,
        do_step: Callable[[str], None],
        timing: UserTiming | None = None,
        demo_noise: float = TELEOP_NOISE,
        seed: int = 0,
        willing_to_teach: bool = True,
        observe: EnvOptions | None = None,
    ) -> None:
        self.scenario = scenario
        self.observe = observe or EnvOptions()  # what a recorded demonstration holds
        self.clock = clock
        self.suite = suite
        self._apply = do_step
        self.timing = timing or UserTiming()
        self.demo_noise = demo_noise
        self.seed = seed
        self.willing_to_teach = willing_to_teach
        self._corrections = list(scenario.corrections)
        self.demo_steps = 0

    def _say(self, text: str) -> str:
        self.clock.advance(self.timing.think_s + self.timing.speech(text))
        return text

    def respond(self, said: Sequence[Utterance], expect: str) -> str:
        if expect == REQUEST:
            return self._say(self.scenario.request)
        if expect == CONFIRM:
            return self._say(
                self._corrections.pop(0) if self._corrections else "Yes, that's right."
            )
        if expect == TEACH:
            return self._say("Ready." if self.willing_to_teach else "No, not now.")
        if expect in (DEMO_DONE, STEP_DONE):
            return self._say("Done.")
        return self._say("I don't know.")

    def can_demonstrate(self, skill: str) -> bool:
        return skill in get_suite(self.suite).task_names

    def demonstrate(self, skill: str, index: int, total: int) -> Episode | None:
        """One teleoperated demonstration of `skill` from a fresh start of the step."""
        if not self.can_demonstrate(skill):
            return None
        seed = SIMULATED_TAKE_SEED + 1_000 * self.seed + index
        demo = scripted_demonstration(self.suite, skill, seed, self.demo_noise, self.observe)
        if demo is None:
            return None
        self.demo_steps += len(demo)
        self.clock.advance(self.timing.demo_reset_s + len(demo) * self.timing.teleop_step_s)
        return demo

    def do_step(self, skill: str) -> bool:
        self._apply(skill)
        self.clock.advance(self.timing.do_step_s)
        return True


def terminal_demonstrations(
    suite: str,
    make_teleop: Callable[[], Teleoperator] | None = None,
    *,
    tick: Callable[[], object] | None = None,
) -> Callable[[str, int, int], Episode | None]:
    """A `TerminalUser`'s source of takes, `take(skill, index, total)`: the person drives a fresh
    `make_teleop()` (the keyboard) in the skill's environment, paced by `tick`; without one the
    scripted expert stands in (`scripted_demonstration`)."""

    def take(skill: str, index: int, total: int) -> Episode | None:
        seed = TERMINAL_TAKE_SEED + index
        if make_teleop is None:
            return scripted_demonstration(suite, skill, seed)
        return record_teleop_take(suite, skill, make_teleop(), seed=seed, tick=tick)

    return take


class TerminalUser:
    """A person typing at a terminal. Demonstrations come from `teleop(skill, i, n)`."""

    def __init__(
        self,
        do_step: Callable[[str], None],
        teleop: Callable[[str, int, int], Episode | None],
        read: Callable[[str], str] = input,
    ) -> None:
        self._apply = do_step
        self._teleop = teleop
        self._read = read

    def respond(self, said: Sequence[Utterance], expect: str) -> str:
        while True:
            text = self._read("you> ").strip()
            if text:
                return text

    def demonstrate(self, skill: str, index: int, total: int) -> Episode | None:
        return self._teleop(skill, index, total)

    def do_step(self, skill: str) -> bool:
        self._apply(skill)
        return True
