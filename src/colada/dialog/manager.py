"""The dialog manager: from what a person says to a confirmed plan of skills, then help dialogs.

Phases (a `python-statemachine` machine, the same for every domain; what a domain needs is its
data: skills, slots with questions and validators, phrasing):

    greet -> collect -> [clarify] -> confirm -> execute <-> help -> done

`collect` gathers steps, `clarify` asks what the robot is unsure of: whether a step it does not
know is one it does ("Do you mean add cheese?"), then the task information a step still lacks
(one slot at a time, each answer validated); `confirm` reads the plan back, naming the steps the
robot cannot do yet, until the person agrees. The
agents then drive `execute` and `help` (ask the person to do a step, ask for demonstrations).
Every robot turn that expects an answer ends with the listening cue.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from statemachine import State, StateMachine

from colada.dialog import help as helpers
from colada.dialog.domain import Domain, Slot, load_domain
from colada.dialog.grounding import PlanGrounder, PlanStep
from colada.dialog.plan import (
    CONFIRM,
    OFF_TOPIC,
    PLAN,
    QUESTION,
    REJECT,
    Planner,
    StepIntent,
)
from colada.dialog.rules import RulesPlanner
from colada.dialog.steps import step_from_text
from colada.dialog.utterance import INFO, ROBOT, SPEECH, USER, Utterance
from colada.dialog.utterance import QUESTION as ASK
from colada.errors import DialogError
from colada.skills.matching import skill_words


class DialogPhases(StateMachine):
    """The phases of a dialog and the moves between them."""

    greet = State(initial=True)
    collect = State()
    clarify = State()
    confirm = State()
    execute = State()
    help = State()
    done = State(final=True)

    opened = greet.to(collect)
    proposed = collect.to(confirm) | clarify.to(confirm) | confirm.to(confirm)
    needs_info = collect.to(clarify) | confirm.to(clarify) | clarify.to(clarify)
    emptied = collect.to(collect) | clarify.to(collect) | confirm.to(collect)
    confirmed = confirm.to(execute)
    asked_for_help = execute.to(help) | help.to(help)
    resumed = help.to(execute)
    finished = (
        execute.to(done)
        | help.to(done)
        | collect.to(done)
        | clarify.to(done)
        | confirm.to(done)
        | greet.to(done)
    )


@dataclass(frozen=True)
class _PendingSlot:
    step: int
    slot: Slot


class DialogManager:
    """Runs one dialog. Use as a library: `start()`, then `hear(text)` per turn of the person.

    `skills` is the robot's library (name -> description) that steps are matched against; it
    defaults to every skill of the domain. `planner` defaults to the offline rules planner.
    """

    def __init__(
        self,
        domain: Domain | str,
        planner: Planner | None = None,
        skills: Mapping[str, str] | None = None,
        threshold: float | None = None,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.domain = load_domain(domain) if isinstance(domain, str) else domain
        self.planner = planner if planner is not None else RulesPlanner(self.domain)
        self._threshold = threshold
        self._clock = clock
        self._t0 = clock()
        self._phases = DialogPhases()
        self.transcript: list[Utterance] = []
        self.intents: list[StepIntent] = []
        self.plan: list[PlanStep] = []
        self.last_reply: str = helpers.UNKNOWN
        self._pending: _PendingSlot | None = None
        self._asking: int | None = None  # plan step whose candidate skill is being asked about
        self._declined: set[tuple[str, str]] = set()  # (step text, skill) the person said no to
        self._help_step: str = ""
        self.set_skills(skills if skills is not None else self.domain.descriptions())

    # -- state ---------------------------------------------------------------------------------

    @property
    def phase(self) -> str:
        """greet, collect, clarify, confirm, execute, help or done."""
        return str(self._phases.current_state_value)

    @property
    def confirmed(self) -> bool:
        """True once the person has confirmed the plan."""
        return self.phase in ("execute", "help", "done") and bool(self.plan)

    @property
    def done(self) -> bool:
        return self.phase == "done"

    @property
    def unknown_steps(self) -> list[PlanStep]:
        """Steps no library skill covers (what COLADA must learn)."""
        return [s for s in self.plan if s.skill is None]

    def set_skills(self, skills: Mapping[str, str]) -> None:
        """Use another library (say, after a skill was learned) and match the plan again."""
        self.skills = dict(skills)
        kwargs = {} if self._threshold is None else {"threshold": self._threshold}
        self._grounder = PlanGrounder(self.domain, self.skills, **kwargs)
        self.plan = self._grounder.ground(self.intents) if self.intents else []

    # -- turns ---------------------------------------------------------------------------------

    def _say(self, utterances: list[Utterance]) -> list[Utterance]:
        now = self._clock() - self._t0
        stamped = [Utterance(u.speaker, u.text, u.kind, now) for u in utterances]
        self.transcript += stamped
        return stamped

    def _ask(self, *texts: str) -> list[Utterance]:
        out = [Utterance(ROBOT, t, INFO) for t in texts[:-1] if t]
        return [*out, Utterance(ROBOT, texts[-1], ASK), helpers.listening_cue()]

    def start(self) -> list[Utterance]:
        """The robot's opening turn."""
        if self.phase != "greet":
            raise DialogError(
                f"DialogManager.start: the dialog already started (phase {self.phase})"
            )
        self._phases.send("opened")
        return self._say(self._ask(self.domain.phrase("greet"), self.domain.phrase("ask_steps")))

    def hear(self, text: str) -> list[Utterance]:
        """Take one turn of the person; return the robot's replies."""
        opening = self.start() if self.phase == "greet" else []
        self.transcript.append(Utterance(USER, text, SPEECH, self._clock() - self._t0))
        return opening + self._reply(text)

    def _reply(self, text: str) -> list[Utterance]:
        phase = self.phase
        if phase in ("collect", "confirm", "clarify"):
            if self._asking is not None:
                return self._say(self._answer_candidate(text))
            if self._pending is not None:
                return self._say(self._answer_slot(text))
            return self._say(self._plan_turn(text))
        if phase == "help":
            return self._say(self._help_turn(text))
        if phase == "execute":
            reply = helpers.interpret_reply(text)
            self.last_reply = reply
            if reply == helpers.STOP:
                return self._say([Utterance(ROBOT, "Stopping.", INFO)])
            return self._say([Utterance(ROBOT, "I'm working on the plan now.", INFO)])
        return self._say([Utterance(ROBOT, "We're finished. Thank you!", INFO)])

    def _history(self) -> list[tuple[str, str]]:
        return [(u.speaker, u.text) for u in self.transcript if u.kind != "listening"][:-1]

    def _plan_turn(self, text: str) -> list[Utterance]:
        d = self.domain
        result = self.planner.interpret(text, self.intents, self._history())
        if result.act == PLAN:
            self.intents = list(result.steps)
            self.plan = self._grounder.ground(self.intents)
            if not self.intents:
                self._phases.send("emptied")
                return self._ask(d.phrase("empty_plan"), d.phrase("ask_steps"))
            return self._next_question()
        if result.act == CONFIRM and self.phase == "confirm":
            self._phases.send("confirmed")
            return [Utterance(ROBOT, d.phrase("confirmed"), INFO)]
        if result.act == REJECT and self.plan:
            return self._ask(d.phrase("ask_change"))
        if result.act == QUESTION and result.question:
            return self._ask(result.question)
        lead = d.phrase("off_topic") if result.act == OFF_TOPIC else d.phrase("not_understood")
        if self.phase == "confirm":
            return self._ask(lead, d.phrase("ask_confirm"))
        return self._ask(lead, d.phrase("ask_steps"))

    def _missing_slot(self) -> _PendingSlot | None:
        for i, step in enumerate(self.intents):
            for slot in self.domain.slots_for(step.domain_skill):
                if slot.name not in step.slots:
                    return _PendingSlot(i, slot)
        return None

    def _unsure_step(self) -> int | None:
        for i, step in enumerate(self.plan):
            if step.candidate is not None and (step.text, step.candidate) not in self._declined:
                return i
        return None

    def _next_question(self) -> list[Utterance]:
        """Ask about a step the robot is unsure of, then for the first missing specification,
        or read the plan back for confirmation."""
        self._asking = self._unsure_step()
        if self._asking is not None:
            step = self.plan[self._asking]
            assert step.candidate is not None
            self._phases.send("needs_info")
            return self._ask(
                f'When you said "{step.text}", do you mean {skill_words(step.candidate)}?'
            )
        self._pending = self._missing_slot()
        if self._pending is not None:
            self._phases.send("needs_info")
            return self._ask(self._pending.slot.question)
        self._phases.send("proposed")
        return self._ask(self.read_back(), self.domain.phrase("ask_confirm"))

    def _answer_candidate(self, text: str) -> list[Utterance]:
        """Yes: the step is the skill asked about. No (or anything else that changes nothing):
        it stays unknown, so the robot will ask to learn it, which is the safe default."""
        i = self._asking
        assert i is not None
        self._asking = None
        step = self.plan[i]
        assert step.candidate is not None
        reply = helpers.interpret_reply(text)
        if reply == helpers.YES:
            description = self.skills[step.candidate]
            if step.candidate in self.domain.skills:
                intent = StepIntent(description, step.candidate, dict(step.slots), step.text)
            else:
                intent = step_from_text(self.domain, description)
            self.intents[i] = intent
            self.plan = self._grounder.ground(self.intents)
            return self._next_question()
        if reply != helpers.NO:
            result = self.planner.interpret(text, self.intents, self._history())
            if result.act == PLAN and list(result.steps) != self.intents:
                return self._plan_turn(text)
        self._declined.add((step.text, step.candidate))
        return self._next_question()

    def _answer_slot(self, text: str) -> list[Utterance]:
        pending = self._pending
        assert pending is not None
        value, why = pending.slot.validator.parse(text)
        if value is None:
            # Perhaps the person changed the plan instead of answering ("skip the drilling").
            result = self.planner.interpret(text, self.intents, self._history())
            if result.act == PLAN and list(result.steps) != self.intents:
                self._pending = None
                self.intents = list(result.steps)
                self.plan = self._grounder.ground(self.intents)
                if not self.intents:
                    self._phases.send("emptied")
                    return self._ask(
                        self.domain.phrase("empty_plan"), self.domain.phrase("ask_steps")
                    )
                return self._next_question()
            return self._ask(f"Sorry, {why}.", pending.slot.question)
        step = self.intents[pending.step]
        self.intents[pending.step] = step.with_slots(**{pending.slot.name: value})
        self.plan = self._grounder.ground(self.intents)
        return self._next_question()

    def read_back(self) -> str:
        """The plan in words, with what the robot cannot do yet marked."""
        parts = []
        for i, step in enumerate(self.plan, 1):
            line = f"{i}. {step.text}"
            if step.slots:
                line += f" ({self._slot_words(step)})"
            if step.skill is None:
                line += " (I don't know how to do this yet)"
            parts.append(line)
        said = f"{self.domain.phrase('read_back')} " + "; ".join(parts) + "."
        unknown = [s.text for s in self.plan if s.skill is None]
        if unknown:
            # Named again in one sentence, so that a person skimming the list still hears them.
            names = (
                unknown[0] if len(unknown) == 1 else ", ".join(unknown[:-1]) + " and " + unknown[-1]
            )
            said += f" I don't know how to {names} yet; you can teach me."
        return said

    def _slot_words(self, step: PlanStep) -> str:
        """ "material steel, shape square, size 150 mm", in the order the domain asks them."""
        words = []
        for slot in self.domain.slots_for(step.domain_skill):
            if slot.name not in step.slots:
                continue
            value = step.slots[slot.name]
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            unit = slot.validator.unit if slot.validator.unit not in ("", "holes") else ""
            words.append(f"{slot.name.split('_')[0]} {value} {unit}".strip())
        return ", ".join(words)

    # -- execution and help (driven by an agent) -----------------------------------------------

    def ask_for_help(self, step: PlanStep | str, mode: str = "do", n: int = 5) -> list[Utterance]:
        """Ask the person to do `step` (mode "do") or to teach it by `n` demonstrations ("teach")."""
        if self.phase not in ("execute", "help"):
            raise DialogError(
                f"DialogManager.ask_for_help: no confirmed plan yet (phase {self.phase})"
            )
        text = step.text if isinstance(step, PlanStep) else str(step)
        if mode not in ("do", "teach"):
            raise DialogError(
                f"DialogManager.ask_for_help mode: expected 'do' or 'teach', got {mode!r}"
            )
        out = (
            helpers.ask_person_to_do(text)
            if mode == "do"
            else helpers.ask_for_demonstrations(text, n)
        )
        # An LLM backend may phrase the request itself (prompts/help_v1.txt).
        phrase = getattr(self.planner, "phrase_help", None)
        said = phrase(text, mode, n) if phrase is not None else None
        if said:
            out = [Utterance(ROBOT, said, ASK), helpers.listening_cue()]
        self._help_step = text
        self.last_reply = helpers.UNKNOWN
        self._phases.send("asked_for_help")
        return self._say(out)

    def say(self, utterances: list[Utterance]) -> list[Utterance]:
        """Speak builder output (demonstration prompts, progress, failures) into the transcript."""
        return self._say(list(utterances))

    def _help_turn(self, text: str) -> list[Utterance]:
        reply = helpers.interpret_reply(text)
        self.last_reply = reply
        if reply == helpers.UNKNOWN:
            return self._ask("Sorry, I didn't get that. Please say 'done', 'ready', 'yes' or 'no'.")
        if reply == helpers.REPEAT:
            return self._ask(f"I asked for help to {self._help_step}.")
        acks = {
            helpers.DONE: "Thank you!",
            helpers.READY: "Okay.",
            helpers.YES: "Thank you.",
            helpers.NO: "Okay, no problem.",
            helpers.SKIP: "Okay, I'll skip it.",
            helpers.STOP: "Stopping.",
        }
        return [Utterance(ROBOT, acks[reply], INFO)]

    def resume(self) -> None:
        """Back to executing the plan after a help dialog."""
        if self.phase == "help":
            self._phases.send("resumed")

    def finish(self, success: bool = True) -> list[Utterance]:
        """End the dialog with the domain's closing words (or an apology when it failed)."""
        if self.phase == "done":
            return []
        self._phases.send("finished")
        text = self.domain.phrase("done") if success else "I'm sorry, I couldn't finish the task."
        return self._say([Utterance(ROBOT, text, INFO)])
