"""Rolling out policies in any registered suite, and evaluating skills over many episodes.

A policy is a `colada.protocols.Policy`: `reset()` and `act(obs) -> np.ndarray` (float32 [A]),
`obs` the environment's observation dict. A policy that needs the simulator itself (the scripted
expert) also has `bind(env)`, which the rollout calls before `reset()`.

Success is counted the way Meta-World counts it: an episode succeeds if `info["success"]` is
true at any step, and it ends there. Episode `i` of a task starts from
`layout_seed("evaluate", seed, i, task=task)`: a layout of the evaluation range, which no
recording uses (envs/seeds.py), and one that does not depend on how episodes are spread over
worker processes.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from colada.envs.base import EnvOptions, SkillEnv, check_cameras, get_suite, make_env
from colada.envs.seeds import layout_seed
from colada.errors import ConfigError, EnvError
from colada.protocols import Policy, PolicyFactory


class ExpertPolicy:
    """The environment's scripted expert behind the policy interface (an oracle baseline)."""

    def __init__(self) -> None:
        self._env: SkillEnv | None = None

    def bind(self, env: SkillEnv) -> None:
        self._env = env

    def reset(self) -> None:
        if self._env is None:
            raise EnvError("ExpertPolicy needs bind(env) before use")

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        if self._env is None:
            raise EnvError("ExpertPolicy needs bind(env) before use")
        return np.asarray(self._env.expert_action(), dtype=np.float32)


def expert_policy(skill: str) -> ExpertPolicy:
    """A picklable policy factory that gives the scripted expert for any skill."""
    return ExpertPolicy()


@dataclass
class EpisodeResult:
    """The outcome of one rollout."""

    success: bool
    length: int
    seed: int
    frames: list[np.ndarray] = field(default_factory=list)


def rollout_episode(
    env: SkillEnv,
    policy: Policy,
    seed: int,
    *,
    max_steps: int | None = None,
    video_camera: str | None = None,
    video_size: int = 256,
    video_stride: int = 1,
) -> EpisodeResult:
    """Run one episode until success or the step limit; optionally collect video frames."""
    limit = min(int(max_steps or env.task.max_steps), env.task.max_steps)
    bind = getattr(policy, "bind", None)
    if callable(bind):
        bind(env)
    obs, _ = env.reset(seed=seed)
    policy.reset()
    frames: list[np.ndarray] = []
    if video_camera is not None:
        frames.append(env.render_camera(video_camera, video_size))
    success, steps = False, 0
    while steps < limit:
        action = np.asarray(policy.act(obs), dtype=np.float32)
        obs, _, terminated, truncated, info = env.step(action)
        steps += 1
        if video_camera is not None and steps % video_stride == 0:
            frames.append(env.render_camera(video_camera, video_size))
        if info.get("success", False):
            success = True
            break
        if terminated or truncated:
            break
    return EpisodeResult(success=success, length=steps, seed=seed, frames=frames)


@dataclass(frozen=True)
class _Job:
    suite: str
    task: str
    indices: tuple[int, ...]
    options: EnvOptions
    seed: int
    max_steps: int | None
    video_dir: str | None
    video_camera: str | None
    video_episodes: int
    video_size: int
    static: bool = False


def _run_job(policy_factory: PolicyFactory, job: _Job) -> list[dict[str, Any]]:
    """Run some episodes of one task in this process (also the worker entry point)."""
    from colada.envs.video import video_suffix, write_video

    env = make_env(job.suite, job.task, job.options)
    try:
        policy = policy_factory(job.task)
        fps = float(getattr(env, "fps", 20.0))
        stride = max(1, round(fps / 20.0))  # videos play in real time at about 20 fps
        out = []
        for i in job.indices:
            want_video = job.video_dir is not None and i < job.video_episodes
            res = rollout_episode(
                env,
                policy,
                layout_seed("evaluate", job.seed, 0 if job.static else i, task=job.task),
                max_steps=job.max_steps,
                video_camera=job.video_camera if want_video else None,
                video_size=job.video_size,
                video_stride=stride,
            )
            record: dict[str, Any] = {
                "index": i,
                "success": res.success,
                "length": res.length,
                "seed": res.seed,
            }
            if want_video and job.video_dir is not None:
                name = (
                    f"{job.task}_ep{i:03d}_{'success' if res.success else 'fail'}{video_suffix()}"
                )
                path = write_video(Path(job.video_dir) / name, res.frames, fps / stride)
                record["video"] = str(path)
            out.append(record)
        return out
    finally:
        env.close()


def _init_worker() -> None:
    # Two workers on two cores: each must not spawn a thread per core of its own.
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ[var] = "1"


def _split(indices: Sequence[int], parts: int) -> list[tuple[int, ...]]:
    parts = max(1, min(parts, len(indices)))
    return [tuple(indices[k::parts]) for k in range(parts)]


