"""The skill library: zero forgetting, round trips, integrity checks, crash safety."""

from __future__ import annotations

import json
import os
import pickle
import resource
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import torch

from colada.errors import (
    ConfigError,
    IntegrityError,
    LibraryError,
    ShapeMismatchError,
    UnknownSkillError,
)
from colada.skills import SkillLibrary, store
from colada.skills.library import LibraryPolicies
from colada.train import TrainConfig

FAST = TrainConfig(steps=30, batch_size=8, lr=1e-3)
ROOT = Path(__file__).resolve().parents[2]


def probe_obs(
    n: int = 4, state_dim: int = 6, cameras: tuple[str, ...] = ()
) -> list[dict[str, np.ndarray]]:
    rng = np.random.default_rng(123)
    out = []
    for _ in range(n):
        obs = {"state": rng.normal(size=state_dim).astype(np.float32)}
        for cam in cameras:
            obs[f"{cam}_rgb"] = rng.integers(0, 255, size=(32, 32, 3), dtype=np.uint8)
        out.append(obs)
    return out


def rollout_actions(lib: SkillLibrary, skill: str, observations) -> np.ndarray:
    policy = lib.policy(skill)
    policy.reset()
    return np.stack([policy.act(o) for o in observations])


@pytest.fixture
def pretrained(tmp_path, spec, episodes):
    lib = SkillLibrary.create(tmp_path / "lib", spec("act-lora"), device="cpu")
    lib.pretrain(
        {
            "reach": ("reach the goal", episodes(0.0)),
            "push": ("push the block", episodes(1.0, seed=1)),
        },
        train=FAST,
        progress=False,
    )
    return lib


@pytest.mark.parametrize("cameras", [(), ("front",)])
def test_learning_a_skill_forgets_nothing(tmp_path, spec, episodes, cameras):
    lib = SkillLibrary.create(tmp_path / "lib", spec("act-lora", cameras=cameras), device="cpu")
    lib.pretrain(
        {
            "reach": ("reach", episodes(0.0, cameras=cameras)),
            "push": ("push", episodes(1.0, seed=1, cameras=cameras)),
        },
        train=FAST,
        progress=False,
    )
    obs = probe_obs(cameras=cameras)
    before = {s: rollout_actions(lib, s, obs) for s in ("reach", "push")}
    base_before = {k: v.clone() for k, v in lib.model.base_state_dict().items()}
    adapters_before = {
        s: {k: v.clone() for k, v in lib.model.adapter_state_dict(s).items()}
        for s in ("reach", "push")
    }

    result = lib.learn(
        "close",
        "close the door",
        episodes(-1.0, seed=2, cameras=cameras),
        train=FAST,
        progress=False,
    )

    assert result.final_loss < result.losses[0]  # the new adapter did learn
    for s in ("reach", "push"):
        assert np.array_equal(rollout_actions(lib, s, obs), before[s])
        assert all(
            torch.equal(v, adapters_before[s][k])
            for k, v in lib.model.adapter_state_dict(s).items()
        )
    assert all(torch.equal(v, base_before[k]) for k, v in lib.model.base_state_dict().items())
    assert not np.array_equal(rollout_actions(lib, "close", obs), before["reach"])
    reopened = SkillLibrary.open(lib.root, device="cpu")
    for s in ("reach", "push"):
        assert np.array_equal(rollout_actions(reopened, s, obs), before[s])


def test_a_learned_skill_trains_no_cvae_adapter_and_reads_each_samples_latent_once(
    pretrained, episodes
):
    model = pretrained.model
    calls = []
    hook = model.net.vae_encoder.register_forward_hook(lambda *_: calls.append(1))
    try:
        pretrained.learn(
            "close", "close the door", episodes(-1.0, seed=2), train=FAST, progress=False
        )
    finally:
        hook.remove()
    # One encoder pass per 256 samples while caching, none in the 30 training steps.
    assert 0 < len(calls) < FAST.steps
    adapter = model.adapter_state_dict("close")
    cvae = {k: v for k, v in adapter.items() if k.startswith("vae_encoder.")}
    assert cvae and all(not v.any() for k, v in cvae.items() if ".lora_B" in k)
    assert any(v.any() for k, v in adapter.items() if ".lora_B" in k and k.startswith("decoder."))
    # The pretrained skills' CVAE adapters did train with the base.
    assert any(
        v.any()
        for k, v in model.adapter_state_dict("reach").items()
        if k.startswith("vae_encoder.") and ".lora_B" in k
    )


