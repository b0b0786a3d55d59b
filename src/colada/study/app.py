"""The distraction-task web app (FastAPI, server-rendered pages, a little plain JavaScript).

Three kinds of caller, three kinds of credential:
- participant: opens `/join/<token>` (a random browser session id goes into an HttpOnly
  cookie) or sends `Authorization: Bearer <token>`; sees the email task, the robot's requests
  and their own questionnaires under `/api/me/...`, by robot label only, nothing of anyone else's;
- agent: one token per session, returned when the researcher registers the session; posts
  lifecycle events and interruptions to `/api/sessions/<sid>/...` and reads the answers;
- researcher: the token given to `create_app` (bearer, or `/admin/login` for a browser
  session); `/admin` pages and data export answer 401 without it.

What the server promises (docs/study-security.md): every credential is checked before a body
is read; bodies are capped on the stream; cookie-authenticated POSTs carry the session's CSRF
token and a matching Origin; logins are rate-limited; every response has the security headers.
"""

import collections
import csv
import hmac
import io
import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Annotated, Any
from urllib.parse import urlsplit

from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, RedirectResponse, Response
from fastapi.staticfiles import StaticFiles
from fastapi.templating import Jinja2Templates
from pydantic import BaseModel, ValidationError

from colada.errors import StudyError
from colada.study import questionnaires as q
from colada.study.prompts import count_words, email_prompt
from colada.study.schemas import (
    AgentEvent,
    Answer,
    EmailSent,
    InterruptionIn,
    InterruptionShown,
    ParticipantEvent,
    QuestionnaireIn,
    Resolve,
    SessionIn,
)
from colada.study.store import (
    AGENTS,
    ConflictError,
    EventStore,
    NotFoundError,
    ReplayError,
)

HERE = Path(__file__).parent
PARTICIPANT_COOKIE = "study_participant"
RESEARCHER_COOKIE = "study_researcher"
CSRF_HEADER = "x-csrf-token"
SESSION_INSTRUMENTS = ("nasa_tlx", "sus", "godspeed")
MAX_BODY_BYTES = 1 << 20  # an agent's session record with its transcript fits easily
SAFE_METHODS = ("GET", "HEAD", "OPTIONS")
CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; form-action 'self'; frame-ancestors 'none'; base-uri 'none'; "
    "object-src 'none'"
)
CSV_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


class HTTPError(Exception):
    """Raised inside handlers; turned into a JSON (or small HTML) error response."""

    def __init__(self, status: int, detail: str, headers: dict[str, str] | None = None):
        super().__init__(detail)
        self.status, self.detail, self.headers = status, detail, headers


class BodyTooLarge(Exception):
    """The request body passed the cap while it was being read."""


class _Guard:
    """ASGI layer around the app: caps request bodies on the stream, adds security headers.

    A declared Content-Length over the cap is refused before the app runs; a chunked (or
    lying) body raises `BodyTooLarge` from `receive` as soon as the bytes read pass the cap,
    so at most the cap plus one chunk is ever held.
    """

    def __init__(self, app: Any, max_body: int, https: bool):
        self.app, self.max_body = app, max_body
        self.headers = [
            (b"content-security-policy", CSP.encode()),
            (b"x-frame-options", b"DENY"),
            (b"x-content-type-options", b"nosniff"),
            (b"referrer-policy", b"same-origin"),  # join links carry a token: never sent elsewhere
            (b"cross-origin-opener-policy", b"same-origin"),
        ]
        if https:
            self.headers.append((b"strict-transport-security", b"max-age=31536000"))

    async def __call__(self, scope: dict[str, Any], receive: Callable, send: Callable) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        static = scope["path"].startswith("/static/")

        async def send_guarded(message: dict[str, Any]) -> None:
            if message["type"] == "http.response.start":
                names = {k.lower() for k, _ in message.get("headers", [])}
                extra = [(k, v) for k, v in self.headers if k not in names]
                if not static:  # pages, data and exports are never cached
                    extra.append((b"cache-control", b"no-store"))
                message = {**message, "headers": [*message.get("headers", []), *extra]}
            await send(message)

        length = dict(scope["headers"]).get(b"content-length")
        if length is not None and (not length.isdigit() or int(length) > self.max_body):
            response = JSONResponse({"detail": f"body over {self.max_body} bytes"}, status_code=413)
            await response(scope, receive, send_guarded)
            return
        seen = 0

        async def receive_capped() -> dict[str, Any]:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.max_body:
                    raise BodyTooLarge(f"body over {self.max_body} bytes")
            return message

        await self.app(scope, receive_capped, send_guarded)


