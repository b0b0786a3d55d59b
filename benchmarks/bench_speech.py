"""Speech benchmark: word error rate and latency per speech-to-text backend, synthesis latency per voice.

20 kitchen requests are synthesized with piper (joe, two speaking rates) and espeak-ng (two
voices), then transcribed by every offline STT configuration. Prints tables of word error
rate, "refused" (turns the voice channel would refuse as empty or unintelligible, so the robot
asks again) and latency; `--json FILE` also writes the figures.
Run: `python benchmarks/bench_speech.py` (about 5 minutes on 2 shared cores).

Timings are wall-clock on this machine, one clip at a time, models loaded beforehand
(load time is reported separately). The OpenAI backends join with `--openai` when
OPENAI_API_KEY (and optionally OPENAI_BASE_URL) is set; they are never run by default.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Callable

import numpy as np

from colada.errors import SpeechError
from colada.speech import (
    SileroVad,
    WebRtcVad,
    make_stt,
    make_tts,
    normalize_words,
    resample,
    word_error_rate,
)

REQUESTS = [
    "Put the bottom bread on the plate.",
    "Add the ham.",
    "Add cheese and then lettuce.",
    "Spread butter on the bread.",
    "Add a slice of tomato.",
    "Put the top bread on.",
    "Cut the sandwich in half.",
    "First the bottom bread, then ham, then cheese.",
    "Spread the butter, add the ham, and cut it in half.",
    "Put the bread down, then lettuce and tomato.",
    "Please place the bottom slice of bread on the plate.",
    "Add cheese, add tomato, then put the top slice of bread on the sandwich.",
    "Can you make me a ham and cheese sandwich?",
    "Add lettuce to the sandwich.",
    "Now spread the butter and add the tomato.",
    "Then cut the sandwich.",
    "Yes, that is right.",
    "No, add the cheese first.",
    "Put the top slice of bread on the sandwich and cut it in half.",
    "Add ham, then cheese, then lettuce, then the top bread.",
]

# What the dialog part would hand over: the kitchen skills' descriptions and short commands.
PHRASES = [
    "place the bottom bread", "put the bread down", "add ham", "add the ham", "add cheese",
    "add the cheese", "add lettuce", "add the lettuce", "add tomato", "add the tomato",
    "spread butter", "spread the butter", "cut the sandwich", "place the top bread",
    "put the top bread on", "make me a sandwich", "make a ham and cheese sandwich",
    "place the bottom slice of bread on the plate", "add ham to the sandwich",
    "add cheese to the sandwich", "add lettuce to the sandwich", "add tomato to the sandwich",
    "spread butter on the bread", "cut the sandwich in half",
    "put the top slice of bread on the sandwich",
]  # fmt: skip


def timed(fn: Callable[[], object]) -> tuple[object, float]:
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="also write the figures to this file")
    parser.add_argument("--n", type=int, default=len(REQUESTS), help="requests to use (default 20)")
    parser.add_argument("--openai", action="store_true", help="include the OpenAI API backends")
    args = parser.parse_args(argv)
    requests = REQUESTS[: args.n]

    voices: dict[str, tuple[str, dict]] = {
        "piper joe": ("piper", {}),
        "piper joe slow": ("piper", {"length_scale": 1.2}),
        "espeak en-us": ("espeak", {"voice": "en-us"}),
        "espeak en-us+f2": ("espeak", {"voice": "en-us+f2"}),
    }
    if args.openai:
        voices["openai alloy"] = ("openai", {})
    tts_rows, clips = [], {}
    for label, (name, opts) in voices.items():
        tts, load = timed(lambda name=name, opts=opts: make_tts(name, **opts))
        times, audio_s = [], 0.0
        clips[label] = []
        for text in requests:
            (audio, rate), dt = timed(lambda text=text, tts=tts: tts.synthesize(text))
            times.append(dt)
            audio_s += len(audio) / rate
            clips[label].append((audio, rate))
        tts_rows.append({
            "voice": label, "load_s": load, "mean_s": statistics.mean(times),
            "p90_s": float(np.percentile(times, 90)), "rtf": sum(times) / audio_s,
        })  # fmt: skip
        print(f"synthesized {len(requests)} requests with {label}", file=sys.stderr)

    configs: dict[str, tuple[str, dict]] = {
        "whisper tiny.en + prompt": ("whisper", {"vocabulary": PHRASES}),
        "whisper tiny.en, no prompt": ("whisper", {}),
        "whisper tiny.en + prompt, greedy": ("whisper", {"vocabulary": PHRASES, "beam_size": 1}),
        "pocketsphinx domain n-gram": ("pocketsphinx", {"vocabulary": PHRASES, "mode": "ngram"}),
        "pocketsphinx command grammar": (
            "pocketsphinx",
            {"vocabulary": PHRASES, "mode": "grammar"},
        ),
        "pocketsphinx general LM": ("pocketsphinx", {"mode": "general"}),
    }
    if args.openai:
        configs["openai whisper-1"] = ("openai", {"vocabulary": PHRASES})
    stt_rows = []
    for label, (name, opts) in configs.items():
        stt, load = timed(lambda name=name, opts=opts: make_stt(name, **opts))
        row = {"backend": label, "load_s": load, "wer": {}, "latency_s": {}}
        all_pairs, all_times, all_audio, refused = [], [], 0.0, 0
        floor = float(getattr(stt, "min_confidence", 0.0))
        for voice, vclips in clips.items():
            pairs, times = [], []
            for text, (audio, rate) in zip(requests, vclips):
                result, dt = timed(lambda a=audio, r=rate, stt=stt: stt.transcribe(a, r))
                pairs.append((text, result.text))
                # what VoiceChannel would refuse (the robot asks again)
                refused += not normalize_words(result.text) or result.confidence < floor
                times.append(dt)
                all_audio += len(audio) / rate
            row["wer"][voice] = word_error_rate(pairs)
            row["latency_s"][voice] = statistics.mean(times)
            all_pairs += pairs
            all_times += times
        row["wer_all"] = word_error_rate(all_pairs)
        row["refused"] = refused / len(all_pairs)
        row["mean_s"] = statistics.mean(all_times)
        row["p90_s"] = float(np.percentile(all_times, 90))
        row["rtf"] = sum(all_times) / all_audio
        stt_rows.append(row)
        print(f"transcribed {len(all_pairs)} clips with {label}", file=sys.stderr)

    # VAD cost per 32 ms of audio (what the listening loop pays as audio arrives)
    speech = resample(*clips["piper joe"][0], 16_000)
    vad_rows = []
    vads: list[tuple[str, object]] = [("silero", SileroVad())]
    try:
        vads.append(("webrtc", WebRtcVad()))
    except SpeechError as e:
        print(f"webrtc VAD left out: {e}", file=sys.stderr)
    for label, vad in vads:
        n = vad.frame_samples
        frames = [speech[i : i + n] for i in range(0, len(speech) - n, n)] * 5
        _, dt = timed(lambda vad=vad, frames=frames: [vad.is_speech(f) for f in frames])
        vad_rows.append(
            {"vad": label, "ms_per_frame": 1000 * dt / len(frames), "frame_ms": 1000 * n / 16_000}
        )

    voice_names = list(clips)
    print(f"\nSpeech to text: word error rate (WER) on {len(requests)} kitchen requests per voice; "
          "latency per clip (models loaded)\n")  # fmt: skip
    head = "| backend | load s | " + " | ".join(f"WER {v}" for v in voice_names)
    print(head + " | WER all | refused | mean s/clip | p90 s | RTF |")
    print("|" + "---|" * (len(voice_names) + 7))
    for r in stt_rows:
        wers = " | ".join(f"{100 * r['wer'][v]:.1f}%" for v in voice_names)
        print(f"| {r['backend']} | {r['load_s']:.2f} | {wers} | {100 * r['wer_all']:.1f}% | "
              f"{100 * r['refused']:.0f}% | "
              f"{r['mean_s']:.3f} | {r['p90_s']:.3f} | {r['rtf']:.3f} |")  # fmt: skip
    print("\nText to speech: synthesis latency per request\n")
    print("| voice | load s | mean s | p90 s | RTF |\n|---|---|---|---|---|")
    for r in tts_rows:
        print(
            f"| {r['voice']} | {r['load_s']:.2f} | {r['mean_s']:.3f} | {r['p90_s']:.3f} | {r['rtf']:.3f} |"
        )
    print("\nVoice activity detection: cost per frame\n")
    print("| VAD | frame ms | ms per frame |\n|---|---|---|")
    for r in vad_rows:
        print(f"| {r['vad']} | {r['frame_ms']:.0f} | {r['ms_per_frame']:.3f} |")
    print(f"\n(machine: {os.cpu_count()} CPUs; RTF = processing time / audio duration)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(
                {"requests": requests, "stt": stt_rows, "tts": tts_rows, "vad": vad_rows},
                f,
                indent=2,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
