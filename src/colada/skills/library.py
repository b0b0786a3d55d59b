"""The skill library: one folder holding a base policy and one adapter per skill.

    manifest.json                   schema, versions, policy type + config, recipe, files + sha256
    base.safetensors                the shared weights
    skills/<slug>/adapter.safetensors, stats.json

    lib = SkillLibrary.create(path, policy_spec("act-lora", "cpu", S, A))
    lib.pretrain({name: (description, episodes), ...})
    lib.learn(name, description, episodes)      # a new adapter only; the base is frozen
    policy = lib.policy(name); policy.reset(); action = policy.act(obs)
    base = lib.base_policy(stats_of=name)       # the base alone, no adapter (a baseline)
    factory = LibraryPolicies(path)             # picklable: factory(name) -> lib.policy(name)

Learning changes only the new skill's files; every write goes through a journaled commit, so a
crash, kill -9 or Ctrl-C leaves the previous library intact.
"""

from __future__ import annotations

import datetime as dt
import json
import shutil
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import torch
from safetensors.torch import load_file, save

from colada import __version__
from colada.data.dataset import SkillDataset, SkillSampler
from colada.data.episodes import Episode, slug
from colada.errors import (
    ConfigError,
    IntegrityError,
    LibraryError,
    ShapeMismatchError,
    UnknownSkillError,
)
from colada.policies.base import SkillModel, policy_class
from colada.policies.normalize import NormStats
from colada.protocols import Policy
from colada.skills import store
from colada.train.features import cache_features, cache_latents
from colada.train.trainer import Progress, TrainConfig, Trainer, TrainResult, resolve_device

SCHEMA_VERSION = 1
BASE_FILE = "base.safetensors"

# Training recipes per model size: steps chosen so the cpu preset learns a skill in minutes.
DEFAULT_RECIPES: dict[str, dict[str, TrainConfig]] = {
    "cpu": {
        # Batch 128: on two cores a step costs 2.3x batch 32's for 4x the samples, and the
        # kitchen's skills needed the epochs: pretrained rollouts succeeded 32/36 against 23/36
        # at batch 32 and lr 3e-4. Pretraining takes ~4.5 min on two cores, learning ~70 s.
        "pretrain": TrainConfig(steps=6000, batch_size=128, lr=1e-3, warmup_steps=100),
        "learn": TrainConfig(steps=2000, batch_size=128, lr=1e-3),
    },
    # The cpu preset seeing through a backbone trained from scratch with the base: each image
    # costs a CNN forward and backward, so batch 64 (0.4 s a step on two cores at 64 px and three
    # cameras against 0.8 s at 128), and the backbone learns at the base's rate (ACT's 1e-5 is
    # for fine-tuning ImageNet weights). Learning a skill reads cached features.
    "cpu-vision": {
        "pretrain": TrainConfig(
            steps=4000, batch_size=64, lr=1e-3, lr_backbone=1e-3, warmup_steps=100
        ),
        "learn": TrainConfig(steps=2000, batch_size=128, lr=1e-3),
    },
    "default": {
        "pretrain": TrainConfig(steps=20000, batch_size=8, lr=1e-4, warmup_steps=500),
        "learn": TrainConfig(steps=5000, batch_size=8, lr=1e-3),
    },
}


@dataclass(frozen=True)
class PolicySpec:
    """A policy family ("act-lora", "act", "gmm-lora") and its model config."""

    kind: str
    config: Any
    recipe: str = "default"

    def to_json(self) -> dict[str, Any]:
        return {"type": self.kind, "config": self.config.to_json(), "recipe": self.recipe}

    @classmethod
    def from_json(cls, obj: Mapping[str, Any]) -> PolicySpec:
        try:
            kind = obj["type"]
            config_cls = policy_class(kind).config_class
            return cls(
                kind=kind,
                config=config_cls.from_json(dict(obj["config"])),
                recipe=obj.get("recipe", "default"),
            )
        except KeyError as e:
            raise LibraryError(f"manifest policy entry lacks '{e.args[0]}'") from None


@dataclass
class SkillInfo:
    """What the library records about one skill."""

    name: str
    description: str
    n_demos: int
    created: str
    adapter: dict[str, str] | None
    stats: dict[str, str]
    metrics: dict[str, Any] = field(default_factory=dict)
    train: dict[str, Any] = field(default_factory=dict)
    pretrained: bool = False

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def slugify(name: str) -> str:
    """A skill's name (`data.episodes.slug`); a `ConfigError` when it has no letter or digit."""
    out = slug(name)
    if not out:
        raise ConfigError(f"skill name '{name}' has no letters or digits")
    return out


