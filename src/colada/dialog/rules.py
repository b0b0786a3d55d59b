"""The offline rules planner: what a turn does to the plan, by a few rules.

Steps come from the shared step parser (steps.py). On an existing plan the rules planner
understands confirmations, corrections ("no, cheese before ham", "lettuce instead of tomato"),
additions ("also add lettuce"), removals ("no tomato"), restarts and "that's all"; attempts to
change its rules or the robot's library are answered, never acted on.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from colada.dialog.domain import Domain
from colada.dialog.plan import (
    CONFIRM,
    OFF_TOPIC,
    PLAN,
    REJECT,
    UNCLEAR,
    Interpretation,
    StepIntent,
)
from colada.dialog.steps import (
    DETERMINERS,
    LEAD_STRIP,
    analyse,
    is_injection,
    normalize,
    parse_steps,
    words,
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


def _find_in_plan(domain: Domain, plan: Sequence[StepIntent], phrase: str) -> list[int]:
    """Indices of plan steps a phrase refers to ("the cheese", "the top bread", "the mustard")."""
    phrase = LEAD_STRIP.sub("", phrase.strip(" ,")).strip(" ,")
    spans, _ = analyse(domain, phrase)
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
        content = [w for w in words(phrase) if w not in domain.fillers and w not in DETERMINERS]
        if content:
            hits = [
                i
                for i, s in enumerate(plan)
                if s.domain_skill is None and all(w in words(s.text) for w in content)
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
        if is_injection(t):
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
        head = _ADD_LEAD.sub("", LEAD_STRIP.sub("", head.strip(" ,"))).strip(" ,")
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
