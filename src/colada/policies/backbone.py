"""ResNet-18 image backbone with frozen BatchNorm, shared by all cameras.

ImageNet weights are used only when torchvision already has them in its cache; otherwise the
backbone starts from random initialization. Either way the log says which, and nothing is ever
downloaded (a download would hang on an offline machine).
"""

from __future__ import annotations

import logging
from pathlib import Path

import torch
from torch import nn

from colada.policies.normalize import IMAGENET_MEAN, IMAGENET_STD

log = logging.getLogger(__name__)

FEATURE_CHANNELS = 512  # ResNet-18 layer4


def imagenet_weights_cached() -> bool:
    from torchvision.models import ResNet18_Weights

    url = ResNet18_Weights.IMAGENET1K_V1.url
    cached = Path(torch.hub.get_dir()) / "checkpoints" / Path(url).name
    return cached.is_file()


class ResNetBackbone(nn.Module):
    """uint8-range images [B, 3, H, W] in [0, 1] -> layer4 feature maps [B, 512, H/32, W/32]."""

    def __init__(self, pretrained: bool = True) -> None:
        super().__init__()
        from torchvision.models import ResNet18_Weights, resnet18
        from torchvision.ops import FrozenBatchNorm2d

        net = resnet18(weights=None, norm_layer=FrozenBatchNorm2d)
        self.weights_source = "random"
        if pretrained and imagenet_weights_cached():
            # torchvision's own cached checkpoint, loaded by torchvision (never a user file).
            state = ResNet18_Weights.IMAGENET1K_V1.get_state_dict(progress=False, check_hash=True)
            net.load_state_dict(state)
            self.weights_source = "imagenet"
        log.info("ResNet-18 backbone: %s weights", self.weights_source)
        self.body = nn.Sequential(
            net.conv1, net.bn1, net.relu, net.maxpool, net.layer1, net.layer2, net.layer3, net.layer4
        )
        self.register_buffer("mean", torch.from_numpy(IMAGENET_MEAN).view(1, 3, 1, 1), persistent=False)
        self.register_buffer("std", torch.from_numpy(IMAGENET_STD).view(1, 3, 1, 1), persistent=False)

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        return self.body((images - self.mean) / self.std)

    @staticmethod
    def feature_size(image_size: int) -> int:
        size = image_size
        for _ in range(5):  # conv1 stride 2, maxpool, layers 2-4 stride 2
            size = (size + 1) // 2
        return size
