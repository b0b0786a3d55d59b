"""One side of the ACT side-by-side benchmark: builds one ACT (this project's or LeRobot's) for one
row of work, warms it up, then times bursts of that work on request.

Run by `benchmarks/bench_act.py`, once per side and row, with this project's Python (`--side
colada`) or with the Python of LeRobot's own virtual environment (`--side lerobot`, which never
imports colada). The driver writes one command per line on stdin and reads one JSON line back:

    run N    -> {"ms": [N per-call milliseconds]}
    info     -> {"torch": ..., "threads": ..., "trainable": ..., "parameters": ...}
    quit

Rows: `train-state`, `train-cams` (a full training step: loss, backward, grad-norm clip 10, AdamW,
every parameter trained, the ResNet-18 included), `chunk-state`, `chunk-cams` (one chunk
predicted for one observation, in inference mode), and for this project only `learn-state`
(one skill's adapter trained on the frozen base) and `learn-cams` (the same on cached backbone
features, as `SkillLibrary.learn` trains).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from typing import Any

import torch

ROBOT_DIMS = 9  # the kitchen state's joints, gripper width and hand height come first

ROWS = ("train-state", "train-cams", "chunk-state", "chunk-cams", "learn-state", "learn-cams")


def parse() -> argparse.Namespace:
    ap = argparse.ArgumentParser()
    ap.add_argument("--side", choices=("colada", "lerobot"), required=True)
    ap.add_argument("--row", choices=ROWS, required=True)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--state-dim", type=int, default=91)
    ap.add_argument("--action-dim", type=int, default=8)
    ap.add_argument("--chunk", type=int, default=100)
    ap.add_argument("--d-model", type=int, default=256)
    ap.add_argument("--heads", type=int, default=8)
    ap.add_argument("--ff", type=int, default=1024)
    ap.add_argument("--encoder-layers", type=int, default=4)
    ap.add_argument("--decoder-layers", type=int, default=1)
    ap.add_argument("--vae-layers", type=int, default=4)
    ap.add_argument("--cameras", type=int, default=2)
    ap.add_argument("--image-size", type=int, default=96)
    ap.add_argument("--dropout", type=float, default=0.1)
    return ap.parse_args()


def inputs(a: argparse.Namespace, batch: int) -> dict[str, torch.Tensor]:
    g = torch.Generator().manual_seed(0)
    cams = a.cameras if a.row.endswith("cams") else 0
    return {
        "state": torch.randn(batch, a.state_dim, generator=g),
        "actions": torch.randn(batch, a.chunk, a.action_dim, generator=g),
        "is_pad": torch.zeros(batch, a.chunk, dtype=torch.bool),
        "images": torch.rand(batch, cams, 3, a.image_size, a.image_size, generator=g),
    }


def colada_side(a: argparse.Namespace) -> tuple[Callable[[], Any], torch.nn.Module, int]:
    import inspect

    import numpy as np

    from colada.policies.act import ACTConfig
    from colada.policies.act_lora import ACTFull, ACTLoRA
    from colada.policies.normalize import NormStats

    try:
        from_preset = ACTConfig.from_preset
    except AttributeError:  # a checkout older than ACTConfig.from_preset (bench_act --before)
        from colada.policies.act import act_config as from_preset
    try:
        from colada.train.trainer import make_optimizer, train_step
    except (
        ImportError
    ):  # a checkout older than train_step (bench_act --before): Trainer.fit's loop body then
        make_optimizer = torch.optim.AdamW

        def train_step(
            model: Any, batch: dict, optimizer: Any, trainable: list, grad_clip: float
        ) -> Any:
            loss, _ = model.compute_loss(batch)
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(trainable, grad_clip)
            optimizer.step()
            return loss.detach()

    cams = tuple(f"cam{i}" for i in range(a.cameras)) if a.row.endswith("cams") else ()
    cfg = from_preset(
        "cpu",
        a.state_dim,
        a.action_dim,
        cameras=cams,
        image_size=a.image_size,
        chunk_size=a.chunk,
        d_model=a.d_model,
        n_heads=a.heads,
        ff_dim=a.ff,
        n_encoder_layers=a.encoder_layers,
        n_decoder_layers=a.decoder_layers,
        n_vae_layers=a.vae_layers,
        dropout=a.dropout,
        pretrained_backbone=False,
        train_backbone=a.row == "train-cams",
    )
    learn = a.row.startswith("learn")
    model = ACTLoRA(cfg) if learn or a.row.startswith("chunk") else ACTFull(cfg)
    S, A = a.state_dim, a.action_dim
    stats = NormStats(
        np.zeros(S, np.float32),
        np.ones(S, np.float32),
        np.zeros(A, np.float32),
        np.ones(A, np.float32),
    )
    # This checkout registers a skill's stats with it; an older one (--before) took them per runner.
    registers_stats = "stats" in inspect.signature(model.add_skill).parameters
    if registers_stats:
        model.add_skill("skill", "", stats)
    else:
        model.add_skill("skill")
    x = inputs(a, 1 if a.row.startswith("chunk") else a.batch)
    if a.row.startswith("chunk"):  # what a control step runs: the skill's runner
        model.eval()
        images = x["images"] if cams else None
        state = x["state"]
        device = torch.device("cpu")
        runner = (
            model.runner("skill", device)
            if registers_stats
            else model.runner("skill", stats, device)
        )
        predict_chunk = getattr(
            runner, "predict_chunk", None
        )  # a checkout older than it: the model's

        def predict() -> Any:
            with torch.inference_mode():
                if predict_chunk is None:
                    return model.predict_chunk("skill", state, images)
                return predict_chunk(state, images)

        return predict, model, 0
    groups = model.trainable_parameters("learn" if learn else "pretrain", "skill")
    for g in groups:
        g["lr"] = 1e-5 if g.get("group") == "backbone" else 1e-4
        g["weight_decay"] = 1e-4
    trainable = [p for g in groups for p in g["params"]]
    optimizer = make_optimizer(groups)
    batch: dict[str, Any] = {
        "skill": "skill",
        "state": x["state"],
        "actions": x["actions"],
        "is_pad": x["is_pad"],
    }
    if cams and learn:  # adapters train on features cached once, as SkillLibrary.learn does
        with torch.no_grad():
            batch["features"] = model.image_features(x["images"])
    elif cams:
        batch["images"] = x["images"]
    if learn and getattr(model, "latent_frozen", False):
        with torch.no_grad():  # and on latents cached once (a checkout older than that: none)
            batch["latent"] = model.encode_latents(batch)
    model.train()
    return (
        (lambda: train_step(model, batch, optimizer, trainable, 10.0)),
        model,
        sum(p.numel() for p in trainable),
    )


def lerobot_side(a: argparse.Namespace) -> tuple[Callable[[], Any], torch.nn.Module, int]:
    from lerobot.configs.types import FeatureType, PolicyFeature
    from lerobot.policies.act.configuration_act import ACTConfig
    from lerobot.policies.act.modeling_act import ACTPolicy

    if a.row.startswith("learn"):
        raise SystemExit("LeRobot's ACT has no adapters: the learn rows are this project's only")
    cams = a.cameras if a.row.endswith("cams") else 0
    if cams:  # the state as the robot-state token, beside the cameras' tokens
        features = {"observation.state": PolicyFeature(FeatureType.STATE, (a.state_dim,))}
        features |= {
            f"observation.images.cam{i}": PolicyFeature(
                FeatureType.VISUAL, (3, a.image_size, a.image_size)
            )
            for i in range(cams)
        }
    else:  # LeRobot's ACT needs images or an environment state (and reads the robot state's device
        # even without one): the state's first ROBOT_DIMS as the robot state, the rest as the
        # environment's. The CVAE then reads 102 tokens, as ours does; its encoder 3, ours 2.
        features = {
            "observation.state": PolicyFeature(FeatureType.STATE, (ROBOT_DIMS,)),
            "observation.environment_state": PolicyFeature(
                FeatureType.ENV, (a.state_dim - ROBOT_DIMS,)
            ),
        }
    cfg = ACTConfig(
        input_features=features,
        output_features={"action": PolicyFeature(FeatureType.ACTION, (a.action_dim,))},
        chunk_size=a.chunk,
        n_action_steps=a.chunk,
        dim_model=a.d_model,
        n_heads=a.heads,
        dim_feedforward=a.ff,
        n_encoder_layers=a.encoder_layers,
        n_decoder_layers=a.decoder_layers,
        n_vae_encoder_layers=a.vae_layers,
        dropout=a.dropout,
        pretrained_backbone_weights=None,
        device="cpu",
    )
    policy = ACTPolicy(cfg)
    x = inputs(a, 1 if a.row.startswith("chunk") else a.batch)
    batch: dict[str, Any] = {"action": x["actions"], "action_is_pad": x["is_pad"]}
    if cams:
        batch["observation.state"] = x["state"]
        for i in range(cams):
            batch[f"observation.images.cam{i}"] = x["images"][:, i]
    else:
        batch["observation.state"] = x["state"][:, :ROBOT_DIMS]
        batch["observation.environment_state"] = x["state"][:, ROBOT_DIMS:]
    if a.row.startswith("chunk"):
        policy.eval()
        obs = {k: v for k, v in batch.items() if k.startswith("observation.")}
        return (lambda: policy.predict_action_chunk(obs)), policy, 0
    # LeRobot's own recipe (lerobot/scripts/lerobot_train.py): its optimizer preset over
    # get_optim_params(), loss.backward(), clip_grad_norm_(grad_clip_norm = 10), step, zero_grad.
    optimizer = cfg.get_optimizer_preset().build(policy.get_optim_params())
    trainable = [p for p in policy.parameters() if p.requires_grad]
    policy.train()

    def step() -> Any:
        loss, _ = policy.forward(batch)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(trainable, 10.0)
        optimizer.step()
        optimizer.zero_grad()
        return loss.detach()

    return step, policy, sum(p.numel() for p in trainable)


def main() -> None:
    a = parse()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    work, model, trainable = (colada_side if a.side == "colada" else lerobot_side)(a)
    for _ in range(3):  # warm up: allocator, kernels, lazy initialization
        work()
    for line in sys.stdin:
        cmd = line.split()
        if not cmd:
            continue
        if cmd[0] == "run":
            ms = []
            for _ in range(int(cmd[1])):
                t0 = time.perf_counter()
                work()
                ms.append((time.perf_counter() - t0) * 1000)
            reply: dict[str, Any] = {"ms": ms}
        elif cmd[0] == "info":
            reply = {
                "torch": torch.__version__,
                "threads": torch.get_num_threads(),
                "trainable": trainable,
                "parameters": sum(p.numel() for p in model.parameters()),
            }
        else:
            break
        print(json.dumps(reply), flush=True)


if __name__ == "__main__":
    main()
