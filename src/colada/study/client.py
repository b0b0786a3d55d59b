"""The agent's side of the study API: what a running agent session calls to reach the participant.

    link = AgentLink(base_url, sid, agent_token)       # both from POST /admin/sessions
    link.start()                                       # the session (opening dialog) begins
    link.task_start()                                  # the robot starts working on its own
    iid = link.interrupt("demonstrate", "Could you show me how to place the lettuce?", "place lettuce")
    answer = link.wait_answer(iid, timeout_s=120)      # the participant's reply, or None
    link.resolve(iid)                                  # help received; back to working alone
    link.end(record)                                   # the session record (demo --json object)

Every write carries the next sequence number of this session's stream and a fresh nonce, so
the server can reject replays; `AgentLink` keeps the counter.
"""

from __future__ import annotations

import secrets
import time
from typing import Any

import httpx

from colada.errors import StudyError


class AgentLink:
    """One agent session's connection to the study app."""

    def __init__(
        self,
        base_url: str,
        sid: str,
        token: str,
        client: httpx.Client | None = None,
        seq: int = 0,
    ):
        self.base = f"/api/sessions/{sid}"
        self.sid = sid
        self.seq = seq
        self._own = client is None
        # A shared client (its base_url set to the app) saves a connection per session.
        self._client = client or httpx.Client(base_url=base_url, timeout=30.0)
        self._headers = {"Authorization": f"Bearer {token}"}

    def close(self) -> None:
        if self._own:
            self._client.close()

    def __enter__(self) -> AgentLink:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _post(self, path: str, body: dict[str, Any]) -> dict[str, Any]:
        self.seq += 1
        payload = {"seq": self.seq, "nonce": secrets.token_hex(12), **body}
        try:
            r = self._client.post(self.base + path, json=payload, headers=self._headers)
        except httpx.HTTPError as e:
            raise StudyError(f"study app unreachable at {self._client.base_url}: {e}") from e
        if r.status_code != 200:
            raise StudyError(f"POST {self.base}{path} answered {r.status_code}: {r.text[:200]}")
        return r.json()

    def start(self) -> None:
        """The session begins (the opening dialog counts toward total time)."""
        self._post("/events", {"type": "start"})

    def task_start(self) -> None:
        """The robot starts performing skills on its own (task time starts)."""
        self._post("/events", {"type": "task_start"})

    def interrupt(self, kind: str, text: str, skill: str | None = None) -> str:
        """Ask the participant for help; `kind`: "ask", "do-step" or "demonstrate". Returns its id."""
        return str(
            self._post("/interruptions", {"kind": kind, "text": text, "skill": skill})["iid"]
        )

    def status(self, iid: str) -> dict[str, Any]:
        """{"iid", "status": pending|shown|answered|resolved, "answer", "kind"}."""
        r = self._client.get(f"{self.base}/interruptions/{iid}", headers=self._headers)
        if r.status_code != 200:
            raise StudyError(
                f"GET {self.base}/interruptions/{iid} answered {r.status_code}: {r.text[:200]}"
            )
        return r.json()

    def wait_answer(self, iid: str, timeout_s: float = 300.0, poll_s: float = 0.5) -> str | None:
        """Poll until the participant answers; None if `timeout_s` passes first."""
        deadline = time.monotonic() + timeout_s
        while True:
            state = self.status(iid)
            if state["answer"] is not None:
                return str(state["answer"])
            if time.monotonic() >= deadline:
                return None
            time.sleep(poll_s)

    def resolve(self, iid: str) -> None:
        """The robot has its help (the interruption's time ends here)."""
        self._post(f"/interruptions/{iid}/resolve", {})

    def end(self, record: dict[str, Any] | None = None) -> None:
        """The session is over; `record` (the agent's session record) is stored with it."""
        self._post("/events", {"type": "end", "record": record})
