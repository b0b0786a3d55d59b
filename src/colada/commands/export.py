"""`colada export`: an episode source written in another format (HDF5 <-> LeRobot dataset)."""

from __future__ import annotations

import argparse
import time

from colada.commands._common import check_destination, progress_bar
from colada.errors import ConfigError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        help="write an episode file as a LeRobot dataset folder, or a LeRobot dataset as HDF5",
    )
    p.add_argument(
        "--data",
        required=True,
        help="episode source: COLADA or LIBERO HDF5, or a LeRobot dataset folder",
    )
    p.add_argument(
        "--to",
        required=True,
        nargs=2,
        metavar=("FORMAT", "PATH"),
        help="lerobot DIR (a LeRobotDataset v3.0 folder) or hdf5 FILE.hdf5",
    )
    p.add_argument("--overwrite", action="store_true", help="replace an existing destination")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from colada.data.formats import FORMATS, convert_episodes

    fmt, dest = args.to
    if fmt not in FORMATS:
        raise ConfigError(f"--to: unknown format '{fmt}' (known: {', '.join(FORMATS)})")
    if fmt == "hdf5" and not dest.endswith((".hdf5", ".h5")):
        raise ConfigError(f"--to hdf5 must name an .hdf5 file, got '{dest}'")
    check_destination(dest, "--to", "folder" if fmt == "lerobot" else "file")

    start = time.perf_counter()
    with progress_bar("encoding video frames") as progress:
        data = convert_episodes(
            args.data,
            fmt,
            dest,
            overwrite=args.overwrite,
            progress=progress,
        )
    steps = sum(len(e) for e in data.episodes)
    print(
        f"wrote {len(data.episodes)} episodes ({steps} steps, cameras {data.cameras or 'none'}) "
        f"as {fmt} to {dest} in {time.perf_counter() - start:.1f} s"
    )
    return 0
