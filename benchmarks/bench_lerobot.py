"""Moving demonstrations between COLADA's HDF5 and a LeRobotDataset v3.0 folder: time, size, loss.

    python benchmarks/bench_lerobot.py                          # 5 door-close demos, 2 cameras, 128 px
    python benchmarks/bench_lerobot.py --episodes 20 --size 96 --cameras corner

Records scripted demonstrations (Meta-World), writes them as an episode file, then times what
`colada export --to lerobot` and `colada export --to hdf5` do (colada.data.formats.convert_episodes)
and what `colada learn --data DIR` reads (state only, and with the cameras). Prints seconds, sizes
on disk, and the frames' error through the video codec (mean |error| in levels of 255, PSNR).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from colada.data.episodes import read_episodes, write_episodes
from colada.data.formats import convert_episodes, load_episode_file
from colada.data.lerobot import frame_error
from colada.envs import EnvOptions
from colada.envs.record import record_demos


def _size_mb(path: Path) -> float:
    files = [path] if path.is_file() else [p for p in path.rglob("*") if p.is_file()]
    return sum(p.stat().st_size for p in files) / 1e6


def _timed(fn, repeats: int) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--suite", default="mw-rlb15")
    ap.add_argument("--task", default="door-close")
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--cameras", nargs="*", default=["corner", "topview"])
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--repeats", type=int, default=3, help="best of N for each timing")
    args = ap.parse_args()

    demos = record_demos(
        args.suite,
        args.task,
        args.episodes,
        EnvOptions(cameras=tuple(args.cameras), image_size=args.size),
        seed=0,
    )
    steps = sum(len(e) for e in demos.episodes)
    with tempfile.TemporaryDirectory() as tmp:
        h5, ds, back = (
            Path(tmp) / "demos.hdf5",
            Path(tmp) / "demos-lerobot",
            Path(tmp) / "back.hdf5",
        )
        write_episodes(h5, demos)
        t_export, _ = _timed(
            lambda: convert_episodes(h5, "lerobot", ds, overwrite=True), args.repeats
        )
        t_import, _ = _timed(
            lambda: convert_episodes(ds, "hdf5", back, overwrite=True), args.repeats
        )
        t_state, _ = _timed(lambda: load_episode_file(ds), args.repeats)
        t_cams, _ = _timed(lambda: load_episode_file(ds, args.cameras), args.repeats)
        t_h5, _ = _timed(lambda: load_episode_file(h5, args.cameras), args.repeats)
        again = read_episodes(back)
        same = all(
            np.array_equal(a.actions, b.actions) and np.array_equal(a.obs["state"], b.obs["state"])
            for a, b in zip(demos.episodes, again.episodes)
        )
        print(
            f"{args.episodes} episodes of {args.suite}/{args.task}, {steps} steps, cameras {args.cameras} "
            f"at {args.size} px (best of {args.repeats})"
        )
        print(f"  HDF5 {_size_mb(h5):.1f} MB -> LeRobot folder {_size_mb(ds):.1f} MB")
        print(
            f"  export HDF5 -> LeRobot  {t_export:6.2f} s   ({1000 * t_export / steps:.1f} ms per step)"
        )
        print(f"  import LeRobot -> HDF5  {t_import:6.2f} s")
        print(
            f"  read for learn, state only  {t_state:6.2f} s;  with cameras {t_cams:6.2f} s  (HDF5: {t_h5:.2f} s)"
        )
        print(f"  state and actions bitwise equal after the round trip: {same}")
        for cam in args.cameras:
            errs = [
                frame_error(a.obs[f"{cam}_rgb"], b.obs[f"{cam}_rgb"])
                for a, b in zip(demos.episodes, again.episodes)
            ]
            print(
                f"  {cam}: mean |error| {np.mean([e['mean_abs'] for e in errs]):.2f} / 255 "
                f"(worst episode {max(e['mean_abs'] for e in errs):.2f}), PSNR "
                f"{np.mean([e['psnr_db'] for e in errs]):.1f} dB (worst {min(e['psnr_db'] for e in errs):.1f})"
            )


if __name__ == "__main__":
    main()
