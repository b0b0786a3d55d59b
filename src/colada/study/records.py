"""Session timelines for the simulated study: the fields it needs from an agent's session record,
the seed's qualitative pattern as fixture records, and records read from a folder of JSON files.

A session timeline is an agent's session record (the `demo --json` object) plus its
`interruption_events`: `[{"t_start", "t_end", "kind": "ask"|"do-step"|"demonstrate", "text"?,
"skill"?}]`, times in seconds from session start.
"""

from __future__ import annotations

import json
import random
from collections.abc import Callable
from pathlib import Path
from typing import Any

from colada.errors import StudyError
from colada.study.store import INTERRUPTION_KINDS

SessionRecords = Callable[[str, int, int], dict[str, Any]]
_RECORD_KEYS = ("agent", "total_time_s", "task_time_s", "task_success", "interruption_events")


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
