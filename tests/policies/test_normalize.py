"""Normalization lives with the model: a skill's stats are registered with it and applied inside
the policy, in training (`SkillModel.normalized`) and acting (its runner) alike; z-scores, the
std floor, and state entries that never varied."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from colada.data.dataset import SkillDataset
from colada.errors import ShapeMismatchError, UnknownSkillError
from colada.policies.base import policy_class
from colada.policies.normalize import FIELDS, STD_MIN, NormStats
from colada.skills import policy_spec

GMM_TINY = dict(d_model=32, n_heads=2, ff_dim=64, n_layers=1, head_hidden=64, history=4)


def _model(spec, kind: str):
    if kind == "gmm-lora":
        s = policy_spec(kind, "cpu", 6, 3, chunk_size=5, dropout=0.0, **GMM_TINY)
    else:
        s = spec(kind)
    return policy_class(s.kind)(s.config)


def _stats(eps) -> NormStats:
    return NormStats.from_arrays([e.obs["state"] for e in eps], [e.actions for e in eps])


@pytest.mark.parametrize("kind", ["act-lora", "act", "gmm-lora"])
def test_a_skills_stats_are_registered_with_it_and_go_with_it(spec, episodes, kind):
    model = _model(spec, kind)
    stats = _stats(episodes(0.5))
    model.add_skill("reach", "reach the goal", stats)
    assert model.stats("reach") is stats
    assert model.runner("reach", torch.device("cpu")).stats is stats
    assert model.base_runner("reach", torch.device("cpu"), "reach the goal").stats is stats
    with pytest.raises(ShapeMismatchError, match=r"skill 'push': normalization state_mean"):
        model.add_skill("push", "", NormStats.identity(5, 3))
    with pytest.raises(ShapeMismatchError, match=r"action_mean has shape \(4,\), expected \(3,\)"):
        model.add_skill("push", "", NormStats.identity(6, 4))
    assert model.skills == ["reach"]  # a rejected skill leaves nothing behind
    model.remove_skill("reach")
    with pytest.raises(UnknownSkillError):
        model.stats("reach")


@pytest.mark.parametrize("kind", ["act-lora", "gmm-lora"])
def test_training_batches_are_normalized_inside_the_model(spec, episodes, kind):
    """The dataset keeps the demonstrations' units; the model normalizes a batch with the
    skill's stats to the bit what `NormStats` gives for the same numbers, pads staying 0."""
    model = _model(spec, kind)
    eps = episodes(0.5, n=2, T=9)
    stats = _stats(eps)
    model.add_skill("reach", "reach the goal", stats)
    ds = SkillDataset("reach", eps, model.chunk_size, history=model.history)
    batch = ds.batch(np.arange(len(ds)))
    raw_state = np.concatenate([e.obs["state"] for e in eps])
    assert np.array_equal(ds.state.numpy(), raw_state)  # not normalized by the dataset
    state, actions = model.normalized(batch)
    expected = torch.from_numpy(stats.normalize_state(raw_state))
    got = state[:, -1] if state.dim() == 3 else state  # GMM: the window's newest step
    assert torch.equal(got, expected)
    is_pad = batch["is_pad"]
    assert is_pad.any() and torch.all(actions[is_pad] == 0)
    first = torch.from_numpy(stats.normalize_action(np.asarray(eps[0].actions)))
    assert torch.equal(actions[0], first[: model.chunk_size])


def test_stats_are_float32_whatever_they_are_built_from():
    # Training normalizes in torch and acting in numpy: both must see the same float32 numbers.
    stats = NormStats(np.zeros(2), np.full(2, 0.1), [0.5], [2.0])
    assert {getattr(stats, f).dtype for f in FIELDS} == {np.dtype(np.float32)}
    assert stats.normalize_state(np.ones(2, np.float32)).dtype == np.float32
    again = NormStats.from_json(stats.to_json())
    assert all(np.array_equal(getattr(again, f), getattr(stats, f)) for f in FIELDS)


def _varied_stats() -> NormStats:
    rng = np.random.default_rng(0)
    # Entry 0 varies widely, entry 1 a little (below the floor), entry 2 never (a flag always
    # 0), entry 3 only by jitter (a resting slice's quaternion).
    states = [
        np.stack(
            [
                rng.normal(0, 2, 50),
                rng.normal(5, 4e-3, 50),
                np.zeros(50),
                rng.normal(1, 3e-4, 50),
            ],
            axis=1,
        )
        for _ in range(3)
    ]
    actions = [rng.normal(0, 1, (50, 2)) for _ in range(3)]
    return NormStats.from_arrays(states, actions)


def test_an_entry_that_never_varied_is_ignored_whatever_its_value():
    stats = _varied_stats()
    assert stats.state_std[2] == 0.0 and stats.state_std[3] == 0.0
    assert stats.ignored_state.tolist() == [2, 3]
    # A failed step left the flag set and the slice tilted: a skill that never saw either
    # change does not react to them.
    flagged = stats.normalize_state(np.array([1.0, 5.0, 1.0, 0.96], dtype=np.float32))
    assert flagged[2] == 0.0 and flagged[3] == 0.0
    assert np.isfinite(flagged).all()
    # The entries that did vary normalize as before: the wide one by its std, the barely
    # varying one by the floor.
    np.testing.assert_allclose(flagged[0], (1.0 - stats.state_mean[0]) / stats.state_std[0])
    assert stats.state_std[1] == np.float32(STD_MIN)
    np.testing.assert_allclose(flagged[1], (5.0 - stats.state_mean[1]) / STD_MIN, rtol=1e-5)


def test_batches_normalize_like_single_states_and_the_rule_survives_json():
    stats = _varied_stats()
    batch = np.array([[1.0, 5.0, 1.0, 1.0], [-3.0, 4.9, 0.0, 0.9]], dtype=np.float32)
    rows = np.stack([stats.normalize_state(s) for s in batch])
    np.testing.assert_array_equal(stats.normalize_state(batch), rows)
    again = NormStats.from_json(json.loads(json.dumps(stats.to_json())))
    np.testing.assert_array_equal(again.normalize_state(batch), rows)


def test_stats_written_before_the_rule_behave_as_they_did():
    # Old files floored every std at 1e-2: no entry is ignored and states divide as before.
    old = NormStats.from_json(
        {
            "state_mean": [0.0, 0.0],
            "state_std": [STD_MIN, 2.0],
            "action_mean": [0.0],
            "action_std": [1.0],
        }
    )
    assert old.ignored_state.size == 0
    np.testing.assert_allclose(old.normalize_state(np.array([1.0, 1.0])), [100.0, 0.5])


def test_training_ignores_the_entries_that_never_varied_as_acting_does(spec, episodes):
    model = _model(spec, "act-lora")
    eps = episodes(0.5, n=2, T=9)
    for e in eps:
        e.obs["state"][:, 2] = 0.0  # a flag that is never set in these demonstrations
    stats = _stats(eps)
    assert stats.ignored_state.tolist() == [2]
    model.add_skill("reach", "reach the goal", stats)
    ds = SkillDataset("reach", eps, model.chunk_size, history=model.history)
    batch = ds.batch(np.arange(len(ds)))
    batch["state"][:, 2] = 1.0  # set now: neither path may see it
    state, _ = model.normalized(batch)
    assert torch.all(state[:, 2] == 0) and torch.isfinite(state).all()
    assert torch.equal(state, torch.from_numpy(stats.normalize_state(batch["state"].numpy())))
