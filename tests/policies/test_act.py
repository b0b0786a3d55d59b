"""ACT itself: it can fit data, its execution modes, its presets and configs."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from colada.data.dataset import SkillDataset, SkillSampler
from colada.errors import ConfigError
from colada.policies.act import ACT, PRESETS, ACTConfig
from colada.policies.act_lora import ACTLoRA
from colada.policies.execution import ChunkQueue, TemporalEnsembler
from colada.policies.normalize import NormStats
from colada.train import TrainConfig, Trainer, cache_features

act_config = ACTConfig.from_preset

TINY = dict(
    d_model=32,
    n_heads=2,
    ff_dim=64,
    n_vae_layers=2,
    n_encoder_layers=2,
    n_decoder_layers=2,
    chunk_size=4,
    image_size=32,
    dropout=0.0,
)


@pytest.mark.parametrize("cameras, objects", [((), ()), (("front", "wrist"), ()), ((), (1, 2, 2))])
def test_act_overfits_a_tiny_dataset(cameras, objects, episodes):
    torch.manual_seed(0)
    eps = episodes(0.3, n=2, T=12, cameras=cameras)
    stats = NormStats.from_arrays([e.obs["state"] for e in eps], [e.actions for e in eps])
    config = act_config(
        "cpu", 6, 3, cameras=cameras, pretrained_backbone=False, state_objects=objects, **TINY
    )
    model = ACTLoRA(config)
    model.add_skill("s", "", stats)
    ds = SkillDataset("s", eps, chunk_size=4, cameras=cameras, image_size=32)
    cache_features(model, [ds], torch.device("cpu"))
    assert (ds.features is not None) == bool(cameras)
    result = Trainer(
        TrainConfig(steps=300, batch_size=24, lr=2e-3, schedule="constant"),
        progress=False,
        log_every=10,
    ).fit(model, model.trainable_parameters("pretrain"), SkillSampler({"s": ds}, 24))
    assert result.losses[-1] < result.losses[0] / 10, result.losses


def test_each_object_token_reads_its_own_block_through_one_shared_projection():
    torch.manual_seed(0)
    # state: 2 entries, 3 objects x 2 entries, 1 entry
    net = ACT(act_config("cpu", 9, 3, state_objects=(2, 3, 2), **TINY)).eval()
    z = torch.zeros(1, net.cfg.latent_dim)
    s = torch.randn(1, 9)
    with torch.no_grad():
        base = net._state_tokens(z, s)
        assert base.shape == (1, 2 + 3, 32)

        def changed(entry: int) -> list[int]:
            s2 = s.clone()
            s2[0, entry] += 1.0
            diff = (net._state_tokens(z, s2) - base).abs().amax(-1)[0]
            return [i for i, d in enumerate(diff.tolist()) if d > 0]

        assert changed(0) == [1] and changed(8) == [1]  # the rest of the state: its one token
        assert changed(4) == [3] and changed(5) == [3]  # object 1's block: token 2 + 1
        assert changed(7) == [4]
        # One projection for every object: equal blocks differ by their identities alone.
        s[0, 2:4] = s[0, 6:8]
        t = net._state_tokens(z, s)
        embed = net.object_embed[0]
        assert torch.allclose(t[0, 2] - embed[0], t[0, 4] - embed[2], atol=1e-6)
        # and the chunk reads the objects
        s2 = s.clone()
        s2[0, 4] += 1.0
        assert not torch.allclose(net(s)[0], net(s2)[0])


def test_every_decoder_layer_shapes_the_output():
    torch.manual_seed(0)
    net = ACT(act_config("cpu", 6, 3, **TINY)).eval()
    state = torch.randn(2, 6)
    before = net(state)[0]
    with torch.no_grad():
        net.decoder.layers[-1].ff.ff2.weight.add_(
            0.5
        )  # the last layer counts (ACT kept only the first)
    assert not torch.allclose(before, net(state)[0])


def test_latent_is_zero_at_inference_and_sampled_in_training():
    torch.manual_seed(0)
    net = ACT(act_config("cpu", 6, 3, **TINY))
    net.eval()
    s = torch.randn(3, 6)
    assert torch.equal(net(s)[0], net(s)[0])  # z = 0: deterministic
    pred, mu, logvar = net(s, actions=torch.randn(3, 4, 3))
    assert mu.shape == (3, 32) and logvar.shape == (3, 32) and pred.shape == (3, 4, 3)


def test_loss_ignores_padded_steps():
    torch.manual_seed(0)
    net = ACT(act_config("cpu", 6, 3, **TINY)).eval()
    s, a = torch.randn(2, 6), torch.randn(2, 4, 3)
    pad = torch.tensor([[False, False, True, True]] * 2)
    torch.manual_seed(1)
    l1 = net.loss(s, None, a, pad)[1]["l1"]
    a2 = a.clone()
    a2[:, 2:] += 100.0  # garbage where padded
    torch.manual_seed(1)
    assert net.loss(s, None, a2, pad)[1]["l1"] == pytest.approx(l1)


def test_temporal_ensembling_weights_oldest_first():
    ens = TemporalEnsembler(chunk_size=3, m=0.5)
    first = ens.update(np.array([[1.0], [2.0], [3.0]]))
    assert first == pytest.approx([1.0])
    second = ens.update(np.array([[10.0], [20.0], [30.0]]))
    w = np.exp(-0.5 * np.arange(2))
    assert second == pytest.approx([(w[0] * 2.0 + w[1] * 10.0) / w.sum()])


def test_chunk_queue_executes_n_action_steps_then_asks_again():
    q = ChunkQueue(2)
    assert q.needs_chunk
    q.push(np.arange(5.0)[:, None])
    assert [float(q.pop()[0]) for _ in range(2)] == [0.0, 1.0] and q.needs_chunk


def test_presets_and_validation():
    assert (
        PRESETS["libero"]["d_model"] == 256
        and PRESETS["libero"]["n_heads"] == 8
        and PRESETS["libero"]["n_decoder_layers"] == 4
    )
    rl = act_config("rlbench", 10, 4)
    assert (
        rl.ff_dim == 2048 and rl.n_heads == 6 and rl.n_decoder_layers == 6 and rl.d_model % 6 == 0
    )
    assert rl.n_vae_layers == 4 and rl.n_encoder_layers == 4
    with pytest.raises(ConfigError, match="divisible"):
        ACTConfig(state_dim=3, action_dim=2, d_model=100, n_heads=3)
    with pytest.raises(ConfigError, match="execution"):
        ACTConfig(state_dim=3, action_dim=2, execution="sometimes")
    with pytest.raises(ConfigError, match="unknown ACT preset"):
        act_config("huge", 3, 2)
    cfg = act_config("cpu", 5, 2, cameras=("a",))
    assert ACTConfig.from_json(cfg.to_json()) == cfg
    cfg = act_config("cpu", 9, 2, state_objects=(2, 3, 2))
    assert ACTConfig.from_json(json.loads(json.dumps(cfg.to_json()))) == cfg
    with pytest.raises(ConfigError, match="does not fit"):
        act_config("cpu", 9, 2, state_objects=(2, 3, 3))
    with pytest.raises(ConfigError, match="offset, count, width"):
        act_config("cpu", 9, 2, state_objects=(2, 3))


def test_adapter_share_at_the_papers_sizes():
    """The seed: adapters ~2% of the parameters. With the ResNet-18 in the base, both image
    presets stay under 3%."""
    for preset in ("libero", "rlbench"):
        m = ACTLoRA(act_config(preset, 10, 4, cameras=("front", "top"), pretrained_backbone=False))
        counts = m.parameter_counts()
        assert counts["adapter"] / counts["base"] < 0.03, (preset, counts)
