"""Per-skill normalization statistics: z-score of state and actions, std clipped at 1e-2."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from colada.errors import ConfigError

STD_MIN = 1e-2
IMAGENET_MEAN = np.array([0.485, 0.456, 0.406], dtype=np.float32)
IMAGENET_STD = np.array([0.229, 0.224, 0.225], dtype=np.float32)
FIELDS = ("state_mean", "state_std", "action_mean", "action_std")


@dataclass(frozen=True)
class NormStats:
    """Mean and std of state and action over all timesteps of a skill's demonstrations."""

    state_mean: np.ndarray
    state_std: np.ndarray
    action_mean: np.ndarray
    action_std: np.ndarray

    def __post_init__(self) -> None:
        # float32 throughout, so normalizing a float32 batch (training, in torch) and a float32
        # observation (acting, in numpy) are the same float32 operations.
        for name in FIELDS:
            object.__setattr__(self, name, np.asarray(getattr(self, name), dtype=np.float32))

    @classmethod
    def from_arrays(cls, states: Sequence[np.ndarray], actions: Sequence[np.ndarray]) -> NormStats:
        s = np.concatenate([np.asarray(x, dtype=np.float64) for x in states], axis=0)
        a = np.concatenate([np.asarray(x, dtype=np.float64) for x in actions], axis=0)
        return cls(
            state_mean=s.mean(0).astype(np.float32),
            state_std=np.maximum(s.std(0), STD_MIN).astype(np.float32),
            action_mean=a.mean(0).astype(np.float32),
            action_std=np.maximum(a.std(0), STD_MIN).astype(np.float32),
        )

    @classmethod
    def identity(cls, state_dim: int, action_dim: int) -> NormStats:
        """Stats that leave state and actions as they are (mean 0, std 1)."""
        return cls(
            np.zeros(state_dim), np.ones(state_dim), np.zeros(action_dim), np.ones(action_dim)
        )

    def normalize_state(self, state: np.ndarray) -> np.ndarray:
        return ((state - self.state_mean) / self.state_std).astype(np.float32)

    def normalize_action(self, action: np.ndarray) -> np.ndarray:
        return ((action - self.action_mean) / self.action_std).astype(np.float32)

    def unnormalize_action(self, action: np.ndarray) -> np.ndarray:
        return (action * self.action_std + self.action_mean).astype(np.float32)

    def to_json(self) -> dict[str, list[float]]:
        return {k: getattr(self, k).tolist() for k in FIELDS}

    @classmethod
    def from_json(cls, obj: dict[str, list[float]]) -> NormStats:
        try:
            return cls(**{k: np.asarray(obj[k], dtype=np.float32) for k in FIELDS})
        except KeyError as e:
            raise ConfigError(f"normalization stats lack '{e.args[0]}'") from None