def test_a_new_adapter_can_start_as_another_skills(pretrained, episodes):
    model = pretrained.model
    push = {k: v.clone() for k, v in model.adapter_state_dict("push").items()}
    barely = TrainConfig(steps=1, batch_size=8, lr=1e-12)
    pretrained.learn(
        "shove",
        "shove the block",
        episodes(1.0, seed=3),
        train=barely,
        progress=False,
        start_from="push",
    )
    assert pretrained.info("shove").train["start_from"] == "push"
    assert "start_from" not in pretrained.info("push").train
    shove = model.adapter_state_dict("shove")
    decoder = [k for k in shove if k.startswith("decoder.") and ".lora_B" in k]
    assert decoder and all(push[k].any() for k in decoder)
    assert all(torch.allclose(shove[k], push[k], atol=1e-9) for k in decoder)
    # The CVAE encoder's adapter does not train when a skill is learned: it stays the base's.
    assert all(
        not v.any() for k, v in shove.items() if k.startswith("vae_encoder.") and ".lora_B" in k
    )
    # Starting as push's adapter fits push-like demonstrations better than starting from the base.
    warm = pretrained.learn(
        "nudge", "nudge", episodes(1.0, seed=4), train=FAST, progress=False, start_from="push"
    )
    cold = pretrained.learn("poke", "poke", episodes(1.0, seed=4), train=FAST, progress=False)
    assert warm.losses[0] < cold.losses[0]
    with pytest.raises(UnknownSkillError, match="no skill 'fly'"):
        pretrained.learn("x", "x", episodes(0.0), train=FAST, progress=False, start_from="fly")
    assert "x" not in pretrained.names


def _gmm_spec():
    from colada.skills.build import policy_spec

    return policy_spec(
        "gmm-lora",
        "cpu",
        6,
        3,
        d_model=32,
        n_heads=2,
        ff_dim=64,
        n_layers=1,
        head_hidden=64,
        history=2,
        chunk_size=5,
        dropout=0.0,
    )


def _actions(policy, observations) -> np.ndarray:
    policy.reset()
    return np.stack([policy.act(o) for o in observations])


@pytest.mark.parametrize("kind", ["act-lora", "gmm-lora"])
def test_the_base_alone_is_the_model_with_no_adapter_and_changes_nothing(
    tmp_path, spec, episodes, kind
):
    lib = SkillLibrary.create(
        tmp_path / "lib", spec() if kind == "act-lora" else _gmm_spec(), device="cpu"
    )
    lib.pretrain(
        {
            "reach": ("reach the goal", episodes(0.0)),
            "push": ("push the block", episodes(1.0, seed=1)),
        },
        train=FAST,
        progress=False,
    )
    obs = probe_obs()
    before = {s: rollout_actions(lib, s, obs) for s in ("reach", "push")}
    base = _actions(lib.base_policy("reach", "reach the goal"), obs)
    # Pretraining moved the adapters away from zero, so the base alone acts otherwise...
    assert not np.array_equal(base, before["reach"])
    # ...and running it left every skill's routing as it was.
    for s in ("reach", "push"):
        assert np.array_equal(rollout_actions(lib, s, obs), before[s])
    # A fresh adapter starts at zero (B = 0): exactly the base, bitwise.
    # GMM-LoRA: the same language as the base gets; the same stats as `base_policy("reach")`.
    lib.model.add_skill("fresh", "reach the goal", lib.stats("reach"))
    fresh = _actions(lib.model.runner("fresh", lib.device), obs)
    assert np.array_equal(_actions(lib.base_policy("reach", "reach the goal"), obs), fresh)
    with pytest.raises(UnknownSkillError):
        lib.base_policy("juggle")
    if kind == "gmm-lora":
        with pytest.raises(ConfigError, match="description"):
            lib.base_policy("reach")


def test_act_baseline_fine_tunes_everything_and_forgets(tmp_path, spec, episodes):
    lib = SkillLibrary.create(tmp_path / "lib", spec("act"), device="cpu")
    lib.pretrain({"reach": ("reach", episodes(0.0))}, train=FAST, progress=False)
    obs = probe_obs()
    before = rollout_actions(lib, "reach", obs)
    lib.learn("push", "push", episodes(2.0, seed=3), train=FAST, progress=False)
    assert not np.array_equal(rollout_actions(lib, "reach", obs), before)
    assert lib.info("push").adapter is None
    with pytest.raises(ConfigError, match="no adapters: 'shove' cannot start from skill 'push'"):
        lib.learn("shove", "shove", episodes(2.0), train=FAST, progress=False, start_from="push")
    assert lib.names == ["reach", "push"]


