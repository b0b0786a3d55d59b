"""Building and growing libraries from episode files (what `colada pretrain/learn --data` do)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

from colada.data.formats import load_episode_file
from colada.errors import ConfigError
from colada.policies.base import policy_class
from colada.skills.library import SkillLibrary, policy_spec
from colada.train.trainer import Progress, TrainConfig, TrainResult


def image_overrides(
    cameras: tuple[str, ...], image_size: int | None, backbone: str | None
) -> dict[str, Any]:
    """Model-config fields for a policy reading `cameras`: the image size, and for the `conv`
    backbone training it with the base under a 4-pixel random shift (a CNN trained from scratch
    on a few dozen layouts per skill otherwise keys on exact pixel positions)."""
    if not cameras:
        return {}
    out: dict[str, Any] = {"image_size": image_size} if image_size else {}
    if backbone:
        out["backbone"] = backbone
    if backbone == "conv":
        out.update(train_backbone=True, image_shift=4)
    return out


def state_overrides(kind: str, state_objects: tuple[int, ...]) -> dict[str, Any]:
    """Model-config fields for a state that lists objects in blocks (`SuiteSpec.state_objects`):
    one token per object for a policy family whose config has `state_objects` (ACT), nothing
    for the others."""
    if not state_objects:
        return {}
    names = {f.name for f in fields(policy_class(kind).config_class)}
    return {"state_objects": tuple(state_objects)} if "state_objects" in names else {}


def train_config(
    base: TrainConfig, steps: int | None = None, seed: int | None = None
) -> TrainConfig:
    from dataclasses import replace

    changes: dict[str, Any] = {}
    if steps is not None:
        changes["steps"] = steps
    if seed is not None:
        changes["seed"] = seed
    return replace(base, **changes) if changes else base


def pretrain_from_files(
    library: str | Path,
    files: Mapping[str, str | Path],
    *,
    kind: str = "act-lora",
    preset: str = "cpu",
    cameras: tuple[str, ...] = (),
    image_size: int | None = None,
    backbone: str | None = None,
    steps: int | None = None,
    seed: int = 0,
    device: str = "auto",
    overwrite: bool = False,
    progress: bool | Progress = True,
) -> tuple[SkillLibrary, TrainResult]:
    """A new library pretrained on one skill per episode file (skill name -> file); `backbone`
    "conv" trains a small CNN with the base (`policies.backbone`)."""
    if not files:
        raise ConfigError("pretraining needs at least one --data NAME=FILE")
    loaded = {name: load_episode_file(path, cameras) for name, path in files.items()}
    first = next(iter(loaded.values()))
    spec = policy_spec(
        kind,
        preset,
        first.state_dim,
        first.action_dim,
        cameras=cameras,
        **image_overrides(cameras, image_size, backbone),
    )
    lib = SkillLibrary.create(library, spec, device=device, overwrite=overwrite)
    skills = {
        name: (f.description or name.replace("-", " "), f.episodes) for name, f in loaded.items()
    }
    result = lib.pretrain(
        skills, train=train_config(lib.recipe("pretrain"), steps, seed), progress=progress
    )
    return lib, result


def learn_from_file(
    library: str | Path,
    skill: str,
    description: str,
    path: str | Path,
    *,
    steps: int | None = None,
    seed: int = 0,
    device: str = "auto",
    replace_existing: bool = False,
    progress: bool | Progress = True,
) -> tuple[SkillLibrary, TrainResult]:
    """Open a library and learn `skill` from the demonstrations in `path`."""
    lib = SkillLibrary.open(library, device=device)
    data = load_episode_file(path, lib.cameras)
    result = lib.learn(
        skill,
        description or data.description or skill,
        data.episodes,
        train=train_config(lib.recipe("learn"), steps, seed),
        progress=progress,
        replace_existing=replace_existing,
    )
    return lib, result
