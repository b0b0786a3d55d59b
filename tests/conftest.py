"""Shared fixtures: tiny real models and real episode files."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import torch

# The test models are tiny: a second intra-op thread buys nothing and, when the machine is
# busy, OpenMP spin-waiting makes each step ~20x slower.
torch.set_num_threads(1)

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

TINY = dict(
    d_model=32,
    n_heads=2,
    ff_dim=64,
    n_vae_layers=1,
    n_encoder_layers=1,
    n_decoder_layers=2,
    chunk_size=5,
    image_size=32,
    dropout=0.0,
)


def tiny_spec(
    kind: str = "act-lora",
    state_dim: int = 6,
    action_dim: int = 3,
    cameras: tuple[str, ...] = (),
    **kw,
):
    from colada.skills import policy_spec

    return policy_spec(kind, "cpu", state_dim, action_dim, cameras=cameras, **{**TINY, **kw})


def make_episodes(
    offset: float,
    n: int = 3,
    T: int = 24,
    state_dim: int = 6,
    action_dim: int = 3,
    cameras: tuple[str, ...] = (),
    seed: int = 0,
    size: int = 32,
):
    """Episodes whose actions are a smooth function of the state (learnable)."""
    from colada.data.episodes import Episode

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        s = np.cumsum(rng.normal(scale=0.1, size=(T, state_dim)), axis=0).astype(np.float32)
        a = np.tanh(s[:, :action_dim] * 2 + offset).astype(np.float32)
        obs = {"state": s}
        for cam in cameras:
            img = np.zeros((T, size, size, 3), np.uint8)
            img[:, : size // 2] = 200  # a bright top half: a picture with an up and a down
            img[..., 0] = (np.clip(s[:, :1, None] * 50 + 128, 0, 255)).astype(np.uint8)
            obs[f"{cam}_rgb"] = img
        out.append(Episode(obs=obs, actions=a, seed=int(rng.integers(1 << 30))))
    return out


@pytest.fixture
def episodes() -> Callable[..., list]:
    return make_episodes


@pytest.fixture
def spec() -> Callable[..., object]:
    return tiny_spec


@pytest.fixture
def episode_file(tmp_path: Path) -> Callable[..., Path]:
    from colada.data.episodes import EpisodeFile, write_episodes

    def make(name: str = "skill", offset: float = 0.0, **kw) -> Path:
        path = tmp_path / f"{name}.hdf5"
        write_episodes(
            path,
            EpisodeFile(
                make_episodes(offset, **kw), skill=name, task=name, description=f"do {name}"
            ),
        )
        return path

    return make
