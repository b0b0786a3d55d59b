"""Which stacks a placing skill fails on: a person lays the bottom bread and each combination of
fillings on the plate (`KitchenScene.apply_by_person`, the session's precondition with the
robot's imprecision taken out), then the skill's policy runs the way a session runs it (go
home, the skill, every action through the safety monitor). Tables come from the session range
of layout seeds (envs/seeds.py), the same tables for every combination.

    python benchmarks/bench_kitchen_stacks.py --library src/colada/agents/libraries/kitchen-act-lora-cpu-d100-v10
        [--skill place-top-bread] [--tables 6] [--fillings 2 3] [--threads 1] [--seed 0]

Prints one row per combination: its success with n and the 95% Wilson interval.
"""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path

import torch

from colada.agents.agent import run_step
from colada.agents.demo import kitchen_limits
from colada.agents.safety import SafetyMonitor
from colada.bench.metrics import format_rate
from colada.envs import get_suite
from colada.envs.kitchen import KitchenScene
from colada.envs.seeds import layout_seeds
from colada.skills.library import SkillLibrary

FILLINGS = ("add-ham", "add-cheese", "add-lettuce", "add-tomato")


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--library", type=Path, required=True, help="a kitchen library")
    ap.add_argument("--skill", default="place-top-bread", help="the placing skill to run")
    ap.add_argument("--tables", type=int, default=6, help="table layouts per combination")
    ap.add_argument(
        "--fillings", type=int, nargs="+", default=[2, 3], help="how many fillings a stack has"
    )
    ap.add_argument("--threads", type=int, default=1, help="torch threads")
    ap.add_argument("--seed", type=int, default=0, help="run seed: fixes the tables")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    lib = SkillLibrary.open(args.library, device="cpu")
    limit = get_suite("kitchen").task(args.skill).max_steps
    others = [f for f in FILLINGS if f != args.skill]
    print(f"| {args.skill} after a person's stack of | success [95% Wilson] (k/n) |")
    print("|---|---|")
    scene = KitchenScene()
    try:
        for k in args.fillings:
            for combo in itertools.combinations(others, k):
                ok = 0
                for table in layout_seeds("session", args.seed, args.tables, task=args.skill):
                    scene.reset(seed=table)
                    monitor = SafetyMonitor.watching(scene, kitchen_limits())
                    for step in ("place-bottom-bread", *combo):
                        scene.apply_by_person(step)
                    ok += run_step(scene, lib.policy(args.skill), args.skill, monitor, limit)[0]
                names = ", ".join(c.removeprefix("add-") for c in combo)
                print(f"| {names} | {format_rate(ok, args.tables)} |", flush=True)
    finally:
        scene.close()


if __name__ == "__main__":
    main()