def _now() -> str:
    return dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")


class SkillLibrary:
    """A folder of skills sharing one base policy. Use `create` or `open`."""

    def __init__(
        self,
        root: Path,
        spec: PolicySpec,
        manifest: dict[str, Any],
        model: SkillModel,
        device: torch.device,
    ):
        self.root = root
        self.spec = spec
        self._manifest = manifest
        self.model = model
        self.device = device

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def create(
        cls, path: str | Path, spec: PolicySpec, *, device: str = "auto", overwrite: bool = False
    ) -> SkillLibrary:
        """A new, empty library at `path` (the folder must be empty unless `overwrite`)."""
        root = Path(path)
        if root.exists() and any(root.iterdir()):
            if not overwrite:
                raise LibraryError(
                    f"{root}: folder exists and is not empty (pass overwrite to replace it)"
                )
            shutil.rmtree(root)
        root.mkdir(parents=True, exist_ok=True)
        dev = resolve_device(device)
        torch.manual_seed(0)
        model = policy_class(spec.kind)(spec.config).to(dev)
        manifest = {
            "schema_version": SCHEMA_VERSION,
            "colada_version": __version__,
            "policy": spec.to_json(),
            # Where the image backbone's weights come from ("none" without cameras).
            "base": {"file": BASE_FILE, "sha256": "", "backbone": model.backbone_weights},
            "skills": [],
            "created": _now(),
            "updated": _now(),
        }
        lib = cls(root, spec, manifest, model, dev)
        lib._commit(base=True)
        return lib

    @classmethod
    def open(cls, path: str | Path, *, device: str = "auto") -> SkillLibrary:
        """Open a library, finishing or undoing an interrupted write and verifying every file."""
        root = Path(path)
        if not root.is_dir():
            raise LibraryError(f"{root}: no such library folder")
        store.recover(root)
        manifest = store.read_manifest(root)
        version = manifest.get("schema_version")
        if not isinstance(version, int) or version > SCHEMA_VERSION:
            raise LibraryError(
                f"{root / store.MANIFEST}: schema_version {version!r} is not supported (<= {SCHEMA_VERSION})"
            )
        store.verify_files(root, manifest)
        spec = PolicySpec.from_json(manifest["policy"])
        dev = resolve_device(device)
        model = policy_class(spec.kind)(spec.config)
        model.load_base_state_dict(cls._load_tensors(root / manifest["base"]["file"]))
        lib = cls(root, spec, manifest, model, dev)
        for entry in manifest["skills"]:
            path = root / entry["stats"]["file"]
            try:
                stats = NormStats.from_json(json.loads(path.read_text()))
                model.add_skill(entry["name"], entry.get("description", ""), stats)
            except (ValueError, TypeError) as e:  # not JSON, a missing field, a wrong size
                raise LibraryError(
                    f"{path}: not the stats of skill '{entry['name']}' ({e})"
                ) from None
            if entry.get("adapter"):
                model.load_adapter_state_dict(
                    entry["name"], cls._load_tensors(root / entry["adapter"]["file"])
                )
        model.to(dev).eval()
        return lib

    @staticmethod
    def _load_tensors(path: Path) -> dict[str, torch.Tensor]:
        try:
            return load_file(str(path))
        except Exception as e:  # safetensors raises its own error types on malformed headers
            raise IntegrityError(f"{path}: not a valid safetensors file ({e})") from None

    # -- queries --------------------------------------------------------------------------
    @property
    def skills(self) -> list[SkillInfo]:
        return [SkillInfo(**entry) for entry in self._manifest["skills"]]

    @property
    def names(self) -> list[str]:
        return [e["name"] for e in self._manifest["skills"]]

    def __contains__(self, name: object) -> bool:
        return name in self.names

    def info(self, name: str) -> SkillInfo:
        for entry in self._manifest["skills"]:
            if entry["name"] == name:
                return SkillInfo(**entry)
        raise UnknownSkillError(
            f"{self.root}: no skill '{name}' (known: {', '.join(self.names) or 'none'})"
        )

    def descriptions(self) -> dict[str, str]:
        return {e["name"]: e["description"] for e in self._manifest["skills"]}

    @property
    def manifest(self) -> dict[str, Any]:
        return json.loads(json.dumps(self._manifest))

    @property
    def state_dim(self) -> int:
        return int(self.spec.config.state_dim)

    @property
    def action_dim(self) -> int:
        return int(self.spec.config.action_dim)

    @property
    def pretraining(self) -> dict[str, Any]:
        """How the base was pretrained (the manifest's `base.pretraining`: seed, steps, and where
        the episodes came from, e.g. `object_state`); empty for libraries made before it."""
        return dict(self._manifest["base"].get("pretraining", {}))

    @property
    def cameras(self) -> tuple[str, ...]:
        return tuple(self.spec.config.cameras)

    def recipe(self, mode: str) -> TrainConfig:
        return DEFAULT_RECIPES.get(self.spec.recipe, DEFAULT_RECIPES["default"])[mode]

    def stats(self, name: str) -> NormStats:
        """Skill `name`'s normalization stats (the model's, saved in its stats.json)."""
        self.info(name)
        return self.model.stats(name)

    def policy(self, name: str) -> Policy:
        """An executor of skill `name`: `reset()`, then `act(obs) -> float32 [A]` each step."""
        self.info(name)
        return self.model.runner(name, self.device)

    def base_policy(self, stats_of: str, description: str = "") -> Policy:
        """An executor of the shared base with no skill's adapter: what the library does on a
        task before any adapter was learned for it (the baseline a new skill's rate is shown
        beside). The base has no normalization of its own, so it uses skill `stats_of`'s;
        GMM-LoRA's base conditions on `description` (ACT's reads no language). Running it
        changes nothing: every skill's policy acts as before."""
        self.info(stats_of)
        return self.model.base_runner(stats_of, self.device, description)

    def parameter_share(self) -> dict[str, float]:
        counts = self.model.parameter_counts()
        adapter = counts.get("adapter", 0)
        return {
            "base": counts["base"],
            "adapter": adapter,
            "share": adapter / max(1, counts["base"]),
        }

    # -- learning -------------------------------------------------------------------------
    def _check_episodes(self, name: str, episodes: Sequence[Episode]) -> None:
        if not episodes:
            raise ShapeMismatchError(f"skill '{name}': no demonstrations")
        for i, ep in enumerate(episodes):
            s, a = ep.obs["state"].shape[1], ep.actions.shape[1]
            if s != self.state_dim:
                raise ShapeMismatchError(
                    f"skill '{name}' demo_{i}: state size {s} differs from the library's {self.state_dim} ({self.root})"
                )
            if a != self.action_dim:
                raise ShapeMismatchError(
                    f"skill '{name}' demo_{i}: action size {a} differs from the library's {self.action_dim} ({self.root})"
                )
            for cam in self.cameras:
                if f"{cam}_rgb" not in ep.obs:
                    raise ShapeMismatchError(
                        f"skill '{name}' demo_{i}: no '{cam}' images (the library's policy reads {', '.join(self.cameras)})"
                    )

    def _dataset(self, name: str, episodes: Sequence[Episode]) -> SkillDataset:
        return SkillDataset(
            name,
            episodes,
            self.model.chunk_size,
            cameras=self.cameras,
            image_size=self.model.image_size if self.cameras else None,
            history=self.model.history,
        )

    def pretrain(
        self,
        skills: Mapping[str, tuple[str, Sequence[Episode]]],
        *,
        train: TrainConfig | None = None,
        progress: bool | Progress = True,
        source: Mapping[str, Any] | None = None,
    ) -> TrainResult:
        """Train the base and one adapter per skill together, each batch from one skill.

        The manifest's `base.pretraining` records the recipe's seed and steps plus `source`
        (JSON: e.g. the suite, demonstrations and noise the episodes came from)."""
        if self.names:
            raise LibraryError(
                f"{self.root}: already has skills; pretrain builds a new library (use learn to add one)"
            )
        if not skills:
            raise ConfigError("pretraining needs at least one skill")
        for name, (_, episodes) in skills.items():
            slugify(name)
            self._check_episodes(name, episodes)
        cfg = train or self.recipe("pretrain")
        torch.manual_seed(cfg.seed)
        datasets = {n: self._dataset(n, eps) for n, (_, eps) in skills.items()}
        try:
            for name, (description, episodes) in skills.items():
                self.model.add_skill(name, description, _stats_of(episodes))
            self.model.to(self.device)
            groups = self.model.trainable_parameters("pretrain")
            cache_features(self.model, datasets.values(), self.device)
            cache_latents(self.model, datasets.values(), self.device)
            result = Trainer(cfg, self.device, progress=progress, description="pretraining").fit(
                self.model, groups, SkillSampler(datasets, cfg.batch_size)
            )
        except BaseException:
            self._reload()
            raise
        self.model.eval()
        self._manifest["base"]["pretraining"] = {
            "seed": cfg.seed,
            "steps": cfg.steps,
            **dict(source or {}),
        }
        for name, (description, episodes) in skills.items():
            self._add_entry(name, description, episodes, result, cfg, pretrained=True)
        self._commit(base=True, skills=list(skills))
        return result

    def learn(
        self,
        name: str,
        description: str,
        episodes: Sequence[Episode],
        *,
        train: TrainConfig | None = None,
        progress: bool | Progress = True,
        replace_existing: bool = False,
        start_from: str | None = None,
    ) -> TrainResult:
        """Learn a new skill from demonstrations: a new adapter on the frozen base (ACT-LoRA,
        GMM-LoRA) or full fine-tuning of the shared weights (the `act` baseline).

        `start_from` names a skill of the library whose adapter the new one starts as (its
        trainable LoRA tensors copied; the rest of the new adapter, and the new skill's stats,
        its own); None starts from B = 0, the base."""
        slugify(name)
        self._check_episodes(name, episodes)
        if start_from is not None:
            self.info(start_from)
            if not self.model.uses_adapters:
                raise ConfigError(
                    f"{self.root}: this library's policy has no adapters: '{name}' cannot "
                    f"start from skill '{start_from}'"
                )
        if name in self.names:
            if not replace_existing:
                raise LibraryError(
                    f"{self.root}: skill '{name}' exists (remove it first or pass replace_existing)"
                )
            self.remove(name)
        cfg = train or self.recipe("learn")
        torch.manual_seed(cfg.seed)
        dataset = self._dataset(name, episodes)
        try:
            self.model.add_skill(name, description, _stats_of(episodes))
            self.model.to(self.device)
            groups = self.model.trainable_parameters("learn", name)
            if start_from is not None:
                self._start_adapter(name, start_from)
            cache_features(self.model, [dataset], self.device)
            cache_latents(self.model, [dataset], self.device)
            result = Trainer(
                cfg, self.device, progress=progress, description=f"learning {name}"
            ).fit(self.model, groups, SkillSampler({name: dataset}, cfg.batch_size))
        except BaseException:
            self._reload()
            raise
        self.model.eval()
        self._add_entry(
            name, description, episodes, result, cfg, pretrained=False, start_from=start_from
        )
        self._commit(base=not self.model.uses_adapters, skills=[name])
        return result

    def remove(self, name: str) -> None:
        """Drop a skill: its manifest entry first (atomically), then its files."""
        entry = self.info(name)
        self._manifest["skills"] = [e for e in self._manifest["skills"] if e["name"] != name]
        self._commit()
        self.model.remove_skill(name)
        folder = self.root / Path(entry.stats["file"]).parent
        shutil.rmtree(folder, ignore_errors=True)

    def set_metrics(self, name: str, metrics: Mapping[str, Any]) -> None:
        """Record evaluation results for a skill in the manifest."""
        for entry in self._manifest["skills"]:
            if entry["name"] == name:
                entry["metrics"] = {**entry.get("metrics", {}), **metrics}
                self._commit()
                return
        raise UnknownSkillError(f"{self.root}: no skill '{name}'")

    # -- internals ------------------------------------------------------------------------
    def _start_adapter(self, name: str, start_from: str) -> None:
        """Copy `start_from`'s trainable adapter tensors into `name`'s fresh adapter."""
        own = self.model.adapter_state_dict(name)
        source = self.model.adapter_state_dict(start_from)
        # Only the new adapter trains now: its tensors' names, less the adapter's own suffix.
        trained = {
            k.rsplit(".", 1)[0] for k, p in self.model.net.named_parameters() if p.requires_grad
        }
        own.update({k: v for k, v in source.items() if k in trained})
        self.model.load_adapter_state_dict(name, own)

    def _add_entry(
        self,
        name: str,
        description: str,
        episodes: Sequence[Episode],
        result: TrainResult,
        cfg: TrainConfig,
        pretrained: bool,
        start_from: str | None = None,
    ) -> None:
        slug = slugify(name)
        self._manifest["skills"].append(
            SkillInfo(
                name=name,
                description=description,
                n_demos=len(episodes),
                created=_now(),
                adapter={"file": f"skills/{slug}/adapter.safetensors", "sha256": ""}
                if self.model.uses_adapters
                else None,
                stats={"file": f"skills/{slug}/stats.json", "sha256": ""},
                train={
                    "steps": cfg.steps,
                    "seconds": round(result.seconds, 2),
                    "final_loss": result.final_loss,
                    "batch_size": cfg.batch_size,
                    "lr": cfg.lr,
                    "seed": cfg.seed,
                    **({"start_from": start_from} if start_from else {}),
                },
                pretrained=pretrained,
            ).to_json()
        )

    def _commit(self, base: bool = False, skills: Sequence[str] = ()) -> None:
        import hashlib

        files: dict[str, bytes] = {}
        if base:
            files[BASE_FILE] = save(self.model.base_state_dict())
        for entry in self._manifest["skills"]:
            if entry["name"] not in skills:
                continue
            if entry["adapter"] is not None:
                files[entry["adapter"]["file"]] = save(self.model.adapter_state_dict(entry["name"]))
            files[entry["stats"]["file"]] = (
                json.dumps(self.model.stats(entry["name"]).to_json()) + "\n"
            ).encode()
        for rel, data in files.items():
            digest = hashlib.sha256(data).hexdigest()
            if rel == BASE_FILE:
                self._manifest["base"]["sha256"] = digest
            for entry in self._manifest["skills"]:
                for key in ("adapter", "stats"):
                    if entry.get(key) and entry[key]["file"] == rel:
                        entry[key]["sha256"] = digest
        self._manifest["updated"] = _now()
        store.commit(self.root, files, self._manifest)

    def _reload(self) -> None:
        """After a failed or interrupted training run, put the in-memory model back as on disk."""
        fresh = SkillLibrary.open(self.root, device=str(self.device))
        self.model, self._manifest = fresh.model, fresh._manifest


