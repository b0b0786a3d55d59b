"""GMM-LoRA: config and presets, learning by NLL, history windows, zero forgetting, round trips."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from safetensors.torch import load_file

from colada.errors import ConfigError, ShapeMismatchError
from colada.policies.gmm import LANGUAGE_KEY, GMMConfig, GMMLoRA, sentence_embedding
from colada.skills import SkillLibrary
from colada.skills.build import policy_spec
from colada.train import TrainConfig

gmm_config = GMMConfig.from_preset

TINY = dict(
    d_model=32,
    n_heads=2,
    ff_dim=64,
    n_layers=1,
    head_hidden=64,
    image_size=32,
    history=4,
    chunk_size=5,
    dropout=0.0,
)
FAST = TrainConfig(steps=40, batch_size=8, lr=1e-3)


@pytest.fixture(autouse=True)
def one_thread():
    # Tiny models: one thread is faster, and two spin badly on a loaded 2-core machine.
    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(previous)


def gmm_spec(cameras=(), **kw):
    return policy_spec("gmm-lora", "cpu", 6, 3, cameras=cameras, **{**TINY, **kw})


def probe(n=6, cameras=(), seed=5):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        obs = {"state": rng.normal(size=6).astype(np.float32)}
        for cam in cameras:
            obs[f"{cam}_rgb"] = rng.integers(0, 255, size=(32, 32, 3), dtype=np.uint8)
        out.append(obs)
    return out


def actions(lib, skill, observations):
    policy = lib.policy(skill)
    policy.reset()
    return np.stack([policy.act(o) for o in observations])


@pytest.fixture
def library(tmp_path, episodes):
    lib = SkillLibrary.create(tmp_path / "lib", gmm_spec(), device="cpu")
    lib.pretrain(
        {
            "reach": ("reach the goal", episodes(0.0)),
            "push": ("push the block", episodes(1.0, seed=1)),
        },
        train=FAST,
        progress=False,
    )
    return lib


def test_presets_and_config_validation():
    libero = gmm_config("libero", 9, 7, cameras=("agentview", "eye_in_hand"))
    assert (
        libero.n_layers,
        libero.n_heads,
        libero.d_model,
        libero.chunk_size,
        libero.history,
        libero.n_modes,
    ) == (8, 6, 288, 10, 10, 5)
    rlb = gmm_config("rlbench", 8, 8)
    assert (rlb.n_layers, rlb.n_heads, rlb.ff_dim) == (
        10,
        8,
        2048,
    ) and rlb.d_model % rlb.n_heads == 0
    assert GMMConfig.from_json(libero.to_json()) == libero
    with pytest.raises(ConfigError, match="not divisible"):
        gmm_config("cpu", 6, 3, d_model=30, n_heads=4)
    with pytest.raises(ConfigError, match="execution"):
        gmm_config("cpu", 6, 3, execution="argmax")
    with pytest.raises(ConfigError, match="unknown GMM preset"):
        gmm_config("huge", 6, 3)
    with pytest.raises(ConfigError, match="unknown fields"):
        GMMConfig.from_json({**libero.to_json(), "gpt2": True})


def test_language_embedding_is_minilm():
    a, b, c = (
        sentence_embedding(t) for t in ("open the door", "open the door please", "pour the water")
    )
    assert a.shape == (384,) and abs(float(a.norm()) - 1) < 1e-4
    assert float(a @ b) > float(a @ c)  # a real sentence encoder, not a hash


def test_training_lowers_the_nll_and_samples_deterministically_per_episode(library):
    train = library.info("reach").train
    assert np.isfinite(train["final_loss"])
    model = library.model
    assert model.history == 4
    obs = probe()
    first = actions(library, "reach", obs)
    assert first.shape == (6, 3) and first.dtype == np.float32
    np.testing.assert_array_equal(first, actions(library, "reach", obs))  # reset() reseeds sampling


def test_nll_falls_with_training(tmp_path, episodes):
    lib = SkillLibrary.create(tmp_path / "lib", gmm_spec(), device="cpu")
    result = lib.pretrain(
        {"reach": ("reach", episodes(0.0, n=4))},
        train=TrainConfig(steps=150, batch_size=16, lr=1e-3),
        progress=False,
    )
    assert result.losses[-1] < result.losses[0] - 1.0


def test_history_window_changes_the_action(tmp_path, episodes):
    lib = SkillLibrary.create(tmp_path / "lib", gmm_spec(execution="mode"), device="cpu")
    lib.pretrain({"reach": ("reach", episodes(0.0))}, train=FAST, progress=False)
    obs = probe(4)
    policy = lib.policy("reach")
    policy.reset()
    a_fresh = policy.act(obs[-1])
    policy.reset()
    for o in obs[:-1]:
        policy.act(o)
    a_after = policy.act(obs[-1])
    assert not np.array_equal(a_fresh, a_after)  # the same observation after another past
    policy.reset()
    np.testing.assert_array_equal(policy.act(obs[-1]), a_fresh)  # reset forgets the past


def test_learning_a_skill_forgets_nothing(library, episodes):
    obs = probe()
    before = {s: actions(library, s, obs) for s in ("reach", "push")}
    base = {k: v.clone() for k, v in library.model.base_state_dict().items()}
    library.learn("lift", "lift the block", episodes(2.0, seed=2), train=FAST, progress=False)
    for s in ("reach", "push"):
        np.testing.assert_array_equal(before[s], actions(library, s, obs))
    for k, v in library.model.base_state_dict().items():
        assert torch.equal(v, base[k]), k
    assert not np.array_equal(actions(library, "lift", obs), before["reach"])


def test_reopened_library_acts_the_same_without_re_embedding(library, episodes):
    obs = probe()
    before = {s: actions(library, s, obs) for s in ("reach", "push")}
    entry = library.info("reach")
    stored = load_file(str(library.root / entry.adapter["file"]))
    assert stored[LANGUAGE_KEY].shape == (384,)
    torch.testing.assert_close(stored[LANGUAGE_KEY], sentence_embedding("reach the goal"))
    again = SkillLibrary.open(library.root, device="cpu")
    assert set(again.model._language) == {"reach", "push"}  # loaded from the adapters, not embedded
    for s in ("reach", "push"):
        np.testing.assert_array_equal(before[s], actions(again, s, obs))
    share = again.parameter_share()
    adapter = sum(v.numel() for v in again.model.adapter_state_dict("reach").values())
    assert share["adapter"] == adapter and share["share"] < 0.1


def test_cameras_with_cached_features(tmp_path, episodes):
    lib = SkillLibrary.create(tmp_path / "lib", gmm_spec(cameras=("front",)), device="cpu")
    eps = episodes(0.0, cameras=("front",))
    lib.pretrain(
        {"reach": ("reach", eps)}, train=TrainConfig(steps=5, batch_size=4, lr=1e-3), progress=False
    )
    obs = probe(3, cameras=("front",))
    a = actions(lib, "reach", obs)
    assert a.shape == (3, 3) and np.isfinite(a).all()
    with pytest.raises(ShapeMismatchError, match="front_rgb"):
        lib.policy("reach").act({"state": np.zeros(6, np.float32)})


def test_bad_inputs_name_what_is_wrong(library):
    with pytest.raises(ShapeMismatchError, match=r"expected \(6,\)"):
        library.policy("reach").act({"state": np.zeros(5, np.float32)})
    model = library.model
    state = model.adapter_state_dict("reach")
    with pytest.raises(ConfigError, match=LANGUAGE_KEY):
        model.load_adapter_state_dict(
            "reach", {k: v for k, v in state.items() if k != LANGUAGE_KEY}
        )
    with pytest.raises(ConfigError, match="shape"):
        model.load_adapter_state_dict("reach", {**state, LANGUAGE_KEY: torch.zeros(10)})
    assert isinstance(model, GMMLoRA)
