"""Building a library from a suite: record (or reuse cached) expert demonstrations of the tasks
outside a fold (`envs.record.demonstrations`, which the benchmark uses too), then pretrain.
Used by `colada pretrain --suite` and `colada demo`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

from colada.envs import EnvOptions, get_suite
from colada.envs.record import demonstrations
from colada.errors import ConfigError
from colada.skills.build import image_overrides, policy_spec, state_overrides, train_config
from colada.skills.library import SkillLibrary
from colada.train.trainer import Progress, TrainResult

Status = Callable[[str], None]


def suite_tasks(
    suite: str, fold: int | None = None, tasks: Sequence[str] | None = None
) -> list[str]:
    """The tasks to pretrain on: `tasks`, or every task of the suite outside `fold`."""
    spec = get_suite(suite)
    if tasks:
        for t in tasks:
            spec.task(t)
        return list(tasks)
    held_out = set(spec.fold(fold)) if fold is not None else set()
    return [t for t in spec.task_names if t not in held_out]


def pretrain_suite(
    library: str | Path,
    suite: str,
    *,
    fold: int | None = None,
    tasks: Sequence[str] | None = None,
    demos: int = 50,
    kind: str = "act-lora",
    preset: str = "cpu",
    cameras: tuple[str, ...] = (),
    image_size: int | None = None,
    object_state: bool = True,
    object_tokens: bool = True,
    backbone: str | None = None,
    steps: int | None = None,
    seed: int = 0,
    noise: float = 0.0,
    device: str = "auto",
    overwrite: bool = False,
    progress: bool | Progress = True,
    status: Status | None = None,
    demo_cache: Path | None = None,
    command: str | None = None,
) -> tuple[SkillLibrary, TrainResult]:
    """A new library pretrained on a suite's tasks (all, or those outside `fold`).

    `object_state=False` leaves the suite's object poses out of the state (proprioception only;
    with `cameras`, the policy sees the objects only in its images); with it, `object_tokens`
    gives each object block of the suite's state (`SuiteSpec.state_objects`) its own token in
    policies that can (`state_overrides`). `backbone` names an image
    backbone (`policies.backbone.BACKBONES`); "conv" trains with the base. The manifest's
    `base.pretraining` records where the episodes came from, the seed, and `command` (the
    command line that built the library, when a command did)."""
    if demos < 1:
        raise ConfigError(f"--demos must be >= 1, got {demos}")
    spec_suite = get_suite(suite)
    names = suite_tasks(suite, fold, tasks)
    if not names:
        raise ConfigError(f"suite '{suite}' has no tasks left to pretrain on")
    size = image_size or (96 if preset == "cpu" else 128)
    # Image size only shapes recordings with cameras; keep state-only recordings on one cache key.
    options = EnvOptions(cameras=tuple(cameras), image_size=size) if cameras else EnvOptions()
    options = replace(options, object_state=object_state)
    skills = {}
    for task in names:
        if status:
            status(f"demonstrations of {task}: {demos}")
        skills[task] = (
            spec_suite.task(task).description,
            demonstrations(
                suite, task, demos, options, seed=seed, noise=noise, demo_cache=demo_cache
            ),
        )
    first = next(iter(skills.values()))[1][0]
    spec = policy_spec(
        kind,
        preset,
        first.obs["state"].shape[1],
        first.actions.shape[1],
        cameras=tuple(cameras),
        **image_overrides(tuple(cameras), size, backbone),
        **state_overrides(kind, spec_suite.state_objects if object_state and object_tokens else ()),
    )
    lib = SkillLibrary.create(library, spec, device=device, overwrite=overwrite)
    if status:
        status(f"pretraining {kind} on {len(names)} skills")
    source = {
        "suite": suite,
        "tasks": names,
        "demos": demos,
        "noise": noise,
        "object_state": object_state,
        **({"command": command} if command else {}),
    }
    result = lib.pretrain(
        skills,
        train=train_config(lib.recipe("pretrain"), steps, seed),
        progress=progress,
        source=source,
    )
    return lib, result
