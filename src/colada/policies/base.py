"""The contract between a policy family and the skill library, and a small registry.

A `SkillModel` holds one network for every skill of a library: a shared base plus, for adapter
families, one adapter per skill, and each skill's normalization stats, registered with it
(`add_skill(skill, description, stats)`). The model normalizes inside: `compute_loss` takes a
batch in the demonstrations' own units, and `runner(skill, device)` gives an object with
`reset()` and `act(obs) -> float32 [A]` (a `colada.protocols.Policy`) that normalizes with the
same stats, so training and acting cannot disagree. The library saves `base_state_dict()`, each
`adapter_state_dict(skill)` as safetensors and each `stats(skill)` as JSON.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Iterator
from typing import Any, ClassVar

import numpy as np
import torch
from torch import nn

from colada.errors import ConfigError, ShapeMismatchError, UnknownNameError, UnknownSkillError
from colada.policies.normalize import NormStats
from colada.protocols import Policy

Batch = dict[str, Any]


class SkillModel(nn.Module, abc.ABC):
    """A policy network serving all skills of one library, with each skill's normalization."""

    kind: ClassVar[str]
    config_class: ClassVar[Any]
    uses_adapters: ClassVar[bool]
    history: ClassVar[int] = 1  # observation steps per sample (GMM uses a window)

    config: Any

    def __init__(self) -> None:
        super().__init__()
        self._stats: dict[str, NormStats] = {}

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
    def latent_frozen(self) -> bool:
        """True when the model reads a per-sample latent (`batch["latent"]`) from a part that does
        not train now, so `encode_latents` can compute it once per sample (ACT's CVAE encoder
        while an ACT-LoRA skill learns). Families without one: False."""
        return False

    def encode_latents(self, batch: Batch) -> torch.Tensor:
        """The latents `batch["latent"]` carries, for a batch without them (see `latent_frozen`)."""
        raise ConfigError(f"policy '{self.kind}' reads no cached latents")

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

    # -- skills and their normalization ----------------------------------------------------
    def add_skill(self, skill: str, description: str, stats: NormStats) -> None:
        """Make room for a skill (a fresh adapter for adapter families), normalized with `stats`
        in training and acting alike."""
        if skill in self.skills:
            raise ConfigError(f"skill '{skill}' already exists")
        self._check_stats(skill, stats)
        self._add_skill(skill, description)
        self._stats[skill] = stats

    def remove_skill(self, skill: str) -> None:
        """Drop a skill's own parameters and stats."""
        self._require(skill)
        self._remove_skill(skill)
        self._stats.pop(skill, None)

    def stats(self, skill: str) -> NormStats:
        """The normalization stats registered with `skill`."""
        self._require(skill)
        return self._stats[skill]

    def _check_stats(self, skill: str, stats: NormStats) -> None:
        sizes = {"state": int(self.config.state_dim), "action": int(self.config.action_dim)}
        for kind, size in sizes.items():
            for field in ("mean", "std"):
                shape = tuple(np.shape(getattr(stats, f"{kind}_{field}")))
                if shape != (size,):
                    raise ShapeMismatchError(
                        f"skill '{skill}': normalization {kind}_{field} has shape {shape}, expected ({size},)"
                    )

    def normalized(self, batch: Batch) -> tuple[torch.Tensor, torch.Tensor]:
        """A batch's state and action chunk in its skill's normalized units. Padded steps are 0
        (the dataset pads in the demonstrations' units)."""
        stats = self.stats(batch["skill"])
        state, actions = batch["state"], batch["actions"]

        def tensor(x: np.ndarray) -> torch.Tensor:
            return torch.from_numpy(x).to(state.device)

        std = tensor(stats.state_std)
        state = (state - tensor(stats.state_mean)) / std
        if stats.ignored_state.size:  # entries that never varied: 0, as NormStats.normalize_state
            state = state.masked_fill(std == 0, 0.0)
        actions = (actions - tensor(stats.action_mean)) / tensor(stats.action_std)
        return state, actions.masked_fill(batch["is_pad"][..., None], 0.0)

    @abc.abstractmethod
    def _add_skill(self, skill: str, description: str) -> None:
        """The family's own room for a new skill (an adapter; GMM-LoRA also its language)."""

    @abc.abstractmethod
    def _remove_skill(self, skill: str) -> None:
        """Drop the family's own parameters of `skill`."""

    @abc.abstractmethod
    def set_skill(self, skill: str | None) -> None:
        """Route the forward pass through `skill` (activate its adapter); None: the base alone."""

    @abc.abstractmethod
    def compute_loss(self, batch: Batch) -> tuple[torch.Tensor, dict[str, float]]:
        """Training loss of one batch of a single skill (`batch["skill"]`), state and actions in
        the demonstrations' units (normalized here, with `normalized`)."""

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
    def runner(self, skill: str, device: torch.device) -> Policy:
        """An executor of `skill`, normalizing with the skill's stats."""

    def base_runner(self, stats_of: str, device: torch.device, description: str = "") -> Policy:
        """An executor of the shared base with no skill's adapter (what the model does on a task
        before it has learned it). The base has no normalization of its own: it normalizes with
        skill `stats_of`'s stats. A language-conditioned family conditions on `description`."""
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
