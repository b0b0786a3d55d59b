"""Scripted experts for the kitchen skills.

Each expert is a function of the scene's current state (no memory), so it recovers from
perturbations and can take over in the middle of a skill, which is what a simulated
teleoperator needs. Motions go through fixed waypoints: above the object at a travel height,
then down a cone (descending as the remaining horizontal distance shrinks) to a grasp, release,
dip or stroke point. Tools follow their pre-specified route: holder, butter dish or cutting
line, and back to the holder.
"""

from __future__ import annotations

import numpy as np

from colada.envs.kitchen.scene import (
    ACTION_SCALE,
    KNIFE_HALF_LENGTH,
    PLATE_TOP,
    SPREAD_DONE,
    SPREAD_GRID,
    TOOL_TIP,
    TOOLS,
    KitchenScene,
)
from colada.envs.kitchen.skills import SKILL_OBJECT, check_skill

TOOL_TRAVEL_Z = 0.17  # grasp point height when carrying a tool (its tip clears holders and stack)
FOOD_CLEARANCE = 0.06
# Arrival tolerances are as loose as the grasp assist allows (it takes an object within 2.5 cm):
# a learned policy must reproduce the moment the expert closes or opens the gripper, and a
# 5 mm condition is one it rarely meets, so it hovers; 1.2 cm it learns.
ARRIVE = 0.012
DROP_ARRIVE = 0.01
# Each step the mocap is sent a share of the remaining error ahead of the hand, so commands shrink
# smoothly as the point closes in. A learned policy regresses commands from the state; a drive
# that jumped to the goal (a gain of 1.5, saturating beyond 7 mm) gave it +-1 steps whose sign
# flips at the target, which it smoothed into overshoot and hovering short of the grasp. With
# 0.75 every expert still succeeds (benchmarks/bench_kitchen_experts.py), in ~20 % more steps.
DRIVE_GAIN = 0.75
CLOSE, OPEN = 1.0, -1.0
CUT_MARGIN = 0.035  # the stroke starts and ends this far beyond the centre line
CUT_TIP_Z = PLATE_TOP + 0.004
SPREAD_FLAT = 0.035  # a little more than the spread grid's cell spacing


def _spread_target(scene: KitchenScene, top: str, covered: np.ndarray) -> np.ndarray:
    """Where the spatula's tip goes next (x, y): two strokes along y, as a person butters bread.

    The blade is wider than a cell's spacing, so a stroke between two columns of the grid
    covers both: the first runs between the left columns from the far row to the near one, the
    second between the right columns back. Its goal is the stroke's first uncovered cell, so
    the tip moves steadily one way along a lane and picks up any cell it missed.
    """
    n = SPREAD_GRID
    cells = scene.spread_cells(top).reshape(n, n, 2)  # [row (y), column (x), xy]
    lanes = ((0, range(n - 1, -1, -1), 0.5 * (cells[0, 0, 0] + cells[0, 1, 0])),
             (n - 1, range(n), 0.5 * (cells[0, -2, 0] + cells[0, -1, 0])))
    flat = covered.reshape(n, n)
    for col, rows, lane_x in lanes:
        for r in rows:
            if not flat[r, col]:
                return np.array([lane_x, cells[r, col, 1]])
    r, c = np.argwhere(~flat)[0]  # only inner cells are left (larger grids)
    return cells[r, c].copy()


def _drive(scene: KitchenScene, point: np.ndarray, goal: np.ndarray, grip: float) -> np.ndarray:
    """The action that moves `point` (rigidly attached to the hand) to `goal`."""
    # A position step: the mocap goes to the hand plus DRIVE_GAIN of the error (the mocap leads
    # the hand by `lag`, the weld's sag under load included).
    err = goal - point
    lag = scene.mocap_tcp() - scene.tcp()
    delta = (DRIVE_GAIN * err - lag) / ACTION_SCALE
    # Far from the goal the command is scaled down as a whole until its largest axis is 1, so the
    # point travels in a straight line. Clipping each axis instead ran the short axes at full
    # speed for a few steps and then stopped them: a brief +-1 burst that a policy regressing the
    # median command learned as 0, so it never corrected a 1-2 cm sideways error before releasing.
    top = float(np.abs(delta).max())
    if top > 1.0:
        delta = delta / top
    return np.concatenate([delta, [grip]]).astype(np.float32)


