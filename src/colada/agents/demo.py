"""`colada demo`: a whole session in the simulated kitchen with a simulated user.

The first run pretrains a library on the kitchen's skills except the scenarios' unknown ones
and keeps it in the user's cache; later runs reuse it. The COLADA agent works on its own copy
(its memory), so what it learns in one session is there in the next - the seed's phase two -
while the two baselines always start from the pretrained library. Each session's table is a
new session-range layout (envs/seeds.py: session k of a seed starts from
`layout_seed("session", seed, k)`), never one a demonstration was recorded from.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from colada.agents.agent import STRATEGIES, Agent, AgentConfig
from colada.agents.pretraining import pretrain_suite
from colada.agents.safety import SafetyLimits
from colada.agents.scenarios import DEFAULT_SCENARIO, DEMO_UNKNOWN, Scenario, get_scenario
from colada.agents.session import SessionClock, SessionRecord
from colada.agents.user import SimulatedUser, User, UserTiming
from colada.dialog import DialogManager, load_domain, make_planner
from colada.dialog.utterance import Utterance
from colada.envs import EnvOptions, get_suite
from colada.envs.record import cache_dir
from colada.envs.seeds import layout_seed
from colada.errors import ConfigError, LibraryError
from colada.io import write_json_atomic
from colada.skills.library import SkillLibrary

DEMO_SUITE = "kitchen"
# Per pretrained skill, and the pretraining's steps (batch 128). 100 demonstrations and 12000
# steps lifted the pretrained skills on 20 unseen layouts each from 98/120 (50 and 6000) to
# 114/120, where 50 and 12000 gave 100/120: the layouts, not the steps (docs/kitchen.md).
PRETRAIN_DEMOS = 100
PRETRAIN_STEPS = 12000
# The vision robot's: 100 demonstrations and 8000 steps (batch 64) lifted its pretrained skills
# on 20 unseen layouts each from 84/120 (50 and 4000) to 98/120; 100 and 4000 gave 67/120
# (docs/vision.md).
VISION_PRETRAIN_DEMOS = 100
VISION_PRETRAIN_STEPS = 8000
# Pretraining demonstrations are recorded DART-style: the executed hand is pushed off the
# expert's course by this much (x 1 cm per step, horizontally; `KitchenSkillEnv`) while the
# expert's clean action from each state is what is recorded, so the demonstrations show the
# recoveries a policy needs (a grasp that closed beside the slice opened and retried), which a
# noise-free expert, who never misses, never shows. At 0.7 every expert still succeeds.
PRETRAIN_NOISE = 0.7
# Bump when the demo's pretraining recipe changes, to rebuild caches (6: FR3 kitchen v7, seed
# ranges; 7: DART noise, kitchen v8; 8: the state robot's stats ignore entries that never varied,
# policies/normalize.py - its network is version 7's, its stats recomputed from the same demos;
# 9: one token per object of the state, `SuiteSpec.state_objects`; 10: PRETRAIN_DEMOS 100 and
# PRETRAIN_STEPS 12000).
LIBRARY_VERSION = 10
# The vision robot's library (7: its stats as they were; 8: VISION_PRETRAIN_DEMOS 100 and
# VISION_PRETRAIN_STEPS 8000).
VISION_LIBRARY_VERSION = 8
# `colada demo --vision`: the robot sees the kitchen only through its three cameras (64 px) and
# its own joints; a small CNN learns to see with the base in pretraining (policies/backbone.py).
VISION_IMAGE_SIZE = 64
VISION_BACKBONE = "conv"
VISION_VERSION = 1  # bump when the vision library's recipe changes
# The default libraries (default --pretrain-steps, --pretrain-demos and seed) ship inside the
# package, so a first `colada demo` need not pretrain (state: 16 min on one core from cached
# demonstrations, ~24 with recording them; vision: 22 min). Each was built by
# `pretrained_library` itself; its manifest's `base.pretraining` and its skills' `train` entries
# say how. A name no shipped folder has is built on first use.
SHIPPED_LIBRARIES = Path(__file__).parent / "libraries"

Status = Callable[[str], None]


@dataclass(frozen=True)
class DemoOptions:
    agent: str = "colada"
    scenario: str = DEFAULT_SCENARIO
    planner: str = "rules"
    fresh: bool = False  # forget what the COLADA agent learned in earlier sessions
    seed: int = 0  # the participant: session layouts and the simulated user's takes
    pretrain_seed: int = 0  # the pretrained library's demonstrations and training
    demos: int = 5
    pretrain_steps: int | None = None
    pretrain_demos: int | None = None  # None: PRETRAIN_DEMOS, or VISION_PRETRAIN_DEMOS
    learn_steps: int | None = None
    device: str = "auto"
    video: Path | None = None
    cache: Path | None = None
    vision: bool = False  # images and proprioception only (VISION_*), no object poses
    timing: UserTiming = field(default_factory=UserTiming)

    def __post_init__(self) -> None:
        if self.agent not in STRATEGIES:
            raise ConfigError(f"unknown agent '{self.agent}' (known: {', '.join(STRATEGIES)})")
        get_scenario(self.scenario)


def kitchen_limits() -> SafetyLimits:
    """The kitchen's workspace box, its floor just above the table: a command that would put
    the fingertips into the table is stopped before it is executed."""
    from colada.envs.kitchen import TABLE_Z, WORKSPACE

    lo, hi = (np.asarray(b, dtype=float) for b in WORKSPACE)
    return SafetyLimits(workspace_lo=(lo[0], lo[1], TABLE_Z + 0.001), workspace_hi=tuple(hi))


def observation(vision: bool) -> EnvOptions:
    """What the demo's robot observes: the kitchen's state (joints, gripper, object poses), or
    with `vision` its three cameras and its own joints and gripper only."""
    if not vision:
        return EnvOptions()
    from colada.envs.kitchen import CAMERAS

    return EnvOptions(cameras=CAMERAS, image_size=VISION_IMAGE_SIZE, object_state=False)


def pretrained_library(
    cache: Path,
    *,
    steps: int | None,
    demos: int,
    seed: int,
    device: str,
    status: Status | None,
    vision: bool = False,
) -> Path:
    """The demo's pretrained library: in the cache, else copied from the shipped ones, else built."""
    kind = f"vision{VISION_VERSION}-" if vision else ""
    version = VISION_LIBRARY_VERSION if vision else LIBRARY_VERSION
    default_steps = VISION_PRETRAIN_STEPS if vision else PRETRAIN_STEPS
    steps = default_steps if steps is None else steps
    name = f"{DEMO_SUITE}-act-lora-cpu-{kind}d{demos}-v{version}"
    name += f"-s{steps}" if steps and steps != default_steps else ""
    name += f"-seed{seed}" if seed else ""
    path = cache / "libraries" / name
    shipped = SHIPPED_LIBRARIES / name
    if not (path / "manifest.json").exists() and (shipped / "manifest.json").exists():
        # Copied beside, then renamed: an interrupted copy never looks like a library.
        partial = path.with_name(path.name + ".partial")
        shutil.rmtree(partial, ignore_errors=True)
        shutil.copytree(shipped, partial)
        shutil.rmtree(path, ignore_errors=True)
        partial.rename(path)
        if status:
            status(f"using the pretrained library that ships with COLADA ({name})")
    tasks = [t for t in get_suite(DEMO_SUITE).task_names if t not in DEMO_UNKNOWN]
    if (path / "manifest.json").exists():
        try:
            missing = [t for t in tasks if t not in SkillLibrary.open(path, device="cpu").names]
            if not missing:
                return path
            reason = f"it lacks {', '.join(missing)}"
        except LibraryError as e:
            reason = str(e)
        if status:
            status(f"rebuilding the pretrained library ({reason})")
    if status:
        status(
            f"first run: pretraining the robot on {len(tasks)} kitchen skills ({', '.join(tasks)})"
        )
    seen = observation(vision)
    # Built beside, then renamed: an interrupted pretraining never looks like a library (a
    # library is created before it trains, so one stopped halfway would open, with no skills).
    partial = path.with_name(path.name + ".partial")
    pretrain_suite(
        partial,
        DEMO_SUITE,
        tasks=tasks,
        demos=demos,
        steps=steps,
        seed=seed,
        noise=PRETRAIN_NOISE,
        cameras=seen.cameras,
        image_size=seen.image_size if vision else None,
        object_state=seen.object_state,
        backbone=VISION_BACKBONE if vision else None,
        device=device,
        overwrite=True,
        progress=status is not None,
        status=status,
        demo_cache=cache / "demos",
        command="colada demo" + (" --vision" if vision else "") + " (its first run)",
    )
    shutil.rmtree(path, ignore_errors=True)
    partial.rename(path)
    return path


