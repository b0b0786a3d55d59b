"""How well the demo's robot does each kitchen skill: pretrain a library the way `colada demo`
does (every skill but the scenarios' unknown ones), roll each pretrained skill out in its own
environment, then learn each unknown skill from five simulated-teleoperator demonstrations (as
in a session) and roll it out too. Last, make each scenario's sandwich from `--sandwiches`
fresh table layouts the way a session does (go home, the skill's policy, the safety monitor, the
next step from whatever the last one left), which is where imprecise steps show.

What the demos taught: on the same layouts as each new skill's own rate, before learning it,
the base with no adapter (`SkillLibrary.base_policy`, normalized with the sibling's stats) and
the nearest sibling skill's adapter (the pretrained skill whose description the library's skill
matcher finds closest to the new skill's) are rolled out on the new skill's task.

Every layout is unseen: demonstrations come from the recording range of layout seeds, the
rollouts from the evaluation range and the sandwiches' tables from the session range
(envs/seeds.py), all fixed by `--seed`. Every success rate prints with n and its 95% Wilson
interval.

`--vision` runs all of it with the robot of `colada demo --vision`: front, top and wrist cameras
and its own joints and gripper, no object poses, and a CNN trained with the base.

    python benchmarks/bench_kitchen_skills.py [--episodes 20] [--sandwiches 10] [--threads 0] [--seed 0] [--vision]
        [--library src/colada/agents/libraries/kitchen-act-lora-cpu-d100-v10]    # skip pretraining
        [--steps N --learn-steps N]                                          # N small: a smoke run
        [--learned-only]                                  # only the learned skills' own rows
        [--vision --image-size 96]                        # the cameras at another resolution

Prints a table of successes per skill with the training times, and per sandwich the success of
each step and of the whole sandwich.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import torch

from colada.agents.agent import go_home, run_step
from colada.agents.demo import (
    PRETRAIN_DEMOS,
    PRETRAIN_NOISE,
    PRETRAIN_STEPS,
    VISION_BACKBONE,
    VISION_PRETRAIN_DEMOS,
    VISION_PRETRAIN_STEPS,
    kitchen_limits,
    observation,
)
from colada.agents.pretraining import pretrain_suite
from colada.agents.safety import SafetyMonitor
from colada.agents.scenarios import DEMO_UNKNOWN, SCENARIOS
from colada.bench.metrics import format_rate
from colada.envs import EnvOptions, get_suite
from colada.envs.kitchen import KitchenScene, get_sandwich, sandwich_success
from colada.envs.record import TELEOP_NOISE, scripted_demonstration
from colada.envs.rollout import PolicyFactory, evaluate
from colada.envs.seeds import layout_seeds
from colada.skills.library import LibraryPolicies, SkillLibrary
from colada.skills.matching import SkillMatcher

SUITE = "kitchen"


def successes(
    factory: PolicyFactory, skill: str, episodes: int, seed: int, options: EnvOptions | None = None
) -> tuple[int, int]:
    """(successes, n) of `factory(skill)` over `episodes` evaluation layouts of `skill`."""
    r = evaluate(factory, SUITE, [skill], episodes, options or EnvOptions(), seed=seed)["skills"][
        skill
    ]
    return sum(r["successes"]), r["n"]


def own_policy(lib: SkillLibrary) -> PolicyFactory:
    return LibraryPolicies(lib.root, device="cpu")


def nearest_sibling(lib: SkillLibrary, description: str, among: list[str]) -> tuple[str, float]:
    """Of the library skills `among`, the one whose description the skill matcher finds closest
    to `description`, and its similarity."""
    matcher = SkillMatcher(
        {k: v for k, v in lib.descriptions().items() if k in among}, threshold=-1.0
    )
    sims = matcher.similarities([description])[0]
    best = int(sims.argmax())
    return list(matcher.skills)[best], float(sims[best])


def before_demos(
    lib: SkillLibrary,
    skill: str,
    description: str,
    sibling: str,
    similarity: float,
    args: argparse.Namespace,
    seen: EnvOptions,
    rows: list[tuple[str, str, tuple[int, int], str]],
) -> None:
    """What the robot did on `skill`'s layouts before its demos: the base with no adapter, and
    the nearest sibling's adapter."""
    base = successes(
        lambda _task: lib.base_policy(sibling, description), skill, args.episodes, args.seed, seen
    )
    near = successes(lambda _task: lib.policy(sibling), skill, args.episodes, args.seed, seen)
    rows.append((skill, "before its demos: the base, no adapter", base, f"stats of {sibling}"))
    rows.append(
        (
            skill,
            f"before its demos: {sibling}'s adapter",
            near,
            f"nearest sibling, similarity {similarity:.2f}",
        )
    )
    print(
        f"{skill} before its demos: base {format_rate(*base)}, {sibling} {format_rate(*near)}",
        flush=True,
    )


