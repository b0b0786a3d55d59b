"""The skill library on disk, and skill matching by sentence embeddings."""

from colada.skills.library import (
    LibraryPolicies,
    PolicySpec,
    SkillInfo,
    SkillLibrary,
    policy_spec,
    slugify,
)

__all__ = ["LibraryPolicies", "PolicySpec", "SkillInfo", "SkillLibrary", "policy_spec", "slugify"]
