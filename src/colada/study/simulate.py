"""A simulated study: simulated participants driven through agent session timelines over HTTP.

A session timeline is an agent's session record (the `demo --json` object) plus its
`interruption_events`: `[{"t_start", "t_end", "kind": "ask"|"do-step"|"demonstrate", "text"?,
"skill"?}]`, times in seconds from session start. The initial dialog is what remains of the
total time after the task time and the interruptions, and comes first.

The simulator plays the agent (posting start, task_start, interruptions, resolve, end) and
the participant (focus/blur, emails at a typing speed, answers after a latency, breaks,
questionnaires) as real HTTP requests against a running app whose store reads a `SimClock`,
so two hours of study replay in seconds. Records come from any callable
`(agent, phase, participant_index) -> record` (e.g. the real agents' `run_session`), from JSON
files (`records_from_folder`), or from `fixture_record`, the seed's qualitative pattern.
"""

from __future__ import annotations

import json
import random
import secrets
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx

from colada.errors import StudyError
from colada.study.client import AgentLink
from colada.study.metrics import merge_intervals, subtract_intervals
from colada.study.questionnaires import (
    DESCRIPTORS,
    GODSPEED,
    NEGATIVE_DESCRIPTORS,
    TLX_KEYS,
    TLX_PAIRS,
)
from colada.study.store import INTERRUPTION_KINDS, PHASES, EventStore

SessionRecords = Callable[[str, int, int], dict[str, Any]]
_RECORD_KEYS = ("agent", "total_time_s", "task_time_s", "task_success", "interruption_events")


class SimClock:
    """A settable clock shared by the simulator and the app's store (thread-safe)."""

    def __init__(self, start: float = 1_700_000_000.0):
        self._t = start
        self._lock = threading.Lock()

    def __call__(self) -> float:
        with self._lock:
            return self._t

    def set(self, t: float) -> None:
        with self._lock:
            self._t = max(self._t, t)  # time never runs backwards


@dataclass(frozen=True)
class ParticipantModel:
    """How a simulated participant behaves on the distraction task."""

    typing_wpm: float = 35.0
    words_per_email: int = 60
    answer_latency_s: float = 8.0
    walk_back_s: float = 10.0
    break_every_s: float = 1500.0  # mean time on task between breaks
    break_s: float = 60.0
    noise: float = 0.6  # spread of questionnaire answers

    def __post_init__(self) -> None:
        if self.typing_wpm <= 0 or self.words_per_email <= 0:
            raise StudyError("ParticipantModel: typing_wpm and words_per_email must be > 0")
        if (
            min(self.answer_latency_s, self.walk_back_s, self.break_s, self.noise) < 0
            or self.break_every_s <= 0
        ):
            raise StudyError("ParticipantModel: latencies, break lengths and noise must be >= 0")


def validate_record(record: dict[str, Any], where: str = "session record") -> None:
    """Check the fields the simulator needs; raises StudyError naming the field."""
    for key in _RECORD_KEYS:
        if key not in record:
            raise StudyError(f"{where}: missing field {key!r}")
    total, task = record["total_time_s"], record["task_time_s"]
    if not (
        isinstance(total, int | float) and isinstance(task, int | float) and 0 <= task <= total
    ):
        raise StudyError(
            f"{where}: expected 0 <= task_time_s <= total_time_s, got {task!r}, {total!r}"
        )
    for i, ev in enumerate(record["interruption_events"]):
        kind, a, b = ev.get("kind"), ev.get("t_start"), ev.get("t_end")
        if kind not in INTERRUPTION_KINDS:
            raise StudyError(
                f"{where}: interruption_events[{i}].kind is {kind!r}, expected one of {INTERRUPTION_KINDS}"
            )
        if not (isinstance(a, int | float) and isinstance(b, int | float) and 0 <= a < b <= total):
            raise StudyError(
                f"{where}: interruption_events[{i}] needs 0 <= t_start < t_end <= total_time_s"
            )


