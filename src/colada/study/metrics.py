"""The seed's objective distraction-task metrics, computed from the event store.

Per participant, agent and phase (one session):
- interruptions: the robot's requests for help in the session;
- total_time: session end - session start (the whole execution, dialog and help included);
- task_time: the time the robot works on its own = (end - task start) minus the time spent
  on interruptions (request posted -> robot resolves it);
- completed emails / words: emails the participant sent while the robot worked on its own
  (task windows), normalized by all emails (words) that participant sent in the study;
- interface_ratio: percent of total time the task page had focus and the participant was not
  on a break (from focus/blur, visibility and break events).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from typing import Any

from colada.study.store import EventStore

Interval = tuple[float, float]

_ON = {"focus", "visible", "break_end"}
_OFF = {"blur", "hidden", "break_start"}


@dataclass(frozen=True)
class SessionMetrics:
    """Objective metrics of one participant x agent x phase session."""

    pid: str
    sid: str
    agent: str
    phase: int
    interruptions: int
    completed_emails: int
    words: int
    normalized_completed_emails: float
    normalized_words: float
    total_time: float
    task_time: float
    interface_ratio: float

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def merge_intervals(intervals: Iterable[Interval]) -> list[Interval]:
    """Sorted, non-overlapping union of intervals (empty ones dropped)."""
    out: list[Interval] = []
    for a, b in sorted(i for i in intervals if i[1] > i[0]):
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


def subtract_intervals(window: Interval, holes: Iterable[Interval]) -> list[Interval]:
    """The parts of `window` not covered by `holes`."""
    pieces, start = [], window[0]
    for a, b in merge_intervals(holes):
        if b <= start or a >= window[1]:
            continue
        if a > start:
            pieces.append((start, a))
        start = max(start, b)
    if start < window[1]:
        pieces.append((start, window[1]))
    return pieces


def _length(intervals: Iterable[Interval]) -> float:
    return sum(b - a for a, b in intervals)


def _inside(t: float, intervals: list[Interval]) -> bool:
    return any(a <= t < b for a, b in intervals)


def on_interface_intervals(events: list[dict[str, Any]]) -> list[Interval]:
    """Intervals during which the page had focus and no break was running.

    `events`: one participant's events, any order. Focus and visibility are one signal (the
    page is in front of the participant); a break overrides it until it ends.
    """
    focused, on_break, since = False, False, None
    out: list[Interval] = []
    for e in sorted(events, key=lambda e: (e["server_t"], e["id"])):
        kind, t = e["type"], e["server_t"]
        was_on = focused and not on_break
        if kind == "load":
            focused = bool(json.loads(e["data"]).get("focused", False))
        elif kind in ("focus", "visible"):
            focused = True
        elif kind in ("blur", "hidden"):
            focused = False
        elif kind == "break_start":
            on_break = True
        elif kind == "break_end":
            on_break = False
        elif kind == "finish":
            focused = False
        else:
            continue
        now_on = focused and not on_break
        if now_on and not was_on:
            since = t
        elif was_on and not now_on and since is not None:
            out.append((since, t))
            since = None
    if since is not None:
        out.append((since, float("inf")))
    return out


def session_metrics(store: EventStore) -> tuple[list[SessionMetrics], list[str]]:
    """Metrics of every complete session, and a note for each session left out."""
    sessions = store.rows("sessions")
    events = store.rows("events")
    interruptions = store.rows("interruptions")
    by_pid: dict[str, list[dict[str, Any]]] = {}
    for e in events:
        if e["source"] == "participant":
            by_pid.setdefault(e["pid"], []).append(e)
    notes: list[str] = []
    raw: list[dict[str, Any]] = []
    for s in sessions:
        if s["started_t"] is None or s["ended_t"] is None:
            notes.append(
                f"session {s['sid']} ({s['pid']}, {s['agent']}, phase {s['phase']}) is incomplete; left out"
            )
            continue
        start, end = float(s["started_t"]), float(s["ended_t"])
        task_start = float(s["task_started_t"] if s["task_started_t"] is not None else start)
        help_windows = [
            (float(i["created_t"]), float(i["resolved_t"] if i["resolved_t"] is not None else end))
            for i in interruptions
            if i["sid"] == s["sid"]
        ]
        task_windows = subtract_intervals((task_start, end), help_windows)
        mine = by_pid.get(s["pid"], [])
        sent = [
            e for e in mine if e["type"] == "email_sent" and _inside(e["server_t"], task_windows)
        ]
        on = merge_intervals((max(a, start), min(b, end)) for a, b in on_interface_intervals(mine))
        total = end - start
        raw.append(
            {
                "pid": s["pid"],
                "sid": s["sid"],
                "agent": s["agent"],
                "phase": int(s["phase"]),
                "interruptions": len(help_windows),
                "completed_emails": len(sent),
                "words": sum(int(json.loads(e["data"])["words"]) for e in sent),
                "total_time": total,
                "task_time": _length(task_windows),
                "interface_ratio": 100.0 * _length(on) / total if total > 0 else 0.0,
            }
        )
    totals: dict[str, tuple[int, int]] = {}
    for pid, mine in by_pid.items():
        sent = [e for e in mine if e["type"] == "email_sent"]
        totals[pid] = (len(sent), sum(int(json.loads(e["data"])["words"]) for e in sent))
    out = []
    for r in raw:
        n_emails, n_words = totals.get(r["pid"], (0, 0))
        out.append(
            SessionMetrics(
                **r,
                normalized_completed_emails=r["completed_emails"] / n_emails if n_emails else 0.0,
                normalized_words=r["words"] / n_words if n_words else 0.0,
            )
        )
    return out, notes
