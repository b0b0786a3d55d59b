"""Environments: Meta-World suites, the sandwich kitchen, experts, robot/camera protocols."""

from colada.envs.render import select_gl_backend

select_gl_backend()  # before anything imports mujoco

# ruff: noqa: E402

from colada.envs.base import (
    EnvOptions,
    SkillEnv,
    SuiteSpec,
    TaskSpec,
    get_suite,
    list_suites,
    make_env,
    register_suite,
)

__all__ = [
    "EnvOptions",
    "SkillEnv",
    "SuiteSpec",
    "TaskSpec",
    "get_suite",
    "list_suites",
    "make_env",
    "register_suite",
]