def fixture_record(agent: str, phase: int, index: int = 0, seed: int = 0) -> dict[str, Any]:
    """A session record with the seed's qualitative pattern, jittered per participant.

    COLADA: phase one asks for a demonstration and one step done by the person (2
    interruptions, long total time); phase two runs alone. Inverse semantics asks the person
    to do the unknown step in both phases. Inarticulate never asks and fails that step.
    """
    rng = random.Random(f"fixture:{seed}:{agent}:{phase}:{index}")

    def j(x: float, spread: float = 0.08) -> float:
        return round(x * (1 + rng.uniform(-spread, spread)), 1)

    dialog = j(50.0, 0.2)
    steps = [
        ("pick up bread", "robot"),
        ("spread butter", "robot"),
        ("place lettuce", None),
        ("place bread on top", "robot"),
    ]
    if agent == "colada" and phase == 1:
        demo, do_step, task = j(850.0), j(290.0), j(1035.0)
        t1 = dialog + j(250.0)
        t2 = t1 + demo + j(200.0)
        events = [
            {
                "t_start": t1,
                "t_end": t1 + demo,
                "kind": "demonstrate",
                "skill": "place lettuce",
                "text": "I don't know how to place the lettuce. Could you teleoperate me to show me how?",
            },
            {
                "t_start": t2,
                "t_end": t2 + do_step,
                "kind": "do-step",
                "skill": "place lettuce",
                "text": "Could you place the lettuce for me this time while I learn?",
            },
        ]
        outcome, success = "human", True
    elif agent == "colada":
        events, task, outcome, success = [], j(1035.0), "robot", True
    elif agent == "inverse-semantics":
        help_s, task = j(140.0 if phase == 1 else 85.0, 0.15), j(750.0)
        t1 = dialog + j(300.0)
        events = [
            {
                "t_start": t1,
                "t_end": t1 + help_s,
                "kind": "do-step",
                "skill": "place lettuce",
                "text": "I can't place the lettuce. Could you do that step for me?",
            }
        ]
        outcome, success = "human", True
    else:
        events, task, outcome, success = (
            [],
            j(410.0 if phase == 1 else 377.0, 0.12),
            "failed",
            False,
        )
    help_total = sum(e["t_end"] - e["t_start"] for e in events)
    total = round(dialog + task + help_total, 1)
    return {
        "agent": agent,
        "domain": "kitchen",
        "plan": [s for s, _ in steps],
        "unknown_skills": ["place lettuce"] if not (agent == "colada" and phase == 2) else [],
        "learned_skills": ["place lettuce"] if agent == "colada" and phase == 1 else [],
        "interruptions": len(events),
        "total_time_s": total,
        "task_time_s": task,
        "task_success": success,
        "steps": [
            {"skill": s, "outcome": o or outcome, "success": (o or outcome) != "failed"}
            for s, o in steps
        ],
        "transcript": [
            {"speaker": "robot", "text": "What would you like me to make?", "t": 0.0},
            {"speaker": "user", "text": "A lettuce sandwich, please.", "t": round(dialog / 2, 1)},
        ],
        "interruption_events": events,
    }


def fixture_records(seed: int = 0) -> SessionRecords:
    """`fixture_record` as a `SessionRecords` callable."""
    return lambda agent, phase, index: fixture_record(agent, phase, index, seed)


def records_from_folder(folder: str | Path) -> SessionRecords:
    """Records from `<folder>/<agent>_phase<N>.json`: one record, or a list used per participant."""
    folder = Path(folder)
    cache: dict[tuple[str, int], list[dict[str, Any]]] = {}

    def get(agent: str, phase: int, index: int) -> dict[str, Any]:
        if (agent, phase) not in cache:
            path = folder / f"{agent}_phase{phase}.json"
            if not path.is_file():
                raise StudyError(f"{path}: missing session record for {agent}, phase {phase}")
            try:
                data = json.loads(path.read_text())
            except json.JSONDecodeError as e:
                raise StudyError(f"{path}: not JSON ({e.msg} at line {e.lineno})") from e
            cache[(agent, phase)] = data if isinstance(data, list) else [data]
        options = cache[(agent, phase)]
        return options[index % len(options)]

    return get


# -- the participant's mind --------------------------------------------------------------------
def opinion(record: dict[str, Any]) -> float:
    """How well a session went for the participant, in about -1..+1.

    Success matters most; being asked (knowing the robot knows what it cannot do) helps; time
    spent helping costs.
    """
    total = float(record["total_time_s"]) or 1.0
    burden = sum(e["t_end"] - e["t_start"] for e in record["interruption_events"]) / total
    asked = 1.0 if record["interruption_events"] or record.get("learned_skills") else 0.0
    return (0.7 if record["task_success"] else -0.8) + 0.25 * asked - 0.5 * burden


