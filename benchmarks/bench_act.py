"""ACT / ACT-LoRA speed, with LeRobot's ACT run beside ours in the same run on the same work.

Part 1, side by side (`--peer lerobot`, the default): LeRobot's ACT (0.4.4, in a virtual
environment of its own that this script makes on first use under ~/.cache/colada/peers, with
the same torch build as this project so the kernels are the same) and this project's ACT, at one
size (default: LeRobot's ACT defaults but d_model 256 and ff 1024: 4 CVAE / 4 encoder / 1
decoder layers, 8 heads, chunk 100, dropout 0.1), on the same inputs (a 91-d state, 8-d actions,
batch 8; two 96 px cameras on the camera rows), the same thread count and the same trained
parameters (every one, the ResNet-18 included). Each side runs in its own process
(benchmarks/peers/act_worker.py); the driver alternates timed bursts between them (A-B, then
B-A, `--rounds` times), so both see the same machine. Printed per row: each side's median ms
per call, and LeRobot's median over ours per round (min-max over rounds).

With `--before`, the same rows for an older checkout of this project against the current one
(the before/after table of docs/performance.md).

Part 2, this project alone: an adapter-only learning step against a full training step at the
same size (same alternation), and for the project's presets control-step (`act()`) latency in
both execution modes, chunk prediction, adapter share of parameters, and skill-switch time.

    python benchmarks/bench_act.py [--threads 2] [--rounds 4] [--peer lerobot|none]
        [--presets cpu libero] [--before OLD_CHECKOUT/src]

Needs network access once (PyPI) to make LeRobot's environment; `--peer none` skips part 1.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import torch

from colada.policies.act import ACTConfig
from colada.policies.act_lora import ACTLoRA
from colada.policies.normalize import NormStats

HERE = Path(__file__).resolve().parent
WORKER = HERE / "peers" / "act_worker.py"
LEROBOT_VERSION = "0.4.4"
# What importing LeRobot's ACT needs, in the ranges lerobot 0.4.4 declares. lerobot itself is
# installed without its dependencies so that its environment keeps this project's torch
# (lerobot 0.4.4 asks for torch < 2.11, which this machine's pip cannot fetch).
LEROBOT_DEPS = [
    "datasets>=4.0.0,<5.0.0",
    "diffusers>=0.27.2,<0.36.0",
    "huggingface-hub>=0.34.2,<0.36.0",
    "draccus==0.10.0",
    "einops>=0.8.0,<0.9.0",
    "packaging>=24.2,<26.0",
    "termcolor>=2.4.0,<4.0.0",
    "deepdiff>=7.0.1,<9.0.0",
    "jsonlines>=4.0.0,<5.0.0",
    "accelerate>=1.10.0,<2.0.0",
    "setuptools>=71.0.0,<81.0.0",
    "imageio[ffmpeg]>=2.34.0,<3.0.0",
    "pyserial>=3.5,<4.0",
    "av>=15.0.0,<16.0.0",
]
SIDE_BY_SIDE = ("train-state", "train-cams", "chunk-state", "chunk-cams")
BURST = {"train": 4, "chunk": 40, "learn": 4}  # calls per timed burst


def peer_python(root: Path) -> Path:
    """The Python of LeRobot's environment, made on first use."""
    py = root / f"lerobot-{LEROBOT_VERSION}" / "bin" / "python"
    probe = [str(py), "-c", "import lerobot.policies.act.modeling_act"]
    if py.exists() and subprocess.run(probe, capture_output=True).returncode == 0:
        return py
    print(
        f"making LeRobot {LEROBOT_VERSION}'s environment in {py.parent.parent} (once; a few minutes)",
        flush=True,
    )
    subprocess.run([sys.executable, "-m", "venv", str(py.parent.parent)], check=True)
    pip = [str(py), "-m", "pip", "install", "-q"]
    tv = __import__("torchvision").__version__
    subprocess.run(
        [*pip, f"torch=={torch.__version__.split('+')[0]}", f"torchvision=={tv.split('+')[0]}"],
        check=True,
    )
    subprocess.run([*pip, *LEROBOT_DEPS], check=True)
    subprocess.run([*pip, "--no-deps", f"lerobot=={LEROBOT_VERSION}"], check=True)
    subprocess.run(probe, check=True)
    return py


