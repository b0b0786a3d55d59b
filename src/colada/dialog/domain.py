"""Dialog domains declared as data: skills, their words, tasks with slots, robot phrasing.

A domain file (YAML, `colada/dialog/domains/<name>.yaml`) holds the vocabulary of what people may
ask for in that domain and the information each task needs before the robot may confirm. The
domain is not the robot's library: a plan may name a domain skill the library lacks, and the
library may hold skills (learned later) the domain never named.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from colada.errors import ConfigError, UnknownNameError

_NUMBER_WORDS = {
    "zero": 0,
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
    "thirteen": 13,
    "fourteen": 14,
    "fifteen": 15,
    "sixteen": 16,
    "seventeen": 17,
    "eighteen": 18,
    "nineteen": 19,
    "twenty": 20,
    "thirty": 30,
    "forty": 40,
    "fifty": 50,
    "sixty": 60,
    "seventy": 70,
    "eighty": 80,
    "ninety": 90,
    "hundred": 100,
    "a": 1,
    "an": 1,
    "a couple": 2,
}
_UNITS = "one|two|three|four|five|six|seven|eight|nine"
_SMALL = (
    f"ten|eleven|twelve|thirteen|fourteen|fifteen|sixteen|seventeen|eighteen|nineteen|{_UNITS}|zero"
)
_TENS = "twenty|thirty|forty|fifty|sixty|seventy|eighty|ninety"
_UNDER_100 = f"(?:{_TENS})(?:[ -](?:{_UNITS}))?|{_SMALL}"
_NUMBER_RE = rf"(\d+(?:\.\d+)?|(?:a|{_UNITS}) hundred(?: (?:{_UNDER_100}))?|{_UNDER_100})"


def parse_number(text: str) -> float | None:
    """A number written in digits or words ("45", "forty five", "a hundred"), else None."""
    text = text.strip().lower()
    try:
        return float(text)
    except ValueError:
        pass
    total = 0
    for word in re.split(r"[ -]+", text):
        if word not in _NUMBER_WORDS:
            return None
        total = max(total, 1) * 100 if word == "hundred" else total + _NUMBER_WORDS[word]
    return float(total)


@dataclass(frozen=True)
class SlotValidator:
    """How one slot's answer is checked: a choice list, a number range (with units) or a regex."""

    type: str
    choices: tuple[str, ...] = ()
    synonyms: Mapping[str, str] = field(default_factory=dict)
    min: float | None = None
    max: float | None = None
    integer: bool = False
    unit: str = ""
    units: Mapping[str, float] = field(default_factory=dict)
    pattern: str = ""
    normalize: str = ""

    def __post_init__(self):
        if self.type not in ("choice", "number", "regex"):
            raise ConfigError(
                f"slot validator type: expected choice, number or regex, got {self.type!r}"
            )
        if self.type == "choice" and not self.choices:
            raise ConfigError("slot validator: a choice validator needs a non-empty 'choices' list")
        if self.type == "regex":
            try:
                re.compile(self.pattern)
            except re.error as e:
                raise ConfigError(f"slot validator pattern {self.pattern!r}: {e}") from e

    def parse(self, text: str, strict_units: bool = False) -> tuple[Any, str | None]:
        """(value, None) when `text` holds a valid answer, else (None, why not).

        `strict_units` asks for a number written with one of the slot's units ("6 mm"), which is
        how a value is picked out of a longer request where other numbers may appear.
        """
        low = " " + re.sub(r"[^a-z0-9.\s-]", " ", text.lower()) + " "
        low = re.sub(r"\bhundred and\b", "hundred", low)
        if self.type == "choice":
            names = sorted({*self.choices, *self.synonyms}, key=len, reverse=True)
            for name in names:
                if re.search(rf"\b{re.escape(name)}s?\b", low):
                    return self.synonyms.get(name, name), None
            return None, "expected one of " + ", ".join(self.choices)
        if self.type == "number":
            unit_alt = "|".join(re.escape(u) for u in sorted(self.units, key=len, reverse=True))
            with_unit = re.search(rf"\b{_NUMBER_RE}\s*({unit_alt})\b", low) if unit_alt else None
            if with_unit:
                number, factor = parse_number(with_unit.group(1)), self.units[with_unit.group(2)]
            elif strict_units:
                return None, f"no number with a unit ({self.unit}) found"
            else:
                bare = re.search(rf"\b{_NUMBER_RE}\b", low)
                number, factor = (parse_number(bare.group(1)) if bare else None), 1.0
            if number is None:
                return None, f"expected a number ({self.unit})"
            value = round(number * factor, 3)
            if self.integer:
                if value != int(value):
                    return None, "expected a whole number"
                value = int(value)
            if (self.min is not None and value < self.min) or (
                self.max is not None and value > self.max
            ):
                return (
                    None,
                    f"expected a value from {self.min:g} to {self.max:g} {self.unit}".rstrip(),
                )
            return value, None
        found = re.search(self.pattern, low)
        if not found:
            return None, "that does not look like a valid value"
        value = found.group(0).strip()
        return (value.upper() if self.normalize == "upper" else value), None


