"""The contract between a policy family and the skill library, and a small registry.

A `SkillModel` holds one network for every skill of a library: a shared base plus, for adapter
families, one adapter per skill. The library saves `base_state_dict()` and each
`adapter_state_dict(skill)` as safetensors, and asks `runner(skill, stats)` for an object with
`reset()` and `act(obs) -> float32 [A]`.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Iterator
from typing import Any, ClassVar, Protocol

import numpy as np
import torch
from torch import nn

from colada.errors import ConfigError, UnknownNameError, UnknownSkillError
from colada.policies.normalize import NormStats

Batch = dict[str, Any]


class Runner(Protocol):
    """What `SkillLibrary.policy(name)` returns."""

    def reset(self) -> None: ...

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray: ...


class SkillModel(nn.Module, abc.ABC):
    """A policy network serving all skills of one library."""

    kind: ClassVar[str]
    config_class: ClassVar[Any]
    uses_adapters: ClassVar[bool]
    history: ClassVar[int] = 1  # observation steps per sample (GMM uses a window)

    config: Any

    # Every family's config carries these fields, so the model answers from it.
    @property
    def chunk_size(self) -> int:
        """Number of future actions a training sample carries."""
        return int(self.config.chunk_size)

    @property
    def cameras(self) -> tuple[str, ...]:
        """Camera names the model reads, in order."""
        return tuple(self.config.cameras)

    @property
    def image_size(self) -> int:
        """Square image size the model expects."""
        return int(self.config.image_size)

    @property
    def backbone_frozen(self) -> bool:
        """True when no backbone weight trains now (after `trainable_parameters(mode)`: a
        backbone trained in pretraining stays frozen while an adapter learns), so image features
        can be computed once and cached."""
        backbone = getattr(getattr(self, "net", None), "backbone", None)
        if backbone is None:
            return True
        return not any(p.requires_grad for p in backbone.parameters())

    @property
    def backbone_weights(self) -> str:
        """Where the image backbone's weights come from: "none" (no cameras), "imagenet",
        "random" (frozen at initialization) or "<init>, trained in pretraining"."""
        backbone = getattr(getattr(self, "net", None), "backbone", None)
        if backbone is None:
            return "none"
        source = str(backbone.weights_source)
        return f"{source}, trained in pretraining" if self.config.train_backbone else source

    skills: list[str]

    def _require(self, skill: str) -> None:
        if skill not in self.skills:
            raise UnknownSkillError(
                f"skill '{skill}' is not in this model (known: {', '.join(self.skills) or 'none'})"
            )

    def image_features(self, images: torch.Tensor) -> torch.Tensor:
        """Images in [0, 1] -> frozen-backbone features [..., C, h, w] (the network's backbone)."""
        return self.net.image_features(images)  # type: ignore[attr-defined]

    @abc.abstractmethod
    def add_skill(self, skill: str, description: str = "") -> None:
        """Make room for a skill (a fresh adapter for adapter families)."""

    @abc.abstractmethod
    def remove_skill(self, skill: str) -> None:
        """Drop a skill's own parameters."""

    @abc.abstractmethod
    def set_skill(self, skill: str | None) -> None:
        """Route the forward pass through `skill` (activate its adapter); None: the base alone."""

    @abc.abstractmethod
    def compute_loss(self, batch: Batch) -> tuple[torch.Tensor, dict[str, float]]:
        """Training loss of one batch of a single skill (`batch["skill"]`)."""

    @abc.abstractmethod
    def trainable_parameters(self, mode: str, skill: str | None = None) -> list[dict[str, Any]]:
        """Optimizer parameter groups. mode: "pretrain" (base + adapters) or "learn" (one skill)."""

    @abc.abstractmethod
    def base_state_dict(self) -> dict[str, torch.Tensor]:
        """The shared weights (no adapter weights)."""

    @abc.abstractmethod
    def load_base_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        """Load the shared weights."""

    @abc.abstractmethod
    def adapter_state_dict(self, skill: str) -> dict[str, torch.Tensor]:
        """A skill's own weights (empty for families without adapters)."""

    @abc.abstractmethod
    def load_adapter_state_dict(self, skill: str, state: dict[str, torch.Tensor]) -> None:
        """Load a skill's own weights."""

    @abc.abstractmethod
    def runner(self, skill: str, stats: NormStats, device: torch.device) -> Runner:
        """An executor of `skill` with its normalization stats."""

    def base_runner(self, stats: NormStats, device: torch.device, description: str = "") -> Runner:
        """An executor of the shared base with no skill's adapter (what the model does on a task
        before it has learned it), normalizing with `stats`; a language-conditioned family
        conditions on `description`."""
        raise ConfigError(f"policy '{self.kind}' cannot run its base alone")

    def parameter_counts(self) -> dict[str, int]:
        """Parameters of the base and of one adapter (for the adapter-share report)."""
        base = sum(t.numel() for t in self.base_state_dict().values() if t.dtype.is_floating_point)
        return {"base": base}


_REGISTRY: dict[str, type[SkillModel]] = {}


def register_policy(kind: str) -> Callable[[type[SkillModel]], type[SkillModel]]:
    """Class decorator: `@register_policy("act-lora")`."""

    def wrap(cls: type[SkillModel]) -> type[SkillModel]:
        cls.kind = kind
        _REGISTRY[kind] = cls
        return cls

    return wrap


def policy_class(kind: str) -> type[SkillModel]:
    _import_builtin()
    if kind not in _REGISTRY:
        raise UnknownNameError(
            f"unknown policy type '{kind}' (known: {', '.join(sorted(_REGISTRY))})"
        )
    return _REGISTRY[kind]


def policy_kinds() -> list[str]:
    _import_builtin()
    return sorted(_REGISTRY)


def _import_builtin() -> None:
    # The built-in families register on import; both modules import this one, so they are
    # imported here, late (a renamed module fails loudly).
    import importlib

    for module in ("colada.policies.act_lora", "colada.policies.gmm"):
        importlib.import_module(module)


def iter_named_floats(state: dict[str, torch.Tensor]) -> Iterator[tuple[str, torch.Tensor]]:
    for k, v in state.items():
        if v.dtype.is_floating_point:
            yield k, v


def check_state_dict(
    expected: dict[str, torch.Tensor], got: dict[str, torch.Tensor], where: str
) -> None:
    missing = sorted(set(expected) - set(got))
    extra = sorted(set(got) - set(expected))
    if missing or extra:
        raise ConfigError(
            f"{where}: tensors do not match the model (missing {missing[:3]}, unexpected {extra[:3]})"
        )
    for k, v in expected.items():
        if tuple(v.shape) != tuple(got[k].shape):
            raise ConfigError(
                f"{where}: tensor '{k}' has shape {tuple(got[k].shape)}, expected {tuple(v.shape)}"
            )
