"""`colada bench`: the five-fold continual-learning benchmark (ACT-LoRA, ACT, GMM-LoRA)."""

from __future__ import annotations

import argparse

from colada.commands._common import check_destination


def add_parser(sub: argparse._SubParsersAction) -> None:
    from colada.bench.presets import PRESETS
    from colada.policies.base import policy_kinds

    p = sub.add_parser("bench", help="run (or resume) the continual-learning benchmark on a suite")
    p.add_argument("--suite", required=True, help="mw-rlb15, mw-goal10, cw10 or kitchen")
    p.add_argument(
        "--preset",
        default="quick",
        choices=sorted(PRESETS),
        help="standard: every fold, state, 20 rollouts, <= 60 min on a 2-core CPU; quick: fold 1, "
        "<= 20 min; kitchen: standard for the kitchen suite (DART pretraining demos); quick-vision: quick seeing through two cameras; paper: the seed's protocol "
        "with images (GPU); tiny: a seconds-long smoke test",
    )
    p.add_argument(
        "--demos", type=int, metavar="N", help="demonstrations per pretraining task (preset's)"
    )
    p.add_argument(
        "--regimes",
        type=int,
        nargs="+",
        metavar="N",
        help="demonstrations per new skill, one regime each (preset's)",
    )
    p.add_argument("--rollouts", type=int, metavar="N", help="rollouts per skill and evaluation")
    p.add_argument(
        "--folds", type=int, nargs="+", metavar="K", help="run these folds only (1-based)"
    )
    p.add_argument(
        "--control",
        help="the suite's action space where it has several (kitchen: joint, the default, or ee)",
    )
    p.add_argument(
        "--no-goal",
        action="store_true",
        help="no goal position in the state (Meta-World's target: a place the cameras may not "
        "show); the preset's otherwise",
    )
    p.add_argument(
        "--policies",
        nargs="+",
        default=["act-lora", "act", "gmm-lora"],
        choices=policy_kinds(),
    )
    p.add_argument("--out", help="output folder (default: bench-<suite>-<preset>); rerun to resume")
    p.add_argument(
        "--workers", type=int, default=0, help="cells run side by side (default: one per core)"
    )
    p.add_argument(
        "--threads",
        type=int,
        default=0,
        help="torch threads per cell (default: its share of the cores)",
    )
    p.add_argument(
        "--ray", metavar="ADDRESS", help="run cells on a Ray cluster ('local' starts one here)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from colada.bench import get_preset, run_bench
    from colada.bench.presets import with_overrides
    from colada.bench.tables import summary_table

    console = Console(stderr=True)
    from colada.envs.base import get_suite

    get_suite(args.suite)  # an unknown suite fails before the output folder is made
    preset = with_overrides(
        get_preset(args.preset, args.suite),
        demos=args.demos,
        regimes=None if args.regimes is None else tuple(args.regimes),
        rollouts=args.rollouts,
        control=args.control,
        folds=None if args.folds is None else tuple(args.folds),
        goal=False if args.no_goal else None,
    )
    out = args.out or f"bench-{args.suite}-{args.preset}"
    check_destination(out, "--out", "folder")
    res = run_bench(
        args.suite,
        preset,
        out,
        policies=args.policies,
        workers=args.workers,
        threads=args.threads,
        ray_address=args.ray,
        status=lambda msg: console.log(msg),
    )
    print(summary_table(res))
    for name, p in res["policies"].items():
        f = p["forgetting"]
        print(f"{name}: forgetting {100 * f['mean']:+.2f} points")
    print(
        f"-> {out}/results.json, tables.md, success.png, forgetting.png "
        f"({res['run']['seconds_this_invocation']:.0f} s)"
    )
    return 0
