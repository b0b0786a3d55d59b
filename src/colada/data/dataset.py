"""Training samples of one skill, held in memory and batched by vectorized indexing.

A sample is a timestep t of an episode: the state at t - or a window of the last `history`
states - the images or cached backbone features at t, and the next `chunk_size` actions,
zero-padded past the episode's end with an `is_pad` mask (ACT's sampling). State and actions are
in the demonstrations' own units: the policy normalizes them with the stats registered with the
skill (`SkillModel.add_skill`), as it does when it acts.
Demonstration sets here are small (a few to a few hundred episodes), so everything lives in
tensors and a batch is one gather: no DataLoader workers competing for two cores.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import torch
import torch.nn.functional as F

from colada.data.episodes import Episode
from colada.errors import EpisodeError, ShapeMismatchError


class SkillDataset:
    """All samples of one skill's episodes."""

    def __init__(
        self,
        skill: str,
        episodes: Sequence[Episode],
        chunk_size: int,
        cameras: Sequence[str] = (),
        image_size: int | None = None,
        history: int = 1,
    ) -> None:
        if not episodes:
            raise EpisodeError(skill, "no episodes to train on")
        self.skill = skill
        self.chunk_size = chunk_size
        self.cameras = tuple(cameras)
        self.history = history
        lengths = np.array([len(e) for e in episodes], dtype=np.int64)
        self.lengths = lengths
        self.starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
        self.state = torch.from_numpy(
            np.concatenate([np.asarray(e.obs["state"], np.float32) for e in episodes])
        )
        t_max = int(lengths.max())
        A = episodes[0].actions.shape[1]
        padded = np.zeros((len(episodes), t_max + chunk_size, A), dtype=np.float32)
        for i, e in enumerate(episodes):
            padded[i, : len(e)] = np.asarray(e.actions, np.float32)
        self.actions = torch.from_numpy(padded)
        self.episode_of = torch.from_numpy(np.repeat(np.arange(len(episodes)), lengths))
        self.t_of = torch.from_numpy(np.concatenate([np.arange(n) for n in lengths]))
        self.images: torch.Tensor | None = None  # uint8 [N, cams, 3, H, W]
        self.features: torch.Tensor | None = None  # [N, cams, C, h, w], set by feature caching
        self.latents: torch.Tensor | None = None  # [N, 2 * latent], set by latent caching
        if self.cameras:
            self.images = _stack_images(episodes, self.cameras, image_size, skill)

    def __len__(self) -> int:
        return int(self.state.shape[0])

    @property
    def state_dim(self) -> int:
        return int(self.state.shape[1])

    @property
    def action_dim(self) -> int:
        return int(self.actions.shape[2])

    def batch(self, idx: np.ndarray | torch.Tensor) -> dict[str, object]:
        """The samples at global frame indices `idx` as a training batch."""
        idx = torch.as_tensor(idx, dtype=torch.long)
        ep, t = self.episode_of[idx], self.t_of[idx]
        steps = t[:, None] + torch.arange(self.chunk_size)
        actions = self.actions[ep[:, None], steps]
        is_pad = steps >= torch.from_numpy(self.lengths)[ep][:, None]
        if self.history > 1:
            back = torch.arange(self.history - 1, -1, -1)
            frames = idx[:, None] - torch.minimum(
                back[None, :], t[:, None]
            )  # repeat the first frame
            state = self.state[frames]
        else:
            frames = idx
            state = self.state[idx]
        out: dict[str, object] = {
            "skill": self.skill,
            "state": state,
            "actions": actions,
            "is_pad": is_pad,
        }
        if self.latents is not None:
            out["latent"] = self.latents[idx]
        if self.features is not None:
            out["features"] = self.features[frames].float()
        elif self.images is not None:
            out["images"] = self.images[frames].float() / 255.0
        return out

    def frames(self, idx: np.ndarray | torch.Tensor) -> torch.Tensor:
        """Images of frames `idx` as float [n, cams, 3, H, W] in [0, 1] (for feature caching)."""
        assert self.images is not None
        return self.images[torch.as_tensor(idx, dtype=torch.long)].float() / 255.0


def _stack_images(
    episodes: Sequence[Episode], cameras: tuple[str, ...], size: int | None, skill: str
) -> torch.Tensor:
    per_cam = []
    for cam in cameras:
        key = f"{cam}_rgb"
        frames = []
        for i, e in enumerate(episodes):
            if key not in e.obs:
                raise EpisodeError(
                    skill,
                    f"has no camera '{cam}' (the policy reads {', '.join(cameras)})",
                    f"demo_{i}",
                    f"obs/{key}",
                )
            frames.append(torch.from_numpy(np.asarray(e.obs[key])))
        x = torch.cat(frames).permute(0, 3, 1, 2)  # [N, 3, H, W] uint8
        if size is not None and (x.shape[-1] != size or x.shape[-2] != size):
            x = _resize_uint8(x, size)
        per_cam.append(x)
    return torch.stack(per_cam, dim=1).contiguous()


def _resize_uint8(x: torch.Tensor, size: int, block: int = 512) -> torch.Tensor:
    out = []
    for i in range(0, x.shape[0], block):
        y = F.interpolate(
            x[i : i + block].float(), size=(size, size), mode="bilinear", align_corners=False
        )
        out.append(y.round().clamp(0, 255).to(torch.uint8))
    return torch.cat(out)


class SkillSampler:
    """Random batches, each from one skill (pretraining groups batches by skill)."""

    def __init__(self, datasets: Mapping[str, SkillDataset], batch_size: int) -> None:
        if not datasets:
            raise ShapeMismatchError("no datasets to sample from")
        dims = {(d.state_dim, d.action_dim) for d in datasets.values()}
        if len(dims) != 1:
            raise ShapeMismatchError(f"skills disagree on (state, action) sizes: {sorted(dims)}")
        self.datasets = dict(datasets)
        self.names = sorted(self.datasets)
        self.batch_size = batch_size

    def sample(self, rng: np.random.Generator) -> dict[str, object]:
        name = self.names[int(rng.integers(len(self.names)))]
        ds = self.datasets[name]
        return ds.batch(rng.integers(0, len(ds), size=self.batch_size))

    def __len__(self) -> int:
        return sum(len(d) for d in self.datasets.values())
