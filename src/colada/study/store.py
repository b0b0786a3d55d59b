"""The study's event store: one SQLite file in WAL mode.

Every request the app accepts becomes one row in `events` (participant pseudonym, session,
agent, phase, server time, client time, sequence number, nonce, payload). State that pages
and agents poll (sessions, interruptions, questionnaires) lives in small tables beside it and
is updated in the same transaction as its event, so the log and the state never disagree.

Privacy: participants are random pseudonyms; no names, IP addresses or audio are stored, and
typed email text is reduced to word counts unless the store is opened with `store_text=True`.

Blinding: each participant gets a condition of a Graeco-Latin square of order three when created:
the order in which they meet the three agents and the robot label ("Robot A/B/C") each agent
wears. Over every three participants each agent comes once in each position and under each
label, and each label once in each position. The condition lives in `participants` for the
researcher; `participant_view` (what a participant may read) carries labels only.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import secrets
import sqlite3
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from colada.errors import StudyError

SCHEMA_VERSION = 2
AGENTS = ("colada", "inverse-semantics", "inarticulate")
PHASES = (1, 2)
INTERRUPTION_KINDS = ("ask", "do-step", "demonstrate")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS participants (
    pid TEXT PRIMARY KEY,
    token_hash TEXT NOT NULL UNIQUE,
    prompt_seed INTEGER NOT NULL,
    created_t REAL NOT NULL,
    condition INTEGER NOT NULL DEFAULT 0,
    agent_order TEXT NOT NULL DEFAULT '[]',
    labels TEXT NOT NULL DEFAULT '{}'
);
CREATE TABLE IF NOT EXISTS sessions (
    sid TEXT PRIMARY KEY,
    pid TEXT NOT NULL REFERENCES participants(pid),
    agent TEXT NOT NULL,
    phase INTEGER NOT NULL,
    label TEXT NOT NULL,
    token_hash TEXT NOT NULL UNIQUE,
    created_t REAL NOT NULL,
    started_t REAL,
    task_started_t REAL,
    ended_t REAL,
    record_json TEXT,
    UNIQUE (pid, agent, phase)
);
CREATE TABLE IF NOT EXISTS events (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    stream TEXT NOT NULL,
    seq INTEGER NOT NULL,
    nonce TEXT NOT NULL UNIQUE,
    source TEXT NOT NULL,
    pid TEXT NOT NULL,
    sid TEXT,
    agent TEXT,
    phase INTEGER,
    type TEXT NOT NULL,
    server_t REAL NOT NULL,
    client_t REAL,
    data TEXT NOT NULL,
    UNIQUE (stream, seq)
);
CREATE INDEX IF NOT EXISTS events_pid ON events (pid, server_t);
CREATE TABLE IF NOT EXISTS interruptions (
    iid TEXT PRIMARY KEY,
    sid TEXT NOT NULL REFERENCES sessions(sid),
    pid TEXT NOT NULL,
    kind TEXT NOT NULL,
    text TEXT NOT NULL,
    skill TEXT,
    created_t REAL NOT NULL,
    shown_t REAL,
    answered_t REAL,
    answer TEXT,
    resolved_t REAL
);
CREATE TABLE IF NOT EXISTS questionnaires (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    pid TEXT NOT NULL,
    scope TEXT NOT NULL,
    sid TEXT,
    agent TEXT,
    phase INTEGER NOT NULL,
    instrument TEXT NOT NULL,
    responses TEXT NOT NULL,
    scores TEXT NOT NULL,
    server_t REAL NOT NULL,
    UNIQUE (pid, scope, instrument)
);
CREATE TABLE IF NOT EXISTS web_sessions (
    id_hash TEXT PRIMARY KEY,
    role TEXT NOT NULL,
    pid TEXT,
    csrf TEXT NOT NULL,
    created_t REAL NOT NULL,
    expires_t REAL NOT NULL
);
"""
LABELS = ("Robot A", "Robot B", "Robot C")
# Schema 1 -> 2: the counterbalancing columns (a schema-1 participant keeps fixed labels).
_MIGRATE_1_2 = (
    "ALTER TABLE participants ADD COLUMN condition INTEGER NOT NULL DEFAULT 0",
    "ALTER TABLE participants ADD COLUMN agent_order TEXT NOT NULL DEFAULT '[]'",
    "ALTER TABLE participants ADD COLUMN labels TEXT NOT NULL DEFAULT '{}'",
    "UPDATE meta SET value = '2' WHERE key = 'schema_version'",
)