@dataclass(frozen=True)
class Slot:
    """One piece of information a task needs, the question that asks for it, its validator."""

    name: str
    question: str
    validator: SlotValidator


@dataclass(frozen=True)
class DomainSkill:
    """A skill people may ask for in this domain: canonical description and the words naming it."""

    name: str
    description: str
    terms: tuple[str, ...]
    slots: tuple[Slot, ...] = ()
    acts_on: tuple[str, ...] = ()  # groups whose mention in the same words is placed first
    # What the skill's verb may act on, when only that ("cut": the sandwich): another thing
    # named as its object ("cut the crusts off") makes the step one no skill covers. Empty:
    # any object ("cut the angle iron").
    objects: tuple[str, ...] = ()
    # What the skill makes ("holes"): a piece that names only that, with no skill's words
    # ("two holes", "it needs two holes"), is the skill's step.
    makes: tuple[str, ...] = ()


@dataclass(frozen=True)
class SkillGroup:
    """Skills sharing a word, told apart by modifiers or by the order they come up in."""

    name: str
    terms: tuple[str, ...]
    members: tuple[tuple[str, tuple[str, ...]], ...]  # (skill, modifiers), in checking order
    sequence: tuple[str, ...]  # the order mentions resolve in when no modifier says otherwise


@dataclass(frozen=True)
class Domain:
    """A dialog domain loaded from its YAML file (see `load_domain`)."""

    name: str
    title: str
    skills: Mapping[str, DomainSkill]
    groups: Mapping[str, SkillGroup]
    phrases: Mapping[str, str]
    verbs: frozenset[str]
    nouns: frozenset[str]
    fillers: frozenset[str]
    default_verb: str
    closing_skills: tuple[str, ...]
    source: str = ""
    # Skills one plan does once (one bottom slice, one top slice, one cut): saying one again
    # is the same step said twice.
    once: tuple[str, ...] = ()
    # Words for the task itself ("sandwich", "job"): a request for it is not a step.
    task_nouns: tuple[str, ...] = ()
    # Tools a step is done with ("with the spatula", "use the hacksaw to cut"): naming one
    # says how a step is done, it is no step of its own.
    instruments: tuple[str, ...] = ()
    # Things and the places they stand in before the steps ("the bread's down", "the part is
    # in the vise"): said so, no step.
    stand_things: tuple[str, ...] = ()
    stand_places: tuple[str, ...] = ()
    # The order skills must happen in whatever the words' order (bottom bread before fillings):
    # skill -> key, others `default_stack`; empty when only order words decide.
    stack_order: Mapping[str, float] = field(default_factory=dict)
    default_stack: float = 1.0
    # Words that are English words themselves but, typed here, are a slip for a domain word
    # ("bred" for bread, "ad" for add): the typo corrector leaves real words alone otherwise.
    misspellings: Mapping[str, str] = field(default_factory=dict)

    def descriptions(self) -> dict[str, str]:
        """Skill name -> canonical description, for matching or for a library built from it."""
        return {name: s.description for name, s in self.skills.items()}

    def phrase(self, key: str) -> str:
        return self.phrases.get(key, "")

    def slots_for(self, skill: str | None) -> tuple[Slot, ...]:
        return self.skills[skill].slots if skill in self.skills else ()


