"""The three agents over phases one and two with the simulated user, laid out like the seed's
Tables 3 (task and step success), 4 (interruptions, total time, task time) and 6 (the share of
the session the person is free, task time / total time).

    python benchmarks/bench_agents.py [--scenario veggie] [--seeds 3] [--cache DIR]
                                      [--pretrain-steps N] [--learn-steps N]   # N small: a smoke run

Each seed is one simulated participant with a pretrained library of its own (pretraining seed =
participant seed, so its own demonstrations and training) and layouts of its own: phase one
starts from that library (COLADA learns), phase two reuses what COLADA learned, on a new table
(session 2's layout; envs/seeds.py), so 3 participants are 6 independent sessions per agent,
never a replay. Figures are mean +- standard error over participants; success rates also print
the 95% Wilson interval over all sessions.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from colada.agents.demo import DemoOptions, run_demo
from colada.agents.scenarios import DEFAULT_SCENARIO
from colada.bench.metrics import format_rate
from colada.envs.seeds import layout_seed
from colada.stats import mean_se

AGENTS = ("colada", "inverse-semantics", "inarticulate")


def _mean_se(xs: list[float]) -> str:
    return mean_se(xs).fmt()


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--scenario", default=DEFAULT_SCENARIO)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--cache", type=Path, help="cache folder (default: a fresh temporary one)")
    ap.add_argument("--pretrain-steps", type=int)
    ap.add_argument("--learn-steps", type=int)
    args = ap.parse_args()
    cache = args.cache or Path(tempfile.mkdtemp(prefix="colada-bench-agents-"))
    rows: dict[tuple[str, int], list[dict]] = {}
    wall: dict[tuple[str, int], list[float]] = {}
    for seed in range(args.seeds):
        for agent in AGENTS:
            for phase in (1, 2):
                t0 = time.perf_counter()
                record = run_demo(
                    DemoOptions(
                        agent=agent,
                        scenario=args.scenario,
                        seed=seed,
                        pretrain_seed=seed,
                        fresh=phase == 1,
                        cache=cache,
                        pretrain_steps=args.pretrain_steps,
                        learn_steps=args.learn_steps,
                    )
                ).to_json()
                rows.setdefault((agent, phase), []).append(record)
                wall.setdefault((agent, phase), []).append(time.perf_counter() - t0)
                # run_demo's table: session `phase - 1` of this participant (phase one is fresh).
                table = layout_seed("session", seed, phase - 1)
                print(
                    f"seed {seed} {agent:18s} phase {phase} (table {table}): "
                    f"task {'ok' if record['task_success'] else 'failed'}, "
                    f"{record['interruptions']} interruptions, {time.perf_counter() - t0:.0f} s wall",
                    flush=True,
                )

    skills = [s["skill"] for s in rows[("colada", 1)][0]["steps"]]
    print(
        f"\n## Table 3: task completion and per-step success ({args.scenario}, {args.seeds} simulated participants)\n"
    )
    print(
        "| agent | phase | task success | task success, 95% Wilson | " + " | ".join(skills) + " |"
    )
    print("|---|---|---|---|" + "---|" * len(skills))
    for (agent, phase), recs in rows.items():
        per = [
            _mean_se([float(r["steps"][i]["success"]) for r in recs]) for i in range(len(skills))
        ]
        won = sum(bool(r["task_success"]) for r in recs)
        print(
            f"| {agent} | {phase} | {_mean_se([float(r['task_success']) for r in recs])} | "
            f"{format_rate(won, len(recs))} | " + " | ".join(per) + " |"
        )
    for agent in AGENTS:
        recs = rows[(agent, 1)] + rows[(agent, 2)]
        won = sum(bool(r["task_success"]) for r in recs)
        print(
            f"\n{agent}: whole sandwich in {format_rate(won, len(recs))} sessions (both phases, each its own table)"
        )

    print("\n## Table 4: objective metrics (seconds of modelled session time)\n")
    print("| agent | phase | interruptions | total time | task time | wall-clock s |")
    print("|---|---|---|---|---|---|")
    for (agent, phase), recs in rows.items():
        print(
            f"| {agent} | {phase} | {_mean_se([r['interruptions'] for r in recs])} | "
            f"{_mean_se([r['total_time_s'] for r in recs])} | {_mean_se([r['task_time_s'] for r in recs])} | "
            f"{_mean_se(wall[(agent, phase)])} |"
        )

    print("\n## Table 6: share of the session the person is free (task time / total time, %)\n")
    print("| agent | phase one | phase two |")
    print("|---|---|---|")
    for agent in AGENTS:
        cells = [
            _mean_se([100 * r["task_time_s"] / r["total_time_s"] for r in rows[(agent, p)]])
            for p in (1, 2)
        ]
        print(f"| {agent} | {cells[0]} | {cells[1]} |")
    print(f"\ncache: {cache}")


if __name__ == "__main__":
    main()
