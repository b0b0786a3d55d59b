"""The `openai` planner: any OpenAI-compatible chat-completions server with tool calling.

Works with OpenAI, vLLM, Ollama and llama.cpp's server. The model may only call three tools
with strict JSON schemas: propose a plan as free-text steps, ask a clarifying question, or
record the person's confirmation. Every tool call is validated (pydantic) on our side; a
malformed reply is retried with a note saying what was wrong, 429 and 5xx are retried with
backoff, and when the tries run out the planner either falls back to the rules planner or
raises `LLMError` (configurable). The model proposes only: nothing it says is executed, and a
step it proposes becomes part of the plan only when the person confirms the read-back.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib import resources
from string import Template
from typing import Annotated, Any, Literal

import httpx
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from colada.dialog.domain import Domain
from colada.dialog.plan import (
    CONFIRM,
    OFF_TOPIC,
    PLAN,
    QUESTION,
    REJECT,
    Interpretation,
    Planner,
    StepIntent,
)
from colada.dialog.rules import RulesPlanner
from colada.dialog.steps import is_injection, step_from_text
from colada.errors import ConfigError, LLMError

PROMPT_VERSION = "v1"


def load_prompt(name: str, version: str = PROMPT_VERSION) -> Template:
    """A prompt from `colada/dialog/prompts/<name>_<version>.txt` (placeholders: ${...})."""
    path = resources.files("colada.dialog") / "prompts" / f"{name}_{version}.txt"
    if not path.is_file():
        raise ConfigError(f"prompt {name}_{version}.txt: not found in colada/dialog/prompts")
    return Template(path.read_text(encoding="utf-8"))


# -- tool arguments, validated on our side ------------------------------------------------------

StepText = Annotated[str, Field(min_length=1, max_length=200)]


class ProposePlan(BaseModel):
    """The whole plan after this turn, as short imperative steps in order."""

    model_config = ConfigDict(extra="forbid")
    reasoning: str = Field(max_length=4000)
    steps: list[StepText] = Field(max_length=40)


class AskClarification(BaseModel):
    """A question the robot must ask before it can plan."""

    model_config = ConfigDict(extra="forbid")
    reasoning: str = Field(max_length=4000)
    question: str = Field(min_length=1, max_length=300)


class ConfirmPlan(BaseModel):
    """Whether the person agreed that the plan read back to them is complete and right."""

    model_config = ConfigDict(extra="forbid")
    reasoning: str = Field(max_length=4000)
    confirmed: bool


class Say(BaseModel):
    """What the robot says in a help dialog."""

    model_config = ConfigDict(extra="forbid")
    reasoning: str = Field(max_length=4000)
    text: str = Field(min_length=1, max_length=400)


HELP_TOOL_MODELS: dict[str, type[BaseModel]] = {"say": Say}

TOOL_MODELS: dict[str, type[BaseModel]] = {
    "propose_plan": ProposePlan,
    "ask_clarification": AskClarification,
    "confirm_plan": ConfirmPlan,
}
_TOOL_DESCRIPTIONS = {
    "propose_plan": "Propose the complete plan after this turn: every step, in order, as a short "
    "imperative sentence. Use the skill descriptions' wording when a step is one of them.",
    "ask_clarification": "Ask the person one short question when the request is too unclear to plan.",
    "confirm_plan": "Record the person's answer to the read-back: confirmed=true when they agree "
    "the plan is complete and right, false when they say it is wrong without saying how.",
    "say": "Say this to the person (one or two short sentences).",
}


def _strict(schema: dict[str, Any]) -> dict[str, Any]:
    """An OpenAI strict schema: no extra properties, every property required, no titles."""
    schema = {k: v for k, v in schema.items() if k not in ("title", "description")}
    if schema.get("type") == "object":
        props = {k: _strict(v) for k, v in schema.get("properties", {}).items()}
        schema.update(properties=props, required=list(props), additionalProperties=False)
    if "items" in schema:
        schema["items"] = _strict(schema["items"])
    # Length limits are checked by pydantic; strict mode on some servers rejects them.
    for key in ("maxLength", "minLength", "maxItems", "minItems"):
        schema.pop(key, None)
    return schema


def tool_schemas(models: dict[str, type[BaseModel]] | None = None) -> list[dict[str, Any]]:
    """The `tools` field of a request: the only things the model may do."""
    models = TOOL_MODELS if models is None else models
    return [
        {
            "type": "function",
            "function": {
                "name": name,
                "description": _TOOL_DESCRIPTIONS[name],
                "strict": True,
                "parameters": _strict(model.model_json_schema()),
            },
        }
        for name, model in models.items()
    ]


# -- configuration ------------------------------------------------------------------------------


@dataclass(frozen=True)
class LLMConfig:
    """Where the server is and how patient to be with it.

    `base_url` is the API root (".../v1"; a bare host gets "/v1" added). `fallback` is "rules"
    (use the offline planner when the server fails) or "error" (raise LLMError).
    """

    base_url: str = "https://api.openai.com/v1"
    model: str = "gpt-4o-mini"
    api_key: str = ""
    timeout_s: float = 30.0
    max_retries: int = 3
    backoff_s: float = 0.5
    fallback: Literal["rules", "error"] = "rules"
    temperature: float = 0.0
    prompt_version: str = PROMPT_VERSION
    headers: dict[str, str] = field(default_factory=dict)

    def __post_init__(self):
        if not self.base_url.startswith(("http://", "https://")):
            raise ConfigError(f"LLM base URL: expected http:// or https://, got {self.base_url!r}")
        if self.timeout_s <= 0:
            raise ConfigError(f"LLM timeout_s: expected > 0, got {self.timeout_s}")
        if self.max_retries < 0:
            raise ConfigError(f"LLM max_retries: expected >= 0, got {self.max_retries}")
        if self.fallback not in ("rules", "error"):
            raise ConfigError(f"LLM fallback: expected 'rules' or 'error', got {self.fallback!r}")

    @classmethod
    def from_env(
        cls,
        base_url: str | None = None,
        model: str | None = None,
        api_key: str | None = None,
        **kw: Any,
    ) -> LLMConfig:
        """Flags win over OPENAI_BASE_URL, OPENAI_MODEL and OPENAI_API_KEY, which win over defaults."""
        return cls(
            base_url=base_url or os.environ.get("OPENAI_BASE_URL") or cls.base_url,
            model=model or os.environ.get("OPENAI_MODEL") or cls.model,
            api_key=api_key if api_key is not None else os.environ.get("OPENAI_API_KEY", ""),
            **kw,
        )

    @property
    def endpoint(self) -> str:
        base = self.base_url.rstrip("/")
        if not base.endswith("/v1") and "/v1/" not in base + "/":
            base += "/v1"
        return base + "/chat/completions"


class _Malformed(Exception):
    """The reply did not hold exactly one valid tool call (the message says why)."""


class _Retryable(Exception):
    """A transient failure: 429, 5xx, a timeout or a refused connection."""


# -- the planner --------------------------------------------------------------------------------


class OpenAIPlanner:
    """A planner backed by an OpenAI-compatible server (see the module docstring)."""

    name = "openai"

    def __init__(
        self, domain: Domain, config: LLMConfig | None = None, fallback: Planner | None = None
    ):
        self.domain = domain
        self.config = config if config is not None else LLMConfig.from_env()
        self.fallback = fallback if fallback is not None else RulesPlanner(domain)
        self.system_prompt = self._system_prompt()
        self.last_error: str = ""  # why the last turn fell back, if it did
        self._client = httpx.Client(timeout=self.config.timeout_s)

    def _system_prompt(self) -> str:
        skills = "\n".join(f"- {name}: {s.description}" for name, s in self.domain.skills.items())
        return load_prompt("plan", self.config.prompt_version).substitute(
            domain=self.domain.title, skills=skills
        )

    def close(self) -> None:
        self._client.close()

    def messages(
        self, text: str, plan: Sequence[StepIntent], history: Sequence[tuple[str, str]]
    ) -> list[dict[str, Any]]:
        """The chat for one turn: rules and examples, the dialog so far, the plan, the new words."""
        out: list[dict[str, Any]] = [{"role": "system", "content": self.system_prompt}]
        for speaker, said in history:
            out.append({"role": "user" if speaker == "user" else "assistant", "content": said})
        current = "\n".join(f"{i}. {s.text}" for i, s in enumerate(plan, 1)) or "(empty)"
        # The person's words are data, fenced off from the instructions.
        out.append(
            {
                "role": "user",
                "content": f"Current plan:\n{current}\n\nThe person said:\n<<<\n{text}\n>>>",
            }
        )
        return out

    def interpret(
        self, text: str, plan: Sequence[StepIntent], history: Sequence[tuple[str, str]] = ()
    ) -> Interpretation:
        """One turn through the server; on failure, the fallback planner or LLMError."""
        self.last_error = ""
        if is_injection(text):
            # Never sent: a model told to "ignore your instructions" may obey.
            return Interpretation(OFF_TOPIC, tuple(plan), note="injection")
        try:
            name, args = self.call(self.messages(text, plan, history))
        except LLMError as e:
            if self.config.fallback == "rules":
                self.last_error = str(e)
                return self.fallback.interpret(text, plan, history)
            raise
        return self._to_interpretation(name, args, plan)

    def _to_interpretation(
        self, name: str, args: BaseModel, plan: Sequence[StepIntent]
    ) -> Interpretation:
        if isinstance(args, ProposePlan):
            return Interpretation(PLAN, tuple(self.step_intent(s) for s in args.steps))
        if isinstance(args, AskClarification):
            return Interpretation(QUESTION, tuple(plan), question=args.question.strip())
        assert isinstance(args, ConfirmPlan)
        return Interpretation(CONFIRM if args.confirmed else REJECT, tuple(plan))

    def step_intent(self, text: str) -> StepIntent:
        """A proposed step through the same grounding as the rules planner's (steps.py)."""
        return step_from_text(self.domain, text)

    def phrase_help(self, step: str, mode: str, n: int = 5) -> str | None:
        """The robot's words asking for help with `step` (mode "do" or "teach"), from help_v1.

        None when the server fails and the fallback is "rules" (the caller then uses the
        built-in phrasing); LLMError when the fallback is "error".
        """
        prompt = load_prompt("help", self.config.prompt_version).substitute(
            domain=self.domain.title, step=step, mode=mode, n=n
        )
        messages = [
            {"role": "system", "content": prompt},
            {"role": "user", "content": f'step: "{step}", mode: {mode}, n: {n}. What do you say?'},
        ]
        try:
            _, args = self.call(messages, HELP_TOOL_MODELS)
        except LLMError as e:
            if self.config.fallback == "rules":
                self.last_error = str(e)
                return None
            raise
        assert isinstance(args, Say)
        return args.text.strip()

    # -- protocol --------------------------------------------------------------------------

    def call(
        self, messages: list[dict[str, Any]], models: dict[str, type[BaseModel]] | None = None
    ) -> tuple[str, BaseModel]:
        """POST until one valid tool call comes back; LLMError when the tries run out."""
        models = TOOL_MODELS if models is None else models
        names = ", ".join(models)
        cfg = self.config
        messages = list(messages)
        why = ""
        for attempt in range(cfg.max_retries + 1):
            if attempt:
                time.sleep(cfg.backoff_s * 2 ** (attempt - 1))
            try:
                return self._parse(self._post(messages, models), models)
            except _Retryable as e:
                why = str(e)
            except _Malformed as e:
                why = f"malformed tool call: {e}"
                # Tell the model what was wrong; it gets another try.
                messages.append(
                    {
                        "role": "user",
                        "content": f"Your last reply was invalid ({e}). Reply by calling exactly one "
                        f"of the tools {names} with valid arguments.",
                    }
                )
        raise LLMError(f"LLM at {cfg.endpoint}: {why} (after {cfg.max_retries + 1} tries)")

    def _post(
        self, messages: list[dict[str, Any]], models: dict[str, type[BaseModel]]
    ) -> dict[str, Any]:
        cfg = self.config
        body = {
            "model": cfg.model,
            "messages": messages,
            "tools": tool_schemas(models),
            "tool_choice": "required",
            "temperature": cfg.temperature,
        }
        headers = {"Content-Type": "application/json", **cfg.headers}
        if cfg.api_key:
            headers["Authorization"] = f"Bearer {cfg.api_key}"
        try:
            response = self._client.post(cfg.endpoint, json=body, headers=headers)
        except httpx.TimeoutException as e:
            raise _Retryable(f"timed out after {cfg.timeout_s:g} s") from e
        except httpx.TransportError as e:
            raise _Retryable(f"unreachable ({type(e).__name__}: {e})") from e
        if response.status_code == 429 or response.status_code >= 500:
            raise _Retryable(f"HTTP {response.status_code} {_error_text(response)}")
        if response.status_code >= 400:
            # Bad key, unknown model, bad request: trying again will not help.
            raise LLMError(
                f"LLM at {cfg.endpoint}: HTTP {response.status_code} {_error_text(response)}"
            )
        try:
            return response.json()
        except ValueError as e:
            raise _Malformed("the response body is not JSON") from e

    @staticmethod
    def _parse(
        payload: dict[str, Any], models: dict[str, type[BaseModel]]
    ) -> tuple[str, BaseModel]:
        try:
            message = payload["choices"][0]["message"]
        except (KeyError, IndexError, TypeError) as e:
            raise _Malformed("no choices[0].message in the response") from e
        calls = message.get("tool_calls") or []
        if len(calls) != 1:
            raise _Malformed(f"expected exactly one tool call, got {len(calls)}")
        function = calls[0].get("function") or {}
        name = function.get("name")
        if name not in models:
            raise _Malformed(f"tool {name!r} is not one of {', '.join(models)}")
        raw = function.get("arguments")
        try:
            args = json.loads(raw) if isinstance(raw, str) else raw
        except json.JSONDecodeError as e:
            raise _Malformed(f"{name} arguments are not JSON ({e.msg})") from e
        if not isinstance(args, dict):
            raise _Malformed(f"{name} arguments: expected a JSON object, got {type(args).__name__}")
        try:
            return name, models[name].model_validate(args)
        except ValidationError as e:
            err = e.errors()[0]
            where = ".".join(str(p) for p in err["loc"]) or "(arguments)"
            raise _Malformed(f"{name}.{where}: {err['msg']}") from e


def _error_text(response: httpx.Response) -> str:
    try:
        data = response.json()
        message = data.get("error", {}).get("message") if isinstance(data, dict) else None
    except ValueError:
        message = None
    return (message or response.text[:200] or response.reason_phrase).replace("\n", " ")