def test_round_trip_in_a_fresh_process(pretrained):
    obs = probe_obs()
    expected = rollout_actions(pretrained, "push", obs)
    script = textwrap.dedent(f"""
        import json, numpy as np
        from colada.skills import SkillLibrary
        lib = SkillLibrary.open({str(pretrained.root)!r}, device="cpu")
        rng = np.random.default_rng(123)
        obs = [{{"state": rng.normal(size=6).astype(np.float32)}} for _ in range(4)]
        p = lib.policy("push"); p.reset()
        print(json.dumps([p.act(o).tolist() for o in obs]))
    """)
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True
    ).stdout
    # The same actions to float32 rounding: a fresh process's frozen network (ACTRunner) may pick
    # other MKL kernel paths (they depend on buffer alignment), so not bitwise.
    got = np.asarray(json.loads(out), dtype=np.float32)
    assert np.abs(got - expected).max() <= 1e-5, np.abs(got - expected).max()


def test_the_policy_factory_pickles_as_a_path_and_reopens_on_a_new_manifest(pretrained, episodes):
    obs = probe_obs()
    in_process = LibraryPolicies(pretrained.root, library=pretrained)
    assert in_process("push").model is pretrained.model  # the caller's tensors, not a copy
    assert np.array_equal(
        _actions(in_process("push"), obs), rollout_actions(pretrained, "push", obs)
    )
    clone = pickle.loads(pickle.dumps(in_process))  # what an evaluation worker gets
    assert clone.__dict__ == {
        "path": str(pretrained.root.resolve()),
        "device": "cpu",
        "_library": None,
    }
    first = clone("push").model
    assert pickle.loads(pickle.dumps(clone))("push").model is first  # opened once per process
    assert (
        np.abs(_actions(clone("push"), obs) - rollout_actions(pretrained, "push", obs)).max()
        <= 1e-5
    )
    with pytest.raises(UnknownSkillError):
        clone("wipe")
    time.sleep(0.01)  # a manifest written later has a later mtime
    pretrained.learn("wipe", "wipe the table", episodes(2.0, seed=2), train=FAST, progress=False)
    assert clone("wipe").model is not first  # the library changed on disk: opened again


def test_manifest_records_files_and_skills(pretrained):
    manifest = json.loads((pretrained.root / "manifest.json").read_text())
    assert manifest["schema_version"] == 1 and manifest["policy"]["type"] == "act-lora"
    assert [s["name"] for s in manifest["skills"]] == ["reach", "push"]
    for s in manifest["skills"]:
        assert (pretrained.root / s["adapter"]["file"]).is_file() and len(
            s["adapter"]["sha256"]
        ) == 64
        assert s["n_demos"] == 3 and s["pretrained"]


def test_every_flipped_byte_is_caught_and_names_the_file(pretrained):
    files = sorted(p for p in pretrained.root.rglob("*") if p.is_file())
    assert len(files) == 6  # manifest, base, 2 x (adapter, stats)
    for path in files:
        original = path.read_bytes()
        data = bytearray(original)
        data[len(data) // 2] ^= 0x01
        path.write_bytes(bytes(data))
        with pytest.raises((IntegrityError, LibraryError)) as err:
            SkillLibrary.open(pretrained.root, device="cpu")
        assert path.name in str(err.value)
        path.write_bytes(original)
    SkillLibrary.open(pretrained.root, device="cpu")


def test_bad_requests_get_clear_errors(pretrained, episodes):
    with pytest.raises(ShapeMismatchError, match="state size 9 differs from the library's 6"):
        pretrained.learn("x", "x", episodes(0.0, state_dim=9))
    with pytest.raises(ShapeMismatchError, match="action size 2 differs"):
        pretrained.learn("x", "x", episodes(0.0, action_dim=2))
    with pytest.raises(UnknownSkillError, match="no skill 'fly'"):
        pretrained.policy("fly")
    with pytest.raises(LibraryError, match="exists"):
        pretrained.learn("reach", "again", episodes(0.0), train=FAST, progress=False)
    with pytest.raises(ShapeMismatchError, match=r"obs\['state'\] has shape \(4,\)"):
        pretrained.policy("reach").act({"state": np.zeros(4, np.float32)})
    assert pretrained.names == ["reach", "push"]


def test_remove_skill(pretrained):
    pretrained.remove("push")
    assert not (pretrained.root / "skills" / "push").exists()
    assert SkillLibrary.open(pretrained.root, device="cpu").names == ["reach"]


def test_failed_training_leaves_library_and_model_as_they_were(pretrained, episodes):
    obs = probe_obs()
    before = rollout_actions(pretrained, "reach", obs)
    bad = episodes(0.0)
    bad[0].actions[0, 0] = 1e30  # normalizes to a huge value: training diverges
    with pytest.raises(ConfigError, match="diverged"):
        pretrained.learn("boom", "boom", bad, train=TrainConfig(steps=5, lr=1e6), progress=False)
    assert pretrained.names == ["reach", "push"]
    assert np.array_equal(rollout_actions(pretrained, "reach", obs), before)
    assert SkillLibrary.open(pretrained.root, device="cpu").names == ["reach", "push"]


def _at_most_a_cpu_minute() -> None:
    resource.setrlimit(resource.RLIMIT_CPU, (60, 60))


def test_kill_9_during_learn_leaves_the_old_library_valid(pretrained, episode_file):
    data = episode_file("slow", offset=0.5, n=4)
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "colada.cli",
            "learn",
            "--library",
            str(pretrained.root),
            "--skill",
            "slow",
            "--data",
            str(data),
            "--steps",
            "100000",
            "--device",
            "cpu",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        # However this test ends, the learner cannot outlive it by more than a minute of CPU:
        # the kernel ends it (a learner left running takes both cores from the rest of the suite).
        preexec_fn=_at_most_a_cpu_minute,
    )
    try:
        # Training has started well within 10 s; a monotonic clock, so that a wall-clock step
        # (a machine's clock set right after boot) cannot stretch the wait.
        deadline = time.monotonic() + 10
        while (
            time.monotonic() < deadline
            and not any(pretrained.root.rglob("*.tmp"))
            and proc.poll() is None
        ):
            time.sleep(0.5)
        learning = proc.poll() is None
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert learning, f"the learner ended by itself (exit {proc.returncode}) before it was killed"
    lib = SkillLibrary.open(pretrained.root, device="cpu")
    assert lib.names == ["reach", "push"]


