"""The persistent sandwich kitchen: one MuJoCo scene in which a whole sandwich gets made.

The arm is Meta-World's Sawyer (the model ships in the `metaworld` wheel that the Meta-World suites
already need), driven exactly as Meta-World drives it: an action is 4 floats in [-1, 1], the first
three move a mocap body that the hand is welded to by 0.01 m per unit, the fourth is gripper
effort (+1 closes). Each action runs `FRAME_SKIP` physics steps of 2.5 ms.

Two simplifications keep thin objects stable and the simulation fast, in the spirit of the
paper's real setup (3D-printed tool attachments moved through pre-specified waypoints):

* Grasp assist. Food does not collide with the fingers. When the gripper closes (effort > 0.3)
  while the fingers are still open (opening >= 0.6) and the point between the fingertips is on
  top of an ingredient that nothing rests on (within 2.5 cm in x-y, -1.2..+2 cm of its top), a
  weld equality binds the ingredient to the hand at its current relative pose; opening the
  gripper (effort < -0.3) removes the weld and the ingredient falls onto whatever lies below.
  A policy still has to reach the right spot, close, carry and let go in the right place.
* Tool attachments. The knife and the spatula are mocap bodies without collisions. Closing the
  gripper around a tool's handle in its holder latches the tool to the hand; opening releases it
  only within 2 cm of its holder (elsewhere the latch holds, as a tool mount would). "Spread"
  tracks which cells of the top ingredient the loaded spatula blade swept at contact height;
  "cut" tracks which part of the stack's centre line the knife blade passed at cutting height.

Points are in metres, the table top is z = `TABLE_Z`, the robot base is at the origin and the
table extends along +y. "The hand" in observations and in `WORKSPACE` is the point between the
fingertips.
"""

from __future__ import annotations

import atexit
import functools
import os
import re
import weakref
from dataclasses import dataclass, field

import numpy as np

from colada.errors import EnvError, UnknownNameError

TABLE_Z = 0.0
# The box the hand (fingertip centre) may move in safely. The mocap box below reaches 2 cm lower,
# so a bad policy can strike the table, and `danger()` sees it.
WORKSPACE: tuple[np.ndarray, np.ndarray] = (
    np.array([-0.32, 0.40, 0.0]),
    np.array([0.32, 0.86, 0.32]),
)
HAND_TO_TIP = 0.045  # the hand body sits this far above the fingertip centre
MOCAP_LO = np.array([-0.34, 0.38, TABLE_Z - 0.02 + HAND_TO_TIP])
MOCAP_HI = np.array([0.34, 0.88, 0.34 + HAND_TO_TIP])
ACTION_SCALE = 0.01
FRAME_SKIP = 5
ACTION_DIM = 4

FOOD = ("bottom-bread", "top-bread", "ham", "cheese", "lettuce", "tomato")
TOOLS = ("knife", "spatula")
CAMERAS = ("front", "top", "wrist")
HOME = np.array([0.0, 0.6, 0.2])  # fingertip centre at reset, before the random offset

# Where things stand at reset (x, y); each reset jitters them.
PANTRY: dict[str, tuple[float, float]] = {
    "bottom-bread": (-0.22, 0.465),
    "lettuce": (-0.075, 0.465),
    "tomato": (0.07, 0.465),
    "ham": (0.21, 0.465),
    "top-bread": (-0.22, 0.63),
    "cheese": (0.21, 0.63),
}
PROPS: dict[str, tuple[float, float]] = {
    "plate": (0.0, 0.63),
    "butter-dish": (-0.2, 0.77),
    "spatula-holder": (-0.07, 0.77),
    "knife-holder": (0.08, 0.77),
}
FOOD_JITTER = 0.015
PROP_JITTER = 0.01
HAND_JITTER = np.array([0.05, 0.04, 0.03])

PLATE_TOP = TABLE_Z + 0.012
STACK_RADIUS = 0.045  # an ingredient's centre within this of the plate centre is on the plate
TOOL_IN_HOLDER_Z = 0.09  # grasp point of a tool standing in its holder
TOOL_TIP = {"knife": 0.08, "spatula": 0.078}  # working end below the grasp point
KNIFE_HALF_LENGTH = 0.03
SPATULA_HALF = (0.022, 0.016)
BUTTER_HALF = (0.035, 0.028)
BUTTER_TOP = TABLE_Z + 0.028
SPREAD_GRID = 3  # cells per side over the top ingredient
SPREAD_EXTENT = 0.03  # cell centres span +-this around the ingredient centre
SPREAD_DONE = 0.75
CUT_CELLS = 9
CUT_HALF = 0.04  # the centre line spans +-this along y
CUT_DONE = 0.8
GRASP_XY = 0.025
GRASP_Z = (-0.012, 0.02)
TOOL_GRASP = 0.02
CLOSE_EFFORT, OPEN_EFFORT = 0.3, -0.3
OPEN_ENOUGH = 0.6
SETTLED_SPEED = 0.05
TABLE_FORCE = 5.0  # newtons of arm-table contact that count as a strike
TABLE_PENETRATION = 0.003

