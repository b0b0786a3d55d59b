"""Argument helpers shared by subcommands (parsing only)."""

from __future__ import annotations

import argparse


def add_device(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--device", default="auto", help="auto (CUDA when present), cpu or cuda[:N]")


def add_training(parser: argparse.ArgumentParser, steps: int | None = None) -> None:
    parser.add_argument("--steps", type=int, default=steps, help="optimizer steps (default: the preset's)")
    parser.add_argument("--seed", type=int, default=0, help="seed for data, training and evaluation")
    add_device(parser)
