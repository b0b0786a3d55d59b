"""Argument helpers shared by subcommands (parsing only)."""

from __future__ import annotations

import argparse


def add_device(parser: argparse.ArgumentParser, threads: int = 0) -> None:
    parser.add_argument("--device", default="auto", help="auto (CUDA when present), cpu or cuda[:N]")
    parser.add_argument("--threads", type=int, default=threads,
                        help="CPU threads for torch (0: torch's default)" + (f"; default {threads}" if threads else ""))


def apply_threads(args: argparse.Namespace) -> None:
    """Set torch's intra-op threads from --threads (0 leaves torch's default)."""
    n = getattr(args, "threads", 0)
    if n:
        import torch

        torch.set_num_threads(n)


def add_training(parser: argparse.ArgumentParser, steps: int | None = None) -> None:
    parser.add_argument("--steps", type=int, default=steps, help="optimizer steps (default: the preset's)")
    parser.add_argument("--seed", type=int, default=0, help="seed for data, training and evaluation")
    add_device(parser)
