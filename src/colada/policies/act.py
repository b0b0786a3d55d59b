"""ACT: the Action Chunking Transformer (Zhao et al. 2023) as the COLADA seed describes it.

Training: a CVAE encoder (4 layers) reads [CLS, state, action chunk] and gives a 32-d latent z.
Main path: a state encoder (4 layers) reads [z, state, image tokens], the state as one token or,
with `state_objects`, one token per object of it plus one for the rest; a decoder with
chunk_size learned queries cross-attends to it through all of its layers; a linear head gives
the chunk.
At inference z = 0. Loss: L1 over valid (unpadded) steps + kl_weight * KL; with a latent cached
from a frozen encoder (an ACT-LoRA skill learned after pretraining), L1 alone.

Presets:
- `libero`: d_model 256, 8 heads, feed-forward 1024, 4/4/4 layers (CVAE/state/decoder), chunk 100.
- `rlbench`: the seed's "hidden dimension 2048 with 6 heads". 2048 is not divisible by 6, so we
  read 2048 as the feed-forward width (torch's TransformerEncoderLayer default, which the seed's
  wording matches) and take d_model 384 = 6 heads x 64, with 6 decoder layers, chunk 100.
- `cpu`: d_model 64, 4 heads, feed-forward 256, 2/2/2 layers, chunk 10: small enough to pretrain
  and learn skills on a 2-core CPU in minutes (a training step costs ~tokens x parameters, and
  the CVAE and decoder each see ~chunk_size tokens; ~40 ms per step at batch 32 on one core).
  The seed's 4-layer encoders are kept in the paper-size presets; at this size 2/2/2 layers
  learned Meta-World skills from 5 demonstrations as well (docs/benchmark-quick.md) at half the cost.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import torch
import torch.nn.functional as F
from torch import nn

from colada.errors import ConfigError
from colada.policies.backbone import ConvBackbone, ResNetBackbone, SpatialSoftmax, make_backbone
from colada.policies.config import PolicyConfig
from colada.policies.lora import AdaptedLinear, stamp
from colada.policies.transformer import Decoder, Encoder, sinusoid_1d, sinusoid_2d

PRESETS: dict[str, dict[str, Any]] = {
    # No dropout at this size: on two cores torch's CPU dropout took 44 % of a training step's
    # forward pass (20 calls per step); kitchen rollouts succeed as often without it.
    "cpu": dict(
        d_model=64,
        n_heads=4,
        ff_dim=256,
        n_vae_layers=2,
        n_encoder_layers=2,
        n_decoder_layers=2,
        chunk_size=10,
        image_size=96,
        dropout=0.0,
        train_backbone=False,
    ),
    "libero": dict(
        d_model=256,
        n_heads=8,
        ff_dim=1024,
        n_vae_layers=4,
        n_encoder_layers=4,
        n_decoder_layers=4,
        chunk_size=100,
        image_size=128,
        train_backbone=True,
    ),
    "rlbench": dict(
        d_model=384,
        n_heads=6,
        ff_dim=2048,
        n_vae_layers=4,
        n_encoder_layers=4,
        n_decoder_layers=6,
        chunk_size=100,
        image_size=128,
        train_backbone=True,
    ),
}


@dataclass(frozen=True)
class ACTConfig(PolicyConfig):
    """Architecture and recipe of one ACT model; serialized into the library manifest."""

    family: ClassVar[str] = "ACT"
    presets: ClassVar[dict[str, dict[str, Any]]] = PRESETS

    state_dim: int
    action_dim: int
    cameras: tuple[str, ...] = ()
    image_size: int = 96
    chunk_size: int = 100
    d_model: int = 512
    n_heads: int = 8
    ff_dim: int = 3200
    n_vae_layers: int = 4
    n_encoder_layers: int = 4
    n_decoder_layers: int = 6
    latent_dim: int = 32
    dropout: float = 0.1
    kl_weight: float = 10.0
    pre_norm: bool = False
    backbone: str = "resnet18"  # an image backbone of policies.backbone.BACKBONES
    keypoints: int = 32  # spatial-softmax keypoints per camera (the conv backbone's tokens)
    image_shift: int = 0  # pixels of random shift augmentation while the backbone trains
    pretrained_backbone: bool = True
    train_backbone: bool = False  # in pretraining; ACT-LoRA's learning never changes the base
    lora_rank: int = 8
    lora_alpha: float = 16.0
    execution: str = "ensemble"  # "ensemble" (temporal ensembling) or "chunk" (n_action_steps)
    ensemble_m: float = 0.01
    n_action_steps: int = 0  # 0 means chunk_size
    # (offset, count, width): state[offset : offset + count * width] holds `count` objects of
    # `width` entries each, in a fixed order. Each becomes its own token through one projection
    # shared by all of them, plus a learned identity; the rest of the state is one token. ()
    # keeps the whole state one token.
    state_objects: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        self._check_common()
        if self.chunk_size < 1:
            raise ConfigError(f"chunk_size must be >= 1, got {self.chunk_size}")
        if self.execution not in ("ensemble", "chunk"):
            raise ConfigError(f"execution must be 'ensemble' or 'chunk', got '{self.execution}'")
        if not 0 <= self.n_action_steps <= self.chunk_size:
            raise ConfigError(
                f"n_action_steps must be in [0, chunk_size={self.chunk_size}], got {self.n_action_steps}"
            )
        if self.lora_rank < 1:
            raise ConfigError(f"lora_rank must be >= 1, got {self.lora_rank}")
        if self.keypoints < 1:
            raise ConfigError(f"keypoints must be >= 1, got {self.keypoints}")
        object.__setattr__(self, "state_objects", tuple(int(v) for v in self.state_objects))
        if self.state_objects:
            if len(self.state_objects) != 3:
                raise ConfigError(
                    f"state_objects must be (offset, count, width), got {self.state_objects}"
                )
            off, count, width = self.state_objects
            if off < 0 or count < 1 or width < 1 or off + count * width > self.state_dim:
                raise ConfigError(
                    f"state_objects {self.state_objects} does not fit a state of {self.state_dim}"
                )

    @property
    def action_steps(self) -> int:
        return self.n_action_steps or self.chunk_size


class ACT(nn.Module):
    """The ACT network. Inputs are normalized; images are [B, N, 3, H, W] in [0, 1] or cached
    backbone features [B, N, C, h, w]."""

    def __init__(self, cfg: ACTConfig) -> None:
        super().__init__()
        self.cfg = cfg
        d = cfg.d_model
        enc = dict(
            d_model=d,
            n_heads=cfg.n_heads,
            ff_dim=cfg.ff_dim,
            dropout=cfg.dropout,
            pre_norm=cfg.pre_norm,
        )
        # CVAE encoder (training only).
        self.vae_encoder = Encoder(cfg.n_vae_layers, **enc)
        self.cls_embed = nn.Parameter(torch.zeros(1, 1, d))
        self.vae_state_proj = nn.Linear(cfg.state_dim, d)
        self.vae_action_proj = nn.Linear(cfg.action_dim, d)
        self.latent_proj = nn.Linear(d, 2 * cfg.latent_dim)
        self.register_buffer("vae_pos", sinusoid_1d(cfg.chunk_size + 2, d)[None], persistent=False)
        # Main path.
        self.latent_out_proj = nn.Linear(cfg.latent_dim, d)
        rest = cfg.state_dim
        if cfg.state_objects:
            _, count, width = cfg.state_objects
            rest -= count * width
            self.object_proj = nn.Sequential(nn.Linear(width, d), nn.GELU(), nn.Linear(d, d))
            self.object_embed = nn.Parameter(torch.zeros(1, count, d))
        self.state_proj = nn.Linear(max(rest, 1), d)
        self.token_pos = nn.Parameter(torch.zeros(1, 2, d))  # learned positions of [z, state]
        self.backbone: ResNetBackbone | ConvBackbone | None = None
        self.keypoints: SpatialSoftmax | None = None
        if cfg.cameras:
            self.backbone = make_backbone(cfg.backbone, cfg.pretrained_backbone)
            self.backbone.requires_grad_(cfg.train_backbone)
            self.camera_embed = nn.Parameter(torch.zeros(1, len(cfg.cameras), 1, d))
            if cfg.backbone == "resnet18":
                # ACT's image tokens: every cell of every camera's feature map.
                self.image_proj = nn.Conv2d(self.backbone.channels, d, kernel_size=1)
                fs = self.backbone.feature_size(cfg.image_size)
                self.register_buffer(
                    "image_pos", sinusoid_2d(fs, fs, d)[None, None], persistent=False
                )
            else:
                # One token per camera: its keypoints, projected through a layer each skill's
                # adapter can change (which keypoints matter is the skill's to learn).
                self.keypoints = SpatialSoftmax(self.backbone.channels, cfg.keypoints)
                self.image_proj = AdaptedLinear(2 * cfg.keypoints, d)
        self.encoder = Encoder(cfg.n_encoder_layers, **enc)
        self.decoder = Decoder(cfg.n_decoder_layers, **enc)
        self.queries = nn.Parameter(torch.zeros(1, cfg.chunk_size, d))
        self.action_head = nn.Linear(d, cfg.action_dim)
        self._prefix: tuple[Any, tuple[torch.Tensor, torch.Tensor]] | None = None
        self._prefix_reads: list[nn.Module] | None = None
        self._reset_parameters()

    def _reset_parameters(self) -> None:
        for name, p in self.named_parameters():
            if name.startswith("backbone."):
                continue
            if p.dim() > 1:
                nn.init.xavier_uniform_(p)
        nn.init.normal_(self.cls_embed, std=0.02)
        nn.init.normal_(self.queries, std=0.02)
        nn.init.normal_(self.token_pos, std=0.02)
        if self.cfg.state_objects:
            nn.init.normal_(self.object_embed, std=0.02)
        if self.cfg.cameras:
            nn.init.normal_(self.camera_embed, std=0.02)

    # -- images ---------------------------------------------------------------------------
    def image_features(self, images: torch.Tensor) -> torch.Tensor:
        """[B, N, 3, H, W] in [0, 1] -> backbone features [B, N, C, h, w]."""
        assert self.backbone is not None
        B, N = images.shape[:2]
        feats = self.backbone(images.flatten(0, 1))
        return feats.view(B, N, *feats.shape[1:])

    def _image_tokens(self, features: torch.Tensor) -> torch.Tensor:
        B, N, _, h, w = features.shape
        if self.keypoints is not None:
            kp = self.keypoints(features.flatten(0, 1)).view(B, N, -1)  # [B, N, 2K]
            return (self.image_proj(kp)[:, :, None] + self.camera_embed).flatten(1, 2)
        tok = self.image_proj(features.flatten(0, 1)).flatten(2).transpose(1, 2)  # [B*N, h*w, d]
        tok = tok.view(B, N, h * w, -1) + self.image_pos[:, :, : h * w] + self.camera_embed
        return tok.flatten(1, 2)

    # -- forward --------------------------------------------------------------------------
    def encode_latent(
        self, state: torch.Tensor, actions: torch.Tensor, is_pad: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        B = state.shape[0]
        tokens = torch.cat(
            [
                self.cls_embed.expand(B, -1, -1),
                self.vae_state_proj(state)[:, None],
                self.vae_action_proj(actions),
            ],
            dim=1,
        )
        tokens = tokens + self.vae_pos[:, : tokens.shape[1]]
        pad = torch.cat([torch.zeros(B, 2, dtype=torch.bool, device=state.device), is_pad], dim=1)
        out = self.vae_encoder(tokens, key_padding=pad, first_only=True)[:, 0]
        mu, logvar = self.latent_proj(out).chunk(2, dim=-1)
        return mu, logvar

    def forward(
        self,
        state: torch.Tensor,
        features: torch.Tensor | None = None,
        actions: torch.Tensor | None = None,
        is_pad: torch.Tensor | None = None,
        latent: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor | None, torch.Tensor | None]:
        """Predict a normalized action chunk [B, K, A]; with `actions`, also (mu, logvar).

        `latent` [B, 2 * latent_dim] is (mu, logvar) of those actions computed before (by
        `encode_latent`, while the CVAE encoder does not train): z is sampled from it and the
        encoder does not run."""
        B = state.shape[0]
        if latent is not None or actions is not None:
            if latent is not None:
                mu, logvar = latent.chunk(2, dim=-1)
            else:
                if is_pad is None:
                    is_pad = torch.zeros(actions.shape[:2], dtype=torch.bool, device=state.device)
                mu, logvar = self.encode_latent(state, actions, is_pad)
            z = mu + torch.randn_like(mu) * (0.5 * logvar).exp()
        else:
            mu = logvar = None
            z = torch.zeros(B, self.cfg.latent_dim, device=state.device, dtype=state.dtype)
        tokens = self._state_tokens(z, state)
        if self.cfg.cameras:
            if features is None:
                raise ConfigError("this ACT model uses cameras but got no image features")
            tokens = torch.cat([tokens, self._image_tokens(features)], dim=1)
        memory = self.encoder(tokens)
        prefix = None if self.training or torch.is_grad_enabled() else self._query_prefix()
        out = self.decoder(self.queries, memory, prefix)
        return self.action_head(out), mu, logvar

    def _state_tokens(self, z: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """[z, state] tokens, and one token per object where the config has `state_objects`."""
        if not self.cfg.state_objects:
            rest = self.state_proj(state)
            return torch.stack([self.latent_out_proj(z), rest], dim=1) + self.token_pos
        off, count, width = self.cfg.state_objects
        end = off + count * width
        others = torch.cat([state[:, :off], state[:, end:]], dim=1)
        if others.shape[1] == 0:  # every entry belongs to an object
            others = state.new_zeros(state.shape[0], 1)
        head = torch.stack([self.latent_out_proj(z), self.state_proj(others)], dim=1)
        objects = self.object_proj(state[:, off:end].unflatten(1, (count, width)))
        return torch.cat([head + self.token_pos, objects + self.object_embed], dim=1)

    def _query_prefix(self) -> tuple[torch.Tensor, torch.Tensor]:
        """The decoder's first layer up to the memory: the queries' self-attention and their
        cross-attention queries. It reads only weights, so inference computes it once per set of
        weights (and adapter) and every chunk after that reuses it."""
        layer = self.decoder.layers[0]
        if self._prefix_reads is None:
            self._prefix_reads = [
                m for m in layer.modules() if isinstance(m, (nn.Linear, nn.LayerNorm))
            ]
        key = list(stamp(self.queries))
        for m in self._prefix_reads:  # the modules' own tensors and the active adapter's
            active = getattr(m, "active", None)
            tensors = (
                [m.weight, m.bias]
                if active is None
                else [m.weight, m.bias, m.lora_A[active], m.lora_B[active]]
            )
            key.append(active)
            key += stamp(*tensors)
        if self._prefix is None or self._prefix[0] != key:
            self._prefix = (key, layer.prefix(self.queries))
        return self._prefix[1]

    def loss(
        self,
        state: torch.Tensor,
        features: torch.Tensor | None,
        actions: torch.Tensor,
        is_pad: torch.Tensor,
        latent: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, dict[str, float]]:
        pred, mu, logvar = self(state, features, actions, is_pad, latent)
        assert mu is not None and logvar is not None
        valid = (~is_pad).unsqueeze(-1).to(pred.dtype)
        l1 = (F.l1_loss(pred, actions, reduction="none") * valid).sum() / (
            valid.sum() * pred.shape[-1]
        ).clamp(min=1)
        kl = (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp())).sum(-1).mean()
        # A cached latent comes from an encoder that does not train: its KL is a constant with no
        # gradient, left out so the loss a learned skill reports is what learning can lower.
        total = l1 if latent is not None else l1 + self.cfg.kl_weight * kl
        return total, {"l1": float(l1.detach()), "kl": float(kl.detach())}
