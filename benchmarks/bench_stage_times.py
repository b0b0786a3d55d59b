"""Wall time per stage of a finished `colada bench` run, per policy (mean over its folds and
the sum), from the run's results.json.

    python benchmarks/bench_stage_times.py OUT/results.json

Stages are those each cell records (`policies.*.seconds`): reading demonstrations, pretraining,
evaluating the pretrained skills, and per regime learning the fold's skills and evaluating.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    args = ap.parse_args()
    res = json.loads(args.results.read_text())
    stages = list(
        dict.fromkeys(k for p in res["policies"].values() for s in p["seconds"].values() for k in s)
    )
    print("| policy | folds | " + " | ".join(stages) + " | cell total | sum over folds |")
    print("|---" * (len(stages) + 4) + "|")
    for name, p in res["policies"].items():
        per_fold = list(p["seconds"].values())
        means = [np.mean([s.get(k, 0.0) for s in per_fold]) for k in stages]
        totals = [sum(s.values()) for s in per_fold]
        cells = " | ".join(f"{m:.0f}" for m in means)
        print(f"| {name} | {len(per_fold)} | {cells} | {np.mean(totals):.0f} | {sum(totals):.0f} |")
    run = res.get("run", {})
    if run:
        print(
            f"\nrun: {run.get('workers')} worker(s) x {run.get('threads_per_cell')} thread(s); "
            f"demonstrations {run.get('demos_seconds')} s; this invocation "
            f"{run.get('seconds_this_invocation')} s; load average at start "
            f"{run.get('load_average_start')}, at the end {run.get('machine', {}).get('load_average')}"
        )


if __name__ == "__main__":
    main()
