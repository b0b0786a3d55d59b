"""The continual-learning benchmark: five-fold protocol, metrics, tables, plots, parallel runner."""

from colada.bench.cells import Cell, plan_cells
from colada.bench.presets import POLICIES, PRESETS, BenchPreset, PolicyRecipe, get_preset
from colada.bench.protocol import run_cell
from colada.bench.runner import run_bench

__all__ = [
    "POLICIES",
    "PRESETS",
    "BenchPreset",
    "Cell",
    "PolicyRecipe",
    "get_preset",
    "plan_cells",
    "run_bench",
    "run_cell",
]
