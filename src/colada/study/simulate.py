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
files (`records_from_folder`), or from `fixture_record`, the seed's qualitative pattern (those
and the record checks are in records.py; the participant's behaviour and answers in
participant.py).
"""

from __future__ import annotations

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
from colada.study.participant import (
    DEFAULT_PARTICIPANT,
    ParticipantModel,
    opinion,
    questionnaire_answers,
    ranking_answers,
)
from colada.study.records import SessionRecords, fixture_records, validate_record
from colada.study.store import PHASES, EventStore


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
    model: ParticipantModel | Callable[[int], ParticipantModel] = DEFAULT_PARTICIPANT,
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
