"""`colada pretrain`: build a library from episode files or from a suite's tasks outside a fold."""

from __future__ import annotations

import argparse

from colada.commands._common import add_training, apply_threads, check_destination
from colada.errors import ConfigError


def _pair(text: str) -> tuple[str, str]:
    name, sep, path = text.partition("=")
    if not sep or not name or not path:
        raise argparse.ArgumentTypeError(f"expected NAME=FILE.hdf5, got '{text}'")
    return name, path


def add_parser(sub: argparse._SubParsersAction) -> None:
    from colada.policies.base import policy_kinds

    p = sub.add_parser("pretrain", help="pretrain a base policy and one adapter per skill")
    p.add_argument("--library", required=True, help="library folder to create")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument(
        "--data",
        type=_pair,
        action="append",
        metavar="NAME=FILE",
        help="a skill's episode file or LeRobot dataset folder (repeatable)",
    )
    src.add_argument(
        "--suite", help="record (or reuse cached) expert demonstrations of a suite's tasks"
    )
    p.add_argument("--fold", type=int, help="with --suite: leave this fold's tasks out (1-based)")
    p.add_argument("--demos", type=int, default=50, help="with --suite: demonstrations per task")
    p.add_argument("--policy", default="act-lora", choices=policy_kinds())
    p.add_argument("--preset", default="cpu", help="model size: cpu, libero or rlbench")
    p.add_argument(
        "--cameras", nargs="*", default=[], help="cameras the policy reads (default: state only)"
    )
    p.add_argument("--tasks", nargs="+", help="with --suite: pretrain on these tasks only")
    p.add_argument(
        "--noise",
        type=float,
        default=0.0,
        help="with --suite: DART action noise of the demonstrations",
    )
    p.add_argument(
        "--image-size", type=int, help="with --cameras: square image size (default: the preset's)"
    )
    p.add_argument(
        "--no-object-state",
        dest="object_state",
        action="store_false",
        help="with --suite: leave object poses out of the state (with --cameras: the robot sees only)",
    )
    p.add_argument(
        "--backbone",
        choices=["resnet18", "conv"],
        help="with --cameras: the image backbone (conv: a small CNN trained with the base)",
    )
    p.add_argument("--overwrite", action="store_true", help="replace an existing library folder")
    add_training(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    check_destination(args.library, "--library", "folder")
    apply_threads(args)
    from colada.skills.build import pretrain_from_files

    if args.data:
        names = [n for n, _ in args.data]
        if len(set(names)) != len(names):
            raise ConfigError("each --data NAME must be distinct")
        lib, result = pretrain_from_files(
            args.library,
            dict(args.data),
            kind=args.policy,
            preset=args.preset,
            cameras=tuple(args.cameras),
            image_size=args.image_size,
            backbone=args.backbone,
            steps=args.steps,
            seed=args.seed,
            device=args.device,
            overwrite=args.overwrite,
        )
    else:
        from colada.agents.pretraining import pretrain_suite

        lib, result = pretrain_suite(
            args.library,
            args.suite,
            fold=args.fold,
            tasks=args.tasks,
            demos=args.demos,
            kind=args.policy,
            preset=args.preset,
            cameras=tuple(args.cameras),
            image_size=args.image_size,
            object_state=args.object_state,
            backbone=args.backbone,
            noise=args.noise,
            steps=args.steps,
            seed=args.seed,
            device=args.device,
            overwrite=args.overwrite,
            command=args.command_line,
        )
    share = lib.parameter_share()
    print(
        f"pretrained {len(lib.names)} skills ({', '.join(lib.names)}) in {result.seconds:.1f} s, "
        f"final loss {result.final_loss:.4f}; adapter {share['share']:.2%} of base -> {args.library}"
    )
    return 0
