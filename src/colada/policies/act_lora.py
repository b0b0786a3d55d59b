"""ACT-LoRA (one rank-8 LoRA adapter per skill on a shared ACT) and the fully fine-tuned `act`
baseline, behind the `SkillModel` contract.

Adapters come from peft, injected into our own transformer's named linears (`LORA_TARGETS`):
attention q/k/v/out and feed-forward of the CVAE encoder, the state encoder and the decoder.
Learning a skill trains only that skill's adapter; the base and every other adapter are not in
the optimizer and have requires_grad off, so their tensors - and the other skills' actions -
stay bitwise identical.
"""

from __future__ import annotations

import re
import warnings
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from colada.errors import ConfigError, ShapeMismatchError, UnknownSkillError
from colada.policies.act import ACT, ACTConfig
from colada.policies.base import Batch, SkillModel, check_state_dict, register_policy
from colada.policies.execution import ChunkQueue, TemporalEnsembler
from colada.policies.normalize import NormStats
from colada.policies.transformer import LORA_TARGETS

_BASE_LAYER = ".base_layer"


def adapter_name(skill: str) -> str:
    """peft adapter names must be identifiers; avoid one-letter names (peft reserves some)."""
    return "skill_" + re.sub(r"\W", "_", skill)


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

    # -- properties -----------------------------------------------------------------------
    @property
    def chunk_size(self) -> int:
        return self.config.chunk_size

    @property
    def cameras(self) -> tuple[str, ...]:
        return self.config.cameras

    @property
    def image_size(self) -> int:
        return self.config.image_size

    @property
    def backbone_frozen(self) -> bool:
        return not self.config.train_backbone

    @property
    def backbone_weights(self) -> str:
        return self.net.backbone.weights_source if self.net.backbone is not None else "none"

    def image_features(self, images: torch.Tensor) -> torch.Tensor:
        return self.net.image_features(images)

    def _require(self, skill: str) -> None:
        if skill not in self.skills:
            raise UnknownSkillError(f"skill '{skill}' is not in this model (known: {', '.join(self.skills) or 'none'})")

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
                features = self.image_features(images)
        return self.net.loss(batch["state"], features, batch["actions"], batch["is_pad"])

    def _groups(self, params: list[tuple[str, torch.nn.Parameter]]) -> list[dict[str, Any]]:
        backbone = [p for n, p in params if n.startswith("net.backbone.")]
        main = [p for n, p in params if not n.startswith("net.backbone.")]
        groups = [{"params": main, "group": "main"}]
        if backbone:
            groups.append({"params": backbone, "group": "backbone"})
        return groups

    # -- weights --------------------------------------------------------------------------
    def base_state_dict(self) -> dict[str, torch.Tensor]:
        out = {}
        for k, v in self.net.state_dict().items():
            if ".lora_" in k:
                continue
            out[k.replace(_BASE_LAYER, "")] = v.detach().cpu().contiguous()
        return out

    def load_base_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        expected = self.base_state_dict()
        check_state_dict(expected, state, "base weights")
        current = {k.replace(_BASE_LAYER, ""): k for k in self.net.state_dict() if ".lora_" not in k}
        remapped = {current[k]: v for k, v in state.items()}
        missing, unexpected = self.net.load_state_dict(remapped, strict=False)
        if unexpected or [m for m in missing if ".lora_" not in m]:
            raise ConfigError(f"base weights do not fit the model (missing {missing[:3]}, unexpected {unexpected[:3]})")

    # -- execution ------------------------------------------------------------------------
    def runner(self, skill: str, stats: NormStats, device: torch.device) -> ACTRunner:
        self._require(skill)
        return ACTRunner(self, skill, stats, device)

    def predict_chunk(self, skill: str, state: torch.Tensor, images: torch.Tensor | None) -> torch.Tensor:
        """Normalized state [B, S] (+ images [B, N, 3, H, W] in [0, 1]) -> normalized chunk."""
        if self.training:
            self.eval()
        self.set_skill(skill)
        features = self.image_features(images) if images is not None else None
        return self.net(state, features)[0]


