"""The app's JSON API over real loopback HTTP: validation, replay, access control, concurrency."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import httpx
import pytest

from colada.errors import StudyError
from colada.study.client import AgentLink
from colada.study.store import EventStore

from .conftest import LiveStudy, get, nonce, post


def event(seq: int, type: str = "focus", **data: object) -> dict[str, object]:
    return {"seq": seq, "nonce": nonce(), "type": type, "client_t": 12.5, "data": data}


def test_agent_interruption_round_trip(live: LiveStudy) -> None:
    pid, token = live.participant()
    sid, agent = live.session(pid, "inverse-semantics", 1)
    base = f"{live.url}/api/sessions/{sid}"
    assert (
        post(f"{base}/events", agent, {"seq": 1, "nonce": nonce(), "type": "start"}).status_code
        == 200
    )
    r = post(
        f"{base}/interruptions",
        agent,
        {"seq": 2, "nonce": nonce(), "kind": "do-step", "text": "Could you place the lettuce?"},
    )
    assert r.status_code == 200, r.text
    iid = r.json()["iid"]
    state = get(f"{live.url}/api/me/state", token).json()
    assert [i["iid"] for i in state["interruptions"]] == [iid]
    assert state["session"]["sid"] == sid
    got = get(f"{base}/interruptions/{iid}", agent).json()
    assert got["status"] == "pending" and got["answer"] is None
    r = post(
        f"{live.url}/api/me/interruptions/{iid}/answer",
        token,
        {"seq": 1, "nonce": nonce(), "text": "On it"},
    )
    assert r.status_code == 200, r.text
    got = get(f"{base}/interruptions/{iid}", agent).json()
    assert got == {"iid": iid, "status": "answered", "answer": "On it", "kind": "do-step"}
    assert (
        post(f"{base}/interruptions/{iid}/resolve", agent, {"seq": 3, "nonce": nonce()}).status_code
        == 200
    )
    assert (
        post(
            f"{base}/events",
            agent,
            {"seq": 4, "nonce": nonce(), "type": "end", "record": {"agent": "x"}},
        ).status_code
        == 200
    )
    # Answering twice, or after the end, is refused.
    r = post(
        f"{live.url}/api/me/interruptions/{iid}/answer",
        token,
        {"seq": 2, "nonce": nonce(), "text": "again"},
    )
    assert r.status_code == 409
    rows = live.store.rows("events", pid)
    assert [e["type"] for e in rows] == [
        "start",
        "interruption",
        "interruption_answer",
        "interruption_resolved",
        "end",
    ]
    assert all(
        e["agent"] == "inverse-semantics" and e["phase"] == 1 and e["server_t"] > 0 for e in rows
    )
    assert json.loads(live.store.session(sid)["record_json"]) == {"agent": "x"}


@pytest.mark.parametrize(
    "body",
    [
        {"nonce": "abcdefgh12", "type": "focus"},  # no seq
        {"seq": 0, "nonce": "abcdefgh12", "type": "focus"},  # seq must be >= 1
        {"seq": 1, "nonce": "short", "type": "focus"},  # nonce too short
        {"seq": 1, "nonce": "abcdefgh12", "type": "teleport"},  # unknown type
        {"seq": 1, "nonce": "abcdefgh12", "type": "focus", "extra": 1},  # unknown field
        {"seq": "one", "nonce": "abcdefgh12", "type": "focus"},
        {"seq": 1, "nonce": "abcdefgh12", "type": "focus", "client_t": -5},
        {
            "seq": 1,
            "nonce": "abcdefgh12",
            "type": "email_sent",
            "data": {"subject": "hi"},
        },  # no body/prompt
        {
            "seq": 1,
            "nonce": "abcdefgh12",
            "type": "email_sent",
            "data": {"prompt_id": "p", "subject": "s", "body": "b", "cc": "x"},
        },
    ],
)
def test_malformed_events_are_422_and_not_stored(live: LiveStudy, body: dict[str, object]) -> None:
    pid, token = live.participant()
    r = post(f"{live.url}/api/me/events", token, body)
    assert r.status_code == 422, r.text
    assert live.store.rows("events", pid) == []


def test_oversized_body_is_413(live: LiveStudy) -> None:
    pid, token = live.participant()
    r = post(f"{live.url}/api/me/events", token, event(1, "focus", blob="x" * (1 << 20)))
    assert r.status_code == 413
    assert live.store.rows("events", pid) == []


def test_ranking_needs_the_whole_phase(live: LiveStudy) -> None:
    pid, token = live.participant()
    labels = live.store.condition_of(pid)["labels"]  # the participant ranks robots by label
    ranks = {labels["colada"]: 1, labels["inverse-semantics"]: 2, labels["inarticulate"]: 3}
    responses = {d: ranks for d in ("helpful", "useful", "efficient", "competent")}
    responses.update({d: ranks for d in ("uncooperative", "inefficient", "incompetent")})
    body = {"instrument": "ranking", "phase": 2, "responses": responses}
    url = f"{live.url}/api/me/questionnaires"
    assert post(url, token, {"seq": 1, "nonce": nonce(), **body}).status_code == 409
    for agent in ("colada", "inverse-semantics", "inarticulate"):
        sid, agent_token = live.session(pid, agent, 2)
        for seq, kind in ((1, "start"), (2, "end")):
            post(
                f"{live.url}/api/sessions/{sid}/events",
                agent_token,
                {"seq": seq, "nonce": nonce(), "type": kind},
            )
    r = post(url, token, {"seq": 2, "nonce": nonce(), **body})
    assert r.status_code == 200, r.text
    (row,) = live.store.rows("questionnaires", pid)
    assert json.loads(row["scores"])["comparative_colada"] == 1.0  # 4 x (+1) + 3 x (-1)


def test_non_json_body_is_422(live: LiveStudy) -> None:
    _, token = live.participant()
    r = httpx.post(
        f"{live.url}/api/me/events",
        content=b"{not json",
        headers={"Authorization": f"Bearer {token}", "Content-Type": "application/json"},
    )
    assert r.status_code == 422


def test_replayed_seq_or_nonce_is_409(live: LiveStudy) -> None:
    pid, token = live.participant()
    url = f"{live.url}/api/me/events"
    first = event(1)
    assert post(url, token, first).status_code == 200
    replay = post(url, token, first)  # exact replay
    assert replay.status_code == 409 and replay.json()["reason"] == "nonce"
    stale = post(url, token, {**event(2), "nonce": first["nonce"]})  # stale nonce, fresh seq
    assert stale.status_code == 409 and stale.json()["reason"] == "nonce"
    taken = {**event(1, "blur")}  # a new request whose seq another page already used
    r = post(url, token, taken)
    assert r.status_code == 409 and r.json()["reason"] == "seq"
    assert post(url, token, {**taken, "seq": 2}).status_code == 200  # resent: same nonce, next seq
    assert post(url, token, {**taken, "seq": 3}).status_code == 409  # and now it is spent
    assert [(e["seq"], e["type"]) for e in live.store.rows("events", pid)] == [
        (1, "focus"),
        (2, "blur"),
    ]
    # Agent streams have the same check.
    sid, agent = live.session(pid)
    start = {"seq": 1, "nonce": nonce(), "type": "start"}
    assert post(f"{live.url}/api/sessions/{sid}/events", agent, start).status_code == 200
    assert post(f"{live.url}/api/sessions/{sid}/events", agent, start).status_code == 409


def test_email_text_is_reduced_to_word_counts(live: LiveStudy) -> None:
    pid, token = live.participant()
    data = {"prompt_id": "p-0", "subject": "Team lunch", "body": "Sorry, I cannot come on Friday."}
    assert (
        post(f"{live.url}/api/me/events", token, event(1, "email_sent", **data)).status_code == 200
    )
    (row,) = live.store.rows("events", pid)
    stored = json.loads(row["data"])
    assert stored == {"prompt_id": "p-0", "subject_words": 2, "body_words": 6, "words": 8}
    assert "Friday" not in json.dumps(live.store.export())


def test_access_control(live: LiveStudy) -> None:
    pid_a, token_a = live.participant()
    pid_b, token_b = live.participant()
    sid_b, agent_b = live.session(pid_b)
    sid_a, agent_a = live.session(pid_a)
    # Researcher pages and export: 401 without the token, or with another token.
    for path in ("/admin", "/admin/export", "/admin/export/events.csv"):
        assert get(f"{live.url}{path}").status_code == 401
        assert get(f"{live.url}{path}", token_a).status_code == 401
        assert get(f"{live.url}{path}", live.token).status_code == 200
    assert httpx.post(f"{live.url}/admin/participants").status_code == 401
    # Participant API: 401 without a token.
    assert get(f"{live.url}/api/me/state").status_code == 401
    # A participant sees only their own data.
    assert post(f"{live.url}/api/me/events", token_b, event(1)).status_code == 200
    mine = get(f"{live.url}/api/me/data", token_a).json()
    assert {e["pid"] for e in mine["events"]} <= {pid_a}
    assert [s["sid"] for s in mine["sessions"]] == [sid_a]
    assert [p["pid"] for p in mine["participants"]] == [pid_a]
    assert all("token" not in k for p in mine["participants"] for k in p)
    assert get(f"{live.url}/questionnaire/{sid_b}", token_a).status_code == 404
    # B's interruption cannot be answered by A.
    base_b = f"{live.url}/api/sessions/{sid_b}"
    post(f"{base_b}/events", agent_b, {"seq": 1, "nonce": nonce(), "type": "start"})
    iid = post(
        f"{base_b}/interruptions",
        agent_b,
        {"seq": 2, "nonce": nonce(), "kind": "ask", "text": "Which bread?"},
    ).json()["iid"]
    assert (
        post(
            f"{live.url}/api/me/interruptions/{iid}/answer",
            token_a,
            {"seq": 5, "nonce": nonce(), "text": "rye"},
        ).status_code
        == 404
    )
    assert get(f"{live.url}/api/me/state", token_a).json()["interruptions"] == []
    # B's questionnaire cannot be filed by A.
    r = post(
        f"{live.url}/api/me/questionnaires",
        token_a,
        {
            "seq": 6,
            "nonce": nonce(),
            "instrument": "sus",
            "sid": sid_b,
            "responses": {f"q{i}": 3 for i in range(1, 11)},
        },
    )
    assert r.status_code == 404
    # Agent tokens are per session: A's agent cannot act on B's session, nor can a participant.
    assert (
        post(
            f"{base_b}/interruptions",
            agent_a,
            {"seq": 3, "nonce": nonce(), "kind": "ask", "text": "x"},
        ).status_code
        == 401
    )
    assert (
        post(
            f"{base_b}/interruptions",
            token_b,
            {"seq": 3, "nonce": nonce(), "kind": "ask", "text": "x"},
        ).status_code
        == 401
    )
    assert get(f"{base_b}/interruptions/{iid}", agent_a).status_code == 401


def test_questionnaire_validation(live: LiveStudy) -> None:
    pid, token = live.participant()
    sid, agent = live.session(pid)
    sus = {f"q{i}": 4 if i % 2 else 2 for i in range(1, 11)}
    url = f"{live.url}/api/me/questionnaires"
    body = {"seq": 1, "nonce": nonce(), "instrument": "sus", "sid": sid, "responses": sus}
    assert post(url, token, body).status_code == 409  # the session has not ended
    for seq, kind in ((1, "start"), (2, "end")):
        post(
            f"{live.url}/api/sessions/{sid}/events",
            agent,
            {"seq": seq, "nonce": nonce(), "type": kind},
        )
    bad = {**body, "seq": 2, "nonce": nonce(), "responses": {**sus, "q4": 7}}
    r = post(url, token, bad)
    assert r.status_code == 422 and "q4" in r.json()["detail"]
    assert post(url, token, {**body, "seq": 3, "nonce": nonce()}).status_code == 200
    assert (
        post(url, token, {**body, "seq": 4, "nonce": nonce()}).status_code == 409
    )  # once per session
    (row,) = live.store.rows("questionnaires", pid)
    assert json.loads(row["scores"]) == {"sus": 75.0, "sus_centred": 10.0}
    assert row["agent"] == "colada" and row["phase"] == 1


def test_fifty_concurrent_participants_lose_no_event(live: LiveStudy) -> None:
    n_participants, n_events = 50, 10
    tokens = [live.participant() for _ in range(n_participants)]  # (pid, token)
    failures: list[str] = []
    barrier = threading.Barrier(n_participants)

    def run(token: str) -> None:
        with httpx.Client(timeout=60.0) as client:
            barrier.wait()
            for seq in range(1, n_events + 1):
                kind = "focus" if seq % 2 else "blur"
                r = post(f"{live.url}/api/me/events", token, event(seq, kind), client)
                if r.status_code != 200:
                    failures.append(f"{r.status_code} {r.text}")

    threads = [threading.Thread(target=run, args=(token,)) for _, token in tokens]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert failures == []
    store = EventStore(live.store.path)  # a fresh connection reads what was committed
    assert store._con().execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    for pid, _ in tokens:
        assert [e["seq"] for e in store.rows("events", pid)] == list(range(1, n_events + 1))
    mine = {pid for pid, _ in tokens}
    assert sum(1 for e in store.rows("events") if e["pid"] in mine) == n_participants * n_events


def test_agent_link_waits_for_the_answer(live: LiveStudy) -> None:
    pid, token = live.participant()
    sid, agent_token = live.session(pid, "colada", 2)
    with AgentLink(live.url, sid, agent_token) as link:
        link.start()
        link.task_start()
        iid = link.interrupt("ask", "Which bread would you like?")
        assert link.wait_answer(iid, timeout_s=0.2, poll_s=0.05) is None  # nobody answered yet

        def answer() -> None:
            time.sleep(0.3)
            post(f"{live.url}/api/me/interruptions/{iid}/answer", token,
                 {"seq": 1, "nonce": nonce(), "text": "Rye"})  # fmt: skip

        t = threading.Thread(target=answer)
        t.start()
        assert link.wait_answer(iid, timeout_s=10, poll_s=0.05) == "Rye"
        t.join()
        link.resolve(iid)
        link.end({"agent": "colada", "interruptions": 1})
        with pytest.raises(StudyError, match="409"):
            link.end()  # ended twice
    session = live.store.session(sid)
    assert session["started_t"] <= session["task_started_t"] <= session["ended_t"]


def test_store_rejects_a_file_that_is_not_a_study(tmp_path: Path) -> None:
    bad = tmp_path / "notes.sqlite"
    bad.write_text("this is not sqlite")
    with pytest.raises(StudyError, match="not a study database"):
        EventStore(bad)
