"""Per-skill LoRA adapters on linear layers, routed by skill name.

`AdaptedLinear` is an `nn.Linear` (same weight and bias names, so a base saved from ACT and from
ACT-LoRA is the same file) that can carry any number of named rank-r adapters. With an adapter
active, the layer computes x (W + s B A)^T + b, s = alpha / r; B starts at zero, so a new
adapter starts as the base. It computes that three ways, each where it costs least:
- inference (no gradient): through W + s B A merged once (transposed, as addmm takes it) and
  kept until a weight changes, so an adapted layer costs exactly a plain linear;
- learning a skill (the base frozen): forward through the merged weight, backward by hand
  (`_FrozenBaseLoRA`): the adapter's gradients from the rank-r factors, never the d x d gradient
  of a weight nobody trains, and every skinny product in the layout MKL runs fast (a [T, out] x
  [out, 8] product as written costs 3-10x its transpose on one core);
- pretraining (base and adapter train together): through W + s B A formed per call, whose
  gradient the base needs anyway.

Why not peft: we measured peft's LoRA layers at 3.5x the cost of a plain training step on the
cpu preset (84 adapted linears; per-call dispatch over adapter dicts, dropout modules and dtype
casts dominate at these sizes), against ~1.1x here, where the adapter folds into the weight
once per call. Learning a skill in minutes on two cores depends on that difference.
"""

from __future__ import annotations

import math
import re
from typing import Any

import torch
import torch.nn.functional as F
from torch import nn

from colada.errors import ConfigError
from colada.policies.base import check_state_dict

# Weights from this size on learn through _FrozenBaseLoRA: at d_model 256 it made an adapter step
# 1.23x faster than autograd's merged path, at the cpu preset's 64 it was 0.88x (same run, one core).
BY_HAND_MIN = 256 * 256


def stamp(*tensors: torch.Tensor | None) -> tuple[int, ...]:
    """Changes when any of `tensors` is changed in place (`_version`) or replaced (`data_ptr`):
    the key of every cache of derived weights (merged adapters, decoder prefix, frozen networks)."""
    return tuple(v for t in tensors if t is not None for v in (t._version, t.data_ptr()))


class AdaptedLinear(nn.Linear):
    """A linear layer with named low-rank adapters; `active` selects one (None: the base)."""

    def __init__(self, in_features: int, out_features: int, bias: bool = True) -> None:
        super().__init__(in_features, out_features, bias=bias)
        self.lora_A = nn.ParameterDict()
        self.lora_B = nn.ParameterDict()
        self.lora_scale: dict[str, float] = {}
        self.active: str | None = None
        self._merged: tuple[Any, ...] | None = None  # (name, W, A, B, their stamp, (W + s B A)^T)
        # A small layer learns faster through autograd's merged path (fewer, tiny products); a
        # large one through _FrozenBaseLoRA, which skips the d x d weight gradient.
        self._by_hand = in_features * out_features >= BY_HAND_MIN

    def add_adapter(self, name: str, rank: int, alpha: float) -> None:
        a = torch.empty(rank, self.in_features, device=self.weight.device, dtype=self.weight.dtype)
        nn.init.kaiming_uniform_(a, a=math.sqrt(5))  # as nn.Linear (and peft) initialize A
        self.lora_A[name] = nn.Parameter(a)
        self.lora_B[name] = nn.Parameter(
            torch.zeros(self.out_features, rank, device=a.device, dtype=a.dtype)
        )
        self.lora_scale[name] = alpha / rank
        self._merged = None

    def remove_adapter(self, name: str) -> None:
        del self.lora_A[name]
        del self.lora_B[name]
        del self.lora_scale[name]
        if self.active == name:
            self.active = None
        self._merged = None

    def merged_weight_t(self) -> torch.Tensor:
        """(W + s B A)^T of the active adapter (W^T with none), contiguous, made once per adapter
        and set of weights: the inference path's weight, in the layout `addmm` takes as is."""
        name = self.active
        m = self._merged
        # The tensors are held, so checking costs no lookups: a control step reads ~30 layers.
        # In-place changes (optimizer steps, load_state_dict) bump _version; add/remove_adapter
        # (the only places an adapter's tensors are replaced) clear the cache.
        if m is not None and m[0] == name and m[1] is self.weight and m[4] == stamp(*m[1:4]):
            return m[5]
        w = self.weight
        if name is None:
            a = b = None
            merged = w.detach()
        else:
            a, b = self.lora_A[name], self.lora_B[name]
            merged = torch.addmm(w.detach(), b.detach(), a.detach(), alpha=self.lora_scale[name])
        self._merged = (name, w, a, b, stamp(w, a, b), merged.t().contiguous())
        return self._merged[5]

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if (
            not torch.is_grad_enabled()
        ):  # acting: one addmm on a 2-D view (F.linear on 3-D costs 2x)
            w_t = self.merged_weight_t()
            x2 = x.reshape(-1, self.in_features)
            y = torch.addmm(self.bias, x2, w_t) if self.bias is not None else x2 @ w_t
            return y.view(*x.shape[:-1], self.out_features)
        name = self.active
        if name is None:
            return F.linear(x, self.weight, self.bias)
        a, b, s = self.lora_A[name], self.lora_B[name], self.lora_scale[name]
        if (
            self._by_hand
            and not self.weight.requires_grad
            and (self.bias is None or not self.bias.requires_grad)
        ):
            return _FrozenBaseLoRA.apply(x, self.weight, self.bias, a, b, s)
        return F.linear(x, torch.addmm(self.weight, b, a, alpha=s), self.bias)


