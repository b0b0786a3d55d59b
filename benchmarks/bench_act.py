"""ACT / ACT-LoRA speed: training steps per second, control-step latency in both execution
modes, adapter share of parameters, skill-switch time. For the cpu and libero presets, state
only and with two 96 px cameras (cached features for adapter training, as the library does).

    python benchmarks/bench_act.py [--presets cpu libero] [--threads 1] [--batch 8] [--steps 20]

LeRobot's ACT on a 2-core machine of this kind (DESIGN.md: LeRobot 0.4.4, 2 threads, batch 8,
chunk 100, d_model 256, ff 1024, 4 encoder / 1 decoder / 4 VAE layers): 290 ms per training
step state-only, 751 ms with two 96 px cameras; 4.9 / 34.5 ms per chunk prediction. The
`--lerobot-size` flag builds our ACT at exactly that size for the side-by-side figure.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from colada.policies.act import act_config
from colada.policies.act_lora import ACTLoRA
from colada.policies.normalize import NormStats

LEROBOT = dict(d_model=256, n_heads=8, ff_dim=1024, n_vae_layers=4, n_encoder_layers=4, n_decoder_layers=1,
               chunk_size=100, image_size=96, dropout=0.1)  # LeRobot's dropout (our cpu preset has none)
LEROBOT_MS = {"state": (290.0, 4.9), "2 cams": (751.0, 34.5)}


def timed(fn, n: int) -> float:
    fn()  # warm up
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1000


def bench(label: str, cfg_kwargs: dict, cameras: tuple[str, ...], batch: int, steps: int) -> dict:
    S, A = 21, 4
    cfg = act_config("cpu", S, A, cameras=cameras, pretrained_backbone=False, **cfg_kwargs)
    model = ACTLoRA(cfg)
    model.add_skill("a")
    model.add_skill("b")
    K = cfg.chunk_size
    batch_data = {"skill": "a", "state": torch.randn(batch, S), "actions": torch.randn(batch, K, A),
                  "is_pad": torch.zeros(batch, K, dtype=torch.bool)}
    if cameras:
        images = torch.rand(batch, len(cameras), 3, cfg.image_size, cfg.image_size)
        batch_data["images"] = images
    out = {"label": label, "cameras": len(cameras)}

    def train_step(mode: str) -> None:
        loss, _ = model.compute_loss(batch_data)
        loss.backward()
        opt.step()
        opt.zero_grad(set_to_none=True)

    model.train()
    model.requires_grad_(True)
    groups = model.trainable_parameters("pretrain")
    opt = torch.optim.AdamW([p for g in groups for p in g["params"]], lr=1e-4)
    out["pretrain_ms"] = timed(lambda: train_step("pretrain"), steps)
    groups = model.trainable_parameters("learn", "a")
    opt = torch.optim.AdamW([p for g in groups for p in g["params"]], lr=1e-3)
    if cameras:  # adapter training reads cached features, as SkillLibrary.learn does
        with torch.no_grad():
            batch_data["features"] = model.image_features(images)
        del batch_data["images"]
    out["learn_ms"] = timed(lambda: train_step("learn"), steps)

    model.eval()
    stats = NormStats(np.zeros(S, np.float32), np.ones(S, np.float32), np.zeros(A, np.float32), np.ones(A, np.float32))
    obs = {"state": np.zeros(S, np.float32)}
    for cam in cameras:
        obs[f"{cam}_rgb"] = np.zeros((cfg.image_size, cfg.image_size, 3), np.uint8)
    for mode in ("ensemble", "chunk"):
        object.__setattr__(model, "config", type(cfg)(**{**cfg.to_json(), "execution": mode, "n_action_steps": 10}))
        runner = model.runner("a", stats, torch.device("cpu"))
        runner.reset()
        out[f"act_{mode}_ms"] = timed(lambda r=runner: r.act(obs), 50)
    out["chunk_ms"] = timed(lambda: model.predict_chunk("a", torch.zeros(1, S), None if not cameras else torch.zeros(1, len(cameras), 3, cfg.image_size, cfg.image_size)), 20)
    counts = model.parameter_counts()
    out["adapter_share"] = counts["adapter"] / counts["base"]
    out["switch_ms"] = timed(lambda: (model.set_skill("a"), model.set_skill("b")), 200) / 2
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--presets", nargs="+", default=["cpu", "libero"])
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--lerobot-size", action="store_true", help="also run at LeRobot's default ACT size")
    args = ap.parse_args()
    if args.threads:
        torch.set_num_threads(args.threads)
    from colada.policies.act import PRESETS

    configs = [(p, {k: v for k, v in PRESETS[p].items() if k != "train_backbone"}) for p in args.presets]
    if args.lerobot_size:
        configs.append(("lerobot-size", LEROBOT))
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, batch {args.batch}")
    print("| preset | cams | pretrain step ms | adapter step ms | act() ms ensemble | act() ms chunk | chunk ms | adapter share | switch ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, kw in configs:
        for cams in ((), ("front", "wrist")):
            r = bench(name, kw, cams, args.batch, args.steps)
            print(f"| {name} | {len(cams)} | {r['pretrain_ms']:.1f} | {r['learn_ms']:.1f} | {r['act_ensemble_ms']:.2f} | "
                  f"{r['act_chunk_ms']:.2f} | {r['chunk_ms']:.2f} | {r['adapter_share']:.2%} | {r['switch_ms']:.3f} |", flush=True)
            if name == "lerobot-size":
                ref_train, ref_chunk = LEROBOT_MS["2 cams" if cams else "state"]
                print(f"|  vs LeRobot | | {ref_train / r['pretrain_ms']:.2f}x faster | | | | {ref_chunk / r['chunk_ms']:.2f}x faster | | |")


if __name__ == "__main__":
    main()
