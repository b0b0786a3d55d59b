"""Caching frozen-backbone image features, so training never runs the CNN twice on a frame.

With a frozen ResNet-18 the features of a frame never change; computing them once turns each
training step from a CNN forward (and, for the base's projection, a backward) per image into
a gather from memory. This is the main lever for learning a skill with images in minutes.
"""

from __future__ import annotations

from collections.abc import Iterable

import torch

from colada.data.dataset import SkillDataset
from colada.policies.base import SkillModel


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
    was_training = model.training
    model.eval()
    encoded = 0
    with torch.no_grad():
        for ds in datasets:
            if ds.images is None or ds.features is not None:
                continue
            chunks = []
            for i in range(0, len(ds), batch_size):
                idx = torch.arange(i, min(i + batch_size, len(ds)))
                feats = model.image_features(ds.frames(idx).to(device))
                chunks.append(feats.to("cpu", torch.float16))
                encoded += len(idx)
            ds.features = torch.cat(chunks)
            ds.images = None  # the raw frames are no longer needed for training
    model.train(was_training)
    return encoded
