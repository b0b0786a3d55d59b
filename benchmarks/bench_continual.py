"""Cost of the benchmark's stages per policy at a preset's sizes: a pretraining step, an adapter
(or full fine-tuning) step, and one action at rollout time, on random state-only data.

    python benchmarks/bench_continual.py [--preset quick] [--threads 1] [--steps 20]

These per-step figures times the preset's step and rollout counts give the budget of a run
(`colada bench` also records each cell's stage timings in results.json).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="quick")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--state-dim", type=int, default=21)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)

    from colada.bench import get_preset
    from colada.data.dataset import SkillDataset, SkillSampler
    from colada.data.episodes import Episode
    from colada.policies.base import policy_class
    from colada.policies.normalize import NormStats
    from colada.skills.build import policy_spec
    from colada.train import cache_latents

    preset = get_preset(args.preset, "mw-rlb15")
    rng = np.random.default_rng(0)
    S, A = args.state_dim, 4
    eps = [
        Episode(
            obs={"state": rng.normal(size=(120, S)).astype(np.float32)},
            actions=rng.uniform(-1, 1, size=(120, A)).astype(np.float32),
        )
        for _ in range(5)
    ]
    stats = NormStats.from_arrays([e.obs["state"] for e in eps], [e.actions for e in eps])
    print(f"preset {args.preset}, {args.threads} torch thread(s), state {S}, action {A}")
    for kind, recipe in preset.recipes.items():
        spec = policy_spec(kind, recipe.model_preset, S, A, **recipe.overrides)
        model = policy_class(kind)(spec.config)
        model.add_skill("a", "do a", stats)
        model.add_skill("b", "do b", stats)
        ds = SkillDataset("a", eps, model.chunk_size, history=model.history)
        sampler = SkillSampler({"a": ds}, recipe.pretrain.batch_size)
        figures = {}
        for mode in ("pretrain", "learn"):
            groups = model.trainable_parameters(mode, "a" if mode == "learn" else None)
            ds.latents = None
            cache_latents(model, [ds], torch.device("cpu"))  # as SkillLibrary.learn does
            params = [p for g in groups for p in g["params"]]
            opt = torch.optim.AdamW(params, lr=1e-4)
            model.train()
            for i in range(args.steps + 3):
                if i == 3:
                    t0 = time.perf_counter()
                loss, _ = model.compute_loss(sampler.sample(rng))
                opt.zero_grad()
                loss.backward()
                opt.step()
            figures[mode] = (time.perf_counter() - t0) / args.steps * 1e3
        model.eval()
        runner = model.runner("b", torch.device("cpu"))
        runner.reset()
        obs = {"state": rng.normal(size=S).astype(np.float32)}
        for _ in range(3):
            runner.act(obs)
        t0 = time.perf_counter()
        for _ in range(50):
            runner.act(obs)
        act_ms = (time.perf_counter() - t0) / 50 * 1e3
        counts = model.parameter_counts()
        print(
            f"{kind:9s} pretrain step {figures['pretrain']:6.1f} ms   learn step {figures['learn']:6.1f} ms   "
            f"act {act_ms:5.2f} ms   base {counts['base']:,} params, adapter {counts.get('adapter', 0):,}"
        )


if __name__ == "__main__":
    main()
