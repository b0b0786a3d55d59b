"""What a policy's runner reads from an observation dict, checked: the state vector and the
cameras' frames (`{camera}_rgb`, uint8 [H, W, 3]). Every policy family's runner uses these, so a
malformed observation fails the same way, naming the runner, whichever policy meets it."""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

from colada.errors import ShapeMismatchError


def state_of(obs: dict[str, np.ndarray], state_dim: int, where: str) -> np.ndarray:
    """obs["state"] as float32 [state_dim]; a `ShapeMismatchError` naming `where` otherwise."""
    state = np.asarray(obs.get("state"), dtype=np.float32)
    if state.shape != (state_dim,):
        raise ShapeMismatchError(
            f"{where}: obs['state'] has shape {state.shape}, expected ({state_dim},)"
        )
    return state


def images_to_tensor(
    obs: dict[str, np.ndarray],
    cameras: tuple[str, ...],
    size: int,
    device: torch.device,
    where: str,
) -> torch.Tensor:
    """uint8 [H, W, 3] per camera -> float [1, N, 3, size, size] in [0, 1]."""
    frames = []
    for cam in cameras:
        key = f"{cam}_rgb"
        if key not in obs:
            raise ShapeMismatchError(
                f"{where}: observation lacks '{key}' (cameras: {', '.join(cameras)})"
            )
        img = np.asarray(obs[key])
        if img.ndim != 3 or img.shape[-1] != 3 or img.dtype != np.uint8:
            raise ShapeMismatchError(
                f"{where}: obs['{key}'] must be uint8 [H, W, 3], got {img.dtype} {img.shape}"
            )
        frames.append(torch.from_numpy(np.ascontiguousarray(img)).permute(2, 0, 1))
    x = torch.stack(frames)[None].to(device=device, dtype=torch.float32) / 255.0
    if x.shape[-1] != size or x.shape[-2] != size:
        x = F.interpolate(
            x.flatten(0, 1), size=(size, size), mode="bilinear", align_corners=False
        ).view(1, len(cameras), 3, size, size)
    return x
