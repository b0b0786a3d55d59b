"""Transformer layers with named linear projections, so LoRA can target each one.

torch's nn.MultiheadAttention hides q/k/v in one packed weight; explicit `q_proj/k_proj/v_proj/
out_proj` and `ff1/ff2` linears (each an `AdaptedLinear`) let every one carry per-skill adapters
and give F.scaled_dot_product_attention its fast kernels.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from colada.policies.lora import AdaptedLinear

# The linear layers LoRA adapts: attention and feed-forward of every transformer layer.
LORA_TARGETS = ("q_proj", "k_proj", "v_proj", "out_proj", "ff1", "ff2")


class Attention(nn.Module):
    def __init__(self, d_model: int, n_heads: int, dropout: float) -> None:
        super().__init__()
        self.n_heads = n_heads
        self.q_proj = AdaptedLinear(d_model, d_model)
        self.k_proj = AdaptedLinear(d_model, d_model)
        self.v_proj = AdaptedLinear(d_model, d_model)
        self.out_proj = AdaptedLinear(d_model, d_model)
        self.dropout = dropout

    def forward(self, x: torch.Tensor, memory: torch.Tensor, key_padding: torch.Tensor | None) -> torch.Tensor:
        B, T, D = x.shape
        S = memory.shape[1]
        h = self.n_heads
        q = self.q_proj(x).view(B, T, h, D // h).transpose(1, 2)
        k = self.k_proj(memory).view(B, S, h, D // h).transpose(1, 2)
        v = self.v_proj(memory).view(B, S, h, D // h).transpose(1, 2)
        mask = None
        if key_padding is not None:  # True marks padded keys
            mask = (~key_padding)[:, None, None, :]
        y = F.scaled_dot_product_attention(q, k, v, attn_mask=mask, dropout_p=self.dropout if self.training else 0.0)
        return self.out_proj(y.transpose(1, 2).reshape(B, T, D))


class FeedForward(nn.Module):
    def __init__(self, d_model: int, ff_dim: int, dropout: float) -> None:
        super().__init__()
        self.ff1 = AdaptedLinear(d_model, ff_dim)
        self.ff2 = AdaptedLinear(ff_dim, d_model)
        self.drop = nn.Dropout(dropout)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.ff2(self.drop(F.relu(self.ff1(x))))


class EncoderLayer(nn.Module):
    def __init__(self, d_model: int, n_heads: int, ff_dim: int, dropout: float, pre_norm: bool) -> None:
        super().__init__()
        self.attn = Attention(d_model, n_heads, dropout)
        self.ff = FeedForward(d_model, ff_dim, dropout)
        self.norm1 = nn.LayerNorm(d_model)
        self.norm2 = nn.LayerNorm(d_model)
        self.drop = nn.Dropout(dropout)
        self.pre_norm = pre_norm

    def forward(self, x: torch.Tensor, key_padding: torch.Tensor | None = None) -> torch.Tensor:
        if self.pre_norm:
            h = self.norm1(x)
            x = x + self.drop(self.attn(h, h, key_padding))
            return x + self.drop(self.ff(self.norm2(x)))
        x = self.norm1(x + self.drop(self.attn(x, x, key_padding)))
        return self.norm2(x + self.drop(self.ff(x)))


class DecoderLayer(nn.Module):
    def __init__(self, d_model: int, n_heads: int, ff_dim: int, dropout: float, pre_norm: bool) -> None:
        super().__init__()
        self.self_attn = Attention(d_model, n_heads, dropout)
        self.cross_attn = Attention(d_model, n_heads, dropout)
        self.ff = FeedForward(d_model, ff_dim, dropout)
        self.norm1 = nn.LayerNorm(d_model)
        self.norm2 = nn.LayerNorm(d_model)
        self.norm3 = nn.LayerNorm(d_model)
        self.drop = nn.Dropout(dropout)
        self.pre_norm = pre_norm

    def forward(self, x: torch.Tensor, memory: torch.Tensor) -> torch.Tensor:
        if self.pre_norm:
            h = self.norm1(x)
            x = x + self.drop(self.self_attn(h, h, None))
            x = x + self.drop(self.cross_attn(self.norm2(x), memory, None))
            return x + self.drop(self.ff(self.norm3(x)))
        x = self.norm1(x + self.drop(self.self_attn(x, x, None)))
        x = self.norm2(x + self.drop(self.cross_attn(x, memory, None)))
        return self.norm3(x + self.drop(self.ff(x)))


class Encoder(nn.Module):
    def __init__(self, n_layers: int, d_model: int, n_heads: int, ff_dim: int, dropout: float, pre_norm: bool) -> None:
        super().__init__()
        self.layers = nn.ModuleList(EncoderLayer(d_model, n_heads, ff_dim, dropout, pre_norm) for _ in range(n_layers))
        self.norm = nn.LayerNorm(d_model) if pre_norm else nn.Identity()

    def forward(self, x: torch.Tensor, key_padding: torch.Tensor | None = None) -> torch.Tensor:
        for layer in self.layers:
            x = layer(x, key_padding)
        return self.norm(x)


class Decoder(nn.Module):
    """Every layer's output feeds the next and the last one is used (ACT kept only the first)."""

    def __init__(self, n_layers: int, d_model: int, n_heads: int, ff_dim: int, dropout: float, pre_norm: bool) -> None:
        super().__init__()
        self.layers = nn.ModuleList(DecoderLayer(d_model, n_heads, ff_dim, dropout, pre_norm) for _ in range(n_layers))
        self.norm = nn.LayerNorm(d_model)

    def forward(self, x: torch.Tensor, memory: torch.Tensor) -> torch.Tensor:
        for layer in self.layers:
            x = layer(x, memory)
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
