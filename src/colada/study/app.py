"""The distraction-task web app (FastAPI, server-rendered pages, a little plain JavaScript).

Three kinds of caller, three kinds of token:
- participant: opens `/join/<token>` once (sets an HttpOnly cookie) or sends `Authorization:
  Bearer <token>`; sees the email task, the robot's requests and their own questionnaires
  under `/api/me/...`, nothing of anyone else's;
- agent: one token per session, returned when the researcher registers the session; posts
  lifecycle events and interruptions to `/api/sessions/<sid>/...` and reads the answers;
- researcher: the token given to `create_app`; `/admin` pages and data export answer 401
  without it.
"""

from __future__ import annotations

import csv
import hmac
import io
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from fastapi import Depends, FastAPI, Form, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, RedirectResponse, Response
from fastapi.staticfiles import StaticFiles
from fastapi.templating import Jinja2Templates
from pydantic import ValidationError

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
PARTICIPANT_COOKIE = "colada_participant"
RESEARCHER_COOKIE = "colada_researcher"
SESSION_INSTRUMENTS = ("nasa_tlx", "sus", "godspeed")
MAX_BODY_BYTES = 1 << 20  # an agent's session record with its transcript fits easily


class HTTPError(Exception):
    """Raised inside handlers; turned into a JSON (or small HTML) error response."""

    def __init__(self, status: int, detail: str):
        super().__init__(detail)
        self.status, self.detail = status, detail


def _bearer(request: Request) -> str | None:
    header = request.headers.get("authorization", "")
    if header.lower().startswith("bearer "):
        return header[7:].strip() or None
    return None


