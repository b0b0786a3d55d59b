"""Two ways to execute action chunks: temporal ensembling, or n_action_steps per chunk."""

from __future__ import annotations

from collections import deque

import numpy as np


class TemporalEnsembler:
    """Query every step; the action for step t averages every chunk's prediction for t with
    weights exp(-m * i), i = 0 for the oldest prediction (ACT, m = 0.01)."""

    def __init__(self, chunk_size: int, m: float = 0.01) -> None:
        self.chunk_size = chunk_size
        self.m = m
        self.reset()

    def reset(self) -> None:
        self._chunks: deque[tuple[int, np.ndarray]] = deque(maxlen=self.chunk_size)
        self.t = 0

    def update(self, chunk: np.ndarray) -> np.ndarray:
        """Add the chunk predicted at the current step and return the action to execute."""
        self._chunks.append((self.t, chunk))
        preds = np.stack([c[self.t - t0] for t0, c in self._chunks])  # oldest first
        w = np.exp(-self.m * np.arange(len(preds), dtype=np.float64))
        action = (w[:, None] * preds).sum(0) / w.sum()
        self.t += 1
        return action.astype(np.float32)


class ChunkQueue:
    """Predict a chunk, execute its first n_action_steps actions, then predict again."""

    def __init__(self, n_action_steps: int) -> None:
        self.n_action_steps = n_action_steps
        self.reset()

    def reset(self) -> None:
        self._queue: deque[np.ndarray] = deque()

    @property
    def needs_chunk(self) -> bool:
        return not self._queue

    def push(self, chunk: np.ndarray) -> None:
        self._queue.extend(chunk[: self.n_action_steps])

    def pop(self) -> np.ndarray:
        return self._queue.popleft().astype(np.float32)