@register_policy("act-lora")
class ACTLoRA(_ACTFamily):
    """ACT with one LoRA adapter per skill."""

    uses_adapters = True

    def __init__(self, config: ACTConfig) -> None:
        super().__init__(config)
        self._layers_cache: list[Any] | None = None

    def add_skill(self, skill: str, description: str = "") -> None:
        from peft import LoraConfig, inject_adapter_in_model

        if skill in self.skills:
            raise ConfigError(f"skill '{skill}' already has an adapter")
        name = adapter_name(skill)
        if any(adapter_name(s) == name for s in self.skills):
            raise ConfigError(f"skill '{skill}' collides with an existing skill's adapter name '{name}'")
        cfg = LoraConfig(
            r=self.config.lora_rank,
            lora_alpha=self.config.lora_alpha,
            lora_dropout=self.config.lora_dropout,
            target_modules=list(LORA_TARGETS),
        )
        grad_state = {n: p.requires_grad for n, p in self.net.named_parameters()}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            inject_adapter_in_model(cfg, self.net, adapter_name=name)
        # peft freezes what it wraps; restore our own choice for pre-existing parameters.
        for n, p in self.net.named_parameters():
            key = n.replace(_BASE_LAYER, "")
            if n in grad_state:
                p.requires_grad_(grad_state[n])
            elif key in grad_state:
                p.requires_grad_(grad_state[key])
        self.skills.append(skill)
        self._active = None
        self._layers_cache = None

    def remove_skill(self, skill: str) -> None:
        from peft.tuners.lora import LoraLayer

        self._require(skill)
        name = adapter_name(skill)
        for module in self.net.modules():
            if isinstance(module, LoraLayer) and name in module.lora_A:
                module.delete_adapter(name)
        self.skills.remove(skill)
        self._active = None

    def set_skill(self, skill: str) -> None:
        if skill == self._active:
            return
        self._require(skill)
        name = adapter_name(skill)
        # peft's set_adapter also walks every adapter's modules to toggle requires_grad (~0.7 ms
        # per adapter per switch); only the optimizer's parameters ever change, so routing is all
        # we need: set the active adapter that peft's forward reads.
        for module in self._lora_layers():
            if hasattr(module, "_active_adapter"):
                module._active_adapter = [name]
            else:  # a peft without the attribute: take the public, slower path
                module.set_adapter(name)
        self._active = skill

    def _lora_layers(self) -> list[Any]:
        if self._layers_cache is None:
            from peft.tuners.lora import LoraLayer

            self._layers_cache = [m for m in self.net.modules() if isinstance(m, LoraLayer)]
        return self._layers_cache

    def _lora_params(self, skill: str | None) -> list[tuple[str, torch.nn.Parameter]]:
        names = None if skill is None else {adapter_name(skill)}
        out = []
        for n, p in self.named_parameters():
            if ".lora_A." in n or ".lora_B." in n:
                if names is None or n.split(".")[-2] in names:
                    out.append((n, p))
        return out

    def trainable_parameters(self, mode: str, skill: str | None = None) -> list[dict[str, Any]]:
        self.requires_grad_(False)
        if mode == "pretrain":
            chosen = [
                (n, p) for n, p in self.named_parameters()
                if not n.startswith("net.backbone.") or self.config.train_backbone
            ]
        elif mode == "learn":
            if skill is None:
                raise ConfigError("learning needs the skill whose adapter to train")
            self._require(skill)
            chosen = self._lora_params(skill)
        else:
            raise ConfigError(f"unknown training mode '{mode}'")
        for _, p in chosen:
            p.requires_grad_(True)
        return self._groups(chosen)

    def adapter_state_dict(self, skill: str) -> dict[str, torch.Tensor]:
        self._require(skill)
        name = adapter_name(skill)
        out = {}
        for k, v in self.net.state_dict().items():
            if f".{name}." in k and ".lora_" in k:
                out[k.replace(f".{name}.", ".")] = v.detach().cpu().contiguous()
        return out

    def load_adapter_state_dict(self, skill: str, state: dict[str, torch.Tensor]) -> None:
        self._require(skill)
        name = adapter_name(skill)
        expected = self.adapter_state_dict(skill)
        check_state_dict(expected, state, f"adapter of '{skill}'")
        remapped = {}
        for k, v in state.items():
            head, _, tail = k.rpartition(".")  # "...lora_A" + "weight"
            remapped[f"{head}.{name}.{tail}"] = v
        _, unexpected = self.net.load_state_dict(remapped, strict=False)
        if unexpected:
            raise ConfigError(f"adapter of '{skill}' has unexpected tensors {unexpected[:3]}")

    def parameter_counts(self) -> dict[str, int]:
        counts = super().parameter_counts()
        if self.skills:
            counts["adapter"] = sum(v.numel() for v in self.adapter_state_dict(self.skills[0]).values())
        else:
            c = self.config
            layers = c.n_vae_layers + c.n_encoder_layers
            per_enc = 4 * c.lora_rank * 2 * c.d_model + 2 * c.lora_rank * (c.d_model + c.ff_dim)
            per_dec = 8 * c.lora_rank * 2 * c.d_model + 2 * c.lora_rank * (c.d_model + c.ff_dim)
            counts["adapter"] = layers * per_enc + c.n_decoder_layers * per_dec
        return counts


