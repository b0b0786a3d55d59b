"""A machine without PortAudio or espeak-ng: the user hears which package to install.

PortAudio is hidden for real, not mocked: in a private mount namespace its shared library files
are covered by empty files and the loader cache is rebuilt without them, so `sounddevice` fails
at import exactly as on a fresh machine ("PortAudio library not found"). Where PortAudio is
truly absent the commands run as they are.
"""

from __future__ import annotations

import ctypes.util
import glob
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from colada.errors import MissingAudioPackage, SpeechError


def _without_portaudio(tmp_path: Path) -> list[str]:
    """A command prefix that runs its command where PortAudio cannot be found."""
    if ctypes.util.find_library("portaudio") is None:
        return []  # a fresh machine already
    patterns = (
        "/usr/lib/*/libportaudio.so*",
        "/usr/lib/libportaudio.so*",
        "/usr/local/lib/libportaudio.so*",
    )
    libs = sorted({os.path.realpath(p) for pattern in patterns for p in glob.glob(pattern)})
    if os.geteuid() != 0 or shutil.which("unshare") is None or not libs:
        pytest.skip("hiding PortAudio needs root and unshare(1) (a private mount namespace)")
    cache = tmp_path / "ld.so.cache"
    script = "set -e\n" + "".join(f"mount --bind /dev/null '{lib}'\n" for lib in libs)
    script += f"ldconfig -C '{cache}' 2>/dev/null\nmount --bind '{cache}' /etc/ld.so.cache\n"
    script += 'exec "$@"\n'
    return ["unshare", "--mount", "sh", "-c", script, "sh"]


def _run(
    prefix: list[str], code_or_args: list[str], stdin: str = ""
) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*prefix, sys.executable, *code_or_args], input=stdin, capture_output=True,
                          text=True, timeout=120, env={**os.environ, "OMP_NUM_THREADS": "1"})  # fmt: skip


def test_without_portaudio_sounddevice_itself_fails(tmp_path: Path) -> None:
    """The simulation is real: the third-party import fails the way a fresh machine's does."""
    r = _run(_without_portaudio(tmp_path), ["-c", "import sounddevice"])
    assert r.returncode == 1 and "OSError: PortAudio library not found" in r.stderr


def test_without_portaudio_the_microphone_names_the_package(tmp_path: Path) -> None:
    code = (
        "from colada.errors import MissingAudioPackage, SpeechError\n"
        "from colada.speech import Microphone\n"
        "try:\n    Microphone()\n"
        "except MissingAudioPackage as e:\n"
        "    assert isinstance(e, SpeechError) and e.package == 'libportaudio2', e\n    print(e)\n"
    )
    r = _run(_without_portaudio(tmp_path), ["-c", code])
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == (
        "PortAudio library not found, needed for the microphone and speaker: "
        "apt-get install libportaudio2 (or use WAV files)"
    )


def test_without_portaudio_chat_speech_is_one_line_and_exit_2(tmp_path: Path) -> None:
    args = ["-m", "colada.cli", "chat", "--speech", "--dialog-only", "--stt", "pocketsphinx",
            "--tts", "espeak", "--vad", "webrtc"]  # fmt: skip
    r = _run(_without_portaudio(tmp_path), args, stdin="")
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert lines[0].startswith("colada chat: error: PortAudio library not found")
    assert "apt-get install libportaudio2" in lines[0]


def test_without_espeak_ng_the_voice_names_the_package(tmp_path: Path) -> None:
    from colada.speech import make_tts

    with pytest.raises(MissingAudioPackage, match=r"apt-get install espeak-ng") as info:
        make_tts("espeak", executable=str(tmp_path / "espeak-ng"))  # a program that is not there
    assert isinstance(info.value, SpeechError) and info.value.package == "espeak-ng"
