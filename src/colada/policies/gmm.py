"""GMM-LoRA: the seed's transformer-GMM baseline (LIBERO's BC-transformer, TAIL-like), with one
rank-8 LoRA adapter per skill, behind the `SkillModel` contract.

Per timestep of a 10-step history the network builds tokens [language, proprio, camera...]:
the skill description's sentence embedding (all-MiniLM-L6-v2, frozen: our stand-in for the
frozen BERT) is projected into a token and, through FiLM (gamma, beta), modulates the proprio
projection and every camera's ResNet-18 feature map (then spatial softmax -> keypoints -> token).
A transformer encoder over all history tokens (our `Encoder`, so LoRA reaches the named
q/k/v/out/ff1/ff2 linears) feeds an MLP that gives, for each of the next `chunk_size` (10)
actions, a mixture of 5 diagonal Gaussians: tanh means, std = softplus + 1e-4. The loss is the
negative log-likelihood of the demonstrated chunk. At inference one action is taken per step:
sampled from the first step's mixture (the seed's choice, the default), or the mean of its most
likely component (`execution="mode"`).

The language embedding is a per-skill tensor kept in the skill's adapter state dict, so a
reopened library never re-embeds. Adapters are `colada.policies.lora` layers (the encoder's
q/k/v/out/ff1/ff2), routed by skill name exactly as in ACT-LoRA.

Presets (the seed: LIBERO 8 layers / 6 heads / hidden 256; RLBench 10 layers / 8 heads / hidden
2048):
- `libero`: 256 is not divisible by 6, so we keep the 6 heads and the head width of 48 that a
  256-wide model would round to, d_model 288 = 6 x 48, feed-forward 1024.
- `rlbench`: as for ACT's rlbench preset we read 2048 as the feed-forward width, with
  d_model 384 = 8 heads x 48 (the seed sized GMM-LoRA like ACT-LoRA, whose rlbench d_model is 384).
- `cpu`: d_model 64, 4 heads, feed-forward 256, 4 layers, head MLP 2 x 256.
Normalized actions are z-scores, not LIBERO's [-1, 1]; the tanh means are scaled by
`mean_scale` (3: +-3 std) so that they can reach the whole action range.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn
from torch.distributions import Categorical, Independent, MixtureSameFamily, Normal

from colada.errors import ConfigError
from colada.policies.backbone import (
    ConvBackbone,
    ResNetBackbone,
    SpatialSoftmax,
    make_backbone,
    random_shift,
)
from colada.policies.base import Batch, SkillModel, register_policy
from colada.policies.config import PolicyConfig
from colada.policies.lora import AdapterSkills
from colada.policies.normalize import NormStats
from colada.policies.observation import images_to_tensor, state_of
from colada.policies.text_encoder import sentence_model
from colada.policies.transformer import Encoder, sinusoid_1d

LANGUAGE_DIM = 384  # all-MiniLM-L6-v2
LANGUAGE_KEY = "language_embedding"
MIN_STD = 1e-4


PRESETS: dict[str, dict[str, Any]] = {
    "cpu": dict(d_model=64, n_heads=4, ff_dim=256, n_layers=4, head_hidden=256, image_size=96),
    "libero": dict(
        d_model=288, n_heads=6, ff_dim=1024, n_layers=8, head_hidden=1024, image_size=128
    ),
    "rlbench": dict(
        d_model=384, n_heads=8, ff_dim=2048, n_layers=10, head_hidden=1024, image_size=128
    ),
}


@dataclass(frozen=True)
class GMMConfig(PolicyConfig):
    """Architecture of one GMM-LoRA model; serialized into the library manifest."""

    family: ClassVar[str] = "GMM"
    presets: ClassVar[dict[str, dict[str, Any]]] = PRESETS

    state_dim: int
    action_dim: int
    cameras: tuple[str, ...] = ()
    image_size: int = 128
    chunk_size: int = 10
    history: int = 10
    d_model: int = 64
    n_heads: int = 4
    ff_dim: int = 256
    n_layers: int = 4
    n_modes: int = 5
    head_hidden: int = 256
    head_layers: int = 2
    keypoints: int = 32  # spatial-softmax keypoints per camera
    image_shift: int = 0  # pixels of random shift augmentation while the backbone trains
    mean_scale: float = 3.0
    dropout: float = 0.1
    backbone: str = "resnet18"  # an image backbone of policies.backbone.BACKBONES
    pretrained_backbone: bool = True
    train_backbone: bool = False  # in pretraining; learning a skill never changes the base
    lora_rank: int = 8
    lora_alpha: float = 16.0
    execution: str = "sample"  # "sample" (the seed) or "mode" (deterministic)

    def __post_init__(self) -> None:
        self._check_common()
        for name in (
            "chunk_size",
            "history",
            "n_layers",
            "n_modes",
            "head_layers",
            "keypoints",
            "lora_rank",
        ):
            if getattr(self, name) < 1:
                raise ConfigError(
                    f"GMM config field '{name}' must be >= 1, got {getattr(self, name)}"
                )
        if self.execution not in ("sample", "mode"):
            raise ConfigError(f"execution must be 'sample' or 'mode', got '{self.execution}'")


# -- the frozen sentence encoder ------------------------------------------------------------
def sentence_embedding(text: str) -> torch.Tensor:
    """The unit-norm 384-d all-MiniLM-L6-v2 embedding of `text` (float32, CPU)."""
    vec = sentence_model().encode([text], normalize_embeddings=True, convert_to_numpy=True)[0]
    return torch.from_numpy(np.asarray(vec, dtype=np.float32))


# -- the network ----------------------------------------------------------------------------
class GMMNet(nn.Module):
    """The transformer-GMM network. State is normalized [B, H, S]; language [B, 384]; features
    are frozen-backbone maps [B, H, N, C, h, w]."""

    def __init__(self, cfg: GMMConfig) -> None:
        super().__init__()
        self.cfg = cfg
        d = cfg.d_model
        self.language_proj = nn.Linear(LANGUAGE_DIM, d)
        self.state_proj = nn.Linear(cfg.state_dim, d)
        self.state_film = nn.Linear(LANGUAGE_DIM, 2 * d)
        self.backbone: ResNetBackbone | ConvBackbone | None = None
        if cfg.cameras:
            self.backbone = make_backbone(cfg.backbone, cfg.pretrained_backbone)
            self.backbone.requires_grad_(cfg.train_backbone)
            channels = self.backbone.channels
            self.image_film = nn.Linear(LANGUAGE_DIM, 2 * channels)
            self.keypoints = SpatialSoftmax(channels, cfg.keypoints)
            self.image_proj = nn.Linear(2 * cfg.keypoints, d)
        n_tokens = 2 + len(cfg.cameras)
        self.token_type = nn.Parameter(torch.zeros(1, 1, n_tokens, d))
        self.register_buffer(
            "time_pos", sinusoid_1d(cfg.history, d)[None, :, None], persistent=False
        )
        self.encoder = Encoder(cfg.n_layers, d, cfg.n_heads, cfg.ff_dim, cfg.dropout, pre_norm=True)
        layers: list[nn.Module] = []
        width = n_tokens * d
        for _ in range(cfg.head_layers):
            layers += [nn.Linear(width, cfg.head_hidden), nn.ReLU()]
            width = cfg.head_hidden
        self.head = nn.Sequential(*layers)
        K, M, A = cfg.chunk_size, cfg.n_modes, cfg.action_dim
        self.mean_out = nn.Linear(width, K * M * A)
        self.std_out = nn.Linear(width, K * M * A)
        self.logit_out = nn.Linear(width, K * M)
        nn.init.normal_(self.token_type, std=0.02)
        # FiLM starts as the identity (gamma 0 in x * (1 + gamma) + beta), as in FiLM's own
        # recommendation: early training sees the unmodulated features.
        for film in [self.state_film] + ([self.image_film] if cfg.cameras else []):
            nn.init.zeros_(film.weight)
            nn.init.zeros_(film.bias)

    def image_features(self, images: torch.Tensor) -> torch.Tensor:
        """[B, N, 3, H, W] in [0, 1] -> backbone features [B, N, C, h, w]."""
        assert self.backbone is not None
        B, N = images.shape[:2]
        feats = self.backbone(images.flatten(0, 1))
        return feats.view(B, N, *feats.shape[1:])

    def forward(
        self, state: torch.Tensor, language: torch.Tensor, features: torch.Tensor | None
    ) -> MixtureSameFamily:
        """The action distribution over the chunk: batch shape [B, K], event shape [A]."""
        cfg = self.cfg
        B, H, _ = state.shape
        gamma, beta = self.state_film(language).chunk(2, dim=-1)  # [B, d]
        proprio = self.state_proj(state) * (1 + gamma[:, None]) + beta[:, None]
        tokens = [self.language_proj(language)[:, None].expand(B, H, -1), proprio]
        if cfg.cameras:
            if features is None:
                raise ConfigError("this GMM model uses cameras but got no image features")
            N = features.shape[2]
            g, b = self.image_film(language).chunk(2, dim=-1)  # [B, C]
            f = features * (1 + g[:, None, None, :, None, None]) + b[:, None, None, :, None, None]
            kp = self.keypoints(f.flatten(0, 2)).view(B, H, N, -1)
            tokens += list(self.image_proj(kp).unbind(2))
        x = torch.stack(tokens, dim=2) + self.token_type + self.time_pos[:, :H]  # [B, H, n, d]
        n = x.shape[2]
        out = self.encoder(x.flatten(1, 2)).view(B, H, n, -1)
        h = self.head(out[:, -1].flatten(1))  # the tokens of the newest step
        K, M, A = cfg.chunk_size, cfg.n_modes, cfg.action_dim
        means = cfg.mean_scale * torch.tanh(self.mean_out(h)).view(B, K, M, A)
        stds = F.softplus(self.std_out(h)).view(B, K, M, A) + MIN_STD
        logits = self.logit_out(h).view(B, K, M)
        return MixtureSameFamily(Categorical(logits=logits), Independent(Normal(means, stds), 1))

    def loss(
        self,
        state: torch.Tensor,
        language: torch.Tensor,
        features: torch.Tensor | None,
        actions: torch.Tensor,
        is_pad: torch.Tensor,
    ) -> tuple[torch.Tensor, dict[str, float]]:
        dist = self(state, language, features)
        nll = -dist.log_prob(actions)  # [B, K]
        valid = (~is_pad).to(nll.dtype)
        loss = (nll * valid).sum() / valid.sum().clamp(min=1)
        return loss, {"nll": float(loss.detach())}


# -- the SkillModel ------------------------------------------------------------------------
@register_policy("gmm-lora")
class GMMLoRA(AdapterSkills, SkillModel):
    """The transformer-GMM policy with one LoRA adapter and one language embedding per skill."""

    config: GMMConfig
    config_class = GMMConfig
    uses_adapters = True

    def __init__(self, config: GMMConfig) -> None:
        super().__init__()
        self.config = config
        self.net = GMMNet(config)
        self._init_adapters()
        self._descriptions: dict[str, str] = {}
        self._language: dict[str, torch.Tensor] = {}  # skill -> [384], embedded lazily

    # -- properties -----------------------------------------------------------------------
    @property
    def history(self) -> int:  # type: ignore[override]
        return self.config.history

    # -- skills ---------------------------------------------------------------------------
    def _add_skill(self, skill: str, description: str) -> None:
        super()._add_skill(skill, description)
        # Embedded on first use: a library being reopened loads the stored embedding instead.
        self._descriptions[skill] = description or skill.replace("-", " ")

    def _remove_skill(self, skill: str) -> None:
        super()._remove_skill(skill)
        self._descriptions.pop(skill, None)
        self._language.pop(skill, None)

    def language(self, skill: str) -> torch.Tensor:
        """The skill's 384-d description embedding (computed once, then stored)."""
        self._require(skill)
        if skill not in self._language:
            self._language[skill] = sentence_embedding(self._descriptions[skill])
        return self._language[skill]

    # -- training -------------------------------------------------------------------------
    def compute_loss(self, batch: Batch) -> tuple[torch.Tensor, dict[str, float]]:
        skill = batch["skill"]
        self.set_skill(skill)
        state, actions = self.normalized(batch)
        if state.dim() == 2:  # a dataset built with history 1
            state = state[:, None]
        features = batch.get("features")
        if features is None and self.cameras:
            images = batch["images"]
            if images.dim() == 5:
                images = images[:, None]
            B, H = images.shape[:2]
            if not self.backbone_frozen and self.config.image_shift:
                images = random_shift(images.flatten(0, 2), self.config.image_shift).view(
                    images.shape
                )
            with torch.set_grad_enabled(not self.backbone_frozen):
                features = self.image_features(images.flatten(0, 1)).unflatten(0, (B, H))
        elif features is not None and features.dim() == 5:
            features = features[:, None]
        lang = self.language(skill).to(state.device)[None].expand(state.shape[0], -1)
        return self.net.loss(state, lang, features, actions, batch["is_pad"])

    # -- weights --------------------------------------------------------------------------
    def adapter_state_dict(self, skill: str) -> dict[str, torch.Tensor]:
        out = self._adapter_tensors(skill)
        out[LANGUAGE_KEY] = self.language(skill).detach().cpu().contiguous()
        return out

    def load_adapter_state_dict(self, skill: str, state: dict[str, torch.Tensor]) -> None:
        self._require(skill)
        if LANGUAGE_KEY not in state:
            raise ConfigError(f"adapter of '{skill}' lacks its '{LANGUAGE_KEY}' tensor")
        lang = state[LANGUAGE_KEY]
        if tuple(lang.shape) != (LANGUAGE_DIM,):
            raise ConfigError(
                f"adapter of '{skill}': '{LANGUAGE_KEY}' has shape {tuple(lang.shape)}, expected ({LANGUAGE_DIM},)"
            )
        self._language[skill] = lang.detach().float().cpu().clone()
        self._load_adapter_tensors(skill, {k: v for k, v in state.items() if k != LANGUAGE_KEY})

    def parameter_counts(self) -> dict[str, int]:
        return {**super().parameter_counts(), "adapter": self.adapter_parameters() + LANGUAGE_DIM}

    # -- execution ------------------------------------------------------------------------
    def runner(self, skill: str, device: torch.device) -> GMMRunner:
        return GMMRunner(self, skill, self.stats(skill), device)

    def base_runner(self, stats_of: str, device: torch.device, description: str = "") -> GMMRunner:
        # The base conditions on language: no adapter, the task's own description.
        stats = self.stats(stats_of)
        if not description.strip():
            raise ConfigError("GMM-LoRA's base alone needs the task's description to condition on")
        return GMMRunner(self, None, stats, device, language=sentence_embedding(description))

    def action_distribution(
        self,
        skill: str | None,
        state: torch.Tensor,
        features: torch.Tensor | None,
        language: torch.Tensor | None = None,
    ) -> MixtureSameFamily:
        """Normalized state history [B, H, S] (+ features [B, H, N, C, h, w]) -> chunk
        distribution; `skill` None runs the base alone on the `language` embedding."""
        if self.training:
            self.eval()
        self.set_skill(skill)
        if language is None:
            if skill is None:
                raise ConfigError("the base alone needs a language embedding")
            language = self.language(skill)
        lang = language.to(state.device)[None].expand(state.shape[0], -1)
        return self.net(state, lang, features)


