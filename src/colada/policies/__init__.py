"""Policies: ACT (CVAE), ACT-LoRA adapters, the GMM-LoRA baseline, normalization."""

from colada.policies.act import PRESETS, ACTConfig
from colada.policies.base import SkillModel, policy_class, policy_kinds, register_policy
from colada.policies.normalize import NormStats

__all__ = [
    "PRESETS",
    "ACTConfig",
    "NormStats",
    "SkillModel",
    "policy_class",
    "policy_kinds",
    "register_policy",
]
