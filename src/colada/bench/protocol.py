"""The five-fold continual-learning protocol of the seed (sections C.1, C.2).

A cell is (policy, fold). It pretrains a library on the tasks outside the fold (N expert
demonstrations each) and evaluates those skills; then, for each regime r (5 and 50
demonstrations in `paper`), it copies the pretrained library and learns the fold's tasks one
after another from r demonstrations each - ACT-LoRA and GMM-LoRA train a new adapter only,
`act` fine-tunes all its weights (so it forgets) - evaluating after each learning step the
held-out skills learned so far, and at the end every skill.

That gives LIBERO's c_{k,t} (success on task k after learning task t, t >= k) for the held-out
tasks, and success right after pretraining and at the end for the pretrained ones. One
approximation: LIBERO's FWT averages c_{k,k,e} over evaluations during task k's training; we
evaluate once, when its training ends (c_{k,k}).

Demonstrations come from the recording range of layout seeds and every evaluation from the
evaluation range (envs/seeds.py, through `record_demos` and `evaluate`), so no skill is ever
measured on a layout it was taught from; each cell's result lists the seeds it evaluated on
(`eval_seeds`).

A cell saves its pretrained library and each finished regime, so an interrupted cell resumes
at the first unfinished stage; the cell's result is one JSON file (see runner.py).
"""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from colada.errors import ConfigError
from colada.train.trainer import TrainConfig

POLICIES = ("act-lora", "act", "gmm-lora")
Status = Callable[[str], None]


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
    from dataclasses import asdict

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
    from colada.envs import get_suite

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


# -- folds ----------------------------------------------------------------------------------
def suite_folds(suite: str) -> list[tuple[str, ...]]:
    """The suite's folds; a suite without folds (cw10) gets 5 folds of every 5th task."""
    from colada.envs import get_suite

    spec = get_suite(suite)
    if spec.folds:
        return [tuple(f) for f in spec.folds]
    names = spec.task_names
    parts = min(5, len(names))
    return [tuple(names[k::parts]) for k in range(parts)]


@dataclass(frozen=True)
class Cell:
    """One (policy, fold) unit of work and the tasks it trains on."""

    suite: str
    policy: str
    fold: int
    pretrain_tasks: tuple[str, ...]
    held_out: tuple[str, ...]

    @property
    def name(self) -> str:
        return f"{self.policy}_fold{self.fold}"


def plan_cells(suite: str, preset: BenchPreset, policies: Sequence[str]) -> list[Cell]:
    """Every cell of a run, fold-major."""
    from colada.envs import get_suite

    for p in policies:
        if p not in preset.recipes:
            raise ConfigError(
                f"unknown policy '{p}' for the benchmark (known: {', '.join(preset.recipes)})"
            )
    spec = get_suite(suite)
    folds = suite_folds(suite)
    chosen = preset.folds or tuple(range(1, len(folds) + 1))
    cells = []
    for k in chosen:
        if not 1 <= k <= len(folds):
            raise ConfigError(
                f"suite '{suite}' has folds 1..{len(folds)}, preset '{preset.name}' asks for {k}"
            )
        held = folds[k - 1][: preset.max_heldout_tasks]
        others = [t for t in spec.task_names if t not in folds[k - 1]]
        if preset.max_pretrain_tasks is not None:
            # The shortest episodes first (stable in suite order): the cheapest to roll out.
            others = sorted(others, key=lambda t: spec.task(t).max_steps)[
                : preset.max_pretrain_tasks
            ]
            others = [t for t in spec.task_names if t in others]
        if not others:
            raise ConfigError(f"suite '{suite}' fold {k} leaves no task to pretrain on")
        cells += [Cell(suite, p, k, tuple(others), tuple(held)) for p in policies]
    return cells


# -- one cell -------------------------------------------------------------------------------
class LibraryPolicies:
    """A picklable policy factory over a library folder: `factory(task)` -> that skill's runner.

    The library opens once per process (in rollout workers too); the open library is not pickled.
    """

    def __init__(self, path: str | Path, device: str = "cpu", library: Any = None) -> None:
        self.path = str(path)
        self.device = device
        self._library = library

    def __getstate__(self) -> dict[str, Any]:
        return {"path": self.path, "device": self.device, "_library": None}

    def __call__(self, task: str) -> Any:
        if self._library is None:
            from colada.skills.library import SkillLibrary

            self._library = SkillLibrary.open(self.path, device=self.device)
        return self._library.policy(task)