def test_interrupted_commit_rolls_back_or_forward(pretrained, episodes):
    root = pretrained.root
    manifest_before = (root / "manifest.json").read_bytes()
    # A crash after writing a .new file but before the pending manifest: roll back.
    (root / "skills" / "push" / "adapter.safetensors.new").write_bytes(b"half-written")
    assert store.recover(root) == "back"
    assert (root / "manifest.json").read_bytes() == manifest_before
    assert not list(root.rglob("*.new"))
    # A crash after the pending manifest was complete but before the renames: roll forward.
    lib = SkillLibrary.open(root, device="cpu")
    files = {"skills/push/stats.json": (root / "skills/push/stats.json").read_bytes()}
    manifest = lib.manifest
    manifest["skills"][1]["description"] = "push it harder"
    for rel, data in files.items():
        (root / (rel + ".new")).write_bytes(data)
    manifest["checksum"] = store.manifest_checksum(manifest)
    (root / store.PENDING).write_text(json.dumps({"journal": sorted(files), "manifest": manifest}))
    reopened = SkillLibrary.open(root, device="cpu")
    assert reopened.info("push").description == "push it harder"
    assert not (root / store.PENDING).exists()


@pytest.mark.parametrize(
    "content",
    [b"not json", b"[1, 2]", b'{"state_mean": [0.0]}', b"state of another model"],
    ids=["not-json", "a-list", "a-field-missing", "wrong-sizes"],
)
def test_stats_that_do_not_fit_the_model_name_the_file(pretrained, content):
    import hashlib

    from colada.policies.normalize import NormStats

    root = pretrained.root
    if content == b"state of another model":  # intact JSON, sizes of a 5-d state
        content = json.dumps(NormStats.identity(5, 3).to_json()).encode()
    manifest = pretrained.manifest
    manifest["skills"][1]["stats"]["sha256"] = hashlib.sha256(content).hexdigest()
    store.commit(root, {"skills/push/stats.json": content}, manifest)  # checksums agree
    with pytest.raises(LibraryError, match=r"push/stats\.json: not the stats of skill 'push'"):
        SkillLibrary.open(root, device="cpu")


def test_create_refuses_a_non_empty_folder(tmp_path, spec):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "precious.txt").write_text("keep me")
    with pytest.raises(LibraryError, match="not empty"):
        SkillLibrary.create(tmp_path / "lib", spec())
    assert (tmp_path / "lib" / "precious.txt").read_text() == "keep me"


def test_no_pickle_or_torch_load_in_src():
    offenders = []
    for path in (ROOT / "src").rglob("*.py"):
        text = path.read_text()
        for needle in ("torch.load(", "import pickle", "pickle.load", "cloudpickle"):
            if needle in text:
                offenders.append(f"{path.relative_to(ROOT)}: {needle}")
    assert offenders == []
