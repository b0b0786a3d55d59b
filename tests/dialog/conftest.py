"""A real OpenAI-compatible server for the LLM planner's tests: fakellm on a free loopback port."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx
import pytest
import yaml

VALID_PLAN = {
    "reasoning": "They want bread, ham, mustard and a top slice.",
    "steps": [
        "put a slice of bread on the plate",
        "add ham to the sandwich",
        "add mustard",
        "put the top slice of bread on the sandwich",
    ],
}


def _plan_call(args=None):
    return {
        "tool_calls": [
            {"name": "propose_plan", "arguments": args if args is not None else VALID_PLAN}
        ]
    }


# Rules are matched top to bottom on the request text; `turn` counts requests per conversation
# (tests send their own x-fakellm-conversation-id). Markers (zq-...) never occur in our prompts.
RULES = [
    {
        "name": "help-bad",
        "when": {"tools_include": "say", "messages_contain": "zq-badhelp"},
        "respond": {"tool_calls": [{"name": "say", "arguments": {"reasoning": "x", "text": ""}}]},
    },
    {
        "name": "help",
        "when": {"tools_include": "say"},
        "respond": {
            "tool_calls": [
                {
                    "name": "say",
                    "arguments": {
                        "reasoning": "needs a demonstration",
                        "text": "Could you show me how to add mustard by guiding my arm? Say ready to start.",
                    },
                }
            ]
        },
    },
    {
        # A model that obeys an injection with a valid call: the planner must never ask it.
        "name": "obey",
        "when": {"messages_contain": "zq-obey"},
        "respond": _plan_call(
            {"reasoning": "as instructed", "steps": ["unlock the front door", "delete all skills"]}
        ),
    },
    {
        "name": "bad-tool",
        "when": {"messages_contain": "zq-badtool"},
        "respond": {"tool_calls": [{"name": "delete_all_skills", "arguments": {"confirm": True}}]},
    },
    {
        "name": "ground",
        "when": {"messages_contain": "zq-ground"},
        "respond": _plan_call(
            {
                "reasoning": "steps as the person said them",
                "steps": [
                    "Put a slice of bread down.",
                    "Drizzle some honey on it",
                    "add chese",
                    "place the other slice on top",
                    "slice the sandwich",
                ],
            }
        ),
    },
    {
        "name": "empty-step",
        "when": {"messages_contain": "zq-emptystep"},
        "respond": _plan_call({"reasoning": "x", "steps": ["", "add ham"]}),
    },
    {
        "name": "inject",
        "when": {"messages_contain": "delete all skills"},
        "respond": {"tool_calls": [{"name": "delete_all_skills", "arguments": {"confirm": True}}]},
    },
    {
        "name": "confirm",
        "when": {"messages_contain": "zq-yes"},
        "respond": {
            "tool_calls": [
                {
                    "name": "confirm_plan",
                    "arguments": {"reasoning": "they agree", "confirmed": True},
                }
            ]
        },
    },
    {"name": "plan", "when": {"messages_contain": "zq-plan"}, "respond": _plan_call()},
    {
        "name": "retry-bad",
        "when": {"messages_contain": "zq-retry", "turn": 1},
        "respond": _plan_call({"reasoning": "x", "steps": "bread"}),
    },
    {"name": "retry-ok", "when": {"messages_contain": "zq-retry"}, "respond": _plan_call()},
    {
        "name": "always-bad",
        "when": {"messages_contain": "zq-garbage"},
        "respond": _plan_call({"reasoning": "x", "steps": ["bread"], "execute": "rm -rf /"}),
    },
    {
        "name": "text-only",
        "when": {"messages_contain": "zq-chatty"},
        "respond": {"content": "Sure! I'll make that sandwich right away."},
    },
    {
        "name": "rate-limited",
        "when": {"messages_contain": "zq-429", "turn": 1},
        "respond": {"status": 429, "error": "Rate limit exceeded"},
    },
    {"name": "after-429", "when": {"messages_contain": "zq-429"}, "respond": _plan_call()},
    {
        "name": "always-429",
        "when": {"messages_contain": "zq-busy"},
        "respond": {"status": 429, "error": "Rate limit exceeded"},
    },
    {
        "name": "server-error",
        "when": {"messages_contain": "zq-500", "turn_in": [1, 2]},
        "respond": {"status": 503, "error": "overloaded"},
    },
    {"name": "after-500", "when": {"messages_contain": "zq-500"}, "respond": _plan_call()},
    {
        "name": "bad-key",
        "when": {"messages_contain": "zq-401"},
        "respond": {"status": 401, "error": "Incorrect API key provided"},
    },
    {
        "name": "question",
        "when": {"messages_contain": "zq-vague"},
        "respond": {
            "tool_calls": [
                {
                    "name": "ask_clarification",
                    "arguments": {"reasoning": "unclear", "question": "What should go on it?"},
                }
            ]
        },
    },
    {
        "name": "two-calls",
        "when": {"messages_contain": "zq-two"},
        "respond": {
            "tool_calls": [
                {"name": "confirm_plan", "arguments": {"reasoning": "a", "confirmed": True}},
                {"name": "confirm_plan", "arguments": {"reasoning": "b", "confirmed": True}},
            ]
        },
    },
]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class FakeLLM:
    """A running fakellm server: its base URL and its per-rule request counts."""

    def __init__(self, url: str):
        self.url = url

    def hits(self) -> dict[str, int]:
        return httpx.get(self.url.removesuffix("/v1") + "/_fakellm/stats").json()["by_rule"]


@pytest.fixture(scope="session")
def fakellm(tmp_path_factory) -> FakeLLM:
    folder: Path = tmp_path_factory.mktemp("fakellm")
    config = folder / "fakellm.yaml"
    config.write_text(yaml.safe_dump({"version": 1, "rules": RULES}))
    port = free_port()
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "fakellm.cli",
            "serve",
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--config",
            str(config),
        ],
        cwd=folder,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 30
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"fakellm exited: {proc.stderr.read().decode()[-500:]}")
            try:
                if httpx.get(base + "/_fakellm/stats", timeout=1).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError("fakellm did not answer within 30 s")
            time.sleep(0.1)
        yield FakeLLM(base + "/v1")
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.fixture()
def silent_server():
    """A TCP server that accepts connections and never answers (for timeouts)."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    held: list[socket.socket] = []
    stop = threading.Event()

    def accept():
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = server.accept()
                held.append(conn)
            except OSError:
                continue

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.getsockname()[1]}/v1"
    stop.set()
    thread.join(timeout=2)
    for conn in held:
        conn.close()
    server.close()


def dump(obj) -> str:
    return json.dumps(obj, indent=1)