def _env_options(preset: BenchPreset) -> Any:
    from colada.envs import EnvOptions

    return EnvOptions(cameras=tuple(preset.cameras), image_size=preset.image_size, seed=preset.seed)


def cell_demos(
    cell: Cell, preset: BenchPreset, demo_cache: Path
) -> tuple[dict[str, list], dict[str, list]]:
    """(pretraining demos per task, held-out demos per task), recorded once into `demo_cache`."""
    from colada.agents.pretraining import demonstrations

    opts = _env_options(preset)
    pre = {
        t: demonstrations(
            cell.suite, t, preset.pretrain_demos, opts, seed=preset.seed, demo_cache=demo_cache
        )
        for t in cell.pretrain_tasks
    }
    held = {
        t: demonstrations(
            cell.suite, t, max(preset.regimes), opts, seed=preset.seed, demo_cache=demo_cache
        )
        for t in cell.held_out
    }
    return pre, held


def _evaluate(
    library: Any,
    path: Path,
    cell: Cell,
    tasks: Sequence[str],
    preset: BenchPreset,
    seeds: dict[str, list[int]],
) -> dict[str, float]:
    """Success per task; the layout seeds each task was evaluated on go into `seeds`."""
    from colada.envs.rollout import evaluate

    factory = LibraryPolicies(
        path, str(library.device), library if preset.eval_workers == 1 else None
    )
    res = evaluate(
        factory,
        cell.suite,
        list(tasks),
        preset.rollouts,
        _env_options(preset),
        workers=preset.eval_workers,
        seed=preset.seed,
        max_steps=preset.max_steps,
    )
    seeds.update({t: list(s["seeds"]) for t, s in res["skills"].items()})
    return {t: float(s["success_rate"]) for t, s in res["skills"].items()}


def run_cell(
    cell: Cell,
    preset: BenchPreset,
    work: Path,
    demo_cache: Path,
    threads: int = 0,
    status: Status | None = None,
) -> dict[str, Any]:
    """Run one cell in this process; returns its result (runner.py writes it as JSON).

    `work` holds the cell's libraries and finished stages, so a rerun resumes where it stopped.
    `threads` > 0 sets torch's thread count (cells running side by side must not oversubscribe).
    """
    import torch

    previous = torch.get_num_threads()
    if threads > 0:
        torch.set_num_threads(threads)
    try:
        return _run_cell(cell, preset, work, demo_cache, status)
    finally:
        torch.set_num_threads(previous)  # an inline cell leaves the caller's setting as it was


