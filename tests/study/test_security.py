"""What the study server promises (docs/study-security.md), each probed over real loopback HTTP.

Every test here failed on the server before it was hardened (issue 19's findings 1-8).
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
import secrets
import socket
import subprocess
import sys
import time
from collections.abc import Iterable, Iterator
from pathlib import Path
from urllib.parse import urlsplit

import httpx
import pytest

from colada.study.app import create_app
from colada.study.server import serve_in_thread
from colada.study.store import AGENTS, EventStore, condition

from .conftest import LiveStudy, get, nonce, post

AGENT_NAME = re.compile("|".join(re.escape(a) for a in AGENTS), re.IGNORECASE)


def _run_phase(live: LiveStudy, pid: str, phase: int, record_agent: bool = True) -> dict[str, str]:
    """All three agents' sessions of a phase, in the participant's order; agent -> sid."""
    sids = {}
    for _ in AGENTS:
        r = httpx.post(
            f"{live.url}/admin/sessions", headers=live.admin, json={"pid": pid, "phase": phase}
        )
        assert r.status_code == 200, r.text
        sid, agent_token, agent = r.json()["sid"], r.json()["agent_token"], r.json()["agent"]
        base = f"{live.url}/api/sessions/{sid}"
        assert (
            post(
                f"{base}/events", agent_token, {"seq": 1, "nonce": nonce(), "type": "start"}
            ).status_code
            == 200
        )
        record = {"agent": agent, "transcript": [{"speaker": "robot", "text": f"I am {agent}"}]}
        end = {
            "seq": 2,
            "nonce": nonce(),
            "type": "end",
            "record": record if record_agent else None,
        }
        assert post(f"{base}/events", agent_token, end).status_code == 200
        sids[agent] = sid
    return sids


def _blind_to_agents(response: httpx.Response, where: str) -> None:
    headers = "\n".join(f"{k}: {v}" for k, v in response.headers.items())
    found = AGENT_NAME.findall(response.text + "\n" + headers)
    assert not found, f"{where} names agents {sorted(set(found))}"


# -- 1. blinding -------------------------------------------------------------------------------
def test_participant_responses_carry_robot_labels_never_agent_names(live: LiveStudy) -> None:
    pid, token = live.participant()
    sids = _run_phase(live, pid, 2)
    labels = live.store.condition_of(pid)["labels"]
    url = live.url
    seen = [
        (f"{url}/join/{token}", None),
        (f"{url}/task", token),
        (f"{url}/ranking/2", token),
        (f"{url}/api/me/state", token),
        (f"{url}/api/me/prompt?index=3", token),
        (f"{url}/static/study.js", None),
        *[
            (f"{url}/questionnaire/{sid}?instrument={i}", token)
            for sid in sids.values()
            for i in ("nasa_tlx", "sus", "godspeed")
        ],
    ]
    for target, auth in seen:
        r = httpx.get(target, headers={"Authorization": f"Bearer {auth}"} if auth else {})
        assert r.status_code in (200, 303), (target, r.status_code)
        _blind_to_agents(r, target)
    # A wrong ranking's error names labels, and the ranking is keyed by labels.
    qurl = f"{url}/api/me/questionnaires"
    wrong = {d: {a: i + 1 for i, a in enumerate(AGENTS)} for d in ("helpful",)}
    r = post(
        qurl,
        token,
        {"seq": 1, "nonce": nonce(), "instrument": "ranking", "phase": 2, "responses": wrong},
    )
    assert r.status_code == 422 and "Robot A, Robot B, Robot C" in r.json()["detail"]
    _blind_to_agents(r, "a refused ranking")
    ranks = {labels[a]: i + 1 for i, a in enumerate(AGENTS)}
    responses = {
        d: ranks
        for d in (
            "helpful",
            "useful",
            "efficient",
            "competent",
            "uncooperative",
            "inefficient",
            "incompetent",
        )
    }
    r = post(
        qurl,
        token,
        {"seq": 2, "nonce": nonce(), "instrument": "ranking", "phase": 2, "responses": responses},
    )
    assert r.status_code == 200, r.text
    mine = get(f"{url}/api/me/data", token)
    _blind_to_agents(mine, "/api/me/data")
    assert {s["label"] for s in mine.json()["sessions"]} == {"Robot A", "Robot B", "Robot C"}
    # The researcher still has everything, agents and scores included.
    (row,) = [q for q in live.store.rows("questionnaires", pid) if q["instrument"] == "ranking"]
    assert json.loads(row["scores"])["comparative_colada"] == 4.0 - 3.0  # ranked first everywhere
    assert json.loads(row["responses"]) == responses


def test_labels_and_order_are_counterbalanced_and_known_to_the_researcher_only(
    live: LiveStudy,
) -> None:
    block = [condition(i) for i in range(3)]
    for j in range(3):  # each agent once in each position
        assert sorted(order[j] for order, _ in block) == sorted(AGENTS)
    for a in AGENTS:  # each agent once under each label
        assert sorted(labels[a] for _, labels in block) == ["Robot A", "Robot B", "Robot C"]
    for j in range(3):  # each label once in each position
        assert sorted(labels[order[j]] for order, labels in block) == [
            "Robot A",
            "Robot B",
            "Robot C",
        ]
    # Consecutive participants walk through the square; sessions follow their order and labels.
    made = [
        httpx.post(f"{live.url}/admin/participants", headers=live.admin).json() for _ in range(3)
    ]
    assert sorted(m["condition"] for m in made) == [0, 1, 2]
    assert len({m["labels"]["colada"] for m in made}) == 3
    for m in made:
        got = [
            httpx.post(
                f"{live.url}/admin/sessions", headers=live.admin, json={"pid": m["pid"], "phase": 1}
            ).json()
            for _ in AGENTS
        ]
        assert [g["agent"] for g in got] == m["agent_order"]
        assert [g["label"] for g in got] == [m["labels"][a] for a in m["agent_order"]]
        researcher = {p["pid"]: p for p in live.store.export()["participants"]}[m["pid"]]
        assert json.loads(researcher["agent_order"]) == m["agent_order"]
        mine = get(f"{live.url}/api/me/data", m["token"]).json()
        assert set(mine["participants"][0]) == {"pid", "created_t"}
    # A label cannot be chosen per request (it would undo the counterbalancing).
    r = httpx.post(
        f"{live.url}/admin/sessions",
        headers=live.admin,
        json={"pid": made[0]["pid"], "phase": 2, "label": "COLADA"},
    )
    assert r.status_code == 422


# -- 2. bodies: auth first, capped on the stream -----------------------------------------------
def raw_post(
    url: str,
    path: str,
    headers: dict[str, str],
    chunks: Iterable[bytes],
    wait_s: float = 5.0,
    chunked: bool = True,
) -> bytes:
    """POST over a plain socket, so the body can be chunked, endless or cut short."""
    u = urlsplit(url)
    s = socket.create_connection((u.hostname, u.port), timeout=wait_s)
    lines = [
        f"POST {path} HTTP/1.1",
        f"Host: {u.netloc}",
        *(f"{k}: {v}" for k, v in headers.items()),
    ]
    if chunked:
        lines.append("Transfer-Encoding: chunked")
    s.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
    try:
        for c in chunks:
            s.sendall(b"%x\r\n%s\r\n" % (len(c), c) if chunked else c)
    except (BrokenPipeError, ConnectionResetError):
        pass  # the server answered and closed: what we are checking
    data = b""
    try:
        while b"\r\n\r\n" not in data:
            part = s.recv(65536)
            if not part:
                break
            data += part
    except (TimeoutError, ConnectionResetError):
        pass
    finally:
        s.close()
    return data


@pytest.mark.parametrize("chunked", [True, False], ids=["chunked", "content-length"])
def test_credentials_are_checked_before_the_body_is_read(live: LiveStudy, chunked: bool) -> None:
    pid, _ = live.participant()
    sid, _ = live.session(pid)
    length = {} if chunked else {"Content-Length": "900000"}
    for path in (
        "/api/me/events",
        f"/api/sessions/{sid}/events",
        "/admin/sessions",
        "/admin/participants",
    ):
        # The body never finishes: only a server that checks the token first can answer.
        t0 = time.monotonic()
        head = raw_post(
            live.url,
            path,
            {"Content-Type": "application/json", **length},
            [b'{"seq": 1'],
            chunked=chunked,
        )
        assert head.startswith(b"HTTP/1.1 401"), (path, head[:80])
        assert time.monotonic() - t0 < 5


def test_a_chunked_body_over_the_cap_is_refused_and_not_stored(live: LiveStudy) -> None:
    pid, token = live.participant()
    sid, agent = live.session(pid)
    assert (
        post(
            f"{live.url}/api/sessions/{sid}/events",
            agent,
            {"seq": 1, "nonce": nonce(), "type": "start"},
        ).status_code
        == 200
    )
    record = json.dumps(
        {"seq": 2, "nonce": nonce(), "type": "end", "record": {"blob": "x" * (5 << 20)}}
    ).encode()
    pieces = (record[i : i + 65536] for i in range(0, len(record), 65536))
    head = raw_post(
        live.url,
        f"/api/sessions/{sid}/events",
        {"Content-Type": "application/json", "Authorization": f"Bearer {agent}"},
        pieces,
    )
    assert head.startswith(b"HTTP/1.1 413"), head[:80]
    assert (
        live.store.session(sid)["ended_t"] is None
        and live.store.session(sid)["record_json"] is None
    )
    head = raw_post(
        live.url,
        "/api/me/events",
        {"Content-Type": "application/json", "Authorization": f"Bearer {token}"},
        (b" " * 65536 for _ in range(40)),
    )
    assert head.startswith(b"HTTP/1.1 413") and live.store.rows("events", pid)[1:] == []


def _peak_rss_kb(pid: int) -> int:
    status = Path(f"/proc/{pid}/status").read_text()
    return int(re.search(r"VmHWM:\s+(\d+) kB", status).group(1))  # type: ignore[union-attr]


@pytest.mark.skipif(
    not Path("/proc/self/status").exists(), reason="reads peak memory from /proc (Linux)"
)
def test_a_50_mb_chunked_post_does_not_grow_the_server(tmp_path: Path) -> None:
    """A served `colada study serve`: its peak memory before and after a 50 MB chunked POST."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    token = "researcher-token-0123456789"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "colada.cli",
            "study",
            "serve",
            "--port",
            str(port),
            "--db",
            str(tmp_path / "s.sqlite"),
        ],
        stdout=subprocess.DEVNULL,
        env={**os.environ, "COLADA_STUDY_TOKEN": token},
    )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                made = httpx.post(
                    f"{url}/admin/participants", headers={"Authorization": f"Bearer {token}"}
                ).json()
                break
            except httpx.TransportError:
                assert proc.poll() is None and time.monotonic() < deadline, "server did not come up"
                time.sleep(0.2)
        before = _peak_rss_kb(proc.pid)
        head = raw_post(
            url,
            "/api/me/events",
            {"Content-Type": "application/json", "Authorization": f"Bearer {made['token']}"},
            (b" " * 65536 for _ in range(800)),
            wait_s=20,
        )
        grown_mb = (_peak_rss_kb(proc.pid) - before) / 1024
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    assert head.startswith(b"HTTP/1.1 413"), head[:80]
    assert grown_mb < 20, f"the server's peak memory grew {grown_mb:.0f} MB"


