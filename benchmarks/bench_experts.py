"""Scripted-expert success per task over seeded episodes, and time per episode.

    python benchmarks/bench_experts.py                       # mw-rlb15 and mw-goal10, 20 episodes
    python benchmarks/bench_experts.py --suites cw10 --episodes 50 --workers 2

Episodes start from evaluation-range layouts (envs/seeds.py), as `colada eval`'s do.
Prints a table: success rate, its 95% Wilson interval, standard error, longest and median successful episode, and the
wall time per episode; exits 1 if any task is below --threshold (default 0.95).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from colada.bench.metrics import wilson_interval
from colada.envs import get_suite
from colada.envs.rollout import evaluate, expert_policy


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--suites", nargs="+", default=["mw-rlb15", "mw-goal10"])
    p.add_argument("--tasks", nargs="*", default=None, help="only these tasks")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--threshold", type=float, default=0.95)
    p.add_argument("--json", default=None, help="also write the results as JSON here")
    args = p.parse_args(argv)

    below: list[str] = []
    everything = {}
    for suite in args.suites:
        spec = get_suite(suite)
        tasks = [t for t in spec.task_names if not args.tasks or t in args.tasks]
        if not tasks:
            continue
        t0 = time.perf_counter()
        res = evaluate(
            expert_policy,
            suite,
            tasks,
            args.episodes,
            workers=args.workers,
            seed=args.seed,
        )
        wall = time.perf_counter() - t0
        everything[suite] = res
        print(f"\n{suite}: {args.episodes} episodes per task, seed {args.seed}, {wall:.1f} s total")
        print(
            f"{'task':<20} {'success':>8} {'95% CI':>11} {'stderr':>7} {'max len':>8} {'median':>7} {'limit':>6}"
        )
        for name in tasks:
            r = res["skills"][name]
            lens = [n for n, ok in zip(r["lengths"], r["successes"]) if ok]
            longest = max(lens) if lens else 0
            median = float(np.median(lens)) if lens else 0.0
            limit = spec.task(name).max_steps
            lo, hi = wilson_interval(sum(r["successes"]), r["n"])
            flag = "" if r["success_rate"] >= args.threshold else "  <-- below threshold"
            print(
                f"{name:<20} {r['success_rate']:>8.2f} {f'{lo:.2f}-{hi:.2f}':>11} {r['stderr']:>7.3f} {longest:>8d} {median:>7.0f} "
                f"{limit:>6d}{flag}"
            )
            if r["success_rate"] < args.threshold:
                below.append(f"{suite}/{name}")
        n_eps = len(tasks) * args.episodes
        print(
            f"mean success {res['mean_success_rate']:.3f}; {1000 * wall / n_eps:.0f} ms per episode (wall)"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(everything, f, indent=2)
    if below:
        print(f"\nbelow {args.threshold}: {', '.join(below)}")
        return 1
    print(f"\nall tasks >= {args.threshold}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