def create_app(
    store: EventStore,
    researcher_token: str,
    ranking_phases: Sequence[int] = (2,),
    poll_ms: int = 1000,
) -> FastAPI:
    """Build the app over `store`. `ranking_phases`: phases that end with the comparative ranking."""
    if len(researcher_token) < 16:
        raise StudyError("researcher token: expected at least 16 characters")
    app = FastAPI(title="COLADA study", docs_url=None, redoc_url=None, openapi_url=None)
    templates = Jinja2Templates(directory=str(HERE / "templates"))
    app.mount("/static", StaticFiles(directory=str(HERE / "static")), name="static")
    app.state.store = store

    @app.middleware("http")
    async def _limit_body(request: Request, call_next: Any) -> Response:
        # Bodies here are small JSON; refuse anything large before it is read into memory.
        length = request.headers.get("content-length")
        if length is not None and (not length.isdigit() or int(length) > MAX_BODY_BYTES):
            return JSONResponse({"detail": f"body over {MAX_BODY_BYTES} bytes"}, status_code=413)
        return await call_next(request)

    # -- errors --------------------------------------------------------------------------------
    @app.exception_handler(HTTPError)
    async def _http_error(request: Request, exc: HTTPError) -> Response:
        if request.url.path.startswith("/api/") or exc.status != 401:
            return JSONResponse({"detail": exc.detail}, status_code=exc.status)
        return HTMLResponse(f"<h1>401</h1><p>{exc.detail}</p>", status_code=401)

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

    def _invalid(exc: ValidationError) -> HTTPError:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        return HTTPError(422, f"data.{where}: {first['msg']}")

    # -- who is calling ------------------------------------------------------------------------
    def participant(request: Request) -> str:
        token = _bearer(request) or request.cookies.get(PARTICIPANT_COOKIE)
        pid = store.participant_for_token(token) if token else None
        if pid is None:
            raise HTTPError(401, "participant token missing or unknown; open your join link")
        return pid

    def researcher(request: Request) -> None:
        token = _bearer(request) or request.cookies.get(RESEARCHER_COOKIE) or ""
        if not hmac.compare_digest(token.encode(), researcher_token.encode()):
            raise HTTPError(401, "researcher token missing or wrong")

    def agent_session(sid: str, request: Request) -> dict[str, Any]:
        token = _bearer(request)
        session = store.session_for_token(sid, token) if token else None
        if session is None:
            raise HTTPError(401, f"agent token missing or not the token of session {sid}")
        return session

    def own_session(pid: str, sid: str) -> dict[str, Any]:
        session = store.session(sid)
        if session["pid"] != pid:
            # Same answer as a missing session: a participant learns nothing about others'.
            raise NotFoundError(f"session {sid!r} does not exist")
        return session

    # -- participant pages ---------------------------------------------------------------------
    @app.get("/", response_class=HTMLResponse)
    def landing(request: Request) -> Response:
        return templates.TemplateResponse(request, "landing.html", {})

    @app.get("/join/{token}")
    def join(token: str) -> Response:
        if store.participant_for_token(token) is None:
            raise HTTPError(401, "this join link is not valid")
        response = RedirectResponse("/task", status_code=303)
        response.set_cookie(PARTICIPANT_COOKIE, token, httponly=True, samesite="strict")
        return response

    @app.get("/task", response_class=HTMLResponse)
    def task(request: Request, pid: str = Depends(participant)) -> Response:
        return templates.TemplateResponse(request, "task.html", {"pid": pid, "poll_ms": poll_ms})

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
            "session": session,
            "instrument": instrument,
            "next_url": f"/questionnaire/{sid}?instrument={following}" if following else "/task",
            "tlx": q.TLX_SCALES,
            "tlx_pairs": q.TLX_PAIRS,
            "tlx_names": {k: name for k, name, _ in q.TLX_SCALES},
            "sus": q.SUS_ITEMS,
            "godspeed": q.GODSPEED,
        }
        return templates.TemplateResponse(request, "questionnaire.html", context)

    @app.get("/ranking/{phase}", response_class=HTMLResponse)
    def ranking_page(request: Request, phase: int, pid: str = Depends(participant)) -> Response:
        sessions = [s for s in store.rows("sessions", pid) if s["phase"] == phase]
        if not sessions:
            raise HTTPError(404, f"no phase-{phase} sessions")
        context = {
            "phase": phase,
            "sessions": sorted(sessions, key=lambda s: s["label"]),
            "positive": q.POSITIVE_DESCRIPTORS,
            "negative": q.NEGATIVE_DESCRIPTORS,
        }
        return templates.TemplateResponse(request, "ranking.html", context)

    # -- participant API -----------------------------------------------------------------------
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
            if (f"phase{p}", "ranking") not in done
            and {s["agent"] for s in sessions if s["phase"] == p and s["ended_t"] is not None}
            == set(AGENTS)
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
    def me_event(event: ParticipantEvent, pid: str = Depends(participant)) -> dict[str, Any]:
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
    def me_answer(iid: str, answer: Answer, pid: str = Depends(participant)) -> dict[str, Any]:
        return store.answer_interruption(
            pid, iid, answer.seq, answer.nonce, answer.text, answer.client_t
        )

    @app.post("/api/me/questionnaires")
    def me_questionnaire(body: QuestionnaireIn, pid: str = Depends(participant)) -> dict[str, Any]:
        if body.instrument == "ranking":
            if body.phase is None or body.sid is not None:
                raise HTTPError(422, "ranking: give 'phase' and no 'sid'")
            phase = body.phase
            ended = {
                s["agent"]
                for s in store.rows("sessions", pid)
                if s["phase"] == phase and s["ended_t"] is not None
            }
            if ended != set(AGENTS):
                raise HTTPError(409, f"ranking: phase {phase} has not ended for all three agents")
        else:
            if body.sid is None:
                raise HTTPError(422, f"{body.instrument}: give the 'sid' of the session it rates")
            session = own_session(pid, body.sid)
            if session["ended_t"] is None:
                raise HTTPError(409, f"{body.instrument}: session {body.sid} has not ended yet")
            phase = int(session["phase"])
        scores = q.score(body.instrument, body.responses, AGENTS)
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
        """Everything stored about the caller, and nothing about anyone else."""
        return store.export(pid)

    # -- agent API -----------------------------------------------------------------------------
    @app.post("/api/sessions/{sid}/events")
    def agent_event(sid: str, event: AgentEvent, request: Request) -> dict[str, Any]:
        agent_session(sid, request)
        data: dict[str, Any] = {} if event.record is None else {"record": event.record}
        return store.record_agent_event(
            sid, event.seq, event.nonce, event.type, data, event.client_t
        )

    @app.post("/api/sessions/{sid}/interruptions")
    def agent_interrupt(sid: str, body: InterruptionIn, request: Request) -> dict[str, Any]:
        agent_session(sid, request)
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
    def agent_resolve(sid: str, iid: str, body: Resolve, request: Request) -> dict[str, Any]:
        agent_session(sid, request)
        return store.resolve_interruption(sid, iid, body.seq, body.nonce)

    @app.get("/api/sessions/{sid}")
    def agent_session_state(sid: str, request: Request) -> dict[str, Any]:
        session = agent_session(sid, request)
        return {k: session[k] for k in ("sid", "agent", "phase", "label", "started_t", "ended_t")}

    # -- researcher ----------------------------------------------------------------------------
    @app.get("/admin/login", response_class=HTMLResponse)
    def admin_login_page(request: Request) -> Response:
        return templates.TemplateResponse(request, "admin_login.html", {})

    @app.post("/admin/login")
    def admin_login(token: str = Form(...)) -> Response:
        if not hmac.compare_digest(token.encode(), researcher_token.encode()):
            raise HTTPError(401, "researcher token wrong")
        response = RedirectResponse("/admin", status_code=303)
        response.set_cookie(RESEARCHER_COOKIE, token, httponly=True, samesite="strict")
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
        return templates.TemplateResponse(request, "admin.html", context)

    @app.post("/admin/participants", dependencies=[Depends(researcher)])
    def admin_new_participant(request: Request) -> dict[str, str]:
        pid, token = store.create_participant()
        return {"pid": pid, "token": token, "join_url": str(request.url_for("join", token=token))}

    @app.post("/admin/sessions", dependencies=[Depends(researcher)])
    def admin_new_session(body: SessionIn) -> dict[str, Any]:
        sid, token = store.create_session(body.pid, body.agent, body.phase, body.label)
        return {"sid": sid, "agent_token": token, "agent": body.agent, "phase": body.phase}

    @app.get("/admin/export", dependencies=[Depends(researcher)])
    def admin_export() -> dict[str, Any]:
        return store.export()

    @app.get("/admin/export/{table}.csv", dependencies=[Depends(researcher)])
    def admin_export_csv(table: str) -> Response:
        rows = store.rows(table)
        buf = io.StringIO()
        if rows:
            writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        return Response(buf.getvalue(), media_type="text/csv")

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> Response:
        errors = exc.errors()
        first = errors[0] if errors else {"loc": (), "msg": "invalid request"}
        where = ".".join(str(p) for p in first["loc"])
        return JSONResponse({"detail": f"{where}: {first['msg']}"}, status_code=422)

    return app
