"""`colada library ls|show|rm DIR`: inspect and edit a skill library."""

from __future__ import annotations

import argparse
import json

from rich.console import Console
from rich.table import Table


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("library", help="list, show or remove skills of a library")
    lsub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    ls = lsub.add_parser("ls", help="list the skills")
    ls.add_argument("library")
    ls.add_argument("--json", action="store_true", help="print JSON")
    show = lsub.add_parser("show", help="show the manifest (or one skill)")
    show.add_argument("library")
    show.add_argument("skill", nargs="?")
    rm = lsub.add_parser("rm", help="remove a skill")
    rm.add_argument("library")
    rm.add_argument("skill")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from colada.skills import SkillLibrary

    lib = SkillLibrary.open(args.library, device="cpu")
    if args.action == "ls":
        if args.json:
            print(json.dumps([s.to_json() for s in lib.skills], indent=2))
            return 0
        share = lib.parameter_share()
        table = Table(
            title=f"{args.library}: {lib.spec.kind}, {len(lib.names)} skills, adapter {share['share']:.1%} of base"
        )
        for col in ("skill", "description", "demos", "pretrained", "created", "success"):
            table.add_column(col)
        for s in lib.skills:
            sr = s.metrics.get("success_rate")
            table.add_row(
                s.name,
                s.description,
                str(s.n_demos),
                "yes" if s.pretrained else "no",
                s.created,
                "" if sr is None else f"{sr:.2f}",
            )
        Console().print(table)
    elif args.action == "show":
        print(json.dumps(lib.info(args.skill).to_json() if args.skill else lib.manifest, indent=2))
    elif args.action == "rm":
        lib.remove(args.skill)
        print(f"removed '{args.skill}' from {args.library}")
    return 0
