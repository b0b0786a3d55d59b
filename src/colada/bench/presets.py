"""The benchmark's presets: every knob of one run, and how each policy family is built and trained.

`quick` fits a 2-core CPU, `paper` is the seed's full protocol for a GPU, `tiny` is a smoke test
of the whole pipeline in seconds. `get_preset` adapts one to a suite.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from typing import Any

from colada.envs import get_suite
from colada.errors import ConfigError
from colada.train.trainer import TrainConfig

POLICIES = ("act-lora", "act", "gmm-lora")


@dataclass(frozen=True)
class PolicyRecipe:
    """How the benchmark builds and trains one policy family."""

    model_preset: str
    pretrain: TrainConfig
    learn: TrainConfig
    overrides: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class BenchPreset:
    """Every knob of one benchmark run. `quick` and `paper` are in PRESETS."""

    name: str
    pretrain_demos: int
    regimes: tuple[int, ...]
    rollouts: int
    recipes: dict[str, PolicyRecipe]
    folds: tuple[int, ...] | None = None  # None: all folds of the suite
    max_pretrain_tasks: int | None = None  # None: every task outside the fold
    max_heldout_tasks: int | None = None  # None: every task of the fold
    cameras: tuple[str, ...] = ()
    image_size: int = 128
    object_state: bool = True  # False: proprioception only (with cameras: the policy sees only)
    goal: bool = True  # False: no goal position in the state either (where the suite has one)
    backbone: str | None = None  # None: the model preset's image backbone
    max_steps: int | None = None  # None: each task's own step limit
    device: str = "auto"
    eval_workers: int = 1
    seed: int = 0

    def __post_init__(self) -> None:
        if self.pretrain_demos < 1 or self.rollouts < 1:
            raise ConfigError(f"preset '{self.name}': pretrain_demos and rollouts must be >= 1")
        if not self.regimes or min(self.regimes) < 1:
            raise ConfigError(
                f"preset '{self.name}': regimes must be positive demonstration counts, got {self.regimes}"
            )

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "pretrain_demos": self.pretrain_demos,
            "regimes": list(self.regimes),
            "rollouts": self.rollouts,
            "folds": None if self.folds is None else list(self.folds),
            "max_pretrain_tasks": self.max_pretrain_tasks,
            "max_heldout_tasks": self.max_heldout_tasks,
            "cameras": list(self.cameras),
            "image_size": self.image_size,
            "object_state": self.object_state,
            "goal": self.goal,
            "backbone": self.backbone,
            "max_steps": self.max_steps,
            "device": self.device,
            "eval_workers": self.eval_workers,
            "seed": self.seed,
            "recipes": {
                k: {
                    "model_preset": r.model_preset,
                    "overrides": dict(r.overrides),
                    "pretrain": _train_json(r.pretrain),
                    "learn": _train_json(r.learn),
                }
                for k, r in self.recipes.items()
            },
        }


def _train_json(cfg: TrainConfig) -> dict[str, Any]:
    return asdict(cfg)


# The quick ACT: the cpu preset's sizes (2/2/2 layers, chunk 10), pinned here so quick tables stay
# comparable if the preset changes. A training step costs ~45 ms on
# one loaded core instead of ~190 ms, which is what lets three policies fit in 20 minutes.
_QUICK_ACT = dict(n_vae_layers=2, n_encoder_layers=2, n_decoder_layers=2, chunk_size=10)
_QUICK_GMM = dict(n_layers=2)
_TINY_ACT = dict(
    d_model=32,
    n_heads=2,
    ff_dim=64,
    n_vae_layers=1,
    n_encoder_layers=1,
    n_decoder_layers=1,
    chunk_size=5,
    dropout=0.0,
)
_TINY_GMM = dict(
    d_model=32,
    n_heads=2,
    ff_dim=64,
    n_layers=1,
    head_hidden=64,
    history=3,
    chunk_size=5,
    dropout=0.0,
)


def _recipes(
    pre: TrainConfig,
    learn_lora: TrainConfig,
    learn_full: TrainConfig,
    model: dict[str, str],
    act_kw: dict[str, Any],
    gmm_kw: dict[str, Any],
) -> dict[str, PolicyRecipe]:
    # Full fine-tuning of `act` uses the pretraining learning rate: the adapters' 1e-3 would
    # wreck a whole network; the adapters start at zero and need the larger step.
    return {
        "act-lora": PolicyRecipe(model["act"], pre, learn_lora, act_kw),
        "act": PolicyRecipe(model["act"], pre, learn_full, act_kw),
        "gmm-lora": PolicyRecipe(model["gmm"], pre, learn_lora, gmm_kw),
    }


PRESETS: dict[str, BenchPreset] = {
    # 2-core CPU, state observations, <= 20 minutes on mw-rlb15: fold 1 only, its 3 tasks learned
    # from 5 and 20 demonstrations, 3 pretrained tasks (those of the other folds with the
    # shortest step limits), 20 demonstrations each, 5 rollouts per skill.
    "quick": BenchPreset(
        name="quick",
        pretrain_demos=20,
        regimes=(5, 20),
        rollouts=5,
        folds=(1,),
        max_pretrain_tasks=3,
        device="cpu",
        recipes=_recipes(
            TrainConfig(steps=1200, batch_size=32, lr=3e-4, warmup_steps=50),
            TrainConfig(steps=400, batch_size=32, lr=1e-3),
            TrainConfig(steps=400, batch_size=32, lr=3e-4),
            {"act": "cpu", "gmm": "cpu"},
            _QUICK_ACT,
            _QUICK_GMM,
        ),
    ),
    # `quick` seeing: the same cells with the corner and gripper cameras at 64 px and the hand's
    # own position and gripper only (no object or goal poses), the policy's CNN trained with the
    # base (policies/backbone.py `conv`); learning a skill reads its cached features.
    "quick-vision": BenchPreset(
        name="quick-vision",
        pretrain_demos=20,
        regimes=(5, 20),
        rollouts=5,
        folds=(1,),
        max_pretrain_tasks=3,
        cameras=("corner", "gripperPOV"),
        image_size=64,
        object_state=False,
        goal=False,
        backbone="conv",
        device="cpu",
        recipes=_recipes(
            TrainConfig(steps=2000, batch_size=32, lr=1e-3, lr_backbone=1e-3, warmup_steps=50),
            TrainConfig(steps=400, batch_size=32, lr=1e-3),
            TrainConfig(steps=400, batch_size=32, lr=3e-4, lr_backbone=3e-4),
            {"act": "cpu", "gmm": "cpu"},
            _QUICK_ACT,
            _QUICK_GMM,
        ),
    ),
    # The full protocol, for a GPU: every fold, all other tasks pretrained from 50 demonstrations,
    # regimes 5 and 50, 20 rollouts, two 128 px cameras, the seed's model sizes.
    "paper": BenchPreset(
        name="paper",
        pretrain_demos=50,
        regimes=(5, 50),
        rollouts=20,
        cameras=("corner", "gripperPOV"),
        image_size=128,
        device="auto",
        eval_workers=4,
        recipes=_recipes(
            TrainConfig(steps=20000, batch_size=8, lr=1e-4, warmup_steps=500),
            TrainConfig(steps=5000, batch_size=8, lr=1e-3),
            TrainConfig(steps=5000, batch_size=8, lr=1e-4),
            {"act": "rlbench", "gmm": "rlbench"},
            {},
            {},
        ),
    ),
    # A smoke test of the whole pipeline in seconds (tests use it); its numbers mean nothing.
    "tiny": BenchPreset(
        name="tiny",
        pretrain_demos=2,
        regimes=(1, 2),
        rollouts=1,
        folds=(1,),
        max_pretrain_tasks=1,
        max_heldout_tasks=2,
        max_steps=15,
        device="cpu",
        recipes=_recipes(
            TrainConfig(steps=6, batch_size=4, lr=1e-3),
            TrainConfig(steps=4, batch_size=4, lr=1e-3),
            TrainConfig(steps=4, batch_size=4, lr=1e-3),
            {"act": "cpu", "gmm": "cpu"},
            _TINY_ACT,
            _TINY_GMM,
        ),
    ),
}
# Model sizes for suites whose scenes are LIBERO-like rather than RLBench-like.
_LIBERO_LIKE = ("mw-goal10", "kitchen")


def get_preset(name: str, suite: str) -> BenchPreset:
    """The named preset, adapted to the suite: the paper's LIBERO model sizes for LIBERO-like
    suites, and for `paper` a scene camera plus a wrist camera that the suite has."""
    if name not in PRESETS:
        raise ConfigError(f"unknown benchmark preset '{name}' (known: {', '.join(PRESETS)})")
    preset = PRESETS[name]
    if name == "paper" and suite in _LIBERO_LIKE:
        recipes = {k: replace(r, model_preset="libero") for k, r in preset.recipes.items()}
        preset = replace(preset, recipes=recipes)
    if preset.cameras:
        available = get_suite(suite).cameras
        if not set(preset.cameras) <= set(available):
            scene = next(
                (c for c in ("corner", "agentview", "front") if c in available), available[0]
            )
            wrist = next(
                (c for c in ("gripperPOV", "eye_in_hand", "wrist") if c in available), available[-1]
            )
            preset = replace(preset, cameras=tuple(dict.fromkeys((scene, wrist))))
    return preset
