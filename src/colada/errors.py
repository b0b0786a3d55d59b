"""Typed errors. Every message is one line that says what was wrong and where.

The CLI catches `ColadaError`, prints its message and exits with status 2.
"""

from __future__ import annotations


class ColadaError(Exception):
    """Base class of every error COLADA raises on bad input or bad state."""


class ConfigError(ColadaError, ValueError):
    """A configuration value is out of range or inconsistent."""


class EpisodeError(ColadaError):
    """An episode file is malformed: wrong shape, dtype, NaN/inf, empty, length mismatch."""

    def __init__(self, path: object, message: str, demo: str | None = None, key: str | None = None):
        where = str(path)
        if demo is not None:
            where += f" {demo}"
        if key is not None:
            where += f"/{key}"
        super().__init__(f"{where}: {message}")
        self.path, self.demo, self.key = path, demo, key


class ShapeMismatchError(ColadaError, ValueError):
    """Data does not match the shapes a policy or library expects."""


class LibraryError(ColadaError):
    """A skill library folder is missing, corrupt or inconsistent."""


class IntegrityError(LibraryError):
    """A library file does not match the sha256 its manifest records."""


class UnknownSkillError(ColadaError, KeyError):
    """A skill name is not in the library."""

    def __str__(self) -> str:  # KeyError quotes its message; keep it one readable line
        return str(self.args[0]) if self.args else "unknown skill"


class UnknownNameError(ColadaError, KeyError):
    """An unknown suite, task, camera, domain, scenario or backend name."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else "unknown name"


class EnvError(ColadaError):
    """A simulation or robot environment cannot be created or stepped."""


class RenderError(EnvError):
    """Offscreen rendering is unavailable (no working MUJOCO_GL backend)."""


class DialogError(ColadaError):
    """The dialog or a planner backend failed in a way the user must hear about."""


class LLMError(DialogError):
    """An LLM server is unreachable, times out, or keeps returning malformed tool calls."""


class SpeechError(ColadaError):
    """Audio devices, audio files or speech backends failed."""


class SafetyViolation(ColadaError):
    """An action or state broke a safety limit; the skill is stopped."""

    def __init__(self, kind: str, message: str):
        super().__init__(f"safety stop ({kind}): {message}")
        self.kind = kind


class HardwareError(ColadaError):
    """A robot, camera or input device is missing or misconfigured."""


class StudyError(ColadaError):
    """The user-study store or analysis got bad input."""


class MissingSystemPackage(ColadaError):
    """An optional system library or program is not installed; `package` is what to install.

    The message names the Debian/Ubuntu package, e.g. "PortAudio library not found, needed for
    the microphone and speaker: apt-get install libportaudio2".
    """

    def __init__(self, what: str, package: str, needed_for: str, hint: str = ""):
        super().__init__(
            f"{what} not found, needed for {needed_for}: apt-get install {package}"
            + (f" ({hint})" if hint else "")
        )
        self.what, self.package, self.needed_for = what, package, needed_for


class MissingAudioPackage(MissingSystemPackage, SpeechError):
    """PortAudio (sound devices) or espeak-ng (a voice) is missing."""
