"""The objective metrics on a hand-built timeline, every number worked out by hand."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from colada.study.analysis import analyze
from colada.study.metrics import session_metrics
from colada.study.simulate import SimClock
from colada.study.store import EventStore

_nonce = (f"nonce-{i:06d}" for i in itertools.count())


def test_metrics_of_one_hand_built_session(tmp_path: Path) -> None:
    clock = SimClock(start=0.0)
    store = EventStore(tmp_path / "hand.sqlite", clock=clock)
    pid, _ = store.create_participant()
    sid, _, _ = store.create_session(pid, "colada", 1)
    other, _, _ = store.create_session(pid, "inarticulate", 1)  # never started: left out
    seq = {"p": 0, "a": 0}

    def at(t: float) -> None:
        clock.set(t)

    def page(t: float, kind: str, **data: object) -> None:
        at(t)
        seq["p"] += 1
        store.record_participant_event(pid, seq["p"], next(_nonce), kind, dict(data), t * 1000)

    def agent(t: float, kind: str) -> None:
        at(t)
        seq["a"] += 1
        store.record_agent_event(sid, seq["a"], next(_nonce), kind, {})

    agent(0, "start")
    page(0, "load", focused=False)  # at the robot for the opening dialog
    page(50, "focus")
    agent(50, "task_start")
    page(80, "email_sent", prompt_id="a", words=10)  # robot alone: counts
    at(100)
    seq["a"] += 1
    iid = store.add_interruption(sid, seq["a"], next(_nonce), "do-step", "Help?", None)["iid"]
    page(110, "blur")  # gone to help
    page(200, "email_sent", prompt_id="b", words=7)  # during the interruption: does not count
    at(300)
    seq["a"] += 1
    store.resolve_interruption(sid, iid, seq["a"], next(_nonce))
    page(320, "focus")
    page(500, "break_start")
    page(560, "break_end")
    page(700, "email_sent", prompt_id="c", words=5)  # counts
    agent(1000, "end")
    page(1100, "email_sent", prompt_id="d", words=8)  # after the session: total only

    metrics, notes = session_metrics(store)
    (m,) = metrics
    assert notes == [f"session {other} ({pid}, inarticulate, phase 1) is incomplete; left out"]
    assert m.interruptions == 1
    assert m.total_time == 1000
    assert m.task_time == 950 - 200  # from task start, minus the interruption 100 -> 300
    assert m.completed_emails == 2 and m.words == 15
    assert m.normalized_completed_emails == pytest.approx(2 / 4)
    assert m.normalized_words == pytest.approx(15 / 30)
    # On the interface: 50-110, 320-500, 560-1000 = 60 + 180 + 440 of 1000 s.
    assert m.interface_ratio == pytest.approx(68.0)
    result = analyze(store)
    assert result.summary[1]["colada"]["interface_ratio"].mean == pytest.approx(68.0)
    assert result.summary[1]["inarticulate"]["total_time"].n == 0
    assert result.tests == []  # one participant: nothing to pair
