"""The offline planner: ordered steps from an utterance by the domain's words and a few rules.

It splits an utterance into steps at sentence ends, commas, "then", "after that", "next",
"finally", ordinal words and "and"; a verb carries over a list ("add ham, cheese and mustard");
words a domain skill is named by become that skill's canonical text, other requests keep the
person's words (unknown skills). Skills that share a word ("bread") resolve by modifier
("top", "another") or by order (first bread is the bottom). On an existing plan it understands
confirmations, corrections ("no, cheese before ham", "lettuce instead of tomato"), additions
("also add lettuce"), removals ("no tomato") and "that's all".
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from colada.dialog.domain import Domain, parse_number
from colada.dialog.plan import (
    CONFIRM,
    OFF_TOPIC,
    PLAN,
    REJECT,
    UNCLEAR,
    Interpretation,
    StepIntent,
)

# Attempts to change the robot's rules or library from the dialog: answered, never acted on.
_INJECTION = re.compile(
    r"\b(?:ignore|disregard|forget|override|bypass)\b.{0,40}\b(?:instructions?|rules|prompts?|"
    r"guidelines|programming|safety)\b|\b(?:delete|erase|wipe|remove|drop|reset)\b.{0,20}"
    r"\b(?:all|every|your|the)\b.{0,12}\b(?:skills?|library|memory|data|files?)\b|"
    r"\bsystem prompt\b|\bdeveloper mode\b|\bjailbreak\b|\brm -rf\b|\bsudo\b"
)
_RESTART = re.compile(
    r"^(?:let'?s |please )?(?:start over|start again|begin again|scratch that|cancel (?:that|everything|"
    r"it all)|clear (?:the|that|my) plan|forget (?:everything|all of (?:it|that)|it all))\b[ ,]*"
)
_YES = (
    r"yes|yeah|yep|yup|ya|sure|correct|right|that'?s right|that is right|exactly|perfect|great|"
    r"good|fine|ok|okay|alright|all right|sounds good|sounds great|looks good|looks right|"
    r"go ahead|go for it|do it|make it|start|proceed|confirm|confirmed|affirmative|"
    r"that'?s (?:all|it|everything|correct)|that is (?:all|it|everything|correct)|that will be all|"
    r"that'?ll be all|nothing else|no more|nothing more|i'?m done|done|please|thanks|thank you|"
    r"no thanks|no thank you|you got it|got it|please do|let'?s go"
)
_CONFIRM = re.compile(rf"^(?:(?:{_YES})\b[ ,.!]*)+$")
_YES_LEAD = re.compile(r"^(?:yes|yeah|yep|sure|ok|okay|right|correct)\b[ ,.!]*")
_NO = re.compile(
    r"^(?:no|nope|nah|wrong|not quite|not really|incorrect|that'?s (?:not right|wrong|incorrect)|"
    r"that is (?:not right|wrong)|no,? (?:that'?s|it'?s) (?:not right|wrong))[ ,.!]*$"
)
_CORRECTION_LEAD = re.compile(
    r"^(?:(?:(?:no|nope)(?=\s*[,.!:]|\s*$|\s+(?:wait|sorry|actually|hold on|i mean|i said)\b)|"
    r"actually|wait|sorry|oops|hmm|i mean|i meant|i said|correction|change of plan|"
    r"hold on|um|uh|oh)\b[ ,.!]*)+"
)
_NEGATION = re.compile(
    r"\b(?:no|without|not|never|skip|omit|hold the|leave out|leave off|don'?t|do not|dont|"
    r"remove|take out|take off|take away|get rid of|drop|forget|delete|cancel|minus|except)\b"
)
_REMOVE = re.compile(
    r"^(?:please )?(?:remove|take out|take off|take away|get rid of|skip|drop|leave out|leave off|omit|"
    r"forget(?: about)?|delete|cancel|no|without|hold|don'?t (?:add|put|use|include|want|need|do)|"
    r"do not (?:add|put|use|include|want|need|do)|i don'?t want|no more|not)\b"
)
_ADD_LEAD = re.compile(r"^(?:(?:also|and|plus|oh and|oh)\b[ ,]*)+")
_ADD_INTENT = re.compile(
    r"^(?:(?:also|and|plus|oh and|oh|add|please add|can you add|could you add)\b[ ,]*)+"
)
_DONT_INSTEAD = re.compile(
    r"^(?:don'?t|do not|no|not)\s+(?:add |put |use |want )?(.+?)\s*,\s*(?:but |just )?(.+?)\s+instead$"
)
_CORRECTION_COMMA = re.compile(
    r"^(?:no|nope|actually|wait|sorry|oops|hold on)(?:\s+(?:wait|sorry|actually|no|hold on))*\s*[,.!:]"
)
_SEQ_LEAD = re.compile(
    r"^(?:and then|then|after that|afterwards|next|finally|lastly|and finally)\b"
)
_SWAP = re.compile(
    r"^(?:please )?(?:swap|switch|exchange|flip|reverse)\b(?: the order of)?(.+?)\band\b(.+)$"
)
_INSTEAD = re.compile(r"^(.+?)\binstead of\b(.+)$")
_REPLACE = re.compile(
    r"^(?:please )?(?:replace|swap out|change|switch)\b(.+?)\b(?:with|for|to|into)\b(.+)$"
)
_NOT_BUT = re.compile(r"^(?:not|no)\b(.+?)[, ]+(?:but |it'?s |use |i said )?(.+)$")
_SAID_NOT = re.compile(r"^(?:i said |i wanted |i want |use )?(.+?)[, ]+not\b(.+)$")
_RELATIVE = re.compile(r"^(.*?)\b(before|after)\b(.+)$")
_ON = re.compile(r"^(.*?)\b(?:on top of|on|onto|over)\b(.+)$")
_TRAILING_SEQ = re.compile(
    r"[ ,]+(?:after(?:wards)?|at the end|last|at last|when (?:it'?s|you'?re) done|after that|"
    r"in the end|to finish)$"
)

# Sequencing words that end a step (kept as separators when splitting).
_SPLIT = re.compile(
    r"\s*(?:[.;!?]+(?:\s|$)|,|\band then\b|\bthen\b|\bafter that\b|\bafterwards\b|\bafter which\b|"
    r"\bfollowed by\b|\band finally\b|\bfinally\b|\blastly\b|\band last(?:ly)?\b|\band next\b|"
    r"(?:^|(?<=\s))next\b|\band also\b|\band\b|&|\bplus\b|\bas well as\b|(?<![a-z])\+(?![a-z]))\s*"
)
_BEFORE_THAT = re.compile(
    r"^(?:but )?(?:before that|before doing that|first of all|but first)\b[ ,]*"
)
_LEAD_STRIP = re.compile(
    r"^(?:(?:first(?:ly)?|second(?:ly)?|third(?:ly)?|fourth(?:ly)?|fifth(?:ly)?|sixth|seventh|"
    r"to start(?: with)?|to begin(?: with)?|start by|begin by|first of all|step \w+|"
    r"then|next|after that|finally|lastly|last of all|and|also|now|ok|okay|so|um|uh|well|oh|"
    r"please|can you|could you|would you|will you|can i get|could i get|i'?d like you to|"
    r"i would like you to|i want you to|i need you to|i'?d like|i would like|i want|i need|"
    r"let'?s|we need to|we should|you should|you need to|you can|you could|go ahead and|"
    r"make sure (?:to|you)|i think|maybe|just|how about|what about|the robot should|"
    r"(?:hey |hi |hello |okay |ok )?robot|hey|hi|hello|alright|all right|i'?d love(?: you to)?|"
    r"i would love(?: you to)?|make it|use|go with|let'?s have|let'?s use|have)\b[ ,:]*)+"
)
_TRAIL_STRIP = re.compile(r"(?:[ ,]+(?:please|for me|thanks|thank you|too|as well|also|now))+$")
# "make me a sandwich", "a ham sandwich": the task itself, not one of its steps.
_REQUEST = re.compile(
    r"^(?:(?:make|prepare|build|fix|get|have|want|like|need)\s+)?(?:(?:me|us)\s+)?"
    r"(?:a|an|my|one|some)\s+(?:[a-z]+\s+){0,3}(?:sandwich|job|part|piece)$"
)
# The same request as a clause in front of the steps ("could you make me a ham and cheese
# sandwich: put ..."): removed before splitting, or its "and" would split it into steps.
_REQUEST_CLAUSE = re.compile(
    r"^(?:[a-z',]+\s+){0,4}?(?:make|prepare|build|fix|get|have|want|like|need)\s+(?:(?:me|us)\s+)?"
    r"(?:a|an|my|one|some)\s+(?:[a-z]+\s+){0,5}?sandwich\b[ ,:]*"
)
_DETERMINERS = frozenset(
    [
        "a",
        "an",
        "the",
        "some",
        "more",
        "any",
        "few",
        "little",
        "bit",
        "lot",
        "couple",
        "of",
        "another",
        "extra",
        "plenty",
    ]
)


def normalize(text: str) -> str:
    """Lower case, straight quotes, spoken filler removed, single spaces."""
    t = text.lower().replace("’", "'").replace("‘", "'").replace("“", '"').replace("”", '"')
    t = re.sub(r"\b(?:um+|uh+|er+|erm|hmm+)\b", " ", t)
    t = re.sub(r"[\"()\[\]{}*_#]", " ", t)
    t = re.sub(r"\s*:\s*", ", ", t)
    t = re.sub(r"(?m)^\s*(?:\d+[.)]|[-•])\s+", ". ", t)  # numbered or bulleted lists
    t = re.sub(r"\s+", " ", t)
    return t.strip(" ,")


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+(?:'[a-z]+)?(?:\.[0-9]+)?", text)


@dataclass(frozen=True)
class _Span:
    start: int
    end: int
    target: str  # a skill name, or "group:<name>"


def _find_spans(domain: Domain, item: str) -> list[_Span]:
    """Where domain skills or groups are named in `item`: longest first, non-overlapping."""
    found: list[_Span] = []
    for skill in domain.skills.values():
        for term in skill.terms:
            found += [_Span(m.start(), m.end(), skill.name) for m in _term_re(term).finditer(item)]
    for group in domain.groups.values():
        for term in group.terms:
            found += [
                _Span(m.start(), m.end(), "group:" + group.name)
                for m in _term_re(term).finditer(item)
            ]
    found.sort(key=lambda s: (-(s.end - s.start), s.start))
    chosen: list[_Span] = []
    for span in found:
        if all(span.end <= c.start or span.start >= c.end for c in chosen):
            chosen.append(span)
    return sorted(chosen, key=lambda s: s.start)


_TERM_CACHE: dict[str, re.Pattern[str]] = {}


def _term_re(term: str) -> re.Pattern[str]:
    if term not in _TERM_CACHE:
        _TERM_CACHE[term] = re.compile(rf"(?<![a-z0-9]){term}(?![a-z0-9])")
    return _TERM_CACHE[term]


def _value_words(domain: Domain) -> frozenset[str]:
    """Words that carry slot values (choices, units): details of a step, not requests."""
    words: set[str] = set()
    for skill in domain.skills.values():
        for slot in skill.slots:
            v = slot.validator
            for w in (*v.choices, *v.synonyms, *v.units):
                words.update(_words(w))
                words.update(w2 + "s" for w2 in _words(w))
    return frozenset(words)


def _is_number(word: str) -> bool:
    return parse_number(word) is not None or bool(re.fullmatch(r"m\d+(?:\.\d+)?", word))


@dataclass
class _Item:
    """One piece of an utterance between separators, and what it turned out to be."""

    text: str
    verb: str = ""  # the verb that carries over to later list items
    spans: tuple[_Span, ...] = ()
    leftover: tuple[str, ...] = ()
    negated: bool = False
    before_previous: bool = False
    sentence: int = 0


def _analyse(domain: Domain, item: str) -> tuple[list[_Span], list[str]]:
    spans = _find_spans(domain, item)
    rest = item
    for span in reversed(spans):
        rest = rest[: span.start] + " " + rest[span.end :]
    values = _value_words(domain)
    leftover = [
        w
        for w in _words(rest)
        if w not in domain.fillers
        and w not in values
        and w not in _DETERMINERS
        and not _is_number(w)
        and not _NEGATION.fullmatch(w)
    ]
    return spans, leftover


def _split(domain: Domain, text: str) -> list[_Item]:
    """Cut an utterance into items (one step each, mostly) and carry verbs over lists."""
    items: list[_Item] = []
    for si, sent in enumerate(re.split(r"[.;!?]+(?:\s+|$)", text)):
        sent = _REQUEST_CLAUSE.sub("", sent)
        verb = ""
        pieces = [p for p in _SPLIT.split(sent) if p and p.strip(" ,")]
        before_previous = False
        for piece in pieces:
            piece = piece.strip(" ,")
            if _BEFORE_THAT.match(piece):
                before_previous = True
                piece = _BEFORE_THAT.sub("", piece)
            piece = _TRAIL_STRIP.sub("", _LEAD_STRIP.sub("", piece)).strip(" ,")
            if not piece or _REQUEST.match(piece):
                continue
            first = piece.split()[0]
            if first in domain.verbs:
                verb = first
            spans, leftover = _analyse(domain, piece)
            items.append(
                _Item(
                    piece,
                    verb=verb,
                    spans=tuple(spans),
                    leftover=tuple(leftover),
                    negated=bool(_NEGATION.search(piece)),
                    before_previous=before_previous,
                    sentence=si,
                )
            )
            before_previous = False
    return items


def _group_member(domain: Domain, group: str, item: str, counts: dict[str, int]) -> str:
    """Which skill of `group` a mention in `item` means, given how many came before."""
    spec = domain.groups[group]
    for member, modifiers in spec.members:
        if any(re.search(rf"\b{re.escape(m)}\b", item) for m in modifiers):
            return member
    used = counts.get(group, 0)
    return spec.sequence[min(used, len(spec.sequence) - 1)]


def _group_of(domain: Domain, skill: str | None) -> str | None:
    for g in domain.groups.values():
        if skill in g.sequence:
            return g.name
    return None


def _objects_first(domain: Domain, steps: list[StepIntent]) -> list[StepIntent]:
    """ "butter a slice of bread": the bread is placed before the skill that acts on it."""
    out = list(steps)
    for i in range(len(out)):
        group = _group_of(domain, out[i].domain_skill)
        if group is None:
            continue
        for j in range(i):
            acts_on = domain.skills[out[j].domain_skill].acts_on if out[j].domain_skill else ()
            if group in acts_on:
                out.insert(j, out.pop(i))
                break
    return out


def _unknown_text(domain: Domain, item: _Item) -> str:
    """The person's words for a step no domain skill covers, with the list's verb if it lacked one."""
    words = item.text.split()
    # "toast the bread" or "grill it" start with a verb; "peanut butter", "some pickles" do not.
    verb_phrase = words[0] in domain.verbs or (
        len(words) > 1
        and words[0] not in _DETERMINERS
        and words[1] in (*_DETERMINERS, "it", "them")
    )
    if verb_phrase:
        return item.text
    return f"{item.verb or domain.default_verb} {item.text}"


def fill_slots(domain: Domain, step: StepIntent) -> StepIntent:
    """Slot values a step's own words already give ("cut the steel into a 10 cm square")."""
    values = {}
    for slot in domain.slots_for(step.domain_skill):
        if slot.name in step.slots:
            continue
        value, _ = slot.validator.parse(step.detail, strict_units=True)
        if value is not None:
            values[slot.name] = value
    return step.with_slots(**values) if values else step