def _stats_of(episodes: Sequence[Episode]) -> NormStats:
    """A skill's normalization stats: over every timestep of its demonstrations."""
    return NormStats.from_arrays([e.obs["state"] for e in episodes], [e.actions for e in episodes])


def episodes_state_action(episodes: Sequence[Episode]) -> tuple[int, int, list[str]]:
    """(state size, action size, cameras) of a list of episodes."""
    ep = episodes[0]
    return int(ep.obs["state"].shape[1]), int(ep.actions.shape[1]), ep.cameras


def policy_spec(
    kind: str,
    preset: str,
    state_dim: int,
    action_dim: int,
    cameras: tuple[str, ...] = (),
    **overrides: Any,
) -> PolicySpec:
    """The spec of a registered policy family ("act-lora", "act", "gmm-lora", ...) at a preset
    size: its config class builds the config (`from_preset`), `recipe_name` picks the recipe."""
    config = policy_class(kind).config_class.from_preset(
        preset, state_dim, action_dim, cameras=tuple(cameras), **overrides
    )
    return PolicySpec(kind=kind, config=config, recipe=recipe_name(preset, config))


def recipe_name(preset: str, config: Any) -> str:
    """The `DEFAULT_RECIPES` entry of a model built from `preset` with `config`."""
    if preset != "cpu":
        return "default"
    return "cpu-vision" if config.cameras and config.train_backbone else "cpu"


