"""`colada eval`: roll out a library's skills in a suite and report success rates."""

from __future__ import annotations

import argparse
from pathlib import Path

from colada.commands._common import check_destination


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("eval", help="evaluate a library's skills in simulation")
    p.add_argument("--library", required=True)
    p.add_argument("--suite", required=True)
    p.add_argument(
        "--skills",
        nargs="*",
        help="skills to evaluate (default: the library's skills in the suite)",
    )
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--workers", type=int, default=1, help="parallel worker processes")
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        help="run seed; episodes start from layouts of the evaluation range, which no recording uses",
    )
    p.add_argument("--max-steps", type=int, help="shorten each task's step limit")
    p.add_argument("--json", type=Path, help="write the results here")
    p.add_argument("--video", type=Path, help="save rollouts as MP4 (or GIF) in this folder")
    p.add_argument("--video-episodes", type=int, default=2, help="episodes per skill to save")
    p.add_argument(
        "--no-record", action="store_true", help="do not store the success rates in the library"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from colada.bench.evaluation import evaluate_library
    from colada.io import write_json_atomic

    check_destination(args.json, "--json")
    check_destination(args.video, "--video", "folder")
    result = evaluate_library(
        args.library,
        args.suite,
        args.skills,
        args.episodes,
        workers=args.workers,
        seed=args.seed,
        max_steps=args.max_steps,
        video_dir=args.video,
        video_episodes=args.video_episodes if args.video else None,
        record=not args.no_record,
    )
    table = Table(title=f"{args.library} on {args.suite}: {args.episodes} unseen layouts per skill")
    for col in ("skill", "success", "95% CI (Wilson)", "± s.e.", "n", "mean steps"):
        table.add_column(col)
    for name, r in result["skills"].items():
        steps = sum(r["lengths"]) / max(1, len(r["lengths"]))
        lo, hi = r["ci95"]
        table.add_row(
            name,
            f"{r['success_rate']:.2f}",
            f"{lo:.2f}-{hi:.2f}",
            f"{r['stderr']:.2f}",
            str(r["n"]),
            f"{steps:.0f}",
        )
    console = Console()
    console.print(table)
    console.print(f"mean success {result['mean_success_rate']:.2f}")
    if args.json:
        write_json_atomic(args.json, result)
        console.print(f"results -> {args.json}")
    return 0
