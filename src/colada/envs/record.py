"""Demonstrations from the scripted experts, in the episode-file format.

Works for any registered suite through `make_env` and `env.expert_action()`. Only successful
episodes are kept; attempt `i` starts from `layout_seed("record", seed, i, task=task)` (a seed
of the recording range, never an evaluation layout), so one seed fixes the file; each episode
stores its layout seed.
An episode ends at its first successful step (success at any step), plus `tail_steps` more.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from colada.data.episodes import Episode, EpisodeFile, read_episodes, write_episodes
from colada.envs.base import EnvOptions, get_suite, make_env
from colada.envs.seeds import SCHEME_VERSION, layout_seed
from colada.errors import ColadaError, ConfigError, EnvError, EpisodeError

# The simulated teleoperator's action noise: a person's hand is never the expert's exactly.
TELEOP_NOISE = 0.1


class TooFewDemosError(EnvError):
    """The expert did not succeed often enough within the allowed attempts."""


def scripted_demonstration(
    suite: str,
    skill: str,
    seed: int,
    noise: float = TELEOP_NOISE,
    options: EnvOptions | None = None,
) -> Episode | None:
    """A simulated teleoperator's take: `record_demos` of one episode (the scripted expert with
    its noise semantics) from a fresh start of the step, observed as `options` say (default:
    state only); None when the suite has no such skill or no take succeeded."""
    if skill not in get_suite(suite).task_names:
        return None
    try:
        return record_demos(
            suite, skill, 1, options or EnvOptions(), seed=seed, noise=noise
        ).episodes[0]
    except ColadaError:
        return None


def record_demos(
    suite: str,
    task: str,
    n: int,
    options: EnvOptions | None = None,
    *,
    seed: int = 0,
    noise: float = 0.0,
    max_attempts: int | None = None,
    max_steps: int | None = None,
    tail_steps: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> EpisodeFile:
    """Record `n` successful expert episodes of `task`.

    `noise` is the std of Gaussian noise added to executed actions, the stored actions being the
    expert's clean ones (DART-style: the demonstrations show recoveries from perturbed states).
    The suite's env applies it (`EnvOptions.action_noise`): Meta-World to all four action
    components, the kitchen to the commanded hand's horizontal position. `max_attempts` defaults to 2n + 10. `progress(kept, n)` is called
    after each kept episode. Raises `TooFewDemosError` if fewer than `n` succeed.
    """
    if n < 1:
        raise ConfigError(f"episodes must be >= 1, got {n}")
    if tail_steps < 0:
        raise ConfigError(f"tail_steps must be >= 0, got {tail_steps}")
    spec = get_suite(suite)
    task_spec = spec.task(task)
    options = replace(options or EnvOptions(), action_noise=float(noise))
    attempts = int(max_attempts) if max_attempts is not None else 2 * n + 10
    if attempts < n:
        raise ConfigError(f"max_attempts ({attempts}) must be >= episodes ({n})")
    limit = min(int(max_steps or task_spec.max_steps), task_spec.max_steps)

    env = make_env(suite, task, options)
    kept: list[Episode] = []
    try:
        for attempt in range(attempts):
            if len(kept) == n:
                break
            ep = _record_one(
                env, layout_seed("record", seed, attempt, task=task), limit, tail_steps
            )
            if ep is not None:
                kept.append(ep)
                if progress is not None:
                    progress(len(kept), n)
        fps = float(getattr(env, "fps", 20.0))
    finally:
        env.close()
    if len(kept) < n:
        raise TooFewDemosError(
            f"{suite}/{task}: the expert succeeded in {len(kept)} of {attempts} attempts, "
            f"{n} needed (noise {noise}, max_steps {limit}); lower the noise or raise max_attempts"
        )
    return EpisodeFile(
        episodes=kept,
        suite=suite,
        task=task,
        skill=task_spec.name,
        description=task_spec.description,
        control=str(getattr(env, "control", "ee_delta")),
        fps=fps,
        extra={
            "recording": json.dumps(
                _params(suite, task, n, options, seed, noise, limit, tail_steps)
            )
        },
    )


def _record_one(env, seed: int, limit: int, tail_steps: int) -> Episode | None:
    obs, _ = env.reset(seed=seed)
    frames: dict[str, list[np.ndarray]] = {k: [] for k in obs}
    actions: list[np.ndarray] = []
    success_at: int | None = None
    for step in range(limit):
        action = np.asarray(env.expert_action(), dtype=np.float32)
        for key, value in obs.items():
            frames[key].append(value)
        actions.append(action)
        obs, _, terminated, truncated, info = env.step(action)
        if success_at is None and info.get("success", False):
            success_at = step
        if success_at is not None and step - success_at >= tail_steps:
            break
        if terminated or truncated:
            break
    if success_at is None:
        return None
    return Episode(
        obs={k: np.stack(v) for k, v in frames.items()},
        actions=np.stack(actions),
        success=True,
        seed=seed,
    )


def _params(
    suite: str,
    task: str,
    n: int,
    options: EnvOptions,
    seed: int,
    noise: float,
    limit: int,
    tail: int,
) -> dict[str, object]:
    opts = asdict(options)
    opts["cameras"] = list(options.cameras)
    return {
        "suite": suite,
        "task": task,
        "episodes": n,
        "seed": int(seed),
        "noise": float(noise),
        "max_steps": limit,
        "tail_steps": tail,
        "options": opts,
        # A suite's version changes when its observations do, so old recordings are not reused.
        "suite_version": get_suite(suite).version,
        "seed_scheme": SCHEME_VERSION,
    }


def demo_cache_key(
    suite: str, task: str, n: int, options: EnvOptions | None, seed: int, noise: float = 0.0
) -> str:
    """A short hash of everything that decides a recording's content."""
    options = replace(options or EnvOptions(), action_noise=float(noise))
    limit = get_suite(suite).task(task).max_steps
    blob = json.dumps(_params(suite, task, n, options, seed, noise, limit, 0), sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:12]


def cached_demos(
    cache_dir: str | os.PathLike[str],
    suite: str,
    task: str,
    n: int,
    options: EnvOptions | None = None,
    seed: int = 0,
    *,
    noise: float = 0.0,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """The path of an episode file with these parameters, recording it only if absent.

    The file name carries a hash of the parameters; a file that exists but cannot be read is
    recorded again (the write is atomic, so a crash never leaves a torn file to reuse).
    """
    key = demo_cache_key(suite, task, n, options, seed, noise)
    path = Path(cache_dir) / f"{suite}_{task}_n{n}_s{seed}_{key}.hdf5"
    if path.exists():
        try:
            read_episodes(path, load_images=False)
            return path
        except EpisodeError:
            pass
    demos = record_demos(suite, task, n, options, seed=seed, noise=noise, progress=progress)
    return write_episodes(path, demos)


def cache_dir() -> Path:
    """Where COLADA keeps recorded demonstrations and the demo's library ($COLADA_CACHE)."""
    root = os.environ.get("COLADA_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"), "colada"
    )
    return Path(root)


def demonstrations(
    suite: str,
    task: str,
    n: int,
    options: EnvOptions,
    *,
    seed: int = 0,
    noise: float = 0.0,
    demo_cache: Path | None = None,
) -> list[Episode]:
    """`n` successful expert episodes of a task, recorded once and cached on disk (in
    `demo_cache`, default `cache_dir() / "demos"`)."""
    path = cached_demos(
        demo_cache or cache_dir() / "demos", suite, task, n, options, seed, noise=noise
    )
    return read_episodes(path, cameras=options.cameras, load_images=bool(options.cameras)).episodes
