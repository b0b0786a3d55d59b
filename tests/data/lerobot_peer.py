"""Run by LeRobot's own Python (its venv), never by COLADA's: LeRobot's dataset code on our folders.

    python lerobot_peer.py probe DIR          # LeRobot can write and decode a video here
    python lerobot_peer.py write DIR OUT.npz  # a dataset made by LeRobotDataset.create/add_frame
    python lerobot_peer.py read DIR OUT.npz   # every frame of a dataset as LeRobotDataset gives it
    python lerobot_peer.py images DIR OUT.npz # two tasks, frames as PNG in the parquet (no video)

Arrays travel as .npz (allow_pickle=False on both sides); the task texts as JSON.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from lerobot.datasets.lerobot_dataset import LeRobotDataset

FEATURES = {
    "observation.state": {"dtype": "float32", "shape": (6,), "names": None},
    "action": {"dtype": "float32", "shape": (3,), "names": None},
    "observation.images.front": {
        "dtype": "video",
        "shape": (32, 32, 3),
        "names": ["height", "width", "channels"],
    },
}


def write(root: Path, out: Path, episodes: int = 3, length: int = 20) -> None:
    """Episodes whose actions follow the state (learnable), one task, one camera."""
    ds = LeRobotDataset.create(
        "local/peer",
        fps=10,
        root=root,
        robot_type="sim",
        features=FEATURES,
        use_videos=True,
        image_writer_threads=0,
    )
    rng = np.random.default_rng(0)
    arrays: dict[str, np.ndarray] = {}
    for e in range(episodes):
        s = np.cumsum(rng.normal(scale=0.1, size=(length, 6)), axis=0).astype(np.float32)
        a = np.tanh(2 * s[:, :3]).astype(np.float32)
        img = np.zeros((length, 32, 32, 3), np.uint8)
        img[:, :16] = 200
        img[..., 0] = np.clip(s[:, :1, None] * 50 + 128, 0, 255).astype(np.uint8)
        for t in range(length):
            ds.add_frame(
                {
                    "observation.state": s[t],
                    "action": a[t],
                    "observation.images.front": img[t],
                    "task": "push the block to the goal",
                }
            )
        ds.save_episode()
        arrays.update({f"state_{e}": s, f"action_{e}": a, f"front_{e}": img})
    ds.finalize()
    np.savez(out, **arrays)


def images(root: Path, out: Path) -> None:
    """Two episodes of two tasks, the camera an `image` feature (LeRobot's use_videos=False)."""
    features = {
        **FEATURES,
        "observation.images.front": {**FEATURES["observation.images.front"], "dtype": "image"},
    }
    ds = LeRobotDataset.create(
        "local/images",
        fps=10,
        root=root,
        features=features,
        use_videos=False,
        image_writer_threads=0,
    )
    rng = np.random.default_rng(1)
    arrays = {}
    for e, task in enumerate(("open the drawer", "close the drawer")):
        s = rng.normal(size=(6, 6)).astype(np.float32)
        img = rng.integers(0, 256, size=(6, 32, 32, 3), dtype=np.uint8)
        for t in range(6):
            ds.add_frame(
                {
                    "observation.state": s[t],
                    "action": s[t, :3],
                    "observation.images.front": img[t],
                    "task": task,
                }
            )
        ds.save_episode()
        arrays.update({f"state_{e}": s, f"front_{e}": img})
    ds.finalize()
    np.savez(out, **arrays)


def read(root: Path, out: Path) -> None:
    ds = LeRobotDataset("local/ours", root=root)
    arrays: dict[str, list[np.ndarray]] = {}
    tasks = []
    for i in range(len(ds)):
        item = ds[i]
        ep = int(item["episode_index"])
        for key, value in item.items():
            if hasattr(value, "numpy") and value.ndim >= 1:
                arr = value.numpy()
                if key.startswith("observation.images."):  # LeRobot gives float [3, H, W] in 0..1
                    arr = np.round(arr.transpose(1, 2, 0) * 255).astype(np.uint8)
                arrays.setdefault(f"{key}/{ep}", []).append(arr)
        tasks.append(item["task"])
    np.savez(out, **{k: np.stack(v) for k, v in arrays.items()})
    out.with_suffix(".json").write_text(
        json.dumps(
            {
                "tasks": sorted(set(tasks)),
                "fps": ds.fps,
                "episodes": ds.num_episodes,
                "frames": ds.num_frames,
            }
        )
    )


if __name__ == "__main__":
    mode, root = sys.argv[1], Path(sys.argv[2])
    if mode == "probe":
        write(root / "probe", root / "probe.npz", episodes=1, length=2)
        read(root / "probe", root / "probe-read.npz")
    elif mode == "write":
        write(root, Path(sys.argv[3]))
    elif mode == "read":
        read(root, Path(sys.argv[3]))
    elif mode == "images":
        images(root, Path(sys.argv[3]))
    else:
        raise SystemExit(f"unknown mode {mode}")
