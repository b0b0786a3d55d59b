"""Layout seeds: the one place every recording, evaluation and session seed comes from.

A seed given to `env.reset(seed=...)` (or `KitchenScene.reset`) fixes a layout. Demonstrations
must never be evaluated on the layouts they were recorded from, so each purpose owns its own
range of seeds and a seed is drawn only through `layout_seed(purpose, base_seed, index)`:

    record     [0, 2^29)            demonstrations: expert recordings, teleoperation, the
                                    simulated user's takes in a session
    evaluate   [2^29, 2^30)         `colada eval`, the benchmarks' rollouts, the continual protocol
    session    [2^30, 3 * 2^29)     the table a session (or a benchmark's sandwich) starts from

Inside a range, the seed is a hash of (base_seed, task, index), so one user seed fixes every
layout of a run, each task gets its own layouts, and results do not depend on how episodes are
spread over processes. The ranges are disjoint by construction: whatever base seeds two callers
pass, an evaluation seed is never a recording seed. All seeds stay below 2^31 (what Meta-World and
numpy accept). A small raw seed (`env.reset(seed=0)` in a test) lies in the recording range, so
code that evaluates must never pass raw seeds; `tests/envs/test_seeds.py` checks the benchmarks,
the agents and the CLI for it.
"""

from __future__ import annotations

import zlib
from typing import Literal, get_args

import numpy as np

from colada.errors import ConfigError

Purpose = Literal["record", "evaluate", "session"]
PURPOSES: tuple[Purpose, ...] = get_args(Purpose)
RANGE_SIZE = 2**29
RANGES: dict[Purpose, range] = {
    p: range(k * RANGE_SIZE, (k + 1) * RANGE_SIZE) for k, p in enumerate(PURPOSES)
}
# Part of every recording's cache key: bump when the mapping above changes, so demonstrations
# recorded under another mapping are not reused.
SCHEME_VERSION = 1


def _check(purpose: str) -> range:
    if purpose not in RANGES:
        raise ConfigError(f"unknown seed purpose '{purpose}' (known: {', '.join(PURPOSES)})")
    return RANGES[purpose]  # type: ignore[index]


def layout_seed(purpose: Purpose, base_seed: int, index: int, *, task: str = "") -> int:
    """The seed of layout `index` of `task` for `purpose` under a run's `base_seed`."""
    span = _check(purpose)
    if index < 0:
        raise ConfigError(f"layout index must be >= 0, got {index}")
    # crc32, not hash(): Python salts str hashes per process.
    ss = np.random.SeedSequence(
        [
            int(base_seed) & 0xFFFFFFFF,
            zlib.crc32(task.encode()),
            int(index),
            PURPOSES.index(purpose),
        ]
    )
    return span.start + int(ss.generate_state(1)[0]) % RANGE_SIZE


def layout_seeds(
    purpose: Purpose, base_seed: int, n: int, *, task: str = "", start: int = 0
) -> list[int]:
    """Seeds of layouts `start .. start + n - 1` (see `layout_seed`)."""
    if n < 0:
        raise ConfigError(f"number of layouts must be >= 0, got {n}")
    return [layout_seed(purpose, base_seed, start + i, task=task) for i in range(n)]


def purpose_of(seed: int) -> Purpose:
    """Which purpose's range a seed lies in; ConfigError for a seed outside every range."""
    for purpose, span in RANGES.items():
        if int(seed) in span:
            return purpose
    raise ConfigError(f"seed {seed} lies outside every layout range (0 .. {3 * RANGE_SIZE - 1})")