def questionnaire_answers(
    u: float, burden: float, rng: random.Random, noise: float
) -> dict[str, dict[str, Any]]:
    """NASA-TLX, SUS and Godspeed responses of a participant whose opinion is `u`."""

    def likert(mean: float) -> int:
        return int(min(5, max(1, round(mean + rng.gauss(0, noise)))))

    def rating(mean: float) -> float:
        return float(min(100, max(0, 5 * round((mean + rng.gauss(0, 12 * noise)) / 5))))

    tlx: dict[str, Any] = {
        "mental": rating(45 - 15 * u + 30 * burden),
        "physical": rating(20 + 60 * burden),
        "temporal": rating(40 + 20 * burden),
        "performance": rating(35 - 20 * u),
        "effort": rating(40 - 10 * u + 40 * burden),
        "frustration": rating(30 - 25 * u),
    }
    # Pairwise choices from a noisy ordering of the ratings: a consistent tournament.
    order = {k: tlx[k] + rng.gauss(0, 10) for k in TLX_KEYS}
    tlx["pairs"] = {f"{a}|{b}": (a if order[a] >= order[b] else b) for a, b in TLX_PAIRS}
    sus = {f"q{i}": likert(3 + 1.6 * u if i % 2 else 3 - 1.6 * u) for i in range(1, 11)}
    godspeed = {
        f"{name}_{i + 1}": likert(3 + 1.2 * u + (0.3 if name == "likeability" else 0.0))
        for name, items in GODSPEED
        for i in range(len(items))
    }
    return {"nasa_tlx": tlx, "sus": sus, "godspeed": godspeed}


def ranking_answers(opinions: dict[str, float], rng: random.Random) -> dict[str, dict[str, int]]:
    """Rank the agents on each descriptor by noisy opinion (best first; reversed for negatives)."""
    out = {}
    for d in DESCRIPTORS:
        noisy = {a: u + rng.gauss(0, 0.25) for a, u in opinions.items()}
        best_first = sorted(noisy, key=noisy.get, reverse=d not in NEGATIVE_DESCRIPTORS)  # type: ignore[arg-type]
        out[d] = {a: r + 1 for r, a in enumerate(best_first)}
    return out


# -- the timeline ------------------------------------------------------------------------------
@dataclass(order=True)
class _Action:
    t: float
    order: int
    kind: str = field(compare=False)
    args: dict[str, Any] = field(compare=False, default_factory=dict)


class _Page:
    """The participant's page: one sequenced stream of POSTs."""

    def __init__(self, client: httpx.Client, token: str):
        self.client, self.headers, self.seq = client, {"Authorization": f"Bearer {token}"}, 0

    def post(self, url: str, body: dict[str, Any]) -> dict[str, Any]:
        self.seq += 1
        payload = {"seq": self.seq, "nonce": secrets.token_hex(12), **body}
        r = self.client.post(url, json=payload, headers=self.headers)
        if r.status_code != 200:
            raise StudyError(f"POST {url} answered {r.status_code}: {r.text[:200]}")
        return r.json()


@dataclass
class _Writer:
    """Email-writing progress that carries across interruptions and sessions."""

    model: ParticipantModel
    rng: random.Random
    progress_s: float = 0.0
    sent: int = 0
    need_s: float = 0.0
    words: int = 0

    def new_email(self) -> None:
        self.words = max(
            5, int(self.rng.gauss(self.model.words_per_email, 0.25 * self.model.words_per_email))
        )
        self.need_s = 60.0 * self.words / self.model.typing_wpm
        self.progress_s = 0.0

    def sends_during(self, a: float, b: float) -> list[tuple[float, int]]:
        """Send times (and word counts) of emails finished while writing from a to b."""
        out, t = [], a
        while t < b:
            left = self.need_s - self.progress_s
            if t + left <= b:
                t += left
                out.append((t, self.words))
                self.sent += 1
                self.new_email()
            else:
                self.progress_s += b - t
                t = b
        return out


