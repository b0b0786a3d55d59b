"""Record one teleoperated demonstration from a scene or an environment into an `Episode`."""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

from colada.data.episodes import Episode, EpisodeFile, validate_episodes
from colada.envs import EnvOptions, get_suite, make_env
from colada.envs.seeds import layout_seed
from colada.errors import ConfigError
from colada.teleop.base import ACTION_DIM, POSE_ACTION_DIM, Teleoperator, TeleopError


def record_teleop_demo(
    target: object,
    teleop: Teleoperator,
    max_steps: int,
    *,
    seed: int | None = None,
    reset: bool = True,
    stop_on_success: bool = True,
    tail_steps: int = 0,
    max_idle_ticks: int | None = None,
    tick: Callable[[], object] | None = None,
) -> Episode:
    """Drive `target` with `teleop` and record (obs, action) pairs until done.

    `target` is a Gymnasium `SkillEnv` (reset with `seed` when `reset`, stepped with the 5-tuple
    API) or a persistent scene with `observe()` and `step(action) -> (obs, info)` (a
    `KitchenScene`, a `FrankaScene`), which is never reset. Ticks where the teleoperator returns
    None (deadman released) step nothing and record nothing; at most `max_idle_ticks` of them
    (default `max_steps`) are allowed; a target with a `hold()` method (the real arm) is asked
    to hold its pose on those ticks. Recording ends when the teleoperator is done, after
    `max_steps` recorded steps, or `tail_steps` after the first successful step. `tick` is
    called once per tick (pass a rate controller's `sleep` to run at the control rate).
    Raises `TeleopError` if the operator aborts or gives no action at all. A device's 4-D
    end-effector delta is turned into the target's own action (the kitchen's joint targets,
    through its `ee_action`) before it is executed and recorded.
    """
    if max_steps < 1:
        raise ConfigError(f"max_steps must be >= 1, got {max_steps}")
    if tail_steps < 0:
        raise ConfigError(f"tail_steps must be >= 0, got {tail_steps}")
    idle_limit = max_steps if max_idle_ticks is None else int(max_idle_ticks)
    is_env = isinstance(target, gym.Env)
    if is_env and reset:
        obs, _ = target.reset(seed=seed)  # type: ignore[attr-defined]
    elif callable(getattr(target, "observe", None)):
        obs = target.observe()  # type: ignore[attr-defined]
    else:
        raise ConfigError(f"{type(target).__name__} has no observe(); record with reset=True")
    native, to_native = _action_space(target)
    frames: dict[str, list[np.ndarray]] = {k: [] for k in obs}
    actions: list[np.ndarray] = []
    success_at: int | None = None
    idle = 0
    teleop.start()
    try:
        while len(actions) < max_steps:
            if tick is not None:
                tick()
            a = teleop.action(obs)
            if getattr(teleop, "aborted", False):
                raise TeleopError("the operator aborted the demonstration")
            if teleop.done:
                break
            if a is None:
                idle += 1
                if idle > idle_limit:
                    break
                hold = getattr(target, "hold", None)
                if callable(hold):  # a real arm holds its pose and keeps the control rate
                    obs = hold()
                continue
            a = np.asarray(a, dtype=np.float32).ravel()
            if a.shape == (POSE_ACTION_DIM,) and (
                native == ACTION_DIM or not getattr(target, "ee_rotation", False)
            ):
                a = a[[0, 1, 2, -1]]  # a target whose hand keeps its orientation: rotation dropped
            if (
                a.shape in ((ACTION_DIM,), (POSE_ACTION_DIM,))
                and native not in (ACTION_DIM, POSE_ACTION_DIM)
                and np.all(np.isfinite(a))
            ):
                a = np.asarray(to_native(a), dtype=np.float32)  # a device's twist, as joint targets
            if a.shape != (native,) or not np.all(np.isfinite(a)):
                raise TeleopError(
                    f"teleop gave an action of shape {a.shape}, expected {native} finite floats"
                )
            for key, value in obs.items():
                frames[key].append(np.asarray(value))
            actions.append(a)
            if is_env:
                obs, _, terminated, truncated, info = target.step(a)  # type: ignore[attr-defined]
            else:
                obs, info = target.step(a)  # type: ignore[attr-defined]
                terminated = truncated = False
            step = len(actions) - 1
            if success_at is None and info.get("success", False):
                success_at = step
            if stop_on_success and success_at is not None and step - success_at >= tail_steps:
                break
            if terminated or truncated:
                break
    finally:
        teleop.stop()
    if not actions:
        raise TeleopError("the teleoperator gave no actions (deadman never held?)")
    episode = Episode(
        obs={k: np.stack(v) for k, v in frames.items()},
        actions=np.stack(actions),
        success=success_at is not None,
        seed=-1 if seed is None else int(seed),
    )
    validate_episodes([episode], "<teleop demo>")
    return episode