@register_policy("act")
class ACTFull(_ACTFamily):
    """The `act` baseline: no adapters; every new skill fine-tunes all weights (so it forgets)."""

    uses_adapters = False

    def add_skill(self, skill: str, description: str = "") -> None:
        if skill in self.skills:
            raise ConfigError(f"skill '{skill}' already exists")
        self.skills.append(skill)

    def remove_skill(self, skill: str) -> None:
        self._require(skill)
        self.skills.remove(skill)

    def set_skill(self, skill: str) -> None:
        self._require(skill)
        self._active = skill

    def trainable_parameters(self, mode: str, skill: str | None = None) -> list[dict[str, Any]]:
        if mode not in ("pretrain", "learn"):
            raise ConfigError(f"unknown training mode '{mode}'")
        self.requires_grad_(False)
        chosen = [
            (n, p) for n, p in self.named_parameters()
            if not n.startswith("net.backbone.") or self.config.train_backbone
        ]
        for _, p in chosen:
            p.requires_grad_(True)
        return self._groups(chosen)

    def adapter_state_dict(self, skill: str) -> dict[str, torch.Tensor]:
        self._require(skill)
        return {}

    def load_adapter_state_dict(self, skill: str, state: dict[str, torch.Tensor]) -> None:
        self._require(skill)
        if state:
            raise ConfigError(f"the act baseline has no adapters, but skill '{skill}' came with {len(state)} tensors")


class ACTRunner:
    """Executes one skill: normalizes observations, predicts chunks, ensembles or queues them."""

    def __init__(self, model: _ACTFamily, skill: str, stats: NormStats, device: torch.device) -> None:
        self.model = model
        self.skill = skill
        self.stats = stats
        self.device = device
        cfg = model.config
        self._ensembler = TemporalEnsembler(cfg.chunk_size, cfg.ensemble_m) if cfg.execution == "ensemble" else None
        self._queue = ChunkQueue(cfg.action_steps) if cfg.execution == "chunk" else None

    def reset(self) -> None:
        if self._ensembler is not None:
            self._ensembler.reset()
        if self._queue is not None:
            self._queue.reset()

    def _chunk(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        cfg = self.model.config
        state = np.asarray(obs.get("state"), dtype=np.float32)
        if state.shape != (cfg.state_dim,):
            raise ShapeMismatchError(f"skill '{self.skill}': obs['state'] has shape {state.shape}, expected ({cfg.state_dim},)")
        s = torch.from_numpy(self.stats.normalize_state(state))[None].to(self.device)
        images = None
        if cfg.cameras:
            images = images_to_tensor(obs, cfg.cameras, cfg.image_size, self.device, where=f"skill '{self.skill}'")
        with torch.inference_mode():
            chunk = self.model.predict_chunk(self.skill, s, images)[0].float().cpu().numpy()
        return self.stats.unnormalize_action(chunk)

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        if self._ensembler is not None:
            return self._ensembler.update(self._chunk(obs))
        assert self._queue is not None
        if self._queue.needs_chunk:
            self._queue.push(self._chunk(obs))
        return self._queue.pop()


def images_to_tensor(
    obs: dict[str, np.ndarray], cameras: tuple[str, ...], size: int, device: torch.device, where: str
) -> torch.Tensor:
    """uint8 [H, W, 3] per camera -> float [1, N, 3, size, size] in [0, 1]."""
    frames = []
    for cam in cameras:
        key = f"{cam}_rgb"
        if key not in obs:
            raise ShapeMismatchError(f"{where}: observation lacks '{key}' (cameras: {', '.join(cameras)})")
        img = np.asarray(obs[key])
        if img.ndim != 3 or img.shape[-1] != 3 or img.dtype != np.uint8:
            raise ShapeMismatchError(f"{where}: obs['{key}'] must be uint8 [H, W, 3], got {img.dtype} {img.shape}")
        frames.append(torch.from_numpy(np.ascontiguousarray(img)).permute(2, 0, 1))
    x = torch.stack(frames)[None].to(device=device, dtype=torch.float32) / 255.0
    if x.shape[-1] != size or x.shape[-2] != size:
        x = F.interpolate(x.flatten(0, 1), size=(size, size), mode="bilinear", align_corners=False).view(
            1, len(cameras), 3, size, size
        )
    return x
