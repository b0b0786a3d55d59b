"""`colada robot check`: the bring-up checks on a Franka (or franky-sim) through the adapter."""

from __future__ import annotations

import argparse
import ipaddress


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("robot", help="the real robot: bring-up checks")
    sub = p.add_subparsers(dest="robot_command", metavar="ACTION", required=True)
    c = sub.add_parser(
        "check",
        help="drive the arm through homing, streaming, gripper, limits, a safety stop, reconnection",
    )
    c.add_argument("--host", help="the robot's address (default: the lab file's robot.ip)")
    c.add_argument(
        "--lab",
        help="lab configuration file (default: the shipped franky-sim file for a loopback host, "
        "else the shipped FR3 file)",
    )
    c.add_argument("--steps", type=int, default=30, help="joint targets to stream (default 30)")
    c.set_defaults(func=run_check)


def _default_lab(host: str | None):
    from colada.hardware import example_config_path, load_lab_config
    from colada.hardware.config import sim_config_path

    loopback = False
    if host is not None:
        try:
            loopback = ipaddress.ip_address(host).is_loopback
        except ValueError:
            loopback = host == "localhost"
    return load_lab_config(sim_config_path() if loopback else example_config_path())


def run_check(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from colada.errors import ConfigError
    from colada.hardware import load_lab_config
    from colada.hardware.check import run_robot_check

    if args.steps < 2:
        raise ConfigError(f"--steps must be >= 2, got {args.steps}")
    lab = load_lab_config(args.lab) if args.lab else _default_lab(args.host)
    report = run_robot_check(lab, args.host, stream_steps=args.steps)
    table = Table(title=f"robot check: {report.host} ({lab.name})")
    table.add_column("check")
    table.add_column("result")
    table.add_column("detail")
    for row in report.rows:
        table.add_row(row.name, "[green]pass[/green]" if row.ok else "[red]FAIL[/red]", row.detail)
    console = Console(width=160)
    console.print(table)
    figures = ", ".join(f"{k} {v:.4g}" for k, v in report.figures.items())
    console.print(f"figures: {figures}", soft_wrap=True)
    return 0 if report.ok else 1