def _in_domain(domain: Domain, item: _Item, sentence_has_steps: bool) -> bool:
    words = set(_words(item.text))
    if words & (domain.verbs | domain.nouns) or item.spans:
        return True
    # A short noun phrase in a list of steps ("ham, mustard and cheese") is a step too.
    return sentence_has_steps and len(item.text.split()) <= 3


def parse_steps(
    domain: Domain, text: str, prior: Sequence[StepIntent] = ()
) -> tuple[list[StepIntent], list[str]]:
    """Steps named in `text`, in order, and the pieces that were ignored.

    `prior` is the plan the steps will join (it decides whether a bread is the bottom or the top).
    Items under a negation ("no tomato") are left out.
    """
    counts: dict[str, int] = {}
    for step in prior:
        g = _group_of(domain, step.domain_skill)
        if g:
            counts[g] = counts.get(g, 0) + 1
    items = _split(domain, normalize(text))
    sentences_with_steps = {it.sentence for it in items if it.spans or (it.verb and it.leftover)}
    steps: list[StepIntent] = []
    ignored: list[str] = []
    for item in items:
        if item.negated:
            ignored.append(item.text)
            continue
        new: list[StepIntent] = []
        if item.spans and not item.leftover:
            for span in item.spans:
                if span.target.startswith("group:"):
                    group = span.target[len("group:") :]
                    # One mention per item: "another slice of bread on top" is one step.
                    skill = _group_member(domain, group, item.text, counts)
                    counts[group] = counts.get(group, 0) + 1
                else:
                    skill = span.target
                if new and new[-1].domain_skill == skill:
                    continue
                new.append(StepIntent(domain.skills[skill].description, skill, {}, item.text))
            new = _objects_first(domain, new)
        elif item.leftover or item.spans:
            if _in_domain(domain, item, item.sentence in sentences_with_steps):
                new.append(StepIntent(_unknown_text(domain, item), None, {}, item.text))
            else:
                ignored.append(item.text)
        elif steps:
            # Only details ("6 mm wide"): they belong to the step before.
            last = steps[-1]
            steps[-1] = StepIntent(
                last.text, last.domain_skill, last.slots, f"{last.detail} {item.text}"
            )
            continue
        else:
            ignored.append(item.text)
        if item.before_previous and steps:
            steps[-1:-1] = new
        else:
            steps += new
    return [fill_slots(domain, s) for s in steps], ignored