def _memory(cache: Path, agent: str, scenario: str) -> Path:
    return cache / "agents" / f"{agent}-{scenario}"


UserFactory = Callable[[Scenario, SessionClock, object], User]


def run_demo(
    options: DemoOptions,
    *,
    on_say: Callable[[Utterance], None] | None = None,
    status: Status | None = None,
    make_user: UserFactory | None = None,
) -> SessionRecord:
    """Run one session of `options.agent` on `options.scenario`; returns its record.

    `make_user(scenario, clock, scene)` gives the person (default: the `SimulatedUser`);
    `colada chat` passes one that reads a terminal or a microphone.
    """
    from colada.envs.kitchen import KitchenScene, get_sandwich, sandwich_success

    scenario: Scenario = get_scenario(options.scenario)
    cache = options.cache or cache_dir()
    base = pretrained_library(
        cache,
        steps=options.pretrain_steps,
        demos=options.pretrain_demos
        or (VISION_PRETRAIN_DEMOS if options.vision else PRETRAIN_DEMOS),
        seed=options.pretrain_seed,
        device=options.device,
        status=status,
        vision=options.vision,
    )
    who = scenario.name if make_user is None else "chat"
    memory = _memory(cache, options.agent, who + ("-vision" if options.vision else ""))
    if options.fresh and memory.exists():
        shutil.rmtree(memory)
    state_file = memory / "sessions.json"
    sessions = json.loads(state_file.read_text()) if state_file.exists() else {"sessions": 0}
    if options.agent == "colada":
        lib_dir = memory / "library"
        if not (lib_dir / "manifest.json").exists():
            shutil.rmtree(lib_dir, ignore_errors=True)
            shutil.copytree(base, lib_dir)
    else:
        lib_dir = base  # the baselines never learn, so they read the pretrained library
    library = SkillLibrary.open(lib_dir, device=options.device)

    clock = SessionClock()
    seen = observation(options.vision)
    scene = KitchenScene(
        cameras=seen.cameras, image_size=seen.image_size, object_state=seen.object_state
    )
    scene.reset(seed=layout_seed("session", options.seed, sessions["sessions"]))
    domain = load_domain(scenario.domain)
    dialog = DialogManager(
        domain, make_planner(options.planner, domain), skills=library.descriptions(), clock=clock
    )
    if make_user is None:
        user: User = SimulatedUser(
            scenario,
            clock,
            suite=DEMO_SUITE,
            do_step=scene.apply_by_person,
            timing=options.timing,
            seed=options.seed + sessions["sessions"],
            observe=seen,
        )
    else:
        user = make_user(scenario, clock, scene)
    frames: list[np.ndarray] = []

    def grab() -> None:  # one frame per control step the robot executes
        if len(frames) >= 20_000:
            return
        if not seen.cameras:
            frames.append(scene.render("front", 256))
            return
        # What the robot saw: the pictures its last step observed, side by side at their own size
        # (enlarged when written), not rendered a second time.
        seen_now = scene.last_observation
        frames.append(np.concatenate([seen_now[f"{cam}_rgb"] for cam in seen.cameras], axis=1))

    suite = get_suite(DEMO_SUITE)
    learn = (
        replace(library.recipe("learn"), steps=options.learn_steps) if options.learn_steps else None
    )
    agent = Agent(
        AgentConfig(strategy=options.agent, demos=options.demos, learn=learn),
        library,
        scene,
        dialog,
        user,
        clock,
        kitchen_limits(),
        max_steps=lambda skill: suite.task(skill).max_steps if skill in suite.task_names else 300,
        on_say=on_say,
        on_frame=grab if options.video else None,
        timing=options.timing,
    )
    record = SessionRecord(
        agent=options.agent,
        domain=scenario.domain,
        scenario=scenario.name if make_user is None else "chat",
        phase=sessions["sessions"] + 1,
    )
    # The simulated person wants the scenario's sandwich; a real one wants what they confirmed.
    wanted = get_sandwich(scenario.sandwich) if make_user is None else None
    try:
        agent.run(
            record,
            task_success=lambda: sandwich_success(scene, wanted or _kitchen_plan(record.plan)),
        )
    finally:
        if options.video and frames:
            from colada.envs.video import write_video

            scale = (
                max(1, 256 // seen.image_size) if seen.cameras else 1
            )  # as large as the front view
            record.learning["video"] = str(write_video(options.video, frames, fps=10, scale=scale))
        scene.close()
    sessions["sessions"] += 1
    write_json_atomic(state_file, sessions)
    return record


def _kitchen_plan(plan: list[str]) -> list[str]:
    from colada.envs.kitchen import SKILL_NAMES

    return [s for s in plan if s in SKILL_NAMES]
