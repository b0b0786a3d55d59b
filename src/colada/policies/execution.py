"""Two ways to execute action chunks: temporal ensembling, or n_action_steps per chunk."""

from __future__ import annotations

from collections import deque

import numpy as np


class TemporalEnsembler:
    """Query every step; the action for step t averages every chunk's prediction for t with
    weights exp(-m * i), i = 0 for the oldest prediction (ACT, m = 0.01).

    The chunks covering step t were predicted at consecutive steps, so exp(-m * i) is
    proportional to exp(-m * t0) for the chunk predicted at t0, and the average is kept as
    running sums in a ring buffer of chunk_size future steps: one chunk-sized add per step, no
    history to stack.
    """

    def __init__(self, chunk_size: int, m: float = 0.01) -> None:
        self.chunk_size = chunk_size
        self.m = m
        self.reset()

    def reset(self) -> None:
        self._num: np.ndarray | None = None  # [chunk_size, action_dim] weighted sums, ring-indexed
        self._den = np.zeros(self.chunk_size)
        self._scale = 1.0  # exp(-m * (t - t_ref)), renormalized before it under- or overflows
        self.t = 0

    def update(self, chunk: np.ndarray) -> np.ndarray:
        """Add the chunk predicted at the current step and return the action to execute."""
        K = self.chunk_size
        chunk = np.asarray(chunk, dtype=np.float64)
        if self._num is None:
            self._num = np.zeros((K, chunk.shape[-1]))
        if not 1e-100 < self._scale < 1e100:  # rescaling numerator and denominator alike
            self._num /= self._scale
            self._den /= self._scale
            self._scale = 1.0
        head = self.t % K
        order = (np.arange(K) + head) % K  # ring slot of steps t, t+1, ..., t+K-1
        n = min(K, len(chunk))
        self._num[order[:n]] += self._scale * chunk[:n]
        self._den[order[:n]] += self._scale
        action = self._num[head] / self._den[head]
        self._num[head] = 0.0  # step t is done: its slot serves step t+K
        self._den[head] = 0.0
        self._scale *= np.exp(-self.m)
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
