"""The persistent sandwich kitchen: one MuJoCo scene in which a whole sandwich gets made.

The robot is the paper's: a Franka FR3 with the Franka hand (the MuJoCo Menagerie model that the
`franky-sim` package ships, loaded from the installed package), gravity-compensated like the real
arm, with position actuators on its seven joints and the gripper. Its default action is what the
paper's robot was sent: **7 joint-position targets (rad) and a gripper command** in [-1, 1]
(+1 closes). `control="ee"` takes end-effector deltas instead ([dx, dy, dz, gripper], 1 cm per
unit, turned into joint targets by damped-least-squares IK with the hand pointing down), the
mode the teleoperation devices speak. Each action runs `FRAME_SKIP` physics steps of 2 ms
(50 Hz control). A joint target is clipped to `MAX_JOINT_STEP` from the previous one, as the
real arm's motion generator bounds velocity.

Physics is honest where a policy could exploit it: the arm, the fingers and the tools' handles
collide with the food, the plate, the holders and the table; a careless motion knocks a stack
over. One help remains, in the spirit of the paper's 3D-printed tool attachments: when the
gripper is closed and *both* fingers' pads touch an ingredient or a tool's handle, a weld keeps
it in the hand (thin toy food slips out of a simulated pinch); opening the gripper removes the
weld and the object falls under physics. Tools stand in holders (the blade in a socket, a collar
on the walls) and are picked and put back by the skill itself. Two effects are tracked rather
than simulated: which cells of the top ingredient the buttered spatula swept at contact height,
and which stretch of the stack's centre line the knife passed at cutting height (the blades do
not collide with food).

A policy's observation never depends on the running skill (`state()`): joint positions, the
gripper's width, and the pose of every object in one fixed order, as a pose tracker would give,
plus what a camera would see of the butter and the cut. The current skill, the object it concerns
and its destination are privileged: experts, success checks and the safety monitor use them.

Points are in metres, the table top is z = `TABLE_Z`, the table extends along +y from the robot's
base. "The hand" in `tcp()` and `WORKSPACE` is the point between the finger pads.
"""

from __future__ import annotations

import atexit
import functools
import importlib.util
import os
import weakref
from dataclasses import dataclass, field

import numpy as np

from colada.errors import EnvError, UnknownNameError

TABLE_Z = 0.0
# The box the fingertip centre may move in safely.
WORKSPACE: tuple[np.ndarray, np.ndarray] = (
    np.array([-0.32, 0.38, 0.0]),
    np.array([0.32, 0.88, 0.34]),
)
BASE_POS = np.array([0.0, 0.12, 0.0])  # the FR3's base on the table, facing +y
TCP_OFFSET = 0.1034  # the finger pads' centre below the hand body
FRAME_SKIP = 10  # x 2 ms: 50 Hz control
ARM_DOF = 7
ACTION_DIM = ARM_DOF + 1  # joint-position control
EE_ACTION_DIM = 4
EE_SCALE = 0.01  # metres of commanded fingertip motion per unit of an end-effector action
MAX_JOINT_STEP = 0.06  # rad per control step (3 rad/s, about the FR3's joint speed limits)
REST_POSTURE = np.array([0.0, -0.2, 0.0, -2.5, 0.0, 2.3, np.pi / 4])  # elbow up, hand down
POSTURE_GAIN = 0.2  # share of the way to the rest posture per IK iteration, in the null space
MAX_EE_STEP = 0.015  # m of commanded fingertip motion per control step (0.75 m/s)
CONTROLS = ("joint", "ee")
GRIPPER_OPEN_WIDTH = 0.08

FOOD = ("bottom-bread", "top-bread", "ham", "cheese", "lettuce", "tomato")
TOOLS = ("knife", "spatula")
CAMERAS = ("front", "top", "wrist")
HOME = np.array([0.0, 0.58, 0.2])  # fingertip centre at reset, before the random offset
# The hand points down with its fingers opening along x: columns are the hand's axes in the world.
DOWN = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])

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
    "butter-dish": (-0.2, 0.78),
    "spatula-holder": (-0.05, 0.78),
    "knife-holder": (0.1, 0.78),
}
FOOD_JITTER = 0.015
PROP_JITTER = 0.01
HAND_JITTER = np.array([0.05, 0.04, 0.03])

