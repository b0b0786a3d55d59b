"""`colada learn`: learn a new skill from demonstrations (a new adapter on the frozen base)."""

from __future__ import annotations

import argparse

from colada.commands._common import add_training, apply_threads, require_text


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("learn", help="learn a new skill from an episode file or a LeRobot dataset")
    p.add_argument("--library", required=True)
    p.add_argument("--skill", required=True, help="the new skill's name")
    p.add_argument("--description", help="what the skill does, in words (for dialog matching)")
    p.add_argument(
        "--data",
        required=True,
        help="episode file (COLADA or LIBERO HDF5) or a LeRobotDataset v3.0 folder",
    )
    p.add_argument("--replace", action="store_true", help="re-learn a skill that exists")
    add_training(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    require_text(args.skill, "--skill")
    description = (
        "" if args.description is None else require_text(args.description, "--description")
    )
    apply_threads(args)
    from colada.skills.build import learn_from_file

    lib, result = learn_from_file(
        args.library,
        args.skill,
        description,
        args.data,
        steps=args.steps,
        seed=args.seed,
        device=args.device,
        replace_existing=args.replace,
    )
    info = lib.info(args.skill)
    print(
        f"learned '{args.skill}' from {info.n_demos} demonstrations in {result.seconds:.1f} s "
        f"({result.steps} steps, final loss {result.final_loss:.4f}) -> {args.library}"
    )
    return 0
