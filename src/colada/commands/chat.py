"""`colada chat`: the agent loop with a person typing (or speaking) instead of the simulated user.

By default the robot works in the simulated kitchen: the dialog, the plan, the skills it knows,
and for an unknown one it asks you (COLADA: for demonstrations, given by the scripted
teleoperator or your keyboard; inverse semantics: to do it). `--dialog-only` stops at the plan.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from colada.commands._common import (
    add_device,
    add_llm_options,
    add_skill_options,
    apply_threads,
    check_destination,
    dialog_parts_from,
)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("chat", help="talk with the robot; it works in the simulated kitchen")
    p.add_argument("--dialog-only", action="store_true", help="stop once the plan is confirmed")
    p.add_argument(
        "--agent", default="colada", choices=["colada", "inverse-semantics", "inarticulate"]
    )
    p.add_argument(
        "--teleop",
        default="scripted",
        choices=["scripted", "keyboard"],
        help="how you give demonstrations in simulation",
    )
    p.add_argument("--demos", type=int, default=5)
    p.add_argument(
        "--fresh", action="store_true", help="forget what the robot learned in earlier chats"
    )
    p.add_argument("--cache", type=Path)
    p.add_argument(
        "--pretrain-steps", type=int, help="training steps if the kitchen library must be built"
    )
    p.add_argument(
        "--pretrain-demos",
        type=int,
        help="demonstrations per skill for that pretraining (default: the demo's, 100)",
    )
    p.add_argument(
        "--speech", action="store_true", help="talk instead of typing (microphone, or --speech-in)"
    )
    p.add_argument(
        "--speech-in", nargs="+", type=Path, metavar="WAV", help="your turns as WAV files"
    )
    p.add_argument("--speech-out", type=Path, help="write the robot's speech here as WAV files")
    p.add_argument("--stt", default="whisper", choices=["whisper", "pocketsphinx", "openai"])
    p.add_argument("--tts", default="piper", choices=["piper", "espeak", "openai"])
    p.add_argument("--vad", default="silero", choices=["silero", "webrtc"])
    p.add_argument("--push-to-talk", action="store_true")
    add_skill_options(p)
    add_llm_options(p)
    add_device(p)  # threads: torch's default, as `colada demo`
    p.set_defaults(func=run)


def _channel(args: argparse.Namespace, vocabulary: list[str]):
    if not (args.speech or args.speech_in):
        from colada.speech import TextChannel

        return TextChannel()
    from colada.speech import open_voice_channel

    return open_voice_channel(
        vocabulary,
        stt=args.stt,
        tts=args.tts,
        vad=args.vad,
        inputs=[str(p) for p in args.speech_in] if args.speech_in else None,
        output_dir=args.speech_out,
        push_to_talk=args.push_to_talk,
    )


def _listen(channel) -> str:
    """The person's next turn; an empty or unintelligible one makes the robot ask again."""
    while True:
        text = channel.listen()
        if text and text.strip():
            return text.strip()
        channel.say("Sorry, I didn't catch that. Could you say it again?")


def _dialog_only(args: argparse.Namespace, channel) -> int:
    from colada.dialog import DialogManager

    domain, planner, skills = dialog_parts_from(args)
    dm = DialogManager(domain, planner, skills)
    for u in dm.start():
        if u.kind != "listening":
            channel.say(u.text)
    while dm.phase in ("collect", "clarify", "confirm"):
        try:
            text = _listen(channel)
        except EOFError:
            return 0
        if text.lower() in ("quit", "exit", "bye"):
            return 0
        for u in dm.hear(text):
            if u.kind != "listening":
                channel.say(u.text)
        if getattr(planner, "last_error", ""):
            print(f"       (used the rules planner: {planner.last_error})", file=sys.stderr)
    print(json.dumps({"steps": [s.to_json() for s in dm.plan]}, indent=2))
    return 0


def run(args: argparse.Namespace) -> int:
    from colada.dialog import load_domain

    check_destination(args.speech_out, "--speech-out", "folder")
    check_destination(args.cache, "--cache", "folder")
    apply_threads(args)
    domain = load_domain(args.domain)
    vocabulary = [*domain.descriptions().values(), "yes", "no", "done", "ready", "that's all"]
    channel = _channel(args, vocabulary)
    try:
        if args.dialog_only:
            return _dialog_only(args, channel)
        return _agent_chat(args, channel)
    finally:
        close = getattr(channel, "close", None)
        if close:
            close()


def _agent_chat(args: argparse.Namespace, channel) -> int:
    from colada.agents.demo import DEMO_SUITE, DemoOptions, run_demo
    from colada.agents.user import TerminalUser, terminal_demonstrations

    if args.teleop == "keyboard":
        from colada.hardware.rate import RateController
        from colada.teleop import KeyboardTeleop

        teleop = terminal_demonstrations(DEMO_SUITE, KeyboardTeleop, tick=RateController(10).sleep)
    else:
        teleop = terminal_demonstrations(DEMO_SUITE)

    def make_user(scenario, clock, scene):
        return TerminalUser(
            do_step=scene.apply_by_person, teleop=teleop, read=lambda _prompt: _listen(channel)
        )

    def say(u) -> None:
        if u.speaker == "robot" and u.kind != "listening":
            channel.say(u.text)

    options = DemoOptions(
        agent=args.agent,
        planner=args.llm,
        demos=args.demos,
        fresh=args.fresh,
        cache=args.cache,
        device=args.device,
        pretrain_steps=args.pretrain_steps,
        pretrain_demos=args.pretrain_demos,
    )
    try:
        record = run_demo(
            options,
            on_say=say,
            make_user=make_user,
            status=lambda m: print(f"• {m}", file=sys.stderr),
        )
    except EOFError:
        return 0
    done = sum(s.success for s in record.steps)
    print(
        f"{done}/{len(record.steps)} steps done · interruptions {record.interruptions}"
        + (f" · learned {', '.join(record.learned_skills)}" if record.learned_skills else "")
    )
    return 0