def condition(index: int) -> tuple[list[str], dict[str, str]]:
    """Agent order and agent -> label for condition `index` (a Graeco-Latin square of order 3)."""
    i = index % len(AGENTS)
    order = [AGENTS[(i + j) % len(AGENTS)] for j in range(len(AGENTS))]
    labels = {a: LABELS[(k + i) % len(LABELS)] for k, a in enumerate(AGENTS)}
    return order, labels


class ReplayError(StudyError):
    """An event reused a sequence number or nonce already accepted on its stream.

    `reason` is "nonce" (this very request was accepted before: a replay) or "seq" (another
    request took that number, e.g. a page closing while the next one opened; a client may
    resend with the same nonce and a fresh sequence number).
    """

    def __init__(self, message: str, reason: str):
        super().__init__(message)
        self.reason = reason


class NotFoundError(StudyError):
    """A participant, session or interruption id does not exist (or is not the caller's)."""


class ConflictError(StudyError):
    """A request is well formed but not allowed in the current state (e.g. answering twice)."""


def hash_token(token: str) -> str:
    """Tokens are stored only as sha256 digests, so a copied database grants no access."""
    return hashlib.sha256(token.encode()).hexdigest()


def _new_id(prefix: str, nbytes: int = 6) -> str:
    return f"{prefix}-{secrets.token_hex(nbytes)}"


