"""One generic training loop, caching of frozen parts' outputs, checkpoints."""

from colada.train.features import cache_features, cache_latents
from colada.train.trainer import TrainConfig, Trainer, TrainResult, resolve_device

__all__ = [
    "TrainConfig",
    "TrainResult",
    "Trainer",
    "cache_features",
    "cache_latents",
    "resolve_device",
]