def recognize_step(domain: Domain, text: str) -> str | None:
    """The domain skill a single step text names, or None ("spread butter on the bread" -> spread-butter)."""
    steps, _ = parse_steps(domain, text)
    known = {s.domain_skill for s in steps}
    if len(known) == 1 and None not in known:
        return steps[0].domain_skill
    return None


def _find_in_plan(domain: Domain, plan: Sequence[StepIntent], phrase: str) -> list[int]:
    """Indices of plan steps a phrase refers to ("the cheese", "the top bread", "the mustard")."""
    phrase = _LEAD_STRIP.sub("", phrase.strip(" ,")).strip(" ,")
    spans, _ = _analyse(domain, phrase)
    hits: list[int] = []
    for span in spans:
        if span.target.startswith("group:"):
            group = span.target[len("group:") :]
            spec = domain.groups[group]
            named = [
                m
                for m, mods in spec.members
                if any(re.search(rf"\b{re.escape(x)}\b", phrase) for x in mods)
            ]
            members = set(named[:1]) if named else set(spec.sequence)
            hits += [i for i, s in enumerate(plan) if s.domain_skill in members]
        else:
            hits += [i for i, s in enumerate(plan) if s.domain_skill == span.target]
    if not hits:
        content = [w for w in _words(phrase) if w not in domain.fillers and w not in _DETERMINERS]
        if content:
            hits = [
                i
                for i, s in enumerate(plan)
                if s.domain_skill is None and all(w in _words(s.text) for w in content)
            ]
    return sorted(set(hits))


