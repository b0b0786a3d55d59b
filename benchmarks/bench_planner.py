"""Rules planner: exact-sequence accuracy on the labelled dialogs, and planning latency.

    python benchmarks/bench_planner.py

The held-out set was written after the rules were frozen and is never used to change them.
Accuracy counts a dialog right when its final plan, matched to the case's library, is exactly
the expected sequence (skills, and unknown steps with their text). Latency is per utterance:
the rules planner alone, and planner plus matching (embeddings cached after the first call).
"""

from __future__ import annotations

import statistics
import time

from colada.dialog import PlanGrounder, RulesPlanner, load_domain
from colada.dialog.evaluation import evaluate, load_cases


def main() -> None:
    cases = load_cases()
    for name, subset in (("labelled set", cases), ("held-out set", load_cases(heldout=True))):
        t0 = time.perf_counter()
        accuracy, results = evaluate(subset, RulesPlanner)
        print(
            f"rules planner, {name}: {sum(r.ok for r in results)}/{len(results)} dialogs exact "
            f"({accuracy:.1%}), evaluated in {time.perf_counter() - t0:.1f} s"
        )
        for r in results:
            if not r.ok:
                print(f"  {r.id}: expected {list(r.expected)}\n        got      {list(r.got)}")
    kitchen = load_domain("kitchen")
    planner = RulesPlanner(kitchen)
    grounder = PlanGrounder(kitchen, kitchen.descriptions())
    texts = [c["turns"][0] for c in cases if c["domain"] == "kitchen"]
    plan_ms, full_ms = [], []
    for _ in range(5):
        for text in texts:
            t = time.perf_counter()
            steps = planner.interpret(text, []).steps
            plan_ms.append(1000 * (time.perf_counter() - t))
            grounder.ground(steps)
            full_ms.append(1000 * (time.perf_counter() - t))
    for name, xs in (("plan", plan_ms), ("plan+match", full_ms)):
        xs = sorted(xs)
        print(
            f"{name:>10}: median {statistics.median(xs):.2f} ms, p95 {xs[int(0.95 * len(xs))]:.2f} ms "
            f"over {len(xs)} utterances"
        )


if __name__ == "__main__":
    main()
