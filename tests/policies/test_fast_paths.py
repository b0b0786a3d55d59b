"""The fast paths compute what the plain ones do: merged adapters at inference, the hand-written
frozen-base LoRA backward, the cached decoder prefix, the CLS-only last CVAE layer, cached
latents while a skill learns, and the cheap dropout."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from colada.policies.act import ACTConfig
from colada.policies.act_lora import ACTFull, ACTLoRA, one_thread
from colada.policies.lora import BY_HAND_MIN, AdaptedLinear, _FrozenBaseLoRA
from colada.policies.normalize import NormStats
from colada.policies.transformer import Encoder, dropout

SIZE = dict(
    d_model=32,
    n_heads=4,
    ff_dim=64,
    n_vae_layers=2,
    n_encoder_layers=2,
    n_decoder_layers=2,
    chunk_size=6,
    dropout=0.0,
)


def unmerged(layer: AdaptedLinear, x: torch.Tensor) -> torch.Tensor:
    """x W^T + b + s (x A^T) B^T: the adapter as its definition reads."""
    n = layer.active
    return (
        F.linear(x, layer.weight, layer.bias)
        + layer.lora_scale[n] * (x @ layer.lora_A[n].t()) @ layer.lora_B[n].t()
    )


def layer_with_adapter(n_in: int = 16, n_out: int = 12) -> AdaptedLinear:
    torch.manual_seed(0)
    layer = AdaptedLinear(n_in, n_out)
    layer.add_adapter("s", 4, 8.0)
    with torch.no_grad():
        layer.lora_B["s"].normal_()
    layer.active = "s"
    return layer


def test_merged_inference_matches_the_unmerged_adapter_and_follows_weight_changes():
    layer = layer_with_adapter()
    x = torch.randn(5, 16)
    with torch.inference_mode():
        assert torch.allclose(layer(x), unmerged(layer, x), atol=1e-5)
    with torch.no_grad():  # an optimizer step changes B in place; the merged weight must follow
        layer.lora_B["s"].add_(1.0)
    with torch.inference_mode():
        assert torch.allclose(layer(x), unmerged(layer, x), atol=1e-5)
    layer.load_state_dict({k: v + 0.5 for k, v in layer.state_dict().items()})
    with torch.inference_mode():
        assert torch.allclose(layer(x), unmerged(layer, x), atol=1e-5)


def test_frozen_base_backward_is_the_adapters_true_gradient():
    layer = layer_with_adapter().double()
    a, b = layer.lora_A["s"], layer.lora_B["s"]
    x = torch.randn(3, 5, 16, dtype=torch.float64, requires_grad=True)
    assert torch.autograd.gradcheck(
        lambda x, a, b: _FrozenBaseLoRA.apply(x, layer.weight, layer.bias, a, b, 2.0), (x, a, b)
    )


@pytest.mark.parametrize("size", [(16, 12), (256, 320)])  # autograd's merged path; _FrozenBaseLoRA
def test_learning_a_skill_trains_only_the_adapter_with_its_true_gradient(size):
    layer = layer_with_adapter(*size)
    assert layer._by_hand == (size[0] * size[1] >= BY_HAND_MIN)
    layer.weight.requires_grad_(False)
    layer.bias.requires_grad_(False)
    x = torch.randn(7, size[0])
    layer(x).square().sum().backward()
    reference = [p.grad.clone() for p in (layer.lora_A["s"], layer.lora_B["s"])]
    for p in (layer.lora_A["s"], layer.lora_B["s"]):
        p.grad = None
    unmerged(layer, x).square().sum().backward()
    assert layer.weight.grad is None
    for got, p in zip(
        reference, (layer.lora_A["s"], layer.lora_B["s"])
    ):  # float32, summed differently
        assert (got - p.grad).abs().max() <= 1e-5 * p.grad.abs().max()


def two_skill_model(**overrides) -> ACTLoRA:
    """A small ACT-LoRA with skills "a" and "b" whose adapters differ from the base (B != 0)."""
    torch.manual_seed(0)
    model = ACTLoRA(ACTConfig.from_preset("cpu", 6, 3, **SIZE, **overrides))
    model.add_skill("a", "", NormStats.identity(6, 3))
    model.add_skill("b", "", NormStats.identity(6, 3))
    with torch.no_grad():
        for n, p in model.named_parameters():
            if "lora_B" in n:
                p.normal_(0, 0.1)
    return model


def test_a_cached_latent_gives_the_loss_and_gradient_of_the_encoder_it_replaces():
    model = two_skill_model()
    torch.manual_seed(1)
    batch = {
        "skill": "a",
        "state": torch.randn(5, 6),
        "actions": torch.randn(5, SIZE["chunk_size"], 3),
        "is_pad": torch.rand(5, SIZE["chunk_size"]) < 0.2,
    }
    assert not model.latent_frozen  # nothing chosen yet: every parameter trains
    model.trainable_parameters("pretrain")
    assert not model.latent_frozen
    groups = model.trainable_parameters("learn", "a")
    assert model.latent_frozen
    trained = {id(p) for g in groups for p in g["params"]}
    for n, p in model.named_parameters():
        assert (id(p) in trained) == (
            ".lora_" in n and n.endswith(".skill_a") and "vae_encoder" not in n
        )
    model.eval()  # no dropout at this size either way; eval keeps the comparison exact
    with torch.no_grad():
        latent = model.encode_latents(batch)
    assert latent.shape == (5, 2 * model.config.latent_dim)
    losses, grads = [], []
    for b in (batch, {**batch, "latent": latent}):
        model.zero_grad()
        torch.manual_seed(7)  # the same z sample
        loss, info = model.compute_loss(b)
        loss.backward()
        losses.append((loss.detach(), info))
        grads.append([p.grad.clone() for g in groups for p in g["params"]])
    (full, full_info), (cached, cached_info) = losses
    # The same L1 and KL; the cached path leaves out the KL, a constant of a frozen encoder.
    assert abs(full_info["l1"] - cached_info["l1"]) < 1e-6
    assert abs(full_info["kl"] - cached_info["kl"]) < 1e-6
    assert torch.allclose(full, cached + model.config.kl_weight * cached_info["kl"], atol=1e-5)
    assert torch.allclose(cached, torch.tensor(cached_info["l1"]), atol=1e-6)
    for g0, g1 in zip(*grads):
        assert torch.allclose(g0, g1, atol=1e-6)


def test_the_full_fine_tuning_baseline_trains_its_cvae():
    model = ACTFull(ACTConfig.from_preset("cpu", 6, 3, **SIZE))
    model.add_skill("a", "", NormStats.identity(6, 3))
    model.trainable_parameters("learn", "a")
    assert not model.latent_frozen


@pytest.mark.parametrize("pre_norm", [False, True])
def test_cached_decoder_prefix_gives_the_uncached_chunk(pre_norm):
    model = two_skill_model(pre_norm=pre_norm)
    model.eval()
    state = torch.randn(3, 6)

    def uncached(skill: str) -> torch.Tensor:
        model.set_skill(skill)
        with torch.enable_grad():  # grad on: no merged weights, no cached prefix
            return model.net(state)[0].detach()

    for skill in ("a", "b", "a"):  # switching skills must not reuse the other's cache
        with torch.inference_mode():
            fast = model.predict_chunk(skill, state, None)
        assert torch.allclose(fast, uncached(skill), atol=1e-5), skill
    with torch.no_grad():
        model.net.queries.add_(0.3)  # a weight the prefix reads changes
    with torch.inference_mode():
        fast = model.predict_chunk("a", state, None)
    assert torch.allclose(fast, uncached("a"), atol=1e-5)


@pytest.mark.parametrize("pre_norm", [False, True])
def test_cvae_reads_only_its_cls_token_and_gets_what_the_full_pass_gives(pre_norm):
    torch.manual_seed(0)
    enc = Encoder(2, 32, 4, 64, 0.0, pre_norm).eval()
    x = torch.randn(2, 9, 32)
    pad = torch.zeros(2, 9, dtype=torch.bool)
    pad[0, 6:] = True
    full = enc(x, key_padding=pad)[:, :1]
    assert torch.allclose(enc(x, key_padding=pad, first_only=True), full, atol=1e-6)


def test_dropout_keeps_one_minus_p_unbiased_and_is_seeded():
    x = torch.ones(400_000)
    torch.manual_seed(3)
    y = dropout(x, 0.1, True)
    kept = (y != 0).float().mean().item()
    assert kept == pytest.approx(0.9, abs=0.003)
    assert y.mean().item() == pytest.approx(1.0, abs=0.005)  # inverted: the mean is kept
    torch.manual_seed(3)
    assert torch.equal(dropout(x, 0.1, True), y)
    assert dropout(x, 0.1, False) is x and dropout(x, 0.0, True) is x
    odd = torch.randn(3, 5, 7)  # an odd element count, any shape
    assert dropout(odd, 0.5, True).shape == odd.shape


@pytest.mark.parametrize("cameras", [(), ("front", "wrist")])
def test_a_runners_frozen_network_acts_as_the_eager_one_and_follows_learning(cameras):
    model = two_skill_model(cameras=cameras, image_size=32, pretrained_backbone=False)
    state = torch.randn(1, 6)
    images = torch.rand(1, len(cameras), 3, 32, 32) if cameras else None
    runners = {k: model.runner(k, torch.device("cpu")) for k in ("a", "b")}

    def eager(skill: str) -> torch.Tensor:
        with torch.inference_mode():
            return model.predict_chunk(skill, state, images)

    for skill in ("a", "b", "a"):
        with torch.inference_mode():
            frozen = runners[skill].predict_chunk(state, images)
        assert torch.allclose(frozen, eager(skill), atol=1e-5), skill
    with torch.no_grad():  # learning changes the adapter; the next episode must act on it
        b = model.net.decoder.layers[0].ff.ff2.lora_B["skill_a"]
        b.add_(torch.randn_like(b))  # random: a constant shift would vanish in the next LayerNorm
    before = runners["a"].predict_chunk(state, images).clone()
    runners["a"].reset()
    with torch.inference_mode():
        after = runners["a"].predict_chunk(state, images)
    assert not torch.allclose(before, after) and torch.allclose(after, eager("a"), atol=1e-5)


def test_a_small_network_acts_on_one_thread_and_gives_the_caller_its_threads_back():
    model = two_skill_model()
    model.eval()
    runner = model.runner("a", torch.device("cpu"))
    assert runner._one_thread  # 0.1M parameters
    seen = []
    threads = torch.get_num_threads()
    try:
        torch.set_num_threads(2)
        with one_thread(True):
            seen.append(torch.get_num_threads())
        with one_thread(False):
            seen.append(torch.get_num_threads())
        runner.act({"state": np.zeros(6, np.float32)})
        seen.append(torch.get_num_threads())
    finally:
        torch.set_num_threads(threads)
    assert seen == [1, 2, 2]
