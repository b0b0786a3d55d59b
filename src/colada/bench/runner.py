"""Running a benchmark: demonstrations first, then cells in parallel processes (or on a Ray
cluster), each cell's result written atomically to `out/cells/<policy>_fold<k>.json` so that a
rerun skips finished cells; then results.json, tables.md, plots and a README.

    out/
      results.json  tables.md  success.png  forgetting.png  README.md  config.json
      cells/<policy>_fold<k>.json       finished cells (a rerun skips these)
      work/<policy>_fold<k>/            libraries and finished stages of running cells
      demos/                            recorded expert demonstrations (reused)
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import json
import multiprocessing
import os
import platform
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from colada.bench import metrics, plots, tables
from colada.bench.cells import Cell, plan_cells
from colada.bench.presets import POLICIES, PRESETS, BenchPreset, get_preset
from colada.bench.protocol import cell_demos, run_cell
from colada.envs import get_suite
from colada.errors import ColadaError, ConfigError
from colada.io import write_bytes_atomic, write_json_atomic

Status = Callable[[str], None]


def _cell_entry(cell: Cell, preset: BenchPreset, out: str, threads: int) -> dict[str, Any]:
    """Process entry point: run one cell and write its JSON (spawned workers and Ray tasks)."""
    root = Path(out)
    result = run_cell(cell, preset, root / "work" / cell.name, root / "demos", threads=threads)
    write_json_atomic(root / "cells" / f"{cell.name}.json", result)
    return result


def _record_demos(cells: Sequence[Cell], preset: BenchPreset, out: Path, say: Status) -> float:
    """Record every demonstration the cells need, once, before cells start (no two processes
    record the same file)."""
    t0 = time.perf_counter()
    seen: set[tuple[str, ...]] = set()
    for cell in cells:
        key = (*cell.pretrain_tasks, "|", *cell.held_out)
        if key in seen:
            continue
        seen.add(key)
        say(
            f"demonstrations for fold {cell.fold}: {len(cell.pretrain_tasks)} x {preset.pretrain_demos} "
            f"pretraining, {len(cell.held_out)} x {max(preset.regimes)} held out"
        )
        cell_demos(cell, preset, out / "demos")
    return time.perf_counter() - t0


def run_bench(
    suite: str,
    preset: str | BenchPreset,
    out: str | Path,
    *,
    policies: Sequence[str] = POLICIES,
    workers: int = 0,
    threads: int = 0,
    ray_address: str | None = None,
    status: Status | None = None,
) -> dict[str, Any]:
    """Run (or resume) a benchmark into `out`; returns the results.json object.

    `workers` cells run side by side in spawned processes (0: one per core, at most the number
    of cells), each with `threads` torch threads (0: its share of the cores). With `ray_address`,
    cells are Ray tasks instead ("local": a local Ray instance, or the one already initialized).
    """
    say = status or (lambda _msg: None)
    cfg = get_preset(preset, suite) if isinstance(preset, str) else preset
    root = Path(out)
    root.mkdir(parents=True, exist_ok=True)
    config_path = root / "config.json"
    config = {"suite": suite, "policies": list(policies), "preset": cfg.to_json()}
    if config_path.exists():
        previous = json.loads(config_path.read_text())
        if not _same_settings(previous, config):
            raise ConfigError(
                f"{config_path}: this folder holds a run with other settings; use another --out"
            )
    else:
        write_json_atomic(config_path, config)

    cells = plan_cells(suite, cfg, policies)
    started = time.perf_counter()
    load_start = _machine()["load_average"]
    demo_s = _record_demos(cells, cfg, root, say)
    pending = [c for c in cells if not (root / "cells" / f"{c.name}.json").exists()]
    if len(pending) < len(cells):
        say(f"resuming: {len(cells) - len(pending)} of {len(cells)} cells already finished")
    cores = os.cpu_count() or 1
    # One process per core, one torch thread each: on a shared 2-core machine two threads per
    # process spin against each other (a training step measured 20x slower than with one).
    n = max(1, min(workers or cores, len(pending) or 1))
    threads = threads or max(1, cores // n)
    if pending:
        if ray_address:
            _run_ray(pending, cfg, root, ray_address, threads, say)
        elif n == 1:
            for cell in pending:
                say(f"cell {cell.name}")
                _cell_entry(cell, cfg, str(root), threads)
        else:
            _run_processes(pending, cfg, root, n, threads, say)
    cell_results = [json.loads((root / "cells" / f"{c.name}.json").read_text()) for c in cells]
    res = metrics.results(suite, cfg.to_json(), cell_results, get_suite(suite).task_names)
    res["run"] = {
        "command": command_line(suite, cfg, policies),
        "machine": _machine(),
        "workers": n,
        "threads_per_cell": threads,
        "load_average_start": load_start,
        "demos_seconds": round(demo_s, 2),
        "seconds_this_invocation": round(time.perf_counter() - started, 2),
        "cells": [c.name for c in cells],
        "resumed_cells": len(cells) - len(pending),
    }
    write_json_atomic(root / "results.json", res)
    write_bytes_atomic(root / "tables.md", tables.markdown(res).encode())
    plots.write_plots(res, root)
    write_bytes_atomic(root / "README.md", _readme(res, policies).encode())
    return res


def _same_settings(previous: dict[str, Any], config: dict[str, Any]) -> bool:
    """Whether a folder's config.json describes this run. A preset field the folder's run did
    not have yet counts as unchanged while it holds its default (the run behaved that way)."""
    defaults = {
        f.name: list(f.default) if isinstance(f.default, tuple) else f.default
        for f in dataclasses.fields(BenchPreset)
    }
    mine = dict(config["preset"])
    for key in set(mine) - set(previous.get("preset", {})):
        if key in defaults and mine[key] == defaults[key]:
            del mine[key]
    return previous == {**config, "preset": mine}


def _run_processes(
    cells: Sequence[Cell], cfg: BenchPreset, root: Path, n: int, threads: int, say: Status
) -> None:
    # spawn: torch and EGL contexts do not survive fork.
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=n, mp_context=ctx) as pool:
        futures = {pool.submit(_cell_entry, c, cfg, str(root), threads): c for c in cells}
        say(f"running {len(cells)} cells in {n} processes ({threads} thread(s) each)")
        for fut in as_completed(futures):
            cell = futures[fut]
            fut.result()  # a failed cell fails the run; finished cells stay on disk
            say(f"cell {cell.name} finished")


def _run_ray(
    cells: Sequence[Cell], cfg: BenchPreset, root: Path, address: str, threads: int, say: Status
) -> None:
    try:
        import ray
    except ImportError:
        raise ColadaError("--ray needs Ray (pip install 'colada[ray]')") from None
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(
            address=None if address == "local" else address,
            ignore_reinit_error=True,
            include_dashboard=False,
            log_to_driver=False,
        )
    try:
        remote = ray.remote(num_cpus=threads)(_cell_entry)
        refs = {remote.remote(c, cfg, str(root.resolve()), threads): c for c in cells}
        say(f"running {len(cells)} cells on Ray ({address})")
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            ray.get(done[0])
            say(f"cell {refs[done[0]].name} finished")
    finally:
        if started_here:
            ray.shutdown()


def command_line(suite: str, preset: BenchPreset, policies: Sequence[str]) -> str:
    """The `colada bench` command that runs this preset: its name plus the override flags that
    make it differ from the named preset (`--out` and the process flags aside)."""
    parts = ["colada bench", "--suite", suite, "--preset", preset.name]
    base = PRESETS.get(preset.name)
    if base is not None:
        if preset.pretrain_demos != base.pretrain_demos:
            parts += ["--demos", str(preset.pretrain_demos)]
        if preset.regimes != base.regimes:
            parts += ["--regimes", *map(str, preset.regimes)]
        if preset.rollouts != base.rollouts:
            parts += ["--rollouts", str(preset.rollouts)]
        if preset.control != base.control:
            parts += ["--control", str(preset.control)]
        if preset.folds != base.folds:
            parts += ["--folds", *map(str, preset.folds or ())]
        if base.goal and not preset.goal:
            parts.append("--no-goal")
    if tuple(policies) != POLICIES:
        parts += ["--policies", *policies]
    return " ".join(parts)


def _machine() -> dict[str, Any]:
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    return {
        "system": f"{platform.system()} {platform.release()}",
        "cpu": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "python": sys.version.split()[0],
        # The 1/5/15-minute load average when the results were written: above the core count,
        # other jobs shared the machine and wall times are pessimistic.
        "load_average": None if load is None else [round(x, 2) for x in load],
    }


def _readme(res: dict[str, Any], policies: Sequence[str]) -> str:
    cfg = res["config"]
    run = res["run"]
    cpu = platform.processor() or platform.machine()
    limit = (
        ""
        if cfg["max_pretrain_tasks"] is None
        else f" (at most {cfg['max_pretrain_tasks']} pretraining tasks)"
    )
    cmd = run["command"]
    epochs = (
        "steps as in config.json's recipes"
        if cfg.get("pretrain_epochs") is None and cfg.get("learn_epochs") is None
        else f"pretraining {cfg.get('pretrain_epochs') or 'recipe steps'} epochs; per regime "
        f"{cfg.get('learn_epochs') or 'recipe steps'} epochs"
    )
    static = cfg.get("static_regimes") or []
    starts = (
        f"static (one fixed unseen layout) for the new skills of regimes {static}, randomized elsewhere"
        if static
        else "randomized: every rollout from its own unseen layout"
    )
    lines = [
        f"# Benchmark output: {res['suite']}, preset {res['preset']}",
        "",
        f"Produced by `{cmd}` (COLADA's five-fold continual-learning protocol, src/colada/bench/) on "
        f"{dt.datetime.now(dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}, {platform.system()} {cpu}, "
        f"{os.cpu_count()} cores, Python {sys.version.split()[0]}.",
        "",
        f"- folds: {cfg['folds'] or 'all'}; pretraining demonstrations per task: {cfg['pretrain_demos']}{limit}",
        f"- regimes (demonstrations per new skill): {cfg['regimes']}; rollouts per skill: {cfg['rollouts']}",
        f"- observations: {_observations(cfg)}"
        + (f"; control: {cfg['control']}" if cfg.get("control") else ""),
        f"- training length: {epochs}",
        f"- evaluation starts: {starts}",
        f"- cells run in {run['workers']} process(es), {run['threads_per_cell']} torch thread(s) each; "
        f"{run['resumed_cells']} cell(s) reused from an earlier invocation; this invocation took "
        f"{run['seconds_this_invocation']:.0f} s (demonstrations {run['demos_seconds']:.0f} s); "
        f"load average when it ended: {run['machine']['load_average']}",
        "",
        "Files: `results.json` (all metrics, per-fold timings under `policies.*.seconds`), `tables.md`, "
        "`success.png`, `forgetting.png`, `config.json` (the exact settings), `cells/` (one JSON per "
        "(policy, fold) cell: rerunning the command skips these), `work/` (libraries), `demos/`.",
        "",
    ]
    return "\n".join(lines)


def _observations(cfg: dict) -> str:
    if cfg.get("object_state", True):
        state = "state"
    elif cfg.get("goal", True):
        state = "proprioception and the goal position (no object poses)"
    else:
        state = "proprioception only (no object or goal poses)"
    if not cfg["cameras"]:
        return state + " only" if state == "state" else state
    backbone = f", {cfg['backbone']} backbone" if cfg.get("backbone") else ""
    return f"cameras {', '.join(cfg['cameras'])} at {cfg['image_size']} px{backbone} + {state}"
