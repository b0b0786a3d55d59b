"""What seeing costs on this machine: image encoders side by side, and a control step's budget.

    python benchmarks/bench_vision.py                       # both tables, 2 torch threads
    python benchmarks/bench_vision.py --encoders --threads 1
    python benchmarks/bench_vision.py --step --library ~/.cache/colada/libraries/kitchen-act-lora-cpu-vision1-d50-v7

`--encoders`: milliseconds of one pretraining step's image work (forward and backward of the
encoder over batch x three cameras, the cpu-vision recipe's batch 64) and of one control step's
(forward, one frame of three cameras), for the encoders the visuomotor issue names: the `conv`
backbone at 64 and 96 px, ResNet-18 trained from scratch with GroupNorm (diffusion_policy's
choice) at 64 and 96 px, and the frozen ResNet-18 whose features are cached (training then costs
a gather; its control step still runs it).

`--step`: one control step of the kitchen robot that sees: rendering the three cameras, the
policy's action (through the frozen traced network), and the physics, each in milliseconds,
averaged over a rollout of `--frames` steps of a skill of `--library`.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import torch
from torch import nn


def _ms(fn: Callable[[], object], repeats: int) -> float:
    fn()  # warm-up (allocations, kernel choice)
    t0 = time.perf_counter()
    for _ in range(repeats):
        fn()
    return 1000.0 * (time.perf_counter() - t0) / repeats


def encoders(batch: int, repeats: int) -> None:
    from torchvision.models import resnet18

    from colada.policies.backbone import ConvBackbone, ResNetBackbone, SpatialSoftmax

    def resnet_gn() -> nn.Module:
        net = resnet18(weights=None, norm_layer=lambda c: nn.GroupNorm(c // 16, c))
        return nn.Sequential(*list(net.children())[:-2])

    rows: list[tuple[str, int, nn.Module, bool]] = []
    for size in (64, 96):
        rows.append(
            (
                "conv (trained with the base)",
                size,
                nn.Sequential(ConvBackbone(), SpatialSoftmax(32, 32)),
                True,
            )
        )
        rows.append(
            (
                "ResNet-18 GroupNorm (trained from scratch)",
                size,
                nn.Sequential(resnet_gn(), SpatialSoftmax(512, 32)),
                True,
            )
        )
        rows.append(
            ("ResNet-18 frozen (features cached)", size, ResNetBackbone(pretrained=False), False)
        )
    print(f"\n## Image encoders, {torch.get_num_threads()} torch threads, three cameras\n")
    print(
        f"| encoder | px | parameters | pretraining step's images (batch {batch}), ms | control step (1 frame), ms |"
    )
    print("|---|---|---|---|---|")
    for name, size, net, trains in rows:
        x = torch.rand(batch * 3, 3, size, size)
        one = torch.rand(3, 3, size, size)
        if trains:
            net.train()

            def step(net: nn.Module = net, x: torch.Tensor = x) -> None:
                net(x).sum().backward()

            train_ms = f"{_ms(step, repeats):.0f}"
        else:
            train_ms = "0 (cached once: see below)"
        net.eval()
        with torch.inference_mode():
            act_ms = _ms(lambda net=net, one=one: net(one), 5 * repeats)
            if not trains:
                cache_ms = _ms(lambda net=net, x=x: net(x), repeats) / batch
                train_ms = f"0 (caching costs {cache_ms:.1f} per frame, once)"
        params = sum(p.numel() for p in net.parameters())
        print(f"| {name} | {size} | {params / 1e6:.2f}M | {train_ms} | {act_ms:.1f} |", flush=True)


def control_step(library: str, skill: str | None, frames: int) -> None:
    import numpy as np

    from colada.envs import EnvOptions, make_env
    from colada.envs.kitchen import PROPRIO_DIM
    from colada.envs.seeds import layout_seed
    from colada.skills import SkillLibrary

    lib = SkillLibrary.open(library, device="cpu")
    if not lib.cameras:
        raise SystemExit(f"{library}: this library's policy reads no cameras")
    skill = skill or lib.names[0]
    options = EnvOptions(
        cameras=lib.cameras,
        image_size=lib.model.image_size,
        object_state=lib.state_dim > PROPRIO_DIM,
    )  # proprioception only: images-only
    env = make_env("kitchen", skill, options=options)
    policy = lib.policy(skill)
    env.reset(seed=layout_seed("evaluation", 0, 0, task=skill))
    policy.reset()
    scene = env.scene
    render = act = physics = 0.0
    obs = scene.observe()
    policy.act(obs)  # the first step traces the frozen network (~0.4 s), once per skill
    for _ in range(frames):
        t0 = time.perf_counter()
        obs = scene.observe()
        t1 = time.perf_counter()
        action = policy.act(obs)
        t2 = time.perf_counter()
        scene.step(np.asarray(action))
        t3 = time.perf_counter()
        render, act, physics = render + t1 - t0, act + t2 - t1, physics + t3 - t2
    env.close()
    n = frames / 1000.0
    cams = ", ".join(lib.cameras)
    print(
        f"\n## One control step of `{skill}` seeing {cams} at {lib.model.image_size} px, "
        f"{torch.get_num_threads()} torch threads, {frames} steps\n"
    )
    print(
        "| render cameras + state, ms | policy act, ms | physics (10 x 2 ms), ms | total, ms | of the 20 ms budget at 50 Hz |"
    )
    print("|---|---|---|---|---|")
    total = (render + act + physics) / n
    print(
        f"| {render / n:.1f} | {act / n:.1f} | {physics / n:.1f} | {total:.1f} | {100 * total / 20:.0f}% |"
    )


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--encoders", action="store_true", help="only the encoder table")
    ap.add_argument(
        "--step", action="store_true", help="only the control-step table (needs --library)"
    )
    ap.add_argument(
        "--library", help="a library whose policy reads cameras (e.g. colada demo --vision's)"
    )
    ap.add_argument("--skill", help="the skill to roll out (default: the library's first)")
    ap.add_argument(
        "--batch", type=int, default=64, help="pretraining batch (the cpu-vision recipe's)"
    )
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    both = not (args.encoders or args.step)
    if args.encoders or both:
        encoders(args.batch, args.repeats)
    if args.step or (both and args.library):
        if not args.library:
            raise SystemExit("--step needs --library")
        control_step(args.library, args.skill, args.frames)


if __name__ == "__main__":
    main()
