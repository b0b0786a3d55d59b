"""Per-skill normalization statistics: z-score of state and actions, std clipped at 1e-2.

A state entry that never varied in a skill's demonstrations (the spatula's butter in every
add-ham demo: none; a resting slice's tilt, beyond jitter) is stored with std 0 and normalizes
to 0 whatever its value: the skill's policy learned nothing about it, so it must not react to it. Dividing by the 1e-2 floor instead
turned a spatula left buttered by a failed spread into a 100-sigma input, and every later step's
first action into a joint jump the safety monitor stopped. Stats written before this rule have
no zero std and behave as they did.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from colada.errors import ConfigError

STD_MIN = 1e-2
# A state entry whose std is below this never varied beyond jitter (a millimetre, or a resting
# object's quaternion wobbling by 1e-4-1e-3 under contact): ignored. The place-top-bread policy
# met a cheese tilted 32 degrees by a failed add-cheese as a 28-sigma input on its qx (std 8e-4
# in its demos, floored to 1e-2), and asked for a joint jump at its first action.
CONSTANT_STD = 1e-3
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
            state_std=_state_std(s.std(0)),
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
        """(state - mean) / std, with 0 for the entries that never varied (std 0)."""
        centred = np.asarray(state, dtype=np.float32) - self.state_mean
        out = np.zeros(np.broadcast_shapes(centred.shape, self.state_std.shape), dtype=np.float32)
        return np.divide(centred, self.state_std, out=out, where=self.state_std > 0)

    def normalize_action(self, action: np.ndarray) -> np.ndarray:
        return ((action - self.action_mean) / self.action_std).astype(np.float32)

    def unnormalize_action(self, action: np.ndarray) -> np.ndarray:
        return (action * self.action_std + self.action_mean).astype(np.float32)

    @property
    def ignored_state(self) -> np.ndarray:
        """Indices of the state entries this skill's policy ignores (they never varied)."""
        return np.flatnonzero(self.state_std == 0)

    def to_json(self) -> dict[str, list[float]]:
        return {k: getattr(self, k).tolist() for k in FIELDS}

    @classmethod
    def from_json(cls, obj: dict[str, list[float]]) -> NormStats:
        try:
            return cls(**{k: np.asarray(obj[k], dtype=np.float32) for k in FIELDS})
        except KeyError as e:
            raise ConfigError(f"normalization stats lack '{e.args[0]}'") from None


def _state_std(std: np.ndarray) -> np.ndarray:
    return np.where(std < CONSTANT_STD, 0.0, np.maximum(std, STD_MIN)).astype(np.float32)