# -- 3. exports --------------------------------------------------------------------------------
FORMULAS = [
    "=cmd|' /C calc'!A0",
    '=HYPERLINK("http://evil.example/?d="&A1,"click")',
    "+1+1",
    "-2+3",
    "@SUM(A1:A2)",
    "\t=1+1",
    "\r=1+1",
]


def test_csv_cells_that_a_spreadsheet_would_run_are_neutralised(live: LiveStudy) -> None:
    pid, token = live.participant()
    sid, agent = live.session(pid)
    base = f"{live.url}/api/sessions/{sid}"
    post(f"{base}/events", agent, {"seq": 1, "nonce": nonce(), "type": "start"})
    for i, text in enumerate(FORMULAS):
        iid = post(
            f"{base}/interruptions",
            agent,
            {"seq": 2 + i, "nonce": nonce(), "kind": "ask", "text": "Which?"},
        ).json()["iid"]
        r = post(
            f"{live.url}/api/me/interruptions/{iid}/answer",
            token,
            {"seq": 1 + i, "nonce": nonce(), "text": text},
        )
        assert r.status_code == 200, r.text
    r = get(f"{live.url}/admin/export/interruptions.csv", live.token)
    assert r.headers["content-disposition"] == 'attachment; filename="interruptions.csv"'
    assert r.headers["content-type"].startswith("text/csv")
    answers = [
        row["answer"]
        for row in csv.DictReader(io.StringIO(r.text, newline=""))
        if row["pid"] == pid
    ]
    assert answers == ["'" + t for t in FORMULAS]  # shown as text, the participant's words kept
    numbers = [
        row["created_t"]
        for row in csv.DictReader(io.StringIO(r.text, newline=""))
        if row["pid"] == pid
    ]
    assert all(float(n) > 0 for n in numbers)  # numbers stay numbers
    r = get(f"{live.url}/admin/export", live.token)
    assert (
        r.headers["content-disposition"] == 'attachment; filename="study-export.json"'
        and "events" in r.json()
    )


