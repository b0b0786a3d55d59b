"""Episode files (HDF5) and torch datasets over them."""

from colada.data.episodes import (
    SCHEMA_VERSION,
    Episode,
    EpisodeFile,
    read_episodes,
    validate_episodes,
    write_episodes,
)

__all__ = [
    "SCHEMA_VERSION",
    "Episode",
    "EpisodeFile",
    "read_episodes",
    "validate_episodes",
    "write_episodes",
]