class _LoginAttempts:
    """Failed researcher logins per client address: `limit` in `window_s`, then 429."""

    def __init__(self, limit: int, window_s: float, clock: Callable[[], float] = time.monotonic):
        self.limit, self.window_s, self.clock = limit, window_s, clock
        self._failed: dict[str, collections.deque[float]] = {}

    def _recent(self, key: str) -> collections.deque[float]:
        times = self._failed.setdefault(key, collections.deque())
        while times and times[0] < self.clock() - self.window_s:
            times.popleft()
        return times

    def check(self, key: str) -> None:
        times = self._recent(key)
        if len(times) >= self.limit:
            wait = int(times[0] + self.window_s - self.clock()) + 1
            raise HTTPError(429, f"too many failed logins; try again in {wait} s",
                            {"Retry-After": str(wait)})  # fmt: skip

    def failed(self, key: str) -> None:
        if len(self._failed) > 10_000:  # bound memory under a spray from many addresses
            self._failed = {k: v for k, v in self._failed.items() if self._recent(k)}
        self._recent(key).append(self.clock())


def _bearer(request: Request) -> str | None:
    header = request.headers.get("authorization", "")
    if header.lower().startswith("bearer "):
        return header[7:].strip() or None
    return None


def _client(request: Request) -> str:
    return request.client.host if request.client else "?"


def csv_cell(value: Any) -> Any:
    """OWASP's CSV-injection rule: text a spreadsheet would run as a formula gets a leading '."""
    if isinstance(value, str) and value.startswith(CSV_FORMULA_START):
        return "'" + value
    return value


def _origin(url: str) -> str:
    parts = urlsplit(url)
    return f"{parts.scheme}://{parts.netloc}".lower()


