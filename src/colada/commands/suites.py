"""`colada suites [S] [--json]`: the suites, or one suite's tasks with descriptions."""

from __future__ import annotations

import argparse
import json


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "suites", help="list task suites, or a suite's tasks with their descriptions"
    )
    p.add_argument("suite", nargs="?", help="a suite name (default: list all suites)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)


def _fold_of(spec, task: str) -> int | None:
    for k, fold in enumerate(spec.folds, start=1):
        if task in fold:
            return k
    return None


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from colada.envs.base import get_suite, list_suites

    console = Console()
    if args.suite is None:
        suites = list_suites()
        rows = [
            {
                "name": s.name,
                "tasks": len(s.tasks),
                "folds": len(s.folds),
                "cameras": list(s.cameras),
                "description": s.description,
            }
            for s in suites
        ]
        if args.json:
            print(json.dumps({"suites": rows}, indent=2))
            return 0
        table = Table(title="suites")
        for col in ("name", "tasks", "folds", "description"):
            table.add_column(col)
        for r in rows:
            table.add_row(r["name"], str(r["tasks"]), str(r["folds"]), r["description"])
        console.print(table)
        return 0

    spec = get_suite(args.suite)
    tasks = [
        {
            "name": t.name,
            "skill": t.name,
            "description": t.description,
            "fold": _fold_of(spec, t.name),
            "max_steps": t.max_steps,
        }
        for t in spec.tasks
    ]
    if args.json:
        out = {
            "suite": spec.name,
            "description": spec.description,
            "folds": [list(f) for f in spec.folds],
            "cameras": list(spec.cameras),
            "tasks": tasks,
        }
        print(json.dumps(out, indent=2))
        return 0
    table = Table(title=f"{spec.name}: {spec.description}")
    for col in ("task", "fold", "max steps", "description"):
        table.add_column(col)
    for t in tasks:
        fold = "-" if t["fold"] is None else str(t["fold"])
        table.add_row(t["name"], fold, str(t["max_steps"]), t["description"])
    console.print(table)
    if spec.cameras:
        console.print(f"cameras: {', '.join(spec.cameras)}")
    return 0
