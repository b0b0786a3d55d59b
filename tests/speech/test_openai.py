"""The OpenAI-compatible speech path against a real HTTP server on 127.0.0.1 (http.server)."""

from __future__ import annotations

import email
import email.policy
import io
import json
import socket
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import numpy as np
import pytest
import soundfile as sf

from colada.errors import SpeechError
from colada.speech import make_stt, make_tts


class SpeechServer:
    """Answers /v1/audio/transcriptions and /v1/audio/speech with configurable replies."""

    def __init__(self) -> None:
        self.requests: list[dict] = []
        self.replies: dict[str, tuple[int, str, bytes]] = {}
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: object) -> None:  # keep test output quiet
                pass

            def do_POST(self) -> None:
                body = self.rfile.read(int(self.headers["Content-Length"]))
                record = {
                    "path": self.path,
                    "auth": self.headers.get("Authorization"),
                    "body": body,
                }
                ctype = self.headers.get("Content-Type", "")
                if ctype.startswith("multipart/form-data"):
                    msg = email.message_from_bytes(
                        f"Content-Type: {ctype}\r\n\r\n".encode() + body, policy=email.policy.HTTP
                    )
                    record["fields"] = {
                        part.get_param("name", header="content-disposition"): part.get_payload(
                            decode=True
                        )
                        for part in msg.iter_parts()
                    }
                elif ctype.startswith("application/json"):
                    record["json"] = json.loads(body)
                server.requests.append(record)
                status, reply_type, reply = server.replies.get(
                    self.path, (404, "text/plain", b"nope")
                )
                self.send_response(status)
                self.send_header("Content-Type", reply_type)
                self.send_header("Content-Length", str(len(reply)))
                self.end_headers()
                self.wfile.write(reply)

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_port}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def __enter__(self) -> SpeechServer:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def server() -> Iterator[SpeechServer]:
    with SpeechServer() as s:
        yield s


def test_transcription_sends_a_wav_and_the_domain_prompt(server, say):
    server.replies["/v1/audio/transcriptions"] = (
        200, "application/json", json.dumps({"text": " Add the ham. "}).encode()
    )  # fmt: skip
    stt = make_stt("openai", base_url=server.url, api_key="sk-test", vocabulary=["add ham"])
    audio, rate = say("Add the ham.")
    t = stt.transcribe(audio, rate)
    assert (t.text, t.confidence, t.backend) == ("Add the ham.", 1.0, "openai")
    req = server.requests[-1]
    assert req["auth"] == "Bearer sk-test"
    fields = req["fields"]
    assert fields["model"] == b"whisper-1" and fields["prompt"] == b"Add ham."
    sent, sent_rate = sf.read(io.BytesIO(fields["file"]), dtype="float32")
    assert sent_rate == rate and np.abs(sent - audio).max() < 1e-3  # the real audio went over


def test_speech_returns_the_servers_pcm(server):
    tone = (0.5 * np.sin(2 * np.pi * 440 * np.arange(24_000) / 24_000) * 32767).astype("<i2")
    server.replies["/v1/audio/speech"] = (200, "audio/pcm", tone.tobytes())
    tts = make_tts("openai", base_url=server.url, api_key="sk-test", voice="nova")
    audio, rate = tts.synthesize("Which skill should I learn?")
    assert rate == 24_000 and audio.dtype == np.float32
    assert np.abs(audio - tone / 32767).max() < 1e-4
    assert server.requests[-1]["json"] == {
        "model": "tts-1", "voice": "nova", "input": "Which skill should I learn?",
        "response_format": "pcm",
    }  # fmt: skip


def test_server_errors_are_one_line_speech_errors(server):
    server.replies["/v1/audio/transcriptions"] = (401, "application/json", b'{"error": "bad key"}')
    stt = make_stt("openai", base_url=server.url, api_key="wrong")
    with pytest.raises(SpeechError, match=r"/audio/transcriptions: HTTP 401: .*bad key"):
        stt.transcribe(np.zeros(1600, np.float32), 16_000)
    server.replies["/v1/audio/transcriptions"] = (200, "application/json", b"[1, 2]")
    with pytest.raises(SpeechError, match="expected JSON with a 'text' field"):
        stt.transcribe(np.zeros(1600, np.float32), 16_000)
    server.replies["/v1/audio/speech"] = (200, "audio/pcm", b"\x01")
    with pytest.raises(SpeechError, match="expected 16-bit PCM, got 1 bytes"):
        make_tts("openai", base_url=server.url, api_key="k").synthesize("hello")


def test_unreachable_server_and_missing_key(monkeypatch):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    stt = make_stt("openai", base_url=f"http://127.0.0.1:{port}/v1", api_key="k", timeout_s=2)
    with pytest.raises(SpeechError, match="cannot reach the server"):
        stt.transcribe(np.zeros(1600, np.float32), 16_000)
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_BASE_URL", raising=False)
    with pytest.raises(SpeechError, match="OPENAI_API_KEY"):
        make_tts("openai")