def evaluate(
    policy_factory: PolicyFactory,
    suite: str,
    tasks: Sequence[str] | None,
    episodes: int,
    options: EnvOptions | None = None,
    *,
    workers: int = 1,
    seed: int = 0,
    video_dir: str | os.PathLike[str] | None = None,
    max_steps: int | None = None,
    video_camera: str | None = None,
    video_episodes: int | None = None,
    video_size: int = 256,
    progress: Callable[[int, int], None] | None = None,
    static: bool = False,
) -> dict[str, Any]:
    """Roll out `policy_factory(skill)` on each task for `episodes` seeded episodes.

    `static` starts every episode of a task from its first evaluation layout (a fixed start, as
    the seed evaluates skills learned from 5 demonstrations) instead of one layout per episode.

    A task's skill name is the task name. `max_steps` can only shorten a task's own limit.
    `video_dir` saves one MP4 (GIF without imageio-ffmpeg) per episode, for the first
    `video_episodes`, from `video_camera` (default: a corner view). `progress(done, total)`
    is called as episodes finish.

    `policy_factory` must be picklable (a module-level function or a functools.partial of one)
    when `workers > 1`: each worker process builds its own policies. Workers start with the
    spawn method, because torch and EGL contexts do not survive fork.

    Returns `{"suite", "episodes", "seed", "max_steps", "skills": {task: {"success_rate",
    "stderr", "n", "successes", "lengths", "seeds", "videos"}}, "mean_success_rate"}`, where
    stderr is the binomial standard error sqrt(p (1 - p) / n).
    """
    spec = get_suite(suite)
    names = list(dict.fromkeys(tasks)) if tasks else spec.task_names
    for name in names:
        spec.task(name)  # unknown task -> UnknownNameError before any work
    if episodes < 1:
        raise ConfigError(f"episodes must be >= 1, got {episodes}")
    if workers < 1:
        raise ConfigError(f"workers must be >= 1, got {workers}")
    if max_steps is not None and max_steps < 1:
        raise ConfigError(f"max_steps must be >= 1, got {max_steps}")
    options = options or EnvOptions()
    if spec.cameras:  # fail here, not inside a worker process
        check_cameras(options.cameras, spec.cameras, f"suite '{suite}'")
    camera = None
    if video_dir is not None:
        camera = video_camera or _default_video_camera(spec.cameras)
        check_cameras([camera], spec.cameras, f"suite '{suite}'")
        Path(video_dir).mkdir(parents=True, exist_ok=True)
    n_video = episodes if video_episodes is None else int(video_episodes)

    jobs = [
        _Job(
            suite,
            name,
            chunk,
            options,
            int(seed),
            max_steps,
            None if video_dir is None else str(video_dir),
            camera,
            n_video,
            int(video_size),
            bool(static),
        )
        for name in names
        for chunk in _split(range(episodes), workers)
    ]
    total = len(names) * episodes
    done = 0
    records: dict[str, list[dict[str, Any]]] = {name: [] for name in names}

    def collect(job: _Job, result: list[dict[str, Any]]) -> None:
        nonlocal done
        records[job.task].extend(result)
        done += len(result)
        if progress is not None:
            progress(done, total)

    if workers == 1:
        for job in jobs:
            collect(job, _run_job(policy_factory, job))
    else:
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(
            max_workers=workers, mp_context=ctx, initializer=_init_worker
        ) as pool:
            futures = [(job, pool.submit(_run_job, policy_factory, job)) for job in jobs]
            for job, fut in futures:
                collect(job, fut.result())

    skills: dict[str, Any] = {}
    for name in names:
        recs = sorted(records[name], key=lambda r: r["index"])
        successes = [bool(r["success"]) for r in recs]
        n = len(successes)
        p = sum(successes) / n
        skills[name] = {
            "success_rate": p,
            "stderr": math.sqrt(p * (1.0 - p) / n),
            "n": n,
            "successes": successes,
            "lengths": [int(r["length"]) for r in recs],
            "seeds": [int(r["seed"]) for r in recs],
            "videos": [r["video"] for r in recs if "video" in r],
        }
    mean = float(np.mean([s["success_rate"] for s in skills.values()]))
    return {
        "suite": suite,
        "episodes": episodes,
        "seed": int(seed),
        "max_steps": max_steps,
        "skills": skills,
        "mean_success_rate": mean,
    }


def _default_video_camera(cameras: Sequence[str]) -> str:
    # A corner view shows the whole workspace; otherwise the suite's first camera.
    for preferred in ("corner", "agentview", "front"):
        if preferred in cameras:
            return preferred
    if not cameras:
        raise ConfigError("this suite has no cameras to record video from")
    return cameras[0]
