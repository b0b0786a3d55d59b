"""ACT-LoRA (one rank-8 LoRA adapter per skill on a shared ACT) and the fully fine-tuned `act`
baseline, behind the `SkillModel` contract.

Adapters (`colada.policies.lora`) sit on our transformer's named linears (`LORA_TARGETS`):
attention q/k/v/out and feed-forward of the CVAE encoder, the state encoder and the decoder.
Learning a skill trains only that skill's adapter (on the state encoder and decoder; see
`ACTLoRA`); the base and every other adapter are not in the optimizer and have requires_grad
off, so their tensors - and the other skills' actions - stay bitwise identical. Each skill's
normalization stats are registered with it (`add_skill`) and applied here, in `compute_loss`
and in `ACTRunner`.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
import torch

from colada.errors import ConfigError
from colada.policies.act import ACT, ACTConfig
from colada.policies.backbone import random_shift
from colada.policies.base import Batch, SkillModel, register_policy
from colada.policies.execution import ChunkQueue, TemporalEnsembler
from colada.policies.lora import AdapterSkills, base_tensors, load_base_tensors, param_groups, stamp
from colada.policies.normalize import NormStats
from colada.policies.observation import images_to_tensor, state_of


class _ACTFamily(SkillModel):
    """What ACT-LoRA and ACT share: the network, image features, the runner."""

    config: ACTConfig
    config_class = ACTConfig

    def __init__(self, config: ACTConfig) -> None:
        super().__init__()
        self.config = config
        self.net = ACT(config)
        self.skills: list[str] = []
        self._active: str | None = None

    # -- training -------------------------------------------------------------------------
    def compute_loss(self, batch: Batch) -> tuple[torch.Tensor, dict[str, float]]:
        self.set_skill(batch["skill"])
        features = batch.get("features")
        if features is None and self.cameras:
            images = batch["images"]
            if self.backbone_frozen:
                with torch.no_grad():
                    features = self.image_features(images)
            else:
                if self.config.image_shift:
                    images = random_shift(images.flatten(0, 1), self.config.image_shift).view(
                        images.shape
                    )
                features = self.image_features(images)
        state, actions = self.normalized(batch)
        return self.net.loss(state, features, actions, batch["is_pad"], batch.get("latent"))

    # The CVAE encoder's parameters: it reads the action chunk in training, never at inference.
    _CVAE = ("vae_encoder.", "cls_embed", "vae_state_proj.", "vae_action_proj.", "latent_proj.")

    @property
    def latent_frozen(self) -> bool:
        """True when no CVAE-encoder weight trains now (after `trainable_parameters(mode)`: an
        ACT-LoRA skill learns with the base's encoder), so each sample's latent distribution
        can be computed once (`encode_latents`) and cached."""
        return not any(
            p.requires_grad for n, p in self.net.named_parameters() if n.startswith(self._CVAE)
        )

    def encode_latents(self, batch: Batch) -> torch.Tensor:
        """(mu, logvar) [B, 2 * latent_dim] of a batch's action chunks, as training reads them
        (`batch["latent"]`), from the CVAE encoder through the batch's skill."""
        self.set_skill(batch["skill"])
        state, actions = self.normalized(batch)
        return torch.cat(self.net.encode_latent(state, actions, batch["is_pad"]), dim=-1)

    # -- weights --------------------------------------------------------------------------
    def base_state_dict(self) -> dict[str, torch.Tensor]:
        return base_tensors(self.net)

    def load_base_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        load_base_tensors(self.net, state)

    # -- execution ------------------------------------------------------------------------
    def runner(self, skill: str, device: torch.device) -> ACTRunner:
        return ACTRunner(self, skill, self.stats(skill), device)

    def base_runner(self, stats_of: str, device: torch.device, description: str = "") -> ACTRunner:
        # ACT reads no language: the base alone is the network with every adapter off (for the
        # `act` baseline, which has none, the network as it is).
        return ACTRunner(self, None, self.stats(stats_of), device)

    def predict_chunk(
        self, skill: str | None, state: torch.Tensor, images: torch.Tensor | None
    ) -> torch.Tensor:
        """Normalized state [B, S] (+ images [B, N, 3, H, W] in [0, 1]) -> normalized chunk;
        `skill` None runs the base alone."""
        if self.training:
            self.eval()
        self.set_skill(skill)
        features = self.image_features(images) if images is not None else None
        return self.net(state, features)[0]


@register_policy("act-lora")
class ACTLoRA(AdapterSkills, _ACTFamily):
    """ACT with one LoRA adapter per skill on every attention and feed-forward linear.

    Pretraining trains every adapter, the CVAE encoder's included. A skill learned later trains
    its adapter on the state encoder and the decoder only: its CVAE-encoder adapter stays at its
    start (B = 0, the base's encoder), so each sample's latent is computed once and cached
    (`latent_frozen`) instead of running the encoder forward and backward every step. In the
    kitchen libraries the CVAE's posterior has collapsed to the prior (KL 1e-4 to 2e-3 nats per
    sample on new demonstrations before learning, 2e-7 to 4e-7 after learning add-tomato and
    spread-butter through an adapted encoder), so that encoder gave learning nothing but cost: it
    reads 102 of a step's ~200 tokens at chunk 100 (docs/performance.md).
    """

    uses_adapters = True
    learn_frozen = ("vae_encoder.",)

    def __init__(self, config: ACTConfig) -> None:
        super().__init__(config)
        self._init_adapters()

    def adapter_state_dict(self, skill: str) -> dict[str, torch.Tensor]:
        return self._adapter_tensors(skill)

    def load_adapter_state_dict(self, skill: str, state: dict[str, torch.Tensor]) -> None:
        self._require(skill)
        self._load_adapter_tensors(skill, state)

    def parameter_counts(self) -> dict[str, int]:
        return {**super().parameter_counts(), "adapter": self.adapter_parameters()}


@register_policy("act")
class ACTFull(_ACTFamily):
    """The `act` baseline: no adapters; every new skill fine-tunes all weights (so it forgets)."""

    uses_adapters = False

    def _add_skill(self, skill: str, description: str) -> None:
        self.skills.append(skill)

    def _remove_skill(self, skill: str) -> None:
        self.skills.remove(skill)

    def set_skill(self, skill: str | None) -> None:
        if skill is not None:
            self._require(skill)
        self._active = skill

    def trainable_parameters(self, mode: str, skill: str | None = None) -> list[dict[str, Any]]:
        if mode not in ("pretrain", "learn"):
            raise ConfigError(f"unknown training mode '{mode}'")
        self.requires_grad_(False)
        chosen = [
            (n, p)
            for n, p in self.named_parameters()
            if not n.startswith("net.backbone.") or self.config.train_backbone
        ]
        for _, p in chosen:
            p.requires_grad_(True)
        return param_groups(chosen)

    def adapter_state_dict(self, skill: str) -> dict[str, torch.Tensor]:
        self._require(skill)
        return {}

    def load_adapter_state_dict(self, skill: str, state: dict[str, torch.Tensor]) -> None:
        self._require(skill)
        if state:
            raise ConfigError(
                f"the act baseline has no adapters, but skill '{skill}' came with {len(state)} tensors"
            )


class ACTRunner:
    """Executes one skill (None: the base alone): normalizes observations with `stats` (the
    skill's, from the model), predicts chunks, ensembles or queues them."""

    def __init__(
        self, model: _ACTFamily, skill: str | None, stats: NormStats, device: torch.device
    ) -> None:
        self.model = model
        self.skill = skill
        self._where = "the base" if skill is None else f"skill '{skill}'"
        self.stats = stats
        self.device = device
        cfg = model.config
        self._ensembler = (
            TemporalEnsembler(cfg.chunk_size, cfg.ensemble_m)
            if cfg.execution == "ensemble"
            else None
        )
        self._queue = ChunkQueue(cfg.action_steps) if cfg.execution == "chunk" else None
        self._frozen: torch.jit.ScriptModule | None = None
        self._one_thread = sum(p.numel() for p in model.parameters()) < ONE_THREAD_BELOW

    def reset(self) -> None:
        if self._ensembler is not None:
            self._ensembler.reset()
        if self._queue is not None:
            self._queue.reset()
        self._frozen = None  # looked up again at the first step: the weights may have changed

    def predict_chunk(self, state: torch.Tensor, images: torch.Tensor | None) -> torch.Tensor:
        """The normalized chunk [1, K, A] for a normalized state [1, S] (and images [1, N, 3, H, W]
        in [0, 1]), as `act` computes it: on the CPU through this skill's network traced and frozen
        (merged adapter and decoder prefix as constants), elsewhere eagerly.

        At the cpu preset a control step is mostly Python: eager 1.5 ms, frozen 0.5 ms on one
        core (benchmarks/bench_act.py). torch.jit.trace is deprecated in favour of torch.compile
        and torch.export, but here compiling took 141 s and gained nothing; the frozen graph is
        checked against the eager network in tests/policies/test_fast_paths.py.
        """
        if self.device.type != "cpu":
            return self.model.predict_chunk(self.skill, state, images)
        if self._frozen is None:
            self._frozen = _frozen_network(self.model, self.skill, state, images)
        with one_thread(self._one_thread):
            return self._frozen(state) if images is None else self._frozen(state, images)

    def _chunk(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        cfg = self.model.config
        state = state_of(obs, cfg.state_dim, self._where)
        s = torch.from_numpy(self.stats.normalize_state(state))[None].to(self.device)
        images = None
        if cfg.cameras:
            images = images_to_tensor(
                obs, cfg.cameras, cfg.image_size, self.device, where=self._where
            )
        with torch.inference_mode():
            chunk = self.predict_chunk(s, images)[0].float().cpu().numpy()
        return self.stats.unnormalize_action(chunk)

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        if self._ensembler is not None:
            return self._ensembler.update(self._chunk(obs))
        assert self._queue is not None
        if self._queue.needs_chunk:
            self._queue.push(self._chunk(obs))
        return self._queue.pop()


FROZEN_KEPT = 4  # frozen networks kept per model (the most recently made)

# A network this small predicts its chunk on one intra-op thread: its ~100 tiny ops gain nothing
# from a second thread and pay for waking it every op. The cpu preset's act() on two threads:
# 1.64 ms before, 0.78 ms with this (benchmarks/bench_act.py --presets cpu, quiet machine). The
# frozen chunk network alone, one thread vs two (quiet): cpu preset 0.38 vs 0.50-0.64 ms, with
# two 64 px conv cameras (0.4M parameters too) 1.08 vs 1.48 ms; libero's state-only network
# (11M) 13.3 vs 9.7 ms, so it keeps its threads.
ONE_THREAD_BELOW = 2_000_000


@contextmanager
def one_thread(on: bool) -> Iterator[None]:
    """Run the block on one intra-op thread (when `on`), then restore the caller's count."""
    if not on or torch.get_num_threads() == 1:
        yield
        return
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(n)


class _Predict(torch.nn.Module):
    """A model's chunk prediction as a module, for tracing (the skill is set before)."""

    def __init__(self, model: _ACTFamily) -> None:
        super().__init__()
        self.model = model

    def forward(self, state: torch.Tensor, images: torch.Tensor | None = None) -> torch.Tensor:
        features = self.model.image_features(images) if images is not None else None
        return self.model.net(state, features)[0]


def _frozen_network(
    model: _ACTFamily, skill: str | None, state: torch.Tensor, images: torch.Tensor | None
) -> torch.jit.ScriptModule:
    """`skill`'s chunk prediction traced and frozen, kept on the model per skill and input shape
    until a weight changes (tracing costs ~0.4 s; runners come and go every episode)."""
    current = stamp(*model.parameters())
    key = (skill, tuple(state.shape), None if images is None else tuple(images.shape))
    cache = model.__dict__.setdefault("_frozen_networks", {})
    hit = cache.get(key)
    if hit is not None and hit[0] == current:
        return hit[1]
    model.eval()
    model.set_skill(skill)
    args = (state,) if images is None else (state, images)
    with torch.no_grad(), warnings.catch_warnings():
        warnings.simplefilter("ignore", torch.jit.TracerWarning)
        warnings.simplefilter(
            "ignore", FutureWarning
        )  # jit's deprecation: see ACTRunner.predict_chunk
        frozen = torch.jit.freeze(torch.jit.trace(_Predict(model), args, check_trace=False).eval())
    cache[key] = (current, frozen)
    while len(cache) > FROZEN_KEPT:  # each holds a copy of the weights
        del cache[next(iter(cache))]
    return frozen