def _waypoint(point: np.ndarray, target: np.ndarray, travel_z: float, flat: float = 0.008) -> np.ndarray:
    """Next goal for `point`: over the target at travel height, then down a cone onto it; within
    `flat` of the target (horizontally) the goal is the target itself."""
    dxy = float(np.linalg.norm(target[:2] - point[:2]))
    cone = target[2] + max(0.0, dxy - flat) * 1.5
    z = max(target[2], min(travel_z, cone))
    return np.array([target[0], target[1], z])


def _arrived(point: np.ndarray, target: np.ndarray, tol: float = ARRIVE) -> bool:
    return bool(np.linalg.norm(point - target) < tol)


def _hold(scene: KitchenScene, grip: float) -> np.ndarray:
    return np.array([0.0, 0.0, 0.0, grip], dtype=np.float32)  # the mocap stays put


def _lift(scene: KitchenScene, z: float) -> np.ndarray:
    tcp = scene.tcp()
    return _drive(scene, tcp, np.array([tcp[0], tcp[1], max(z, tcp[2])]), OPEN)


def _grasp(scene: KitchenScene, target: np.ndarray, travel_z: float) -> np.ndarray:
    """Open-handed approach to a grasp point, then close."""
    tcp = scene.tcp()
    if _arrived(tcp, target):
        if scene.gripper_opening() < 0.8:  # still closed from before: open first
            return _hold(scene, OPEN)
        return _hold(scene, CLOSE)
    return _drive(scene, tcp, _waypoint(tcp, target, travel_z), OPEN)


def return_tool(scene: KitchenScene, tool: str) -> np.ndarray:
    """Carry the held `tool` back along its route and let go in its holder."""
    origin = scene.tool_pos(tool)
    home = scene.holder_point(tool)
    if _arrived(origin, home):
        return _hold(scene, OPEN)
    return _drive(scene, origin, _waypoint(origin, home, TOOL_TRAVEL_Z), CLOSE)


def _clear_hand(scene: KitchenScene, keep: str) -> np.ndarray | None:
    """If the hand holds something other than `keep`, the action that gets rid of it."""
    held = scene.held
    if held is None or held == keep:
        return None
    if held in TOOLS:
        return return_tool(scene, held)
    return _hold(scene, OPEN)  # an ingredient that does not belong to this skill: let go


def _still_closing(scene: KitchenScene) -> bool:
    return scene.gripper_opening() > 0.5


def place_expert(scene: KitchenScene, item: str) -> np.ndarray:
    """Pick `item` from the table and lay it on top of the stack on the plate."""
    other = _clear_hand(scene, item)
    if other is not None:
        return other
    stack_top = scene.stack_top()
    if scene.held == item:
        if _still_closing(scene):
            return _hold(scene, CLOSE)
        p = scene.food_pos(item)
        c = scene.plate_center()
        drop = np.array([c[0], c[1], stack_top + scene.food_half(item) + 0.004])
        if _arrived(p, drop, DROP_ARRIVE):
            return _hold(scene, OPEN)
        travel = max(0.08, stack_top + FOOD_CLEARANCE) + scene.food_half(item)
        return _drive(scene, p, _waypoint(p, drop, travel), CLOSE)
    if item in scene.food_stack():
        return _lift(scene, stack_top + 0.05)
    top = scene.food_pos(item)
    top[2] = scene.food_top(item) + 0.004
    travel = max(0.08, stack_top + FOOD_CLEARANCE, top[2] + 0.04)
    return _grasp(scene, top, travel)


