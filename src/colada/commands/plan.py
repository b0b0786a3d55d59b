"""`colada plan --domain D --text "..." [--json]`: one utterance -> ordered steps, matched to skills."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from colada.commands._common import require_text
from colada.errors import ConfigError


def add_llm_options(parser: argparse.ArgumentParser) -> None:
    """--llm and the OpenAI-compatible server's URL, model, key and failure policy."""
    parser.add_argument(
        "--llm", default="rules", choices=("rules", "openai"), help="planner backend"
    )
    parser.add_argument("--llm-url", help="OpenAI-compatible API root (default: $OPENAI_BASE_URL)")
    parser.add_argument("--llm-model", help="model name (default: $OPENAI_MODEL)")
    parser.add_argument("--llm-key", help="API key (default: $OPENAI_API_KEY)")
    parser.add_argument("--llm-timeout", type=float, default=30.0, help="seconds per request")
    parser.add_argument(
        "--llm-retries", type=int, default=3, help="retries on 429, 5xx, timeouts, bad tool calls"
    )
    parser.add_argument(
        "--llm-fallback",
        default="rules",
        choices=("rules", "error"),
        help="when the server fails: use the rules planner, or stop with an error",
    )


def add_skill_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--domain", default="kitchen", help="kitchen, machine_shop, or a domain .yaml file"
    )
    parser.add_argument(
        "--library", type=Path, help="a skill library folder: match against its skills"
    )
    parser.add_argument(
        "--skills",
        type=Path,
        help="JSON file {name: description} of the robot's skills (default: all the domain's skills)",
    )
    parser.add_argument(
        "--without",
        action="append",
        default=[],
        metavar="SKILL",
        help="leave a skill out of the robot's skills (repeatable)",
    )


def build_dialog_parts(args: argparse.Namespace):
    """(domain, planner, skills) from the parsed options shared by `plan` and `chat`."""
    from colada.dialog import load_domain, make_planner

    domain = load_domain(args.domain)
    config = None
    if args.llm == "openai":
        from colada.dialog.llm import LLMConfig

        config = LLMConfig.from_env(
            args.llm_url,
            args.llm_model,
            args.llm_key,
            timeout_s=args.llm_timeout,
            max_retries=args.llm_retries,
            fallback=args.llm_fallback,
        )
    if args.library is not None and args.skills is not None:
        raise ConfigError("give --library or --skills, not both")
    if args.library is not None:
        from colada.skills.library import SkillLibrary

        skills = SkillLibrary.open(args.library, device="cpu").descriptions()
    elif args.skills is not None:
        try:
            skills = json.loads(args.skills.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as e:
            raise ConfigError(
                f"{args.skills}: expected a JSON object of skill name -> description ({e})"
            ) from e
        if not isinstance(skills, dict) or not all(isinstance(v, str) for v in skills.values()):
            raise ConfigError(f"{args.skills}: expected a JSON object of skill name -> description")
    else:
        skills = domain.descriptions()
    for name in args.without:
        skills.pop(name, None)
    return domain, make_planner(args.llm, domain, config), skills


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
    from colada.dialog import PlanGrounder
    from colada.dialog.plan import PLAN

    text = require_text(args.text, "--text")
    domain, planner, skills = build_dialog_parts(args)
    result = planner.interpret(text, [])
    if getattr(planner, "last_error", ""):
        print(
            f"colada plan: warning: used the rules planner ({planner.last_error})", file=sys.stderr
        )
    steps = PlanGrounder(domain, skills).ground(result.steps if result.act == PLAN else [])
    missing = [
        {"step": i, "slot": slot.name, "question": slot.question}
        for i, step in enumerate(steps)
        for slot in domain.slots_for(step.domain_skill)
        if slot.name not in step.slots
    ]
    if args.json:
        out = {"domain": domain.name, "steps": [s.to_json() for s in steps], "missing": missing}
        if result.question:
            out["question"] = result.question
        print(json.dumps(out, indent=2))
        return 0
    if not steps:
        print(result.question or "no steps found")
    for i, s in enumerate(steps, 1):
        where = s.skill if s.skill is not None else "unknown skill"
        slots = "".join(f" {k}={v}" for k, v in s.slots.items())
        ask = f" (would ask: do you mean {s.candidate}?)" if s.candidate else ""
        print(f"{i}. {s.text} -> {where} ({s.similarity:.2f}){slots}{ask}")
    for m in missing:
        print(f"missing for step {m['step'] + 1}: {m['slot']} ({m['question']})")
    return 0
