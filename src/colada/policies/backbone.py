"""Image backbones shared by all cameras, and spatial-softmax keypoints.

- `resnet18`: ResNet-18 with frozen BatchNorm (ACT's and the paper's). ImageNet weights are used
  only when torchvision already has them in its cache; otherwise it starts from random
  initialization. Either way the log says which, and nothing is ever downloaded (a download
  would hang on an offline machine).
- `conv`: a three-layer CNN trained from scratch with the base during pretraining, then frozen
  with it, so a new skill's adapter learns on cached features. It exists because no ImageNet
  weights can be fetched offline and a ResNet-18 trained from scratch costs ~6x more per image
  on two cores (`python benchmarks/bench_vision.py --encoders`); docs/vision.md has the figures.

`BACKBONES` maps a name to its class; each has `channels` (feature-map channels),
`feature_size(image_size)` and `weights_source` ("imagenet", "random", or "trained" once the
base it belongs to was pretrained with it).
"""

from __future__ import annotations

import logging
from pathlib import Path

import torch
import torch.nn.functional as F
from torch import nn

from colada.errors import ConfigError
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

    channels = FEATURE_CHANNELS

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
            net.conv1,
            net.bn1,
            net.relu,
            net.maxpool,
            net.layer1,
            net.layer2,
            net.layer3,
            net.layer4,
        )
        self.register_buffer(
            "mean", torch.from_numpy(IMAGENET_MEAN).view(1, 3, 1, 1), persistent=False
        )
        self.register_buffer(
            "std", torch.from_numpy(IMAGENET_STD).view(1, 3, 1, 1), persistent=False
        )

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        return self.body((images - self.mean) / self.std)

    @staticmethod
    def feature_size(image_size: int) -> int:
        size = image_size
        for _ in range(5):  # conv1 stride 2, maxpool, layers 2-4 stride 2
            size = (size + 1) // 2
        return size


class ConvBackbone(nn.Module):
    """Images [B, 3, H, W] in [0, 1] -> feature maps [B, 32, H/4, W/4] (a 5x5 stride-2 conv, a
    3x3 stride-2 conv and a 3x3 conv, ReLU after each).

    No normalization layer: GroupNorm made a training step 1.5x slower on two cores, and three
    layers train stably without one. Two stride-2 layers keep a 16 x 16 map at 64 px, fine
    enough for spatial-softmax keypoints to place a slice of cheese within a centimetre.
    """

    channels = 32

    def __init__(self, pretrained: bool = False) -> None:
        super().__init__()
        self.weights_source = "random"
        self.body = nn.Sequential(
            nn.Conv2d(3, 16, 5, stride=2, padding=2),
            nn.ReLU(),
            nn.Conv2d(16, 32, 3, stride=2, padding=1),
            nn.ReLU(),
            nn.Conv2d(32, self.channels, 3, padding=1),
            nn.ReLU(),
        )

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        return self.body((images - 0.5) * 4.0)

    @staticmethod
    def feature_size(image_size: int) -> int:
        size = image_size
        for _ in range(2):
            size = (size + 1) // 2
        return size


BACKBONES: dict[str, type[nn.Module]] = {"resnet18": ResNetBackbone, "conv": ConvBackbone}


def check_backbone(name: str) -> None:
    if name not in BACKBONES:
        raise ConfigError(f"unknown image backbone '{name}' (known: {', '.join(BACKBONES)})")


def make_backbone(name: str, pretrained: bool) -> ResNetBackbone | ConvBackbone:
    """The backbone called `name` (see `BACKBONES`)."""
    check_backbone(name)
    return BACKBONES[name](pretrained=pretrained)  # type: ignore[return-value]


class SpatialSoftmax(nn.Module):
    """[B, C, h, w] -> [B, 2K]: expected (x, y) in [-1, 1] of K learned keypoint heat maps
    (Levine et al. 2016; robomimic's and diffusion_policy's image encoders end the same way)."""

    def __init__(self, channels: int, keypoints: int) -> None:
        super().__init__()
        self.conv = nn.Conv2d(channels, keypoints, kernel_size=1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        _, _, h, w = x.shape
        attn = F.softmax(self.conv(x).flatten(2), dim=-1)  # [B, K, h*w]
        ys, xs = torch.meshgrid(
            torch.linspace(-1, 1, h, device=x.device),
            torch.linspace(-1, 1, w, device=x.device),
            indexing="ij",
        )
        grid = torch.stack([xs.flatten(), ys.flatten()], dim=-1).to(attn.dtype)  # [h*w, 2]
        return (attn @ grid).flatten(1)


def random_shift(
    images: torch.Tensor, pad: int, generator: torch.Generator | None = None
) -> torch.Tensor:
    """Each picture of [B, 3, H, W] moved by up to `pad` pixels in x and y (edges replicated):
    DrQ's augmentation (Kostrikov et al. 2021), which keeps a CNN trained from scratch on few
    demonstrations from keying on exact pixel positions."""
    if pad <= 0:
        return images
    B, _, H, W = images.shape
    padded = F.pad(images, (pad, pad, pad, pad), mode="replicate")
    shift = torch.randint(0, 2 * pad + 1, (B, 2), device=images.device, generator=generator)
    rows = torch.arange(H, device=images.device)[None, :] + shift[:, :1]  # [B, H]
    cols = torch.arange(W, device=images.device)[None, :] + shift[:, 1:]  # [B, W]
    b = torch.arange(B, device=images.device)[:, None, None]
    return padded.permute(0, 2, 3, 1)[b, rows[:, :, None], cols[:, None, :]].permute(0, 3, 1, 2)