def _action_space(target: object) -> tuple[int, object]:
    """The target's action size, and its converter from an end-effector delta (if any)."""
    space = getattr(target, "action_space", None)
    if space is not None and getattr(space, "shape", None):
        native = int(space.shape[0])
    else:
        native = int(getattr(target, "action_dim", ACTION_DIM))
    convert = getattr(target, "ee_action", None)
    if native != ACTION_DIM and not callable(convert):
        raise ConfigError(
            f"{type(target).__name__} takes {native}-D actions and has no ee_action() for a device's twist"
        )
    return native, convert


def record_teleop_episodes(
    env: object,
    teleop: Teleoperator,
    n: int,
    max_steps: int,
    *,
    seed: int = 0,
    tick: Callable[[], object] | None = None,
    max_attempts: int | None = None,
    on_take: Callable[[int, bool], None] | None = None,
) -> list[Episode]:
    """`n` successful teleoperated episodes of `env`, each from a fresh seeded reset (take `i`
    from `layout_seed("record", seed, i, task=...)`, a recording layout); a take that fails is
    dropped (the person redoes it), up to `max_attempts` takes (default 2n + 3).
    `on_take(kept, success)` reports each take; `tick` paces the control loop."""
    if n < 1:
        raise ConfigError(f"episodes must be >= 1, got {n}")
    limit = max_attempts or 2 * n + 3
    task = getattr(getattr(env, "task", None), "name", "")
    kept: list[Episode] = []
    for take in range(limit):
        if len(kept) == n:
            break
        episode = record_teleop_demo(
            env, teleop, max_steps, seed=layout_seed("record", seed, take, task=task), tick=tick
        )
        if episode.success:
            kept.append(episode)
        if on_take:
            on_take(len(kept), bool(episode.success))
    if len(kept) < n:
        raise TeleopError(
            f"only {len(kept)} of {n} teleoperated takes succeeded in {limit} attempts"
        )
    return kept


def record_teleop_take(
    suite: str,
    task: str,
    teleop: Teleoperator,
    *,
    seed: int = 0,
    options: EnvOptions | None = None,
    tick: Callable[[], object] | None = None,
) -> Episode:
    """One teleoperated take of `task` in a fresh environment, from the recording layout
    `layout_seed("record", seed, 0, task=task)` (the layout a scripted take of that seed gets)."""
    env = make_env(suite, task, options or EnvOptions())
    try:
        return record_teleop_demo(
            env,
            teleop,
            env.task.max_steps,
            seed=layout_seed("record", seed, 0, task=task),
            tick=tick,
        )
    finally:
        env.close()


def record_teleop_file(
    suite: str,
    task: str,
    teleop: Teleoperator,
    n: int,
    options: EnvOptions,
    *,
    seed: int = 0,
    hz: float = 10.0,
    tick: Callable[[], object] | None = None,
    max_attempts: int | None = None,
    on_take: Callable[[int, bool], None] | None = None,
    source: str = "",
) -> EpisodeFile:
    """`n` successful teleoperated episodes of `task` as an episode file (`fps` the control rate
    `hz`, `source` the device's name in its `teleop` attribute); see `record_teleop_episodes`."""
    spec = get_suite(suite).task(task)
    env = make_env(suite, task, options)
    try:
        episodes = record_teleop_episodes(
            env,
            teleop,
            n,
            spec.max_steps,
            seed=seed,
            tick=tick,
            max_attempts=max_attempts,
            on_take=on_take,
        )
    finally:
        env.close()
    return EpisodeFile(
        episodes,
        suite=suite,
        task=task,
        skill=task,
        description=spec.description,
        fps=hz,
        extra={"teleop": source},
    )