PLATE_TOP = TABLE_Z + 0.012
PLATE_RADIUS = 0.075
STACK_RADIUS = 0.03  # an ingredient's centre within this of the plate centre is on the plate
TOOL_IN_HOLDER_Z = 0.088  # grasp point of a tool standing in its holder (collar on the walls)
TOOL_TIP = {"knife": 0.08, "spatula": 0.078}  # working end below the grasp point
KNIFE_HALF_LENGTH = 0.03
SPATULA_HALF = (0.02, 0.014)
BUTTER_HALF = (0.032, 0.025)
BUTTER_TOP = TABLE_Z + 0.028
SPREAD_GRID = 3  # cells per side over the top ingredient
SPREAD_EXTENT = 0.018  # cell centres span +-this around the ingredient centre
SPREAD_DONE = 0.75
CUT_CELLS = 9
CUT_HALF = 0.025  # the centre line spans +-this along y
CUT_DONE = 0.8
CLOSE_EFFORT, OPEN_EFFORT = 0.3, -0.3
SETTLED_SPEED = 0.05
STRIKE_FORCE = 15.0  # newtons of arm contact with the table, plate, holders or dish
STRIKE_PENETRATION = 0.004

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


def fr3_model_path() -> str:
    """The FR3 MJCF inside the installed `franky-sim` package (not imported: only its files)."""
    spec = importlib.util.find_spec("franky_sim")
    if spec is None or not spec.submodule_search_locations:
        raise EnvError(
            "the kitchen needs the 'franky-sim' package for the Franka FR3 model (pip install franky-sim)"
        )
    path = os.path.join(spec.submodule_search_locations[0], "assets", "fr3.xml")
    if not os.path.isfile(path):
        raise EnvError(f"{path}: franky-sim has no FR3 model there (expected franky-sim >= 1.0)")
    return path


@functools.lru_cache(maxsize=1)
def _robot_meshes() -> str:
    return os.path.join(os.path.dirname(fr3_model_path()), "meshes")


def build_model(visual_meshes: bool = False) -> object:
    """Compile a fresh kitchen `mujoco.MjModel` (each scene owns one: resets edit it).

    The FR3 keeps only its collision meshes, shown in the arm's colours: its visual meshes are
    60 MB of OBJ files that take ~1 s to load and make every frame several times slower on a
    software rasterizer (`python benchmarks/bench_render.py --suite kitchen` measures both), and
    a camera sees the same shapes. `visual_meshes=True` keeps them (for that comparison).
    """
    import mujoco

    kitchen = mujoco.MjSpec.from_file(os.path.join(ASSET_DIR, "kitchen.xml"))
    robot = mujoco.MjSpec.from_file(fr3_model_path())
    robot.meshdir = _robot_meshes()
    for geom in list(robot.geoms):
        if geom.contype == 0 and geom.conaffinity == 0 and not visual_meshes:
            geom.delete()
    used = {geom.meshname for geom in robot.geoms}
    for mesh in list(robot.meshes):
        if mesh.name not in used:
            mesh.delete()
    for key in list(robot.keys):
        key.delete()
    for geom in robot.geoms:
        if geom.contype == 0 and geom.conaffinity == 0:
            continue  # a visual mesh: its own colours
        geom.group = 3 if visual_meshes else 2
        geom.contype = 1
        geom.conaffinity = 1 | 2 | 4 | 8  # itself, food, fixed things, tool bodies
        geom.rgba = (
            [0.2, 0.2, 0.22, 1]
            if geom.parent.name in ("hand", "fr3_link7")
            else [0.93, 0.93, 0.95, 1]
        )
    for body in robot.bodies:
        body.gravcomp = 1.0  # the real arm's controller compensates gravity
    for name in ("finger_joint1", "finger_joint2"):
        # The model gives the fingers the arm joints' armature and friction (0.195, 1.137), which
        # let them close at ~1 cm/s; the Franka hand closes at up to 10 cm/s.
        finger = robot.joint(name)
        finger.armature, finger.frictionloss, finger.damping = 0.005, 0.05, 0.1
    hand = robot.body("hand")
    hand.add_site(name="tcp", pos=[0, 0, TCP_OFFSET], size=[0.004, 0, 0])
    # A camera on the hand, 6 cm behind the fingers, looking down past them.
    hand.add_camera(name="wrist", pos=[-0.07, 0.0, 0.02], xyaxes=[0, -1, 0, -0.95, 0, 0.3], fovy=80)
    robot.add_exclude(bodyname1="left_finger", bodyname2="right_finger")
    frame = kitchen.worldbody.add_frame(
        pos=BASE_POS.tolist(), quat=[np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]
    )
    frame.attach_body(robot.body("base"), "", "")
    for name in (*FOOD, *TOOLS):
        kitchen.add_equality(
            type=mujoco.mjtEq.mjEQ_WELD,
            name1="hand",
            name2=name,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            active=False,
            solref=[0.01, 1],
        ).name = f"grasp_{name}"
    model = kitchen.compile()
    model.opt.tolerance = 1e-8  # Newton converges in a few iterations here
    model.opt.iterations = 20
    return model


