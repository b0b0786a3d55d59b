"""Caching what a frozen part of the model computes, so training never computes it twice.

- Image features: with a frozen backbone the features of a frame never change; computing them
  once turns each training step from a CNN forward (and, for the base's projection, a
  backward) per image into a gather from memory. This is the main lever for learning a skill
  with images in minutes.
- Latents: while an ACT-LoRA skill learns, the CVAE encoder is the base's, so each sample's
  (mu, logvar) never changes; caching it takes the encoder (102 tokens at chunk 100) out of
  every step.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import torch

from colada.data.dataset import SkillDataset
from colada.policies.base import SkillModel
from colada.train.trainer import to_device


def _encode_all(
    model: SkillModel,
    ds: SkillDataset,
    batch_size: int,
    encode: Callable[[torch.Tensor], torch.Tensor],
    dtype: torch.dtype,
) -> torch.Tensor:
    """`encode(sample indices)` over all of `ds` in batches, in eval mode without gradients,
    gathered on the CPU as `dtype`."""
    was_training = model.training
    model.eval()
    try:
        with torch.no_grad():
            return torch.cat(
                [
                    encode(torch.arange(i, min(i + batch_size, len(ds)))).to("cpu", dtype)
                    for i in range(0, len(ds), batch_size)
                ]
            )
    finally:
        model.train(was_training)


def cache_features(
    model: SkillModel, datasets: Iterable[SkillDataset], device: torch.device, batch_size: int = 64
) -> int:
    """Fill `dataset.features` for datasets with images; returns the number of frames encoded.

    Features are stored in float16 (half the memory; the rounding is far below the noise of
    demonstrations). Does nothing while the model trains its backbone: call it after
    `model.trainable_parameters(mode)`, which decides that.
    """
    if not model.cameras or not model.backbone_frozen:
        return 0
    encoded = 0
    for ds in datasets:
        if ds.images is None or ds.features is not None:
            continue
        ds.features = _encode_all(
            model,
            ds,
            batch_size,
            lambda idx, ds=ds: model.image_features(ds.frames(idx).to(device)),
            torch.float16,
        )
        ds.images = None  # the raw frames are no longer needed for training
        encoded += len(ds)
    return encoded


def cache_latents(
    model: SkillModel, datasets: Iterable[SkillDataset], device: torch.device, batch_size: int = 256
) -> int:
    """Fill `dataset.latents` (each sample's latent distribution, float32) when the model reads
    them from a part that does not train now (`model.latent_frozen`: call it after
    `model.trainable_parameters(mode)`); returns the number of samples encoded. Computed in eval
    mode (no dropout), as once per sample."""
    if not model.latent_frozen:
        return 0

    encoded = 0
    for ds in datasets:
        if ds.latents is not None:
            continue
        ds.latents = _encode_all(
            model,
            ds,
            batch_size,
            lambda idx, ds=ds: model.encode_latents(to_device(ds.batch(idx), device)),
            torch.float32,
        )
        encoded += len(ds)
    return encoded