class _FrozenBaseLoRA(torch.autograd.Function):
    """y = x (W + s B A)^T + bias with W and bias frozen: gradients for x, A and B only.

    dA = s (B^T g^T) x and dB = s ((A x^T) g)^T come from rank-r products; dW = g^T x, the
    layer's largest product after the forward's, is never formed.
    """

    @staticmethod
    def forward(
        ctx: Any,
        x: torch.Tensor,
        weight: torch.Tensor,
        bias: torch.Tensor | None,
        a: torch.Tensor,
        b: torch.Tensor,
        scale: float,
    ) -> torch.Tensor:
        merged = torch.addmm(weight, b, a, alpha=scale)
        ctx.save_for_backward(x, merged, a, b)
        ctx.scale = scale
        return F.linear(x, merged, bias)

    @staticmethod
    def backward(ctx: Any, grad: torch.Tensor) -> tuple[torch.Tensor | None, ...]:
        x, merged, a, b = ctx.saved_tensors
        s = ctx.scale
        g = grad.reshape(-1, grad.shape[-1])
        x2 = x.reshape(-1, x.shape[-1])
        grad_x = (g @ merged).view(x.shape) if ctx.needs_input_grad[0] else None
        grad_a = (b.t() @ g.t() @ x2).mul_(s) if ctx.needs_input_grad[3] else None
        grad_b = (a @ x2.t() @ g).t().mul(s) if ctx.needs_input_grad[4] else None
        return grad_x, None, None, grad_a, grad_b, None


def adapted_layers(module: nn.Module) -> list[AdaptedLinear]:
    return [m for m in module.modules() if isinstance(m, AdaptedLinear)]


