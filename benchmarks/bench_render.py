"""Milliseconds per rendered frame per camera: fast settings vs MuJoCo's defaults.

    python benchmarks/bench_render.py                    # 128 px, 30 frames per camera, door-close
    python benchmarks/bench_render.py --size 96 --frames 50 --task pick-place
    python benchmarks/bench_render.py --suite kitchen --task add-cheese --size 96

"fast" is `colada.envs.render.CameraRenderer` (no shadows, reflections or multisampling);
"default" is a plain `mujoco.Renderer` with the model's own visual settings. For the kitchen a
third column renders the FR3 with its visual meshes instead of its collision meshes (fast
settings). The target is <= 15 ms per 128 px frame on CPU.
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
import time

from colada.envs import EnvOptions, make_env


def _time_frames(render, frames: int) -> float:
    render()  # first frame builds GL state; leave it out
    t0 = time.perf_counter()
    for _ in range(frames):
        render()
    return 1000.0 * (time.perf_counter() - t0) / frames


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--suite", default="mw-rlb15")
    p.add_argument("--task", default="door-close")
    p.add_argument("--size", type=int, default=128)
    p.add_argument("--frames", type=int, default=30)
    p.add_argument("--no-default", action="store_true", help="skip the slow default-settings pass")
    args = p.parse_args(argv)

    import mujoco

    from colada.envs import get_suite
    from colada.envs.render import CameraRenderer

    cameras = get_suite(args.suite).cameras
    env = make_env(args.suite, args.task, EnvOptions(image_size=args.size))
    env.reset(seed=0)
    scene = getattr(env, "scene", None)  # the kitchen keeps its model in its scene
    model = scene.model if scene is not None else env.model
    data = scene.data if scene is not None else env.data
    meshes = None
    if scene is not None:
        from colada.envs.kitchen.scene import build_model

        mesh_model = build_model(visual_meshes=True)
        mesh_data = mujoco.MjData(mesh_model)
        mesh_data.qpos[:] = data.qpos
        mujoco.mj_forward(mesh_model, mesh_data)
        meshes = CameraRenderer(mesh_model, args.size)
    print(
        f"MUJOCO_GL={os.environ.get('MUJOCO_GL')}  {args.suite}/{args.task}  {args.size} px, {args.frames} frames"
    )
    print(
        f"{'camera':<14} {'fast ms':>8} {'default ms':>11}"
        + (f" {'visual meshes ms':>17}" if meshes else "")
    )
    default_renderer = None
    if not args.no_default:
        # Copied before the env's first fast render, so it keeps the model's own visual settings.
        default_model = copy.deepcopy(model)
        default_renderer = mujoco.Renderer(default_model, args.size, args.size)
    fast_all, default_all, mesh_all = [], [], []
    for cam in cameras:
        extra = ""
        if meshes is not None:
            mesh_ms = _time_frames(
                lambda cam=cam: meshes.render(mesh_data, cam), max(5, args.frames // 3)
            )
            mesh_all.append(mesh_ms)
            extra = f" {mesh_ms:>17.1f}"
        fast = _time_frames(lambda cam=cam: env.render_camera(cam, args.size), args.frames)
        fast_all.append(fast)
        if default_renderer is not None:

            def render_default(cam: str = cam) -> None:
                default_renderer.update_scene(data, camera=cam)
                default_renderer.render()

            slow = _time_frames(render_default, max(5, args.frames // 3))
            default_all.append(slow)
            print(f"{cam:<14} {fast:>8.1f} {slow:>11.1f}{extra}")
        else:
            print(f"{cam:<14} {fast:>8.1f} {'-':>11}{extra}")
    mean_fast = sum(fast_all) / len(fast_all)
    line = f"{'mean':<14} {mean_fast:>8.1f}"
    line += f" {sum(default_all) / len(default_all):>11.1f}" if default_all else f" {'-':>11}"
    if mesh_all:
        line += f" {sum(mesh_all) / len(mesh_all):>17.1f}"
    print(line)
    if meshes is not None:
        meshes.close()
    if default_renderer is not None:
        default_renderer.close()
    env.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
