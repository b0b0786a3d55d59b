"""Experiment: the vision library's recipe with cut-sandwich demonstrations that carry the
stroke on past the success to its end (docs/vision.md, "Cutting's strokes carried on").

A recorded episode ends at its first successful step; a cut counts once 8 of the stack's 9
cells are cut, so no demonstration shows the stroke's last centimetres, and a policy whose
estimate of the stack is short stops short. Here every cut-sandwich demonstration goes on after
the success with the expert's own stroke towards its end (the tip within 4 mm of it, at most
`--max-tail` steps); every other skill's demonstrations are the recipe's own (the demo cache).
The library is built with `pretrain_suite` exactly as `colada demo --vision` builds its own,
then evaluated with:

    OMP_NUM_THREADS=1 python benchmarks/exp_cut_follow_through.py /tmp/lib-ft
    OMP_NUM_THREADS=1 python benchmarks/bench_kitchen_skills.py --vision --library /tmp/lib-ft \\
        --episodes 20 --sandwiches 0 --threads 1

Prints the tails' lengths and the build time. Not kept in the shipped recipe (docs/vision.md).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

import colada.agents.pretraining as pretraining
from colada.agents.demo import (
    DEMO_SUITE,
    PRETRAIN_NOISE,
    VISION_BACKBONE,
    VISION_PRETRAIN_DEMOS,
    VISION_PRETRAIN_STEPS,
    observation,
)
from colada.agents.scenarios import DEMO_UNKNOWN
from colada.data.episodes import Episode
from colada.envs import EnvOptions, get_suite
from colada.envs.base import make_env
from colada.envs.kitchen import experts
from colada.envs.record import _record_one, cache_dir
from colada.envs.seeds import layout_seed

CUT = "cut-sandwich"


def follow_through(scene) -> np.ndarray | None:
    """The stroke's action towards its end past the success, or None once the tip is there."""
    if scene.held != "knife" or not scene.food_stack():
        return None
    line = scene.cut_line()
    end = np.array([line[0, 0], line[-1, 1] + experts.CUT_MARGIN, experts.CUT_TIP_Z])
    if scene.tool_tip("knife")[1] >= end[1] - 0.004:
        return None
    tip = np.array([0.0, 0.0, experts.TOOL_TIP["knife"]])
    return experts._drive(scene, scene.tool_pos("knife"), end + tip, experts.CLOSE)


def cut_demos(n: int, options: EnvOptions, seed: int, noise: float, max_tail: int) -> list[Episode]:
    """`n` successful cut-sandwich episodes from the recording range of layouts, recorded as
    `record_demos` records them (`_record_one`, which stops at the success), each carried on
    past its success from the scene it left."""
    env = make_env(DEMO_SUITE, CUT, replace(options, action_noise=float(noise)))
    limit = get_suite(DEMO_SUITE).task(CUT).max_steps
    kept: list[Episode] = []
    tails: list[int] = []
    try:
        for attempt in range(2 * n + 10):
            if len(kept) == n:
                break
            episode = _record_one(env, layout_seed("record", seed, attempt, task=CUT), limit, 0)
            if episode is None:
                continue
            frames = {k: list(v) for k, v in episode.obs.items()}
            actions = list(episode.actions)
            obs = env.scene.observe()  # what the success step returned
            while len(actions) - len(episode.actions) < max_tail:
                action = follow_through(env.scene)
                if action is None:
                    break
                for key, value in obs.items():
                    frames[key].append(value)
                actions.append(np.asarray(action, dtype=np.float32))
                obs, *_ = env.step(action)
            tails.append(len(actions) - len(episode.actions))
            obs_arrays = {k: np.stack(v) for k, v in frames.items()}
            kept.append(replace(episode, obs=obs_arrays, actions=np.stack(actions)))
    finally:
        env.close()
    print(f"{CUT}: {len(kept)} demonstrations, tails {min(tails)}-{max(tails)} steps, "
          f"mean {np.mean(tails):.1f}", flush=True)  # fmt: skip
    return kept


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("library", type=Path, help="where to build the library")
    parser.add_argument("--max-tail", type=int, default=60)
    args = parser.parse_args()
    torch.set_num_threads(1)
    seen = observation(True)
    recipe = pretraining.demonstrations

    def demonstrations(suite, task, n, options, *, seed=0, noise=0.0, demo_cache=None):
        if task == CUT:
            return cut_demos(n, options, seed, noise, args.max_tail)
        return recipe(suite, task, n, options, seed=seed, noise=noise, demo_cache=demo_cache)

    pretraining.demonstrations = demonstrations
    tasks = [t for t in get_suite(DEMO_SUITE).task_names if t not in DEMO_UNKNOWN]
    start = time.time()
    pretraining.pretrain_suite(
        args.library, DEMO_SUITE, tasks=tasks, demos=VISION_PRETRAIN_DEMOS,
        steps=VISION_PRETRAIN_STEPS, seed=0, noise=PRETRAIN_NOISE, cameras=seen.cameras,
        image_size=seen.image_size, object_state=seen.object_state, backbone=VISION_BACKBONE,
        device="cpu", overwrite=True, progress=False, status=lambda m: print(m, flush=True),
        demo_cache=cache_dir() / "demos", command="benchmarks/exp_cut_follow_through.py",
    )  # fmt: skip
    print(f"built in {time.time() - start:.0f} s", flush=True)


if __name__ == "__main__":
    main()