class AdapterSkills:
    """What every adapter family shares: one named adapter per skill on all `AdaptedLinear`s of
    `self.net`, routing by skill, choosing what trains, and the base/adapter tensors.

    Mixed into a `SkillModel` whose `self.net` holds the layers and whose `self.config` has
    `lora_rank`, `lora_alpha` and `train_backbone` (`SkillModel.add_skill` checks the name and
    keeps the stats, then calls `_add_skill`). Subclasses extend `_add_skill` and `_remove_skill`
    for per-skill state of their own.
    """

    net: nn.Module
    config: Any
    # Modules of `net` (name prefixes) whose adapters do not train when a skill is learned
    # after pretraining: they stay at their start (B = 0), i.e. the base.
    learn_frozen: tuple[str, ...] = ()
    skills: list[str]
    _active: str | None
    _layers: list[AdaptedLinear]

    def _init_adapters(self) -> None:
        self.skills = []
        self._active = None
        self._layers = adapted_layers(self.net)

    def _add_skill(self, skill: str, description: str) -> None:
        name = adapter_name(skill)
        if any(adapter_name(s) == name for s in self.skills):
            raise ConfigError(
                f"skill '{skill}' collides with an existing skill's adapter name '{name}'"
            )
        for layer in self._layers:
            layer.add_adapter(name, self.config.lora_rank, self.config.lora_alpha)
        self.skills.append(skill)
        self._active = None

    def _remove_skill(self, skill: str) -> None:
        name = adapter_name(skill)
        for layer in self._layers:
            layer.remove_adapter(name)
        self.skills.remove(skill)
        self._active = None

    def set_skill(self, skill: str | None) -> None:
        """Route every adapted layer through `skill`'s adapter; None: the base alone."""
        if skill is not None and skill == self._active:
            return
        if skill is not None:
            self._require(skill)
        name = None if skill is None else adapter_name(skill)
        for layer in self._layers:
            layer.active = name
        self._active = skill

    def trainable_parameters(self, mode: str, skill: str | None = None) -> list[dict[str, Any]]:
        """ "pretrain": the base (the backbone only if it trains) and every adapter; "learn": the
        one skill's A and B tensors outside `learn_frozen`, nothing else."""
        self.requires_grad_(False)  # type: ignore[attr-defined]
        named = list(self.named_parameters())  # type: ignore[attr-defined]
        if mode == "pretrain":
            chosen = [
                (n, p)
                for n, p in named
                if not n.startswith("net.backbone.") or self.config.train_backbone
            ]
        elif mode == "learn":
            if skill is None:
                raise ConfigError("learning needs the skill whose adapter to train")
            self._require(skill)
            name = adapter_name(skill)
            frozen = tuple(f"net.{m}" for m in self.learn_frozen)
            chosen = [
                (n, p)
                for n, p in named
                if ".lora_" in n and n.rsplit(".", 1)[-1] == name and not n.startswith(frozen)
            ]
        else:
            raise ConfigError(f"unknown training mode '{mode}'")
        for _, p in chosen:
            p.requires_grad_(True)
        return param_groups(chosen)

    def base_state_dict(self) -> dict[str, torch.Tensor]:
        return base_tensors(self.net)

    def load_base_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        load_base_tensors(self.net, state)

    def _adapter_tensors(self, skill: str) -> dict[str, torch.Tensor]:
        self._require(skill)
        suffix = "." + adapter_name(skill)
        return {
            k[: -len(suffix)]: v.detach().cpu().contiguous()
            for k, v in self.net.state_dict().items()
            if ".lora_" in k and k.endswith(suffix)
        }

    def _load_adapter_tensors(self, skill: str, state: dict[str, torch.Tensor]) -> None:
        check_state_dict(self._adapter_tensors(skill), state, f"adapter of '{skill}'")
        name = adapter_name(skill)
        _, unexpected = self.net.load_state_dict(
            {f"{k}.{name}": v for k, v in state.items()}, strict=False
        )
        if unexpected:
            raise ConfigError(f"adapter of '{skill}' has unexpected tensors {unexpected[:3]}")

    def adapter_parameters(self) -> int:
        """Parameters of one skill's adapter."""
        r = self.config.lora_rank
        return sum(r * (layer.in_features + layer.out_features) for layer in self._layers)


def base_tensors(net: nn.Module) -> dict[str, torch.Tensor]:
    """A network's weights without any adapter tensors."""
    return {
        k: v.detach().cpu().contiguous() for k, v in net.state_dict().items() if ".lora_" not in k
    }


def load_base_tensors(net: nn.Module, state: dict[str, torch.Tensor]) -> None:
    check_state_dict(base_tensors(net), state, "base weights")
    missing, unexpected = net.load_state_dict(state, strict=False)
    if unexpected or [m for m in missing if ".lora_" not in m]:
        raise ConfigError(
            f"base weights do not fit the model (missing {missing[:3]}, unexpected {unexpected[:3]})"
        )


def adapter_name(skill: str) -> str:
    """Adapter keys must be identifiers without dots (they are module-dict keys)."""
    return "skill_" + re.sub(r"\W", "_", skill)


def param_groups(chosen: list[tuple[str, nn.Parameter]]) -> list[dict[str, Any]]:
    """Optimizer groups: the backbone apart (it gets its own learning rate)."""
    backbone = [p for n, p in chosen if n.startswith("net.backbone.")]
    groups: list[dict[str, Any]] = [
        {"params": [p for n, p in chosen if not n.startswith("net.backbone.")], "group": "main"}
    ]
    if backbone:
        groups.append({"params": backbone, "group": "backbone"})
    return groups
