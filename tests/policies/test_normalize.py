"""Normalization statistics: z-scores, the std floor, and state entries that never varied."""

from __future__ import annotations

import json

import numpy as np

from colada.policies.normalize import STD_MIN, NormStats


def _stats() -> NormStats:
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
    stats = _stats()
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
    stats = _stats()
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
