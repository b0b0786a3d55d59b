"""Scripted experts for the kitchen skills.

Each expert is a function of the scene's current state (no memory), so it recovers from
perturbations and can take over in the middle of a skill, which is what a simulated
teleoperator needs. Experts plan in task space and command joints: each step moves the commanded
fingertip point (the forward kinematics of the arm's joint targets) a bounded straight-line step
toward the next waypoint, and damped-least-squares IK (`KitchenScene.action_for_point`) turns it
into the action of the scene's control mode (joint targets by default). Waypoints: above the
object at a travel height, then down a cone (descending as the remaining horizontal distance
shrinks) to a grasp, release, dip or stroke point. Tools follow their pre-specified route:
straight up out of the holder's socket, to the butter dish or the cutting line, back over the
socket and straight down into it.
"""

from __future__ import annotations

import numpy as np

from colada.envs.kitchen.scene import (
    HOME,
    KNIFE_HALF_LENGTH,
    PLATE_TOP,
    SPREAD_DONE,
    SPREAD_GRID,
    TOOL_IN_HOLDER_Z,
    TOOL_TIP,
    TOOLS,
    KitchenScene,
)
from colada.envs.kitchen.skills import SKILL_OBJECT, check_skill

TOOL_TRAVEL_Z = 0.17  # grasp point height when carrying a tool (its tip clears holders and stack)
HOLDER_TOP = 0.056
FOOD_CLEARANCE = 0.06
PAD_HALF = 0.0085  # the finger pads reach this far below the fingertip centre
GRASP_LIFT = 0.002  # pads' bottom above the surface an ingredient rests on
# A learned policy must reproduce the moment the expert closes or opens the gripper; a 5 mm
# arrival condition is one it rarely meets, so it hovers; 1 cm it learns.
ARRIVE = 0.01
DROP_ARRIVE = 0.008
STEP = 0.01  # commanded fingertip motion per control step (0.5 m/s at 50 Hz)
LEAD = 0.03  # how far the command may run ahead of the hand (the arm's tracking lag)
CLOSE, OPEN = 1.0, -1.0
CUT_MARGIN = 0.03  # the stroke starts and ends this far beyond the centre line
CUT_TIP_Z = PLATE_TOP + 0.004
SPREAD_FLAT = 0.02  # a little more than the spread grid's cell spacing
OPEN_WIDTH = 0.07  # the fingers count as open above this width (m)


def _spread_target(scene: KitchenScene, top: str, covered: np.ndarray) -> np.ndarray:
    """Where the spatula's tip goes next (x, y): two strokes along y, as a person butters bread.

    The blade is wider than a cell's spacing, so a stroke between two columns of the grid
    covers both: the first runs between the left columns from the far row to the near one, the
    second between the right columns back. Its goal is the stroke's first uncovered cell, so
    the tip moves steadily one way along a lane and picks up any cell it missed.
    """
    n = SPREAD_GRID
    cells = scene.spread_cells(top).reshape(n, n, 2)  # [row (y), column (x), xy]
    lanes = (
        (0, range(n - 1, -1, -1), 0.5 * (cells[0, 0, 0] + cells[0, 1, 0])),
        (n - 1, range(n), 0.5 * (cells[0, -2, 0] + cells[0, -1, 0])),
    )
    flat = covered.reshape(n, n)
    for col, rows, lane_x in lanes:
        for r in rows:
            if not flat[r, col]:
                return np.array([lane_x, cells[r, col, 1]])
    r, c = np.argwhere(~flat)[0]  # only inner cells are left (larger grids)
    return cells[r, c].copy()


def _drive(scene: KitchenScene, point: np.ndarray, goal: np.ndarray, grip: float) -> np.ndarray:
    """The action that moves `point` (rigidly attached to the hand) toward `goal`.

    The commanded fingertip point moves at most `STEP` toward where the fingertips must be for
    `point` to reach `goal`, along a straight line (the whole step is scaled, so short axes are
    not dropped: a policy regressing the median command learned a clipped axis's brief burst as
    0), and never more than `LEAD` ahead of the hand.
    """
    tcp = scene.tcp()
    want = np.asarray(goal) - (np.asarray(point) - tcp)
    cmd = scene.command_point()
    delta = want - cmd
    n = float(np.linalg.norm(delta))
    if n > STEP:
        delta *= STEP / n
    new = cmd + delta
    lead = new - tcp
    n = float(np.linalg.norm(lead))
    if n > LEAD:
        new = tcp + lead * (LEAD / n)
    return scene.action_for_point(new, grip)


