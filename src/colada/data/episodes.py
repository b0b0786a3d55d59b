"""Episode files in the robomimic/LIBERO-shaped HDF5 schema of DESIGN.md.

    /data                         attrs: schema_version, suite, task, skill, description, control, fps
    /data/demo_<i>/obs/state      float32 [T, S]
    /data/demo_<i>/obs/<cam>_rgb  uint8 [T, H, W, 3]
    /data/demo_<i>/actions        float32 [T, A]
    /data/demo_<i>                attrs: num_samples, success, seed

Every read is validated; each defect is an `EpisodeError` naming the file, the demo and the key.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from colada.errors import EpisodeError
from colada.io import atomic_path

SCHEMA_VERSION = 1
FILE_ATTRS = ("suite", "task", "skill", "description", "control", "fps")


@dataclass
class Episode:
    """One demonstration: observations keyed like the file's obs group, and actions [T, A]."""

    obs: dict[str, np.ndarray]
    actions: np.ndarray
    success: bool = True
    seed: int = -1

    def __len__(self) -> int:
        return int(self.actions.shape[0])

    @property
    def cameras(self) -> list[str]:
        return sorted(k[: -len("_rgb")] for k in self.obs if k.endswith("_rgb"))


@dataclass
class EpisodeFile:
    """The episodes of one file plus the file-level attributes."""

    episodes: list[Episode]
    suite: str = ""
    task: str = ""
    skill: str = ""
    description: str = ""
    control: str = "ee_delta"
    fps: float = 20.0
    extra: dict[str, object] = field(default_factory=dict)

    @property
    def state_dim(self) -> int:
        return int(self.episodes[0].obs["state"].shape[1])

    @property
    def action_dim(self) -> int:
        return int(self.episodes[0].actions.shape[1])

    @property
    def cameras(self) -> list[str]:
        return self.episodes[0].cameras


def slug(text: str) -> str:
    """`text` as a skill or task name: lowercase ASCII letters and digits, runs of anything else
    one hyphen ("Add the tomato!" -> "add-the-tomato"); "" when it has no letter or digit."""
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")


def _demo_key(name: str) -> int:
    try:
        return int(name.split("_", 1)[1])
    except (IndexError, ValueError):
        return 1 << 30


def demo_groups(path: Path, data: h5py.Group) -> Iterator[tuple[str, h5py.Group]]:
    """The `demo_<i>` groups of a robomimic-layout /data group, in index order, each checked to
    hold its actions (an `EpisodeError` naming the file and demo otherwise)."""
    for name in sorted((k for k in data if k.startswith("demo_")), key=_demo_key):
        g = data[name]
        if "actions" not in g:
            raise EpisodeError(path, "has no actions", name, "actions")
        yield name, g


def validate_episodes(episodes: Sequence[Episode], source: object = "<memory>") -> None:
    """Raise `EpisodeError` on the first defect: empty, wrong dtype/shape, NaN/inf, mismatch."""
    if len(episodes) == 0:
        raise EpisodeError(source, "holds no demonstrations")
    ref_state = ref_action = None
    ref_cams: list[str] | None = None
    for i, ep in enumerate(episodes):
        demo = f"demo_{i}"
        actions = np.asarray(ep.actions)
        if actions.ndim != 2:
            raise EpisodeError(
                source, f"expected actions of shape [T, A], got {actions.shape}", demo, "actions"
            )
        if actions.shape[0] == 0:
            raise EpisodeError(source, "is empty (0 steps)", demo, "actions")
        if not np.issubdtype(actions.dtype, np.floating):
            raise EpisodeError(
                source, f"expected float actions, got {actions.dtype}", demo, "actions"
            )
        if not np.isfinite(actions).all():
            raise EpisodeError(source, "contains NaN or inf", demo, "actions")
        if "state" not in ep.obs:
            raise EpisodeError(source, "has no obs/state", demo, "obs/state")
        T = actions.shape[0]
        for key, value in ep.obs.items():
            arr = np.asarray(value)
            where = f"obs/{key}"
            if arr.shape[:1] != (T,):
                raise EpisodeError(
                    source,
                    f"has {arr.shape[0] if arr.ndim else 0} steps but actions have {T}",
                    demo,
                    where,
                )
            if key == "state":
                if arr.ndim != 2:
                    raise EpisodeError(
                        source, f"expected shape [T, S], got {arr.shape}", demo, where
                    )
                if not np.issubdtype(arr.dtype, np.floating):
                    raise EpisodeError(
                        source, f"expected float state, got {arr.dtype}", demo, where
                    )
                if not np.isfinite(arr).all():
                    raise EpisodeError(source, "contains NaN or inf", demo, where)
            elif key.endswith("_rgb"):
                if arr.ndim != 4 or arr.shape[-1] != 3:
                    raise EpisodeError(
                        source, f"expected shape [T, H, W, 3], got {arr.shape}", demo, where
                    )
                if arr.dtype != np.uint8:
                    raise EpisodeError(
                        source, f"expected uint8 images, got {arr.dtype}", demo, where
                    )
        cams = ep.cameras
        s, a = ep.obs["state"].shape[1], actions.shape[1]
        if ref_state is None:
            ref_state, ref_action, ref_cams = s, a, cams
        else:
            if s != ref_state:
                raise EpisodeError(
                    source, f"state size {s} differs from demo_0's {ref_state}", demo, "obs/state"
                )
            if a != ref_action:
                raise EpisodeError(
                    source, f"action size {a} differs from demo_0's {ref_action}", demo, "actions"
                )
            if cams != ref_cams:
                raise EpisodeError(
                    source, f"cameras {cams} differ from demo_0's {ref_cams}", demo, "obs"
                )