ASSET_DIR = os.path.join(os.path.dirname(__file__), "assets")

# Scenes holding GL renderers are closed at exit. The hook is registered after the first renderer
# exists, so that it runs before MuJoCo's own EGL teardown (atexit runs last-in, first-out).
_LIVE_SCENES: weakref.WeakSet[KitchenScene] = weakref.WeakSet()
_EXIT_HOOK: list[bool] = []


def _close_renderers() -> None:
    for scene in list(_LIVE_SCENES):
        scene.close()


def _track_renderer(scene: KitchenScene) -> None:
    _LIVE_SCENES.add(scene)
    if not _EXIT_HOOK:
        atexit.register(_close_renderers)
        _EXIT_HOOK.append(True)


# Layers of a sandwich, bottom to top, as `KitchenScene.stack()` names them.
BUTTER = "butter"


def _metaworld_assets() -> str:
    try:
        import metaworld
    except ModuleNotFoundError:
        raise EnvError(
            "the kitchen needs the 'metaworld' package for the Sawyer model (pip install metaworld)"
        ) from None
    path = os.path.join(os.path.dirname(metaworld.__file__), "assets")
    if not os.path.isfile(os.path.join(path, "objects", "assets", "xyz_base.xml")):
        raise EnvError(
            f"{path}: metaworld assets lack objects/assets/xyz_base.xml (expected metaworld >= 3.0)"
        )
    return path


# A camera on the hand, 6 cm to the side of the fingers (they open along y) and 7.5 cm above the
# fingertips, looking down and 25 degrees toward them. Axes are in the hand's frame, whose x points
# down, y along +y and z along +x of the world at Meta-World's fixed hand orientation.
_WRIST_CAMERA = '<camera name="wrist" pos="-0.03 0 -0.06" xyaxes="-0.423 0 0.906 0 1 0" fovy="80"/>'


@functools.lru_cache(maxsize=1)
def scene_xml() -> str:
    """The kitchen MJCF with Meta-World's Sawyer inlined and absolute asset paths."""
    mw = _metaworld_assets()
    with open(os.path.join(ASSET_DIR, "kitchen.xml"), encoding="utf-8") as f:
        xml = f.read()
    with open(os.path.join(mw, "objects", "assets", "xyz_base.xml"), encoding="utf-8") as f:
        sawyer = f.read()
    sawyer = re.sub(r"<!--.*?-->", "", sawyer, flags=re.S)  # its comments hold stray markup
    sawyer = re.sub(r"</?mujocoinclude>", "", sawyer)
    anchor = '<camera name="gripperPOV"'
    if anchor not in sawyer:
        raise EnvError(
            f"{mw}/objects/assets/xyz_base.xml: no gripperPOV camera to put the wrist camera beside"
        )
    sawyer = sawyer.replace(anchor, _WRIST_CAMERA + "\n" + anchor, 1)
    return xml.replace("{SAWYER}", sawyer).replace("{MW}", mw)


def build_model() -> object:
    """Compile a fresh kitchen `mujoco.MjModel` (each scene owns one: resets edit it)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(scene_xml())
    # Food (collision bit 2) must rest on Meta-World's table collision box.
    table = model.body("tablelink").id
    for g in range(model.ngeom):
        if model.geom_bodyid[g] == table and model.geom_conaffinity[g]:
            model.geom_conaffinity[g] |= 2
    model.body_conaffinity[table] |= 2  # the broad phase filters by these per-body unions
    # Newton converges in a few iterations here; Meta-World's 1e-10 tolerance only costs time.
    model.opt.tolerance = 1e-8
    model.opt.iterations = 20
    return model


@dataclass
class _Tracking:
    """What the scene remembers beyond physics: grasps, butter, the cut."""

    held: str | None = None
    tool_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    butter_loaded: bool = False
    spread: dict[str, np.ndarray] = field(default_factory=dict)  # ingredient -> covered cells
    cut_cells: np.ndarray = field(default_factory=lambda: np.zeros(CUT_CELLS, dtype=bool))
    cut: bool = False


@dataclass(frozen=True)
class SkillStart:
    """The scene's state when a skill started; success is judged against it."""

    skill: str
    stack: tuple[str, ...]
    cut: bool


