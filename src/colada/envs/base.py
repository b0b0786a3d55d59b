"""The contract every simulated or real environment follows, and the suite registry.

A suite is a named list of tasks; each task is one skill with a natural-language description.
`make_env(suite, task, ...)` returns a Gymnasium environment whose observations are dicts keyed
like an episode file's obs group (`"state"`: float32 [S], `"<cam>_rgb"`: uint8 [H, W, 3]) and whose
`info["success"]` says whether the task is solved at this step. `env.expert_action()` gives the
scripted expert's action for the current state (the simulated teleoperator uses it).
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

from colada.errors import ConfigError, UnknownNameError


@dataclass(frozen=True)
class TaskSpec:
    """One task of a suite: a skill name (slug), its description, and a step limit."""

    name: str
    description: str
    max_steps: int = 500
    env_name: str = ""  # backend-specific name (e.g. the Meta-World env id)


@dataclass(frozen=True)
class EnvOptions:
    """How observations are built. Defaults match the CPU demo: state only, no images."""

    cameras: tuple[str, ...] = ()
    image_size: int = 128
    object_state: bool = True
    goal: bool = True
    seed: int = 0
    action_noise: float = 0.0
    control: str | None = None  # the action space, where a suite has several (None: its default)

    def __post_init__(self) -> None:
        if self.image_size < 16 or self.image_size > 1024:
            raise ConfigError(f"image_size must be in [16, 1024], got {self.image_size}")
        if self.action_noise < 0:
            raise ConfigError(f"action_noise must be >= 0, got {self.action_noise}")


EnvFactory = Callable[[TaskSpec, EnvOptions], "SkillEnv"]


@dataclass(frozen=True)
class SuiteSpec:
    """A named list of tasks with folds (lists of task names) for the five-fold protocol."""

    name: str
    description: str
    tasks: tuple[TaskSpec, ...]
    folds: tuple[tuple[str, ...], ...] = ()
    cameras: tuple[str, ...] = ()
    factory: EnvFactory | None = field(default=None, compare=False, repr=False)
    version: int = 1  # bump when observations or experts change (recordings are keyed by it)
    # Where the state (with object_state) lists its objects, one block each: (offset, count,
    # width), or () where it does not. A policy may give each block its own token.
    state_objects: tuple[int, ...] = ()

    def task(self, name: str) -> TaskSpec:
        for t in self.tasks:
            if t.name == name:
                return t
        known = ", ".join(t.name for t in self.tasks)
        raise UnknownNameError(f"suite '{self.name}' has no task '{name}' (known: {known})")

    @property
    def task_names(self) -> list[str]:
        return [t.name for t in self.tasks]

    def fold(self, k: int) -> tuple[str, ...]:
        if not self.folds:
            raise ConfigError(f"suite '{self.name}' has no folds")
        if not 1 <= k <= len(self.folds):
            raise ConfigError(f"suite '{self.name}' has folds 1..{len(self.folds)}, got {k}")
        return self.folds[k - 1]


class SkillEnv(gym.Env, abc.ABC):
    """Base class of COLADA environments: dict observations, `info["success"]`, an expert."""

    metadata = {"render_modes": ["rgb_array"]}
    task: TaskSpec
    options: EnvOptions

    @abc.abstractmethod
    def expert_action(self) -> np.ndarray:
        """The scripted expert's action for the current state."""

    @abc.abstractmethod
    def render_camera(self, camera: str, size: int | None = None) -> np.ndarray:
        """An upright uint8 [H, W, 3] picture from a named camera."""


_SUITES: dict[str, SuiteSpec] = {}


def register_suite(spec: SuiteSpec) -> SuiteSpec:
    _SUITES[spec.name] = spec
    return spec


_loaded = False


def _ensure_loaded() -> None:
    # Suites register on import of their modules; import lazily so `colada --help` stays fast.
    # Import every built-in module once: one imported directly (say the kitchen) registers only
    # its own suite, so a registry that is not empty is not yet complete.
    global _loaded
    if _loaded:
        return
    import importlib

    for module in ("colada.envs.metaworld_suites", "colada.envs.kitchen"):  # in listing order
        importlib.import_module(module)  # a missing or renamed suite module fails here, loudly

    _loaded = True


def list_suites() -> list[SuiteSpec]:
    _ensure_loaded()
    return list(_SUITES.values())


def get_suite(name: str) -> SuiteSpec:
    _ensure_loaded()
    if name not in _SUITES:
        raise UnknownNameError(f"unknown suite '{name}' (known: {', '.join(sorted(_SUITES))})")
    return _SUITES[name]


def make_env(
    suite: str, task: str, options: EnvOptions | None = None, **kwargs: object
) -> SkillEnv:
    """Create the environment of `task` in `suite`. kwargs are `EnvOptions` fields."""
    spec = get_suite(suite)
    task_spec = spec.task(task)
    opts = options or EnvOptions(**kwargs)  # type: ignore[arg-type]
    if kwargs and options is not None:
        raise ConfigError("pass either options or keyword options, not both")
    if spec.factory is None:
        raise ConfigError(f"suite '{suite}' has no environment factory")
    return spec.factory(task_spec, opts)


def check_cameras(requested: Sequence[str], available: Sequence[str], where: str) -> None:
    unknown = [c for c in requested if c not in available]
    if unknown:
        raise UnknownNameError(
            f"{where} has no camera '{unknown[0]}' (known: {', '.join(available)})"
        )
