"""A library's skills evaluated in a suite (`colada eval`): success with its Wilson interval,
recorded into the library's manifest beside each skill."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from colada.bench.metrics import wilson_interval
from colada.envs import EnvOptions, get_suite
from colada.envs.rollout import evaluate
from colada.errors import UnknownSkillError
from colada.skills.library import LibraryPolicies, SkillLibrary


def evaluate_library(
    library: str | Path,
    suite: str,
    skills: Sequence[str] | None = None,
    episodes: int = 20,
    *,
    workers: int = 1,
    seed: int = 0,
    max_steps: int | None = None,
    video_dir: Path | None = None,
    video_episodes: int | None = None,
    record: bool = True,
) -> dict[str, Any]:
    """`evaluate`'s result for `skills` (default: the library's skills that are tasks of the
    suite), each with `ci95`; with `record`, each skill's metrics are stored in the library."""
    lib = SkillLibrary.open(library, device="cpu")
    names = list(skills or [s for s in lib.names if s in get_suite(suite).task_names])
    for s in names:
        if s not in lib:
            raise UnknownSkillError(f"{library}: no skill '{s}' (known: {', '.join(lib.names)})")
    if not names:
        raise UnknownSkillError(f"{library}: none of its skills is a task of suite '{suite}'")
    options = EnvOptions(
        cameras=lib.cameras,
        image_size=getattr(lib.spec.config, "image_size", 128),
        object_state=lib.pretraining.get("object_state", True),  # as the base was trained
    )
    result = evaluate(
        LibraryPolicies(library),
        suite,
        names,
        episodes,
        options,
        workers=workers,
        seed=seed,
        max_steps=max_steps,
        video_dir=video_dir,
        video_episodes=video_episodes,
    )
    for r in result["skills"].values():
        r["ci95"] = list(wilson_interval(sum(r["successes"]), r["n"]))
    if record:
        for name, r in result["skills"].items():
            lib.set_metrics(
                name,
                {
                    "success_rate": r["success_rate"],
                    "stderr": r["stderr"],
                    "n": r["n"],
                    "ci95": r["ci95"],
                    "suite": suite,
                },
            )
    return result
