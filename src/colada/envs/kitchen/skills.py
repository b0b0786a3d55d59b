"""The kitchen's skills, their preconditions, and sandwiches as sequences of skills."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from colada.errors import UnknownNameError


@dataclass(frozen=True)
class KitchenSkill:
    """One step of sandwich making: a name, what a person would call it, a step limit."""

    name: str
    description: str
    max_steps: int


SKILLS: tuple[KitchenSkill, ...] = (
    KitchenSkill("place-bottom-bread", "place the bottom slice of bread on the plate", 220),
    KitchenSkill("add-ham", "add ham to the sandwich", 220),
    KitchenSkill("add-cheese", "add cheese to the sandwich", 220),
    KitchenSkill("add-lettuce", "add lettuce to the sandwich", 220),
    KitchenSkill("add-tomato", "add tomato to the sandwich", 220),
    KitchenSkill("spread-butter", "spread butter on the bread", 200),
    KitchenSkill("cut-sandwich", "cut the sandwich in half", 160),
    KitchenSkill("place-top-bread", "put the top slice of bread on the sandwich", 220),
)
SKILL_NAMES: tuple[str, ...] = tuple(s.name for s in SKILLS)
SKILL_BY_NAME: dict[str, KitchenSkill] = {s.name: s for s in SKILLS}

# The ingredient each placing skill puts on the stack.
SKILL_OBJECT: dict[str, str] = {
    "place-bottom-bread": "bottom-bread",
    "add-ham": "ham",
    "add-cheese": "cheese",
    "add-lettuce": "lettuce",
    "add-tomato": "tomato",
    "place-top-bread": "top-bread",
}
# The tool each tool skill uses. As in the paper, the robot fetches it from its holder and puts it
# back by pre-specified motions (`KitchenScene.prepare_action`, `home_action`); the skill itself,
# what a policy learns, is the tool's use.
SKILL_TOOL: dict[str, str] = {"spread-butter": "spatula", "cut-sandwich": "knife"}
FILLINGS = ("ham", "cheese", "lettuce", "tomato")
# Skill folds for the continual-learning benchmark (4 folds of 2).
FOLDS: tuple[tuple[str, ...], ...] = (
    ("place-bottom-bread", "add-ham"),
    ("add-cheese", "spread-butter"),
    ("add-lettuce", "cut-sandwich"),
    ("add-tomato", "place-top-bread"),
)


def check_skill(skill: str) -> KitchenSkill:
    """The skill named `skill`, or UnknownNameError listing the known ones."""
    if skill not in SKILL_BY_NAME:
        raise UnknownNameError(
            f"the kitchen has no skill '{skill}' (known: {', '.join(SKILL_NAMES)})"
        )
    return SKILL_BY_NAME[skill]


@dataclass(frozen=True)
class Sandwich:
    """A sandwich configuration: the ordered skills that make it."""

    name: str
    description: str
    skills: tuple[str, ...]

    def __post_init__(self) -> None:
        for s in self.skills:
            check_skill(s)

    @property
    def layers(self) -> list[str]:
        """The stack this sandwich should end with, bottom to top (see `KitchenScene.stack`)."""
        return sandwich_layers(self.skills)


SANDWICHES: dict[str, Sandwich] = {
    s.name: s
    for s in (
        Sandwich(
            "ham-and-cheese",
            "a buttered ham and cheese sandwich, cut in half",
            (
                "place-bottom-bread",
                "spread-butter",
                "add-ham",
                "add-cheese",
                "place-top-bread",
                "cut-sandwich",
            ),
        ),
        Sandwich(
            "veggie",
            "a lettuce, tomato and cheese sandwich",
            ("place-bottom-bread", "add-lettuce", "add-tomato", "add-cheese", "place-top-bread"),
        ),
        Sandwich(
            "club",
            "everything: butter, lettuce, tomato, ham and cheese, cut in half",
            (
                "place-bottom-bread",
                "spread-butter",
                "add-lettuce",
                "add-tomato",
                "add-ham",
                "add-cheese",
                "place-top-bread",
                "cut-sandwich",
            ),
        ),
    )
}


def get_sandwich(name: str) -> Sandwich:
    if name not in SANDWICHES:
        raise UnknownNameError(f"unknown sandwich '{name}' (known: {', '.join(SANDWICHES)})")
    return SANDWICHES[name]


def sandwich_layers(skills: Sequence[str]) -> list[str]:
    """The stack a sequence of skills builds, bottom to top ("butter" where spread)."""
    from colada.envs.kitchen.scene import BUTTER

    layers: list[str] = []
    for s in skills:
        check_skill(s)
        if s == "spread-butter":
            layers.append(BUTTER)
        elif s in SKILL_OBJECT:
            layers.append(SKILL_OBJECT[s])
    return layers


def sandwich_success(scene: object, sandwich: str | Sandwich | Sequence[str]) -> bool:
    """Task-level success: the stack matches the plan in order, cut iff the plan cuts, hand empty.

    `scene` is a `KitchenScene`; `sandwich` a name from `SANDWICHES`, a `Sandwich`, or skills.
    """
    if isinstance(sandwich, str):
        skills: Sequence[str] = get_sandwich(sandwich).skills
    elif isinstance(sandwich, Sandwich):
        skills = sandwich.skills
    else:
        skills = list(sandwich)
    wants_cut = "cut-sandwich" in skills
    return (
        scene.stack() == sandwich_layers(skills)  # type: ignore[attr-defined]
        and bool(scene.track.cut) == wants_cut  # type: ignore[attr-defined]
        and scene.held is None  # type: ignore[attr-defined]
        and all(scene.tool_in_holder(t) for t in ("knife", "spatula"))  # type: ignore[attr-defined]
    )


# How far off the plate's centre a precondition's layers are laid (m, per axis). A session's
# later steps start from the robot's own placements, which land up to a centimetre or two off;
# at +-4 mm no demonstration showed such a stack.
STACK_JITTER = 0.012
# And how far they are turned about the vertical (rad). The robot's own placements turn a slice
# 2-6 degrees; with every precondition's layers square, place-top-bread went 7/12 -> 1/12 on
# stacks turned by 5 degrees (s.d.).
STACK_YAW = np.deg2rad(8.0)


def prepare_precondition(scene: object, skill: str, rng: np.random.Generator) -> None:
    """Teleport a freshly reset scene into a random state from which `skill` makes sense.

    Placing skills see the bottom bread on the plate and a random subset of the other fillings
    in random order (so a policy meets different stack heights); the cutter sees a whole sandwich.
    """
    check_skill(skill)
    s = scene

    def put(name: str) -> None:
        s.place_on_stack(
            name,
            rng.uniform(-STACK_JITTER, STACK_JITTER, 2),  # type: ignore[attr-defined]
            yaw=float(rng.uniform(-STACK_YAW, STACK_YAW)),
        )

    def butter() -> None:
        s.apply_by_person("spread-butter")  # type: ignore[attr-defined]
        # A robot's strokes stop once SPREAD_DONE is covered and leave a cell or two bare (the
        # expert's, always the last); a person's butter covering every cell was all that the
        # placing skills had seen, and add-ham after a robot's spreading went 7/10 -> 0/10
        # for that one bare cell in the state's spread grid.
        cells = s.track.spread[s.food_stack()[-1]]  # type: ignore[attr-defined]
        cells[rng.permutation(cells.size)[: int(rng.integers(0, 3))]] = False

    if skill == "place-bottom-bread":
        return
    put("bottom-bread")
    if skill == "spread-butter":
        return
    if rng.random() < 0.5:
        butter()
    target = SKILL_OBJECT.get(skill)
    others = [f for f in FILLINGS if f != target]
    if skill in ("place-top-bread", "cut-sandwich"):
        k = int(rng.integers(1, 4))
    else:
        k = int(rng.integers(0, 3))
    for i in rng.permutation(len(others))[:k]:
        put(others[int(i)])
    if skill == "cut-sandwich":
        put("top-bread")
