"""Render a finished sandwich made by the scripted experts: docs/kitchen.png.

    python benchmarks/render_kitchen.py [--sandwich ham-and-cheese] [--size 480] [--out docs/kitchen.png]

Also writes the top and wrist views next to it with --all-cameras.
"""

from __future__ import annotations

import argparse
import os

import imageio.v3 as iio
import numpy as np

from colada.envs.kitchen import KitchenScene, get_sandwich, sandwich_success
from colada.envs.kitchen.experts import run_sandwich


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sandwich", default="ham-and-cheese")
    ap.add_argument("--size", type=int, default=480)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="docs/kitchen.png")
    ap.add_argument("--all-cameras", action="store_true")
    args = ap.parse_args()
    sandwich = get_sandwich(args.sandwich)
    scene = KitchenScene()
    scene.reset(args.seed)
    results = run_sandwich(scene, sandwich.skills)
    ok = sandwich_success(scene, sandwich)
    print(
        f"{sandwich.name}: skills {[r[0] for r in results]}, stack {scene.stack()}, sandwich success {ok}"
    )
    park = np.array([0.22, 0.45, 0.28])  # move the arm out of the front camera's way
    for _ in range(80):
        delta = np.clip((park - scene.command_point()) / 0.01, -1, 1)
        scene.step(scene.ee_action(np.array([*delta, -1.0])))
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    iio.imwrite(args.out, scene.render("front", args.size))
    print(f"wrote {args.out}")
    if args.all_cameras:
        stem, ext = os.path.splitext(args.out)
        for cam in ("top", "wrist"):
            path = f"{stem}-{cam}{ext}"
            iio.imwrite(path, scene.render(cam, args.size))
            print(f"wrote {path}")
    scene.close()


if __name__ == "__main__":
    main()
