"""`colada record`: scripted-expert demonstrations of one task into an episode file."""

from __future__ import annotations

import argparse

from colada.errors import ConfigError


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "record", help="record demonstrations of a task into an HDF5 episode file"
    )
    p.add_argument("--suite", required=True, help="suite name (see `colada suites`)")
    p.add_argument("--task", required=True, help="task name (see `colada suites SUITE`)")
    p.add_argument("--episodes", type=int, required=True, help="successful episodes to keep")
    p.add_argument("--out", required=True, help="output .hdf5 file")
    p.add_argument("--cameras", nargs="*", default=[], help="cameras to record (default: none)")
    p.add_argument("--size", type=int, default=128, help="image size in pixels (default 128)")
    p.add_argument("--seed", type=int, default=0, help="seed of the episodes (default 0)")
    p.add_argument("--noise", type=float, default=0.0, help="std of action noise (default 0)")
    p.add_argument("--max-attempts", type=int, default=None, help="episodes to try (default 2N+10)")
    p.add_argument("--no-object-state", action="store_true", help="state without object poses")
    p.add_argument("--no-goal", action="store_true", help="state without the goal position")
    p.add_argument(
        "--teleop",
        default="scripted",
        choices=["scripted"],
        help="demonstration source (scripted expert)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from colada.data.episodes import write_episodes
    from colada.envs.base import EnvOptions, check_cameras, get_suite
    from colada.envs.record import record_demos

    if args.episodes < 1:
        raise ConfigError(f"--episodes must be >= 1, got {args.episodes}")
    if not str(args.out).endswith((".hdf5", ".h5")):
        raise ConfigError(f"--out must name an .hdf5 file, got '{args.out}'")
    spec = get_suite(args.suite)
    spec.task(args.task)
    check_cameras(args.cameras, spec.cameras, f"suite '{args.suite}'")
    options = EnvOptions(
        cameras=tuple(args.cameras),
        image_size=args.size,
        object_state=not args.no_object_state,
        goal=not args.no_goal,
        seed=args.seed,
    )
    with Progress(
        TextColumn(f"recording {args.suite}/{args.task}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        transient=True,
    ) as bar:
        job = bar.add_task("record", total=args.episodes)
        demos = record_demos(
            args.suite,
            args.task,
            args.episodes,
            options,
            seed=args.seed,
            noise=args.noise,
            max_attempts=args.max_attempts,
            progress=lambda done, total: bar.update(job, completed=done),
        )
    path = write_episodes(args.out, demos)
    steps = sum(len(e) for e in demos.episodes)
    print(
        f"wrote {len(demos.episodes)} episodes ({steps} steps, state {demos.state_dim}, "
        f"cameras {demos.cameras or 'none'}) to {path}"
    )
    return 0