def _run_cell(
    cell: Cell, preset: BenchPreset, work: Path, demo_cache: Path, status: Status | None
) -> dict[str, Any]:
    import json

    import torch

    from colada.io import write_json_atomic
    from colada.skills.build import policy_spec
    from colada.skills.library import SkillLibrary

    say = status or (lambda _msg: None)
    recipe = preset.recipes[cell.policy]
    work.mkdir(parents=True, exist_ok=True)
    seconds: dict[str, float] = {}
    t0 = time.perf_counter()
    pre_demos, held_demos = cell_demos(cell, preset, demo_cache)
    seconds["demos"] = time.perf_counter() - t0

    descriptions = _descriptions(cell.suite)
    pre_path, pre_done = work / "pretrained", work / "pretrained.json"
    if pre_done.exists():
        stage = json.loads(pre_done.read_text())
        lib = SkillLibrary.open(pre_path, device=preset.device)
    else:
        first = next(iter(pre_demos.values()))[0]
        size = {"image_size": preset.image_size} if preset.cameras else {}
        spec = policy_spec(
            cell.policy,
            recipe.model_preset,
            int(first.obs["state"].shape[1]),
            int(first.actions.shape[1]),
            cameras=tuple(preset.cameras),
            **{**recipe.overrides, **size},
        )
        lib = SkillLibrary.create(pre_path, spec, device=preset.device, overwrite=True)
        say(f"{cell.name}: pretraining on {len(cell.pretrain_tasks)} tasks")
        t = time.perf_counter()
        train = replace(recipe.pretrain, seed=preset.seed)
        result = lib.pretrain(
            {k: (descriptions[k], v) for k, v in pre_demos.items()}, train=train, progress=False
        )
        train_s = time.perf_counter() - t
        say(f"{cell.name}: evaluating {len(cell.pretrain_tasks)} pretrained skills")
        t = time.perf_counter()
        eval_seeds: dict[str, list[int]] = {}
        after = _evaluate(lib, pre_path, cell, cell.pretrain_tasks, preset, eval_seeds)
        stage = {
            "after_pretrain": after,
            "eval_seeds": eval_seeds,
            "pretrain_loss": result.final_loss,
            "seconds": {"pretrain_train": train_s, "pretrain_eval": time.perf_counter() - t},
            "parameter_share": lib.parameter_share(),
        }
        write_json_atomic(pre_done, stage)
    seconds.update(stage["seconds"])

    regimes: dict[str, Any] = {}
    for r in preset.regimes:
        done = work / f"regime{r}.json"
        if done.exists():
            regimes[str(r)] = json.loads(done.read_text())
            continue
        regimes[str(r)] = _run_regime(
            cell, preset, recipe, r, pre_path, work / f"regime{r}", held_demos, descriptions, say
        )
        write_json_atomic(done, regimes[str(r)])
    for r, res in regimes.items():
        for k, v in res["seconds"].items():
            seconds[f"regime{r}_{k}"] = v
    return {
        "suite": cell.suite,
        "policy": cell.policy,
        "fold": cell.fold,
        "preset": preset.name,
        "pretrain_tasks": list(cell.pretrain_tasks),
        "held_out": list(cell.held_out),
        "after_pretrain": stage["after_pretrain"],
        "pretrain_loss": stage["pretrain_loss"],
        "parameter_share": stage["parameter_share"],
        "regimes": regimes,
        "eval_seeds": {
            **stage.get("eval_seeds", {}),
            **{k: v for r in regimes.values() for k, v in r.get("eval_seeds", {}).items()},
        },
        "seconds": {k: round(v, 2) for k, v in seconds.items()},
        "threads": torch.get_num_threads(),
        "pid": os.getpid(),
    }


def _run_regime(
    cell: Cell,
    preset: BenchPreset,
    recipe: PolicyRecipe,
    r: int,
    pre_path: Path,
    path: Path,
    held_demos: dict[str, list],
    descriptions: dict[str, str],
    say: Status,
) -> dict[str, Any]:
    """Learn the held-out tasks in order from `r` demos each on a copy of the pretrained library."""
    from colada.skills.library import SkillLibrary

    if path.exists():  # an interrupted earlier attempt: start the regime over from the copy
        shutil.rmtree(path)
    shutil.copytree(pre_path, path)
    lib = SkillLibrary.open(path, device=preset.device)
    steps: list[dict[str, float]] = []
    learn_s = eval_s = 0.0
    losses = {}
    seeds: dict[str, list[int]] = {}
    for t, task in enumerate(cell.held_out):
        say(f"{cell.name}: learning {task} from {r} demos ({t + 1}/{len(cell.held_out)})")
        t0 = time.perf_counter()
        result = lib.learn(
            task,
            descriptions[task],
            held_demos[task][:r],
            train=replace(recipe.learn, seed=preset.seed + t),
            progress=False,
        )
        learn_s += time.perf_counter() - t0
        losses[task] = result.final_loss
        t0 = time.perf_counter()
        steps.append(_evaluate(lib, path, cell, cell.held_out[: t + 1], preset, seeds))  # row t of c_{k,t}
        eval_s += time.perf_counter() - t0
    say(f"{cell.name}: evaluating the pretrained skills after learning from {r} demos")
    t0 = time.perf_counter()
    final = {**_evaluate(lib, path, cell, cell.pretrain_tasks, preset, seeds), **steps[-1]}
    eval_s += time.perf_counter() - t0
    return {
        "steps": steps,
        "final": final,
        "learn_loss": losses,
        "eval_seeds": seeds,
        "seconds": {"learn": learn_s, "eval": eval_s},
    }


def _descriptions(suite: str) -> dict[str, str]:
    from colada.envs import get_suite

    spec = get_suite(suite)
    return {t: spec.task(t).description for t in spec.task_names}