def _waypoint(
    point: np.ndarray, target: np.ndarray, travel_z: float, flat: float = 0.008
) -> np.ndarray:
    """Next goal for `point`: over the target at travel height, then down a cone onto it; within
    `flat` of the target (horizontally) the goal is the target itself."""
    dxy = float(np.linalg.norm(target[:2] - point[:2]))
    cone = target[2] + max(0.0, dxy - flat) * 1.5
    z = max(target[2], min(travel_z, cone))
    return np.array([target[0], target[1], z])


def _tool_waypoint(scene: KitchenScene, tool: str, target: np.ndarray) -> np.ndarray:
    """Next goal for a held tool's grasp point: `_waypoint`, except that near a holder the blade
    moves only vertically, so it neither drags along the socket's walls on the way out nor lands
    on them on the way in."""
    origin = scene.tool_pos(tool)
    clear_z = HOLDER_TOP + 0.012 + TOOL_TIP[tool]  # the tip above the walls
    holder = scene.holder_point(tool)
    in_socket = origin[2] < clear_z and np.linalg.norm(origin[:2] - holder[:2]) < 0.03
    if in_socket and np.linalg.norm(target[:2] - holder[:2]) > 0.004:
        return np.array([holder[0], holder[1], clear_z + 0.01])  # straight up and out
    goal = _waypoint(origin, target, TOOL_TRAVEL_Z, flat=0.004)
    if (
        np.linalg.norm(target[:2] - holder[:2]) < 0.004
        and np.linalg.norm(origin[:2] - holder[:2]) > 0.004
    ):
        goal[2] = max(goal[2], clear_z)  # over the socket before going down into it
    return goal


def _arrived(point: np.ndarray, target: np.ndarray, tol: float = ARRIVE) -> bool:
    return bool(np.linalg.norm(point - target) < tol)


def _hold(scene: KitchenScene, grip: float) -> np.ndarray:
    """Keep the arm's targets, set the gripper."""
    return scene.action_for_point(scene.command_point(), grip)


def _lift(scene: KitchenScene, z: float, grip: float = OPEN) -> np.ndarray:
    tcp = scene.tcp()
    return _drive(scene, tcp, np.array([tcp[0], tcp[1], max(z, tcp[2])]), grip)


def _grasp(scene: KitchenScene, target: np.ndarray, travel_z: float, what: str) -> np.ndarray:
    """Open-handed approach to a grasp point, then close until both fingers hold `what`."""
    tcp = scene.tcp()
    if _arrived(tcp, target):
        if scene.track.grip < 0 and scene.gripper_width() < OPEN_WIDTH:
            return _hold(scene, OPEN)  # still closing from before: open first
        if scene.track.grip > 0 and scene.gripper_width() < 0.005:
            return _hold(scene, OPEN)  # closed on nothing: open and try again
        return _hold(scene, CLOSE)
    if scene.track.grip > 0 and scene.gripper_width() < OPEN_WIDTH:
        return _hold(scene, OPEN)  # moving with closed fingers would push `what` away
    return _drive(scene, tcp, _waypoint(tcp, target, travel_z), OPEN)


def return_tool(scene: KitchenScene, tool: str) -> np.ndarray:
    """Carry the held `tool` back along its route and let go in its holder."""
    origin = scene.tool_pos(tool)
    home = scene.holder_point(tool) + np.array([0, 0, 0.003])
    if _arrived(origin, home, 0.006):
        return _hold(scene, OPEN)
    return _drive(scene, origin, _tool_waypoint(scene, tool, home), CLOSE)


def fetch_tool(scene: KitchenScene, tool: str) -> np.ndarray | None:
    """The scripted motion that takes `tool` out of its holder and holds it over the holder at
    travel height (the pose a tool skill starts from), or None when it is there."""
    if scene.held != tool:
        other = _clear_hand(scene, tool)
        return other if other is not None else _pick_tool(scene, tool)
    ready = scene.holder_point(tool)
    ready[2] = TOOL_TRAVEL_Z
    origin = scene.tool_pos(tool)
    if _arrived(origin, ready, 0.01) and np.linalg.norm(scene.command_point() - scene.tcp()) < 0.01:
        return None
    return _drive(scene, origin, _tool_waypoint(scene, tool, ready), CLOSE)


