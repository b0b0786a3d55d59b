"""What every policy family's config shares: sizes by name, JSON both ways, and the checks of
the fields every family has."""

from __future__ import annotations

from dataclasses import asdict, fields
from typing import TYPE_CHECKING, Any, ClassVar

from colada.errors import ConfigError
from colada.policies.backbone import check_backbone

if TYPE_CHECKING:  # typing.Self is Python 3.11+
    from typing_extensions import Self


class PolicyConfig:
    """Mixed into a family's frozen dataclass config, which has `state_dim`, `action_dim`,
    `cameras`, `d_model`, `n_heads` and `backbone`. `family` names it in errors; `presets` are
    its named sizes (field overrides)."""

    family: ClassVar[str]
    presets: ClassVar[dict[str, dict[str, Any]]]

    def _check_common(self) -> None:
        """Called first by the family's `__post_init__`: cameras as a tuple, and the checks
        every family needs."""
        object.__setattr__(self, "cameras", tuple(self.cameras))  # type: ignore[attr-defined]
        s, a = self.state_dim, self.action_dim  # type: ignore[attr-defined]
        if s <= 0 or a <= 0:
            raise ConfigError(f"state_dim and action_dim must be positive, got {s}, {a}")
        d, h = self.d_model, self.n_heads  # type: ignore[attr-defined]
        if d % h:
            raise ConfigError(f"d_model {d} is not divisible by n_heads {h}")
        cameras = self.cameras  # type: ignore[attr-defined]
        if len(set(cameras)) != len(cameras):
            raise ConfigError(f"cameras must be distinct, got {cameras}")
        check_backbone(self.backbone)  # type: ignore[attr-defined]

    def to_json(self) -> dict[str, Any]:
        d = asdict(self)  # type: ignore[call-overload]
        d["cameras"] = list(d["cameras"])
        return d

    @classmethod
    def from_preset(cls, preset: str, state_dim: int, action_dim: int, **overrides: Any) -> Self:
        """The config of a named size (`presets`), with field overrides."""
        if preset not in cls.presets:
            raise ConfigError(
                f"unknown {cls.family} preset '{preset}' (known: {', '.join(cls.presets)})"
            )
        return cls(
            state_dim=state_dim, action_dim=action_dim, **{**cls.presets[preset], **overrides}
        )  # type: ignore[call-arg]

    @classmethod
    def from_json(cls, obj: dict[str, Any]) -> Self:
        unknown = set(obj) - {f.name for f in fields(cls)}  # type: ignore[arg-type]
        if unknown:
            raise ConfigError(f"{cls.family} config has unknown fields: {sorted(unknown)}")
        return cls(**obj)
