"""A reader for LIBERO's own HDF5 demonstration files.

LIBERO's schema (robomimic-shaped):
    /data                          attrs: problem_info (JSON with language_instruction),
                                          env_args (JSON with env_kwargs.control_freq), bddl_file_name
    /data/demo_<i>/obs/agentview_rgb     uint8 [T, H, W, 3]
    /data/demo_<i>/obs/eye_in_hand_rgb   uint8 [T, H, W, 3]
    /data/demo_<i>/obs/joint_states      [T, 7]
    /data/demo_<i>/obs/gripper_states    [T, 2]
    /data/demo_<i>/actions               [T, 7]  (OSC end-effector delta pose + gripper)

It maps to COLADA's `EpisodeFile`: state = concat(joint_states, gripper_states), cameras
`agentview` and `eye_in_hand`. Images are kept as stored (LIBERO renders them upside down;
its own training code does not rotate them, so neither do we).
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import h5py
import numpy as np

from colada.data.episodes import (
    Episode,
    EpisodeFile,
    demo_groups,
    open_h5,
    slug,
    validate_episodes,
)
from colada.errors import EpisodeError

# LIBERO's image keys already read as cameras `agentview` and `eye_in_hand` in our schema.
IMAGE_KEYS = ("agentview_rgb", "eye_in_hand_rgb")
STATE_KEYS = ("joint_states", "gripper_states")
LIBERO_FPS = 20.0  # robosuite's control_freq in LIBERO's data collection


def is_libero_file(path: str | os.PathLike[str]) -> bool:
    """Whether `path` is an HDF5 file in LIBERO's schema (not COLADA's own)."""
    try:
        with h5py.File(path, "r") as h5:
            data = h5.get("data")
            if not isinstance(data, h5py.Group):
                return False
            demos = [k for k in data if k.startswith("demo_")]
            if not demos:
                return False
            obs = data[demos[0]].get("obs")
            return (
                isinstance(obs, h5py.Group)
                and all(k in obs for k in STATE_KEYS)
                and "state" not in obs
            )
    except OSError:
        return False


def _attr_text(attrs: h5py.AttributeManager, key: str) -> str:
    value = attrs.get(key, "")
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray):
        value = value.tolist()
    return str(value)


def _json_attr(attrs: h5py.AttributeManager, key: str) -> dict:
    text = _attr_text(attrs, key)
    try:
        value = json.loads(text) if text else {}
    except json.JSONDecodeError:
        return {}
    return value if isinstance(value, dict) else {}


def _name_from_file(path: Path) -> str:
    stem = re.sub(r"_demo$", "", path.stem)
    # libero_10/90 names start with the scene, e.g. KITCHEN_SCENE3_turn_on_the_stove
    stem = re.sub(r"^(?:[A-Z]+_)+SCENE\d+_", "", stem)
    return stem


def read_libero(path: str | os.PathLike[str], *, load_images: bool = True) -> EpisodeFile:
    """Read a LIBERO demonstration file as an `EpisodeFile` (suite "libero").

    The description is LIBERO's language instruction (else the file name in words); the task
    and skill are its slug. Each defect is an `EpisodeError` naming the file, demo and key.
    """
    path = Path(path)
    with open_h5(path) as h5:
        data = h5.get("data")
        if not isinstance(data, h5py.Group):
            raise EpisodeError(path, "has no /data group (not a LIBERO demonstration file)")
        problem = _json_attr(data.attrs, "problem_info")
        env_args = _json_attr(data.attrs, "env_args")
        episodes: list[Episode] = []
        for name, g in demo_groups(path, data):
            if "obs" not in g:
                raise EpisodeError(path, "has no obs group", name, "obs")
            obs_group = g["obs"]
            parts = []
            for key in STATE_KEYS:
                if key not in obs_group:
                    raise EpisodeError(path, f"has no {key} (LIBERO schema)", name, f"obs/{key}")
                arr = np.asarray(obs_group[key][()], dtype=np.float32)
                if arr.ndim == 1:
                    arr = arr[:, None]
                if arr.ndim != 2:
                    raise EpisodeError(
                        path, f"expected shape [T, D], got {arr.shape}", name, f"obs/{key}"
                    )
                parts.append(arr)
            if parts[0].shape[0] != parts[1].shape[0]:
                raise EpisodeError(
                    path,
                    f"joint_states has {parts[0].shape[0]} steps but gripper_states {parts[1].shape[0]}",
                    name,
                    "obs/gripper_states",
                )
            obs: dict[str, np.ndarray] = {"state": np.concatenate(parts, axis=1)}
            if load_images:
                for key in IMAGE_KEYS:
                    if key in obs_group:
                        obs[key] = obs_group[key][()]
            actions = g["actions"][()]
            if not np.issubdtype(actions.dtype, np.floating):
                raise EpisodeError(
                    path, f"expected float actions, got {actions.dtype}", name, "actions"
                )
            success = (
                bool(np.asarray(g["dones"][()])[-1]) if "dones" in g and len(g["dones"]) else True
            )
            episodes.append(
                Episode(obs=obs, actions=actions.astype(np.float32), success=success, seed=-1)
            )
    validate_episodes(episodes, path)
    instruction = str(problem.get("language_instruction", "")).strip()
    if not instruction:
        instruction = _name_from_file(path).replace("_", " ")
    name = slug(instruction)
    env_kwargs = env_args.get("env_kwargs")
    fps = env_kwargs.get("control_freq", LIBERO_FPS) if isinstance(env_kwargs, dict) else LIBERO_FPS
    return EpisodeFile(
        episodes=episodes,
        suite="libero",
        task=name,
        skill=name,
        description=instruction,
        control="osc_pose_delta",
        fps=float(fps),
        extra={"source": str(path), "format": "libero"},
    )