class Worker:
    """One side's worker process: built and warmed up once, then timed in bursts. `src`: import
    colada from this source folder instead (an older checkout, for before/after figures)."""

    def __init__(
        self,
        python: Path | str,
        side: str,
        row: str,
        threads: int,
        extra: list[str],
        src: str | None = None,
    ) -> None:
        env = {**os.environ, "OMP_NUM_THREADS": str(threads), "MKL_NUM_THREADS": str(threads)}
        if src is not None:
            env["PYTHONPATH"] = src
        cmd = [
            str(python),
            str(WORKER),
            "--side",
            side,
            "--row",
            row,
            "--threads",
            str(threads),
            *extra,
        ]
        self.name = f"{side} {row}"
        self.proc = subprocess.Popen(
            cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env
        )
        self.info = self.ask("info")

    def ask(self, line: str) -> dict:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        reply = self.proc.stdout.readline()
        if not reply:
            raise RuntimeError(f"the {self.name} worker exited (rc {self.proc.wait()})")
        return json.loads(reply)

    def burst(self, n: int) -> list[float]:
        return self.ask(f"run {n}")["ms"]

    def close(self) -> None:
        if self.proc.poll() is None:
            assert self.proc.stdin is not None
            self.proc.stdin.write("quit\n")
            self.proc.stdin.close()
            self.proc.wait(timeout=30)


def alternate(
    a: Worker, b: Worker, n: int, rounds: int
) -> tuple[list[float], list[float], list[float]]:
    """All of a's and b's per-call ms, and b's median over a's per round; rounds alternate order."""
    ms_a: list[float] = []
    ms_b: list[float] = []
    ratios = []
    for r in range(rounds):
        if r % 2 == 0:
            got_a = a.burst(n)
            got_b = b.burst(n)
        else:
            got_b = b.burst(n)
            got_a = a.burst(n)
        ms_a += got_a
        ms_b += got_b
        ratios.append(statistics.median(got_b) / statistics.median(got_a))
    return ms_a, ms_b, ratios


def side_by_side(args: argparse.Namespace, extra: list[str]) -> None:
    py = peer_python(Path(args.peer_root).expanduser())
    print("\n## Side by side with LeRobot's ACT, same run\n")
    table = []
    for row in args.rows:
        ours = Worker(sys.executable, "colada", row, args.threads, extra)
        peer = Worker(py, "lerobot", row, args.threads, extra)
        try:
            if row == args.rows[0]:
                print(
                    f"this project: torch {ours.info['torch']}, {ours.info['threads']} threads; "
                    f"LeRobot {LEROBOT_VERSION}: torch {peer.info['torch']}, {peer.info['threads']} threads\n"
                )
            ms_o, ms_p, ratios = alternate(ours, peer, BURST[row.split("-")[0]], args.rounds)
        finally:
            ours.close()
            peer.close()
        table.append(
            (
                row,
                statistics.median(ms_p),
                statistics.median(ms_o),
                ratios,
                peer.info["trainable"],
                ours.info["trainable"],
            )
        )
    print(
        "| row | LeRobot ms | ours ms | LeRobot / ours (per-round range) | trained parameters LeRobot / ours |"
    )
    print("|---|---|---|---|---|")
    for row, mp, mo, ratios, tp, to in table:
        trained = f"{tp:,} / {to:,}" if tp else "inference"
        print(
            f"| {row} | {mp:.1f} | {mo:.1f} | {statistics.median(ratios):.2f}x ({min(ratios):.2f}-{max(ratios):.2f}) | {trained} |"
        )


# The cpu preset as SkillLibrary.learn trains it (batch 32, no dropout), in the worker's flags.
CPU_PRESET = [
    "--d-model",
    "64",
    "--heads",
    "4",
    "--ff",
    "256",
    "--encoder-layers",
    "2",
    "--decoder-layers",
    "2",
    "--vae-layers",
    "2",
    "--chunk",
    "10",
    "--dropout",
    "0",
    "--batch",
    "32",
]


def before_after(args: argparse.Namespace, extra: list[str]) -> None:
    print(f"\n## This project before ({args.before}) and now, same run\n")
    print("| row | before ms | now ms | before / now (per-round range) |")
    print("|---|---|---|---|")
    for row in (*args.rows, "learn-state", "learn-cams"):
        old = Worker(sys.executable, "colada", row, args.threads, extra, src=args.before)
        new = Worker(sys.executable, "colada", row, args.threads, extra)
        try:
            ms_n, ms_o, ratios = alternate(new, old, BURST[row.split("-")[0]], args.rounds)
        finally:
            old.close()
            new.close()
        print(
            f"| {row} | {statistics.median(ms_o):.1f} | {statistics.median(ms_n):.1f} | "
            f"{statistics.median(ratios):.2f}x ({min(ratios):.2f}-{max(ratios):.2f}) |",
            flush=True,
        )


def adapter_vs_full(args: argparse.Namespace, extra: list[str]) -> None:
    print(
        "\n## Adapter-only learning step vs full training step (this project, same size, same run)\n"
    )
    print(
        "| size | inputs | full step ms | adapter step ms | full / adapter (per-round range) | trained parameters full / adapter |"
    )
    print("|---|---|---|---|---|---|")
    for size, flags in (
        ("side-by-side size, batch 8", extra),
        ("cpu preset, batch 32", CPU_PRESET),
    ):
        for kind in ("state", "cams"):
            full = Worker(sys.executable, "colada", f"train-{kind}", args.threads, flags)
            learn = Worker(sys.executable, "colada", f"learn-{kind}", args.threads, flags)
            try:
                ms_l, ms_f, ratios = alternate(learn, full, BURST["learn"], args.rounds)
            finally:
                full.close()
                learn.close()
            print(
                f"| {size} | {kind} | {statistics.median(ms_f):.1f} | {statistics.median(ms_l):.1f} | "
                f"{statistics.median(ratios):.2f}x ({min(ratios):.2f}-{max(ratios):.2f}) | "
                f"{full.info['trainable']:,} / {learn.info['trainable']:,} |",
                flush=True,
            )


