"""Headless MuJoCo rendering with the fast visual settings.

MuJoCo picks its OpenGL backend from MUJOCO_GL when it is first imported, so `select_gl_backend()`
must run before `import mujoco`; `colada.envs` calls it on import. The default is EGL, which works
headless through Mesa's llvmpipe on CPU-only machines and on NVIDIA GPUs; a user's own MUJOCO_GL
is respected.

Shadows, reflections and multisampling cost ~10x on a software rasterizer (110-140 ms vs 9-13 ms
per 128 px frame), so `CameraRenderer` turns them off.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from colada.errors import RenderError

DEFAULT_GL = "egl"


def select_gl_backend() -> str:
    """Set MUJOCO_GL (and PyOpenGL's platform) to a headless default unless the user chose one."""
    if "mujoco" in sys.modules and "MUJOCO_GL" not in os.environ:
        return os.environ.get("MUJOCO_GL", "glfw")
    backend = os.environ.setdefault("MUJOCO_GL", DEFAULT_GL)
    if backend in ("egl", "osmesa"):
        os.environ.setdefault("PYOPENGL_PLATFORM", backend)
    return backend


def _load_triton_first() -> None:
    """Import Triton (when installed) before the first GL context. Mesa's llvmpipe and Triton
    each bring their own LLVM, and Triton loaded after a context exists crashes the process; torch
    imports it lazily, at the first optimizer step, so rendering and then training (a session that
    records video before it learns a skill) would segfault. The import takes ~0.2 s, once."""
    import importlib.util

    if "triton" not in sys.modules and importlib.util.find_spec("triton") is not None:
        import triton  # noqa: F401


class CameraRenderer:
    """Renders named cameras of one MuJoCo model, upright, with fast visual settings.

    `flip180` names the cameras mounted upside down (Meta-World's corner cameras); their pictures
    are rotated by 180 degrees (img[::-1, ::-1]), which is a rotation, not a mirror.
    """

    def __init__(self, model: object, size: int, flip180: tuple[str, ...] = ()) -> None:
        import mujoco

        self._mujoco = mujoco
        self.model = model
        self.size = int(size)
        self.flip180 = set(flip180)
        model.vis.quality.offsamples = 0  # type: ignore[attr-defined]
        # The offscreen buffer must hold the requested size.
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.size)  # type: ignore[attr-defined]
        model.vis.global_.offheight = max(model.vis.global_.offheight, self.size)  # type: ignore[attr-defined]
        _load_triton_first()
        try:
            self._renderer = mujoco.Renderer(model, self.size, self.size)
        except Exception as e:  # the GL stack raises many unrelated types
            backend = os.environ.get("MUJOCO_GL", "<unset>")
            raise RenderError(
                f"offscreen rendering failed with MUJOCO_GL={backend} ({e.__class__.__name__}: {e}); "
                "install Mesa's EGL (apt-get install libegl1 libgl1-mesa-dri) or set MUJOCO_GL=osmesa"
            ) from None
        flags = self._renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = 0

    def render(self, data: object, camera: str) -> np.ndarray:
        """An uint8 [size, size, 3] picture from `camera` of the current `data`."""
        self._renderer.update_scene(data, camera=camera)
        img = self._renderer.render()
        if camera in self.flip180:
            img = img[::-1, ::-1]
        return np.ascontiguousarray(img)

    def close(self) -> None:
        renderer = getattr(self, "_renderer", None)
        if renderer is not None:
            try:
                renderer.close()
            except Exception:  # EGL teardown at interpreter exit can fail harmlessly
                pass
            self._renderer = None

    def __del__(self) -> None:
        self.close()
