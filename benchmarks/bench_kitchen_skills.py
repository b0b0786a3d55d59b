"""How well the demo's robot does each kitchen skill: pretrain a library the way `colada demo`
does (every skill but the scenarios' unknown ones), roll each pretrained skill out in its own
environment, then learn each unknown skill from five simulated-teleoperator demonstrations (as
in a session) and roll it out too. Last, make each scenario's sandwich from `--sandwiches`
fresh table layouts the way a session does (go home, the skill's policy, the safety monitor, the
next step from whatever the last one left), which is where imprecise steps show.

    python benchmarks/bench_kitchen_skills.py [--episodes 10] [--sandwiches 10] [--threads 0]
        [--library ~/.cache/colada/libraries/kitchen-act-lora-cpu-d20-v4]   # skip pretraining

Prints a table of successes per skill with the training times, and per sandwich the success of
each step and of the whole sandwich.
"""

from __future__ import annotations

import argparse
import functools
import shutil
import tempfile
import time
from pathlib import Path

import torch

from colada.agents.agent import go_home, run_policy
from colada.agents.demo import PRETRAIN_DEMOS, kitchen_limits
from colada.agents.pretraining import pretrain_suite
from colada.agents.safety import SafetyMonitor
from colada.agents.scenarios import DEMO_UNKNOWN, SCENARIOS
from colada.agents.user import scripted_demonstration
from colada.envs import EnvOptions, get_suite
from colada.envs.kitchen import KitchenScene, get_sandwich, sandwich_success
from colada.envs.rollout import evaluate
from colada.skills.library import SkillLibrary, open_policy

SUITE = "kitchen"


def success_rate(lib: SkillLibrary, skill: str, episodes: int) -> float:
    factory = functools.partial(open_policy, str(lib.root), device="cpu")
    return evaluate(factory, SUITE, [skill], episodes, EnvOptions())["skills"][skill]["success_rate"]


def make_sandwiches(lib: SkillLibrary, sandwich: str, layouts: int) -> tuple[list[float], float]:
    """Each step's success rate and the whole sandwich's over `layouts` fresh tables."""
    suite = get_suite(SUITE)
    skills = get_sandwich(sandwich).skills
    done = [0] * len(skills)
    whole = 0
    scene = KitchenScene()
    try:
        for layout in range(layouts):
            scene.reset(seed=10_000 + layout)
            monitor = SafetyMonitor.watching(scene, kitchen_limits())
            ok = []
            for skill in skills:
                stop = go_home(scene, monitor)
                success = False
                if stop is None:
                    success, _, stop = run_policy(scene, lib.policy(skill), skill, monitor,
                                                  suite.task(skill).max_steps)
                ok.append(success)
            done = [d + o for d, o in zip(done, ok)]
            whole += all(ok) and sandwich_success(scene, sandwich)
    finally:
        scene.close()
    return [d / layouts for d in done], whole / layouts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=10, help="evaluation episodes per skill")
    ap.add_argument("--demos", type=int, default=PRETRAIN_DEMOS, help="demonstrations per pretrained skill")
    ap.add_argument("--teach", type=int, default=5, help="demonstrations per unknown skill")
    ap.add_argument("--steps", type=int, help="pretraining steps (default: the cpu recipe)")
    ap.add_argument("--sandwiches", type=int, default=10, help="table layouts per scenario's sandwich (0: none)")
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    ap.add_argument("--library", type=Path, help="an already pretrained kitchen library to measure instead")
    ap.add_argument("--cache", type=Path, help="demonstration cache (default: a fresh temporary folder)")
    ap.add_argument("--unknown", nargs="+", default=list(DEMO_UNKNOWN),
                    help="skills left out of pretraining and learned from --teach demonstrations "
                         "(default: the demo scenarios' unknown skills)")
    args = ap.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    work = Path(tempfile.mkdtemp(prefix="colada-bench-kitchen-"))
    tasks = [t for t in get_suite(SUITE).task_names if t not in args.unknown]
    if args.library:  # measure a library already pretrained (on a copy: the unknown skills are learned into it)
        shutil.copytree(args.library, work / "lib")
        lib = SkillLibrary.open(work / "lib", device="cpu")
        tasks = [t for t in tasks if t in lib.names]
        print(f"using {args.library}: {', '.join(tasks)}", flush=True)
    else:
        t0 = time.perf_counter()
        lib, result = pretrain_suite(work / "lib", SUITE, tasks=tasks, demos=args.demos, steps=args.steps,
                                     device="cpu", progress=False, demo_cache=args.cache or work / "demos")
        pretrain_s = time.perf_counter() - t0
        print(f"recorded and pretrained {len(tasks)} skills in {pretrain_s:.0f} s ({result.steps} steps, "
              f"{result.seconds:.0f} s training, final loss {result.final_loss:.3f})", flush=True)
    rows: list[tuple[str, str, float, str]] = []
    for skill in tasks:
        rate = success_rate(lib, skill, args.episodes)
        rows.append((skill, f"pretrained ({args.demos} demos)", rate, ""))
        print(f"{skill}: {rate:.2f}", flush=True)
    for skill in args.unknown:
        demos, seed = [], 0
        while len(demos) < args.teach:
            demo = scripted_demonstration(SUITE, skill, 50_000 + seed)
            seed += 1
            if demo is not None:
                demos.append(demo)
        t1 = time.perf_counter()
        learned = lib.learn(skill, skill.replace("-", " "), demos, progress=False)
        learn_s = time.perf_counter() - t1
        rate = success_rate(lib, skill, args.episodes)
        rows.append((skill, f"learned ({args.teach} demos)", rate, f"{learn_s:.0f} s, {learned.steps} steps"))
        print(f"{skill}: {rate:.2f} (learned in {learn_s:.0f} s)", flush=True)
    print(f"\n## Kitchen skills, {args.episodes} episodes each, {torch.get_num_threads()} torch threads\n")
    print("| skill | how | success | learning |")
    print("|---|---|---|---|")
    for skill, how, rate, note in rows:
        print(f"| {skill} | {how} | {rate:.2f} | {note} |")
    if args.sandwiches <= 0:
        return
    for scenario in SCENARIOS.values():
        steps, whole = make_sandwiches(lib, scenario.sandwich, args.sandwiches)
        skills = get_sandwich(scenario.sandwich).skills
        print(f"\n## The {scenario.sandwich} sandwich, whole sessions of robot steps, {args.sandwiches} layouts\n")
        print("| " + " | ".join(skills) + " | whole sandwich |")
        print("|" + "---|" * (len(skills) + 1))
        print("| " + " | ".join(f"{r:.2f}" for r in steps) + f" | {whole:.2f} |")


if __name__ == "__main__":
    main()
