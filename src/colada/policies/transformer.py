"""Transformer layers with named linear projections, so LoRA can target each one.

torch's nn.MultiheadAttention hides q/k/v in one packed weight; explicit `q_proj/k_proj/v_proj/
out_proj` and `ff1/ff2` linears (each an `AdaptedLinear`) let every one carry per-skill adapters
and give F.scaled_dot_product_attention its fast kernels.

Dropout is `dropout` below, not torch's: on the CPU torch's dropout draws one random number per
element through its Bernoulli sampler (10 ms for a [8, 102, 1024] activation on one core, 65x a
ReLU of it), and SDPA with dropout on leaves its fused kernel for a path 2.6x slower than the
same attention computed here with that dropout (benchmarks/bench_act.py, docs/performance.md).
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from colada.policies.lora import AdaptedLinear

# The linear layers LoRA adapts: attention and feed-forward of every transformer layer.
LORA_TARGETS = ("q_proj", "k_proj", "v_proj", "out_proj", "ff1", "ff2")


_BITS = 15  # random bits per dropout decision: p is kept to within 2**-15 (p=0.1 drops 0.100006)


def dropout(x: torch.Tensor, p: float, training: bool) -> torch.Tensor:
    """Inverted dropout, each element kept with probability 1 - p (to 2**-15), scaled by 1/(1-p).

    The decisions come from 15 random bits each, two per 32-bit draw of torch's generator (seeded
    by torch.manual_seed as usual), compared against p; torch's own dropout costs 6-9x more on CPU.
    """
    if not training or p <= 0.0:
        return x
    n = x.numel()
    words = torch.empty((n + 1) // 2, dtype=torch.int32, device=x.device).random_()
    bits = (
        words.view(torch.int16)[:n].view(x.shape).bitwise_and_(2**_BITS - 1)
    )  # int32 draws are >= 0
    drop = round(p * 2**_BITS)
    keep = (bits >= drop).to(x.dtype).mul_(2**_BITS / (2**_BITS - drop))
    return x * keep


class Attention(nn.Module):
    def __init__(self, d_model: int, n_heads: int, dropout: float) -> None:
        super().__init__()
        self.n_heads = n_heads
        self.q_proj = AdaptedLinear(d_model, d_model)
        self.k_proj = AdaptedLinear(d_model, d_model)
        self.v_proj = AdaptedLinear(d_model, d_model)
        self.out_proj = AdaptedLinear(d_model, d_model)
        self.dropout = dropout

    def query(self, x: torch.Tensor) -> torch.Tensor:
        """Projected queries [B, heads, T, D / heads] of x [B, T, D]."""
        B, T, D = x.shape
        return self.q_proj(x).view(B, T, self.n_heads, D // self.n_heads).transpose(1, 2)

    def forward(
        self,
        x: torch.Tensor,
        memory: torch.Tensor,
        key_padding: torch.Tensor | None,
        q: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """x [B, T, D] attends to memory [B, S, D]; `q`: x's projected queries, when known."""
        B, T, D = x.shape
        S = memory.shape[1]
        h = self.n_heads
        q = self.query(x) if q is None else q.expand(B, -1, -1, -1)
        k = self.k_proj(memory).view(B, S, h, D // h).transpose(1, 2)
        v = self.v_proj(memory).view(B, S, h, D // h).transpose(1, 2)
        mask = None
        # True marks padded keys; with none padded, no mask keeps SDPA on its fused kernel.
        if key_padding is not None and bool(key_padding.any()):
            mask = (~key_padding)[:, None, None, :]
        if self.training and self.dropout > 0.0:
            scores = torch.matmul(q, k.transpose(-1, -2)).mul_((D // h) ** -0.5)
            if mask is not None:
                scores = scores.masked_fill(~mask, float("-inf"))
            y = torch.matmul(dropout(scores.softmax(-1), self.dropout, True), v)
        else:
            y = F.scaled_dot_product_attention(q, k, v, attn_mask=mask)
        return self.out_proj(y.transpose(1, 2).reshape(B, T, D))


class FeedForward(nn.Module):
    def __init__(self, d_model: int, ff_dim: int, dropout: float) -> None:
        super().__init__()
        self.ff1 = AdaptedLinear(d_model, ff_dim)
        self.ff2 = AdaptedLinear(ff_dim, d_model)
        self.p = dropout

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.ff2(dropout(F.relu(self.ff1(x)), self.p, self.training))


class _Layer(nn.Module):
    """What encoder and decoder layers share: their attention modules (named by `attention`), a
    feed-forward block, one LayerNorm per sub-layer (`norms`), residual dropout, pre- or
    post-norm."""

    attention: tuple[str, ...]  # the layer's Attention modules, in order
    norms: int  # LayerNorms, one per sub-layer: norm1, norm2, ...
    norm1: nn.LayerNorm
    norm2: nn.LayerNorm

    def __init__(
        self, d_model: int, n_heads: int, ff_dim: int, dropout: float, pre_norm: bool
    ) -> None:
        super().__init__()
        for name in self.attention:  # first: initialization draws parameters in this order
            self.add_module(name, Attention(d_model, n_heads, dropout))
        self.ff = FeedForward(d_model, ff_dim, dropout)
        for i in range(1, self.norms + 1):
            self.add_module(f"norm{i}", nn.LayerNorm(d_model))
        self.p = dropout
        self.pre_norm = pre_norm

    def drop(self, x: torch.Tensor) -> torch.Tensor:
        return dropout(x, self.p, self.training)


class EncoderLayer(_Layer):
    attention = ("attn",)
    norms = 2
    attn: Attention

    def forward(
        self, x: torch.Tensor, key_padding: torch.Tensor | None = None, first_only: bool = False
    ) -> torch.Tensor:
        """x [B, T, D] -> [B, T, D]; `first_only`: the first token's output alone, [B, 1, D] (every
        token still serves as key and value)."""
        q = x[:, :1] if first_only else x
        if self.pre_norm:
            h = self.norm1(x)
            q = q + self.drop(self.attn(h[:, :1] if first_only else h, h, key_padding))
            return q + self.drop(self.ff(self.norm2(q)))
        q = self.norm1(q + self.drop(self.attn(q, x, key_padding)))
        return self.norm2(q + self.drop(self.ff(q)))


class DecoderLayer(_Layer):
    attention = ("self_attn", "cross_attn")
    norms = 3
    self_attn: Attention
    cross_attn: Attention
    norm3: nn.LayerNorm

    def prefix(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """What this layer computes before it reads the memory: x after self-attention, and the
        cross-attention's projected queries of it."""
        if self.pre_norm:
            h = self.norm1(x)
            x = x + self.drop(self.self_attn(h, h, None))
            return x, self.cross_attn.query(self.norm2(x))
        x = self.norm1(x + self.drop(self.self_attn(x, x, None)))
        return x, self.cross_attn.query(x)

    def forward(
        self,
        x: torch.Tensor,
        memory: torch.Tensor,
        prefix: tuple[torch.Tensor, torch.Tensor] | None = None,
    ) -> torch.Tensor:
        """x [1 or B, K, D] (one row serves the whole batch); `prefix`: `self.prefix(x)`, when the
        caller has it (it does not depend on the memory)."""
        B = memory.shape[0]
        if prefix is None:
            if self.training and self.p > 0.0:  # each sample its own dropout
                x = x.expand(B, -1, -1).contiguous()
            prefix = self.prefix(x)
        x, q = prefix
        x = x.expand(B, -1, -1)
        if self.pre_norm:
            x = x + self.drop(self.cross_attn(x, memory, None, q=q))  # q holds norm2(x)'s queries
            return x + self.drop(self.ff(self.norm3(x)))
        x = self.norm2(x + self.drop(self.cross_attn(x, memory, None, q=q)))
        return self.norm3(x + self.drop(self.ff(x)))


class _Stack(nn.Module):
    """n layers of one kind, then a final norm (`_final_norm`)."""

    layer_class: type[_Layer]

    def __init__(
        self, n_layers: int, d_model: int, n_heads: int, ff_dim: int, dropout: float, pre_norm: bool
    ) -> None:
        super().__init__()
        self.layers = nn.ModuleList(
            self.layer_class(d_model, n_heads, ff_dim, dropout, pre_norm) for _ in range(n_layers)
        )
        self.norm = self._final_norm(d_model, pre_norm)

    def _final_norm(self, d_model: int, pre_norm: bool) -> nn.Module:
        return nn.LayerNorm(d_model)


class Encoder(_Stack):
    layer_class = EncoderLayer

    def _final_norm(self, d_model: int, pre_norm: bool) -> nn.Module:
        return nn.LayerNorm(d_model) if pre_norm else nn.Identity()

    def forward(
        self, x: torch.Tensor, key_padding: torch.Tensor | None = None, first_only: bool = False
    ) -> torch.Tensor:
        """`first_only`: the first token's output alone, [B, 1, D] (the CVAE reads only its CLS)."""
        last = len(self.layers) - 1
        for i, layer in enumerate(self.layers):
            x = layer(x, key_padding, first_only=first_only and i == last)
        return self.norm(x)


class Decoder(_Stack):
    """Every layer's output feeds the next and the last one is used (ACT kept only the first)."""

    layer_class = DecoderLayer

    def forward(
        self,
        x: torch.Tensor,
        memory: torch.Tensor,
        prefix: tuple[torch.Tensor, torch.Tensor] | None = None,
    ) -> torch.Tensor:
        """`prefix`: the first layer's `prefix(x)`, when the caller has it cached."""
        for i, layer in enumerate(self.layers):
            x = layer(x, memory, prefix if i == 0 else None)
        return self.norm(x)


def sinusoid_1d(n: int, d: int) -> torch.Tensor:
    """[n, d] fixed sine/cosine positions."""
    pos = torch.arange(n, dtype=torch.float32)[:, None]
    div = torch.exp(torch.arange(0, d, 2, dtype=torch.float32) * (-math.log(10000.0) / d))
    pe = torch.zeros(n, d)
    pe[:, 0::2] = torch.sin(pos * div)
    pe[:, 1::2] = torch.cos(pos * div)[:, : d // 2]
    return pe


def sinusoid_2d(h: int, w: int, d: int) -> torch.Tensor:
    """[h*w, d] DETR-style 2-D sine positions: half the channels for y, half for x."""
    half = d // 2
    y = sinusoid_1d(h, half)[:, None, :].expand(h, w, half)
    x = sinusoid_1d(w, d - half)[None, :, :].expand(h, w, d - half)
    return torch.cat([y, x], dim=-1).reshape(h * w, d)
