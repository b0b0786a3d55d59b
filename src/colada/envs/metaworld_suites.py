"""Meta-World suites as COLADA environments: `mw-rlb15`, `mw-goal10` and `cw10`.

Each task wraps one Meta-World v3 environment with seeded, randomized initial states (the
MT1 way: object and goal positions drawn from the task's reset space on every reset) and its
scripted expert from `metaworld.policies`.

Observation `"state"` (float32), in this order:
    hand xyz (3), gripper opening (1)          always
    object slots: 2 x (position, quaternion)   (14) when `EnvOptions.object_state`
    goal xyz (3)                               when `EnvOptions.goal`, and never in mw-goal10
Meta-World's copy of the previous frame is left out. In `mw-goal10` the goal is omitted (not
zero-filled): its tasks share a scene and a fixed goal, so only the skill says what to do, and
a constant input would carry nothing. Its goal markers are made invisible in images too.
Images `"<camera>_rgb"` are uint8 [size, size, 3], upright (the corner cameras are rotated by 180
degrees). Actions are Meta-World's 4 floats in [-1, 1]: hand displacement (0.01 m per unit) and
gripper effort.

With `EnvOptions.action_noise = s`, every executed action gets Gaussian noise of std `s` (then
clipped); the action passed to `step` is what a recorder stores, so noisy demonstrations teach
the clean expert action from perturbed states (DART-style).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import gymnasium as gym
import numpy as np

from colada.envs.base import (
    EnvOptions,
    SkillEnv,
    SuiteSpec,
    TaskSpec,
    check_cameras,
    register_suite,
)
from colada.envs.render import CameraRenderer, select_gl_backend
from colada.errors import EnvError

select_gl_backend()  # metaworld imports mujoco; the backend must be chosen first

CAMERAS = ("topview", "corner", "corner2", "corner3", "corner4", "behindGripper", "gripperPOV")
# Meta-World mounts these upside down; CameraRenderer rotates them by 180 degrees.
FLIPPED_CAMERAS = ("corner", "corner2", "corner3", "corner4")
DEFAULT_CAMERA = "corner"

HAND_DIM, GRIPPER_DIM, OBJECT_DIM, GOAL_DIM = 3, 1, 14, 3


@dataclass(frozen=True)
class MetaWorldTask:
    """How one suite task builds its Meta-World environment.

    `fixed_goal` pins the goal part of the reset space (the last 3 values) to one point;
    `ranges` narrows single reset-space dimensions, as (index, low, high), and `start_ok`
    (a predicate on Meta-World's raw observation) redraws initial states, to keep the scripted
    expert reliable where Meta-World's full variation makes it fail.
    """

    name: str
    description: str
    max_steps: int
    env_name: str = ""
    fixed_goal: tuple[float, float, float] | None = None
    ranges: tuple[tuple[int, float, float], ...] = ()
    hide_goal: bool = False
    start_ok: Callable[[np.ndarray], bool] | None = None

    @property
    def mw_name(self) -> str:
        return self.env_name or f"{self.name}-v3"

    def spec(self) -> TaskSpec:
        return TaskSpec(self.name, self.description, self.max_steps, self.mw_name)


def _wrench_aligned(raw: np.ndarray) -> bool:
    """disassemble: the nut settled with its wrench along +x of the peg (within 30 degrees).

    The expert grasps the wrench from straight above with the fingers closing along y; when the
    nut settles rotated, the closing fingers land on the handle and the grasp fails.
    """
    dx, dy = raw[4:6] - raw[36:38]
    return abs(np.degrees(np.arctan2(dy, dx))) <= 30.0


# Variation fixes, measured with benchmarks/bench_experts.py (Meta-World's full range -> fixed):
#   door-open    door x in [0, 0.1] -> [0.03, 0.1]: the expert misses the handle near x = 0
#                (0.90 -> 1.00 over 20 seeds; 0.98 -> 1.00 over 100/200)
#   disassemble  initial states whose nut settled rotated are redrawn (0.95 -> 1.00 over 50 seeds)
#   shelf-place  puck y in [0.5, 0.6] -> [0.54, 0.6]: close to the robot the expert knocks the
#                puck off while lifting (0.95 -> 0.99 over 100 seeds)
#   stick-pull   goal x in [0.35, 0.45] -> [0.35, 0.43]: beyond 0.43 the pull end is out of the
#                hand's reach (0.92 -> 0.98 over 100 seeds)
_SHELF_PLACE_FIX = ((1, 0.54, 0.6),)
_STICK_PULL_FIX = ((3, 0.35, 0.43),)
# Step limits: Meta-World's standard is 500. Each task's limit is 1.5-2x the longest expert
# episode measured over 20-50 seeds (benchmarks/bench_experts.py prints both), rounded up to 50
# and at least 150: learned policies slower than the expert keep room, while failed CPU
# rollouts (which run to the limit) stay short.
RLB15 = (
    MetaWorldTask("door-close", "close the door", 150),
    MetaWorldTask("pick-place", "pick up the puck and place it at the goal", 150),
    MetaWorldTask("faucet-open", "turn the faucet handle open", 150),
    MetaWorldTask("door-open", "open the door", 200, ranges=((0, 0.03, 0.1),)),
    MetaWorldTask("bin-picking", "move the cube from one bin to the other", 350),
    MetaWorldTask("lever-pull", "pull the lever up", 200),
    MetaWorldTask("window-open", "slide the window open", 150),
    MetaWorldTask("assembly", "put the ring onto the peg", 200),
    MetaWorldTask("push", "push the puck to the goal", 150),
    MetaWorldTask("window-close", "slide the window closed", 150),
    MetaWorldTask("shelf-place", "put the puck on the shelf", 400, ranges=_SHELF_PLACE_FIX),
    MetaWorldTask("drawer-open", "open the drawer", 150),
    MetaWorldTask("pick-out-of-hole", "pick the peg out of the hole", 250),
    MetaWorldTask("disassemble", "take the ring off the peg", 350, start_ok=_wrench_aligned),
    MetaWorldTask("coffee-push", "push the mug under the coffee machine", 150),
)
RLB15_FOLDS = (
    ("door-close", "pick-place", "faucet-open"),
    ("door-open", "bin-picking", "lever-pull"),
    ("window-open", "assembly", "push"),
    ("window-close", "shelf-place", "drawer-open"),
    ("pick-out-of-hole", "disassemble", "coffee-push"),
)

# Scene A (reach/push/pick-place) and scene B (their wall versions) share one goal point each.
_GOAL_A = (0.0, 0.85, 0.05)
_GOAL_B = (0.0, 0.87, 0.05)
GOAL10 = (
    MetaWorldTask(
        "reach", "reach for the far spot on the table", 150, fixed_goal=_GOAL_A, hide_goal=True
    ),
    MetaWorldTask("push", "push the puck to the far spot", 150, fixed_goal=_GOAL_A, hide_goal=True),
    MetaWorldTask(
        "pick-place",
        "pick up the puck and lift it to the far spot",
        150,
        fixed_goal=_GOAL_A,
        hide_goal=True,
    ),
    MetaWorldTask(
        "reach-wall", "reach over the wall to the far spot", 150, fixed_goal=_GOAL_B, hide_goal=True
    ),
    MetaWorldTask(
        "push-wall",
        "push the puck around the wall to the far spot",
        200,
        fixed_goal=_GOAL_B,
        hide_goal=True,
    ),
    MetaWorldTask(
        "pick-place-wall",
        "lift the puck over the wall to the far spot",
        350,
        fixed_goal=_GOAL_B,
        hide_goal=True,
    ),
    MetaWorldTask("stick-push", "push the thermos away with the stick", 150, hide_goal=True),
    MetaWorldTask(
        "stick-pull",
        "pull the thermos back with the stick",
        350,
        ranges=_STICK_PULL_FIX,
        hide_goal=True,
    ),
    MetaWorldTask("faucet-open", "turn the faucet handle open", 150, hide_goal=True),
    MetaWorldTask("faucet-close", "turn the faucet handle closed", 150, hide_goal=True),
)
GOAL10_FOLDS = (
    ("push", "stick-pull"),
    ("pick-place-wall", "faucet-open"),
    ("reach", "push-wall"),
    ("pick-place", "faucet-close"),
    ("reach-wall", "stick-push"),
)

CW10 = (
    MetaWorldTask("hammer", "hammer the nail into the wall", 200),
    MetaWorldTask("push-wall", "push the puck past the wall to the goal", 200),
    MetaWorldTask("faucet-close", "turn the faucet handle closed", 150),
    MetaWorldTask("push-back", "pull the puck back to the goal", 500),
    MetaWorldTask("stick-pull", "pull the thermos with the stick", 350, ranges=_STICK_PULL_FIX),
    MetaWorldTask("handle-press-side", "press the handle down from the side", 150),
    MetaWorldTask("push", "push the puck to the goal", 150),
    MetaWorldTask("shelf-place", "put the puck on the shelf", 400, ranges=_SHELF_PLACE_FIX),
    MetaWorldTask("window-close", "slide the window closed", 150),
    MetaWorldTask("peg-unplug-side", "unplug the peg from the side", 250),
)

_TABLES: dict[str, dict[str, MetaWorldTask]] = {
    "mw-rlb15": {t.name: t for t in RLB15},
    "mw-goal10": {t.name: t for t in GOAL10},
    "cw10": {t.name: t for t in CW10},
}


def _set_reset_space(env: Any, task: MetaWorldTask) -> None:
    """Pin or narrow dimensions of the env's reset space (what `reset` samples from)."""
    space = env._random_reset_space
    low, high = space.low.copy(), space.high.copy()
    if task.fixed_goal is not None:
        low[-3:] = high[-3:] = np.asarray(task.fixed_goal)
    for i, lo, hi in task.ranges:
        low[i], high[i] = lo, hi
    env._random_reset_space = gym.spaces.Box(low, high, dtype=np.float64)


class MetaWorldSkillEnv(SkillEnv):
    """One Meta-World task behind the COLADA environment contract (see the module docstring)."""

    def __init__(self, task: TaskSpec, options: EnvOptions, mw_task: MetaWorldTask) -> None:
        from metaworld.env_dict import ALL_V3_ENVIRONMENTS
        from metaworld.policies import ENV_POLICY_MAP

        check_cameras(options.cameras, CAMERAS, f"Meta-World task '{task.name}'")
        if mw_task.mw_name not in ALL_V3_ENVIRONMENTS:
            raise EnvError(
                f"Meta-World has no environment '{mw_task.mw_name}' (task '{task.name}')"
            )
        self.task = task
        self.options = options
        self.mw_task = mw_task
        env = ALL_V3_ENVIRONMENTS[mw_task.mw_name]()
        # MT1-style sampling without Meta-World's pickled Task objects: every reset draws a new
        # object/goal vector from the env's own seeded generator.
        env._freeze_rand_vec = False
        env.seeded_rand_vec = True
        env._set_task_called = True
        env._partially_observable = False  # the expert always sees the goal
        env.__dict__.pop("sawyer_observation_space", None)  # cached with the old observability
        _set_reset_space(env, mw_task)
        self._env = env
        self._expert = ENV_POLICY_MAP[mw_task.mw_name]()
        self.goal_in_state = options.goal and not mw_task.hide_goal
        if mw_task.hide_goal:
            self._hide_goal_markers()
        self._renderers: dict[int, CameraRenderer] = {}
        self._raw_obs: np.ndarray | None = None
        self._steps = 0
        self._noise_rng = np.random.default_rng(options.seed)
        env.seed(options.seed)

        state_dim = HAND_DIM + GRIPPER_DIM
        state_dim += OBJECT_DIM if options.object_state else 0
        state_dim += GOAL_DIM if self.goal_in_state else 0
        spaces: dict[str, gym.Space] = {
            "state": gym.spaces.Box(-np.inf, np.inf, (state_dim,), dtype=np.float32)
        }
        size = options.image_size
        for cam in options.cameras:
            spaces[f"{cam}_rgb"] = gym.spaces.Box(0, 255, (size, size, 3), dtype=np.uint8)
        self.observation_space = gym.spaces.Dict(spaces)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (4,), dtype=np.float32)

    # -- facts --------------------------------------------------------------------------
    @property
    def fps(self) -> float:
        """Control rate in Hz: one step is `frame_skip` physics steps."""
        return 1.0 / (float(self._env.model.opt.timestep) * self._env.frame_skip)

    @property
    def model(self) -> Any:
        return self._env.model

    @property
    def data(self) -> Any:
        return self._env.data

    @property
    def goal_position(self) -> np.ndarray:
        """Where the goal is (privileged; hidden from `state` in mw-goal10)."""
        return np.asarray(self._env._target_pos, dtype=np.float64).copy()

    # -- gymnasium API --------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Start an episode. A seed fixes the initial state and the action noise."""
        super().reset(seed=seed)
        if seed is not None:
            self._env.seed(int(seed))
            self._noise_rng = np.random.default_rng(int(seed))
        raw, _ = self._env.reset()
        check = self.mw_task.start_ok
        for _ in range(50):  # redraws continue the seeded generator, so they stay deterministic
            if check is None or check(raw):
                break
            raw, _ = self._env.reset()
        self._raw_obs = raw
        self._steps = 0
        return self._observe(), {"success": False}

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Apply one action; `info["success"]` says whether the task is solved at this step."""
        if self._raw_obs is None:
            raise EnvError(f"task '{self.task.name}': call reset() before step()")
        if self._steps >= self.task.max_steps:
            raise EnvError(
                f"task '{self.task.name}': episode ended after {self._steps} steps; call reset()"
            )
        act = np.asarray(action, dtype=np.float64).reshape(-1)
        if act.shape != (4,):
            raise EnvError(
                f"task '{self.task.name}': expected an action of 4 floats, got shape {act.shape}"
            )
        if not np.isfinite(act).all():
            raise EnvError(f"task '{self.task.name}': action contains NaN or inf")
        if self.options.action_noise > 0:
            act = act + self._noise_rng.normal(0.0, self.options.action_noise, size=4)
        act = np.clip(act, -1.0, 1.0)
        raw, reward, _, _, info = self._env.step(act.astype(np.float32))
        self._raw_obs = raw
        self._steps += 1
        success = bool(info.get("success", 0.0))
        truncated = self._steps >= self.task.max_steps
        out = {"success": success, "steps": self._steps}
        return self._observe(), float(reward), False, truncated, out

    def expert_action(self) -> np.ndarray:
        """The scripted expert's action for the current state (it sees the true goal)."""
        if self._raw_obs is None:
            raise EnvError(f"task '{self.task.name}': call reset() before expert_action()")
        with warnings.catch_warnings():
            # Meta-World's experts warn when their gains saturate; the env clips anyway.
            warnings.simplefilter("ignore")
            action = self._expert.get_action(self._raw_obs)
        return np.clip(np.asarray(action, dtype=np.float32), -1.0, 1.0)

    def render_camera(self, camera: str, size: int | None = None) -> np.ndarray:
        """An upright uint8 [size, size, 3] picture from a Meta-World camera."""
        check_cameras([camera], CAMERAS, f"Meta-World task '{self.task.name}'")
        size = int(size or self.options.image_size)
        renderer = self._renderers.get(size)
        if renderer is None:
            renderer = CameraRenderer(self._env.model, size, flip180=FLIPPED_CAMERAS)
            self._renderers[size] = renderer
        return renderer.render(self._env.data, camera)

    def render(self) -> np.ndarray:
        """Gymnasium's rgb_array render: the first configured camera, else the default one."""
        cam = self.options.cameras[0] if self.options.cameras else DEFAULT_CAMERA
        return self.render_camera(cam)

    def close(self) -> None:
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()
        self._env.close()

    # -- internals ------------------------------------------------------------------------
    def _observe(self) -> dict[str, np.ndarray]:
        raw = self._raw_obs
        assert raw is not None
        parts = [raw[: HAND_DIM + GRIPPER_DIM]]
        if self.options.object_state:
            parts.append(raw[4:18])
        if self.goal_in_state:
            parts.append(self.goal_position)
        obs = {"state": np.concatenate(parts).astype(np.float32)}
        for cam in self.options.cameras:
            obs[f"{cam}_rgb"] = self.render_camera(cam)
        return obs

    def _hide_goal_markers(self) -> None:
        import mujoco

        model = self._env.model
        for i in range(model.nsite):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, i) or ""
            if name.startswith("goal"):
                model.site_rgba[i, 3] = 0.0


def make_metaworld_env(suite: str, task: TaskSpec, options: EnvOptions) -> MetaWorldSkillEnv:
    """The factory registered for each Meta-World suite."""
    return MetaWorldSkillEnv(task, options, _TABLES[suite][task.name])


def metaworld_task(suite: str, name: str) -> MetaWorldTask:
    """The build recipe of one task (reset-space fixes, fixed goal, step limit)."""
    return _TABLES[suite][name]


def _register(name: str, description: str, tasks: Sequence[MetaWorldTask], folds: tuple) -> None:
    register_suite(
        SuiteSpec(
            name=name,
            description=description,
            tasks=tuple(t.spec() for t in tasks),
            folds=folds,
            cameras=CAMERAS,
            factory=partial(make_metaworld_env, name),
        )
    )


_register(
    "mw-rlb15",
    "Meta-World analogues of the paper's 15 RLBench tasks, five folds of 3",
    RLB15,
    RLB15_FOLDS,
)
_register(
    "mw-goal10",
    "10 tasks in 4 shared scenes with the goal hidden (LIBERO-goal-like), five folds of 2",
    GOAL10,
    GOAL10_FOLDS,
)
_register("cw10", "Continual World's 10-task sequence", CW10, ())