def write_episodes(
    path: str | os.PathLike[str], file: EpisodeFile, *, compress: bool = True
) -> Path:
    """Validate and write `file` atomically. Images are gzip-compressed and chunked per frame."""
    path = Path(path)
    validate_episodes(file.episodes, path)
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h5:
        data = h5.create_group("data")
        data.attrs["schema_version"] = SCHEMA_VERSION
        for name in FILE_ATTRS:
            data.attrs[name] = getattr(file, name)
        for key, value in file.extra.items():
            data.attrs[key] = value
        total = 0
        for i, ep in enumerate(file.episodes):
            g = data.create_group(f"demo_{i}")
            obs = g.create_group("obs")
            for key, value in ep.obs.items():
                arr = np.ascontiguousarray(value)
                if key.endswith("_rgb"):
                    obs.create_dataset(
                        key,
                        data=arr,
                        chunks=(1, *arr.shape[1:]),
                        compression="gzip" if compress else None,
                        compression_opts=1 if compress else None,
                    )
                else:
                    obs.create_dataset(key, data=arr.astype(np.float32))
            g.create_dataset("actions", data=np.asarray(ep.actions, dtype=np.float32))
            g.attrs["num_samples"] = len(ep)
            g.attrs["success"] = bool(ep.success)
            g.attrs["seed"] = int(ep.seed)
            total += len(ep)
        data.attrs["total"] = total
    return path


def open_h5(path: Path) -> h5py.File:
    """Open an HDF5 file for reading; a missing or unreadable file is an `EpisodeError`."""
    if not path.exists():
        raise EpisodeError(path, "no such file")
    try:
        return h5py.File(path, "r")
    except OSError as e:
        raise EpisodeError(path, f"is not a readable HDF5 file ({e.__class__.__name__})") from None


def read_episodes(
    path: str | os.PathLike[str], *, cameras: Sequence[str] | None = None, load_images: bool = True
) -> EpisodeFile:
    """Read and validate an episode file. `cameras` selects image keys (default: all)."""
    path = Path(path)
    with open_h5(path) as h5:
        if "data" not in h5:
            raise EpisodeError(path, "has no /data group (not a COLADA/robomimic episode file)")
        data = h5["data"]
        version = int(data.attrs.get("schema_version", SCHEMA_VERSION))
        if version > SCHEMA_VERSION:
            raise EpisodeError(
                path, f"schema_version {version} is newer than this COLADA ({SCHEMA_VERSION})"
            )
        episodes: list[Episode] = []
        for name, g in demo_groups(path, data):
            if "obs" not in g or "state" not in g["obs"]:
                raise EpisodeError(path, "has no obs/state", name, "obs/state")
            obs_group = g["obs"]
            obs: dict[str, np.ndarray] = {}
            for key in obs_group:
                if key.endswith("_rgb"):
                    if not load_images:
                        continue
                    if cameras is not None and key[: -len("_rgb")] not in cameras:
                        continue
                obs[key] = obs_group[key][()]
            if cameras is not None:
                for cam in cameras:
                    if f"{cam}_rgb" not in obs_group:
                        raise EpisodeError(path, f"has no camera '{cam}'", name, f"obs/{cam}_rgb")
            episodes.append(
                Episode(
                    obs=obs,
                    actions=g["actions"][()],
                    success=bool(g.attrs.get("success", True)),
                    seed=int(g.attrs.get("seed", -1)),
                )
            )
        attrs = {k: data.attrs[k] for k in FILE_ATTRS if k in data.attrs}
    # h5py returns numpy scalars/bytes for attrs; normalise to Python types
    clean = {
        k: (v.decode() if isinstance(v, bytes) else v.item() if hasattr(v, "item") else v)
        for k, v in attrs.items()
    }
    validate_episodes(episodes, path)
    return EpisodeFile(episodes=episodes, **clean)  # type: ignore[arg-type]
