"""`colada study serve` as a user starts it: a real process on a loopback port."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_serve_starts_and_guards_admin(tmp_path: Path) -> None:
    port, token = free_port(), "researcher-token-0123456789"
    db = tmp_path / "served.sqlite"
    cmd = [
        sys.executable,
        "-m",
        "colada.cli",
        "study",
        "serve",
        "--port",
        str(port),
        "--db",
        str(db),
    ]
    env = {**os.environ, "COLADA_STUDY_TOKEN": token}
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    try:
        url = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + 30
        while True:
            try:
                r = httpx.get(f"{url}/admin", headers={"Authorization": f"Bearer {token}"})
                break
            except httpx.TransportError:
                assert proc.poll() is None, proc.stdout.read() if proc.stdout else ""
                assert time.monotonic() < deadline, "server did not come up in 30 s"
                time.sleep(0.2)
        assert r.status_code == 200 and "Study admin" in r.text
        assert httpx.get(f"{url}/admin").status_code == 401
        assert httpx.get(f"{url}/admin/export").status_code == 401
        assert httpx.get(f"{url}/").status_code == 200
    finally:
        proc.terminate()
        out, _ = proc.communicate(timeout=10)
    assert f"token: {token}" in out
    assert db.is_file()
    assert "127.0.0.1:" not in out.split("token:")[-1]  # no access log lines with client addresses
