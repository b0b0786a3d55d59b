"""How well the demo's robot does each kitchen skill: pretrain a library the way `colada demo`
does (every skill but the scenarios' unknown ones), roll each pretrained skill out in its own
environment, then learn each unknown skill from five simulated-teleoperator demonstrations (as
in a session) and roll it out too.

    python benchmarks/bench_kitchen_skills.py [--episodes 10] [--demos 20] [--threads 0]

Prints a table of successes per skill with the training times. A sandwich needs every one of
its steps, so its success is about the product of its steps' rates.
"""

from __future__ import annotations

import argparse
import functools
import tempfile
import time
from pathlib import Path

import torch

from colada.agents.demo import PRETRAIN_DEMOS
from colada.agents.pretraining import pretrain_suite
from colada.agents.scenarios import DEMO_UNKNOWN
from colada.agents.user import scripted_demonstration
from colada.envs import EnvOptions, get_suite
from colada.envs.rollout import evaluate
from colada.skills.library import SkillLibrary, open_policy

SUITE = "kitchen"


def success_rate(lib: SkillLibrary, skill: str, episodes: int) -> float:
    factory = functools.partial(open_policy, str(lib.root), device="cpu")
    return evaluate(factory, SUITE, [skill], episodes, EnvOptions())["skills"][skill]["success_rate"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=10, help="evaluation episodes per skill")
    ap.add_argument("--demos", type=int, default=PRETRAIN_DEMOS, help="demonstrations per pretrained skill")
    ap.add_argument("--teach", type=int, default=5, help="demonstrations per unknown skill")
    ap.add_argument("--steps", type=int, help="pretraining steps (default: the cpu recipe)")
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    ap.add_argument("--cache", type=Path, help="demonstration cache (default: a fresh temporary folder)")
    ap.add_argument("--unknown", nargs="+", default=list(DEMO_UNKNOWN),
                    help="skills left out of pretraining and learned from --teach demonstrations "
                         "(default: the demo scenarios' unknown skills)")
    args = ap.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    work = Path(tempfile.mkdtemp(prefix="colada-bench-kitchen-"))
    tasks = [t for t in get_suite(SUITE).task_names if t not in args.unknown]
    t0 = time.perf_counter()
    lib, result = pretrain_suite(work / "lib", SUITE, tasks=tasks, demos=args.demos, steps=args.steps, device="cpu",
                                 progress=False, demo_cache=args.cache or work / "demos")
    pretrain_s = time.perf_counter() - t0
    print(f"recorded and pretrained {len(tasks)} skills in {pretrain_s:.0f} s "
          f"({result.steps} steps, {result.seconds:.0f} s training, final loss {result.final_loss:.3f})", flush=True)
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


if __name__ == "__main__":
    main()