# -- 4. ranking answers ------------------------------------------------------------------------
@pytest.mark.parametrize(
    "rank",
    [None, {}, [1], "1", True, 2.0, 0, 4, "dup"],
    ids=["null", "object", "list", "string", "true", "float", "zero", "four", "duplicate"],
)
def test_a_ranking_that_is_not_a_permutation_is_422(live: LiveStudy, rank: object) -> None:
    pid, token = live.participant()
    _run_phase(live, pid, 2, record_agent=False)
    ranks: dict[str, object] = {"Robot A": 1, "Robot B": 2, "Robot C": 3}
    ranks["Robot B"] = 1 if rank == "dup" else rank
    responses = {
        d: {"Robot A": 1, "Robot B": 2, "Robot C": 3}
        for d in (
            "helpful",
            "useful",
            "efficient",
            "competent",
            "uncooperative",
            "inefficient",
            "incompetent",
        )
    }
    responses["useful"] = ranks
    r = post(
        f"{live.url}/api/me/questionnaires",
        token,
        {"seq": 1, "nonce": nonce(), "instrument": "ranking", "phase": 2, "responses": responses},
    )
    assert r.status_code == 422, r.text
    assert "useful" in r.json()["detail"]
    assert live.store.rows("questionnaires", pid) == []


# -- 5. answers that come too late ------------------------------------------------------------
def test_answers_to_resolved_interruptions_or_ended_sessions_are_409(live: LiveStudy) -> None:
    pid, token = live.participant()
    sid, agent = live.session(pid)
    base = f"{live.url}/api/sessions/{sid}"
    post(f"{base}/events", agent, {"seq": 1, "nonce": nonce(), "type": "start"})
    first = post(
        f"{base}/interruptions", agent, {"seq": 2, "nonce": nonce(), "kind": "ask", "text": "Rye?"}
    ).json()["iid"]
    assert (
        post(
            f"{base}/interruptions/{first}/resolve", agent, {"seq": 3, "nonce": nonce()}
        ).status_code
        == 200
    )
    r = post(
        f"{live.url}/api/me/interruptions/{first}/answer",
        token,
        {"seq": 1, "nonce": nonce(), "text": "yes"},
    )
    assert r.status_code == 409 and "no longer needs" in r.json()["detail"]
    second = post(
        f"{base}/interruptions", agent, {"seq": 4, "nonce": nonce(), "kind": "ask", "text": "Ham?"}
    ).json()["iid"]
    assert (
        post(f"{base}/events", agent, {"seq": 5, "nonce": nonce(), "type": "end"}).status_code
        == 200
    )
    r = post(
        f"{live.url}/api/me/interruptions/{second}/answer",
        token,
        {"seq": 2, "nonce": nonce(), "text": "yes"},
    )
    assert r.status_code == 409 and "ended" in r.json()["detail"]
    assert [i["answer"] for i in live.store.rows("interruptions", pid)] == [None, None]