class EventStore:
    """Thread-safe access to one study database.

    `clock` returns server time in seconds (UTC epoch by default); the simulated study passes
    a virtual clock so that a two-hour session replays in a second.
    """

    def __init__(
        self,
        path: str | Path,
        clock: Callable[[], float] = time.time,
        store_text: bool = False,
        busy_timeout_ms: int = 10_000,
    ):
        self.path = Path(path)
        self.clock = clock
        self.store_text = store_text
        self._busy_timeout_ms = busy_timeout_ms
        self._local = threading.local()
        # One writer at a time inside this process; WAL + busy_timeout handle other processes.
        self._write_lock = threading.Lock()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            con = self._con()
            with self._write_lock:
                has_meta = con.execute("SELECT 1 FROM sqlite_master WHERE name = 'meta'").fetchone()
                old = (
                    has_meta
                    and con.execute(
                        "SELECT value FROM meta WHERE key = 'schema_version'"
                    ).fetchone()
                )
                if old and old[0] == "1":
                    for sql in _MIGRATE_1_2:
                        con.execute(sql)
                con.executescript(_SCHEMA)
                con.execute(
                    "INSERT OR IGNORE INTO meta (key, value) VALUES ('schema_version', ?)",
                    (str(SCHEMA_VERSION),),
                )
        except sqlite3.DatabaseError as e:
            raise StudyError(f"{self.path}: not a study database ({e})") from e
        row = con.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        if row is None or int(row[0]) != SCHEMA_VERSION:
            raise StudyError(
                f"{self.path}: meta.schema_version is {row[0] if row else None}, expected {SCHEMA_VERSION}"
            )

    # -- connections -------------------------------------------------------------------------
    def _con(self) -> sqlite3.Connection:
        con = getattr(self._local, "con", None)
        if con is None:
            con = sqlite3.connect(
                self.path, timeout=self._busy_timeout_ms / 1000, isolation_level=None
            )
            con.row_factory = sqlite3.Row
            con.execute("PRAGMA journal_mode=WAL")
            con.execute(f"PRAGMA busy_timeout={int(self._busy_timeout_ms)}")
            con.execute("PRAGMA synchronous=NORMAL")
            con.execute("PRAGMA foreign_keys=ON")
            self._local.con = con
        return con

    @contextlib.contextmanager
    def _write(self) -> Iterator[sqlite3.Connection]:
        con = self._con()
        with self._write_lock:
            con.execute("BEGIN IMMEDIATE")
            try:
                yield con
            except BaseException:
                con.execute("ROLLBACK")
                raise
            con.execute("COMMIT")

    def close(self) -> None:
        """Close this thread's connection (other threads' close when they exit)."""
        con = getattr(self._local, "con", None)
        if con is not None:
            con.close()
            self._local.con = None

    # -- participants and sessions -----------------------------------------------------------
    def create_participant(self) -> tuple[str, str]:
        """A new pseudonymous participant in the next counterbalancing condition; (pid, token)."""
        pid, token = _new_id("P", 4), secrets.token_urlsafe(24)
        with self._write() as con:
            # A counter, not COUNT(*): a withdrawal must not hand its condition out twice.
            row = con.execute(
                "SELECT value FROM meta WHERE key = 'participants_created'"
            ).fetchone()
            index = (
                int(row[0])
                if row
                else int(con.execute("SELECT COUNT(*) FROM participants").fetchone()[0])
            )
            con.execute("INSERT OR REPLACE INTO meta (key, value) VALUES ('participants_created', ?)",
                        (str(index + 1),))  # fmt: skip
            order, labels = condition(index)
            con.execute(
                "INSERT INTO participants (pid, token_hash, prompt_seed, created_t, condition,"
                " agent_order, labels) VALUES (?, ?, ?, ?, ?, ?, ?)",
                (
                    pid,
                    hash_token(token),
                    secrets.randbelow(2**31),
                    self.clock(),
                    index % len(AGENTS),
                    json.dumps(order),
                    json.dumps(labels),
                ),
            )
        return pid, token

    def condition_of(self, pid: str) -> dict[str, Any]:
        """{"condition", "agent_order", "labels"} of a participant (for the researcher only)."""
        p = self.participant(pid)
        labels = json.loads(p["labels"]) or {a: LABELS[k] for k, a in enumerate(AGENTS)}
        order = json.loads(p["agent_order"]) or list(AGENTS)
        return {"condition": p["condition"], "agent_order": order, "labels": labels}

    def participant_for_token(self, token: str) -> str | None:
        row = (
            self._con()
            .execute("SELECT pid FROM participants WHERE token_hash = ?", (hash_token(token),))
            .fetchone()
        )
        return None if row is None else str(row["pid"])

    def participant(self, pid: str) -> dict[str, Any]:
        row = self._con().execute("SELECT * FROM participants WHERE pid = ?", (pid,)).fetchone()
        if row is None:
            raise NotFoundError(f"participant {pid!r} does not exist")
        return dict(row)

    def create_session(self, pid: str, agent: str | None, phase: int) -> tuple[str, str, str]:
        """Register one agent run (agent x phase) for a participant; (sid, agent token, agent).

        `agent` None: the next agent of the participant's order in that phase. The session's
        label is the one the participant's condition gives that agent.
        """
        if agent is not None and agent not in AGENTS:
            raise StudyError(f"session agent {agent!r}: expected one of {', '.join(AGENTS)}")
        if phase not in PHASES:
            raise StudyError(f"session phase {phase!r}: expected 1 or 2")
        cond = self.condition_of(pid)
        if agent is None:
            taken = {s["agent"] for s in self.rows("sessions", pid) if s["phase"] == phase}
            agent = next((a for a in cond["agent_order"] if a not in taken), None)
            if agent is None:
                raise ConflictError(
                    f"participant {pid} has sessions with every agent in phase {phase}"
                )
        sid, token = _new_id("S"), secrets.token_urlsafe(24)
        label = cond["labels"][agent]
        try:
            with self._write() as con:
                con.execute(
                    "INSERT INTO sessions (sid, pid, agent, phase, label, token_hash, created_t)"
                    " VALUES (?, ?, ?, ?, ?, ?, ?)",
                    (sid, pid, agent, phase, label, hash_token(token), self.clock()),
                )
        except sqlite3.IntegrityError as e:
            raise ConflictError(
                f"participant {pid} already has a {agent} phase-{phase} session"
            ) from e
        return sid, token, agent

    def session(self, sid: str) -> dict[str, Any]:
        row = self._con().execute("SELECT * FROM sessions WHERE sid = ?", (sid,)).fetchone()
        if row is None:
            raise NotFoundError(f"session {sid!r} does not exist")
        return dict(row)

    def session_for_token(self, sid: str, token: str) -> dict[str, Any] | None:
        row = (
            self._con()
            .execute(
                "SELECT * FROM sessions WHERE sid = ? AND token_hash = ?", (sid, hash_token(token))
            )
            .fetchone()
        )
        return None if row is None else dict(row)

    def active_session(self, pid: str) -> dict[str, Any] | None:
        """The participant's running session (started, not ended), if any."""
        row = (
            self._con()
            .execute(
                "SELECT * FROM sessions WHERE pid = ? AND started_t IS NOT NULL AND ended_t IS NULL"
                " ORDER BY started_t DESC LIMIT 1",
                (pid,),
            )
            .fetchone()
        )
        return None if row is None else dict(row)

    # -- the log -----------------------------------------------------------------------------
    def _insert_event(
        self,
        con: sqlite3.Connection,
        seq: int,
        nonce: str,
        type: str,
        data: dict[str, Any],
        *,
        session: dict[str, Any] | None,
        pid: str | None = None,
        client_t: float | None = None,
    ) -> tuple[int, float]:
        """One event: on participant `pid`'s stream (their page; in `session` if one runs), or
        without `pid` on the running agent's stream of `session`. Returns (id, server time)."""
        if pid is not None:
            stream, source = f"p:{pid}", "participant"
        else:
            assert session is not None
            stream, source, pid = f"a:{session['sid']}", "agent", session["pid"]
        now = self.clock()
        try:
            cur = con.execute(
                "INSERT INTO events (stream, seq, nonce, source, pid, sid, agent, phase, type,"
                " server_t, client_t, data) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    stream,
                    seq,
                    nonce,
                    source,
                    pid,
                    session["sid"] if session else None,
                    session["agent"] if session else None,
                    session["phase"] if session else None,
                    type,
                    now,
                    client_t,
                    json.dumps(data, separators=(",", ":")),
                ),
            )
        except sqlite3.IntegrityError as e:
            # The UNIQUE constraints are the replay check: same nonce, or same (stream, seq).
            # Which one? SQLite names only the first constraint it hit, so ask.
            seen = con.execute("SELECT 1 FROM events WHERE nonce = ?", (nonce,)).fetchone()
            if seen is not None:
                raise ReplayError(f"{stream}: nonce {nonce!r} was already accepted", "nonce") from e
            raise ReplayError(f"{stream}: seq {seq} was already accepted", "seq") from e
        return int(cur.lastrowid or 0), now

    def last_seq(self, stream: str) -> int:
        row = (
            self._con()
            .execute("SELECT COALESCE(MAX(seq), 0) FROM events WHERE stream = ?", (stream,))
            .fetchone()
        )
        return int(row[0])

    def record_participant_event(
        self,
        pid: str,
        seq: int,
        nonce: str,
        type: str,
        data: dict[str, Any],
        client_t: float | None,
    ) -> dict[str, Any]:
        """Append one event from the participant's page; returns {id, server_t, sid}."""
        with self._write() as con:
            session = self.active_session(pid)
            eid, now = self._insert_event(
                con, seq, nonce, type, data, session=session, pid=pid, client_t=client_t
            )
            if type == "interruption_shown":
                con.execute(
                    "UPDATE interruptions SET shown_t = COALESCE(shown_t, ?) WHERE iid = ? AND pid = ?",
                    (now, data.get("iid"), pid),
                )
        return {"id": eid, "server_t": now, "sid": session["sid"] if session else None}

    # -- agent side --------------------------------------------------------------------------
    def record_agent_event(
        self,
        sid: str,
        seq: int,
        nonce: str,
        type: str,
        data: dict[str, Any],
        client_t: float | None = None,
    ) -> dict[str, Any]:
        """Lifecycle events from a running agent: `start`, `task_start`, `end` (with its record)."""
        with self._write() as con:
            session = self.session(
                sid
            )  # read inside the write lock: start/end checks race otherwise
            if type == "start":
                if session["started_t"] is not None:
                    raise ConflictError(f"session {sid} was already started")
                other = self.active_session(session["pid"])
                if other is not None:
                    raise ConflictError(
                        f"participant {session['pid']} already runs session {other['sid']}"
                    )
            elif session["started_t"] is None:
                raise ConflictError(f"session {sid}: {type} before start")
            elif session["ended_t"] is not None:
                raise ConflictError(f"session {sid} has already ended")
            stored = {k: v for k, v in data.items() if k != "record"}
            eid, now = self._insert_event(
                con, seq, nonce, type, stored, session=session, client_t=client_t
            )
            if type == "start":
                con.execute("UPDATE sessions SET started_t = ? WHERE sid = ?", (now, sid))
            elif type == "task_start":
                con.execute(
                    "UPDATE sessions SET task_started_t = COALESCE(task_started_t, ?) WHERE sid = ?",
                    (now, sid),
                )
            elif type == "end":
                record = data.get("record")
                con.execute(
                    "UPDATE sessions SET ended_t = ?, task_started_t = COALESCE(task_started_t, started_t),"
                    " record_json = ? WHERE sid = ?",
                    (now, None if record is None else json.dumps(record), sid),
                )
                # An agent that ends with help still pending has stopped asking for it.
                con.execute(
                    "UPDATE interruptions SET resolved_t = ? WHERE sid = ? AND resolved_t IS NULL",
                    (now, sid),
                )
        return {"id": eid, "server_t": now}

    def add_interruption(
        self, sid: str, seq: int, nonce: str, kind: str, text: str, skill: str | None
    ) -> dict[str, Any]:
        """The robot asks for help; the participant's page shows it at its next poll."""
        iid = _new_id("I")
        with self._write() as con:
            session = self.session(sid)
            if session["started_t"] is None or session["ended_t"] is not None:
                raise ConflictError(f"session {sid} is not running")
            eid, now = self._insert_event(
                con,
                seq,
                nonce,
                "interruption",
                {"iid": iid, "kind": kind, "text": text, "skill": skill},
                session=session,
            )
            con.execute(
                "INSERT INTO interruptions (iid, sid, pid, kind, text, skill, created_t)"
                " VALUES (?, ?, ?, ?, ?, ?, ?)",
                (iid, sid, session["pid"], kind, text, skill, now),
            )
        return {"iid": iid, "id": eid, "server_t": now}

    def resolve_interruption(self, sid: str, iid: str, seq: int, nonce: str) -> dict[str, Any]:
        """The robot has its help and goes back to working on its own."""
        with self._write() as con:
            session = self.session(sid)
            row = con.execute(
                "SELECT * FROM interruptions WHERE iid = ? AND sid = ?", (iid, sid)
            ).fetchone()
            if row is None:
                raise NotFoundError(f"interruption {iid!r} is not in session {sid}")
            if row["resolved_t"] is not None:
                raise ConflictError(f"interruption {iid} is already resolved")
            eid, now = self._insert_event(
                con, seq, nonce, "interruption_resolved", {"iid": iid}, session=session
            )
            con.execute("UPDATE interruptions SET resolved_t = ? WHERE iid = ?", (now, iid))
        return {"id": eid, "server_t": now}

    def answer_interruption(
        self, pid: str, iid: str, seq: int, nonce: str, text: str, client_t: float | None
    ) -> dict[str, Any]:
        """The participant's answer; the agent reads it with `interruption(iid)`."""
        with self._write() as con:
            row = con.execute(
                "SELECT * FROM interruptions WHERE iid = ? AND pid = ?", (iid, pid)
            ).fetchone()
            if row is None:
                raise NotFoundError(f"interruption {iid!r} does not exist")
            if row["answered_t"] is not None:
                raise ConflictError(f"interruption {iid} was already answered")
            session = self.session(row["sid"])
            if session["ended_t"] is not None:
                raise ConflictError(f"interruption {iid}: its session has ended")
            if row["resolved_t"] is not None:
                raise ConflictError(f"interruption {iid}: the robot no longer needs this help")
            eid, now = self._insert_event(
                con,
                seq,
                nonce,
                "interruption_answer",
                {"iid": iid, "text": text},
                session=session,
                pid=pid,
                client_t=client_t,
            )
            con.execute(
                "UPDATE interruptions SET answered_t = ?, answer = ? WHERE iid = ?",
                (now, text, iid),
            )
        return {"id": eid, "server_t": now}

    def interruption(self, iid: str) -> dict[str, Any]:
        row = self._con().execute("SELECT * FROM interruptions WHERE iid = ?", (iid,)).fetchone()
        if row is None:
            raise NotFoundError(f"interruption {iid!r} does not exist")
        return dict(row)

    def pending_interruptions(self, pid: str) -> list[dict[str, Any]]:
        rows = (
            self._con()
            .execute(
                "SELECT iid, sid, kind, text, skill, created_t FROM interruptions"
                " WHERE pid = ? AND answered_t IS NULL AND resolved_t IS NULL ORDER BY created_t",
                (pid,),
            )
            .fetchall()
        )
        return [dict(r) for r in rows]

    # -- questionnaires ----------------------------------------------------------------------
    def save_questionnaire(
        self,
        pid: str,
        seq: int,
        nonce: str,
        instrument: str,
        responses: dict[str, Any],
        scores: dict[str, float],
        sid: str | None,
        phase: int,
        client_t: float | None,
    ) -> dict[str, Any]:
        """One filled instrument, raw responses and scores; once per session (or phase)."""
        session = None
        if sid is not None:
            session = self.session(sid)
            if session["pid"] != pid:
                raise NotFoundError(f"session {sid!r} does not exist")
            phase = int(session["phase"])
        scope = sid if sid is not None else f"phase{phase}"
        with self._write() as con:
            eid, now = self._insert_event(
                con,
                seq,
                nonce,
                "questionnaire",
                {"instrument": instrument, "scope": scope},
                session=session,
                pid=pid,
                client_t=client_t,
            )
            try:
                con.execute(
                    "INSERT INTO questionnaires (pid, scope, sid, agent, phase, instrument, responses,"
                    " scores, server_t) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                    (
                        pid,
                        scope,
                        sid,
                        session["agent"] if session else None,
                        phase,
                        instrument,
                        json.dumps(responses),
                        json.dumps(scores),
                        now,
                    ),
                )
            except sqlite3.IntegrityError as e:
                raise ConflictError(f"{instrument} for {scope} was already submitted") from e
        return {"id": eid, "server_t": now}

    def submitted(self, pid: str) -> set[tuple[str, str]]:
        """(scope, instrument) pairs the participant has already filled."""
        rows = (
            self._con()
            .execute("SELECT scope, instrument FROM questionnaires WHERE pid = ?", (pid,))
            .fetchall()
        )
        return {(r["scope"], r["instrument"]) for r in rows}

    # -- reading -----------------------------------------------------------------------------
    def rows(self, table: str, pid: str | None = None) -> list[dict[str, Any]]:
        """All rows of one table (optionally one participant's), oldest first."""
        order = {
            "participants": "created_t",
            "sessions": "created_t",
            "events": "id",
            "interruptions": "created_t",
            "questionnaires": "id",
        }
        if table not in order:
            raise StudyError(f"table {table!r}: expected one of {', '.join(order)}")
        columns = (
            "pid, prompt_seed, created_t, condition, agent_order, labels"
            if table == "participants"
            else "*"
        )
        sql = f"SELECT {columns} FROM {table}"
        args: tuple[Any, ...] = ()
        if pid is not None:
            sql += " WHERE pid = ?"
            args = (pid,)
        rows = self._con().execute(sql + f" ORDER BY {order[table]}", args).fetchall()
        return [{k: v for k, v in dict(r).items() if k != "token_hash"} for r in rows]

    def count_events(self, pid: str, type: str) -> int:
        row = (
            self._con()
            .execute("SELECT COUNT(*) FROM events WHERE pid = ? AND type = ?", (pid, type))
            .fetchone()
        )
        return int(row[0])

    def export(self, pid: str | None = None) -> dict[str, list[dict[str, Any]]]:
        """Every table as lists of dicts (token digests left out)."""
        tables = ("participants", "sessions", "events", "interruptions", "questionnaires")
        return {t: self.rows(t, pid) for t in tables}

    # -- what a participant may read ---------------------------------------------------------
    def participant_view(self, pid: str) -> dict[str, list[dict[str, Any]]]:
        """Everything stored about one participant, blinded: robot labels, never agent names.

        Left out: the counterbalancing condition, agent and score columns (a ranking's scores
        are keyed by agent), the agents' session records, and token digests.
        """
        keep = {
            "participants": ("pid", "created_t"),
            "sessions": (
                "sid",
                "label",
                "phase",
                "created_t",
                "started_t",
                "task_started_t",
                "ended_t",
            ),
            "events": (
                "id",
                "stream",
                "seq",
                "source",
                "sid",
                "type",
                "server_t",
                "client_t",
                "data",
            ),
            "interruptions": (
                "iid",
                "sid",
                "kind",
                "text",
                "skill",
                "created_t",
                "shown_t",
                "answered_t",
                "answer",
                "resolved_t",
            ),
            "questionnaires": (
                "id",
                "scope",
                "sid",
                "phase",
                "instrument",
                "responses",
                "server_t",
            ),
        }
        out = {t: [{k: r[k] for k in cols} for r in self.rows(t, pid)] for t, cols in keep.items()}
        for e in out["events"]:
            e["stream"] = "agent" if e["stream"].startswith("a:") else "page"
        return out

    # -- browser sessions --------------------------------------------------------------------
    def create_web_session(self, role: str, pid: str | None, ttl_s: float) -> tuple[str, str]:
        """A browser login (cookie): returns (random session id, its CSRF token)."""
        sid, csrf = secrets.token_urlsafe(32), secrets.token_urlsafe(24)
        now = self.clock()
        with self._write() as con:
            con.execute("DELETE FROM web_sessions WHERE expires_t < ?", (now,))
            con.execute(
                "INSERT INTO web_sessions (id_hash, role, pid, csrf, created_t, expires_t)"
                " VALUES (?, ?, ?, ?, ?, ?)",
                (hash_token(sid), role, pid, csrf, now, now + ttl_s),
            )
        return sid, csrf

    def web_session(self, session_id: str, role: str) -> dict[str, Any] | None:
        """The live browser session with this id and role, or None (unknown or expired)."""
        row = (
            self._con()
            .execute(
                "SELECT role, pid, csrf, expires_t FROM web_sessions WHERE id_hash = ? AND role = ?",
                (hash_token(session_id), role),
            )
            .fetchone()
        )
        if row is None or row["expires_t"] < self.clock():
            return None
        return dict(row)

    def end_web_session(self, session_id: str) -> None:
        with self._write() as con:
            con.execute("DELETE FROM web_sessions WHERE id_hash = ?", (hash_token(session_id),))

    # -- withdrawal --------------------------------------------------------------------------
    def withdraw(self, pid: str) -> dict[str, int]:
        """Delete every row about participant `pid`; returns the rows removed per table.

        SQLite's secure_delete overwrites the freed pages and a checkpoint folds the WAL back
        into the file, so the data is gone from the disk, not only from the tables.
        """
        self.participant(pid)
        con = self._con()
        con.execute("PRAGMA secure_delete=ON")
        removed: dict[str, int] = {}
        with self._write() as con:
            for table in ("questionnaires", "interruptions", "events", "web_sessions", "sessions",
                          "participants"):  # fmt: skip
                removed[table] = con.execute(f"DELETE FROM {table} WHERE pid = ?", (pid,)).rowcount
        con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        return removed
