"""The policy protocol: what drives a robot or a simulated task step by step.

One name for one contract, shared by every part (like errors.py and io.py it imports no part):
`envs.rollout` drives a `Policy`, `SkillLibrary.policy(name)` returns one, the agents run one
through the safety monitor. A policy that needs the simulator itself (the scripted expert) also
has `bind(env)`, which a rollout calls before `reset()`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Policy(Protocol):
    """`reset()` before an episode; `act(obs)` -> float32 [A] for the observation dict."""

    def reset(self) -> None: ...

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray: ...


# A picklable callable skill name -> Policy (evaluation workers build their own policies).
PolicyFactory = Callable[[str], Policy]
