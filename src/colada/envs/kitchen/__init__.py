"""The sandwich kitchen: the paper's study domain as a MuJoCo scene with a Franka FR3.

`KitchenScene` is the persistent tabletop that agents run whole sandwiches in; the `kitchen`
suite (one task per skill, `KitchenSkillEnv`) is what `colada record/pretrain/learn/eval` use.
"""

from colada.envs.render import select_gl_backend

select_gl_backend()  # before anything imports mujoco

# ruff: noqa: E402

from colada.envs.base import SuiteSpec, TaskSpec, register_suite
from colada.envs.kitchen.env import KitchenSkillEnv, make_kitchen_env
from colada.envs.kitchen.experts import expert_action
from colada.envs.kitchen.scene import (
    ACTION_DIM,
    BUTTER,
    CAMERAS,
    EE_ACTION_DIM,
    FOOD,
    PROPRIO_DIM,
    STATE_DIM,
    STATE_LAYOUT,
    STATE_OBJECTS,
    TABLE_Z,
    TOOLS,
    WORKSPACE,
    KitchenScene,
)
from colada.envs.kitchen.skills import (
    FOLDS,
    SANDWICHES,
    SKILL_NAMES,
    SKILLS,
    Sandwich,
    get_sandwich,
    sandwich_layers,
    sandwich_success,
)

SUITE = register_suite(
    SuiteSpec(
        name="kitchen",
        description="sandwich making on one tabletop (Franka FR3, joint-position control): 8 skills that compose",
        tasks=tuple(
            TaskSpec(name=s.name, description=s.description, max_steps=s.max_steps) for s in SKILLS
        ),
        folds=FOLDS,
        cameras=CAMERAS,
        factory=make_kitchen_env,
        # 2: state has the skill's object and destination; 3: looser expert arrival;
        # 4: proportional expert drive, spreading in two strokes, the spread grid in the state;
        # 5: straight-line expert drive, the destination relative to the skill's object;
        # 6: the Franka FR3 in joint-position control, contact-honest grasps and tools, and a
        # state with no per-skill entries; 7: object positions relative to the hand, fillings
        # 12 mm thick, commanded fingertip steps bounded at 1.5 cm, one arm posture per hand pose;
        # 8: experts record the joint targets the arm executes, preconditions' layers up to
        # 12 mm off centre, action noise horizontal only
        version=8,
        state_objects=STATE_OBJECTS,
    )
)

__all__ = [
    "ACTION_DIM",
    "BUTTER",
    "CAMERAS",
    "EE_ACTION_DIM",
    "FOLDS",
    "FOOD",
    "PROPRIO_DIM",
    "SANDWICHES",
    "SKILLS",
    "SKILL_NAMES",
    "STATE_DIM",
    "STATE_LAYOUT",
    "STATE_OBJECTS",
    "SUITE",
    "TABLE_Z",
    "TOOLS",
    "WORKSPACE",
    "KitchenScene",
    "KitchenSkillEnv",
    "Sandwich",
    "expert_action",
    "get_sandwich",
    "make_kitchen_env",
    "sandwich_layers",
    "sandwich_success",
]
