"""Scripted-expert success in the kitchen: per skill, per sandwich, and simulation speed.

    python benchmarks/bench_kitchen_experts.py [--seeds 20] [--json FILE]

Per skill: `make_env("kitchen", skill)` reset with N evaluation-range layout seeds (random
layouts and random precondition stacks; envs/seeds.py), the expert runs until success or the
step limit. Per sandwich: one persistent `KitchenScene` per session-range layout seed, the expert runs every skill of the plan in order, and the
task counts as a success when `sandwich_success` holds at the end. Speed: control steps per
second of `KitchenScene.step` without rendering (expert time excluded), and with the expert.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from colada.bench.metrics import wilson_interval
from colada.envs import make_env
from colada.envs.kitchen import SANDWICHES, SKILL_NAMES, KitchenScene, sandwich_success
from colada.envs.kitchen.experts import run_sandwich
from colada.envs.seeds import layout_seed, layout_seeds


def bench_skill(skill: str, seeds: int) -> dict:
    env = make_env("kitchen", skill)
    wins, steps, dangers = [], [], 0
    for seed in layout_seeds("evaluate", 0, seeds, task=skill):
        env.reset(seed=seed)
        danger, n = False, 0
        while True:
            _, _, terminated, truncated, info = env.step(env.expert_action())
            n += 1
            danger = danger or info["danger"] is not None
            if terminated or truncated:
                break
        wins.append(bool(info["success"]))
        steps.append(n)
        dangers += danger
    env.close()
    return {
        "success_rate": float(np.mean(wins)),
        "ci95": list(wilson_interval(sum(wins), seeds)),
        "mean_steps": float(np.mean(steps)),
        "max_steps": int(max(steps)),
        "episodes_with_danger": dangers,
        "n": seeds,
    }


def bench_sandwich(name: str, seeds: int) -> dict:
    scene = KitchenScene()
    wins, skill_wins, steps = [], [], []
    for seed in layout_seeds("session", 0, seeds, task=name):
        scene.reset(seed)
        results = run_sandwich(scene, SANDWICHES[name].skills)
        wins.append(sandwich_success(scene, name))
        skill_wins.extend(r[0] for r in results)
        steps.append(sum(r[1] for r in results))
    return {
        "success_rate": float(np.mean(wins)),
        "ci95": list(wilson_interval(sum(wins), seeds)),
        "skill_success_rate": float(np.mean(skill_wins)),
        "mean_steps": float(np.mean(steps)),
        "n": seeds,
    }


def bench_speed(steps: int = 3000) -> dict:
    scene = KitchenScene()
    scene.reset(layout_seed("session", 0, 0))
    rng = np.random.default_rng(0)
    home = scene.joint_targets()
    # Joint targets wandering within 0.3 rad of the home pose (above the table), random grip.
    walk = np.clip(np.cumsum(rng.uniform(-0.03, 0.03, (steps, 7)), axis=0), -0.3, 0.3)
    actions = np.hstack([home + walk, rng.uniform(-1, 1, (steps, 1))]).astype(np.float32)
    t0 = time.perf_counter()
    for a in actions:
        scene.step(a)
    raw = steps / (time.perf_counter() - t0)
    scene.reset(layout_seed("session", 0, 1))
    n, t0 = 0, time.perf_counter()
    for skill in SANDWICHES["club"].skills:
        scene.start_skill(skill)
        for _ in range(300):
            n += 1
            if scene.step(scene.expert_action(skill))[1]["success"]:
                break
    with_expert = n / (time.perf_counter() - t0)
    return {"steps_per_s": raw, "steps_per_s_with_expert": with_expert}


def _ci(r: dict) -> str:
    return f"{r['ci95'][0]:.2f}-{r['ci95'][1]:.2f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--json", default=None, help="also write the figures to this file")
    args = ap.parse_args()
    out: dict = {"skills": {}, "sandwiches": {}}
    print(f"{'skill':<22}{'success':>9}{'95% CI':>13}{'steps (mean/max)':>20}{'danger eps':>12}")
    for skill in SKILL_NAMES:
        r = out["skills"][skill] = bench_skill(skill, args.seeds)
        print(
            f"{skill:<22}{r['success_rate']:>9.2f}{_ci(r):>13}{r['mean_steps']:>13.1f} / {r['max_steps']:<4}{r['episodes_with_danger']:>10}"
        )
    print(f"\n{'sandwich':<22}{'success':>9}{'95% CI':>13}{'skills ok':>11}{'steps':>9}")
    for name in SANDWICHES:
        r = out["sandwiches"][name] = bench_sandwich(name, args.seeds)
        print(
            f"{name:<22}{r['success_rate']:>9.2f}{_ci(r):>13}{r['skill_success_rate']:>11.3f}{r['mean_steps']:>9.1f}"
        )
    out["speed"] = bench_speed()
    print(
        f"\nsimulation: {out['speed']['steps_per_s']:.0f} control steps/s (no rendering), {out['speed']['steps_per_s_with_expert']:.0f} with the expert"
    )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=2)


if __name__ == "__main__":
    main()