def make_sandwiches(
    lib: SkillLibrary, sandwich: str, layouts: int, seed: int, options: EnvOptions | None = None
) -> tuple[list[int], int, list[str]]:
    """Each step's successes and the whole sandwich's over `layouts` fresh session tables, and
    the safety stops ("skill at step k: reason"; step 0 is the scripted go-home or tool fetch)."""
    suite = get_suite(SUITE)
    skills = get_sandwich(sandwich).skills
    done = [0] * len(skills)
    whole = 0
    stops: list[str] = []
    seen = options or EnvOptions()
    scene = KitchenScene(
        cameras=seen.cameras, image_size=seen.image_size, object_state=seen.object_state
    )
    try:
        for table in layout_seeds("session", seed, layouts, task=sandwich):
            scene.reset(seed=table)
            monitor = SafetyMonitor.watching(scene, kitchen_limits())
            ok = []
            for skill in skills:
                success, steps, stop = run_step(
                    scene, lib.policy(skill), skill, monitor, suite.task(skill).max_steps
                )
                ok.append(success)
                if stop:
                    stops.append(f"{skill} at step {steps}: {stop}")
            go_home(scene, monitor)  # the last step's tool goes back, as at the end of a session
            done = [d + o for d, o in zip(done, ok)]
            whole += all(ok) and sandwich_success(scene, sandwich)
    finally:
        scene.close()
    return done, whole, stops


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--episodes", type=int, default=20, help="evaluation layouts per skill (unseen)"
    )
    ap.add_argument(
        "--seed", type=int, default=0, help="run seed: fixes every layout and the pretraining"
    )
    ap.add_argument(
        "--demos",
        type=int,
        help="demonstrations per pretrained skill (default: the demo's, PRETRAIN_DEMOS, or "
        "VISION_PRETRAIN_DEMOS with --vision)",
    )
    ap.add_argument(
        "--noise",
        type=float,
        default=PRETRAIN_NOISE,
        help="DART action noise of the pretraining demonstrations (the demo's default)",
    )
    ap.add_argument("--teach", type=int, default=5, help="demonstrations per unknown skill")
    ap.add_argument(
        "--teach-noise",
        type=float,
        default=TELEOP_NOISE,
        help="action noise of the teaching demonstrations (default: the simulated "
        "teleoperator's, envs.record.TELEOP_NOISE; --noise's DART semantics)",
    )
    ap.add_argument(
        "--steps",
        type=int,
        help="pretraining steps (default: the demo's, PRETRAIN_STEPS, or "
        "VISION_PRETRAIN_STEPS with --vision)",
    )
    ap.add_argument(
        "--learn-steps", type=int, help="steps per learned skill (default: the cpu recipe)"
    )
    ap.add_argument(
        "--start-from-sibling",
        action="store_true",
        help="each learned skill's adapter starts as its nearest sibling's (default: B = 0)",
    )
    ap.add_argument(
        "--sandwiches", type=int, default=10, help="table layouts per scenario's sandwich (0: none)"
    )
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    ap.add_argument(
        "--library", type=Path, help="an already pretrained kitchen library to measure instead"
    )
    ap.add_argument(
        "--cache", type=Path, help="demonstration cache (default: a fresh temporary folder)"
    )
    ap.add_argument(
        "--vision",
        action="store_true",
        help="cameras and proprioception only, a CNN trained with the base (colada demo --vision)",
    )
    ap.add_argument(
        "--image-size",
        type=int,
        help="camera image side in pixels with --vision (default: the demo's, VISION_IMAGE_SIZE; "
        "with --library, the size that library's policy reads)",
    )
    ap.add_argument(
        "--unknown",
        nargs="+",
        default=list(DEMO_UNKNOWN),
        help="skills left out of pretraining and learned from --teach demonstrations "
        "(default: the demo scenarios' unknown skills)",
    )
    ap.add_argument(
        "--no-object-tokens",
        action="store_true",
        help="the whole state as one token, as before object tokens (SuiteSpec.state_objects)",
    )
    ap.add_argument(
        "--learned-only",
        action="store_true",
        help="roll out the learned skills alone: the pretrained skills and the before-demos rows "
        "are the library's, so a change in how a skill learns leaves them as they were",
    )
    args = ap.parse_args()
    if args.demos is None:
        args.demos = VISION_PRETRAIN_DEMOS if args.vision else PRETRAIN_DEMOS
    if args.steps is None:
        args.steps = VISION_PRETRAIN_STEPS if args.vision else PRETRAIN_STEPS
    if args.threads:
        torch.set_num_threads(args.threads)
    work = Path(tempfile.mkdtemp(prefix="colada-bench-kitchen-"))
    tasks = [t for t in get_suite(SUITE).task_names if t not in args.unknown]
    seen = observation(args.vision)
    if args.image_size:
        if not args.vision:
            ap.error("--image-size needs --vision")
        seen = replace(seen, image_size=args.image_size)
    if (
        args.library
    ):  # measure a library already pretrained (on a copy: the unknown skills are learned into it)
        shutil.copytree(args.library, work / "lib")
        lib = SkillLibrary.open(work / "lib", device="cpu")
        if args.vision:  # the library's own image size: an evaluation at another would be wrong
            if args.image_size and args.image_size != lib.model.image_size:
                ap.error(
                    f"--image-size {args.image_size}: {args.library} reads {lib.model.image_size} px"
                )
            seen = replace(seen, image_size=lib.model.image_size)
        tasks = [t for t in tasks if t in lib.names]
        print(f"using {args.library}: {', '.join(tasks)}", flush=True)
    else:
        t0 = time.perf_counter()
        lib, result = pretrain_suite(
            work / "lib",
            SUITE,
            tasks=tasks,
            demos=args.demos,
            steps=args.steps,
            seed=args.seed,
            noise=args.noise,
            device="cpu",
            progress=False,
            cameras=seen.cameras,
            image_size=seen.image_size if args.vision else None,
            object_state=seen.object_state,
            object_tokens=not args.no_object_tokens,
            backbone=VISION_BACKBONE if args.vision else None,
            demo_cache=args.cache or work / "demos",
        )
        pretrain_s = time.perf_counter() - t0
        print(
            f"recorded and pretrained {len(tasks)} skills in {pretrain_s:.0f} s ({result.steps} steps, "
            f"{result.seconds:.0f} s training, final loss {result.final_loss:.3f})",
            flush=True,
        )
    suite = get_suite(SUITE)
    rows: list[tuple[str, str, tuple[int, int], str]] = []
    for skill in [] if args.learned_only else tasks:
        k, n = successes(own_policy(lib), skill, args.episodes, args.seed, seen)
        rows.append((skill, f"pretrained ({args.demos} demos)", (k, n), ""))
        print(f"{skill}: {format_rate(k, n)}", flush=True)
    learn = replace(lib.recipe("learn"), steps=args.learn_steps) if args.learn_steps else None
    for skill in args.unknown:
        description = suite.task(skill).description
        # Before the demos, on the very layouts the learned skill is measured on.
        sibling, similarity = nearest_sibling(lib, description, tasks)  # a pretrained skill
        if not args.learned_only:
            before_demos(lib, skill, description, sibling, similarity, args, seen, rows)
        demos, take = [], 0
        while len(demos) < args.teach:
            demo = scripted_demonstration(
                SUITE, skill, 50_000 + 1_000 * args.seed + take, args.teach_noise, options=seen
            )
            take += 1
            if demo is not None:
                demos.append(demo)
        t1 = time.perf_counter()
        start = sibling if args.start_from_sibling else None
        learned = lib.learn(
            skill, description, demos, train=learn, progress=False, start_from=start
        )
        learn_s = time.perf_counter() - t1
        k, n = successes(own_policy(lib), skill, args.episodes, args.seed, seen)
        rows.append(
            (
                skill,
                f"learned ({args.teach} demos)",
                (k, n),
                f"{learn_s:.0f} s, {learned.steps} steps",
            )
        )
        print(f"{skill}: {format_rate(k, n)} (learned in {learn_s:.0f} s)", flush=True)
    seeing = "front, top and wrist cameras + proprioception" if args.vision else "state"
    print(
        f"\n## Kitchen skills, {args.episodes} unseen layouts each (seed {args.seed}), observing {seeing}, "
        f"{torch.get_num_threads()} torch threads, backbone {lib.model.backbone_weights}\n"
    )
    print("| skill | how | success [95% Wilson] (k/n) | note |")
    print("|---|---|---|---|")
    for skill, how, (k, n), note in rows:
        print(f"| {skill} | {how} | {format_rate(k, n)} | {note} |")
    if args.sandwiches <= 0:
        return
    for scenario in SCENARIOS.values():
        steps, whole, stops = make_sandwiches(
            lib, scenario.sandwich, args.sandwiches, args.seed, seen
        )
        skills = get_sandwich(scenario.sandwich).skills
        print(
            f"\n## The {scenario.sandwich} sandwich, whole sessions of robot steps, {args.sandwiches} layouts\n"
        )
        print("| " + " | ".join(skills) + " | whole sandwich |")
        print("|" + "---|" * (len(skills) + 1))
        n = args.sandwiches
        print("| " + " | ".join(format_rate(k, n) for k in steps) + f" | {format_rate(whole, n)} |")
        print(f"\n{len(stops)} safety stops" + "".join(f"\n- {s}" for s in stops))


if __name__ == "__main__":
    main()