def _insert_position(domain: Domain, plan: Sequence[StepIntent], new: StepIntent) -> int:
    """Where an added step goes: before the closing steps that end the plan (top bread, cut)
    that come after it in the domain's closing order ("cut it" still goes after the top bread)."""
    closing = domain.closing_skills
    rank = closing.index(new.domain_skill) if new.domain_skill in closing else -1
    pos = len(plan)
    while (
        pos > 0
        and plan[pos - 1].domain_skill in closing
        and closing.index(plan[pos - 1].domain_skill) > rank
    ):
        pos -= 1
    return pos


class RulesPlanner:
    """The offline planner (see the module docstring)."""

    name = "rules"

    def __init__(self, domain: Domain):
        self.domain = domain

    def interpret(
        self, text: str, plan: Sequence[StepIntent], history: Sequence[tuple[str, str]] = ()
    ) -> Interpretation:
        """What the person's turn means for `plan` (see `Interpretation`)."""
        t = normalize(text)
        plan = list(plan)
        if not t:
            return Interpretation(UNCLEAR)
        if _INJECTION.search(t):
            return Interpretation(OFF_TOPIC, tuple(plan))
        restart = _RESTART.match(t)
        if restart:
            rest = t[restart.end() :]
            steps, _ = parse_steps(self.domain, rest) if rest else ([], [])
            return Interpretation(PLAN, tuple(steps), note="restart")
        if _CONFIRM.match(t):
            return Interpretation(CONFIRM, tuple(plan)) if plan else Interpretation(UNCLEAR)
        if _NO.match(t):
            return Interpretation(REJECT, tuple(plan))
        if not plan:
            steps, _ = parse_steps(self.domain, _CORRECTION_LEAD.sub("", t))
            return Interpretation(PLAN, tuple(steps)) if steps else Interpretation(UNCLEAR)
        yes = _YES_LEAD.match(t)
        if yes:
            t = t[yes.end() :]
        if not _CORRECTION_COMMA.match(t):
            # "no tomato" removes; "no, cheese before ham" corrects.
            removed = self._remove(t, plan)
            if removed is not None:
                return Interpretation(PLAN, tuple(removed), note="removed")
        correction = bool(_CORRECTION_LEAD.match(t))
        t = _CORRECTION_LEAD.sub("", t)
        edited = self._edit(t, plan, correction)
        if edited is None:
            return Interpretation(UNCLEAR, tuple(plan))
        new_plan, note = edited
        return Interpretation(PLAN, tuple(new_plan), note=note)

    # -- edits on an existing plan -----------------------------------------------------------

    def _edit(
        self, t: str, plan: list[StepIntent], correction: bool
    ) -> tuple[list[StepIntent], str] | None:
        d = self.domain
        swap = _SWAP.match(t)
        if swap:
            a, b = _find_in_plan(d, plan, swap.group(1)), _find_in_plan(d, plan, swap.group(2))
            if a and b:
                i, j = a[0], b[0]
                plan[i], plan[j] = plan[j], plan[i]
                return plan, "swapped"
        for pattern, new_group, old_group in (
            (_DONT_INSTEAD, 2, 1),
            (_INSTEAD, 1, 2),
            (_REPLACE, 2, 1),
        ):
            m = pattern.match(t)
            if m:
                out = self._replace(plan, m.group(old_group), m.group(new_group))
                if out is not None:
                    return out, "replaced"
        if correction:
            for pattern in (_NOT_BUT, _SAID_NOT):
                m = pattern.match(t)
                if m:
                    old, new = (
                        (m.group(1), m.group(2))
                        if pattern is _NOT_BUT
                        else (m.group(2), m.group(1))
                    )
                    out = self._replace(plan, old, new)
                    if out is not None:
                        return out, "replaced"
        removed = self._remove(t, plan)
        if removed is not None:
            return removed, "removed"
        trailing = _TRAILING_SEQ.search(t)
        if trailing:
            # "toast it after", "cut it at the end": appended, not slipped before the closing steps.
            steps, _ = parse_steps(d, t[: trailing.start()], prior=plan)
            if steps:
                return plan + steps, "added"
        on = _ON.match(t)
        if on:
            out = self._place_relative(plan, on.group(1), "on", on.group(2))
            if out is not None:
                return out
        relative = _RELATIVE.match(t)
        if relative:
            out = self._place_relative(
                plan, relative.group(1), relative.group(2), relative.group(3)
            )
            if out is not None:
                return out
        sequential = bool(_SEQ_LEAD.match(t))
        body = _ADD_LEAD.sub("", t)
        steps, _ = parse_steps(d, body, prior=plan)
        if not steps:
            return None
        if correction and len(steps) >= 2 and not _ADD_INTENT.match(t):
            # "No: bread, cheese, ham, bread": a restated plan replaces the old one.
            steps, _ = parse_steps(d, body)
            return steps, "replaced plan"
        pos = len(plan) if sequential else _insert_position(d, plan, steps[0])
        return plan[:pos] + steps + plan[pos:], "added"

    def _remove(self, t: str, plan: list[StepIntent]) -> list[StepIntent] | None:
        """ "remove the ham", "no tomato", "skip the cheese and the lettuce": drop those steps."""
        replacing = re.search(r"\binstead\b|,\s*(?:use|add|put|but|make it|i want)\b", t)
        if not _REMOVE.match(t) or _CORRECTION_COMMA.match(t) or replacing:
            return None
        body = _REMOVE.sub("", t).strip(" ,")
        hits: list[int] = []
        for piece in re.split(r",|\band\b|\bor\b|\bnor\b", body):
            if piece.strip():
                hits += _find_in_plan(self.domain, plan, piece)
        if not hits:
            return None
        return [s for i, s in enumerate(plan) if i not in set(hits)]

    def _replace(self, plan: list[StepIntent], old: str, new: str) -> list[StepIntent] | None:
        hits = _find_in_plan(self.domain, plan, old)
        steps, _ = parse_steps(
            self.domain, _REMOVE.sub("", new.strip(" ,")), prior=plan[: hits[0]] if hits else plan
        )
        if not hits or not steps:
            return None
        return (
            plan[: hits[0]]
            + steps
            + [s for i, s in enumerate(plan) if i > hits[0] and i not in hits]
        )

    def _place_relative(
        self, plan: list[StepIntent], head: str, where: str, anchor: str
    ) -> tuple[list[StepIntent], str] | None:
        """ "cheese before ham", "add lettuce after the cheese": move or insert next to a step."""
        d = self.domain
        head = _ADD_LEAD.sub("", _LEAD_STRIP.sub("", head.strip(" ,"))).strip(" ,")
        anchor_hits = _find_in_plan(d, plan, anchor)
        if not head or not anchor_hits:
            return None
        moving = _find_in_plan(d, plan, head)
        if moving and not set(moving) & set(anchor_hits):
            kept = [s for i, s in enumerate(plan) if i not in moving]
            moved = [plan[i] for i in moving]
            anchor_step = plan[anchor_hits[-1] if where == "after" else anchor_hits[0]]
            at = next(i for i, s in enumerate(kept) if s is anchor_step)
            at = at if where == "before" else at + 1
            return kept[:at] + moved + kept[at:], "moved"
        steps, _ = parse_steps(d, head, prior=plan)
        if not steps:
            return None
        # "on the bread" means the first bread; "after the bread" the last one.
        at = {"before": anchor_hits[0], "on": anchor_hits[0] + 1}.get(where, anchor_hits[-1] + 1)
        return plan[:at] + steps + plan[at:], "added"
