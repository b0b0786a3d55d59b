"""One kitchen skill as a Gymnasium environment (the `kitchen` suite's factory)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from colada.envs.base import EnvOptions, SkillEnv, TaskSpec, check_cameras
from colada.envs.kitchen.experts import run_scripted
from colada.envs.kitchen.scene import (
    ACTION_DIM,
    CAMERAS,
    EE_ACTION_DIM,
    PROPRIO_DIM,
    STATE_DIM,
    KitchenScene,
)
from colada.envs.kitchen.skills import check_skill, prepare_precondition


class KitchenSkillEnv(SkillEnv):
    """A `KitchenScene` that each reset puts into a random precondition state of one skill.

    A tool skill's episode starts with the tool in the hand over its holder (the scripted fetch
    runs in `reset`) and ends when its effect is done; putting the tool back is scripted too.
    The episode terminates at success and truncates at `task.max_steps`. `info` carries
    `success`, `danger` (a reason or None) and `held`. Reward is 1.0 at success, else 0.0.
    `options.control` picks the action space: "joint" (default: 7 joint targets + gripper) or
    "ee" (end-effector deltas). Action noise of std s moves the commanded fingertip point by
    s x 1 cm along x and y, in either mode: horizontally is where grasps and placements go
    wrong; vertical noise only ran the fingers into the table at a grasp, and gripper noise
    dropped what the hand carried.
    """

    def __init__(self, task: TaskSpec, options: EnvOptions | None = None) -> None:
        self.task = task
        self.options = options or EnvOptions()
        check_skill(task.name)
        check_cameras(self.options.cameras, CAMERAS, "suite 'kitchen'")
        self.scene = KitchenScene(
            cameras=self.options.cameras,
            image_size=self.options.image_size,
            control=self.options.control or "joint",
            object_state=self.options.object_state,
        )
        self._rng = np.random.default_rng(self.options.seed)
        self._noise_rng = np.random.default_rng(self.options.seed + 1)
        self._steps = 0
        dim = STATE_DIM if self.options.object_state else PROPRIO_DIM
        spaces: dict[str, gym.Space] = {
            "state": gym.spaces.Box(-np.inf, np.inf, (dim,), np.float32)
        }
        size = self.options.image_size
        for cam in self.options.cameras:
            spaces[f"{cam}_rgb"] = gym.spaces.Box(0, 255, (size, size, 3), np.uint8)
        self.observation_space = gym.spaces.Dict(spaces)
        if self.scene.control == "ee":
            self.action_space = gym.spaces.Box(-1.0, 1.0, (EE_ACTION_DIM,), np.float32)
        else:
            lo, hi = self.scene.joint_limits()
            self.action_space = gym.spaces.Box(
                np.append(lo, -1.0).astype(np.float32),
                np.append(hi, 1.0).astype(np.float32),
                (ACTION_DIM,),
                np.float32,
            )

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict]:
        super().reset(seed=seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            self._noise_rng = np.random.default_rng(seed + 1)
        layout_seed = int(self._rng.integers(0, 2**31 - 1))
        self.scene.reset(layout_seed)
        prepare_precondition(self.scene, self.task.name, self._rng)
        run_scripted(self.scene, self.scene.prepare_action, self.task.name)  # a tool skill's fetch
        self.scene.start_skill(self.task.name)
        self._steps = 0
        return self.scene.observe(), {
            "success": False,
            "danger": self.scene.danger(),
            "held": None,
        }

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool, dict]:
        a = np.asarray(action, dtype=np.float64)
        if self.options.action_noise > 0 and a.shape == self.action_space.shape:
            noise = np.zeros(4)
            noise[:2] = self._noise_rng.normal(0.0, self.options.action_noise, 2)
            a = self.scene.perturb(a, noise)
        obs, info = self.scene.step(a)
        self._steps += 1
        success = bool(info.get("success", False))
        truncated = not success and self._steps >= self.task.max_steps
        return obs, float(success), success, truncated, info

    def ee_action(self, delta: np.ndarray) -> np.ndarray:
        """A teleoperation device's end-effector delta as an action of this env's control mode."""
        return self.scene.ee_action(delta)

    def expert_action(self) -> np.ndarray:
        """The scripted expert's action for this skill in the current state."""
        return self.scene.expert_action(self.task.name)

    def render_camera(self, camera: str, size: int | None = None) -> np.ndarray:
        return self.scene.render(camera, size or self.options.image_size)

    def render(self) -> np.ndarray:
        return self.scene.render("front", self.options.image_size)

    def close(self) -> None:
        self.scene.close()


def make_kitchen_env(task: TaskSpec, options: EnvOptions) -> KitchenSkillEnv:
    """The `kitchen` suite's factory."""
    return KitchenSkillEnv(task, options)
