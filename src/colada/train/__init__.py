"""One generic training loop, feature caching, checkpoints."""

from colada.train.features import cache_features
from colada.train.trainer import TrainConfig, Trainer, TrainResult, resolve_device

__all__ = ["TrainConfig", "TrainResult", "Trainer", "cache_features", "resolve_device"]
