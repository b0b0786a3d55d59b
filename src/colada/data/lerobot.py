"""LeRobotDataset v3.0 folders: COLADA episodes in and out.

The layout is LeRobot's (codebase_version "v3.0", as LeRobot 0.4 writes it):

    meta/info.json                       fps, features (dtype, shape, names), path templates
    meta/tasks.parquet                   task text (the index) -> task_index
    meta/episodes/chunk-000/file-000.parquet
                                         per episode: length, tasks, where its rows and video
                                         segments are, its stats/<feature>/<stat>
    meta/stats.json                      stats of the whole dataset per feature
    data/chunk-000/file-000.parquet      a row per frame: observation.state, action, timestamp,
                                         frame_index, episode_index, index, task_index
    videos/observation.images.<cam>/chunk-000/file-000.mp4
                                         every episode's frames of one camera, back to back

COLADA maps onto it as: obs/state -> `observation.state`, actions -> `action`, obs/<cam>_rgb ->
the video feature `observation.images.<cam>`, the file's description -> the task text. What
LeRobot has no place for (suite, task and skill names, control mode, each episode's success and
seed) goes to `meta/colada.json`, which LeRobot ignores.

Parquet is read and written with pyarrow and video with PyAV (FFmpeg), the libraries LeRobot
itself stands on; LeRobot's own package cannot live in COLADA's environment (it pins torch < 2.11
and huggingface-hub < 0.36), so compatibility is proved by tests that open these folders with
LeRobot's `LeRobotDataset` in a venv of its own, and that read folders LeRobot wrote. Videos are
encoded as LeRobot encodes them by default (AV1 through SVT-AV1, yuv420p, a keyframe every 2
frames, crf 30): lossy, so frames come back close, not equal (docs/lerobot.md gives the figures).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from colada.data.episodes import Episode, EpisodeFile, slug, validate_episodes
from colada.errors import ColadaError, EpisodeError
from colada.io import atomic_folder

CODEBASE_VERSION = "v3.0"
INFO_PATH = "meta/info.json"
STATS_PATH = "meta/stats.json"
TASKS_PATH = "meta/tasks.parquet"
EPISODES_PATH = "meta/episodes/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
DATA_PATH = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
VIDEO_PATH = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
COLADA_PATH = "meta/colada.json"
STATE, ACTION, IMAGES = "observation.state", "action", "observation.images."
INDEX_COLUMNS = ("timestamp", "frame_index", "episode_index", "index", "task_index")
# LeRobot's default video settings (lerobot.datasets.video_utils.encode_video_frames).
VIDEO_CODEC, PIX_FMT, GOP, CRF = "libsvtav1", "yuv420p", 2, 30
QUANTILES = (0.01, 0.10, 0.50, 0.90, 0.99)
# What a frame keeps through AV1 at these settings, per camera and episode (tests hold the
# round trip to it): mean absolute error <= 6 levels of 255 and PSNR >= 26 dB. Measured on
# Meta-World frames: 24 px 4.8 / 27.9 dB, 64 px 3.3 / 30.5 dB, 128 px 2.3 / 32.5 dB. Single pixels
# on thin edges can be far off (colour is kept once per 2x2 pixels), so there is no max bound.
FRAME_TOLERANCE = {"mean_abs": 6.0, "psnr_db": 26.0}


def frame_error(a: np.ndarray, b: np.ndarray) -> dict[str, float]:
    """Mean absolute error (levels of 255) and PSNR (dB) between two uint8 frame stacks."""
    d = a.astype(np.float64) - b.astype(np.float64)
    mse = float((d**2).mean())
    return {
        "mean_abs": float(np.abs(d).mean()),
        "psnr_db": 99.0 if mse == 0 else float(10 * np.log10(255**2 / mse)),
    }


def within_frame_tolerance(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether `b` is `a` through the video codec, as FRAME_TOLERANCE states."""
    e = frame_error(a, b)
    return (
        e["mean_abs"] <= FRAME_TOLERANCE["mean_abs"] and e["psnr_db"] >= FRAME_TOLERANCE["psnr_db"]
    )