class KitchenScene:
    """One persistent tabletop in which skills follow one another.

    `step(action)` advances the simulation; `start_skill(name)` marks where a skill begins so that
    `skill_success(name)` judges its effect relative to that moment; `apply_by_person(name)` puts
    the scene into the skill's outcome as if a person had done it.
    """

    def __init__(self, cameras: tuple[str, ...] = (), image_size: int = 128) -> None:
        import mujoco

        for cam in cameras:
            if cam not in CAMERAS:
                raise UnknownNameError(
                    f"the kitchen has no camera '{cam}' (known: {', '.join(CAMERAS)})"
                )
        self._mj = mujoco
        self.model = build_model()
        self.data = mujoco.MjData(self.model)
        self.cameras = tuple(cameras)
        self.image_size = int(image_size)
        self._renderers: dict[int, object] = {}
        m = self.model
        self._food_body = {n: m.body(n).id for n in FOOD}
        self._food_qadr = {n: m.jnt_qposadr[m.joint(n).id] for n in FOOD}
        self._food_vadr = {n: m.jnt_dofadr[m.joint(n).id] for n in FOOD}
        self._food_half = {n: float(m.geom_size[m.geom(f"{n}_col").id][2]) for n in FOOD}
        self._food_halfxy = {n: float(m.geom_size[m.geom(f"{n}_col").id][0]) for n in FOOD}
        self._grasp_eq = {n: m.equality(f"grasp_{n}").id for n in FOOD}
        self._hand_eq = m.equality("hand_mocap").id
        self._mocap = {
            n: m.body_mocapid[m.body(n).id] for n in ("mocap", *TOOLS, "butter-layer", "cut-mark")
        }
        self._hand = m.body("hand").id
        self._claws = (m.body("rightclaw").id, m.body("leftclaw").id)
        self._tips = (m.site("rightEndEffector").id, m.site("leftEndEffector").id)
        self._butter_geom = m.geom("butter_layer").id
        arm_root = m.body("right_arm_base_link").id
        self._arm_bodies = {b for b in range(m.nbody) if self._is_descendant(b, arm_root)}
        self._strikable = {
            m.geom("plate_col").id: "the plate",
            **{
                g: "the table" for g in range(m.ngeom) if m.geom_bodyid[g] == m.body("tablelink").id
            },
        }
        self._prop_boxes = {
            name: (m.body(name).id, m.geom_size[m.body_geomadr[m.body(name).id]].copy())
            for name in ("spatula-holder", "knife-holder", "butter-dish")
        }
        self.track = _Tracking()
        self._start: SkillStart | None = None
        self._home_qpos = self._settle_home()
        self.reset(0)

    # ----------------------------------------------------------------- set-up
    def _is_descendant(self, body: int, root: int) -> bool:
        while body > 0:
            if body == root:
                return True
            body = int(self.model.body_parentid[body])
        return False

    def _settle_home(self) -> np.ndarray:
        """Arm joint angles with the hand at HOME (Meta-World settles the hand the same way)."""
        m, d, mj = self.model, self.data, self._mj
        # Meta-World's weld data: identity relative pose, torque scale 5 (keeps the hand upright).
        m.eq_data[self._hand_eq] = np.array([0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 5.0])
        d.mocap_quat[self._mocap["mocap"]] = np.array([1, 0, 1, 0]) / np.sqrt(2)
        d.mocap_pos[self._mocap["mocap"]] = HOME + np.array([0, 0, HAND_TO_TIP])
        mj.mj_forward(m, d)
        for _ in range(400):
            d.ctrl[:] = [-1, 1]
            mj.mj_step(m, d)
        return d.qpos.copy()

    def reset(self, seed: int | None = None) -> dict[str, np.ndarray]:
        """Lay the table out afresh (jittered positions), tools in holders, hand near home."""
        m, d, mj = self.model, self.data, self._mj
        rng = np.random.default_rng(seed)
        for name, (x, y) in PROPS.items():
            m.body_pos[m.body(name).id][:2] = np.array([x, y]) + rng.uniform(
                -PROP_JITTER, PROP_JITTER, 2
            )
        for i in range(m.neq):
            d.eq_active[i] = 1 if i == self._hand_eq else 0
        d.qpos[:] = self._home_qpos
        d.qvel[:] = 0
        d.ctrl[:] = [-1, 1]
        self.track = _Tracking()
        mj.mj_forward(m, d)
        for name in FOOD:
            x, y = PANTRY[name]
            xy = np.array([x, y]) + rng.uniform(-FOOD_JITTER, FOOD_JITTER, 2)
            self._teleport(name, np.array([xy[0], xy[1], TABLE_Z + self._food_half[name] + 0.0005]))
        for tool in TOOLS:
            d.mocap_pos[self._mocap[tool]] = self.holder_point(tool)
        start = HOME + rng.uniform(-HAND_JITTER, HAND_JITTER)
        d.mocap_pos[self._mocap["mocap"]] = start + np.array([0, 0, HAND_TO_TIP])
        mj.mj_forward(m, d)
        self._settle(60)
        self._start = None
        self._update_effects()
        return self.observe()

    def home_action(self) -> np.ndarray | None:
        """The action that brings the open hand back to its home pose, or None when it is there.

        Skills are learned from starts near home; between the steps of a sandwich the robot goes
        back there through a fixed motion (up first, then over), as the seed's robot did with
        its tools' pre-specified waypoints. A tool still in the hand (its skill failed or was
        stopped) first goes back to its holder along the tool's route, so the next step starts
        with an empty hand; an ingredient is let go where it is.
        """
        if self.track.held in TOOLS:
            from colada.envs.kitchen.experts import return_tool

            return return_tool(self, self.track.held)
        tcp = self.tcp()
        if np.linalg.norm(HOME - tcp) < 0.015:
            return None
        if tcp[2] < HOME[2] - 0.01 and np.linalg.norm(tcp[:2] - HOME[:2]) > 0.02:
            target = np.array([tcp[0], tcp[1], HOME[2]])  # lift before moving over
        else:
            target = HOME
        delta = (target - tcp) / ACTION_SCALE
        return np.concatenate([np.clip(delta, -1.0, 1.0), [-1.0]]).astype(np.float32)

    def _teleport(self, name: str, pos: np.ndarray) -> None:
        d = self.data
        q, v = self._food_qadr[name], self._food_vadr[name]
        d.qpos[q : q + 3] = pos
        d.qpos[q + 3 : q + 7] = [1, 0, 0, 0]
        d.qvel[v : v + 6] = 0

    def _settle(self, steps: int) -> None:
        for _ in range(steps):
            self._mj.mj_step(self.model, self.data)

    # ------------------------------------------------------------ positions
    def tcp(self) -> np.ndarray:
        """The point between the fingertips (world, m)."""
        d = self.data
        return (d.site_xpos[self._tips[0]] + d.site_xpos[self._tips[1]]) / 2.0

    def mocap_tcp(self) -> np.ndarray:
        """Where the fingertip centre is being pulled to (the mocap target, offset)."""
        return self.data.mocap_pos[self._mocap["mocap"]] - self.data.xpos[self._hand] + self.tcp()

    def gripper_opening(self) -> float:
        """Finger separation over 0.1 m, clipped to [0, 1] (Meta-World's obs[3])."""
        a, b = self._claws
        dist = np.linalg.norm(self.data.xpos[a] - self.data.xpos[b])
        return float(np.clip(dist / 0.1, 0.0, 1.0))

    def food_pos(self, name: str) -> np.ndarray:
        return self.data.xpos[self._food_body[name]].copy()

    def food_top(self, name: str) -> float:
        return float(self.data.xpos[self._food_body[name]][2] + self._food_half[name])

    def food_half(self, name: str) -> float:
        return self._food_half[name]

    def prop_pos(self, name: str) -> np.ndarray:
        return self.model.body_pos[self.model.body(name).id].copy()

    def plate_center(self) -> np.ndarray:
        return self.prop_pos("plate")

    def surface_height(self, xy: np.ndarray) -> float:
        """Height of the fixed surface under a point: the plate's top over the plate, else the
        table's (a safety monitor keeps commanded fingertips above it)."""
        over_plate = np.linalg.norm(np.asarray(xy[:2]) - self.plate_center()[:2]) < 0.09
        return PLATE_TOP if over_plate else TABLE_Z

    def holder_point(self, tool: str) -> np.ndarray:
        """The grasp point of `tool` when it stands in its holder."""
        p = self.prop_pos(f"{tool}-holder")
        p[2] = TOOL_IN_HOLDER_Z
        return p

    def tool_pos(self, tool: str) -> np.ndarray:
        return self.data.mocap_pos[self._mocap[tool]].copy()

    def tool_tip(self, tool: str) -> np.ndarray:
        return self.tool_pos(tool) - [0, 0, TOOL_TIP[tool]]

    def butter_point(self) -> np.ndarray:
        p = self.prop_pos("butter-dish")
        p[2] = BUTTER_TOP
        return p

    def tool_in_holder(self, tool: str) -> bool:
        return self.track.held != tool and bool(
            np.linalg.norm(self.tool_pos(tool) - self.holder_point(tool)) < 1e-6
        )

    @property
    def held(self) -> str | None:
        """The ingredient or tool in the hand, if any."""
        return self.track.held

    def food_speed(self, name: str) -> float:
        v = self._food_vadr[name]
        return float(np.linalg.norm(self.data.qvel[v : v + 3]))

    # ----------------------------------------------------------------- stack
    def food_stack(self) -> list[str]:
        """Ingredients resting on the plate, bottom to top (no butter)."""
        c = self.plate_center()
        on = []
        for name in FOOD:
            if name == self.track.held:
                continue
            p = self.food_pos(name)
            if np.linalg.norm(p[:2] - c[:2]) < STACK_RADIUS and p[2] > PLATE_TOP:
                on.append((p[2], name))
        on.sort()
        stack: list[str] = []
        level = PLATE_TOP
        for z, name in on:
            bottom = z - self._food_half[name]
            if abs(bottom - level) > 0.008:  # falling, tilted or hovering: not (yet) a layer
                break
            stack.append(name)
            level = z + self._food_half[name]
        return stack

    def stack(self) -> list[str]:
        """The sandwich's layers on the plate, bottom to top, "butter" where it was spread."""
        layers: list[str] = []
        for name in self.food_stack():
            layers.append(name)
            if self.spread_coverage(name) >= SPREAD_DONE:
                layers.append(BUTTER)
        return layers

    def stack_top(self) -> float:
        """Height of the stack's top surface (the plate's when empty)."""
        fs = self.food_stack()
        return self.food_top(fs[-1]) if fs else PLATE_TOP

    def spread_coverage(self, name: str) -> float:
        cells = self.track.spread.get(name)
        return float(cells.mean()) if cells is not None else 0.0

    def spread_cells(self, name: str) -> np.ndarray:
        """Cell centres (x, y) of the spread grid over ingredient `name`, row by row."""
        c = self.food_pos(name)
        ticks = np.linspace(-SPREAD_EXTENT, SPREAD_EXTENT, SPREAD_GRID)
        return np.array([[c[0] + dx, c[1] + dy] for dy in ticks for dx in ticks])

    def cut_line(self) -> np.ndarray:
        """(x, y) points of the stack's centre line that the knife must pass."""
        fs = self.food_stack()
        c = self.food_pos(fs[0]) if fs else self.plate_center()
        ys = np.linspace(-CUT_HALF, CUT_HALF, CUT_CELLS)
        return np.array([[c[0], c[1] + dy] for dy in ys])

    def cut_progress(self) -> float:
        return float(self.track.cut_cells.mean())

    # ------------------------------------------------------------ observing
    def _focus(self) -> tuple[np.ndarray, np.ndarray]:
        """Where the current skill's object is, relative to the fingertips, and where it goes,
        relative to the object.

        Like Meta-World's observations, which carry only the task's own objects and goal, this
        tells a policy what matters for the skill at hand, in the same place for every skill:
        all placing skills share "reach the object, carry it to the stack", so a base trained
        on some of them transfers to a new one. Each is the error its phase drives to zero: the
        reach closes the first, the carry the second. (Measured from the fingertips, the carry's
        error was a difference of two features plus the item's grasp offset, different for each
        ingredient, and placements landed 1-4 cm off.) Zeros when no kitchen skill is under way.
        """
        from colada.envs.kitchen.skills import SKILL_OBJECT

        skill = self.current_skill
        tcp = self.tcp()
        if skill in SKILL_OBJECT:
            obj = self.food_pos(SKILL_OBJECT[skill])
            c = self.plate_center()
            dest = np.array([c[0], c[1], self.stack_top()])
        elif skill == "spread-butter":
            obj = self.tool_pos("spatula")
            dest = self.butter_point() if not self.track.butter_loaded else np.array(
                [*self.plate_center()[:2], self.stack_top()])
        elif skill == "cut-sandwich":
            obj = self.tool_pos("knife")
            dest = np.array([*self.plate_center()[:2], self.stack_top()])
        else:
            return np.zeros(3), np.zeros(3)
        return obj - tcp, dest - obj

    def _spread_grid(self, top: str | None) -> np.ndarray:
        """Which cells of the top ingredient's spread grid are buttered (1.0), row by row: the
        spreading skill's progress in full, so a policy knows which cells are left."""
        n = SPREAD_GRID * SPREAD_GRID
        if top is None:
            return np.zeros(n)
        return self.track.spread.get(top, np.zeros(n, dtype=bool)).astype(np.float64)

    def state(self) -> np.ndarray:
        """The fixed-layout state vector; see `STATE_LAYOUT`."""
        fs = self.food_stack()
        top = fs[-1] if fs else None
        parts = [
            self.tcp(),
            [self.gripper_opening()],
            self.plate_center(),
            *[self.food_pos(n) for n in FOOD],
            self.tool_pos("knife"),
            self.tool_pos("spatula"),
            self.butter_point(),
            self.holder_point("knife"),
            self.holder_point("spatula"),
            [
                float(self.track.held in FOOD),
                float(self.track.held == "knife"),
                float(self.track.held == "spatula"),
                float(self.track.butter_loaded),
                self.spread_coverage(top) if top else 0.0,
                self.cut_progress(),
                self.stack_top(),
            ],
            *self._focus(),
            self._spread_grid(top),
        ]
        return np.concatenate([np.asarray(p, dtype=np.float64).ravel() for p in parts]).astype(
            np.float32
        )

    def observe(
        self, cameras: tuple[str, ...] | None = None, image_size: int | None = None
    ) -> dict[str, np.ndarray]:
        """`{"state": float32 [S]}` plus `"<cam>_rgb"` for the scene's (or the given) cameras."""
        obs = {"state": self.state()}
        for cam in self.cameras if cameras is None else cameras:
            obs[f"{cam}_rgb"] = self.render(cam, image_size)
        return obs

    def render(self, camera: str, size: int | None = None) -> np.ndarray:
        """An upright uint8 [size, size, 3] picture from `camera` ('front', 'top' or 'wrist')."""
        from colada.envs.render import CameraRenderer

        if camera not in CAMERAS:
            raise UnknownNameError(
                f"the kitchen has no camera '{camera}' (known: {', '.join(CAMERAS)})"
            )
        size = int(size or self.image_size)
        renderer = self._renderers.get(size)
        if renderer is None:
            renderer = self._renderers[size] = CameraRenderer(self.model, size)
            _track_renderer(self)
        self._mj.mj_forward(self.model, self.data)
        return renderer.render(self.data, camera)  # type: ignore[attr-defined]

    def close(self) -> None:
        for r in self._renderers.values():
            r.close()  # type: ignore[attr-defined]
        self._renderers.clear()

    # -------------------------------------------------------------- stepping
    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, object]]:
        """Apply one action (4 floats, clipped to [-1, 1]) for `FRAME_SKIP` physics steps.

        Returns (obs, info): info["danger"] is `danger()`, info["held"] the held object, and once
        a skill was started, info["skill"] and info["success"] (`skill_success` of that skill).
        """
        a = np.asarray(action, dtype=np.float64).ravel()
        if a.shape != (ACTION_DIM,) or not np.all(np.isfinite(a)):
            raise EnvError(
                f"kitchen action must be {ACTION_DIM} finite floats, got shape {a.shape} {a.tolist()[:6]}"
            )
        a = np.clip(a, -1.0, 1.0)
        d, mj = self.data, self._mj
        mid = self._mocap["mocap"]
        d.mocap_pos[mid] = np.clip(d.mocap_pos[mid] + a[:3] * ACTION_SCALE, MOCAP_LO, MOCAP_HI)
        d.ctrl[:] = [a[3], -a[3]]
        self._grasp_logic(float(a[3]))
        for _ in range(FRAME_SKIP):
            mj.mj_step(self.model, d)
            if self.track.held in TOOLS:
                d.mocap_pos[self._mocap[self.track.held]] = self.tcp() + self.track.tool_offset
        self._track_tools()
        self._update_effects()
        info: dict[str, object] = {"danger": self.danger(), "held": self.track.held}
        if self._start is not None:
            info["skill"] = self._start.skill
            info["success"] = self.skill_success(self._start.skill)
        return self.observe(), info

    def _grasp_logic(self, effort: float) -> None:
        t = self.track
        tcp = self.tcp()
        if effort > CLOSE_EFFORT and t.held is None and self.gripper_opening() >= OPEN_ENOUGH:
            for tool in TOOLS:
                if (
                    self.tool_in_holder(tool)
                    and np.linalg.norm(tcp - self.tool_pos(tool)) < TOOL_GRASP
                ):
                    t.held = tool
                    t.tool_offset = self.tool_pos(tool) - tcp
                    return
            for name in self._graspable():
                p = self.food_pos(name)
                dz = tcp[2] - self.food_top(name)
                if np.linalg.norm(tcp[:2] - p[:2]) < GRASP_XY and GRASP_Z[0] <= dz <= GRASP_Z[1]:
                    self._attach(name)
                    return
        elif effort < OPEN_EFFORT and t.held is not None:
            if t.held in FOOD:
                self.data.eq_active[self._grasp_eq[t.held]] = 0
                t.held = None
            elif np.linalg.norm(self.tool_pos(t.held) - self.holder_point(t.held)) < TOOL_GRASP:
                self.data.mocap_pos[self._mocap[t.held]] = self.holder_point(t.held)
                t.held = None

    def _graspable(self) -> list[str]:
        """Ingredients with nothing resting on them."""
        out = []
        for name in FOOD:
            p = self.food_pos(name)
            covered = any(
                other != name
                and np.linalg.norm(self.food_pos(other)[:2] - p[:2]) < 0.06
                and self.food_pos(other)[2] > p[2] + 0.002
                for other in FOOD
            )
            if not covered:
                out.append(name)
        return out

    def _attach(self, name: str) -> None:
        """Weld `name` to the hand at their current relative pose."""
        mj, m, d = self._mj, self.model, self.data
        hp, hq = d.xpos[self._hand], d.xquat[self._hand]
        op, oq = d.xpos[self._food_body[name]], d.xquat[self._food_body[name]]
        hinv = np.zeros(4)
        mj.mju_negQuat(hinv, hq)
        rel_p = np.zeros(3)
        mj.mju_rotVecQuat(rel_p, op - hp, hinv)
        rel_q = np.zeros(4)
        mj.mju_mulQuat(rel_q, hinv, oq)
        eq = self._grasp_eq[name]
        m.eq_data[eq] = np.concatenate([[0, 0, 0], rel_p, rel_q, [1.0]])
        d.eq_active[eq] = 1
        self.track.held = name

    def _track_tools(self) -> None:
        t = self.track
        if t.held == "spatula":
            tip = self.tool_tip("spatula")
            b = self.butter_point()
            if (
                abs(tip[0] - b[0]) < BUTTER_HALF[0]
                and abs(tip[1] - b[1]) < BUTTER_HALF[1]
                and tip[2] < b[2] + 0.008
            ):
                t.butter_loaded = True
            fs = self.food_stack()
            if t.butter_loaded and fs:
                top = fs[-1]
                dz = tip[2] - self.food_top(top)
                if -0.004 <= dz <= 0.008:
                    cells = self.spread_cells(top)
                    hit = (np.abs(cells[:, 0] - tip[0]) < SPATULA_HALF[0]) & (
                        np.abs(cells[:, 1] - tip[1]) < SPATULA_HALF[1]
                    )
                    prev = t.spread.get(top, np.zeros(len(cells), dtype=bool))
                    t.spread[top] = prev | hit
        elif t.held == "knife":
            fs = self.food_stack()
            if fs:
                tip = self.tool_tip("knife")
                bottom = fs[0]
                low_enough = tip[2] <= self.food_top(bottom)
                line = self.cut_line()
                on_line = np.abs(line[:, 0] - tip[0]) < 0.012
                spans = np.abs(line[:, 1] - tip[1]) <= KNIFE_HALF_LENGTH
                if low_enough:
                    t.cut_cells |= on_line & spans
                if self.cut_progress() >= CUT_DONE:
                    t.cut = True

    def _update_effects(self) -> None:
        """Show the butter layer and the cut line where they belong (visual only)."""
        d, m = self.data, self.model
        spread = [n for n in self.food_stack() if self.spread_coverage(n) > 0]
        if spread:
            n = spread[-1]
            p = self.food_pos(n)
            d.mocap_pos[self._mocap["butter-layer"]] = [p[0], p[1], self.food_top(n) + 0.0012]
            m.geom_rgba[self._butter_geom][3] = min(1.0, 0.3 + self.spread_coverage(n))
        else:
            d.mocap_pos[self._mocap["butter-layer"]] = [0, 0, -0.5]
        fs = self.food_stack()
        if self.track.cut and fs:
            line = self.cut_line()
            d.mocap_pos[self._mocap["cut-mark"]] = [
                line[0, 0],
                line[CUT_CELLS // 2, 1],
                self.food_top(fs[-1]) + 0.001,
            ]
        else:
            d.mocap_pos[self._mocap["cut-mark"]] = [0, 0, -0.5]

    # ---------------------------------------------------------------- safety
    def danger(self) -> str | None:
        """A one-line reason when the scene is in a dangerous state, else None."""
        mj, m, d = self._mj, self.model, self.data
        force = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            for arm, other in ((g1, g2), (g2, g1)):
                if other in self._strikable and int(m.geom_bodyid[arm]) in self._arm_bodies:
                    mj.mj_contactForce(m, d, i, force)
                    if force[0] > TABLE_FORCE or c.dist < -TABLE_PENETRATION:
                        return f"the hand struck {self._strikable[other]} ({force[0]:.1f} N, {max(0.0, -c.dist) * 1000:.1f} mm deep)"
        tcp = self.tcp()
        if tcp[2] < TABLE_Z - TABLE_PENETRATION:
            return f"the fingertips are {1000 * (TABLE_Z - tcp[2]):.1f} mm below the table top"
        for name, (body, half) in self._prop_boxes.items():
            centre = m.body_pos[body] + [0, 0, half[2]]
            if np.all(np.abs(tcp - centre) < half):
                return f"the hand struck the {name.replace('-', ' ')}"
        plate = self.plate_center()
        for tool in TOOLS:
            tip = self.tool_tip(tool)
            if tip[2] < TABLE_Z - 0.002:
                return f"the {tool} struck the table"
            over_plate = np.linalg.norm(tip[:2] - plate[:2]) < 0.085
            if over_plate and tip[2] < PLATE_TOP - 0.004 and not self.tool_in_holder(tool):
                return f"the {tool} struck the plate"
        for name in FOOD:
            p = self.food_pos(name)
            if p[2] < TABLE_Z - 0.03 or abs(p[0]) > 0.7 or not 0.2 < p[1] < 1.0:
                return f"the {name.replace('-', ' ')} fell off the table"
        return None

    # ---------------------------------------------------------------- skills
    def start_skill(self, skill: str) -> None:
        """Remember the scene as it is now: `skill_success(skill)` compares against it."""
        from colada.envs.kitchen.skills import check_skill

        check_skill(skill)
        self.track.cut_cells[:] = False
        self._start = SkillStart(skill=skill, stack=tuple(self.stack()), cut=self.track.cut)

    @property
    def current_skill(self) -> str | None:
        return self._start.skill if self._start else None

    def skill_success(self, skill: str) -> bool:
        """Whether `skill`'s effect is present relative to its `start_skill` (or a bare scene)."""
        from colada.envs.kitchen.skills import SKILL_OBJECT, check_skill

        check_skill(skill)
        start = self._start if self._start is not None and self._start.skill == skill else None
        before = list(start.stack) if start else []
        now = self.stack()
        if self.track.held is not None:
            return False
        if skill == "spread-butter":
            if start is None:
                return BUTTER in now
            return bool(before) and before[-1] != BUTTER and now == [*before, BUTTER]
        if skill == "cut-sandwich":
            if start is None:
                return self.track.cut
            return self.track.cut and not start.cut and now == before
        item = SKILL_OBJECT[skill]
        if start is None:
            return item in now
        return now == [*before, item] and self.food_speed(item) < SETTLED_SPEED

    def expert_action(self, skill: str | None = None) -> np.ndarray:
        """The scripted expert's action for `skill` (default: the started one) in this state."""
        from colada.envs.kitchen.experts import expert_action

        name = skill or self.current_skill
        if name is None:
            raise EnvError("expert_action needs a skill: pass one or call start_skill first")
        return expert_action(self, name)

    def apply_by_person(self, skill: str) -> None:
        """Put the scene into `skill`'s outcome as if a person did it; tools back in holders."""
        from colada.envs.kitchen.skills import SKILL_OBJECT, check_skill

        check_skill(skill)
        self.release_all()
        if skill == "spread-butter":
            fs = self.food_stack()
            if fs:
                self.track.spread[fs[-1]] = np.ones(SPREAD_GRID * SPREAD_GRID, dtype=bool)
        elif skill == "cut-sandwich":
            self.track.cut_cells[:] = True
            self.track.cut = bool(self.food_stack())
        else:
            self.place_on_stack(SKILL_OBJECT[skill])
        self._update_effects()

    def release_all(self) -> None:
        """Open the hand's grasp: food drops where it is, tools go back to their holders."""
        t = self.track
        if t.held in FOOD:
            self.data.eq_active[self._grasp_eq[t.held]] = 0
        elif t.held in TOOLS:
            self.data.mocap_pos[self._mocap[t.held]] = self.holder_point(t.held)
        t.held = None

    def place_on_stack(self, name: str, jitter: np.ndarray | None = None) -> None:
        """Teleport ingredient `name` onto the top of the stack and let it settle."""
        if name in self.food_stack():
            return
        c = self.plate_center()
        xy = c[:2] + (jitter if jitter is not None else 0.0)
        z = self.stack_top() + self._food_half[name] + 0.0005
        self._teleport(name, np.array([xy[0], xy[1], z]))
        self._mj.mj_forward(self.model, self.data)
        self._settle(20)


# Names of the state vector's entries, in order (len == S).
_POINTS = ("plate", *FOOD, "knife", "spatula", "butter", "knife_holder", "spatula_holder")
_FLAGS = (
    "food_held",
    "knife_held",
    "spatula_held",
    "butter_loaded",
    "spread_coverage",
    "cut_progress",
)
STATE_LAYOUT: tuple[str, ...] = (
    "hand_x",
    "hand_y",
    "hand_z",
    "gripper_opening",
    *(f"{n}_{a}" for n in _POINTS for a in "xyz"),
    *_FLAGS,
    "stack_top",
    # The current skill's object relative to the fingertips, its destination relative to it (`_focus`).
    *(f"focus_{a}" for a in "xyz"),
    *(f"dest_{a}" for a in "xyz"),
    # The top ingredient's spread grid, row by row (`_spread_grid`).
    *(f"spread_cell_{i}" for i in range(SPREAD_GRID * SPREAD_GRID)),
)
STATE_DIM = len(STATE_LAYOUT)
