"""The `colada` command: parse arguments, call the parts, print. No logic lives here.

Each subcommand is a module in `colada.commands` with `add_parser(subparsers)`; the parser it
adds sets `func`, called with the parsed namespace. Errors derived from `ColadaError` print one
line and exit with status 2.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import shlex
import sys

from colada import __version__
from colada.errors import ColadaError

COMMANDS = (
    "demo",
    "chat",
    "plan",
    "record",
    "export",
    "pretrain",
    "learn",
    "eval",
    "bench",
    "library",
    "suites",
    "transcribe",
    "study",
    "robot",
)


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (the usage block is one `--help` away)."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="colada", description="Continual robot skill and task learning via dialogue."
    )
    parser.add_argument("--version", action="version", version=f"colada {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:  # a command module that is missing or renamed fails here, loudly
        importlib.import_module(f"colada.commands.{name}").add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    # Warnings that the commands also print (safety stops, ...) go to logs only when asked for.
    if not os.environ.get("COLADA_LOG"):
        logging.getLogger("colada").addHandler(logging.NullHandler())
        logging.getLogger("colada").propagate = False
    else:
        logging.basicConfig(level=os.environ["COLADA_LOG"].upper())
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or a one-line argument error
        return int(e.code or 0)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    # The command line as typed, for what a command records about how it made something.
    args.command_line = shlex.join(["colada", *(sys.argv[1:] if argv is None else argv)])
    try:
        return int(args.func(args) or 0)
    except ColadaError as e:
        print(f"colada {args.command}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # the file system or the network said no: one line, not a traceback
        where = f"{e.filename}: " if e.filename else ""
        print(f"colada {args.command}: error: {where}{e.strerror or e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"colada {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
