"""The skill library on disk, and skill matching by sentence embeddings."""

from colada.skills.library import PolicySpec, SkillInfo, SkillLibrary, policy_spec, slugify

__all__ = ["PolicySpec", "SkillInfo", "SkillLibrary", "policy_spec", "slugify"]