def spread_expert(scene: KitchenScene) -> np.ndarray:
    """Spatula from its holder, dip in the butter, two strokes over the top ingredient, spatula
    back."""
    other = _clear_hand(scene, "spatula")
    if other is not None:
        return other
    stack = scene.food_stack()
    top = stack[-1] if stack else None
    done = top is not None and scene.spread_coverage(top) >= SPREAD_DONE
    if scene.held is None:
        if done or top is None:
            return _lift(scene, scene.holder_point("spatula")[2] + 0.05)
        return _grasp(scene, scene.holder_point("spatula"), TOOL_TRAVEL_Z)
    if _still_closing(scene):
        return _hold(scene, CLOSE)
    if done or top is None:
        return return_tool(scene, "spatula")
    tip_offset = np.array([0.0, 0.0, TOOL_TIP["spatula"]])
    origin = scene.tool_pos("spatula")
    if not scene.track.butter_loaded:
        dip = scene.butter_point() + tip_offset - [0, 0, 0.002]
        return _drive(scene, origin, _waypoint(origin, dip, TOOL_TRAVEL_Z), CLOSE)
    covered = scene.track.spread.get(top, np.zeros(SPREAD_GRID * SPREAD_GRID, dtype=bool))
    x, y = _spread_target(scene, top, covered)
    target = np.array([x, y, scene.food_top(top) + 0.002]) + tip_offset
    # The cone is flat within a cell's spacing, so the tip glides along the surface, and the
    # goal stays a smooth function of where the tip is (a policy learns it).
    return _drive(scene, origin, _waypoint(origin, target, TOOL_TRAVEL_Z, flat=SPREAD_FLAT), CLOSE)


def cut_expert(scene: KitchenScene) -> np.ndarray:
    """Knife from its holder, one stroke along the stack's centre line, knife back."""
    other = _clear_hand(scene, "knife")
    if other is not None:
        return other
    stack = scene.food_stack()
    done = scene.track.cut
    if scene.held is None:
        if done or not stack:
            return _lift(scene, scene.holder_point("knife")[2] + 0.05)
        return _grasp(scene, scene.holder_point("knife"), TOOL_TRAVEL_Z)
    if _still_closing(scene):
        return _hold(scene, CLOSE)
    if done or not stack:
        return return_tool(scene, "knife")
    tip_offset = np.array([0.0, 0.0, TOOL_TIP["knife"]])
    origin = scene.tool_pos("knife")
    tip = origin - tip_offset
    line = scene.cut_line()
    cx, y0, y1 = line[0, 0], line[0, 1], line[-1, 1]
    start = np.array([cx, y0 - CUT_MARGIN, CUT_TIP_Z])
    end = np.array([cx, y1 + CUT_MARGIN, CUT_TIP_Z])
    on_line = (
        abs(tip[0] - cx) < 0.006
        and abs(tip[2] - CUT_TIP_Z) < 0.006
        and start[1] - 0.01 <= tip[1] <= end[1] + 0.01
    )
    if on_line:
        ahead = (~scene.track.cut_cells) & (line[:, 1] > tip[1] - KNIFE_HALF_LENGTH + 0.005)
        goal = end if ahead.any() else start  # a missed stretch behind: stroke back
        return _drive(scene, origin, goal + tip_offset, CLOSE)
    return _drive(scene, origin, _waypoint(origin, start + tip_offset, TOOL_TRAVEL_Z), CLOSE)


def expert_action(scene: KitchenScene, skill: str) -> np.ndarray:
    """The scripted expert's action (float32 [4]) for `skill` in the scene's current state."""
    check_skill(skill)
    if skill == "spread-butter":
        return spread_expert(scene)
    if skill == "cut-sandwich":
        return cut_expert(scene)
    return place_expert(scene, SKILL_OBJECT[skill])


def run_skill(
    scene: KitchenScene, skill: str, max_steps: int | None = None
) -> tuple[bool, int, str | None]:
    """Run the expert for `skill` from the scene's current state until success or the limit.

    Returns (success, steps taken, the first danger seen or None).
    """
    limit = max_steps if max_steps is not None else check_skill(skill).max_steps
    scene.start_skill(skill)
    danger: str | None = None
    for t in range(limit):
        _, info = scene.step(scene.expert_action(skill))
        danger = danger or info["danger"]  # type: ignore[assignment]
        if info["success"]:
            return True, t + 1, danger
    return False, limit, danger


def run_sandwich(
    scene: KitchenScene, skills: list[str] | tuple[str, ...]
) -> list[tuple[bool, int, str | None]]:
    """Run the expert for each skill in order in one scene (no reset in between)."""
    return [run_skill(scene, s) for s in skills]
