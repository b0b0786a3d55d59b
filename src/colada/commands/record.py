"""`colada record`: scripted-expert demonstrations of one task into an episode file."""

from __future__ import annotations

import argparse

from colada.commands._common import check_destination, progress_bar
from colada.errors import ConfigError


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "record",
        help="record demonstrations of a task into an HDF5 episode file or a LeRobot dataset",
    )
    p.add_argument("--suite", required=True, help="suite name (see `colada suites`)")
    p.add_argument("--task", required=True, help="task name (see `colada suites SUITE`)")
    p.add_argument("--episodes", type=int, required=True, help="successful episodes to keep")
    p.add_argument(
        "--out", required=True, help="output .hdf5 file (--format lerobot: a dataset folder)"
    )
    p.add_argument(
        "--format",
        default="hdf5",
        choices=["hdf5", "lerobot"],
        help="hdf5 (COLADA's episode file, the default) or lerobot (a LeRobotDataset v3.0 folder)",
    )
    p.add_argument("--cameras", nargs="*", default=[], help="cameras to record (default: none)")
    p.add_argument("--size", type=int, default=128, help="image size in pixels (default 128)")
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        help="run seed (default 0): episodes start from layouts of the recording range, never an evaluation one",
    )
    p.add_argument("--noise", type=float, default=0.0, help="std of action noise (default 0)")
    p.add_argument("--max-attempts", type=int, default=None, help="episodes to try (default 2N+10)")
    p.add_argument("--no-object-state", action="store_true", help="state without object poses")
    p.add_argument("--no-goal", action="store_true", help="state without the goal position")
    p.add_argument(
        "--teleop",
        default="scripted",
        choices=["scripted", "keyboard", "spacemouse"],
        help="demonstration source: the scripted expert, or a person at the keyboard or a SpaceMouse",
    )
    p.add_argument(
        "--lab", help="lab configuration file (SpaceMouse settings) for --teleop spacemouse"
    )
    p.add_argument(
        "--hz", type=float, default=10.0, help="control rate under teleoperation (default 10)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:

    from colada.data.formats import write_episode_file
    from colada.envs.base import EnvOptions, check_cameras, get_suite
    from colada.envs.record import record_demos

    if args.episodes < 1:
        raise ConfigError(f"--episodes must be >= 1, got {args.episodes}")
    if args.format == "hdf5" and not str(args.out).endswith((".hdf5", ".h5")):
        raise ConfigError(f"--out must name an .hdf5 file, got '{args.out}'")
    if args.format == "lerobot" and str(args.out).endswith((".hdf5", ".h5")):
        raise ConfigError(
            f"--format lerobot writes a dataset folder, --out names an HDF5 file '{args.out}'"
        )
    check_destination(args.out, "--out", "folder" if args.format == "lerobot" else "file")
    if args.format == "lerobot":
        from colada.data.lerobot import check_replaceable

        check_replaceable(args.out)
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
    if args.teleop != "scripted":
        return _record_teleop(args, spec, options)
    with progress_bar(f"recording {args.suite}/{args.task}", args.episodes) as progress:
        demos = record_demos(
            args.suite,
            args.task,
            args.episodes,
            options,
            seed=args.seed,
            noise=args.noise,
            max_attempts=args.max_attempts,
            progress=progress,
        )
    with progress_bar("encoding video frames") as progress:
        path = write_episode_file(args.out, demos, args.format, overwrite=True, progress=progress)
    steps = sum(len(e) for e in demos.episodes)
    print(
        f"wrote {len(demos.episodes)} episodes ({steps} steps, state {demos.state_dim}, "
        f"cameras {demos.cameras or 'none'}) to {path}"
    )
    return 0


def _teleoperator(args: argparse.Namespace):
    if args.teleop == "keyboard":
        from colada.teleop import KeyboardTeleop

        return KeyboardTeleop()
    if not args.lab:
        raise ConfigError(
            "--teleop spacemouse needs --lab FILE (the lab configuration with its SpaceMouse settings)"
        )
    from colada.hardware import load_lab_config, open_spacemouse_teleop

    return open_spacemouse_teleop(load_lab_config(args.lab).spacemouse)


def _record_teleop(args: argparse.Namespace, spec, options) -> int:
    from colada.data.formats import write_episode_file
    from colada.hardware.rate import RateController
    from colada.teleop.record import record_teleop_file

    task = spec.task(args.task)
    teleop = _teleoperator(args)
    print(
        f"teleoperate '{task.description}': {args.episodes} successful takes (space: clutch, g: gripper)"
    )
    data = record_teleop_file(
        args.suite,
        args.task,
        teleop,
        args.episodes,
        options,
        seed=args.seed,
        hz=args.hz,
        tick=RateController(args.hz).sleep,
        max_attempts=args.max_attempts,
        source=args.teleop,
        on_take=lambda kept, ok: print(
            f"take {'kept' if ok else 'failed, again'} ({kept}/{args.episodes})"
        ),
    )
    path = write_episode_file(args.out, data, args.format, overwrite=True)
    print(f"wrote {len(data.episodes)} teleoperated episodes to {path}")
    return 0