def session_actions(
    record: dict[str, Any], model: ParticipantModel, writer: _Writer, rng: random.Random
) -> list[_Action]:
    """The session's agent and participant actions, times relative to session start."""
    total, task = float(record["total_time_s"]), float(record["task_time_s"])
    events = sorted(record["interruption_events"], key=lambda e: e["t_start"])
    help_total = sum(e["t_end"] - e["t_start"] for e in events)
    task_start = max(0.0, total - task - help_total)
    acts = [_Action(0.0, 0, "agent_start"), _Action(task_start, 1, "agent_task_start")]
    away: list[tuple[float, float]] = [(0.0, task_start)]  # at the robot for the opening dialog
    for i, e in enumerate(events):
        t_answer = min(e["t_start"] + model.answer_latency_s, e["t_end"] - 1e-3)
        acts += [
            _Action(e["t_start"], 2, "agent_interrupt", {"i": i, "event": e}),
            _Action(e["t_start"] + min(1.0, t_answer - e["t_start"]) / 2, 3, "shown", {"i": i}),
            _Action(t_answer, 4, "answer", {"i": i}),
            _Action(t_answer + 1e-3, 5, "agent_read", {"i": i}),
            _Action(e["t_end"], 6, "agent_resolve", {"i": i}),
        ]
        if e["kind"] != "ask":  # the person leaves the desk to help the robot
            away.append((t_answer, min(total, e["t_end"] + model.walk_back_s)))
    away = merge_intervals(away)
    present = subtract_intervals((0.0, total), away)
    breaks: list[tuple[float, float]] = []
    for a, b in present:
        t = a + rng.expovariate(1.0 / model.break_every_s)
        while t + model.break_s < b:
            breaks.append((t, t + model.break_s))
            t += model.break_s + rng.expovariate(1.0 / model.break_every_s)
    for a, b in away:
        acts += [_Action(a, 7, "blur"), _Action(b, 8, "focus")] if b > a else []
    for a, b in breaks:
        acts += [_Action(a, 7, "break_start"), _Action(b, 8, "break_end")]
    for a, b in subtract_intervals((0.0, total), away + breaks):
        for t, words in writer.sends_during(a, b):
            acts.append(_Action(t, 9, "email", {"words": words}))
    acts.append(_Action(total, 10, "agent_end"))
    return sorted(acts)


def _email_text(words: int, rng: random.Random) -> tuple[str, str]:
    vocab = (
        "please",
        "meeting",
        "thanks",
        "schedule",
        "update",
        "team",
        "next",
        "week",
        "details",
        "kind",
        "regards",
        "today",
        "order",
        "question",
        "help",
        "review",
    )
    subject = " ".join(rng.choice(vocab) for _ in range(3))
    body = " ".join(rng.choice(vocab) for _ in range(max(1, words - 3)))
    return subject, body


@dataclass
class SimulatedStudyResult:
    """What the simulation posted: participants, sessions and counts per event type."""

    participants: list[str]
    sessions: list[dict[str, Any]]
    posted: dict[str, int]


def simulate_study(
    base_url: str,
    researcher_token: str,
    clock: SimClock,
    n_participants: int = 8,
    records: SessionRecords | None = None,
    model: ParticipantModel | Callable[[int], ParticipantModel] = ParticipantModel(),
    seed: int = 0,
    gap_s: float = 180.0,
) -> SimulatedStudyResult:
    """Run every participant through both phases and all three agents, in the counterbalanced
    order the server gave that participant; the ranking names robots by their labels."""
    if n_participants < 1:
        raise StudyError(f"n_participants is {n_participants}, expected >= 1")
    records = records or fixture_records(seed)
    posted: dict[str, int] = {}
    pids: list[str] = []
    sessions_out: list[dict[str, Any]] = []
    admin = {"Authorization": f"Bearer {researcher_token}"}
    with httpx.Client(base_url=base_url, timeout=30.0) as client:
        for index in range(n_participants):
            rng = random.Random(f"participant:{seed}:{index}")
            m = model(index) if callable(model) else model
            r = client.post("/admin/participants", headers=admin)
            if r.status_code != 200:
                raise StudyError(
                    f"POST /admin/participants answered {r.status_code}: {r.text[:200]}"
                )
            pid, token = r.json()["pid"], r.json()["token"]
            order, labels = r.json()["agent_order"], r.json()["labels"]
            pids.append(pid)
            page = _Page(client, token)
            writer = _Writer(m, rng)
            writer.new_email()
            bias = rng.gauss(0, 0.2)
            clock.set(clock() + gap_s)
            page.post(
                "/api/me/events", {"type": "load", "client_t": 0.0, "data": {"focused": False}}
            )
            for phase in PHASES:
                opinions: dict[str, float] = {}
                for agent in order:
                    record = records(agent, phase, index)
                    validate_record(
                        record, f"record for {agent}, phase {phase}, participant {index}"
                    )
                    r = client.post(
                        "/admin/sessions",
                        headers=admin,
                        json={"pid": pid, "agent": agent, "phase": phase},
                    )
                    if r.status_code != 200:
                        raise StudyError(
                            f"POST /admin/sessions answered {r.status_code}: {r.text[:200]}"
                        )
                    sid, agent_token = r.json()["sid"], r.json()["agent_token"]
                    robot = AgentLink(base_url, sid, agent_token, client=client)
                    t0 = clock() + gap_s
                    _run_session(
                        page,
                        robot,
                        record,
                        session_actions(record, m, writer, rng),
                        clock,
                        t0,
                        rng,
                        posted,
                    )
                    u = opinion(record) + bias
                    opinions[agent] = u
                    total = float(record["total_time_s"]) or 1.0
                    burden = (
                        sum(e["t_end"] - e["t_start"] for e in record["interruption_events"])
                        / total
                    )
                    for instrument, responses in questionnaire_answers(
                        u, burden, rng, m.noise
                    ).items():
                        clock.set(clock() + 30.0)
                        page.post(
                            "/api/me/questionnaires",
                            {"instrument": instrument, "sid": sid, "responses": responses},
                        )
                        posted["questionnaire"] = posted.get("questionnaire", 0) + 1
                    sessions_out.append({"pid": pid, "sid": sid, "agent": agent, "phase": phase})
                if phase == 2:
                    clock.set(clock() + 60.0)
                    page.post(
                        "/api/me/questionnaires",
                        {
                            "instrument": "ranking",
                            "phase": phase,
                            "responses": ranking_answers(
                                {labels[a]: u for a, u in opinions.items()}, rng
                            ),
                        },
                    )
                    posted["ranking"] = posted.get("ranking", 0) + 1
    return SimulatedStudyResult(pids, sessions_out, posted)