def go_home(scene: KitchenScene) -> np.ndarray | None:
    """The action toward the home pose between skills, or None when the hand is there.

    A held tool goes back to its holder first; a held ingredient is let go; the open hand then
    rises before it moves over (it never sweeps through a stack).
    """
    held = scene.held
    if held in TOOLS:
        return return_tool(scene, held)
    if held is not None:
        return _hold(scene, OPEN)
    tcp = scene.tcp()
    if np.linalg.norm(HOME - tcp) < 0.015 and np.linalg.norm(scene.command_point() - tcp) < 0.01:
        return None
    if tcp[2] < HOME[2] - 0.01 and np.linalg.norm(tcp[:2] - HOME[:2]) > 0.02:
        return _drive(scene, tcp, np.array([tcp[0], tcp[1], HOME[2]]), OPEN)
    return _drive(scene, tcp, HOME, OPEN)


def _clear_hand(scene: KitchenScene, keep: str) -> np.ndarray | None:
    """If the hand holds something other than `keep`, the action that gets rid of it."""
    held = scene.held
    if held is None or held == keep:
        return None
    if held in TOOLS:
        return return_tool(scene, held)
    return _hold(scene, OPEN)  # an ingredient that does not belong to this skill: let go


def place_expert(scene: KitchenScene, item: str) -> np.ndarray:
    """Pick `item` from the table and lay it on top of the stack on the plate."""
    other = _clear_hand(scene, item)
    if other is not None:
        return other
    stack_top = scene.stack_top()
    if scene.held == item:
        p = scene.food_pos(item)
        c = scene.plate_center()
        drop = np.array([c[0], c[1], stack_top + scene.food_half(item) + 0.004])
        if _arrived(p, drop, DROP_ARRIVE):
            return _hold(scene, OPEN)
        travel = max(0.08, stack_top + FOOD_CLEARANCE) + scene.food_half(item)
        return _drive(scene, p, _waypoint(p, drop, travel), CLOSE)
    if item in scene.food_stack():
        return _lift(scene, stack_top + 0.05)
    p = scene.food_pos(item)
    bottom = p[2] - scene.food_half(item)
    grasp = np.array([p[0], p[1], bottom + GRASP_LIFT + PAD_HALF])
    travel = max(0.08, stack_top + FOOD_CLEARANCE, grasp[2] + 0.04)
    return _grasp(scene, grasp, travel, item)


def _pick_tool(scene: KitchenScene, tool: str) -> np.ndarray:
    return _grasp(scene, scene.holder_point(tool), TOOL_TRAVEL_Z, tool)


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
            return _lift(scene, TOOL_IN_HOLDER_Z + 0.05)
        return _pick_tool(scene, "spatula")
    if done or top is None:
        return return_tool(scene, "spatula")
    tip_offset = np.array([0.0, 0.0, TOOL_TIP["spatula"]])
    origin = scene.tool_pos("spatula")
    if not scene.track.butter_loaded:
        dip = scene.butter_point() + tip_offset - [0, 0, 0.002]
        return _drive(scene, origin, _tool_waypoint(scene, "spatula", dip), CLOSE)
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
            return _lift(scene, TOOL_IN_HOLDER_Z + 0.05)
        return _pick_tool(scene, "knife")
    if done or not stack:
        return return_tool(scene, "knife")
    tip_offset = np.array([0.0, 0.0, TOOL_TIP["knife"]])
    origin = scene.tool_pos("knife")
    tip = scene.tool_tip("knife")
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
    return _drive(scene, origin, _tool_waypoint(scene, "knife", start + tip_offset), CLOSE)


def expert_action(scene: KitchenScene, skill: str) -> np.ndarray:
    """The scripted expert's action (float32, the scene's control mode) for `skill` in the scene's current state."""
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
    run_scripted(scene, scene.prepare_action, skill)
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
    """Run the expert for each skill in order in one scene (no reset in between) the way a
    session does: home (a tool the last skill used goes back to its holder), then the skill."""
    results = []
    for skill in skills:
        run_scripted(scene, scene.home_action)
        results.append(run_skill(scene, skill))
    run_scripted(scene, scene.home_action)
    return results


def run_scripted(scene: KitchenScene, motion: object, *args: str, limit: int = 400) -> int:
    """Step `motion(*args)` (an action, or None when done) until it is done; the steps taken."""
    for t in range(limit):
        action = motion(*args)  # type: ignore[operator]
        if action is None:
            return t
        scene.step(action)
    return limit
