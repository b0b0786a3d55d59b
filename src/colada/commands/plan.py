"""`colada plan --domain D --text "..." [--json]`: one utterance -> ordered steps, matched to skills."""

from __future__ import annotations

import argparse
import json
import sys

from colada.commands._common import (
    add_llm_options,
    add_skill_options,
    dialog_parts_from,
    require_text,
)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "plan", help="turn one utterance into ordered steps matched to skills"
    )
    add_skill_options(p)
    p.add_argument("--text", required=True, help="what the person said")
    p.add_argument(
        "--json", action="store_true", help='print {"steps": [{"text", "skill", "similarity"}]}'
    )
    add_llm_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from colada.agents.planning import plan_utterance

    text = require_text(args.text, "--text")
    plan = plan_utterance(text, *dialog_parts_from(args))
    if plan.fallback:
        print(f"colada plan: warning: used the rules planner ({plan.fallback})", file=sys.stderr)
    if args.json:
        print(json.dumps(plan.to_json(), indent=2))
        return 0
    if not plan.steps:
        print(plan.question or "no steps found")
    for i, s in enumerate(plan.steps, 1):
        where = s.skill if s.skill is not None else "unknown skill"
        slots = "".join(f" {k}={v}" for k, v in s.slots.items())
        ask = f" (would ask: do you mean {s.candidate}?)" if s.candidate else ""
        print(f"{i}. {s.text} -> {where} ({s.similarity:.2f}){slots}{ask}")
    for m in plan.missing:
        print(f"missing for step {m['step'] + 1}: {m['slot']} ({m['question']})")
    return 0
