"""`colada demo`: the main job. A whole session in the simulated kitchen, offline."""

from __future__ import annotations

import argparse
from pathlib import Path

from colada.commands._common import add_device, apply_threads, check_destination


def add_parser(sub: argparse._SubParsersAction) -> None:
    from colada.agents.scenarios import DEFAULT_SCENARIO, SCENARIOS

    p = sub.add_parser("demo", help="run a whole session with a simulated user (the main job)")
    p.add_argument("--domain", default="kitchen", choices=["kitchen"], help="the simulated domain")
    p.add_argument(
        "--agent", default="colada", choices=["colada", "inverse-semantics", "inarticulate"]
    )
    p.add_argument("--scenario", default=DEFAULT_SCENARIO, choices=sorted(SCENARIOS))
    p.add_argument("--llm", default="rules", choices=["rules", "openai"], help="planner backend")
    p.add_argument(
        "--fresh", action="store_true", help="forget what the agent learned in earlier sessions"
    )
    p.add_argument("--demos", type=int, default=5, help="demonstrations COLADA asks for")
    p.add_argument(
        "--learn-steps", type=int, help="training steps for a new skill (default: the recipe's)"
    )
    p.add_argument(
        "--pretrain-steps",
        type=int,
        help="training steps for the first run's pretraining (default: the demo's, 12000; "
        "8000 with --vision)",
    )
    p.add_argument(
        "--pretrain-demos",
        type=int,
        help="demonstrations per skill for pretraining (default: the demo's, 100)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", type=Path, help="write the session record here")
    p.add_argument(
        "--video",
        type=Path,
        help="save the robot's execution as a video (MP4 or GIF); with --vision, "
        "what its three cameras saw",
    )
    p.add_argument(
        "--vision",
        action="store_true",
        help="the robot sees through its front, top and wrist cameras and its own joints only (no object "
        "poses); the first run pretrains its own library with a CNN that learns to see",
    )
    p.add_argument(
        "--cache", type=Path, help="cache folder (default: $COLADA_CACHE or ~/.cache/colada)"
    )
    p.add_argument("--quiet", action="store_true", help="print only the summary")
    # torch's default (every core): a cpu-recipe training step (batch 128) takes 42 ms on two
    # threads and 92 ms on one. On a machine busy with other work, --threads 1 avoids OpenMP
    # spin-waiting against it.
    add_device(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from colada.agents.demo import DemoOptions, run_demo
    from colada.io import write_json_atomic

    check_destination(args.json, "--json")
    check_destination(args.video, "--video")
    check_destination(args.cache, "--cache", "folder")
    console = Console(highlight=False)
    apply_threads(args)
    options = DemoOptions(
        agent=args.agent,
        scenario=args.scenario,
        planner=args.llm,
        fresh=args.fresh,
        seed=args.seed,
        demos=args.demos,
        learn_steps=args.learn_steps,
        pretrain_steps=args.pretrain_steps,
        pretrain_demos=args.pretrain_demos,
        device=args.device,
        video=args.video,
        cache=args.cache,
        vision=args.vision,
    )

    def say(u) -> None:
        if args.quiet or u.kind == "listening":
            if not args.quiet and u.kind == "listening":
                console.print("          [dim]🎤 listening…[/dim]")
            return
        who = (
            "[bold cyan]robot[/bold cyan]"
            if u.speaker == "robot"
            else "[bold green] you [/bold green]"
        )
        console.print(f"[dim]{u.t:7.1f}s[/dim] {who}  {u.text}")

    record = run_demo(
        options,
        on_say=say,
        status=None if args.quiet else (lambda m: console.print(f"[yellow]• {m}[/yellow]")),
    )
    data = record.to_json()
    table = Table(title=f"{args.agent} · {args.scenario} · phase {record.phase}")
    for col in ("step", "skill", "known", "done by", "success"):
        table.add_column(col)
    for i, s in enumerate(record.steps, 1):
        table.add_row(
            str(i), s.skill, "yes" if s.known else "no", s.outcome, "✔" if s.success else "✘"
        )
    console.print(table)
    console.print(
        f"task success: {'yes' if record.task_success else 'no'} · interruptions: {record.interruptions} · "
        f"total time {record.total_time_s:.0f} s · task time {record.task_time_s:.0f} s"
        + (f" · learned: {', '.join(record.learned_skills)}" if record.learned_skills else "")
    )
    if args.json:
        write_json_atomic(args.json, data)
        console.print(f"session record -> {args.json}")
    if args.video and "video" in record.learning:
        console.print(f"video -> {record.learning['video']}")
    return 0