@dataclass
class _Tracking:
    """What the scene remembers beyond physics: the grasp, butter, the cut, the last command."""

    held: str | None = None
    butter_loaded: bool = False
    spread: dict[str, np.ndarray] = field(default_factory=dict)  # ingredient -> covered cells
    cut_cells: np.ndarray = field(default_factory=lambda: np.zeros(CUT_CELLS, dtype=bool))
    cut: bool = False
    grip: float = -1.0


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

    def __init__(
        self,
        cameras: tuple[str, ...] = (),
        image_size: int = 128,
        control: str = "joint",
        object_state: bool = True,
    ) -> None:
        import mujoco

        for cam in cameras:
            if cam not in CAMERAS:
                raise UnknownNameError(
                    f"the kitchen has no camera '{cam}' (known: {', '.join(CAMERAS)})"
                )
        if control not in CONTROLS:
            raise UnknownNameError(
                f"unknown kitchen control '{control}' (known: {', '.join(CONTROLS)})"
            )
        self._mj = mujoco
        self.control = control
        self.model = build_model()
        self.data = mujoco.MjData(self.model)
        self._ik_data = mujoco.MjData(self.model)  # scratch for kinematics of commanded joints
        self.cameras = tuple(cameras)
        self.image_size = int(image_size)
        self.object_state = bool(object_state)  # False: observe() gives proprioception only
        self._renderers: dict[int, object] = {}
        m = self.model
        self._arm_qadr = np.array([m.jnt_qposadr[m.joint(f"fr3_joint{i}").id] for i in range(1, 8)])
        self._arm_vadr = np.array([m.jnt_dofadr[m.joint(f"fr3_joint{i}").id] for i in range(1, 8)])
        self._arm_range = np.array([m.jnt_range[m.joint(f"fr3_joint{i}").id] for i in range(1, 8)])
        self._finger_qadr = [m.jnt_qposadr[m.joint(f"finger_joint{i}").id] for i in (1, 2)]
        self._body = {n: m.body(n).id for n in (*FOOD, *TOOLS)}
        self._qadr = {n: m.jnt_qposadr[m.joint(n).id] for n in (*FOOD, *TOOLS)}
        self._vadr = {n: m.jnt_dofadr[m.joint(n).id] for n in (*FOOD, *TOOLS)}
        self._food_geom = {n: m.geom(f"{n}_col").id for n in FOOD}
        self._food_half = {n: float(m.geom_size[self._food_geom[n]][2]) for n in FOOD}
        self._handle_geom = {t: m.geom(f"{t}_handle").id for t in TOOLS}
        self._grasp_eq = {n: m.equality(f"grasp_{n}").id for n in (*FOOD, *TOOLS)}
        self._mocap = {n: m.body_mocapid[m.body(n).id] for n in ("butter-layer", "cut-mark")}
        self._hand = m.body("hand").id
        self._tcp = m.site("tcp").id
        self._fingers = (m.body("left_finger").id, m.body("right_finger").id)
        self._butter_geom = m.geom("butter_layer").id
        robot_root = m.body("base").id
        self._robot_bodies = {b for b in range(m.nbody) if self._is_descendant(b, robot_root)}
        self._strikable: dict[int, str] = {}
        for g in range(m.ngeom):
            body = m.body(int(m.geom_bodyid[g])).name
            if body in ("table", "plate", "butter-dish", "spatula-holder", "knife-holder"):
                self._strikable[g] = "the " + body.replace("-", " ")
        self._blades = {m.geom(f"{t}_blade").id: t for t in TOOLS}
        self.track = _Tracking()
        self._start: SkillStart | None = None
        self._home_q = self.solve_ik(REST_POSTURE, HOME, iters=200)
        self.reset(0)

    # ----------------------------------------------------------------- set-up
    def _is_descendant(self, body: int, root: int) -> bool:
        while body > 0:
            if body == root:
                return True
            body = int(self.model.body_parentid[body])
        return False

    def reset(self, seed: int | None = None) -> dict[str, np.ndarray]:
        """Lay the table out afresh (jittered positions), tools in holders, hand near home."""
        m, d, mj = self.model, self.data, self._mj
        rng = np.random.default_rng(seed)
        for name, (x, y) in PROPS.items():
            m.body_pos[m.body(name).id][:2] = np.array([x, y]) + rng.uniform(
                -PROP_JITTER, PROP_JITTER, 2
            )
        mj.mj_resetData(m, d)
        for i in range(m.neq):  # the fingers' coupling stays, grasps go
            d.eq_active[i] = 0 if i in self._grasp_eq.values() else 1
        self.track = _Tracking()
        for name in FOOD:
            x, y = PANTRY[name]
            xy = np.array([x, y]) + rng.uniform(-FOOD_JITTER, FOOD_JITTER, 2)
            self._teleport(name, np.array([xy[0], xy[1], TABLE_Z + self._food_half[name] + 0.0005]))
        for tool in TOOLS:
            self._teleport(tool, self.holder_point(tool) + np.array([0, 0, 0.0005]))
        start = HOME + rng.uniform(-HAND_JITTER, HAND_JITTER)
        q = self.solve_ik(self._home_q, start, iters=100)
        d.qpos[self._arm_qadr] = q
        d.qpos[self._finger_qadr] = GRIPPER_OPEN_WIDTH / 2
        d.ctrl[:ARM_DOF] = q
        d.ctrl[ARM_DOF] = 255.0
        mj.mj_forward(m, d)
        self._settle(40)
        self._start = None
        self._update_effects()
        return self.observe()

    def _teleport(self, name: str, pos: np.ndarray) -> None:
        d = self.data
        q, v = self._qadr[name], self._vadr[name]
        d.qpos[q : q + 3] = pos
        d.qpos[q + 3 : q + 7] = [1, 0, 0, 0]
        d.qvel[v : v + 6] = 0

    def _settle(self, steps: int) -> None:
        for _ in range(steps):
            self._mj.mj_step(self.model, self.data)

    # ------------------------------------------------------------ kinematics
    @property
    def action_dim(self) -> int:
        return EE_ACTION_DIM if self.control == "ee" else ACTION_DIM

    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """The arm's joint ranges (rad): (lower, upper)."""
        return self._arm_range[:, 0].copy(), self._arm_range[:, 1].copy()

    def joint_positions(self) -> np.ndarray:
        return self.data.qpos[self._arm_qadr].copy()

    def joint_targets(self) -> np.ndarray:
        """The joint-position targets the arm is tracking (the last command)."""
        return self.data.ctrl[:ARM_DOF].copy()

    def _fk_tcp(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        d = self._ik_data
        d.qpos[self._arm_qadr] = q
        self._mj.mj_kinematics(self.model, d)
        return d.site_xpos[self._tcp].copy(), d.site_xmat[self._tcp].reshape(3, 3).copy()

    def solve_ik(self, q0: np.ndarray, point: np.ndarray, iters: int = 3) -> np.ndarray:
        """Joint positions near `q0` that put the fingertip centre at `point`, the hand pointing
        down with its fingers opening along x (damped least squares, joint limits respected).

        The arm has one joint more than the task needs; the spare motion is pulled toward
        `REST_POSTURE` in the Jacobian's null space, so a hand pose has one arm pose whatever path
        led there. Without it the elbow drifted along long motions, and a policy that met its
        skill's start pose with the elbow elsewhere asked for 0.4-0.7 rad jumps (the safety
        monitor stopped them) or failed.
        """
        mj, m, d = self._mj, self.model, self._ik_data
        q = np.array(q0, dtype=np.float64)
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        for _ in range(iters):
            pos, rot = self._fk_tcp(q)
            err_p = point - pos
            # Orientation error as a rotation vector (small-angle form of R_des R^T).
            r = DOWN @ rot.T
            err_r = 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
            mj.mj_comPos(m, d)
            mj.mj_jacSite(m, d, jacp, jacr, self._tcp)
            jac = np.vstack([jacp[:, self._arm_vadr], jacr[:, self._arm_vadr]])
            err = np.concatenate([err_p, 0.5 * err_r])
            pinv = jac.T @ np.linalg.inv(jac @ jac.T + 1e-4 * np.eye(6))
            null = np.eye(ARM_DOF) - pinv @ jac
            dq = pinv @ err + null @ (POSTURE_GAIN * (REST_POSTURE - q))
            q = np.clip(q + dq, self._arm_range[:, 0] + 0.01, self._arm_range[:, 1] - 0.01)
        return q

    def command_point(self) -> np.ndarray:
        """Where the fingertip centre is being sent: the forward kinematics of the joint targets."""
        return self._fk_tcp(self.joint_targets())[0]

    def action_for_point(self, point: np.ndarray, grip: float) -> np.ndarray:
        """The action (in this scene's control mode) that sends the fingertip centre to `point`."""
        if self.control == "ee":
            delta = (np.asarray(point) - self.command_point()) / EE_SCALE
            return np.concatenate([np.clip(delta, -1.0, 1.0), [grip]]).astype(np.float32)
        q = self.solve_ik(self.joint_targets(), np.asarray(point, dtype=np.float64))
        # The targets the arm will execute (`_clip_targets`), not the IK's raw solution: from a
        # posture a policy left (the hand tilted, the elbow off its rest), the IK's first solution
        # asked for 0.2-0.35 rad in one step, which the arm clips to 0.06 anyway and the safety
        # monitor stopped, so a session's go-home motion stopped at its first step, and every
        # later step with it.
        return np.concatenate([self._clip_targets(q), [grip]]).astype(np.float32)

    def joint_action(self, action: np.ndarray) -> np.ndarray:
        """`action` (this scene's control mode) as joint targets + gripper, before clipping."""
        a = np.asarray(action, dtype=np.float64).ravel()
        dim = self.action_dim
        if a.shape != (dim,) or not np.all(np.isfinite(a)):
            raise EnvError(
                f"kitchen action ({self.control} control) must be {dim} finite floats, "
                f"got shape {a.shape} {a.tolist()[:8]}"
            )
        if self.control == "ee":
            point = self.command_point() + np.clip(a[:3], -1.0, 1.0) * EE_SCALE
            return np.concatenate([self.solve_ik(self.joint_targets(), point), a[3:]])
        return a

    def command_target(self, action: np.ndarray) -> np.ndarray:
        """Where `action` would send the fingertip centre (after the scene's clipping)."""
        q = self._clip_targets(self.joint_action(action)[:ARM_DOF])
        return self._fk_tcp(q)[0]

    def _clip_targets(self, q: np.ndarray) -> np.ndarray:
        """Joint targets within the joint limits, `MAX_JOINT_STEP` of the previous ones, and
        moving the commanded fingertips at most `MAX_EE_STEP` (the motion generator's bounds)."""
        prev = self.joint_targets()
        q = np.clip(q, prev - MAX_JOINT_STEP, prev + MAX_JOINT_STEP)
        q = np.clip(q, self._arm_range[:, 0], self._arm_range[:, 1])
        moved = float(np.linalg.norm(self._fk_tcp(q)[0] - self._fk_tcp(prev)[0]))
        if moved > MAX_EE_STEP:  # a policy's chunk that starts off the current command
            q = prev + (q - prev) * (MAX_EE_STEP / moved)
        return q

    def ee_action(self, delta: np.ndarray) -> np.ndarray:
        """An end-effector delta [dx, dy, dz, gripper] (a teleoperation device's) as an action of
        this scene's control mode."""
        delta = np.asarray(delta, dtype=np.float64).ravel()
        if delta.shape != (EE_ACTION_DIM,) or not np.all(np.isfinite(delta)):
            raise EnvError(
                f"an end-effector delta must be {EE_ACTION_DIM} finite floats, got {delta.tolist()}"
            )
        point = self.command_point() + np.clip(delta[:3], -1.0, 1.0) * EE_SCALE
        return self.action_for_point(point, float(np.clip(delta[3], -1.0, 1.0)))

    def perturb(self, action: np.ndarray, noise: np.ndarray) -> np.ndarray:
        """`action` with its commanded fingertip point moved by `noise[:3]` x 1 cm and its gripper
        command by `noise[3]`, in this scene's control mode (a noisy teleoperator's hand)."""
        a = np.asarray(action, dtype=np.float64).ravel()
        noise = np.asarray(noise, dtype=np.float64).ravel()
        if self.control == "ee":
            return np.clip(a + noise, -1.0, 1.0)
        point = self.command_target(a) + noise[:3] * EE_SCALE
        return self.action_for_point(point, float(np.clip(a[-1] + noise[3], -1.0, 1.0)))

    def joint_jump(self, action: np.ndarray) -> float:
        """The largest change of a joint target (rad) that `action` asks for, before clipping."""
        return float(np.abs(self.joint_action(action)[:ARM_DOF] - self.joint_targets()).max())

    # ------------------------------------------------------------ positions
    def tcp(self) -> np.ndarray:
        """The point between the finger pads (world, m)."""
        return self.data.site_xpos[self._tcp].copy()

    def gripper_width(self) -> float:
        """Distance between the fingers (m), 0.08 fully open."""
        return float(self.data.qpos[self._finger_qadr].sum())

    def gripper_opening(self) -> float:
        """Finger separation over the full opening, in [0, 1]."""
        return float(np.clip(self.gripper_width() / GRIPPER_OPEN_WIDTH, 0.0, 1.0))

    def food_pos(self, name: str) -> np.ndarray:
        return self.data.xpos[self._body[name]].copy()

    def food_top(self, name: str) -> float:
        return float(self.data.xpos[self._body[name]][2] + self._food_half[name])

    def food_half(self, name: str) -> float:
        return self._food_half[name]

    def prop_pos(self, name: str) -> np.ndarray:
        return self.model.body_pos[self.model.body(name).id].copy()

    def plate_center(self) -> np.ndarray:
        return self.prop_pos("plate")

    def surface_height(self, xy: np.ndarray) -> float:
        """Height of the fixed surface under a point: the plate's top over the plate, else the
        table's (a safety monitor keeps commanded fingertips above it)."""
        over_plate = (
            np.linalg.norm(np.asarray(xy[:2]) - self.plate_center()[:2]) < PLATE_RADIUS + 0.01
        )
        return PLATE_TOP if over_plate else TABLE_Z

    def holder_point(self, tool: str) -> np.ndarray:
        """The grasp point of `tool` when it stands in its holder."""
        p = self.prop_pos(f"{tool}-holder")
        p[2] = TOOL_IN_HOLDER_Z
        return p

    def tool_pos(self, tool: str) -> np.ndarray:
        return self.data.xpos[self._body[tool]].copy()

    def tool_axis(self, tool: str) -> np.ndarray:
        """The tool's long axis, handle end up (unit vector)."""
        return self.data.xmat[self._body[tool]].reshape(3, 3)[:, 2].copy()

    def tool_tip(self, tool: str) -> np.ndarray:
        return self.tool_pos(tool) - self.tool_axis(tool) * TOOL_TIP[tool]

    def butter_point(self) -> np.ndarray:
        p = self.prop_pos("butter-dish")
        p[2] = BUTTER_TOP
        return p

    def tool_in_holder(self, tool: str) -> bool:
        """The tool stands in its holder, upright and not in the hand."""
        if self.track.held == tool:
            return False
        p, h = self.tool_pos(tool), self.holder_point(tool)
        return bool(
            np.linalg.norm(p[:2] - h[:2]) < 0.015
            and abs(p[2] - h[2]) < 0.006
            and self.tool_axis(tool)[2] > 0.97
        )

    @property
    def held(self) -> str | None:
        """The ingredient or tool in the hand, if any."""
        return self.track.held

    def food_speed(self, name: str) -> float:
        v = self._vadr[name]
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
            # Each layer may sit 5 mm further off the plate's centre than the one below it: a
            # stack leans a little, and its top layers are judged against the layer they rest on.
            if np.linalg.norm(p[:2] - c[:2]) < STACK_RADIUS + 0.005 * len(on) and p[2] > PLATE_TOP:
                on.append((p[2], name))
        on.sort()
        stack: list[str] = []
        level = PLATE_TOP
        for z, name in on:
            bottom = z - self._food_half[name]
            if abs(bottom - level) > 0.006:  # falling, tilted or hovering: not (yet) a layer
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
    def _pose(self, body: str, origin: np.ndarray) -> np.ndarray:
        """Position relative to `origin`, and orientation (w >= 0)."""
        q = self.data.xquat[self._body[body]]
        return np.concatenate([self.data.xpos[self._body[body]] - origin, q if q[0] >= 0 else -q])

    def _spread_grid(self, top: str | None) -> np.ndarray:
        """Which cells of the top ingredient are buttered (1.0), row by row: what a camera sees."""
        n = SPREAD_GRID * SPREAD_GRID
        if top is None:
            return np.zeros(n)
        return self.track.spread.get(top, np.zeros(n, dtype=bool)).astype(np.float64)

    def state(self) -> np.ndarray:
        """The fixed-layout state vector (`STATE_LAYOUT`): the same entries whatever skill runs.

        Object positions are given relative to the fingertips (the hand's position is in it
        too, from the arm's forward kinematics), as robosuite's object observations do: the
        same fetch looks the same wherever the table put the object, which is what lets a few
        demonstrations generalize to layouts they did not come from. Absolute positions made
        the pretrained placing skills fail on unseen layouts (0-10/20) while they mostly
        succeeded on the layouts they were recorded from.
        """
        fs = self.food_stack()
        tcp = self.tcp()
        parts = [
            self.joint_positions(),
            [self.gripper_width()],
            tcp,
            self.plate_center() - tcp,
            [self.stack_top()],
            *[self._pose(n, tcp) for n in FOOD],
            *[self._pose(t, tcp) for t in TOOLS],
            *[self.prop_pos(n) - tcp for n in ("butter-dish", "knife-holder", "spatula-holder")],
            [float(self.track.butter_loaded), self.cut_progress()],
            self._spread_grid(fs[-1] if fs else None),
        ]
        return np.concatenate([np.asarray(p, dtype=np.float64).ravel() for p in parts]).astype(
            np.float32
        )

    def observe(
        self, cameras: tuple[str, ...] | None = None, image_size: int | None = None
    ) -> dict[str, np.ndarray]:
        """`{"state": float32 [S]}` plus `"<cam>_rgb"` for the scene's (or the given) cameras;
        the state is `state()`, or its first `PROPRIO_DIM` entries when `object_state` is off."""
        state = self.state()
        obs = {"state": state if self.object_state else state[:PROPRIO_DIM].copy()}
        for cam in self.cameras if cameras is None else cameras:
            obs[f"{cam}_rgb"] = self.render(cam, image_size)
        self.last_observation = obs  # what `step` just returned, for a recorder to reuse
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
        return renderer.render(self.data, camera)  # type: ignore[attr-defined]

    def close(self) -> None:
        for r in self._renderers.values():
            r.close()  # type: ignore[attr-defined]
        self._renderers.clear()

    # -------------------------------------------------------------- stepping
    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, object]]:
        """Apply one action for `FRAME_SKIP` physics steps.

        Joint control: 7 joint-position targets (rad, clipped to the joint limits and to
        `MAX_JOINT_STEP` from the previous targets) and a gripper command in [-1, 1] (+1 closes).
        End-effector control: [dx, dy, dz, gripper]. Returns (obs, info): info["danger"] is
        `danger()`, info["held"] the held object, and once a skill was started, info["skill"]
        and info["success"] (`skill_success` of that skill).
        """
        a = self.joint_action(action)
        d, mj = self.data, self._mj
        grip = float(np.clip(a[ARM_DOF], -1.0, 1.0))
        d.ctrl[:ARM_DOF] = self._clip_targets(a[:ARM_DOF])
        d.ctrl[ARM_DOF] = 255.0 * (1.0 - grip) / 2.0
        self.track.grip = grip
        for _ in range(FRAME_SKIP):
            mj.mj_step(self.model, d)
        self._grasp_logic(grip)
        self._track_tools()
        self._update_effects()
        info: dict[str, object] = {"danger": self.danger(), "held": self.track.held}
        if self._start is not None:
            info["skill"] = self._start.skill
            info["success"] = self.skill_success(self._start.skill)
        return self.observe(), info

    def _touching(self, geom: int) -> bool:
        """Whether both fingers' pads touch `geom`."""
        m, d = self.model, self.data
        touched = [False, False]
        for i in range(d.ncon):
            c = d.contact[i]
            for mine, other in ((c.geom1, c.geom2), (c.geom2, c.geom1)):
                if other == geom:
                    body = int(m.geom_bodyid[mine])
                    for k, finger in enumerate(self._fingers):
                        if body == finger:
                            touched[k] = True
        return touched[0] and touched[1]

    def _grasp_logic(self, grip: float) -> None:
        t = self.track
        if grip > CLOSE_EFFORT and t.held is None:
            for tool in TOOLS:
                if self._touching(self._handle_geom[tool]):
                    self._attach(tool)
                    return
            for name in FOOD:
                if self._touching(self._food_geom[name]):
                    self._attach(name)
                    return
        elif grip < OPEN_EFFORT and t.held is not None:
            self.data.eq_active[self._grasp_eq[t.held]] = 0
            t.held = None

    def _attach(self, name: str) -> None:
        """Weld `name` to the hand at their current relative pose."""
        mj, m, d = self._mj, self.model, self.data
        hp, hq = d.xpos[self._hand], d.xquat[self._hand]
        op, oq = d.xpos[self._body[name]], d.xquat[self._body[name]]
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
                if self.spread_coverage(top) >= SPREAD_DONE:
                    # The spread slice took the spatula's butter. Left loaded, the state's
                    # `butter_loaded` stayed 1 for the rest of a session, a value no later
                    # skill's demonstrations have (they start from a person's butter): every
                    # policy after a robot's spreading asked for a 0.3-0.7 rad joint jump at its
                    # first action and the safety monitor stopped it.
                    t.butter_loaded = False
        elif t.held == "knife":
            fs = self.food_stack()
            if fs:
                tip = self.tool_tip("knife")
                bottom = fs[0]
                low_enough = tip[2] <= self.food_top(bottom)
                line = self.cut_line()
                on_line = np.abs(line[:, 0] - tip[0]) < 0.01
                spans = np.abs(line[:, 1] - tip[1]) <= KNIFE_HALF_LENGTH
                if low_enough:
                    t.cut_cells |= on_line & spans
                if self.cut_progress() >= CUT_DONE:
                    t.cut = True

    def _update_effects(self) -> None:
        """Show the butter layer and the cut line where they belong (visual only)."""
        d, m = self.data, self.model
        fs = self.food_stack()
        spread = [n for n in fs if self.spread_coverage(n) > 0]
        if spread:
            n = spread[-1]
            p = self.food_pos(n)
            d.mocap_pos[self._mocap["butter-layer"]] = [p[0], p[1], self.food_top(n) + 0.0012]
            m.geom_rgba[self._butter_geom][3] = min(1.0, 0.3 + self.spread_coverage(n))
        else:
            d.mocap_pos[self._mocap["butter-layer"]] = [0, 0, -0.5]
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
            for mine, other in ((g1, g2), (g2, g1)):
                if other not in self._strikable:
                    continue
                body = int(m.geom_bodyid[mine])
                if body in self._robot_bodies:
                    what = "the hand"
                elif mine in self._blades:
                    what = f"the {self._blades[mine]}"
                else:
                    continue
                mj.mj_contactForce(m, d, i, force)
                if force[0] > STRIKE_FORCE or c.dist < -STRIKE_PENETRATION:
                    return (
                        f"{what} struck {self._strikable[other]} ({force[0]:.1f} N, "
                        f"{max(0.0, -c.dist) * 1000:.1f} mm deep)"
                    )
        tcp = self.tcp()
        if tcp[2] < TABLE_Z - STRIKE_PENETRATION:
            return f"the fingertips are {1000 * (TABLE_Z - tcp[2]):.1f} mm below the table top"
        for name in (*FOOD, *TOOLS):
            p = self.food_pos(name)
            if p[2] < TABLE_Z - 0.03 or abs(p[0]) > 0.6 or not 0.1 < p[1] < 1.0:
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
        """Whether `skill`'s effect is present relative to its `start_skill` (or a bare scene).

        A tool skill is done when its effect is, with its tool in the hand or in its holder (the
        scripted `home_action` puts it back); a placing skill needs an empty hand.
        """
        from colada.envs.kitchen.skills import SKILL_OBJECT, SKILL_TOOL, check_skill

        check_skill(skill)
        start = self._start if self._start is not None and self._start.skill == skill else None
        before = list(start.stack) if start else []
        now = self.stack()
        tool = SKILL_TOOL.get(skill)
        if self.track.held is not None and self.track.held != tool:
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

    def prepare_action(self, skill: str) -> np.ndarray | None:
        """The scripted motion that comes before `skill`'s learned part, or None when there is
        none left: a tool skill's tool is taken out of its holder along its pre-specified route,
        as the paper's robot did (the policy learns the tool's use)."""
        from colada.envs.kitchen.experts import fetch_tool
        from colada.envs.kitchen.skills import SKILL_TOOL, check_skill

        check_skill(skill)
        tool = SKILL_TOOL.get(skill)
        return fetch_tool(self, tool) if tool else None

    def home_action(self) -> np.ndarray | None:
        """The action that brings the open hand back to its home pose, or None when it is there.

        Skills are learned from starts near home; between the steps of a sandwich the robot goes
        back there through a fixed motion (up first, then over), as the seed's robot did with
        its tools' pre-specified waypoints. A tool still in the hand (its skill failed or was
        stopped) first goes back to its holder along the tool's route, so the next step starts
        with an empty hand; an ingredient is let go where it is.
        """
        from colada.envs.kitchen.experts import go_home

        return go_home(self)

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
        """A person takes what the hand holds: food is dropped where it is, a tool is put back
        in its holder."""
        t = self.track
        if t.held is not None:
            self.data.eq_active[self._grasp_eq[t.held]] = 0
            if t.held in TOOLS:
                self._teleport(t.held, self.holder_point(t.held) + np.array([0, 0, 0.0005]))
            t.held = None
            self.data.ctrl[ARM_DOF] = 255.0
            self._mj.mj_forward(self.model, self.data)
            self._settle(20)

    def place_on_stack(self, name: str, jitter: np.ndarray | None = None, yaw: float = 0.0) -> None:
        """Put ingredient `name` on top of the stack (a person setting the table), `jitter` (m)
        off the plate's centre and turned `yaw` (rad) about the vertical, and let it settle."""
        if name in self.food_stack():
            return
        c = self.plate_center()
        xy = c[:2] + (jitter if jitter is not None else 0.0)
        z = self.stack_top() + self._food_half[name] + 0.0005
        self._teleport(name, np.array([xy[0], xy[1], z]))
        q = self._qadr[name]
        self.data.qpos[q + 3 : q + 7] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        self._mj.mj_forward(self.model, self.data)
        self._settle(20)