class LibraryPolicies:
    """The policy factory of a library folder: `factory(skill)` -> that skill's executor (a
    `colada.protocols.PolicyFactory`, what `envs.rollout.evaluate` takes).

    It pickles as its path and device, so evaluation worker processes can rebuild it; there the
    library is opened once per process (and again if its manifest changed). Given the caller's
    open `library`, it runs that one (in this process; it is not pickled): the same tensors as
    the caller's, so the same actions to the last bit. A library opened afresh acts the same to
    float32 rounding only (its frozen network may take other MKL kernel paths, which depend on
    buffer alignment; tests/skills/test_library.py).
    """

    def __init__(
        self, path: str | Path, device: str = "cpu", library: SkillLibrary | None = None
    ) -> None:
        self.path = str(Path(path).resolve())
        self.device = device
        self._library = library

    def __getstate__(self) -> dict[str, Any]:
        return {"path": self.path, "device": self.device, "_library": None}

    def __call__(self, skill: str) -> Policy:
        if self._library is not None:
            return self._library.policy(skill)
        return _opened(self.path, self.device).policy(skill)


_OPEN: dict[tuple[str, str], tuple[float, SkillLibrary]] = {}


def _opened(path: str, device: str) -> SkillLibrary:
    """The library at `path`, opened once per process (and again if its manifest changed)."""
    manifest = Path(path) / store.MANIFEST
    mtime = manifest.stat().st_mtime if manifest.exists() else 0.0
    cached = _OPEN.get((path, device))
    if cached is None or cached[0] != mtime:
        cached = (mtime, SkillLibrary.open(path, device=device))
        _OPEN[(path, device)] = cached
    return cached[1]
