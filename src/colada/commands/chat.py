"""`colada chat`: talk with the robot in the terminal until the plan is confirmed.

Only the dialog runs here: the confirmed plan is printed, nothing is executed.
"""

from __future__ import annotations

import argparse
import json
import sys

from colada.commands.plan import add_llm_options, add_skill_options, build_dialog_parts


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "chat", help="talk with the robot (dialog only) until the plan is confirmed"
    )
    add_skill_options(p)
    add_llm_options(p)
    p.set_defaults(func=run)


def _show(utterances) -> None:
    for u in utterances:
        print(f"robot: {u.text}" if u.kind != "listening" else f"       [{u.text}]", flush=True)


def run(args: argparse.Namespace) -> int:
    from colada.dialog import DialogManager

    domain, planner, skills = build_dialog_parts(args)
    dm = DialogManager(domain, planner, skills)
    _show(dm.start())
    while dm.phase in ("collect", "clarify", "confirm"):
        try:
            text = input("you: ")
        except EOFError:
            print()
            return 0
        if text.strip().lower() in ("quit", "exit", "bye"):
            return 0
        _show(dm.hear(text))
        if getattr(planner, "last_error", ""):
            print(f"       (used the rules planner: {planner.last_error})", file=sys.stderr)
    print(json.dumps({"steps": [s.to_json() for s in dm.plan]}, indent=2), file=sys.stdout)
    print("(chat runs the dialog only; nothing was executed)")
    return 0