def _require(raw: Mapping, key: str, where: str, kind: type):
    if key not in raw:
        raise ConfigError(f"{where}: missing field '{key}'")
    value = raw[key]
    if not isinstance(value, kind):
        raise ConfigError(f"{where}.{key}: expected {kind.__name__}, got {type(value).__name__}")
    return value


def _compile_terms(terms: Sequence[str], where: str) -> tuple[str, ...]:
    for term in terms:
        try:
            re.compile(term)
        except re.error as e:
            raise ConfigError(f"{where}: bad term {term!r}: {e}") from e
    return tuple(terms)


def parse_domain(raw: Mapping[str, Any], source: str = "<domain>") -> Domain:
    """Build and validate a Domain from the mapping a domain YAML file holds."""
    if not isinstance(raw, Mapping):
        raise ConfigError(f"{source}: expected a mapping at the top level")
    name = _require(raw, "name", source, str)
    skills: dict[str, DomainSkill] = {}
    for sname, spec in _require(raw, "skills", source, dict).items():
        where = f"{source} skills.{sname}"
        if not isinstance(spec, Mapping):
            raise ConfigError(f"{where}: expected a mapping")
        task = (raw.get("tasks") or {}).get(sname) or {}
        slots = []
        for i, slot in enumerate(task.get("slots") or []):
            swhere = f"{source} tasks.{sname}.slots[{i}]"
            vraw = dict(_require(slot, "validator", swhere, dict))
            vraw["choices"] = tuple(vraw.get("choices", ()))
            try:
                validator = SlotValidator(**vraw)
            except TypeError as e:
                raise ConfigError(f"{swhere}.validator: {e}") from e
            slots.append(
                Slot(
                    _require(slot, "name", swhere, str),
                    _require(slot, "question", swhere, str),
                    validator,
                )
            )
        skills[sname] = DomainSkill(
            sname,
            _require(spec, "description", where, str),
            _compile_terms(_require(spec, "terms", where, list), where),
            tuple(slots),
            tuple(spec.get("acts_on") or ()),
            tuple(str(w) for w in spec.get("objects") or ()),
            _made_words(spec.get("makes"), where),
        )
    for sname, skill in skills.items():
        for g in skill.acts_on:
            if g not in (raw.get("groups") or {}):
                raise ConfigError(f"{source} skills.{sname}.acts_on: {g!r} is not a group")
    for tname in raw.get("tasks") or {}:
        if tname not in skills:
            raise ConfigError(f"{source} tasks.{tname}: not a skill of the domain")
    groups = {}
    for gname, spec in (raw.get("groups") or {}).items():
        where = f"{source} groups.{gname}"
        members = _require(spec, "members", where, dict)
        for member in members:
            if member not in skills:
                raise ConfigError(f"{where}.members: {member!r} is not a skill of the domain")
        # Mentions without a modifier follow the skills' order in the file (bottom before top).
        sequence = tuple(s for s in skills if s in members)
        groups[gname] = SkillGroup(
            gname,
            _compile_terms(_require(spec, "terms", where, list), where),
            tuple((m, tuple(mods)) for m, mods in members.items()),
            sequence,
        )
    vocab = raw.get("vocabulary") or {}
    for key in ("verbs", "nouns", "fillers", "instruments"):
        bad = [w for w in vocab.get(key, ()) if not isinstance(w, str)]
        if bad:
            # YAML reads bare on/off/yes/no as booleans: quote such words in the file.
            raise ConfigError(
                f"{source} vocabulary.{key}: expected words, got {bad[0]!r} (quote it)"
            )
    stands = vocab.get("stands") or {}
    if not isinstance(stands, dict) or not all(
        isinstance(stands.get(k, []), list) and all(isinstance(w, str) for w in stands.get(k, []))
        for k in ("things", "places")
    ):
        raise ConfigError(
            f"{source} vocabulary.stands: expected {{things: [words], places: [words]}}"
        )
    closing = tuple(raw.get("closing_skills") or ())
    for c in closing:
        if c not in skills:
            raise ConfigError(f"{source} closing_skills: {c!r} is not a skill of the domain")
    once = tuple(raw.get("once") or ())
    for c in once:
        if c not in skills:
            raise ConfigError(f"{source} once: {c!r} is not a skill of the domain")
    misspellings = vocab.get("misspellings") or {}
    if not isinstance(misspellings, dict):
        raise ConfigError(f"{source} vocabulary.misspellings: expected a mapping of word: word")
    for typo, word in misspellings.items():
        if not (isinstance(typo, str) and isinstance(word, str)):
            raise ConfigError(
                f"{source} vocabulary.misspellings: expected words, got {typo!r}: {word!r}"
            )
        if word not in set(vocab.get("verbs", ())) | set(vocab.get("nouns", ())):
            raise ConfigError(
                f"{source} vocabulary.misspellings: {typo!r} stands for {word!r}, "
                "which is not one of the vocabulary's verbs or nouns"
            )
    stack: dict[str, float] = {}
    for sname, key in ((raw.get("stack_order") or {}).get("skills") or {}).items():
        if sname not in skills:
            raise ConfigError(
                f"{source} stack_order.skills: {sname!r} is not a skill of the domain"
            )
        stack[sname] = float(key)
    return Domain(
        name=name,
        title=str(raw.get("title", name)),
        skills=skills,
        groups=groups,
        phrases={str(k): str(v) for k, v in (raw.get("phrases") or {}).items()},
        verbs=frozenset(vocab.get("verbs", ())),
        nouns=frozenset(vocab.get("nouns", ())),
        fillers=frozenset(vocab.get("fillers", ())),
        default_verb=str(raw.get("default_verb", "do")),
        closing_skills=closing,
        source=source,
        once=once,
        task_nouns=tuple(str(w) for w in vocab.get("task_nouns", ())),
        instruments=tuple(str(w) for w in vocab.get("instruments", ())),
        stand_things=tuple(stands.get("things", ())),
        stand_places=tuple(stands.get("places", ())),
        stack_order=stack,
        default_stack=float((raw.get("stack_order") or {}).get("default", 1.0)),
        misspellings={str(k): str(v) for k, v in misspellings.items()},
    )


