"""Argument helpers shared by subcommands: parsing, and the checks every command makes first."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from colada.errors import ConfigError


def add_device(parser: argparse.ArgumentParser, threads: int = 0) -> None:
    parser.add_argument(
        "--device", default="auto", help="auto (CUDA when present), cpu or cuda[:N]"
    )
    parser.add_argument(
        "--threads",
        type=int,
        default=threads,
        help="CPU threads for torch (0: torch's default)"
        + (f"; default {threads}" if threads else ""),
    )


def apply_threads(args: argparse.Namespace) -> None:
    """Set torch's intra-op threads from --threads (0 leaves torch's default)."""
    n = getattr(args, "threads", 0)
    if n:
        import torch

        torch.set_num_threads(n)


def add_training(parser: argparse.ArgumentParser, steps: int | None = None) -> None:
    parser.add_argument(
        "--steps", type=int, default=steps, help="optimizer steps (default: the preset's)"
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="seed for data, training and evaluation"
    )
    add_device(parser)


def _nearest_existing(path: Path) -> Path:
    for p in (path, *path.parents):
        if p.exists():
            return p
    return Path(".")


def check_destination(
    path: str | os.PathLike[str] | None, option: str, kind: str = "file"
) -> Path | None:
    """Refuse a destination that cannot be written, before any work starts.

    `kind` is "file" (the path must not be a folder) or "folder" (it must not be a file). The
    nearest existing ancestor must be a writable folder: a path under a file, or in a read-only
    folder, is one line of error (ConfigError) instead of a traceback after minutes of work.
    """
    if path is None:
        return None
    p = Path(path)
    if not str(path).strip():
        raise ConfigError(f"{option}: empty path")
    if kind == "file" and p.is_dir():
        raise ConfigError(f"{option} {p}: is a folder, expected a file path")
    if kind == "folder" and p.exists() and not p.is_dir():
        raise ConfigError(f"{option} {p}: is a file, expected a folder")
    base = _nearest_existing(p if kind == "folder" else p.parent)
    if not base.is_dir():
        raise ConfigError(f"{option} {p}: {base} is a file, so nothing can be written under it")
    target = p if p.exists() else base
    if not os.access(target, os.W_OK | (os.X_OK if target.is_dir() else 0)):
        raise ConfigError(f"{option} {p}: {target} is not writable")
    return p


def require_text(text: str | None, option: str) -> str:
    """Empty or whitespace-only text is bad input; returns it stripped."""
    if text is None or not text.strip():
        raise ConfigError(f'{option}: empty text, expected words (e.g. {option} "make a sandwich")')
    return text.strip()


def add_llm_options(parser: argparse.ArgumentParser) -> None:
    """--llm and the OpenAI-compatible server's URL, model, key and failure policy."""
    parser.add_argument(
        "--llm", default="rules", choices=("rules", "openai"), help="planner backend"
    )
    parser.add_argument("--llm-url", help="OpenAI-compatible API root (default: $OPENAI_BASE_URL)")
    parser.add_argument("--llm-model", help="model name (default: $OPENAI_MODEL)")
    parser.add_argument("--llm-key", help="API key (default: $OPENAI_API_KEY)")
    parser.add_argument("--llm-timeout", type=float, default=30.0, help="seconds per request")
    parser.add_argument(
        "--llm-retries", type=int, default=3, help="retries on 429, 5xx, timeouts, bad tool calls"
    )
    parser.add_argument(
        "--llm-fallback",
        default="rules",
        choices=("rules", "error"),
        help="when the server fails: use the rules planner, or stop with an error",
    )


def add_skill_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--domain", default="kitchen", help="kitchen, machine_shop, or a domain .yaml file"
    )
    parser.add_argument(
        "--library", type=Path, help="a skill library folder: match against its skills"
    )
    parser.add_argument(
        "--skills",
        type=Path,
        help="JSON file {name: description} of the robot's skills (default: all the domain's skills)",
    )
    parser.add_argument(
        "--without",
        action="append",
        default=[],
        metavar="SKILL",
        help="leave a skill out of the robot's skills (repeatable)",
    )


def dialog_parts_from(args: argparse.Namespace):
    """(domain, planner, robot's skills) from the options of `add_skill_options` and
    `add_llm_options` (`colada plan`, `colada chat --dialog-only`)."""
    from colada.agents.planning import dialog_parts

    config = None
    if args.llm == "openai":
        from colada.dialog.llm import LLMConfig

        config = LLMConfig.from_env(
            args.llm_url,
            args.llm_model,
            args.llm_key,
            timeout_s=args.llm_timeout,
            max_retries=args.llm_retries,
            fallback=args.llm_fallback,
        )
    return dialog_parts(
        args.domain,
        args.llm,
        config,
        library=args.library,
        skills_file=args.skills,
        without=args.without,
    )


@contextmanager
def progress_bar(label: str, total: int | None = None) -> Iterator[Callable[[int, int], None]]:
    """A transient rich bar; yields `update(done, total)` for a part's `progress=` callback."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), transient=True
    ) as bar:
        job = bar.add_task(label, total=total)
        yield lambda done, total: bar.update(job, completed=done, total=total)