def _pyarrow():
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ColadaError(
            "pyarrow not found, needed for LeRobot datasets: pip install 'colada[lerobot]'"
        ) from None
    return pa, pq


def _av():
    try:
        import av
    except ImportError:
        raise ColadaError(
            "PyAV not found, needed for LeRobot dataset videos: pip install 'colada[lerobot]'"
        ) from None
    return av


def is_lerobot_folder(path: str | os.PathLike[str]) -> bool:
    """Whether `path` is a folder (a LeRobot dataset, or meant as one: it is read as one)."""
    return Path(path).is_dir()


def camera_key(camera: str) -> str:
    return IMAGES + camera


def _camera_of(key: str) -> str:
    return key[len(IMAGES) :] if key.startswith(IMAGES) else key.replace(".", "_")


# ----------------------------------------------------------------------------------- writing


def check_replaceable(path: str | os.PathLike[str]) -> None:
    """Replacing a folder deletes it: allow it only for a LeRobot dataset or an empty folder."""
    path = Path(path)
    if path.is_dir() and any(path.iterdir()) and not (path / INFO_PATH).is_file():
        raise EpisodeError(
            path,
            f"is a folder with files but no {INFO_PATH}; refusing to replace it "
            "with a LeRobot dataset (name a new or empty folder)",
        )


def _stats(x: np.ndarray) -> dict[str, Any]:
    """LeRobot's per-feature stats of [N, D] values (images: [N, H, W, 3] in 0..1, per channel)."""
    if x.ndim == 4:
        flat = x.reshape(-1, 3).astype(np.float64) / 255.0
        shape = (3, 1, 1)
    else:
        flat = x.reshape(x.shape[0], -1).astype(np.float64)
        shape = flat.shape[1:]
    out: dict[str, Any] = {
        "min": flat.min(0),
        "max": flat.max(0),
        "mean": flat.mean(0),
        "std": flat.std(0),
    }
    out.update({f"q{round(q * 100):02d}": np.quantile(flat, q, axis=0) for q in QUANTILES})
    out = {k: v.reshape(shape).tolist() for k, v in out.items()}
    out["count"] = [int(x.shape[0])]
    return out


def _encode_video(
    path: Path, frames: np.ndarray, fps: int, tick: Callable[[], None] = lambda: None
) -> None:
    av = _av()
    # SVT-AV1 prints its whole configuration to stderr unless told to keep to errors.
    os.environ.setdefault("SVT_LOG", "1")
    path.parent.mkdir(parents=True, exist_ok=True)
    T, H, W, _ = frames.shape
    with av.open(str(path), "w") as out:
        stream = out.add_stream(VIDEO_CODEC, fps, options={"g": str(GOP), "crf": str(CRF)})
        stream.pix_fmt, stream.width, stream.height = PIX_FMT, W, H
        stream.time_base = Fraction(1, fps)
        for i in range(T):
            frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(frames[i]), format="rgb24")
            frame.pts = i
            for packet in stream.encode(frame):
                out.mux(packet)
            tick()
        for packet in stream.encode():
            out.mux(packet)


def _integer_fps(fps: float, source: object) -> int:
    if fps <= 0 or abs(fps - round(fps)) > 1e-6:
        raise EpisodeError(
            source,
            f"fps {fps} is not a whole number of frames per second, which LeRobot's videos need",
        )
    return int(round(fps))


