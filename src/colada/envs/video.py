"""Writing rollout videos: MP4 through imageio-ffmpeg when it is installed, else GIF."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from colada.errors import ConfigError
from colada.io import fsync_dir


def has_ffmpeg() -> bool:
    """Whether imageio-ffmpeg (the `video` extra) is importable."""
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        return False
    return True


def video_suffix() -> str:
    """The file suffix `write_video` will use on this installation."""
    return ".mp4" if has_ffmpeg() else ".gif"


def write_video(
    path: str | os.PathLike[str], frames: Sequence[np.ndarray], fps: float, scale: int = 1
) -> Path:
    """Write uint8 [H, W, 3] frames atomically, each enlarged `scale` times (nearest pixel: a
    policy's 64 px pictures stay small in memory and as sharp as it saw them). The suffix of
    `path` picks the format (.mp4 or .gif); MP4 needs imageio-ffmpeg. Returns the path written."""
    import imageio.v2 as imageio

    path = Path(path)
    if scale < 1:
        raise ConfigError(f"{path}: scale must be >= 1, got {scale}")
    if len(frames) == 0:
        raise ConfigError(f"{path}: no frames to write")
    suffix = path.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise ConfigError(f"{path}: video suffix must be .mp4 or .gif, got '{path.suffix}'")
    if suffix == ".mp4" and not has_ffmpeg():
        raise ConfigError(
            f"{path}: MP4 needs imageio-ffmpeg (pip install 'colada[video]'); use .gif"
        )
    path.parent.mkdir(parents=True, exist_ok=True)
    # Atomic like colada.io.atomic_path, but the temp file keeps the suffix imageio dispatches on.
    fd, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        if suffix == ".mp4":
            # Block size 1 keeps any frame size (ffmpeg would otherwise resize to multiples of 16).
            writer = imageio.get_writer(tmp, fps=fps, codec="libx264", macro_block_size=1)
        else:
            # GIF frame durations are in milliseconds.
            writer = imageio.get_writer(tmp, mode="I", duration=1000.0 / fps, loop=0)
        with writer:
            for frame in frames:
                frame = np.asarray(frame, dtype=np.uint8)
                if scale > 1:
                    frame = frame.repeat(scale, axis=0).repeat(scale, axis=1)
                writer.append_data(frame)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes it private; a video is for sharing
        os.replace(tmp, path)
        fsync_dir(path.parent)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path
