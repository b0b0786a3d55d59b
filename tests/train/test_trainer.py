"""The trainer: an interrupted run resumes from its checkpoint to the same weights."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from colada.data.dataset import SkillDataset, SkillSampler
from colada.errors import ConfigError
from colada.policies.act import ACTConfig
from colada.policies.act_lora import ACTLoRA
from colada.policies.normalize import NormStats
from colada.train import TrainConfig, Trainer

TINY = dict(
    d_model=32,
    n_heads=2,
    ff_dim=64,
    n_vae_layers=1,
    n_encoder_layers=1,
    n_decoder_layers=1,
    chunk_size=4,
    dropout=0.1,
)


class Interrupting:
    """A sampler that raises KeyboardInterrupt before batch `at` (a Ctrl-C mid-training)."""

    def __init__(self, sampler: SkillSampler, at: int) -> None:
        self.sampler, self.at, self.n = sampler, at, 0

    def sample(self, rng: np.random.Generator) -> dict:
        self.n += 1
        if self.n == self.at:
            raise KeyboardInterrupt
        return self.sampler.sample(rng)


def _setup(episodes):
    torch.manual_seed(0)
    eps = episodes(0.2, n=2, T=16)
    stats = NormStats.from_arrays([e.obs["state"] for e in eps], [e.actions for e in eps])
    model = ACTLoRA(ACTConfig.from_preset("cpu", 6, 3, **TINY))
    model.add_skill("s", "", stats)
    return model, SkillSampler({"s": SkillDataset("s", eps, 4)}, 8)


def test_resume_after_interrupt_reaches_the_same_weights(tmp_path, episodes):
    cfg = TrainConfig(steps=20, batch_size=8, checkpoint_every=5, seed=3)
    model, sampler = _setup(episodes)
    Trainer(cfg, progress=False).fit(model, model.trainable_parameters("pretrain"), sampler)
    expected = {k: v.clone() for k, v in model.base_state_dict().items()}

    model, sampler = _setup(episodes)
    ckpt = tmp_path / "run.ckpt.safetensors"
    with pytest.raises(KeyboardInterrupt):
        Trainer(cfg, progress=False).fit(
            model,
            model.trainable_parameters("pretrain"),
            Interrupting(sampler, 13),
            checkpoint=ckpt,
        )
    assert ckpt.exists()
    model, sampler = _setup(episodes)  # a fresh process would start from scratch like this
    result = Trainer(cfg, progress=False).fit(
        model, model.trainable_parameters("pretrain"), sampler, checkpoint=ckpt
    )
    assert result.resumed_from == 10
    assert all(torch.equal(v, expected[k]) for k, v in model.base_state_dict().items())
    assert not ckpt.exists()


def test_checkpoint_of_another_model_is_refused(tmp_path, episodes):
    cfg = TrainConfig(steps=10, batch_size=8, checkpoint_every=5)
    model, sampler = _setup(episodes)
    ckpt = tmp_path / "c.safetensors"
    with pytest.raises(KeyboardInterrupt):
        Trainer(cfg, progress=False).fit(
            model, model.trainable_parameters("pretrain"), Interrupting(sampler, 8), checkpoint=ckpt
        )
    model, sampler = _setup(episodes)
    with pytest.raises(ConfigError, match="different model"):
        Trainer(cfg, progress=False).fit(
            model, model.trainable_parameters("learn", "s"), sampler, checkpoint=ckpt
        )


def test_validation_loss_and_schedule():
    cfg = TrainConfig(steps=100, warmup_steps=10, min_lr_ratio=0.1)
    assert cfg.lr_factor(0) == pytest.approx(0.1) and cfg.lr_factor(10) == pytest.approx(1.0)
    assert cfg.lr_factor(100) == pytest.approx(0.1)
    with pytest.raises(ConfigError):
        TrainConfig(steps=0)