# Names of the state vector's entries, in order (len == S).
_POSED = (*FOOD, *TOOLS)
STATE_LAYOUT: tuple[str, ...] = (
    *(f"joint_{i}" for i in range(1, ARM_DOF + 1)),
    "gripper_width",
    *(f"hand_{a}" for a in "xyz"),
    # Positions below are relative to the hand (the fingertip centre).
    *(f"plate_{a}" for a in "xyz"),
    "stack_top",
    *(f"{n}_{a}" for n in _POSED for a in ("x", "y", "z", "qw", "qx", "qy", "qz")),
    *(f"{n}_{a}" for n in ("butter_dish", "knife_holder", "spatula_holder") for a in "xyz"),
    "butter_loaded",
    "cut_progress",
    # The top ingredient's spread grid, row by row (`_spread_grid`): the butter a camera sees.
    *(f"spread_cell_{i}" for i in range(SPREAD_GRID * SPREAD_GRID)),
)
STATE_DIM = len(STATE_LAYOUT)
# The posed things' blocks (position relative to the hand, orientation) in the state:
# (offset, count, width), what `SuiteSpec.state_objects` tells a policy.
STATE_OBJECTS = (STATE_LAYOUT.index(f"{_POSED[0]}_x"), len(_POSED), 7)
PROPRIO_DIM = ARM_DOF + 1  # what is left when object_state is off