# -- 6, 7. browser sessions: CSRF, Origin, rate limit, cookies ---------------------------------
class Clock:
    def __init__(self) -> None:
        self.t = 1_800_000_000.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def served(tmp_path: Path) -> Iterator[tuple[str, EventStore, str, Clock]]:
    clock = Clock()
    store = EventStore(tmp_path / "s.sqlite", clock=clock)
    token = secrets.token_urlsafe(24)
    app = create_app(store, token, session_ttl_s=3600, login_attempts=3, login_window_s=60)
    with serve_in_thread(app) as url:
        yield url, store, token, clock


def _login(client: httpx.Client, url: str, token: str, origin: str | None = None) -> httpx.Response:
    return client.post(
        f"{url}/admin/login", data={"token": token}, headers={"Origin": origin or url}
    )


def _csrf(page: str) -> str:
    found = re.search(r'<meta name="csrf-token" content="([^"]+)">', page)
    assert found, "no CSRF token on the page"
    return found.group(1)


def test_cookie_writes_need_the_csrf_token_and_our_origin(served) -> None:
    url, store, token, _ = served
    with httpx.Client() as browser:
        assert _login(browser, url, token).status_code == 303
        csrf = _csrf(browser.get(f"{url}/admin").text)
        # A plain form from another port of the same host: the cookie goes along, nothing else.
        evil = {"Origin": "http://127.0.0.1:9", "Content-Type": "application/x-www-form-urlencoded"}
        assert browser.post(f"{url}/admin/participants", headers=evil).status_code == 403
        assert (
            browser.post(
                f"{url}/admin/participants", headers={**evil, "X-CSRF-Token": csrf}
            ).status_code
            == 403
        )
        assert (
            browser.post(f"{url}/admin/participants", headers={"Origin": url}).status_code == 403
        )  # no token
        assert store.rows("participants") == []
        made = browser.post(
            f"{url}/admin/participants", headers={"Origin": url, "X-CSRF-Token": csrf}
        )
        assert made.status_code == 200
    with httpx.Client() as participant:
        assert (
            participant.get(f"{url}/join/{made.json()['token']}", follow_redirects=True).status_code
            == 200
        )
        csrf = _csrf(participant.get(f"{url}/task").text)
        body = {"seq": 1, "nonce": nonce(), "type": "focus"}
        assert participant.post(f"{url}/api/me/events", json=body).status_code == 403
        assert (
            participant.post(
                f"{url}/api/me/events",
                json=body,
                headers={"X-CSRF-Token": csrf, "Origin": "http://attacker.example"},
            ).status_code
            == 403
        )
        assert (
            participant.post(
                f"{url}/api/me/events", json=body, headers={"X-CSRF-Token": csrf}
            ).status_code
            == 200
        )
    # Bearer tokens are not ambient credentials: no CSRF token needed.
    assert (
        post(
            f"{url}/api/me/events",
            made.json()["token"],
            {"seq": 2, "nonce": nonce(), "type": "blur"},
        ).status_code
        == 200
    )