class GMMRunner:
    """Executes one skill: normalizes observations with `stats` (the skill's, from the model),
    keeps the last `history` of them, takes one action per step.

    Sampling draws from a generator reseeded on every `reset()`, so an episode's actions depend
    only on its observations (and evaluation results only on the rollout seeds).
    """

    def __init__(
        self,
        model: GMMLoRA,
        skill: str | None,
        stats: NormStats,
        device: torch.device,
        seed: int = 0,
        language: torch.Tensor | None = None,
    ) -> None:
        self.model = model
        self.skill = skill  # None: the base alone, conditioned on `language`
        self.language = language
        self._where = "the base" if skill is None else f"skill '{skill}'"
        self.stats = stats
        self.device = device
        self.seed = seed
        self._states: list[torch.Tensor] = []
        self._features: list[torch.Tensor] = []
        self._generator = torch.Generator(device="cpu")

    def reset(self) -> None:
        self._states, self._features = [], []
        self._generator.manual_seed(self.seed)

    def _window(self, items: list[torch.Tensor], H: int) -> torch.Tensor:
        # Like the dataset: before the episode has H steps, the first frame is repeated.
        pad = [items[0]] * (H - len(items))
        return torch.stack(pad + items[-H:])[None]

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        cfg = self.model.config
        state = state_of(obs, cfg.state_dim, self._where)
        with torch.inference_mode():
            self._states.append(torch.from_numpy(self.stats.normalize_state(state)).to(self.device))
            features = None
            if cfg.cameras:
                images = images_to_tensor(
                    obs, cfg.cameras, cfg.image_size, self.device, where=self._where
                )
                self._features.append(self.model.image_features(images)[0])
                features = self._window(self._features[-cfg.history :], cfg.history)
            self._states = self._states[-cfg.history :]
            dist = self.model.action_distribution(
                self.skill, self._window(self._states, cfg.history), features, self.language
            )
            if cfg.execution == "mode":
                probs = dist.mixture_distribution.probs[0, 0]  # [M]
                action = dist.component_distribution.base_dist.loc[0, 0, int(probs.argmax())]
            else:
                action = self._sample(dist)
        return self.stats.unnormalize_action(action.float().cpu().numpy())

    def _sample(self, dist: MixtureSameFamily) -> torch.Tensor:
        """One draw from the first chunk step's mixture, with this runner's generator."""
        probs = dist.mixture_distribution.probs[0, 0].float().cpu()
        k = int(torch.multinomial(probs, 1, generator=self._generator))
        normal = dist.component_distribution.base_dist
        loc, scale = normal.loc[0, 0, k].float().cpu(), normal.scale[0, 0, k].float().cpu()
        return loc + scale * torch.randn(loc.shape, generator=self._generator)
