"""Per-skill LoRA adapters on linear layers, routed by skill name.

`AdaptedLinear` is an `nn.Linear` (same weight and bias names, so a base saved from ACT and from
ACT-LoRA is the same file) that can carry any number of named rank-r adapters. With an adapter
active, the layer computes x (W + s B A)^T + b, s = alpha / r; B starts at zero, so a new
adapter starts as the base.

Why not peft: we measured peft's LoRA layers at 3.5x the cost of a plain training step on the
cpu preset (84 adapted linears; per-call dispatch over adapter dicts, dropout modules and dtype
casts dominate at these sizes), against ~1.1x here, where the adapter folds into the weight
once per call. Learning a skill in minutes on two cores depends on that difference.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn


class AdaptedLinear(nn.Linear):
    """A linear layer with named low-rank adapters; `active` selects one (None: the base)."""

    def __init__(self, in_features: int, out_features: int, bias: bool = True) -> None:
        super().__init__(in_features, out_features, bias=bias)
        self.lora_A = nn.ParameterDict()
        self.lora_B = nn.ParameterDict()
        self.lora_scale: dict[str, float] = {}
        self.active: str | None = None

    def add_adapter(self, name: str, rank: int, alpha: float) -> None:
        a = torch.empty(rank, self.in_features, device=self.weight.device, dtype=self.weight.dtype)
        nn.init.kaiming_uniform_(a, a=math.sqrt(5))  # as nn.Linear (and peft) initialize A
        self.lora_A[name] = nn.Parameter(a)
        self.lora_B[name] = nn.Parameter(torch.zeros(self.out_features, rank, device=a.device, dtype=a.dtype))
        self.lora_scale[name] = alpha / rank

    def remove_adapter(self, name: str) -> None:
        del self.lora_A[name]
        del self.lora_B[name]
        del self.lora_scale[name]
        if self.active == name:
            self.active = None

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        name = self.active
        if name is None:
            return F.linear(x, self.weight, self.bias)
        delta = (self.lora_B[name] @ self.lora_A[name]) * self.lora_scale[name]
        return F.linear(x, self.weight + delta, self.bias)


def adapted_layers(module: nn.Module) -> list[AdaptedLinear]:
    return [m for m in module.modules() if isinstance(m, AdaptedLinear)]