def test_logins_are_rate_limited(served) -> None:
    url, _, token, _ = served
    with httpx.Client() as c:
        assert [_login(c, url, "wrong-token-0123456789").status_code for _ in range(3)] == [
            401,
            401,
            401,
        ]
        locked = _login(c, url, token)  # even the right token waits out the window
        assert locked.status_code == 429 and int(locked.headers["retry-after"]) > 0
        assert (
            c.get(
                f"{url}/admin", headers={"Authorization": "Bearer guess-0123456789abcdef"}
            ).status_code
            == 429
        )


def test_session_cookies_are_random_ids_that_expire_and_log_out(served) -> None:
    url, _, token, clock = served
    with httpx.Client() as c:
        r = _login(c, url, token)
        cookie = r.headers["set-cookie"]
        value = c.cookies["study_researcher"]
        assert token not in cookie and len(value) >= 40
        assert "HttpOnly" in cookie and "SameSite=strict" in cookie and "Max-Age=3600" in cookie
        assert "Secure" not in cookie  # plain http on loopback
        with httpx.Client() as other:
            _login(other, url, token)
            assert other.cookies["study_researcher"] != value  # a new id per login
        assert c.get(f"{url}/admin").status_code == 200
        clock.t += 3601  # the server side of the expiry, whatever the browser keeps
        assert c.get(f"{url}/admin").status_code == 401
        _login(c, url, token)
        csrf = _csrf(c.get(f"{url}/admin").text)
        out = c.post(f"{url}/logout", headers={"X-CSRF-Token": csrf, "Origin": url})
        assert out.status_code == 200 and out.json() == {"logged_out": ["researcher"]}
        again = httpx.get(
            f"{url}/admin", cookies={"study_researcher": c.cookies.get("study_researcher") or "x"}
        )
        assert again.status_code == 401


