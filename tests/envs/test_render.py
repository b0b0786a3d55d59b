"""Camera images: every Meta-World camera renders a real, upright picture, headless."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from colada.envs import EnvOptions, make_env
from colada.envs.metaworld_suites import CAMERAS, FLIPPED_CAMERAS

NEAR, FAR = (0.1, 0.62, 0.05), (0.1, 0.82, 0.05)  # on the table, near the robot / across it
LOW, HIGH = (0.0, 0.7, 0.10), (0.0, 0.7, 0.25)  # one spot at two heights


def marker_row(img: np.ndarray) -> float | None:
    """Mean row of the green goal marker's pixels (None if it is not in view)."""
    green = (img[..., 1] > 120) & (img[..., 0] < 90) & (img[..., 2] < 90)
    if green.sum() < 3:
        return None
    return float(np.nonzero(green)[0].mean())


def moves_up(rows: tuple[float | None, float | None]) -> bool:
    """True if the marker's second position is higher in the picture (smaller row)."""
    a, b = rows
    assert a is not None and b is not None, "marker not visible"
    return b < a - 2.0


@pytest.fixture(scope="module")
def env():
    env = make_env("mw-rlb15", "push", EnvOptions(cameras=CAMERAS, image_size=96))
    env.reset(seed=0)
    yield env
    env.close()


def _render_marker_at(env, camera: str, positions, rotate: bool = False):
    import mujoco

    site = env.model.site("goal").id
    env.model.site_size[site] = 0.03  # big enough to find at 96 px
    rows = []
    for pos in positions:
        env.model.site_pos[site] = pos
        mujoco.mj_forward(env.model, env.data)
        img = env.render_camera(camera)
        rows.append(marker_row(img[::-1, ::-1] if rotate else img))
    return tuple(rows)


def test_every_camera_gives_a_nonblank_image_in_the_observation(env):
    obs, _ = env.reset(seed=1)
    for cam in CAMERAS:
        img = obs[f"{cam}_rgb"]
        assert img.shape == (96, 96, 3) and img.dtype == np.uint8
        assert img.std() > 15, f"{cam} looks blank"
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50, f"{cam} has too few colours"


@pytest.mark.parametrize("camera", CAMERAS)
def test_far_side_of_the_table_is_higher_in_the_picture(env, camera):
    assert moves_up(_render_marker_at(env, camera, (NEAR, FAR)))
    # The same check on the picture turned by 180 degrees must fail: the test can catch a flip.
    assert not moves_up(_render_marker_at(env, camera, (NEAR, FAR), rotate=True))


@pytest.mark.parametrize("camera", FLIPPED_CAMERAS)
def test_up_is_up_in_the_corner_views(env, camera):
    assert moves_up(_render_marker_at(env, camera, (LOW, HIGH)))
    assert not moves_up(_render_marker_at(env, camera, (LOW, HIGH), rotate=True))


def test_corner_views_have_background_above_the_table(env):
    for cam in (*FLIPPED_CAMERAS[:2], "behindGripper"):
        img = env.render_camera(cam)
        dark = img.max(axis=-1) < 20  # no skybox: the background renders black
        q = img.shape[0] // 4
        assert dark[:q].mean() > 0.5 > dark[-q:].mean(), cam


def test_renders_headless_without_any_user_setting(tmp_path):
    clean = {
        k: v
        for k, v in os.environ.items()
        if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")
    }
    code = (
        "from colada.envs import make_env, EnvOptions\n"
        "env = make_env('mw-rlb15', 'door-close', EnvOptions(cameras=('corner',), image_size=32))\n"
        "obs, _ = env.reset(seed=0)\n"
        "assert obs['corner_rgb'].std() > 10\n"
        "env.close()\n"
        "print('ok')\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], env=clean, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip().endswith("ok")


def test_goal10_pictures_do_not_show_the_goal_marker():
    seen = {}
    for suite in ("mw-rlb15", "mw-goal10"):
        env = make_env(suite, "push", EnvOptions(cameras=("corner",), image_size=128))
        try:
            obs, _ = env.reset(seed=2)
            seen[suite] = marker_row(obs["corner_rgb"])
        finally:
            env.close()
    assert seen["mw-rlb15"] is not None  # the check sees a marker when there is one
    assert seen["mw-goal10"] is None


def test_training_after_rendering_does_not_crash():
    # Mesa's llvmpipe and Triton each load an LLVM; torch imports Triton at the first optimizer
    # step, which used to segfault once a GL context existed (a session that films, then learns).
    code = (
        "from colada.envs.kitchen import KitchenScene\n"
        "s = KitchenScene(); s.reset(0); s.render('front', 32)\n"
        "import torch\n"
        "p = torch.nn.Parameter(torch.zeros(3)); opt = torch.optim.Adam([p]); p.sum().backward(); opt.step()\n"
        "print('trained')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=180)
    assert out.returncode == 0 and out.stdout.strip() == "trained", out.stderr[-1500:]