def write_lerobot(
    path: str | os.PathLike[str],
    file: EpisodeFile,
    *,
    overwrite: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Validate and write `file` as a LeRobotDataset v3.0 folder, atomically (temp folder, rename).

    `progress(done, total)` is called per video frame encoded (the slow part)."""
    pa, pq = _pyarrow()
    path = Path(path)
    if overwrite:
        check_replaceable(path)
    validate_episodes(file.episodes, path)
    fps = _integer_fps(file.fps, path)
    task = (file.description or file.skill or file.task or "demonstration").strip()
    eps = file.episodes
    cams = file.cameras
    lengths = [len(e) for e in eps]
    starts = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    total = int(starts[-1])
    state = np.concatenate([e.obs["state"] for e in eps]).astype(np.float32)
    action = np.concatenate([e.actions for e in eps]).astype(np.float32)
    frame_index = np.concatenate([np.arange(n, dtype=np.int64) for n in lengths])
    columns = {
        STATE: state,
        ACTION: action,
        "timestamp": (frame_index / fps).astype(np.float32),
        "frame_index": frame_index,
        "episode_index": np.repeat(np.arange(len(eps), dtype=np.int64), lengths),
        "index": np.arange(total, dtype=np.int64),
        "task_index": np.zeros(total, np.int64),
    }

    def vector(x: np.ndarray) -> Any:
        return pa.FixedSizeListArray.from_arrays(pa.array(x.reshape(-1)), x.shape[1])

    features: dict[str, Any] = {
        STATE: {"dtype": "float32", "shape": [state.shape[1]], "names": None},
        ACTION: {"dtype": "float32", "shape": [action.shape[1]], "names": None},
    }
    for cam in cams:
        H, W = eps[0].obs[f"{cam}_rgb"].shape[1:3]
        if H % 2 or W % 2:  # yuv420p keeps one colour sample per 2x2 pixels
            raise EpisodeError(
                path,
                f"camera '{cam}' frames are {H}x{W}; LeRobot's yuv420p video needs even sizes",
                None,
                f"obs/{cam}_rgb",
            )
        features[camera_key(cam)] = {
            "dtype": "video",
            "shape": [int(H), int(W), 3],
            "names": ["height", "width", "channels"],
            "info": {
                "video.height": int(H),
                "video.width": int(W),
                "video.codec": "av1",
                "video.pix_fmt": PIX_FMT,
                "video.is_depth_map": False,
                "video.fps": fps,
                "video.channels": 3,
                "has_audio": False,
            },
        }
    features["timestamp"] = {"dtype": "float32", "shape": [1], "names": None}
    for name in INDEX_COLUMNS[1:]:
        features[name] = {"dtype": "int64", "shape": [1], "names": None}
    info = {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": None,
        "total_episodes": len(eps),
        "total_frames": total,
        "total_tasks": 1,
        "chunks_size": 1000,
        "data_files_size_in_mb": 100,
        "video_files_size_in_mb": 200,
        "fps": fps,
        "splits": {"train": f"0:{len(eps)}"},
        "data_path": DATA_PATH,
        "video_path": VIDEO_PATH if cams else None,
        "features": features,
    }
    episode_rows: dict[str, list[Any]] = {
        "episode_index": list(range(len(eps))),
        "tasks": [[task]] * len(eps),
        "length": lengths,
        "data/chunk_index": [0] * len(eps),
        "data/file_index": [0] * len(eps),
        "dataset_from_index": starts[:-1].tolist(),
        "dataset_to_index": starts[1:].tolist(),
    }
    for cam in cams:
        key = camera_key(cam)
        episode_rows[f"videos/{key}/chunk_index"] = [0] * len(eps)
        episode_rows[f"videos/{key}/file_index"] = [0] * len(eps)
        episode_rows[f"videos/{key}/from_timestamp"] = (starts[:-1] / fps).tolist()
        episode_rows[f"videos/{key}/to_timestamp"] = (starts[1:] / fps).tolist()
    per_episode = [
        {
            STATE: e.obs["state"],
            ACTION: e.actions,
            **{camera_key(c): e.obs[f"{c}_rgb"] for c in cams},
            **{k: columns[k][starts[i] : starts[i + 1], None] for k in INDEX_COLUMNS},
        }
        for i, e in enumerate(eps)
    ]
    for key in per_episode[0]:
        for stat in (
            "min",
            "max",
            "mean",
            "std",
            "count",
            *(f"q{round(q * 100):02d}" for q in QUANTILES),
        ):
            episode_rows[f"stats/{key}/{stat}"] = []
        for ep in per_episode:
            for stat, value in _stats(ep[key]).items():
                episode_rows[f"stats/{key}/{stat}"].append(value)
    episode_rows["meta/episodes/chunk_index"] = [0] * len(eps)
    episode_rows["meta/episodes/file_index"] = [0] * len(eps)
    stats = {STATE: _stats(state), ACTION: _stats(action)}
    for k in INDEX_COLUMNS:
        stats[k] = _stats(columns[k][:, None])
    colada = {
        "schema_version": 1,
        "suite": file.suite,
        "task": file.task,
        "skill": file.skill,
        "description": file.description,
        "control": file.control,
        "fps": file.fps,
        "extra": {k: (v.item() if hasattr(v, "item") else v) for k, v in file.extra.items()},
        "episodes": [{"success": bool(e.success), "seed": int(e.seed)} for e in eps],
    }

    with atomic_folder(path, overwrite=overwrite) as tmp:
        data_file = tmp / DATA_PATH.format(chunk_index=0, file_index=0)
        data_file.parent.mkdir(parents=True)
        table = pa.table({k: vector(v) if v.ndim == 2 else pa.array(v) for k, v in columns.items()})
        pq.write_table(table, data_file, compression="snappy")
        encoded = [0]

        def tick() -> None:
            encoded[0] += 1
            if progress is not None:
                progress(encoded[0], total * len(cams))

        for cam in cams:
            frames = np.concatenate([e.obs[f"{cam}_rgb"] for e in eps])
            stats[camera_key(cam)] = _stats(frames)
            _encode_video(
                tmp / VIDEO_PATH.format(video_key=camera_key(cam), chunk_index=0, file_index=0),
                frames,
                fps,
                tick,
            )
        episodes_file = tmp / EPISODES_PATH.format(chunk_index=0, file_index=0)
        episodes_file.parent.mkdir(parents=True)
        pq.write_table(pa.table(episode_rows), episodes_file, compression="snappy")
        # LeRobot reads tasks with pandas: the task text is the frame's index column.
        tasks = pa.table(
            {"task_index": pa.array([0], pa.int64()), "__index_level_0__": pa.array([task])}
        )
        pandas_meta = {
            "index_columns": ["__index_level_0__"],
            "column_indexes": [],
            "columns": [
                {
                    "name": "task_index",
                    "field_name": "task_index",
                    "pandas_type": "int64",
                    "numpy_type": "int64",
                    "metadata": None,
                },
                {
                    "name": None,
                    "field_name": "__index_level_0__",
                    "pandas_type": "unicode",
                    "numpy_type": "object",
                    "metadata": None,
                },
            ],
            "pandas_version": "2.2.3",
        }
        tasks = tasks.replace_schema_metadata({b"pandas": json.dumps(pandas_meta).encode()})
        pq.write_table(tasks, tmp / TASKS_PATH)
        (tmp / INFO_PATH).write_text(json.dumps(info, indent=4) + "\n")
        (tmp / STATS_PATH).write_text(json.dumps(stats, indent=4) + "\n")
        (tmp / COLADA_PATH).write_text(json.dumps(colada, indent=2) + "\n")
    return path


# ----------------------------------------------------------------------------------- reading


def _read_json(root: Path, rel: str) -> Any:
    p = root / rel
    if not p.is_file():
        raise EpisodeError(
            root,
            f"has no {rel} (not a LeRobot v3 dataset folder)"
            if rel == INFO_PATH
            else f"has no {rel}",
        )
    try:
        return json.loads(p.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise EpisodeError(p, f"is not valid JSON ({e.__class__.__name__})") from None


def _read_table(root: Path, rel: str, columns: Sequence[str] | None = None):
    pa, pq = _pyarrow()
    p = root / rel
    if not p.is_file():
        raise EpisodeError(root, f"has no {rel}")
    try:
        table = pq.read_table(p)
    except (pa.ArrowException, OSError) as e:
        raise EpisodeError(p, f"is not a readable parquet file ({e.__class__.__name__})") from None
    for c in columns or ():
        if c not in table.column_names:
            raise EpisodeError(p, f"has no column '{c}'")
    return table


def _column_array(table, name: str, shape: Sequence[int], where: Path) -> np.ndarray:
    """A [N, *shape] numpy array from a scalar or (nested) list column."""
    pa, _ = _pyarrow()
    col = table.column(name).combine_chunks()
    while (
        pa.types.is_list(col.type)
        or pa.types.is_fixed_size_list(col.type)
        or pa.types.is_large_list(col.type)
    ):
        col = col.flatten()
    values = col.to_numpy(zero_copy_only=False)
    size = int(np.prod(shape)) if len(shape) else 1
    if values.size != table.num_rows * size:
        raise EpisodeError(
            where,
            f"column '{name}' holds {values.size} values, expected "
            f"{table.num_rows} rows of shape {list(shape)}",
        )
    return values.reshape(table.num_rows, *([] if tuple(shape) == (1,) else shape))


def _decode_segments(
    root: Path,
    rel: str,
    segments: dict[int, tuple[float, float, int]],
    fps: float,
    shape: Sequence[int],
) -> dict[int, np.ndarray]:
    """Frames of each episode (episode -> [L, H, W, 3]) from one video file of many episodes."""
    av = _av()
    p = root / rel
    if not p.is_file():
        raise EpisodeError(root, f"has no {rel}")
    frames: list[tuple[float, np.ndarray]] = []
    try:
        with av.open(str(p)) as container:
            stream = container.streams.video[0]
            for frame in container.decode(stream):
                t = float(frame.time) if frame.time is not None else len(frames) / fps
                frames.append((t, frame.to_ndarray(format="rgb24")))
    except (av.FFmpegError, IndexError) as e:
        raise EpisodeError(p, f"is not a readable video ({e.__class__.__name__})") from None
    times = np.array([t for t, _ in frames])
    out = {}
    half = 0.5 / fps  # a frame belongs to the segment its timestamp rounds into
    for ep, (start, end, length) in segments.items():
        picked = [i for i in np.flatnonzero((times >= start - half) & (times < end - half))]
        if len(picked) != length:
            raise EpisodeError(
                p,
                f"holds {len(picked)} frames for episode {ep} "
                f"({start:.3f}-{end:.3f} s), expected {length}",
            )
        stack = np.stack([frames[i][1] for i in picked])
        if tuple(stack.shape[1:]) != tuple(shape):
            raise EpisodeError(
                p, f"frames are {list(stack.shape[1:])}, meta/info.json says {list(shape)}"
            )
        out[ep] = stack
    return out


def _decode_images(table, name: str, where: Path) -> np.ndarray:
    """An `image` feature (PNG/JPEG bytes in the parquet) as uint8 [N, H, W, 3]."""
    import imageio.v3 as iio

    out = []
    for cell in table.column(name).to_pylist():
        data = cell.get("bytes") if isinstance(cell, dict) else None
        if not data:
            raise EpisodeError(where, f"column '{name}' has a frame without image bytes")
        img = np.asarray(iio.imread(data))
        out.append(img[..., :3] if img.ndim == 3 else np.repeat(img[..., None], 3, -1))
    return np.stack(out).astype(np.uint8)


def read_lerobot(
    path: str | os.PathLike[str],
    *,
    cameras: Sequence[str] | None = None,
    load_images: bool = True,
    task: str | None = None,
) -> EpisodeFile:
    """Read a LeRobotDataset v3.0 folder as an `EpisodeFile`.

    `observation.state` and `action` become the state and actions; each video or image feature
    `observation.images.<cam>` becomes camera `<cam>`. `cameras` picks the cameras to decode
    (default all; `load_images=False` decodes none). A dataset of several tasks needs `task`
    (its text) to pick one: COLADA learns one skill from one file. Every missing file or column
    is an `EpisodeError` naming it.
    """
    root = Path(path)
    if not root.is_dir():
        raise EpisodeError(root, "no such folder" if not root.exists() else "is not a folder")
    info = _read_json(root, INFO_PATH)
    info_file = root / INFO_PATH
    if not isinstance(info, dict):
        raise EpisodeError(info_file, "is not a JSON object")
    version = str(info.get("codebase_version", ""))
    if not version.startswith("v3"):
        raise EpisodeError(
            info_file,
            f"codebase_version is '{version or 'missing'}', expected v3.0 "
            "(convert older datasets with LeRobot's convert_dataset_v21_to_v30)",
        )
    for key in ("fps", "features", "data_path"):
        if key not in info:
            raise EpisodeError(info_file, f"has no '{key}'")
    features = info["features"]
    for key in (STATE, ACTION):
        if key not in features:
            raise EpisodeError(
                info_file, f"has no feature '{key}' (COLADA needs state and actions)"
            )
    fps = float(info["fps"])
    image_keys = [k for k, f in features.items() if f.get("dtype") in ("video", "image")]
    wanted = (
        []
        if not load_images
        else [k for k in image_keys if cameras is None or _camera_of(k) in cameras]
    )
    if cameras is not None and load_images:
        known = {_camera_of(k) for k in image_keys}
        for cam in cameras:
            if cam not in known:
                raise EpisodeError(
                    info_file,
                    f"has no camera '{cam}' (feature '{camera_key(cam)}'; "
                    f"cameras: {sorted(known) or 'none'})",
                )
    task_table = _read_table(root, TASKS_PATH, ["task_index"])
    text_col = next(
        (c for c in ("task", "__index_level_0__") if c in task_table.column_names), None
    )
    if text_col is None:
        raise EpisodeError(root / TASKS_PATH, "has no column 'task' (the task text)")
    task_text = dict(
        zip(task_table.column("task_index").to_pylist(), task_table.column(text_col).to_pylist())
    )

    meta_dir = root / "meta/episodes"
    meta_files = sorted(meta_dir.glob("chunk-*/file-*.parquet"))
    if not meta_files:
        raise EpisodeError(root, "has no meta/episodes/chunk-*/file-*.parquet")
    needed = ["episode_index", "data/chunk_index", "data/file_index"]
    for k in wanted:
        if features[k]["dtype"] == "video":
            needed += [
                f"videos/{k}/{c}"
                for c in ("chunk_index", "file_index", "from_timestamp", "to_timestamp")
            ]
    episodes_meta: list[dict[str, Any]] = []
    for f in meta_files:
        rel = str(f.relative_to(root))
        t = _read_table(root, rel, needed)
        t = t.select([c for c in t.column_names if not c.startswith("stats/")])
        episodes_meta += t.to_pylist()
    episodes_meta.sort(key=lambda r: r["episode_index"])

    # The frames: every data file the episodes point at, rows grouped by episode.
    data_cols = [STATE, ACTION, "episode_index", "frame_index", "task_index"]
    data_cols += [k for k in wanted if features[k]["dtype"] == "image"]
    rows: dict[int, dict[str, np.ndarray]] = {}
    for chunk, index in sorted(
        {(r["data/chunk_index"], r["data/file_index"]) for r in episodes_meta}
    ):
        rel = info["data_path"].format(chunk_index=chunk, file_index=index)
        table = _read_table(root, rel, data_cols)
        where = root / rel
        arrays = {
            STATE: _column_array(table, STATE, features[STATE]["shape"], where),
            ACTION: _column_array(table, ACTION, features[ACTION]["shape"], where),
            **{
                k: _column_array(table, k, [1], where)
                for k in ("episode_index", "frame_index", "task_index")
            },
        }
        for k in wanted:
            if features[k]["dtype"] == "image":
                arrays[k] = _decode_images(table, k, where)
        for ep in np.unique(arrays["episode_index"]):
            sel = np.flatnonzero(arrays["episode_index"] == ep)
            sel = sel[np.argsort(arrays["frame_index"][sel], kind="stable")]
            rows[int(ep)] = {k: v[sel] for k, v in arrays.items()}
    for r in episodes_meta:
        if r["episode_index"] not in rows:
            raise EpisodeError(
                root,
                f"episode {r['episode_index']} has no rows in "
                + info["data_path"].format(
                    chunk_index=r["data/chunk_index"], file_index=r["data/file_index"]
                ),
            )

    # Which task each episode is: the text of its frames' task_index.
    ep_tasks = {}
    for ep, a in rows.items():
        idx = int(a["task_index"][0]) if len(a["task_index"]) else 0
        if idx not in task_text:
            raise EpisodeError(root / TASKS_PATH, f"has no task_index {idx} (used by episode {ep})")
        ep_tasks[ep] = str(task_text[idx])
    order = [r["episode_index"] for r in episodes_meta]
    if task is not None:
        order = [ep for ep in order if ep_tasks[ep] == task]
        if not order:
            raise EpisodeError(
                root, f"has no episode of task '{task}' (tasks: {sorted(set(ep_tasks.values()))})"
            )
    distinct = list(dict.fromkeys(ep_tasks[ep] for ep in order))
    if len(distinct) > 1:
        shown = ", ".join(f"'{t}'" for t in distinct[:3]) + (", ..." if len(distinct) > 3 else "")
        raise EpisodeError(
            root,
            f"holds {len(distinct)} tasks ({shown}); COLADA learns one skill per "
            "dataset, so pick one (read_lerobot(..., task=TEXT))",
        )

    images: dict[str, dict[int, np.ndarray]] = {}
    for k in wanted:
        if features[k]["dtype"] != "video":
            continue
        if not info.get("video_path"):
            raise EpisodeError(info_file, f"has no 'video_path' for video feature '{k}'")
        by_file: dict[tuple[int, int], dict[int, tuple[float, float, int]]] = {}
        for r in episodes_meta:
            if r["episode_index"] not in order:
                continue
            loc = (r[f"videos/{k}/chunk_index"], r[f"videos/{k}/file_index"])
            by_file.setdefault(loc, {})[r["episode_index"]] = (
                float(r[f"videos/{k}/from_timestamp"]),
                float(r[f"videos/{k}/to_timestamp"]),
                len(rows[r["episode_index"]][ACTION]),
            )
        images[k] = {}
        for (chunk, index), segs in by_file.items():
            rel = info["video_path"].format(video_key=k, chunk_index=chunk, file_index=index)
            images[k].update(_decode_segments(root, rel, segs, fps, features[k]["shape"]))

    # COLADA's own extras, trusted only while they still describe these episodes (LeRobot's
    # tools may have edited the dataset since).
    colada_meta = _read_json(root, COLADA_PATH) if (root / COLADA_PATH).is_file() else {}
    per_ep = colada_meta.get("episodes") if isinstance(colada_meta, dict) else None
    if not isinstance(per_ep, list) or len(per_ep) != len(episodes_meta):
        colada_meta, per_ep = {}, []
    episodes = []
    for ep in order:
        a = rows[ep]
        obs = {"state": a[STATE].astype(np.float32)}
        for k in wanted:
            obs[f"{_camera_of(k)}_rgb"] = images[k][ep] if features[k]["dtype"] == "video" else a[k]
        meta = per_ep[ep] if ep < len(per_ep) and isinstance(per_ep[ep], dict) else {}
        episodes.append(
            Episode(
                obs=obs,
                actions=a[ACTION].astype(np.float32),
                success=bool(meta.get("success", True)),
                seed=int(meta.get("seed", -1)),
            )
        )
    validate_episodes(episodes, root)
    text = distinct[0] if distinct else ""
    if not colada_meta:
        name = slug(text)
        return EpisodeFile(
            episodes=episodes,
            suite="lerobot",
            task=name,
            skill=name,
            description=text,
            control="unknown",
            fps=fps,
            extra={
                "source": str(root),
                "format": "lerobot",
                "robot_type": str(info.get("robot_type") or ""),
            },
        )
    return EpisodeFile(
        episodes=episodes,
        suite=str(colada_meta.get("suite", "")),
        task=str(colada_meta.get("task", "")),
        skill=str(colada_meta.get("skill", "")),
        description=str(colada_meta.get("description", text)),
        control=str(colada_meta.get("control", "ee_delta")),
        fps=float(colada_meta.get("fps", fps)),
        extra=dict(colada_meta.get("extra", {})),
    )