def test_behind_https_cookies_are_secure_and_join_links_use_the_base_url(tmp_path: Path) -> None:
    store = EventStore(tmp_path / "s.sqlite")
    token = secrets.token_urlsafe(24)
    app = create_app(store, token, base_url="https://study.example.org/")
    with serve_in_thread(app) as url:
        made = httpx.post(
            f"{url}/admin/participants",
            headers={"Authorization": f"Bearer {token}", "Host": "evil.example"},
        ).json()
        assert made["join_url"] == f"https://study.example.org/join/{made['token']}"
        r = httpx.get(f"{url}/join/{made['token']}")
        assert "Secure" in r.headers["set-cookie"] and "strict-transport-security" in r.headers


# -- 8. headers on every page ------------------------------------------------------------------
def test_every_response_has_the_security_headers(live: LiveStudy) -> None:
    _, token = live.participant()
    targets = [
        ("/", None),
        ("/admin/login", None),
        ("/admin", None),
        ("/task", token),
        ("/api/me/state", token),
        ("/api/me/data", token),
        ("/admin/export", live.token),
        ("/admin/export/events.csv", live.token),
        ("/no/such/page", None),
        ("/static/study.js", None),
    ]
    for path, auth in targets:
        r = get(f"{live.url}{path}", auth)
        h = r.headers
        assert (
            "frame-ancestors 'none'" in h["content-security-policy"]
            and "script-src 'self'" in h["content-security-policy"]
        ), path
        assert h["x-frame-options"] == "DENY" and h["x-content-type-options"] == "nosniff", path
        assert h["referrer-policy"] == "same-origin", path
        if not path.startswith("/static/"):
            assert h["cache-control"] == "no-store", path


# -- withdrawal --------------------------------------------------------------------------------
def test_study_withdraw_deletes_a_participant_and_says_what(tmp_path: Path) -> None:
    db = tmp_path / "study.sqlite"
    store = EventStore(db, store_text=True)
    token = secrets.token_urlsafe(24)
    secret = "Zanzibar-quartz-" + secrets.token_hex(4)
    with serve_in_thread(create_app(store, token)) as url:
        live = LiveStudy(url, store, token)
        gone, gone_token = live.participant()
        kept, kept_token = live.participant()
        for who, tok in ((gone, gone_token), (kept, kept_token)):
            sid, agent = live.session(who)
            base = f"{url}/api/sessions/{sid}"
            post(f"{base}/events", agent, {"seq": 1, "nonce": nonce(), "type": "start"})
            iid = post(
                f"{base}/interruptions",
                agent,
                {"seq": 2, "nonce": nonce(), "kind": "ask", "text": "?"},
            ).json()["iid"]
            post(
                f"{url}/api/me/interruptions/{iid}/answer",
                tok,
                {"seq": 1, "nonce": nonce(), "text": f"{secret} {who}"},
            )
            email = {"prompt_id": "p", "subject": secret, "body": f"{secret} {who}"}
            post(
                f"{url}/api/me/events",
                tok,
                {"seq": 2, "nonce": nonce(), "type": "email_sent", "data": email},
            )
    store.close()
    r = subprocess.run(
        [sys.executable, "-m", "colada.cli", "study", "withdraw", gone, "--db", str(db)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == (
        f"withdrew {gone} from {db}: removed 0 questionnaires, 1 interruptions, "
        "4 events, 0 web sessions, 1 sessions, 1 participants"
    )
    after = EventStore(db)
    assert after.export(gone) == {
        t: [] for t in ("participants", "sessions", "events", "interruptions", "questionnaires")
    }
    assert len(after.rows("events", kept)) == 4
    assert (
        after.condition_of(after.create_participant()[0])["condition"] == 2
    )  # not the freed 0 again
    raw = b"".join(p.read_bytes() for p in tmp_path.iterdir() if p.name.startswith("study.sqlite"))
    assert (
        f"{secret} {gone}".encode() not in raw and f"{secret} {kept}".encode() in raw
    )  # gone from the disk
    r = subprocess.run(
        [sys.executable, "-m", "colada.cli", "study", "withdraw", gone, "--db", str(db)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and r.stderr.strip().splitlines() == [
        f"colada study: error: participant '{gone}' does not exist"
    ]
