"""Replay a recorded joint-position episode on the arm through `FrankaScene`, and measure tracking.

The episode's actions are the FR3 kitchen's (7 joint targets + gripper, the adapter's
`joint_position` action), so a demonstration or a policy's rollout recorded in simulation is
sent to the arm unchanged, step by step at the scene's policy rate, through the same limits as
any policy. Figures: the largest joint error while streaming (the arm lags its targets), and
after the last target has been held until the arm settles.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from colada.errors import EnvError
from colada.hardware.check import settle
from colada.hardware.franka import FrankaScene


@dataclass(frozen=True)
class ReplayReport:
    steps: int
    rate_hz: float
    stream_error_rad: float  # max over steps of max_j |q_j - target_j| one step after the command
    settled_error_rad: float  # max_j |q_j - last target_j| after holding the last target
    limited_steps: int  # steps whose command the adapter's limits changed
    start_error_rad: float  # after moving to the first target before streaming


def replay_joint_episode(
    scene: FrankaScene, actions: np.ndarray, *, settle_s: float = 5.0
) -> ReplayReport:
    """Drive to the episode's first joint target, stream every action, hold the last one."""
    if scene.control != "joint_position":
        raise EnvError(f"replaying joint targets needs a joint_position scene, not {scene.control}")
    a = np.asarray(actions, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != scene.action_dim or not np.all(np.isfinite(a)):
        raise EnvError(
            f"an episode of joint actions must be [T, {scene.action_dim}] finite floats, got {a.shape}"
        )
    scene.reset(home=False)
    scene.arm.move_joints(a[0, :7], wait=True)
    start = settle(scene.arm.read)
    scene.reset(home=False)
    errors, limited = [], 0
    t0 = time.monotonic()
    for k in range(len(a)):
        _, info = scene.step(a[k])
        limited += bool(info["limited"])
        if k > 0:
            errors.append(float(np.abs(scene._reading.q - a[k - 1, :7]).max()))  # type: ignore[union-attr]
    rate = len(a) / (time.monotonic() - t0)
    final = a[-1]
    end = time.monotonic() + settle_s
    while time.monotonic() < end:  # keep the last target commanded (the limits may hold it back)
        scene.step(final)
        if float(np.abs(scene._reading.q - final[:7]).max()) < 0.002:  # type: ignore[union-attr]
            break
    r = settle(scene.arm.read)
    return ReplayReport(
        steps=len(a),
        rate_hz=rate,
        stream_error_rad=max(errors) if errors else 0.0,
        settled_error_rad=float(np.abs(r.q - final[:7]).max()),
        limited_steps=limited,
        start_error_rad=float(np.abs(start.q - a[0, :7]).max()),
    )
