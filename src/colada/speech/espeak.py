"""espeak-ng text to speech (Debian's `espeak-ng`): the fallback voice, robotic but instant."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from colada.errors import MissingAudioPackage, SpeechError
from colada.speech.audio import read_audio
from colada.speech.base import register_tts


@register_tts("espeak")
class EspeakTTS:
    """Runs the `espeak-ng` program; `voice` is an espeak voice name such as "en-us" or "en-us+f2"."""

    name = "espeak"

    def __init__(
        self,
        voice: str = "en-us",
        rate_wpm: int = 165,
        pitch: int = 50,
        executable: str = "espeak-ng",
    ):
        exe = shutil.which(executable)
        if exe is None:
            raise MissingAudioPackage(f"{executable} (on PATH)", "espeak-ng", "the espeak voice")
        self.executable, self.voice, self.rate_wpm, self.pitch = exe, voice, rate_wpm, pitch

    def synthesize(self, text: str) -> tuple[np.ndarray, int]:
        if not text.strip():
            raise SpeechError("espeak: nothing to say (empty text)")
        with tempfile.TemporaryDirectory(prefix="colada-espeak-") as tmp:
            out = Path(tmp) / "speech.wav"
            cmd = [
                self.executable,
                "-v",
                self.voice,
                "-s",
                str(self.rate_wpm),
                "-p",
                str(self.pitch),
                "-w",
                str(out),
                "--",
                text,
            ]
            try:
                proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
            except subprocess.TimeoutExpired as e:
                raise SpeechError(f"espeak-ng took over 60 s on {len(text)} characters") from e
            if proc.returncode != 0 or not out.is_file():
                msg = (proc.stderr or proc.stdout).strip().splitlines()
                raise SpeechError(
                    f"espeak-ng -v {self.voice} failed: {msg[0] if msg else proc.returncode}"
                )
            return read_audio(out)
