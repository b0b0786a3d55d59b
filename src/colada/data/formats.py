"""Every episode source COLADA reads, behind one loader, and conversion between them.

A path is read as: a folder -> a LeRobotDataset v3.0 (colada.data.lerobot); an HDF5 file in
LIBERO's schema -> colada.data.libero; any other file -> COLADA's own episode file.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

from colada.data.episodes import EpisodeFile, read_episodes, write_episodes
from colada.errors import ConfigError

FORMATS = ("hdf5", "lerobot")


def load_episode_file(
    path: str | os.PathLike[str], cameras: Sequence[str] | None = ()
) -> EpisodeFile:
    """Read any episode source, loading the images of `cameras` only (`()`, the default: none,
    for state-only policies; None: every camera)."""
    from colada.data import lerobot, libero

    cams = None if cameras is None else tuple(cameras)
    load_images = cams is None or bool(cams)
    if lerobot.is_lerobot_folder(path):
        return lerobot.read_lerobot(path, cameras=cams, load_images=load_images)
    if libero.is_libero_file(path):
        return libero.read_libero(path, load_images=load_images)
    return read_episodes(path, cameras=cams, load_images=load_images)


def write_episode_file(
    path: str | os.PathLike[str],
    file: EpisodeFile,
    fmt: str = "hdf5",
    *,
    overwrite: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write `file` as an HDF5 episode file or a LeRobot dataset folder (atomically either way).

    `progress(done, total)` follows the video encoding of a LeRobot folder."""
    if fmt == "hdf5":
        if Path(path).exists() and not overwrite:
            raise FileExistsError(17, "exists (--overwrite replaces it)", str(path))
        return write_episodes(path, file)
    if fmt == "lerobot":
        from colada.data.lerobot import write_lerobot

        return write_lerobot(path, file, overwrite=overwrite, progress=progress)
    raise ConfigError(f"unknown episode format '{fmt}' (known: {', '.join(FORMATS)})")


def convert_episodes(
    source: str | os.PathLike[str],
    fmt: str,
    dest: str | os.PathLike[str],
    *,
    overwrite: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> EpisodeFile:
    """Read every episode of `source` (cameras included) and write them to `dest` as `fmt`."""
    if fmt not in FORMATS:
        raise ConfigError(f"unknown episode format '{fmt}' (known: {', '.join(FORMATS)})")
    data = load_episode_file(source, cameras=None)
    write_episode_file(dest, data, fmt, overwrite=overwrite, progress=progress)
    return data