def _run_session(
    page: _Page,
    robot: AgentLink,
    record: dict[str, Any],
    actions: list[_Action],
    clock: SimClock,
    t0: float,
    rng: random.Random,
    posted: dict[str, int],
) -> None:
    iids: dict[int, str] = {}
    prompt_index = 0
    for act in actions:
        clock.set(t0 + act.t)
        client_t = 1000.0 * (t0 + act.t - 1_600_000_000.0)  # a page's monotonic ms clock
        k = act.kind
        if k == "agent_start":
            robot.start()
        elif k == "agent_task_start":
            robot.task_start()
        elif k == "agent_interrupt":
            e = act.args["event"]
            text = e.get("text") or f"Could you help me with {e.get('skill') or 'this step'}?"
            iids[act.args["i"]] = robot.interrupt(e["kind"], text, e.get("skill"))
        elif k == "shown":
            page.post(
                "/api/me/events",
                {
                    "type": "interruption_shown",
                    "client_t": client_t,
                    "data": {"iid": iids[act.args["i"]]},
                },
            )
        elif k == "answer":
            page.post(
                f"/api/me/interruptions/{iids[act.args['i']]}/answer",
                {"text": "Sure, I will help.", "client_t": client_t},
            )
        elif k == "agent_read":
            status = robot.status(iids[act.args["i"]])
            if status["status"] != "answered":
                raise StudyError(
                    f"interruption {iids[act.args['i']]}: agent read {status['status']!r}, expected 'answered'"
                )
        elif k == "agent_resolve":
            robot.resolve(iids[act.args["i"]])
        elif k == "agent_end":
            robot.end(record)
        elif k == "email":
            subject, body = _email_text(act.args["words"], rng)
            page.post(
                "/api/me/events",
                {
                    "type": "email_sent",
                    "client_t": client_t,
                    "data": {"prompt_id": f"sim-{prompt_index}", "subject": subject, "body": body},
                },
            )
            prompt_index += 1
        else:
            page.post("/api/me/events", {"type": k, "client_t": client_t})
        posted[k] = posted.get(k, 0) + 1


def simulate_into(
    db: str | Path,
    n_participants: int = 16,
    records: SessionRecords | None = None,
    seed: int = 0,
) -> tuple[EventStore, SimulatedStudyResult]:
    """Serve a fresh study database on loopback and run the simulated study against it."""
    from colada.study.app import create_app
    from colada.study.server import serve_in_thread

    if Path(db).exists():
        raise StudyError(f"{db}: already exists; a simulated study writes a new database only")
    clock = SimClock()
    store = EventStore(db, clock=clock)
    token = secrets.token_urlsafe(24)
    with serve_in_thread(create_app(store, token)) as url:
        result = simulate_study(url, token, clock, n_participants, records, seed=seed)
    return store, result