def create_app(
    store: EventStore,
    researcher_token: str,
    ranking_phases: Sequence[int] = (2,),
    poll_ms: int = 1000,
    base_url: str | None = None,
    session_ttl_s: float = 12 * 3600,
    login_attempts: int = 10,
    login_window_s: float = 300.0,
    max_body: int = MAX_BODY_BYTES,
) -> FastAPI:
    """Build the app over `store`.

    `ranking_phases`: phases that end with the comparative ranking. `base_url`: the address
    participants reach the app at (join links are built from it, never from the request's
    Host header; https there makes cookies Secure and turns on HSTS); None gives join links as
    paths. `session_ttl_s`: how long a browser session lasts. `login_attempts` failed logins
    per `login_window_s` seconds from one address, then 429.
    """
    if len(researcher_token) < 16:
        raise StudyError("researcher token: expected at least 16 characters")
    if base_url is not None:
        base_url = base_url.rstrip("/")
        if urlsplit(base_url).scheme not in ("http", "https") or not urlsplit(base_url).netloc:
            raise StudyError(f"base URL {base_url!r}: expected http(s)://host[:port]")
    https = base_url is not None and base_url.startswith("https://")
    app = FastAPI(title="Study", docs_url=None, redoc_url=None, openapi_url=None)
    templates = Jinja2Templates(directory=str(HERE / "templates"))
    app.mount("/static", StaticFiles(directory=str(HERE / "static")), name="static")
    app.add_middleware(_Guard, max_body=max_body, https=https)
    app.state.store = store
    logins = _LoginAttempts(login_attempts, login_window_s)

    # -- errors --------------------------------------------------------------------------------
    @app.exception_handler(HTTPError)
    async def _http_error(request: Request, exc: HTTPError) -> Response:
        if request.url.path.startswith("/api/") or exc.status != 401:
            return JSONResponse({"detail": exc.detail}, status_code=exc.status, headers=exc.headers)
        return HTMLResponse(f"<h1>401</h1><p>{exc.detail}</p>", status_code=401)

    @app.exception_handler(BodyTooLarge)
    async def _too_large(request: Request, exc: BodyTooLarge) -> Response:
        return JSONResponse({"detail": str(exc)}, status_code=413, headers={"Connection": "close"})

    @app.exception_handler(StudyError)
    async def _study_error(request: Request, exc: StudyError) -> Response:
        if isinstance(exc, ReplayError):
            return JSONResponse({"detail": str(exc), "reason": exc.reason}, status_code=409)
        if isinstance(exc, ConflictError):
            status = 409
        elif isinstance(exc, NotFoundError):
            status = 404
        else:  # bad questionnaire items and other bad input
            status = 422
        return JSONResponse({"detail": str(exc)}, status_code=status)

    def _invalid(exc: ValidationError, prefix: str = "data") -> HTTPError:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        return HTTPError(
            422, f"{prefix}.{where}: {first['msg']}" if where else f"{prefix}: {first['msg']}"
        )

    # -- who is calling ------------------------------------------------------------------------
    def allowed_origin(request: Request) -> str:
        if base_url is not None:
            return _origin(base_url)
        return f"{request.url.scheme}://{request.headers.get('host', '')}".lower()

    def check_csrf(request: Request, csrf: str) -> None:
        """A cookie-authenticated write must come from our own pages: Origin and token agree."""
        origin = request.headers.get("origin")
        if origin is not None and origin.lower() != allowed_origin(request):
            raise HTTPError(403, f"cross-origin request from {origin} refused")
        token = request.headers.get(CSRF_HEADER, "")
        if not hmac.compare_digest(token.encode(), csrf.encode()):
            raise HTTPError(403, "CSRF token missing or wrong; reload the page")

    def cookie_session(request: Request, cookie: str, role: str) -> dict[str, Any] | None:
        value = request.cookies.get(cookie)
        session = store.web_session(value, role) if value else None
        if session is not None and request.method not in SAFE_METHODS:
            check_csrf(request, session["csrf"])
        return session

    def participant(request: Request) -> str:
        token = _bearer(request)
        if token is not None:
            pid = store.participant_for_token(token)
        else:
            session = cookie_session(request, PARTICIPANT_COOKIE, "participant")
            pid = session["pid"] if session else None
        if pid is None:
            raise HTTPError(
                401, "participant token missing, unknown or expired; open your join link"
            )
        return pid

    def researcher(request: Request) -> None:
        token = _bearer(request)
        if token is None:
            if cookie_session(request, RESEARCHER_COOKIE, "researcher") is None:
                raise HTTPError(401, "researcher token missing or wrong (or the login expired)")
            return
        logins.check(_client(request))
        if not hmac.compare_digest(token.encode(), researcher_token.encode()):
            logins.failed(_client(request))
            raise HTTPError(401, "researcher token missing or wrong")

    def agent_session(sid: str, request: Request) -> dict[str, Any]:
        token = _bearer(request)
        session = store.session_for_token(sid, token) if token else None
        if session is None:
            raise HTTPError(401, f"agent token missing or not the token of session {sid}")
        return session

    def json_body(model: type[BaseModel], caller: Callable[..., Any]) -> Callable[..., Any]:
        """A dependency that reads and validates the JSON body, after `caller` has been checked."""

        async def read(request: Request, _caller: Annotated[Any, Depends(caller)]) -> BaseModel:
            raw = await request.body()
            try:
                data = json.loads(raw)
            except ValueError:
                raise HTTPError(422, "body: expected a JSON object") from None
            try:
                return model.model_validate(data)
            except ValidationError as e:
                raise _invalid(e, "body") from e

        return read

    def own_session(pid: str, sid: str) -> dict[str, Any]:
        session = store.session(sid)
        if session["pid"] != pid:
            # Same answer as a missing session: a participant learns nothing about others'.
            raise NotFoundError(f"session {sid!r} does not exist")
        return session

    def set_session_cookie(response: Response, request: Request, name: str, value: str) -> None:
        response.set_cookie(name, value, max_age=int(session_ttl_s), httponly=True, samesite="strict",
                            secure=https or request.url.scheme == "https", path="/")  # fmt: skip

    def page(request: Request, template: str, context: dict[str, Any], cookie: str | None = None,
             role: str = "") -> Response:  # fmt: skip
        """A rendered page; a browser session's CSRF token goes into its <meta> for the JS."""
        value = request.cookies.get(cookie) if cookie else None
        session = store.web_session(value, role) if value else None
        context = {**context, "csrf": session["csrf"] if session else ""}
        return templates.TemplateResponse(request, template, context)

    # Body dependencies: each reads its body only after its caller's credential passed.
    participant_event_body = json_body(ParticipantEvent, participant)
    answer_body = json_body(Answer, participant)
    questionnaire_in_body = json_body(QuestionnaireIn, participant)
    agent_event_body = json_body(AgentEvent, agent_session)
    interruption_in_body = json_body(InterruptionIn, agent_session)
    resolve_body = json_body(Resolve, agent_session)
    session_in_body = json_body(SessionIn, researcher)

    # -- participant pages ---------------------------------------------------------------------
    @app.get("/", response_class=HTMLResponse)
    def landing(request: Request) -> Response:
        return templates.TemplateResponse(request, "landing.html", {})

    @app.get("/join/{token}")
    def join(token: str, request: Request) -> Response:
        pid = store.participant_for_token(token)
        if pid is None:
            raise HTTPError(401, "this join link is not valid")
        session_id, _ = store.create_web_session("participant", pid, session_ttl_s)
        response = RedirectResponse("/task", status_code=303)
        set_session_cookie(response, request, PARTICIPANT_COOKIE, session_id)
        return response

    @app.post("/logout")
    def logout(request: Request) -> Response:
        """End the browser session whose CSRF token the request carries, and clear its cookie.

        A browser may hold a participant and a researcher session at once; each page carries
        only its own token, so logging out of one leaves the other.
        """
        ended = []
        refused: HTTPError | None = None
        for cookie, role in (
            (PARTICIPANT_COOKIE, "participant"),
            (RESEARCHER_COOKIE, "researcher"),
        ):
            try:
                session = cookie_session(request, cookie, role)
            except HTTPError as e:
                refused = e
                continue
            if session is not None:
                store.end_web_session(request.cookies[cookie])
                ended.append((cookie, role))
        if not ended and refused is not None:
            raise refused
        response = JSONResponse({"logged_out": [role for _, role in ended]})
        for cookie, _ in ended:
            response.delete_cookie(cookie, path="/", httponly=True, samesite="strict")
        return response

    def participant_page(request: Request, template: str, context: dict[str, Any]) -> Response:
        return page(request, template, context, PARTICIPANT_COOKIE, "participant")

    @app.get("/task", response_class=HTMLResponse)
    def task(request: Request, pid: str = Depends(participant)) -> Response:
        return participant_page(request, "task.html", {"pid": pid, "poll_ms": poll_ms})

    @app.get("/questionnaire/{sid}", response_class=HTMLResponse)
    def questionnaire_page(
        request: Request, sid: str, instrument: str = "nasa_tlx", pid: str = Depends(participant)
    ) -> Response:
        session = own_session(pid, sid)
        if instrument not in SESSION_INSTRUMENTS:
            raise HTTPError(404, f"no questionnaire {instrument!r}")
        i = SESSION_INSTRUMENTS.index(instrument)
        following = SESSION_INSTRUMENTS[i + 1] if i + 1 < len(SESSION_INSTRUMENTS) else None
        context = {
            "session": {"sid": session["sid"], "label": session["label"]},
            "instrument": instrument,
            "next_url": f"/questionnaire/{sid}?instrument={following}" if following else "/task",
            "tlx": q.TLX_SCALES,
            "tlx_pairs": q.TLX_PAIRS,
            "tlx_names": {k: name for k, name, _ in q.TLX_SCALES},
            "sus": q.SUS_ITEMS,
            "godspeed": q.GODSPEED,
        }
        return participant_page(request, "questionnaire.html", context)

    @app.get("/ranking/{phase}", response_class=HTMLResponse)
    def ranking_page(request: Request, phase: int, pid: str = Depends(participant)) -> Response:
        labels = sorted(s["label"] for s in store.rows("sessions", pid) if s["phase"] == phase)
        if not labels:
            raise HTTPError(404, f"no phase-{phase} sessions")
        context = {
            "phase": phase,
            "labels": labels,
            "positive": q.POSITIVE_DESCRIPTORS,
            "negative": q.NEGATIVE_DESCRIPTORS,
        }
        return participant_page(request, "ranking.html", context)

    # -- participant API -----------------------------------------------------------------------
    def phase_done(sessions: list[dict[str, Any]], phase: int) -> dict[str, str]:
        """label -> agent of a phase whose sessions with all three agents have ended, else {}."""
        ended = {
            s["label"]: s["agent"]
            for s in sessions
            if s["phase"] == phase and s["ended_t"] is not None
        }
        return ended if set(ended.values()) == set(AGENTS) else {}

    @app.get("/api/me/state")
    def me_state(pid: str = Depends(participant)) -> dict[str, Any]:
        sessions = store.rows("sessions", pid)
        done = store.submitted(pid)
        active = store.active_session(pid)
        due = []
        for s in sessions:
            missing = [i for i in SESSION_INSTRUMENTS if (s["sid"], i) not in done]
            if s["ended_t"] is not None and missing:
                due.append(
                    {
                        "sid": s["sid"],
                        "label": s["label"],
                        "instrument": missing[0],
                        "url": f"/questionnaire/{s['sid']}?instrument={missing[0]}",
                    }
                )
        ranking_due = [
            {"phase": p, "url": f"/ranking/{p}"}
            for p in ranking_phases
            if (f"phase{p}", "ranking") not in done and phase_done(sessions, p)
        ]
        emails = store.count_events(pid, "email_sent")
        return {
            "pid": pid,
            "next_seq": store.last_seq(f"p:{pid}") + 1,
            "emails_sent": emails,
            "session": None
            if active is None
            else {
                "sid": active["sid"],
                "label": active["label"],
                "phase": active["phase"],
            },
            "interruptions": [
                {
                    "iid": i["iid"],
                    "kind": i["kind"],
                    "text": i["text"],
                    "skill": i["skill"],
                    "label": next((s["label"] for s in sessions if s["sid"] == i["sid"]), ""),
                }
                for i in store.pending_interruptions(pid)
            ],
            "questionnaires_due": due,
            "ranking_due": ranking_due,
        }

    @app.get("/api/me/prompt")
    def me_prompt(index: int = 0, pid: str = Depends(participant)) -> dict[str, str]:
        if not 0 <= index < 100_000:
            raise HTTPError(422, "index: expected 0..99999")
        return email_prompt(int(store.participant(pid)["prompt_seed"]), index).to_dict()

    @app.post("/api/me/events")
    def me_event(
        pid: Annotated[str, Depends(participant)],
        event: Annotated[ParticipantEvent, Depends(participant_event_body)],
    ) -> dict[str, Any]:
        data = dict(event.data)
        try:
            if event.type == "email_sent":
                email = EmailSent.model_validate(data)
                data = {
                    "prompt_id": email.prompt_id,
                    "subject_words": count_words(email.subject),
                    "body_words": count_words(email.body),
                    "words": count_words(email.subject) + count_words(email.body),
                }
                if store.store_text:
                    data.update(subject=email.subject, body=email.body)
            elif event.type == "interruption_shown":
                data = InterruptionShown.model_validate(data).model_dump()
            elif len(json.dumps(data)) > 2_000:
                raise HTTPError(422, f"data: {event.type} payload over 2000 bytes")
        except ValidationError as e:
            raise _invalid(e) from e
        return store.record_participant_event(
            pid, event.seq, event.nonce, event.type, data, event.client_t
        )

    @app.post("/api/me/interruptions/{iid}/answer")
    def me_answer(
        iid: str,
        pid: Annotated[str, Depends(participant)],
        answer: Annotated[Answer, Depends(answer_body)],
    ) -> dict[str, Any]:
        return store.answer_interruption(
            pid, iid, answer.seq, answer.nonce, answer.text, answer.client_t
        )

    def ranking_by_agent(responses: dict[str, Any], labels: dict[str, str]) -> dict[str, Any]:
        """The participant ranks robot labels; scoring wants agents. Errors name labels only."""
        shown = ", ".join(sorted(labels))
        out: dict[str, Any] = {}
        for descriptor, ranks in responses.items():
            if descriptor not in q.DESCRIPTORS:
                raise HTTPError(422, f"ranking: unexpected item {descriptor!r}")
            if not isinstance(ranks, dict) or set(ranks) != set(labels):
                raise HTTPError(422, f"ranking: {descriptor!r} must rank exactly {shown}")
            out[descriptor] = {labels[label]: rank for label, rank in ranks.items()}
        return out

    @app.post("/api/me/questionnaires")
    def me_questionnaire(
        pid: Annotated[str, Depends(participant)],
        body: Annotated[QuestionnaireIn, Depends(questionnaire_in_body)],
    ) -> dict[str, Any]:
        responses = body.responses
        if body.instrument == "ranking":
            if body.phase is None or body.sid is not None:
                raise HTTPError(422, "ranking: give 'phase' and no 'sid'")
            phase = body.phase
            labels = phase_done(store.rows("sessions", pid), phase)
            if not labels:
                raise HTTPError(409, f"ranking: phase {phase} has not ended with all three robots")
            responses = ranking_by_agent(responses, labels)
        else:
            if body.sid is None:
                raise HTTPError(422, f"{body.instrument}: give the 'sid' of the session it rates")
            session = own_session(pid, body.sid)
            if session["ended_t"] is None:
                raise HTTPError(409, f"{body.instrument}: session {body.sid} has not ended yet")
            phase = int(session["phase"])
        scores = q.score(body.instrument, responses, AGENTS)
        return store.save_questionnaire(
            pid,
            body.seq,
            body.nonce,
            body.instrument,
            body.responses,
            scores,
            body.sid,
            phase,
            body.client_t,
        )

    @app.get("/api/me/data")
    def me_data(pid: str = Depends(participant)) -> dict[str, Any]:
        """Everything stored about the caller (blinded), and nothing about anyone else."""
        return store.participant_view(pid)

    # -- agent API -----------------------------------------------------------------------------
    @app.post("/api/sessions/{sid}/events")
    def agent_event(
        sid: str, event: Annotated[AgentEvent, Depends(agent_event_body)]
    ) -> dict[str, Any]:
        data: dict[str, Any] = {} if event.record is None else {"record": event.record}
        return store.record_agent_event(
            sid, event.seq, event.nonce, event.type, data, event.client_t
        )

    @app.post("/api/sessions/{sid}/interruptions")
    def agent_interrupt(
        sid: str, body: Annotated[InterruptionIn, Depends(interruption_in_body)]
    ) -> dict[str, Any]:
        return store.add_interruption(sid, body.seq, body.nonce, body.kind, body.text, body.skill)

    @app.get("/api/sessions/{sid}/interruptions/{iid}")
    def agent_interruption(sid: str, iid: str, request: Request) -> dict[str, Any]:
        agent_session(sid, request)
        row = store.interruption(iid)
        if row["sid"] != sid:
            raise NotFoundError(f"interruption {iid!r} is not in session {sid}")
        status = (
            "resolved"
            if row["resolved_t"]
            else "answered"
            if row["answered_t"]
            else ("shown" if row["shown_t"] else "pending")
        )
        return {"iid": iid, "status": status, "answer": row["answer"], "kind": row["kind"]}

    @app.post("/api/sessions/{sid}/interruptions/{iid}/resolve")
    def agent_resolve(
        sid: str, iid: str, body: Annotated[Resolve, Depends(resolve_body)]
    ) -> dict[str, Any]:
        return store.resolve_interruption(sid, iid, body.seq, body.nonce)

    @app.get("/api/sessions/{sid}")
    def agent_session_state(sid: str, request: Request) -> dict[str, Any]:
        session = agent_session(sid, request)
        return {k: session[k] for k in ("sid", "agent", "phase", "label", "started_t", "ended_t")}

    # -- researcher ----------------------------------------------------------------------------
    @app.get("/admin/login", response_class=HTMLResponse)
    def admin_login_page(request: Request) -> Response:
        return templates.TemplateResponse(request, "admin_login.html", {})

    def login_allowed(request: Request) -> None:
        logins.check(_client(request))
        origin = request.headers.get("origin")
        if origin is not None and origin.lower() != allowed_origin(request):
            raise HTTPError(403, f"cross-origin login from {origin} refused")

    async def login_token(request: Request, _: Annotated[None, Depends(login_allowed)]) -> str:
        form = await request.form()  # read only after the rate limit and Origin checks
        token = form.get("token")
        return token if isinstance(token, str) else ""

    @app.post("/admin/login")
    def admin_login(request: Request, token: Annotated[str, Depends(login_token)]) -> Response:
        if not hmac.compare_digest(token.encode(), researcher_token.encode()):
            logins.failed(_client(request))
            raise HTTPError(401, "researcher token wrong")
        session_id, _ = store.create_web_session("researcher", None, session_ttl_s)
        response = RedirectResponse("/admin", status_code=303)
        set_session_cookie(response, request, RESEARCHER_COOKIE, session_id)
        return response

    @app.get("/admin", response_class=HTMLResponse, dependencies=[Depends(researcher)])
    def admin(request: Request) -> Response:
        sessions = store.rows("sessions")
        events = store.rows("events")
        counts: dict[str, int] = {}
        for e in events:
            counts[e["pid"]] = counts.get(e["pid"], 0) + 1
        context = {
            "participants": store.rows("participants"),
            "sessions": sessions,
            "counts": counts,
            "agents": AGENTS,
            "n_events": len(events),
        }
        return page(request, "admin.html", context, RESEARCHER_COOKIE, "researcher")

    @app.post("/admin/participants", dependencies=[Depends(researcher)])
    def admin_new_participant() -> dict[str, Any]:
        pid, token = store.create_participant()
        join = f"/join/{token}"
        return {"pid": pid, "token": token, "join_url": f"{base_url}{join}" if base_url else join,
                **store.condition_of(pid)}  # fmt: skip

    @app.post("/admin/sessions")
    def admin_new_session(body: Annotated[SessionIn, Depends(session_in_body)]) -> dict[str, Any]:
        sid, token, agent = store.create_session(body.pid, body.agent, body.phase)
        return {"sid": sid, "agent_token": token, "agent": agent, "phase": body.phase,
                "label": store.session(sid)["label"]}  # fmt: skip

    def attachment(content: str, filename: str, media_type: str) -> Response:
        return Response(content, media_type=media_type,
                        headers={"Content-Disposition": f'attachment; filename="{filename}"'})  # fmt: skip

    @app.get("/admin/export", dependencies=[Depends(researcher)])
    def admin_export() -> Response:
        return attachment(json.dumps(store.export()), "study-export.json", "application/json")

    @app.get("/admin/export/{table}.csv", dependencies=[Depends(researcher)])
    def admin_export_csv(table: str) -> Response:
        rows = store.rows(table)
        buf = io.StringIO()
        if rows:
            writer = csv.DictWriter(buf, fieldnames=list(rows[0]), quoting=csv.QUOTE_ALL)
            writer.writeheader()
            writer.writerows({k: csv_cell(v) for k, v in r.items()} for r in rows)
        return attachment(buf.getvalue(), f"{table}.csv", "text/csv")

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> Response:
        errors = exc.errors()
        first = errors[0] if errors else {"loc": (), "msg": "invalid request"}
        where = ".".join(str(p) for p in first["loc"])
        return JSONResponse({"detail": f"{where}: {first['msg']}"}, status_code=422)

    return app
