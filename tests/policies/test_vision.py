"""The camera path with a backbone that learns to see: trained with the base in pretraining,
frozen (and its features cached) while a new skill's adapter learns, for ACT-LoRA and GMM-LoRA."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from colada.errors import ConfigError
from colada.policies.act import ACTConfig
from colada.policies.backbone import ConvBackbone, SpatialSoftmax, make_backbone
from colada.skills import SkillLibrary
from colada.skills.build import policy_spec
from colada.train import TrainConfig
from colada.train.features import cache_features

FAST = TrainConfig(steps=30, batch_size=8, lr=1e-3, lr_backbone=1e-3)
CAMS = ("front",)
GMM_TINY = dict(
    d_model=32,
    n_heads=2,
    ff_dim=64,
    n_layers=1,
    head_hidden=32,
    chunk_size=3,
    history=2,
    image_size=32,
    keypoints=8,
)
CONV = dict(backbone="conv", train_backbone=True, image_shift=2)


@pytest.fixture
def conv_spec(spec):
    """A tiny spec seeing through the conv backbone: conftest's tiny ACT, or a tiny GMM-LoRA."""

    def make(kind: str = "act-lora", **kw):
        if kind == "gmm-lora":
            return policy_spec("gmm-lora", "cpu", 6, 3, cameras=CAMS, **{**CONV, **GMM_TINY, **kw})
        return spec(kind, cameras=CAMS, **{"keypoints": 8, **CONV, **kw})

    return make


def backbone_tensors(lib: SkillLibrary) -> dict[str, torch.Tensor]:
    return {k: v.clone() for k, v in lib.model.net.backbone.state_dict().items()}


def test_random_shift_moves_each_picture_within_its_padding() -> None:
    import torch.nn.functional as F

    from colada.policies.backbone import random_shift

    x = torch.rand(6, 3, 8, 8)
    assert torch.equal(random_shift(x, 0), x)
    y = random_shift(x, 2, torch.Generator().manual_seed(0))
    padded = F.pad(x, (2, 2, 2, 2), mode="replicate")
    offsets = set()
    for b in range(6):
        hits = [
            (i, j)
            for i in range(5)
            for j in range(5)
            if torch.equal(y[b], padded[b, :, i : i + 8, j : j + 8])
        ]
        assert hits, "each output is a window of its own padded picture"
        offsets.add(hits[0])
    assert len(offsets) > 1  # and the windows differ between pictures


def test_conv_backbone_shapes_and_keypoints() -> None:
    net = ConvBackbone()
    maps = net(torch.rand(2, 3, 64, 64))
    assert (
        maps.shape
        == (2, ConvBackbone.channels, 16, 16)
        == (2, 32, ConvBackbone.feature_size(64), 16)
    )
    # A keypoint lands where its heat map peaks: one bright pixel in the right half, low row.
    kp = SpatialSoftmax(1, 1)
    with torch.no_grad():
        kp.conv.weight.fill_(50.0)
        kp.conv.bias.zero_()
    x = torch.zeros(1, 1, 9, 9)
    x[0, 0, 6, 8] = 1.0
    ((kx, ky),) = kp(x).view(1, 2).tolist()
    assert kx > 0.9 and 0.4 < ky < 0.6
    with pytest.raises(ConfigError, match="unknown image backbone 'vit'"):
        make_backbone("vit", pretrained=False)
    with pytest.raises(ConfigError, match="unknown image backbone"):
        ACTConfig(state_dim=2, action_dim=2, backbone="vit")


@pytest.mark.parametrize("kind", ["act-lora", "gmm-lora"])
def test_backbone_learns_in_pretraining_and_is_frozen_while_a_skill_learns(
    tmp_path, episodes, conv_spec, kind
) -> None:
    spec = conv_spec(kind)
    assert spec.recipe == "cpu-vision"
    lib = SkillLibrary.create(tmp_path / "lib", spec, device="cpu")
    at_init = backbone_tensors(lib)
    lib.pretrain(
        {
            "reach": ("reach", episodes(0.0, cameras=CAMS)),
            "push": ("push", episodes(1.0, seed=1, cameras=CAMS)),
        },
        train=FAST,
        progress=False,
        source={"suite": "test"},
    )
    trained = backbone_tensors(lib)
    assert any(not torch.equal(trained[k], at_init[k]) for k in trained)  # it learned with the base

    manifest = json.loads((lib.root / "manifest.json").read_text())
    assert manifest["base"]["backbone"] == "random, trained in pretraining"
    assert manifest["base"]["pretraining"] == {"seed": 0, "steps": 30, "suite": "test"}

    base_before = {k: v.clone() for k, v in lib.model.base_state_dict().items()}
    result = lib.learn(
        "close", "close the door", episodes(-1.0, seed=2, cameras=CAMS), train=FAST, progress=False
    )
    assert result.steps == 30
    learned = lib.model.adapter_state_dict("close")
    assert any("lora_B" in k for k in learned)
    assert any(
        float(v.abs().sum()) > 0 for k, v in learned.items() if "lora_B" in k
    )  # B starts at zero
    assert all(torch.equal(v, base_before[k]) for k, v in lib.model.base_state_dict().items())
    assert all(torch.equal(v, trained[k]) for k, v in backbone_tensors(lib).items())


