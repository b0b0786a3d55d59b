"""The learning loop on CPU with state observations, timed stage by stage:

    record 50 demonstrations of each of 3 tasks -> pretrain -> evaluate them -> learn a fourth
    task from 5 demonstrations -> evaluate all four on 20 episodes

    python benchmarks/bench_learning_loop.py [--suite mw-rlb15] [--pretrain window-open push window-close]
                                             [--new door-close] [--demos 50] [--new-demos 5] [--episodes 20]

Targets (issue 3): the new skill reaches >= 0.6 success, learning it takes <= 3 minutes on two
cores, and the pre-trained skills keep their success exactly (ACT-LoRA trains only the new
adapter, and evaluation episodes are seeded, so their rollouts are bitwise the same).
Demonstrations come from recording-range layouts and evaluations from evaluation-range ones
(envs/seeds.py); success rates print with their 95% Wilson interval and n.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import torch

from colada.agents.pretraining import pretrain_suite
from colada.bench.metrics import format_rate
from colada.envs import EnvOptions, get_suite
from colada.envs.record import demonstrations
from colada.envs.rollout import evaluate
from colada.skills.library import LibraryPolicies


def _rate(skill: dict) -> str:
    return format_rate(sum(skill["successes"]), skill["n"])


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--suite", default="mw-rlb15")
    ap.add_argument("--pretrain", nargs="+", default=["window-open", "push", "window-close"])
    ap.add_argument("--new", default="door-close")
    ap.add_argument("--demos", type=int, default=50)
    ap.add_argument("--new-demos", type=int, default=5)
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--pretrain-steps", type=int)
    ap.add_argument("--learn-steps", type=int)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    out = args.out or Path(tempfile.mkdtemp(prefix="colada-loop-"))
    cache = out / "demos"
    suite = get_suite(args.suite)
    options = EnvOptions()
    times: dict[str, float] = {}

    t0 = time.perf_counter()
    for task in args.pretrain:
        demonstrations(args.suite, task, args.demos, options, demo_cache=cache)
    new_demos = demonstrations(
        args.suite, args.new, args.new_demos, options, seed=99, demo_cache=cache
    )
    times["record"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    lib, _ = pretrain_suite(
        out / "lib",
        args.suite,
        tasks=args.pretrain,
        demos=args.demos,
        steps=args.pretrain_steps,
        device="cpu",
        overwrite=True,
        progress=False,
        demo_cache=cache,
    )
    times["pretrain"] = time.perf_counter() - t0

    factory = LibraryPolicies(out / "lib")
    t0 = time.perf_counter()
    before = evaluate(factory, args.suite, args.pretrain, args.episodes, options)
    times["evaluate pretrained"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    recipe = lib.recipe("learn")
    if args.learn_steps:
        from dataclasses import replace

        recipe = replace(recipe, steps=args.learn_steps)
    lib.learn(args.new, suite.task(args.new).description, new_demos, train=recipe, progress=False)
    times["learn new skill"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    after = evaluate(factory, args.suite, [*args.pretrain, args.new], args.episodes, options)
    times["evaluate all"] = time.perf_counter() - t0

    print(
        f"\n{args.suite}: pretrained on {', '.join(args.pretrain)} ({args.demos} demos each), "
        f"learned {args.new} from {args.new_demos}; {args.episodes} episodes per skill; "
        f"{torch.get_num_threads()} torch thread(s)\n"
    )
    print("| stage | seconds |\n|---|---|")
    for stage, s in times.items():
        print(f"| {stage} | {s:.1f} |")
    print(
        "\n| skill | success before learning | success after learning | unchanged |\n|---|---|---|---|"
    )
    for task in args.pretrain:
        b, a = before["skills"][task], after["skills"][task]
        print(f"| {task} | {_rate(b)} | {_rate(a)} | {b['successes'] == a['successes']} |")
    print(f"| {args.new} (new) | - | {_rate(after['skills'][args.new])} | - |")
    print(f"\nlibrary: {out / 'lib'}")


if __name__ == "__main__":
    main()