def timed(fn, n: int, mean: bool = False) -> float:
    """Median (or mean) ms of n calls after one warm-up call."""
    fn()
    ms = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ms.append((time.perf_counter() - t0) * 1000)
    return statistics.fmean(ms) if mean else statistics.median(ms)


def presets(names: list[str]) -> None:
    from colada.policies.act import PRESETS

    print("\n## This project's presets: control step, chunk, adapter share, skill switch\n")
    print(
        "act() is the mean over 100 control steps (in chunk mode most steps pop a queued action); a switch"
    )
    print(
        "is set_skill to the other skill plus that skill's first act(), which merges its adapter.\n"
    )
    print(
        "| preset | cams | act() ms ensemble | act() ms chunk | chunk ms | adapter share | set_skill ms | switch + first act() ms |"
    )
    print("|---|---|---|---|---|---|---|---|")
    S, A = 91, 8
    for name in names:
        kw = {k: v for k, v in PRESETS[name].items() if k != "train_backbone"}
        for cams in ((), ("front", "wrist")):
            cfg = ACTConfig.from_preset("cpu", S, A, cameras=cams, pretrained_backbone=False, **kw)
            model = ACTLoRA(cfg)
            model.add_skill("a", "", NormStats.identity(S, A))
            model.add_skill("b", "", NormStats.identity(S, A))
            model.eval()
            obs = {"state": np.zeros(S, np.float32)}
            for cam in cams:
                obs[f"{cam}_rgb"] = np.zeros((cfg.image_size, cfg.image_size, 3), np.uint8)
            act_ms = {}
            runners = {}
            for mode in ("ensemble", "chunk"):
                object.__setattr__(
                    model, "config", type(cfg)(**{**cfg.to_json(), "execution": mode})
                )
                runners[mode] = {k: model.runner(k, torch.device("cpu")) for k in ("a", "b")}
                runner = runners[mode]["a"]
                runner.reset()
                act_ms[mode] = timed(lambda r=runner, o=obs: r.act(o), 100, mean=True)
            images = torch.zeros(1, len(cams), 3, cfg.image_size, cfg.image_size) if cams else None

            def chunk(model=model, images=images) -> None:
                with torch.inference_mode():
                    model.predict_chunk("a", torch.zeros(1, S), images)

            counts = model.parameter_counts()
            set_skill = timed(lambda m=model: (m.set_skill("a"), m.set_skill("b")), 200) / 2
            ens = runners["ensemble"]
            turn = iter(("b", "a") * 20)

            def switch(ens=ens, turn=turn, obs=obs) -> None:  # the other skill's first control step
                r = ens[next(turn)]
                r.reset()
                r.act(obs)

            print(
                f"| {name} | {len(cams)} | {act_ms['ensemble']:.2f} | {act_ms['chunk']:.2f} | {timed(chunk, 20):.2f} | "
                f"{counts['adapter'] / counts['base']:.2%} | {set_skill:.3f} | {timed(switch, 20):.2f} |",
                flush=True,
            )


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--threads", type=int, default=2, help="torch threads on every side")
    ap.add_argument("--rounds", type=int, default=4, help="alternations per row (A-B, B-A, ...)")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--peer", choices=("lerobot", "none"), default="lerobot")
    ap.add_argument(
        "--rows",
        nargs="+",
        choices=SIDE_BY_SIDE,
        default=list(SIDE_BY_SIDE),
        help="side-by-side rows",
    )
    ap.add_argument("--no-adapter", action="store_true", help="skip the adapter-vs-full table")
    ap.add_argument(
        "--before", help="also time this project's code from this src folder (an older checkout)"
    )
    ap.add_argument(
        "--peer-root", default="~/.cache/colada/peers", help="where LeRobot's environment lives"
    )
    ap.add_argument("--presets", nargs="*", default=["cpu", "libero"])
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    extra = ["--batch", str(args.batch)]
    print(
        f"bench_act: torch {torch.__version__}, {args.threads} threads, batch {args.batch}, "
        f"{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}"
    )
    if args.peer == "lerobot":
        side_by_side(args, extra)
    if args.before:
        before_after(args, extra)
    if not args.no_adapter:
        adapter_vs_full(args, extra)
    if args.presets:
        presets(args.presets)


if __name__ == "__main__":
    main()
