"""Request bodies of the study app's JSON API (pydantic; malformed bodies answer 422)."""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from colada.study.store import AGENTS, INTERRUPTION_KINDS

Nonce = Field(min_length=8, max_length=64, pattern=r"^[A-Za-z0-9_-]+$")
Seq = Field(ge=1, le=2**53)

PARTICIPANT_EVENT_TYPES = (
    "load",
    "focus",
    "blur",
    "visible",
    "hidden",
    "prompt_shown",
    "email_sent",
    "pause",
    "resume",
    "break_start",
    "break_end",
    "finish",
    "interruption_shown",
)
AGENT_EVENT_TYPES = ("start", "task_start", "end")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _Sequenced(_Strict):
    """Every write carries a per-stream sequence number and a one-time nonce (replay check)."""

    seq: int = Seq
    nonce: str = Nonce
    client_t: float | None = Field(default=None, ge=0)

    @field_validator("client_t")
    @classmethod
    def _finite(cls, v: float | None) -> float | None:
        if v is not None and not math.isfinite(v):
            raise ValueError("client_t must be finite")
        return v


class ParticipantEvent(_Sequenced):
    """An event from the participant's page; `client_t` is the page's performance.now() in ms."""

    type: Literal[PARTICIPANT_EVENT_TYPES]  # type: ignore[valid-type]
    data: dict[str, Any] = Field(default_factory=dict)

    @field_validator("data")
    @classmethod
    def _small(cls, v: dict[str, Any]) -> dict[str, Any]:
        if len(v) > 16:
            raise ValueError("data has more than 16 keys")
        return v


class EmailSent(_Strict):
    """`data` of an `email_sent` event."""

    prompt_id: str = Field(min_length=1, max_length=64)
    subject: str = Field(max_length=500)
    body: str = Field(max_length=20_000)


class InterruptionShown(_Strict):
    iid: str = Field(min_length=1, max_length=64)


class Answer(_Sequenced):
    """The participant's answer to a robot's request."""

    text: str = Field(min_length=1, max_length=2_000)


class QuestionnaireIn(_Sequenced):
    """One filled instrument: per session (`sid`) or, for the ranking, per `phase`."""

    instrument: Literal["nasa_tlx", "sus", "godspeed", "ranking"]
    sid: str | None = Field(default=None, max_length=64)
    phase: int | None = Field(default=None, ge=1, le=2)
    responses: dict[str, Any]


class AgentEvent(_Sequenced):
    """A lifecycle event from a running agent; `end` may carry its session record."""

    type: Literal[AGENT_EVENT_TYPES]  # type: ignore[valid-type]
    record: dict[str, Any] | None = None


class InterruptionIn(_Sequenced):
    """A robot's request for help."""

    kind: Literal[INTERRUPTION_KINDS]  # type: ignore[valid-type]
    text: str = Field(min_length=1, max_length=2_000)
    skill: str | None = Field(default=None, max_length=200)


class Resolve(_Sequenced):
    """The robot has the help it asked for."""


class SessionIn(_Strict):
    """A researcher registers one agent run for a participant.

    `agent` left out: the next one of the participant's counterbalanced order. The label the
    participant sees comes from their condition, never from the request.
    """

    pid: str = Field(min_length=1, max_length=64)
    agent: Literal[AGENTS] | None = None  # type: ignore[valid-type]
    phase: int = Field(ge=1, le=2)
