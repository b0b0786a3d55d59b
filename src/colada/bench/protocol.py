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

This module runs one cell; the presets are in presets.py and the planning of cells in cells.py.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import torch

from colada.bench.cells import Cell
from colada.bench.presets import BenchPreset, PolicyRecipe
from colada.envs import EnvOptions, get_suite
from colada.envs.record import demonstrations
from colada.envs.rollout import evaluate
from colada.io import write_json_atomic
from colada.skills.build import image_overrides, policy_spec, state_overrides
from colada.skills.library import LibraryPolicies, PolicySpec, SkillLibrary

Status = Callable[[str], None]


def _env_options(preset: BenchPreset) -> EnvOptions:
    return EnvOptions(
        cameras=tuple(preset.cameras),
        image_size=preset.image_size,
        seed=preset.seed,
        object_state=preset.object_state,
        goal=preset.goal,
        control=preset.control,
    )


def cell_demos(
    cell: Cell, preset: BenchPreset, demo_cache: Path
) -> tuple[dict[str, list], dict[str, list]]:
    """(pretraining demos per task, held-out demos per task), recorded once into `demo_cache`."""
    opts = _env_options(preset)
    pre = {
        t: demonstrations(
            cell.suite,
            t,
            preset.pretrain_demos,
            opts,
            seed=preset.seed,
            noise=preset.demo_noise,
            demo_cache=demo_cache,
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
    static: bool = False,
) -> dict[str, float]:
    """Success per task; the layout seeds each task was evaluated on go into `seeds`.
    `static`: every rollout from the task's first evaluation layout (the seed's static starts)."""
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
        static=static,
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
    previous = torch.get_num_threads()
    if threads > 0:
        torch.set_num_threads(threads)
    try:
        return _run_cell(cell, preset, work, demo_cache, status)
    finally:
        torch.set_num_threads(previous)  # an inline cell leaves the caller's setting as it was


def cell_spec(cell: Cell, preset: BenchPreset, state_dim: int, action_dim: int) -> PolicySpec:
    """The policy a cell pretrains: its family at the recipe's size, with the preset's cameras
    and, where the suite's state lists objects and the preset wants it, one token per object."""
    recipe = preset.recipes[cell.policy]
    images = image_overrides(tuple(preset.cameras), preset.image_size, preset.backbone)
    objects = get_suite(cell.suite).state_objects if preset.object_state else ()
    tokens = state_overrides(cell.policy, objects if preset.object_tokens else ())
    return policy_spec(
        cell.policy,
        recipe.model_preset,
        int(state_dim),
        int(action_dim),
        cameras=tuple(preset.cameras),
        **{**recipe.overrides, **images, **tokens},
    )


def _run_cell(
    cell: Cell, preset: BenchPreset, work: Path, demo_cache: Path, status: Status | None
) -> dict[str, Any]:
    say = status or (lambda _msg: None)
    recipe = preset.recipes[cell.policy]
    work.mkdir(parents=True, exist_ok=True)
    seconds: dict[str, float] = {}
    cpu0 = time.process_time()  # this process's CPU time: the cell's cost on a quiet core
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
        spec = cell_spec(cell, preset, first.obs["state"].shape[1], first.actions.shape[1])
        lib = SkillLibrary.create(pre_path, spec, device=preset.device, overwrite=True)
        say(f"{cell.name}: pretraining on {len(cell.pretrain_tasks)} tasks")
        t = time.perf_counter()
        frames = sum(len(e.actions) for eps in pre_demos.values() for e in eps)
        train = replace(preset.train_config(recipe, "pretrain", frames), seed=preset.seed)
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
            "pretrain_steps": train.steps,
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
        "pretrain_steps": stage.get("pretrain_steps"),
        "parameter_share": stage["parameter_share"],
        "regimes": regimes,
        "eval_seeds": {
            **stage.get("eval_seeds", {}),
            **{k: v for r in regimes.values() for k, v in r.get("eval_seeds", {}).items()},
        },
        "seconds": {k: round(v, 2) for k, v in seconds.items()},
        "cpu_seconds_this_invocation": round(time.process_time() - cpu0, 2),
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
    if path.exists():  # an interrupted earlier attempt: start the regime over from the copy
        shutil.rmtree(path)
    shutil.copytree(pre_path, path)
    lib = SkillLibrary.open(path, device=preset.device)
    steps: list[dict[str, float]] = []
    learn_s = eval_s = 0.0
    losses = {}
    learn_steps: dict[str, int] = {}
    seeds: dict[str, list[int]] = {}
    for t, task in enumerate(cell.held_out):
        say(f"{cell.name}: learning {task} from {r} demos ({t + 1}/{len(cell.held_out)})")
        t0 = time.perf_counter()
        demos = held_demos[task][:r]
        train = preset.train_config(recipe, "learn", sum(len(e.actions) for e in demos), r)
        result = lib.learn(
            task,
            descriptions[task],
            demos,
            train=replace(train, seed=preset.seed + t),
            progress=False,
        )
        learn_s += time.perf_counter() - t0
        losses[task] = result.final_loss
        learn_steps[task] = train.steps
        t0 = time.perf_counter()
        static = preset.starts(r) == "static"
        steps.append(
            _evaluate(lib, path, cell, cell.held_out[: t + 1], preset, seeds, static)
        )  # row t of c_{k,t}
        eval_s += time.perf_counter() - t0
    say(f"{cell.name}: evaluating the pretrained skills after learning from {r} demos")
    t0 = time.perf_counter()
    final = {**_evaluate(lib, path, cell, cell.pretrain_tasks, preset, seeds), **steps[-1]}
    eval_s += time.perf_counter() - t0
    return {
        "steps": steps,
        "final": final,
        "learn_loss": losses,
        "learn_steps": learn_steps,
        "starts": preset.starts(r),
        "eval_seeds": seeds,
        "seconds": {"learn": learn_s, "eval": eval_s},
    }


def _descriptions(suite: str) -> dict[str, str]:
    spec = get_suite(suite)
    return {t: spec.task(t).description for t in spec.task_names}
