"""Camera frames -> the policy's pictures: channel order, mounting rotation, square crop, resize.

Pure numpy (and Pillow for resampling), so every step is testable on synthetic arrays. The
result matches what the simulator renders: upright uint8 RGB [size, size, 3].
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from colada.errors import HardwareError

ChannelOrder = Literal["rgb", "bgr"]


def to_rgb(image: np.ndarray, order: ChannelOrder) -> np.ndarray:
    """RGB channel order from `order` ('rgb' or 'bgr', OpenCV's and RealSense bgr8's)."""
    if order == "rgb":
        return image
    if order == "bgr":
        return image[..., ::-1]
    raise HardwareError(f"unknown channel order '{order}' (expected rgb or bgr)")


def upright(image: np.ndarray, rotate: int = 0, flip: bool = False) -> np.ndarray:
    """Undo the camera's mounting: rotate clockwise by `rotate` degrees, then mirror if `flip`."""
    if rotate not in (0, 90, 180, 270):
        raise HardwareError(f"rotate must be 0, 90, 180 or 270 degrees, got {rotate}")
    out = np.rot90(image, k=-(rotate // 90)) if rotate else image
    return out[:, ::-1] if flip else out


def center_square(image: np.ndarray) -> np.ndarray:
    """The largest centred square of an [H, W, C] image."""
    h, w = image.shape[:2]
    s = min(h, w)
    top, left = (h - s) // 2, (w - s) // 2
    return image[top : top + s, left : left + s]


def resize(image: np.ndarray, height: int, width: int) -> np.ndarray:
    """Resample uint8 [H, W, 3] to [height, width, 3] (antialiased bilinear)."""
    if image.shape[:2] == (height, width):
        return image
    from PIL import Image

    pil = Image.fromarray(np.ascontiguousarray(image))
    return np.asarray(pil.resize((width, height), Image.Resampling.BILINEAR))


def to_policy_image(
    image: np.ndarray,
    size: int,
    *,
    order: ChannelOrder = "rgb",
    rotate: int = 0,
    flip: bool = False,
    crop: Literal["center", "none"] = "center",
) -> np.ndarray:
    """A camera frame as the policy sees it: upright uint8 RGB [size, size, 3], contiguous."""
    img = np.asarray(image)
    if img.ndim != 3 or img.shape[2] != 3:
        raise HardwareError(f"a color frame must be [H, W, 3], got shape {img.shape}")
    if img.dtype != np.uint8:
        raise HardwareError(f"a color frame must be uint8, got {img.dtype}")
    if size < 1:
        raise HardwareError(f"image size must be >= 1, got {size}")
    img = upright(to_rgb(img, order), rotate, flip)
    if crop == "center":
        img = center_square(img)
    elif crop != "none":
        raise HardwareError(f"crop must be 'center' or 'none', got '{crop}'")
    return np.ascontiguousarray(resize(img, size, size))
