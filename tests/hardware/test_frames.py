"""Frame conversion on synthetic pictures."""

from __future__ import annotations

import numpy as np
import pytest

from colada.errors import HardwareError
from colada.hardware import center_square, to_policy_image, to_rgb, upright


def _marked(h: int = 48, w: int = 64) -> np.ndarray:
    """Red everywhere, a green block in the top-left corner."""
    img = np.zeros((h, w, 3), np.uint8)
    img[..., 0] = 200
    img[: h // 4, : w // 4] = (0, 255, 0)
    return img


def test_bgr_to_rgb_swaps_channels():
    img = _marked()
    bgr = img[..., ::-1].copy()
    np.testing.assert_array_equal(to_rgb(bgr, "bgr"), img)
    assert to_rgb(img, "rgb") is img
    with pytest.raises(HardwareError, match="channel order"):
        to_rgb(img, "hsv")  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "rotate, flip, corner",
    [
        (0, False, (0, 0)),
        (90, False, (0, -1)),
        (180, False, (-1, -1)),
        (270, False, (-1, 0)),
        (0, True, (0, -1)),
    ],
)
def test_upright_moves_the_marker(rotate, flip, corner):
    out = upright(_marked(), rotate, flip)
    assert out.shape == ((48, 64, 3) if rotate in (0, 180) else (64, 48, 3))
    assert tuple(out[corner[0], corner[1]]) == (0, 255, 0)


def test_center_square_and_policy_image():
    img = _marked(48, 64)
    sq = center_square(img)
    assert sq.shape == (48, 48, 3)
    np.testing.assert_array_equal(sq, img[:, 8:56])
    out = to_policy_image(img, 24, order="bgr", rotate=180)
    assert out.shape == (24, 24, 3) and out.dtype == np.uint8 and out.flags["C_CONTIGUOUS"]
    # BGR input: the red background becomes blue; rotated 180: the block sits bottom-right.
    assert out[12, 4, 2] > 150 and out[12, 4, 0] < 50
    assert out[-1, -1, 1] > 200


def test_resize_keeps_flat_colors():
    img = np.full((480, 640, 3), 77, np.uint8)
    out = to_policy_image(img, 128)
    assert out.shape == (128, 128, 3) and np.all(out == 77)
    assert to_policy_image(img, 100, crop="none").shape == (100, 100, 3)


@pytest.mark.parametrize(
    "img, needle",
    [
        (np.zeros((8, 8), np.uint8), r"\[H, W, 3\]"),
        (np.zeros((8, 8, 4), np.uint8), r"\[H, W, 3\]"),
        (np.zeros((8, 8, 3), np.float32), "uint8"),
    ],
)
def test_bad_frames(img, needle):
    with pytest.raises(HardwareError, match=needle):
        to_policy_image(img, 8)


def test_bad_rotation():
    with pytest.raises(HardwareError, match="rotate"):
        upright(_marked(), 45)