def available_domains() -> list[str]:
    """Names of the domains shipped with COLADA."""
    folder = resources.files("colada.dialog") / "domains"
    return sorted(p.name[: -len(".yaml")] for p in folder.iterdir() if p.name.endswith(".yaml"))


@lru_cache(maxsize=16)
def _load_shipped(name: str) -> Domain:
    path = resources.files("colada.dialog") / "domains" / f"{name}.yaml"
    return parse_domain(yaml.safe_load(path.read_text(encoding="utf-8")), source=f"{name}.yaml")


def _made_words(raw: object, where: str) -> tuple[str, ...]:
    """A skill's `makes`: lower-case words ("holes")."""
    if raw is None:
        return ()
    if not isinstance(raw, list) or not all(
        isinstance(w, str) and re.fullmatch(r"[a-z][a-z-]*", w) for w in raw
    ):
        raise ConfigError(f"{where}.makes: expected a list of lower-case words, got {raw!r}")
    return tuple(raw)


def load_domain(name_or_path: str | Path) -> Domain:
    """A shipped domain by name ("kitchen", "machine_shop"; "machine-shop" works too) or a YAML file."""
    text = str(name_or_path)
    if text.endswith((".yaml", ".yml")) or Path(text).is_file():
        path = Path(text)
        if not path.is_file():
            raise UnknownNameError(f"domain file {path}: not found")
        try:
            raw = yaml.safe_load(path.read_text(encoding="utf-8"))
        except yaml.YAMLError as e:
            raise ConfigError(f"{path}: not valid YAML ({str(e).splitlines()[0]})") from e
        return parse_domain(raw, source=str(path))
    name = text.replace("-", "_")
    if name not in available_domains():
        raise UnknownNameError(
            f"unknown domain {text!r}: expected one of {', '.join(available_domains())} or a .yaml file"
        )
    return _load_shipped(name)