def test_features_are_cached_only_while_the_backbone_is_frozen(conv_spec, episodes) -> None:
    from colada.data.dataset import SkillDataset
    from colada.policies.base import policy_class
    from colada.policies.normalize import NormStats

    s = conv_spec("act-lora")
    model = policy_class(s.kind)(s.config)
    eps = episodes(0.0, cameras=CAMS)
    model.add_skill(
        "reach", "", NormStats.from_arrays([e.obs["state"] for e in eps], [e.actions for e in eps])
    )

    def dataset() -> SkillDataset:
        return SkillDataset("reach", eps, model.chunk_size, cameras=CAMS, image_size=32)

    model.trainable_parameters("pretrain")
    assert not model.backbone_frozen
    assert cache_features(model, [dataset()], torch.device("cpu")) == 0
    model.trainable_parameters("learn", "reach")
    assert model.backbone_frozen
    ds = dataset()
    assert cache_features(model, [ds], torch.device("cpu")) == len(ds)
    assert ds.features is not None and ds.features.dtype == torch.float16
    assert ds.features.shape[1:] == (1, ConvBackbone.channels, 8, 8)


@pytest.fixture
def seeing_library(tmp_path, conv_spec):
    from colada.data.episodes import Episode

    rng = np.random.default_rng(0)
    eps = []
    for _ in range(6):
        T = 30
        target = np.tanh(np.cumsum(rng.normal(scale=0.3, size=T)))[:, None].astype(np.float32)
        img = np.zeros((T, 32, 32, 3), np.uint8)
        img[..., 0] = ((target[:, :, None] + 1) * 120).astype(np.uint8)  # brightness = the action
        eps.append(
            Episode(
                obs={"state": np.zeros((T, 2), np.float32), "front_rgb": img},
                actions=target,
                seed=0,
            )
        )
    spec = conv_spec("act-lora", state_dim=2, action_dim=1, chunk_size=1, image_shift=0)
    lib = SkillLibrary.create(tmp_path / "lib", spec, device="cpu")
    lib.pretrain(
        {"look": ("look", eps)},
        train=TrainConfig(steps=150, batch_size=16, lr=1e-3, lr_backbone=1e-3),
        progress=False,
    )
    return lib, eps


def test_the_policy_reads_what_only_its_camera_shows(seeing_library) -> None:
    """The state says nothing (zeros); the action is written in the picture's red channel. A
    policy that learned to see follows it; shown a picture of another brightness, it changes."""
    lib, eps = seeing_library
    policy = lib.policy("look")
    err = []
    for ep in eps[:3]:
        policy.reset()
        for t in range(0, len(ep.actions), 3):
            obs = {"state": ep.obs["state"][t], "front_rgb": ep.obs["front_rgb"][t]}
            err.append(abs(float(policy.act(obs)[0]) - float(ep.actions[t, 0])))
    spread = float(np.std(np.concatenate([e.actions[:, 0] for e in eps])))
    assert np.mean(err) < 0.5 * spread  # far better than predicting the mean
    dark = {"state": np.zeros(2, np.float32), "front_rgb": np.zeros((32, 32, 3), np.uint8)}
    bright = {"state": np.zeros(2, np.float32), "front_rgb": np.full((32, 32, 3), 0, np.uint8)}
    bright["front_rgb"][..., 0] = 235
    policy.reset()
    low = float(policy.act(dark)[0])
    policy.reset()
    high = float(policy.act(bright)[0])
    assert high - low > spread


def test_pretrain_cli_builds_a_library_that_sees_and_says_how(tmp_path) -> None:
    from colada.cli import main
    from colada.envs.kitchen import PROPRIO_DIM

    lib = tmp_path / "lib"
    argv = [
        "pretrain",
        "--library",
        str(lib),
        "--suite",
        "kitchen",
        "--tasks",
        "add-ham",
        "--demos",
        "1",
        "--cameras",
        "wrist",
        "--image-size",
        "32",
        "--no-object-state",
        "--backbone",
        "conv",
        "--steps",
        "3",
        "--device",
        "cpu",
    ]
    import os

    os.environ["COLADA_CACHE"] = str(tmp_path / "cache")
    try:
        assert main(argv) == 0
    finally:
        del os.environ["COLADA_CACHE"]
    opened = SkillLibrary.open(lib, device="cpu")
    assert opened.state_dim == PROPRIO_DIM and opened.cameras == ("wrist",)
    cfg = opened.model.config
    assert (cfg.backbone, cfg.train_backbone, cfg.image_size, cfg.image_shift) == (
        "conv",
        True,
        32,
        4,
    )
    base = json.loads((lib / "manifest.json").read_text())["base"]
    assert base["backbone"] == "random, trained in pretraining"
    made = base["pretraining"]
    assert made["tasks"] == ["add-ham"] and made["object_state"] is False and made["steps"] == 3
    assert made["command"].startswith("colada ") and "--no-object-state" in made["command"]
    # `colada eval` observes the way the base was trained: proprioception and the wrist camera.
    out = tmp_path / "eval.json"
    assert (
        main(
            [
                "eval",
                "--library",
                str(lib),
                "--suite",
                "kitchen",
                "--episodes",
                "1",
                "--max-steps",
                "3",
                "--json",
                str(out),
                "--no-record",
            ]
        )
        == 0
    )
    assert json.loads(out.read_text())["skills"]["add-ham"]["n"] == 1
