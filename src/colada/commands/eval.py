"""`colada eval`: roll out a library's skills in a suite and report success rates."""

from __future__ import annotations

import argparse
from functools import partial
from pathlib import Path

from colada.commands._common import check_destination


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("eval", help="evaluate a library's skills in simulation")
    p.add_argument("--library", required=True)
    p.add_argument("--suite", required=True)
    p.add_argument("--skills", nargs="*", help="skills to evaluate (default: the library's skills in the suite)")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--workers", type=int, default=1, help="parallel worker processes")
    p.add_argument("--seed", type=int, default=0,
                   help="run seed; episodes start from layouts of the evaluation range, which no recording uses")
    p.add_argument("--max-steps", type=int, help="shorten each task's step limit")
    p.add_argument("--json", type=Path, help="write the results here")
    p.add_argument("--video", type=Path, help="save rollouts as MP4 (or GIF) in this folder")
    p.add_argument("--video-episodes", type=int, default=2, help="episodes per skill to save")
    p.add_argument("--no-record", action="store_true", help="do not store the success rates in the library")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from colada.bench.metrics import wilson_interval
    from colada.envs import EnvOptions, get_suite
    from colada.envs.rollout import evaluate
    from colada.errors import UnknownSkillError
    from colada.io import write_json_atomic
    from colada.skills.library import SkillLibrary, open_policy

    check_destination(args.json, "--json")
    check_destination(args.video, "--video", "folder")
    lib = SkillLibrary.open(args.library, device="cpu")
    suite = get_suite(args.suite)
    skills = args.skills or [s for s in lib.names if s in suite.task_names]
    for s in skills:
        if s not in lib:
            raise UnknownSkillError(f"{args.library}: no skill '{s}' (known: {', '.join(lib.names)})")
    if not skills:
        raise UnknownSkillError(f"{args.library}: none of its skills is a task of suite '{args.suite}'")
    options = EnvOptions(cameras=lib.cameras, image_size=getattr(lib.spec.config, "image_size", 128))
    result = evaluate(
        partial(open_policy, str(Path(args.library).resolve())), args.suite, skills, args.episodes, options,
        workers=args.workers, seed=args.seed, max_steps=args.max_steps, video_dir=args.video,
        video_episodes=args.video_episodes if args.video else None,
    )
    for r in result["skills"].values():
        r["ci95"] = list(wilson_interval(sum(r["successes"]), r["n"]))
    table = Table(title=f"{args.library} on {args.suite}: {args.episodes} unseen layouts per skill")
    for col in ("skill", "success", "95% CI (Wilson)", "± s.e.", "n", "mean steps"):
        table.add_column(col)
    for name, r in result["skills"].items():
        steps = sum(r["lengths"]) / max(1, len(r["lengths"]))
        lo, hi = r["ci95"]
        table.add_row(name, f"{r['success_rate']:.2f}", f"{lo:.2f}-{hi:.2f}", f"{r['stderr']:.2f}", str(r["n"]),
                      f"{steps:.0f}")
    console = Console()
    console.print(table)
    console.print(f"mean success {result['mean_success_rate']:.2f}")
    if not args.no_record:
        for name, r in result["skills"].items():
            lib.set_metrics(name, {"success_rate": r["success_rate"], "stderr": r["stderr"], "n": r["n"],
                                   "ci95": r["ci95"], "suite": args.suite})
    if args.json:
        write_json_atomic(args.json, result)
        console.print(f"results -> {args.json}")
    return 0
