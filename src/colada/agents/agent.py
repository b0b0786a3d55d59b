"""One agent loop, three strategies (the seed's section 4 and B.1).

    opening dialog -> confirmed plan -> for each step:
        known skill    -> the skill's policy, every action through the safety monitor
        unknown skill  -> colada:            ask for demonstrations, learn the adapter, do it
                          inverse-semantics: ask the person to do the step
                          inarticulate:      skip it (the step fails)

The scene is any object with the kitchen scene's methods (`observe`, `step`, `start_skill`,
`skill_success`, `danger`, `tcp`, `apply_by_person`); the user is a `SimulatedUser` or a person.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from colada.agents import user as asks
from colada.agents.safety import SafetyLimits, SafetyMonitor
from colada.agents.session import Interruption, SessionClock, SessionRecord, StepOutcome
from colada.agents.user import User, UserTiming
from colada.data.episodes import Episode
from colada.dialog import DialogManager, PlanStep
from colada.dialog import help as helpers
from colada.dialog.utterance import Utterance
from colada.errors import ConfigError, DialogError, SafetyViolation
from colada.protocols import Policy
from colada.skills.library import SkillLibrary, slugify
from colada.train.trainer import TrainConfig

STRATEGIES = ("colada", "inverse-semantics", "inarticulate")


class Scene(Protocol):
    def observe(self) -> dict[str, np.ndarray]: ...

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, Any]]: ...

    def start_skill(self, skill: str) -> None: ...

    def skill_success(self, skill: str) -> bool: ...

    def danger(self) -> str | None: ...

    def tcp(self) -> np.ndarray: ...


@dataclass(frozen=True)
class AgentConfig:
    strategy: str = "colada"
    demos: int = 5
    learn: TrainConfig | None = None  # None: the library's recipe
    robot_step_s: float = 0.1  # modelled duration of one control step on the robot
    max_turns: int = 12  # opening-dialog turns before giving up
    # COLADA: a skill that fails gets the person's help (an extra interruption); off by default so
    # interruptions count exactly the requests about unknown skills, as in the seed's Table 4.
    help_after_failure: bool = False
    progress_every: float = 0.25  # say learning progress at each quarter

    def __post_init__(self) -> None:
        if self.strategy not in STRATEGIES:
            raise ConfigError(f"unknown agent '{self.strategy}' (known: {', '.join(STRATEGIES)})")
        if self.demos < 1:
            raise ConfigError(f"demos must be >= 1, got {self.demos}")


def _scripted(
    scene: Scene,
    monitor: SafetyMonitor,
    motion: Callable[[], np.ndarray | None] | None,
    on_step: Callable[[], None] | None,
) -> str | None:
    """Step a scripted motion (an action per call, None when done) through the safety monitor.
    Returns a safety stop's reason, if any."""
    if motion is None:
        return None
    monitor.reset()
    for _ in range(400):
        action = motion()
        if action is None:
            return None
        try:
            scene.step(monitor.check_action(action))
            if on_step:
                on_step()
            monitor.check_state()
        except SafetyViolation as stop:
            return str(stop)
    return None


def go_home(
    scene: Scene, monitor: SafetyMonitor, on_step: Callable[[], None] | None = None
) -> str | None:
    """Bring the hand back to where skills start (scenes that have a home pose), a tool left in
    the hand back to its holder first; the motion goes through the safety monitor too. Returns
    a safety stop's reason, if any."""
    return _scripted(scene, monitor, getattr(scene, "home_action", None), on_step)


def prepare(
    scene: Scene, skill: str, monitor: SafetyMonitor, on_step: Callable[[], None] | None = None
) -> str | None:
    """The scripted motion before `skill`'s learned part (scenes that have one: the kitchen
    fetches a tool skill's tool from its holder). Returns a safety stop's reason, if any."""
    motion = getattr(scene, "prepare_action", None)
    return _scripted(scene, monitor, (lambda: motion(skill)) if motion else None, on_step)


def run_step(
    scene: Scene,
    policy: Policy,
    skill: str,
    monitor: SafetyMonitor,
    limit: int,
    on_step: Callable[[], None] | None = None,
) -> tuple[bool, int, str | None]:
    """One robot step of a session: go home, the skill's scripted preparation, then its policy
    (`run_policy`). Returns (success, policy steps, the safety stop's reason or None)."""
    stop = go_home(scene, monitor, on_step) or prepare(scene, skill, monitor, on_step)
    if stop:
        return False, 0, stop
    return run_policy(scene, policy, skill, monitor, limit, on_step)


