"""`colada transcribe FILE.wav [--backend whisper|pocketsphinx|openai]`: speech to text, printed."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from colada.errors import ConfigError, SpeechError


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("transcribe", help="speech -> text: print what an audio file says")
    p.add_argument("file", type=Path, help="audio file (WAV, FLAC or OGG)")
    p.add_argument(
        "--backend",
        default="whisper",
        choices=["whisper", "pocketsphinx", "openai"],
        help="speech-to-text backend (default whisper, offline)",
    )
    p.add_argument(
        "--phrase",
        action="append",
        default=[],
        metavar="TEXT",
        help="a phrase the speaker is likely to say (repeatable): Whisper's prompt, "
        "pocketsphinx's grammar",
    )
    p.add_argument("--phrases", type=Path, metavar="FILE", help="phrases, one per line")
    p.add_argument(
        "--model", help="whisper: a local CTranslate2 model folder; openai: the model name"
    )
    p.add_argument(
        "--json", action="store_true", help="print text, confidence and duration as JSON"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from colada.speech import make_stt, read_audio

    phrases = list(args.phrase)
    if args.phrases is not None:
        try:
            phrases += [ln.strip() for ln in args.phrases.read_text().splitlines() if ln.strip()]
        except OSError as e:
            raise SpeechError(f"{args.phrases}: cannot read phrases ({e.strerror})") from e
    options: dict[str, object] = {"vocabulary": phrases}
    if args.model:
        if args.backend == "pocketsphinx":
            raise ConfigError(
                "--model applies to whisper (a model folder) and openai (a model name)"
            )
        options["model"] = args.model
    audio, rate = read_audio(args.file)  # fail on a bad file before loading a model
    stt = make_stt(args.backend, **options)
    result = stt.transcribe(audio, rate)
    print(json.dumps(result.to_dict()) if args.json else result.text)
    return 0
