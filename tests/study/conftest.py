"""Fixtures for the study tests: a real store, a real app served over loopback HTTP."""

from __future__ import annotations

import secrets
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import httpx
import pytest

pytest.importorskip("fastapi")
pytest.importorskip("uvicorn")

from colada.study.app import create_app
from colada.study.server import serve_in_thread
from colada.study.store import EventStore


@dataclass
class LiveStudy:
    """A served app: its URL, store and researcher token, with small request helpers."""

    url: str
    store: EventStore
    token: str

    @property
    def admin(self) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.token}"}

    def participant(self) -> tuple[str, str]:
        r = _CLIENT.post(f"{self.url}/admin/participants", headers=self.admin)
        r.raise_for_status()
        return r.json()["pid"], r.json()["token"]

    def session(self, pid: str, agent: str = "colada", phase: int = 1) -> tuple[str, str]:
        r = _CLIENT.post(
            f"{self.url}/admin/sessions",
            headers=self.admin,
            json={"pid": pid, "agent": agent, "phase": phase},
        )
        r.raise_for_status()
        return r.json()["sid"], r.json()["agent_token"]


def nonce() -> str:
    return secrets.token_hex(12)


_CLIENT = httpx.Client(timeout=30.0)  # one keep-alive pool: a new client per call is slow


def post(
    url: str, token: str, body: dict[str, Any], client: httpx.Client | None = None
) -> httpx.Response:
    return (client or _CLIENT).post(url, json=body, headers={"Authorization": f"Bearer {token}"})


def get(url: str, token: str | None = None) -> httpx.Response:
    return _CLIENT.get(url, headers={"Authorization": f"Bearer {token}"} if token else {})


@pytest.fixture(scope="module")
def live(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveStudy]:
    """One served app per test module; tests isolate themselves by creating participants."""
    store = EventStore(tmp_path_factory.mktemp("study") / "study.sqlite")
    token = secrets.token_urlsafe(24)
    with serve_in_thread(create_app(store, token, poll_ms=200)) as url:
        yield LiveStudy(url, store, token)