def run_policy(
    scene: Scene,
    policy: Policy,
    skill: str,
    monitor: SafetyMonitor,
    limit: int,
    on_step: Callable[[], None] | None = None,
) -> tuple[bool, int, str | None]:
    """Run `policy` for `skill` from the scene's current state, every action through `monitor`,
    until success or `limit` steps. Returns (success, steps, the safety stop's reason or None)."""
    policy.reset()
    monitor.reset()
    scene.start_skill(skill)
    obs = scene.observe()
    for t in range(limit):
        try:
            action = monitor.check_action(policy.act(obs))
            obs, _ = scene.step(action)
            if on_step:
                on_step()
            monitor.check_state()
        except SafetyViolation as stop:
            return False, t + 1, str(stop)
        if scene.skill_success(skill):
            return True, t + 1, None
    return False, limit, None


class Agent:
    """Runs one session: dialog, execution, and the strategy for unknown skills."""

    def __init__(
        self,
        config: AgentConfig,
        library: SkillLibrary,
        scene: Scene,
        dialog: DialogManager,
        user: User,
        clock: SessionClock,
        limits: SafetyLimits,
        *,
        max_steps: Callable[[str], int],
        on_say: Callable[[Utterance], None] | None = None,
        on_frame: Callable[[], None] | None = None,
        timing: UserTiming | None = None,
    ) -> None:
        self.config = config
        self.library = library
        self.scene = scene
        self.dialog = dialog
        self.user = user
        self.clock = clock
        self.monitor = SafetyMonitor.watching(scene, limits)
        self.max_steps = max_steps
        self.on_say = on_say
        self.on_frame = on_frame
        self.timing = timing or UserTiming()

    # -- talking --------------------------------------------------------------------------
    def _emit(self, utterances: Sequence[Utterance], *, charge: bool = True) -> list[Utterance]:
        """Show (and time) robot and user turns; `charge=False` for speech that overlaps work
        the clock already counts (progress reports while learning)."""
        for u in utterances:
            if charge and u.speaker == "robot" and u.kind != "listening":
                self.clock.advance(self.timing.speech(u.text))
            if self.on_say:
                self.on_say(u)
        return list(utterances)

    def _exchange(self, said: Sequence[Utterance], expect: str) -> str:
        """The person answers the robot's turn; the dialog hears it. Returns the reply kind."""
        text = self.user.respond(said, expect)
        heard_at = len(self.dialog.transcript)
        replies = self.dialog.hear(text)
        self._emit(self.dialog.transcript[heard_at : heard_at + 1])  # the person's words
        self._emit(replies)
        return self.dialog.last_reply

    def _open_dialog(self) -> None:
        said = self._emit(self.dialog.start())
        expect = asks.REQUEST
        for _ in range(self.config.max_turns):
            if self.dialog.confirmed:
                return
            before = len(self.dialog.transcript)
            self._exchange(said, expect)
            said = self.dialog.transcript[before + 1 :]
            phase = self.dialog.phase
            expect = (
                asks.CONFIRM
                if phase == "confirm"
                else asks.CLARIFY
                if phase == "clarify"
                else asks.REQUEST
            )
        if not self.dialog.confirmed:
            raise DialogError(f"no confirmed plan after {self.config.max_turns} turns of dialog")

    # -- doing ----------------------------------------------------------------------------
    def _tick(self) -> None:
        self.clock.advance(self.config.robot_step_s, autonomous=True)
        if self.on_frame:
            self.on_frame()

    def _execute(self, skill: str) -> tuple[bool, int, str | None]:
        """Go home, prepare, then run `skill`'s policy until success or its step limit."""
        return run_step(
            self.scene,
            self.library.policy(skill),
            skill,
            self.monitor,
            self.max_steps(skill),
            on_step=self._tick,
        )

    def _ask_to_do(self, record: SessionRecord, step: PlanStep, skill: str) -> bool:
        event = Interruption("do-step", skill, step.text, self.clock.now)
        said = self._emit(self.dialog.ask_for_help(step, "do"))
        self.scene.start_skill(skill)
        self.user.do_step(skill)
        self._exchange(said, asks.STEP_DONE)
        event.t_end = self.clock.now
        record.interruption_events.append(event)
        self.dialog.resume()
        return self.scene.skill_success(skill)

    def _teach(self, record: SessionRecord, step: PlanStep, skill: str) -> bool:
        """Ask for demonstrations and learn the skill. True when it was learned."""
        n = self.config.demos
        event = Interruption("demonstrate", skill, step.text, self.clock.now)
        record.interruption_events.append(event)
        said = self._emit(self.dialog.ask_for_help(step, "teach", n))
        reply = self._exchange(said, asks.TEACH)
        if reply in (helpers.NO, helpers.SKIP, helpers.STOP):
            event.t_end = self.clock.now
            self.dialog.resume()
            return False
        episodes: list[Episode] = []
        for i in range(1, n + 1):
            said = self._emit(self.dialog.say(helpers.demonstration_prompt(i, n)))
            demo = self.user.demonstrate(skill, i, n)
            if demo is None:
                self._emit(
                    self.dialog.say(
                        helpers.report_failure(step.text, "I could not record that demonstration")
                    )
                )
                break
            episodes.append(demo)
            self._exchange(said, asks.DEMO_DONE)
            self._emit(self.dialog.say(helpers.demonstration_received(i, n)))
        event.t_end = self.clock.now
        self.dialog.resume()
        if not episodes:
            return False
        self._learn(record, step, skill, episodes)
        return True

    def _learn(
        self, record: SessionRecord, step: PlanStep, skill: str, episodes: list[Episode]
    ) -> None:
        every = self.config.progress_every
        next_report = [0.0]  # the first report comes once the trainer can estimate the time left
        last = [time.perf_counter()]

        def tick() -> None:  # the session clock follows the real time spent learning
            now = time.perf_counter()
            self.clock.advance(now - last[0], autonomous=True)  # the person is free meanwhile
            last[0] = now

        def progress(done: int, total: int, loss: float, eta: float) -> None:
            fraction = done / total
            if done >= min(10, total) and fraction >= next_report[0] and fraction < 1:
                next_report[0] = (int(fraction / every) + 1) * every
                tick()
                self._emit(
                    self.dialog.say(helpers.learning_progress(step.text, eta, fraction)),
                    charge=False,
                )

        t0 = time.perf_counter()
        result = self.library.learn(
            skill, step.text, episodes, train=self.config.learn, progress=progress
        )
        seconds = time.perf_counter() - t0
        tick()
        self._emit(self.dialog.say(helpers.learning_progress(step.text, 0.0, 1.0)))
        record.learned_skills.append(skill)
        record.learning[skill] = {
            "demos": len(episodes),
            "seconds": round(seconds, 2),
            "steps": result.steps,
            "final_loss": round(result.final_loss, 5),
        }
        self.dialog.set_skills(self.library.descriptions())

    def _skill_for(self, step: PlanStep) -> str:
        """The library skill of a step, or the name an unknown step's skill would get."""
        if step.skill is not None:
            return step.skill
        return step.domain_skill or slugify(step.text)

    # -- the session ----------------------------------------------------------------------
    def run(self, record: SessionRecord, task_success: Callable[[], bool]) -> SessionRecord:
        strategy = self.config.strategy
        self._open_dialog()
        plan = list(self.dialog.plan)
        record.plan = [self._skill_for(s) for s in plan]
        record.unknown_skills = [self._skill_for(s) for s in plan if s.skill is None]
        for i, step in enumerate(plan, 1):
            skill = self._skill_for(step)
            known = step.skill is not None
            start = self.clock.now
            self._emit(self.dialog.say(helpers.report_progress(i, len(plan), step.text)))
            outcome, success, steps, stop = "robot", False, 0, None
            if known:
                success, steps, stop = self._execute(skill)
            elif strategy == "colada":
                if self._teach(record, step, skill):
                    success, steps, stop = self._execute(skill)
                else:
                    outcome = "failed"
                    self._emit(
                        self.dialog.say(helpers.report_failure(step.text, "I could not learn it"))
                    )
            elif strategy == "inverse-semantics":
                outcome, success = "human", self._ask_to_do(record, step, skill)
            else:
                outcome = "failed"
                self._emit(
                    self.dialog.say(
                        helpers.report_failure(step.text, "I don't know how to do that")
                    )
                )
            if stop:
                self._emit(
                    self.dialog.say(helpers.report_safety_stop(step.text, stop.split(": ", 1)[-1]))
                )
                record.safety_events.append(
                    {"skill": skill, "reason": stop, "t": round(self.clock.now, 2)}
                )
            if outcome == "robot" and not success:
                if not stop:
                    self._emit(
                        self.dialog.say(
                            helpers.report_failure(step.text, "it did not work this time")
                        )
                    )
                if strategy == "colada" and self.config.help_after_failure:
                    outcome, success = "human", self._ask_to_do(record, step, skill)
            record.steps.append(
                StepOutcome(
                    skill,
                    step.text,
                    outcome,
                    bool(success),
                    known=known,
                    steps=steps,
                    seconds=self.clock.now - start,
                    safety_stop=stop,
                )
            )
        go_home(self.scene, self.monitor, on_step=self._tick)  # the last step's tool goes back too
        record.task_success = bool(task_success()) and all(s.success for s in record.steps)
        self._emit(self.dialog.finish(record.task_success))
        record.transcript = list(self.dialog.transcript)
        record.total_time_s = self.clock.now
        record.task_time_s = self.clock.autonomous
        return record
