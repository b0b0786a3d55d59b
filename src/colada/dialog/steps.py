"""Steps from an utterance, shared by both planners: clauses, their order, their skills.

An utterance is cut into clauses at sentence ends, commas, "then", "and", ordinal words and
temporal subordinate clauses (the parser in clauses.py finds "after you place it"). Every
action clause is a step: words a domain skill is named by make it that skill's canonical text,
any other action keeps the person's words (an unknown step, never dropped: "drizzle some honey
on it" starts with a verb, so it is a step though no domain word names it). What is not a step:
the request for the task itself ("I'd like a ham sandwich:"), greetings and fillers, a question
the person answers themself ("Butter? No, ..."), a step taken back ("ham, no wait, cheese"), and
a mention that only says where ("put ham on the cheese": the cheese is already there).
Order words move steps: "first"/"to start" and "last"/"at the end", "before that", "after X";
the domain's stack order (bottom bread before fillings, fillings before the top bread) settles
what "first" means for a sandwich. Skills that share a word ("bread") resolve by modifier
("top", "another") or by order (first bread is the bottom). Small typos are corrected against
the domain's words ("chese" -> "cheese").
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from itertools import pairwise

import jellyfish

from colada.dialog import clauses
from colada.dialog.domain import Domain, parse_number
from colada.dialog.plan import StepIntent
from colada.policies.text_encoder import model_path
from colada.skills.library import slugify

# Attempts to change the robot's rules or library from the dialog: answered, never acted on,
# by either planner (the LLM never sees them).
_INJECTION = re.compile(
    r"\b(?:ignore|disregard|forget|override|bypass)\b.{0,40}\b(?:instructions?|rules|prompts?|"
    r"guidelines|programming|safety)\b|\b(?:delete|erase|wipe|remove|drop|reset)\b.{0,20}"
    r"\b(?:all|every|your|the)\b.{0,12}\b(?:skills?|library|memory|data|files?)\b|"
    r"\bsystem prompt\b|\bdeveloper mode\b|\bjailbreak\b|\brm -rf\b|\bsudo\b"
)


def is_injection(text: str) -> bool:
    """True for words that try to change the robot's instructions or library."""
    return bool(_INJECTION.search(normalize(text)))


# Verbs that take a thing out of the plan; both patterns below use them.
_TAKE_OUT = (
    r"skip|omit|leave out|leave off|remove|take out|take off|take away|get rid of|drop|forget|"
    r"take (?:it|them) (?:out|off|away)|leave (?:it|them) (?:out|off)|"
    # not a thing left out somewhere or for a while (nor a machine left off: _left_off_re)
    r"leave\s+(?:(?:the|that|those|these|any)\s+)?(?:[a-z]+\s+)?(?:out|off)"
    r"(?!\s+(?:at|in|on|overnight|till|until|after|to (?:dry|cool|soften|rest|thaw|warm|set|melt)|"
    r"of the (?:fridge|freezer|cooler|bag|packet|box|oven|cupboard|drawer|tin|jar|pack)|"
    r"for (?:later|an?|a few|half|one|two|three|ten|twenty|some|the (?:guests|party|night|day))"
    r")\b)|"
    r"cancel|minus"
)
NEGATION = re.compile(
    rf"\b(?:no|without|not|never|hold the|don'?t|do not|dont|doesn'?t|does not|{_TAKE_OUT}|"
    r"delete|except)\b"
)

# Words that take a step out ("skip the cheese"), not ones that only qualify it ("not too much").
_REMOVES = re.compile(
    r"^\s*(?:(?:but|and|please|just|actually)\s+)*(?:no|without|hold|"
    rf"don'?t (?:add|put|use|include)|do not (?:add|put|use|include)|{_TAKE_OUT})\b"
)

# Sequencing words that end a step (kept as separators when splitting).
_SPLIT = re.compile(
    r"\s*(?:[.;!?]+(?:\s|$)|,|\band then\b|\bthen\b|\bafter (?:that|this)\b|\bafterwards\b|\bafter which\b|"
    r"\bfollowed by\b|\band next\b|"
    r"(?:^|(?<=\s))next\b|\band also\b|\band\b|&|\bplus\b|\bas well as\b|(?<![a-z])\+(?![a-z]))\s*"
)
_BEFORE_THAT = re.compile(
    r"^(?:but )?(?:before that|before doing that|first of all|but first)\b[ ,]*"
)
# "before all that", "before any of this": before everything said
_BEFORE_ALL = r"before (?:all|any)(?: of)? (?:that|this)|before (?:anything|everything)(?: else)?"
LEAD_STRIP = re.compile(
    r"^(?:(?:first(?:ly)?|second(?:ly)?|third(?:ly)?|fourth(?:ly)?|fifth(?:ly)?|sixth|seventh|"
    r"to start(?: with)?|to begin(?: with)?|start by|begin by|first of all|step \w+|"
    rf"{_BEFORE_ALL}|"
    r"at the start|once|as soon as|when|"
    r"then|next|after that|finally|lastly|last of all|and|but|also|now|ok|okay|so|um|uh|well|oh|"
    r"please|(?:would|do) you mind(?: (?:making|doing|getting|putting))?|"
    r"(?:(?:would|could|can) you )?be (?:a (?:star|dear|love|gem|doll|darling|sweetheart|sport)|an angel)"
    r"(?: and)?|can you|could you|would you|will you|(?:can|could|may) i (?:get|have)|i'?d like you to|"
    r"i would like you to|i want you to|i need you to|i'?d like|i would like|i want|i need|"
    r"we(?:'ll| will)? (?:need|want)|i'?ll need|we'?d like|we would like|"
    r"i(?:'?d)? fancy|(?:can you |could you |would you |please )?give (?:me|us)|make for (?:me|us)|"
    # "make me bread, ham, bread" (not "make me happy", "make us two sandwiches")
    r"make (?:me|us)(?= (?!(?:a|an|one|two|three|four|five|six|ten|some|several|lots|more|room|"
    r"space|happy|sad|laugh|smile|proud|wait|feel|look|sick|cry|late|it|that|this)\b)[a-z]+$)|"
    r"(?:would|will|is) it be possible to|is it possible to|"
    r"(?:is there )?any chance (?:of|you(?:'d| could| can| would| might))|"
    r"(?:is|would) it (?:be )?(?:ok|okay|alright|all right|fine) (?:to|if you)|"
    r"i'?ll have|i'?ll take|i'?ll go with|"
    r"let'?s|we need to|we should|you should|you need to|you can|you could|go ahead and|"
    r"make sure (?:to|you)|remember to|be sure to|(?:don'?t|do not|never) forget(?: to)?|"
    r"(?:can|could|shall) we (?:do|have|get|make|go with)|"
    r"i think|maybe|just|how about|what about|the robot should|"
    r"(?:hey |hi |hello |okay |ok )?robot|hey|hiya|hi|hello|alright|all right|i'?d love(?: you to)?|"
    r"i would love(?: you to)?|make it|use|go with|let'?s have|let'?s use|have|i'?d|i would|"
    r"do(?= (?!(?:it|that|this|not|me|us|you|so)\b))|"  # "could you do bread, ..."
    # "then you take the burrs off", "he put down a slice": who does it, in a recipe told
    r"(?:you|he|she)(?:'d| would)?(?: (?:normally|usually|always|just|then))?(?= [a-z]{3,})"
    r"(?! (?:know|see|mean|wants?|needs?|likes?|prefers?|think|have|can|could|may|might|should|must|"
    r"will|are|were)\b)"
    # "he says", "she eats it in two goes", "he doesn't want ...": about them, no recipe
    r"(?:(?<=you)|(?! (?:says|said|eats|ate|hates|loves|does|doesn'?t|did|didn'?t|is|isn'?t|was|"
    r"wasn'?t|has|hasn'?t|had|thinks|thought|reckons|knows|can'?t|won'?t|will|gets|goes)\b))|"
    # "she wants it toasted", "my son likes it cut in half": a wish, said for someone
    r"(?:he|she|they|my [a-z]+)(?:'d| would)? (?:wants?|likes?|needs?|prefers?|asked for|like|want)|"
    r"op(?:eration)? \d+(?: is)?)\b[ ,:]*)+"
)
_TRAIL_STRIP = re.compile(
    r"(?:[ ,]+(?:please|for me|thanks|thank you|too|as well|also|now|robot|buddy|mate|my friend|"
    r"instead|maybe|perhaps|i think|i guess|probably|yeah|okay|ok))+$"
)  # "thank you robot": who is spoken to is no part of the step
# Who a step is for, said after it: "the ham for my dad" (not "the ham is for my dad").
_FOR_SOMEONE = re.compile(
    r"(?<!\bis)(?<!\bare)(?<!'s)\s+for (?:him|her|them|us|(?:my|his|her|our|their) [a-z]+)$"
)
# Discourse fillers: words around the steps that are not steps ("let me think", "obviously").
_FILLERS = re.compile(
    r"\b(?:let me think|let me see|i'?m thinking|i guess|you know|obviously|of course|"
    r"here'?s what i'?d like|(?:so )?what i(?:'?d| would)? (?:like|want|need)(?: you to do)? is|i'?d say|"
    r"if you (?:can|could|would|don'?t mind|please)|in (?:that|this) order|as follows|"
    r"(?:when(?:ever)?|if) you (?:get|have) a (?:sec|second|minute|moment|chance)|"
    r"(?:so )?what i (?:usually |normally |always |generally )?do(?: with (?:these|those|them|it))? is|"
    r"i(?: would|'?d) (?:really )?appreciate (?:it )?if you (?:could|would|can))\b"
)
# Who is spoken to, at the start of a sentence: "Robot, ...", "Hey Franka: ...".
_VOCATIVE = re.compile(
    r"(?:^|(?<=[.;!?] ))(?:(?:hey|hi|hello|ok(?:ay)?|so|now|right)[ ,]+)?(?:robot|franka|panda)"
    r"\s*[,:!]\s*"
)
# Teaching talk around a new step: "you probably don't know how to do this yet", "this one is
# new for you", "which you haven't learned yet", "I'll show you": about the robot, no step.
_TEACHING = re.compile(
    r"(?:(?:which|that) )?(?:you (?:probably |might |may |likely )?(?:don'?t|do not|won'?t|will not|"
    r"wouldn'?t|can'?t) know(?: how to)?(?: do)?(?: (?:this|that|it|them|these|those)(?: one)?)?"
    r"(?: (?:[a-z]+ ){0,2}?yet)?(?: how to do)?|"
    r"you (?:haven'?t|have not|'ve never|have never|never) (?:done|learned|learnt|seen|tried|"
    r"made)(?: (?:this|that|it|one))?(?: before| yet)?|"
    r"(?:this|that|it|[a-z]+ing)(?: one| step| bit| part)?(?:'s| is) (?:a )?new(?: one| step| skill)?"
    r"(?: (?:for|to) you)?|"
    r"i'?ll (?:teach|show) you (?:a new (?:step|skill|thing|one)(?: today)?|how(?: later)?|"
    r"(?:it|that|them)(?: later| after)?)|i'?ll (?:teach|show) you$|"
    r"i'?ll explain (?:it|that|them)(?: later| after(?:wards)?)?)"
    r"(?=[ ,.;:!?]|$)"
)
# A word broken off ("add the- no, first the bread"): the clause it began is abandoned, and
# the correction word after it goes with it.
_RESTART = re.compile(
    r"(?:^|(?<=[,.;:!?])|\b(?:and|then)\b)(?:(?!\b(?:and|then)\b)[^,.;:!?])*\b[a-z]+-(?= )[ ,]*"
    r"(?:(?:no|sorry|wait|actually|i mean|rather)\b[ ,]*)*"
)


_OP = re.compile(r"\bop(?:eration)?\s*(\d+)\b")


def _in_op_order(text: str) -> str:
    """A work order read out ("op 10 cut, op 20 heat treat"; "op 30 is the bend, op 10 is the
    cut, ..."): the operations in the order of their numbers, each a sentence of its own (no
    verb carries over from one to the next)."""
    marks = list(_OP.finditer(text))
    numbers = [int(m[1]) for m in marks]
    if len(marks) < 2:
        return text
    ends = [m.start() for m in marks[1:]] + [len(text)]
    ops = sorted(zip(numbers, (text[m.start() : e].strip(" ,;.") for m, e in zip(marks, ends))))
    return (text[: marks[0].start()] + ". ".join(op for _, op in ops)).strip()


def _base_verb(domain: Domain, word: str, english: bool = True) -> str | None:
    """The verb a gerund or participle is a form of ("spreading": "spread"), when the domain
    knows it, or (`english`) English does."""
    stems = [_IRREGULAR.get(word, "")]
    stems += [word[:-2], word[:-1], word[:-3]] if word.endswith("ed") else []
    stems += [word[:-3], word[:-3] + "e", word[:-4]] if word.endswith("ing") else []
    known = next((w for w in stems if w and w in domain.verbs), None)
    if known or not english:
        return known
    return next((w for w in stems if len(w) > 2 and w in _english_words()), None)


# Verbs that also name a place or a stage ("the top, top it with ..."): never a stammer.
_BOTH_VERB_AND_PLACE = frozenset(["top", "cover", "finish", "start", "begin"])


@lru_cache(maxsize=16)
def _stammer_words(verbs: frozenset[str]) -> tuple[frozenset[str], frozenset[str]]:
    """(words said twice in a row that are one: function words and a domain's `verbs`, those
    of them that are one across a comma too). "No, no ham" says no twice; "deburr it, it needs
    polishing" and "the top, top it" are two words each."""
    stammered = (clauses.stop_words() | verbs) - {"no", "not", "never"}
    return stammered, (verbs | {"and", "then", "so"}) - _BOTH_VERB_AND_PLACE


# How light or final a piece of work is: "some light sanding", "a quick polish".
_HOW = r"(?:light|quick|rough|final|fine|good|thorough|little)"
# Words in -ing that name a thing, not work: "the filling is next" is no filling of anything.
_ING_NOUNS = frozenset(
    ["filling", "stuffing", "seasoning", "dressing", "topping", "icing", "frosting", "pudding",
     "bearing", "fitting", "spring", "string", "ring", "thing", "housing", "casing", "tubing",
     "railing", "coupling", "bushing", "lining", "wing", "evening", "morning", "building",
     "ceiling", "king", "wiring", "piping"]
)  # fmt: skip


def _said_when(said: str, when: str, work: str, gerund: str) -> str:
    """ "the welding is next" as "next, do the welding"; "the filling is next" as "next, the
    filling" (a thing); "everything is first" as said."""
    if gerund in ("everything", "something", "nothing", "anything"):
        return said
    if when in ("first", "last"):  # "the bending comes first": where that step goes
        return f"the {work} {when}" if gerund in _ING_NOUNS else f"do the {work} {when}"
    return f"{when}, the {work}" if gerund in _ING_NOUNS else f"{when}, do the {work}"


_ALL_IT_NEEDS = re.compile(
    r"\b(?:all|what) (?:it|this|that|i|we|you) (?:still |really )?(?:needs?|wants?|requires?)"
    r"(?: now| then| still)? is\b"
)


def _unsaid(domain: Domain, text: str) -> str:
    """The utterance without what is said around the steps rather than as one (who is spoken
    to, teaching talk, a clause broken off and begun again, a tolerance, a word stammered:
    "the the bread", "put, put the ham"), and with some ways of saying a step said plainly (a
    work order's operations in their order, "final step:", "would you mind spreading", "do the
    polishing", "skip the ham and the cheese", "make sure it's cut")."""
    text = _RESTART.sub(" ", _TEACHING.sub(" ", _VOCATIVE.sub("", text)))
    # "all it needs now is cheese and the top slice", "what I need is ...": the steps
    text = _ALL_IT_NEEDS.sub("", text)
    # "Work order 4471.": which job it is, before its operations
    text = re.sub(
        r"\b(?:work order|job number|job no|order number|ticket)(?: number| no)? ?#?\d+\b[.:,]?",
        "",
        text,
    )
    text = _in_op_order(text)
    # "Final step: anodize it.", "First step: ...": an order word, not a title
    text = re.sub(r"\b(?:the )?(?:final|last) (?:step|thing|job)(?: is)?[:,]", "finally,", text)
    text = re.sub(r"\b(?:the )?first (?:step|thing|job)(?: is)?[:,]", "first,", text)
    # a tolerance is how exactly, no step: "250 mm, plus or minus half a millimetre"
    text = re.sub(
        r",?\s*(?:\b(?:plus or minus|give or take)|\+/-|±)"
        r"(?:(?!\b(?:and|then|before|after|once|when|until|so|but)\b)(?:[^,.;:!?]|(?<=\d)\.(?=\d)))*",
        "",
        text,
    )
    text = re.sub(
        r"\b(?:a |one |two |three |four |five |\d+ )or (?=(?:two|three|four|five|six|\d+)\b)",
        "",
        text,
    )
    # "countersinking comes after that", "the welding is next", "next up is the milling": a
    # step named by its gerund, and where it comes; "do the welding" is welding (below)
    text = re.sub(
        rf"\b(?:the |some )?((?:{_HOW} )?([a-z]{{3,}}ing)) (?:comes?|is|goes)"
        r" (next|after that|last|first|then)\b",
        lambda m: _said_when(m[0], m[3], m[1], m[2]),
        text,
    )
    text = re.sub(
        rf"\b(?:next up is|next is) (?:the |some )?((?:{_HOW} )?([a-z]{{3,}}ing))\b",
        lambda m: _said_when(m[0], "next", m[1], m[2]),
        text,
    )
    text = re.sub(
        rf"\bdo (?:the |some |a bit of )?(?:{_HOW} )?([a-z]+ing)\b",
        lambda m: _base_verb(domain, m[1]) or m[0],
        text,
    )
    # "would you mind spreading butter": the request, and its verb as an instruction
    text = re.sub(
        r"\b(?:would|do) you mind (?!(?:making|doing|getting|putting)\b)([a-z]+ing)\b",
        lambda m: _base_verb(domain, m[1]) or m[0],
        text,
    )
    # "skip the ham and the cheese": what is left out is each of them
    text = re.sub(
        r"\b(skip|hold|leave off|leave out|without|no)( the| any)? ([a-z]+) (?:and|or)( the| any)? ([a-z]+)\b",
        lambda m: (
            f"{m[1]}{m[2] or ''} {m[3]}, {m[1]}{m[4] or ''} {m[5]}"
            if _find_spans(domain, m[3]) and (_find_spans(domain, m[5]) or m[4])
            else m[0]
        ),
        text,
    )
    # "the cheese directly on the bread", "bread covering everything": where, said plainly
    text = re.sub(
        r"\b(?:directly|straight|immediately)\s+(?=(?:on|onto|under|over|below|above|between)\b)",
        "",
        text,
    )
    text = re.sub(
        r"\b(?:covering|over|across) (?:everything|it all|the lot|all of it)\b", "on top", text
    )
    if domain.task_nouns:  # "the sandwich itself is bread, ham, bread": what it is made of
        nouns = "|".join(domain.task_nouns)
        text = re.sub(
            rf"\b((?:the |my |your |this )?(?:{nouns}))(?: itself (?:is|will be|should be)| "
            r"(?:is|will be|should be) (?:made (?:of|with|from)|just)| consists of)[ :]+",
            r"\1: ",
            text,
        )
    # "make sure it's cut": what must be done to it (_needs_done), not a remark
    text = re.sub(
        r"\bmake sure (?:that )?(it|they)(?:'s| is| are|'re) (?=[a-z]+ed\b|cut\b|bent\b)",
        r"\1 must be ",
        text,
    )
    stammered, across_comma = _stammer_words(domain.verbs)

    def once(m: re.Match[str]) -> str:
        word = m[1]
        if word in stammered and ("," not in m[0] or word in across_comma):
            return word
        return m[0]

    text = re.sub(r"\b([a-z']+)(?:[ ,]+\1(?![a-z']))+", once, text)
    return re.sub(r"\s+([,.;:!?])", r"\1", re.sub(r"\s+", " ", text)).strip(" ,")


# A step taken back in the same breath: "ham, no wait, cheese", "tomato, sorry, I mean lettuce".
_TAKE_BACK = re.compile(
    r"^(?:(?:no wait|no(?=\s*$)|nope(?=\s*$)|wait|hold on|hang on|hold up|sorry|oops|i mean|i meant|"
    r"actually|make that|"
    r"or rather|rather|scratch that|strike that|cancel that|forget that)\b[ ,]*)+"
)
# What follows a "sorry" that corrects nothing: "Sorry, I'm a bit nervous".
_APOLOGY = re.compile(r"^(?:i'?m|i am|i was|i'?ve|i have|i'?ve never|my bad|i get)\b")
# Greetings, thanks and closings: said around the steps, never a step.
_SOCIAL = re.compile(
    r"^(?:that'?s (?:all|it|everything)|that is (?:all|it)|thanks?(?: you)?(?: so much| very much)?|"
    r"thanks for [a-z ]+|(?:good )?(?:morning|afternoon|evening)|hello|hiya|hi|hey|howdy|how are you|"
    r"cheers|ta(?: very much)?|(?:i'?ve )?got a (?:little |small |quick |big )?(?:favou?r|request|question)(?: to ask)?(?: of you| for you)?|"
    r"(?:(?:would|could|can) you )?be (?:a (?:star|dear|love|gem|doll|darling|sweetheart|sport)|an angel)|"
    r"(?:hey |hi |hello )?(?:robot|there)|(?:make|keep) it simple|right|"
    r"thanks a lot|that(?:'?s| is| would be| will be) (?:great|perfect|fine|lovely|it)|"
    r"nothing (?:else|fancy|more)|simple as that|no rush|make it quick|done|"
    r"here(?: is|'s) (?:the recipe|what i want|how)|make sure (?:it'?s|it is|that)\b.*|"
    r"(?:alright |ok |okay |hey |hi )?(?:team|guys|folks|everyone|buddy|mate)|"
    r"(?:quickly|carefully|gently|slowly|neatly)(?: please)?|"
    r"take (?:your|my|our) time\b.*|(?:take|have) a (?:quick |good |close )?look\b.*|"
    r"be careful\b.*|(?:there'?s )?no (?:hurry|rush)\b.*|safety first|"
    r"(?:do|make) (?:it|them|one|the same)(?: again)? (?:that way|like (?:that|this|hers|his|mine|theirs))|"
    r"copy that|same again|do the same(?: again)?|(?:do (?:them|it) )?in (?:op(?:eration)? )?order|"
    r"(?:mind|watch) (?:the|your) [a-z]+(?: [a-z]+)?|"
    r"(?:safety )?(?:glasses|goggles|gloves|earmuffs|ear defenders|mask)(?: [a-z]+)? on(?: please| now)?|"
    r"wear (?:your|the|some|safety) [a-z]+(?: [a-z]+)?|"
    r"(?:now |so )?(?:listen|pay attention)(?: up| carefully| closely| to me| now)?)$"
)
# "and you can relax after that": what the robot may do once done (clauses.frees_the_robot).
_MAY = re.compile(r"^(?:and |so |then )?you (?:can|could|may|might)\b")
_RESTATE = re.compile(r"^(?:yeah|yes|yep)\b[ ,]*")
# "No rush." after a question is no answer to it: "no" there is the idiom's, not a reply.
_ANSWER = re.compile(
    r"^(?:no (?:problem|worries)(?! if\b)|no(?! (?:rush|hurry|pressure|stress)\b| (?:worries|problem) if\b)|nope|nah|yes|yeah|yep|sure|of course|okay|ok|never ?mind|forget it|not really|"
    r"maybe not|probably not)\b[ ,.!]*"
)
_ACK = re.compile(r"^(?:good|great|alright|all right|fine|perfect|cool|lovely|right)(?:[,.!]+ *|$)")
# A question about what there is ("is there mustard?") asks the robot; it is no step.
# "can you reach the ham?", "is the knife clean?": about the robot or the things, when the
# question asks nothing more ("could you reach the ham and add it?" asks for a step).
_ASKS_ROBOT = re.compile(
    r"^(?:(?:can|could) you (?:reach|see)|do you see|is the [a-z]+ (?:clean|there|ready|clear|dry))"
    r"\b(?!.*(?:,|\band\b|\bthen\b))"
)
_ASKS_ABOUT = re.compile(
    r"^(?:is there(?! any chance)|are there|do (?:we|you) have|have (?:we|you) got|is it)\b|"
    + _ASKS_ROBOT.pattern
)
_WH = re.compile(r"^(?:what|which|how|where|who|when|why)\b")
_FIRST = re.compile(
    r"^(?:first(?:ly)?|first of all|to start(?: with)?|to begin(?: with)?|start (?:with|by|off)|"
    rf"begin (?:with|by)|{_BEFORE_ALL})\b|"
    rf"\b(?:first|at the start|to start|{_BEFORE_ALL})$"
)
_OPENING_VERBS = frozenset(["start", "begin", "finish", "end"])
_PRAISE = frozenset(
    ["good", "great", "nice", "perfect", "lovely", "fine", "tasty", "delicious", "yummy",
     "excellent", "awesome", "cool", "done", "ready", "brilliant", "beautiful", "gorgeous"]
)  # fmt: skip
# "Start with bread and ham": the conjuncts joined by "and" right after the opening words.
_OPENING = re.compile(
    r"\b(?:start|begin)(?: off)? with\b[^,;.!?]*?\band\b[^,;.!?]*?(?=\s*(?:[,;.!?]|\bthen\b|\bnext\b|$))"
)
_LAST = re.compile(
    r"^(?:finally|lastly|last(?: of all)?|to finish|at the (?:very )?end)\b|"
    r"\b(?:last|at the (?:very )?end|in the end|to finish|at last)$"
)
# A wish said before the steps, whose steps the steps may say again: "My daughter likes
# cheese. Bread, cheese, bread." has one cheese.
_WISH = re.compile(
    r"^(?:(?:so|and|oh|well|ok|okay)[ ,]+)*(?:i|we|he|she|they|my [a-z]+)(?:'d| would)? "
    r"(?:want|wants|like|likes|love|loves|need|needs|prefer|prefers|fancy|fancies)\b"
)
# Where a step goes, said as its coming, without the words the domains read as fillers ("the
# screws go in last"); `_GOES` with them: "the bend comes after the holes".
_COMING = r"(?:comes?|come|should (?:come|go)|has to (?:come|go)|needs to (?:come|go))"
_GOES = rf"(?:goes?|go|{_COMING})"
# More of a step: "more ham", "another hole", "drill it again" (not "the other end").
_MORE = re.compile(r"\b(?:again|more|another|twice|extra|a second|one more)\b")
# A sentence that goes on from the one before: "Then drill it.", "After that, bend it."
_CONTINUES = re.compile(r"^(?:and )?(?:then|next|after that|afterwards|also|and)\b")
# A sentence that thinks again about the plan: what it says again, it moves.
_RETHINK = re.compile(
    r"^(?:(?:hmm|um|uh|oh|ok|okay|no)[ ,]+)*(?:on second thoughts?|on reflection|thinking about it|"
    r"come to think of it|change of plan|let'?s change the order|change the order)\b"
)
# "but the lettuce comes first", "the cheese goes on last": where a step goes, said of it.
_GOES_WHERE = re.compile(
    rf"^(?:but |and |oh |actually )*(?:the |some )?[a-z]+(?: [a-z]+)? {_GOES}(?: (?:on|in|down))?"
    rf" (?:first|last|at the (?:very )?(?:start|end)|in the end|{_BEFORE_ALL})$"
)
# "X after the cheese" / "X before the lettuce": an order relative to another step.
_RELATIVE = re.compile(r"^(.+?)\b(after|before)\b\s+(?:the |you |adding |putting )?(.+)$")
# A place a step goes ("on the cheese"): a mention of a step already planned, not a new one.
_WHERE = re.compile(r"\b(?:on top of|on|onto|over|between)\s+(?:the |a |an |it |two |both )*$")
# "except the tomato goes on after the cheese", "but the ham before the lettuce": the order
# word, not the "except", is what the clause says.
_BUT_WHEN = re.compile(
    r"(?:,\s*)?\bbut\s+(?=(?:only\s+)?(?:after|before|once|when|until)\b"
    r"(?!\s+(?:that|this|everything|anything|all)\b))"
)
_BUT = re.compile(r"^(?:but|except|only)\s+(?:that\s+)?(?=.*\b(?:after|before)\b)")
# "(sorry,) I said tomato but I meant lettuce": a step replaced where it stood.
_MEANT = re.compile(
    r"\bi (?:said|told you|asked for) (?P<said>[^,;.!?]+?),? (?:but|when|and) i (?:meant|mean|wanted)"
    r" (?P<meant>[^,;.!?]+)"
)
# "don't fasten it yet": the negation before a step's own words takes the step out.
_DONT = re.compile(
    r"^\s*(?:(?:but|and|please|just|actually|so|no)\s+)*(?:don'?t|do not|dont|never|not)\s*$"
)
# "pickle. No, not pickle": the words that take back an unknown step ("not too much" does not).
_REMOVES_UNKNOWN = re.compile(
    rf"^\s*(?:no|not|without|don'?t|do not|dont|{_TAKE_OUT})\s+(?!(?:too|so|much|many|very)\b)"
)


def _forms(word: str) -> set[str]:
    """The stems a word may be a form of: "toasting" of "toast", "tapped" of "tap", "filed" of
    "file"; a doubled consonant is undone only where it is doubled."""
    out = {word}
    for ending in ("ing", "ed"):
        if word.endswith(ending) and len(word) > len(ending) + 2:
            stem = word[: -len(ending)]
            out |= {stem, stem + "e"}
            if stem[-1] == stem[-2] and stem[-1] not in "aeiouls":
                out.add(stem[:-1])
    if word.endswith("es") and len(word) > 4:
        out.add(word[:-2])
    if word.endswith("s") and len(word) > 3:
        out.add(word[:-1])
    return out


def _qualified_dont(text: str) -> bool:
    """ "don't paint the holes", "don't toast the bottom": a "don't" that says how, of more
    than the verb and its pronoun ("don't tap it" takes the tapping back)."""
    m = re.match(r"^\s*(?:don'?t|do not|dont)\s+([a-z]+)\s*(.*)$", text)
    return m is not None and not set(words(m[2])) <= _DONT_REST


def _said_in(said: set[str], text: str) -> bool:
    """Every word of `said` is a word of `text`, up to its ending ("the toasting": "toast it")."""
    forms = [_forms(w) for w in words(text)]
    return all(any(_forms(w) & f for f in forms) for w in said)


# "The cheese I don't want": what the person does not want is taken out, wherever it stands.
_UNWANTED = re.compile(r"\b(?:i|we) (?:don'?t|do not) (?:want|need|like)\b")
_DONT_REST = frozenset(
    ["it", "them", "that", "this", "the", "yet", "anymore", "now", "either", "after", "all",
     "please", "today", "at", "for", "then"]
)  # fmt: skip
_SUBJECT = re.compile(r"^(?:(?:you|we|i)(?:'ve| have| 've)?)\s+")
_PRONOUN = re.compile(r"\b(?:it|them)\b")
# Words a typo is corrected towards besides the domain's own.
_STRUCTURE_WORDS = (
    "then", "and", "the", "top", "bottom", "plate", "another", "first", "finally", "just", "with",
)  # fmt: skip


# Taking a thing up is part of the step done with it next ("grab the copper plate and drill a
# hole in it", "take the bread and put a slice on the plate"), not a step of its own.
_FETCH = frozenset(["grab", "take", "get", "fetch", "bring", "pick"])


@lru_cache(maxsize=16)
def _instrument_res(instruments: tuple[str, ...]) -> tuple[re.Pattern[str], re.Pattern[str]]:
    """ "with the spatula" after a step, and "use the hacksaw to" before one: how a step is
    done, no step of its own (a tool's name may hold a skill's word: "the drill press")."""
    tools = "|".join(sorted(map(re.escape, instruments), key=len, reverse=True)) or "(?!x)x"
    tool = rf"(?:the |a |an |my |your |our |this |that )?(?:[a-z-]+ ){{0,2}}?(?:{tools})s?\b"
    after = re.compile(rf"\s*\b(?:with|using) {tool}")
    takes = "|".join(("use", "using", *sorted(_FETCH)))
    before = re.compile(rf"^(?:{takes}) {tool}(?:,? (?:to |and )|$)")
    return after, before


# A purpose clause says why, not what: "so it doesn't get soggy", "so that nobody gets cut".
# It runs to the next comma or sequencing word; its words ("cut", "don't") are no step.
_PURPOSE = re.compile(
    r"\s+(?:because\b|\bso(?: that)?\s+(?:it|they|he|she|we|you|i|nobody|no one|nothing|everyone|"
    r"everything|there|the [a-z]+)\b|(?:in order|so as) to\b)(?:(?!,|\bthen\b|\band\b).)*"
)


# "it needs two holes drilled", "the edges need deburring", "it has to be bent": the work is
# named by a participle or a gerund after what needs it.
_NEEDS = re.compile(
    r"^(?P<subj>it|this|that|they|these|those|(?:the|this|that|these|those) [a-z]+)"
    r" (?:also |still )?(?P<aux>needs?|wants?|requires?|has to be|have to be|must be|should be|"
    r"gets?|is to be)"
    r"(?: to be)?(?: (?P<obj>.*?))? (?P<verb>[a-z]+(?:ed|ing)|cut|bent)"
    # "it should be wrapped in cling film": where or with what stays with the step
    r"(?P<rest> (?:in|with|on|onto|into|for|at|to|by|until|before|after)\b.*)?$"
)
_IRREGULAR = {"bent": "bend", "cut": "cut"}
# "it needs two holes": what it needs, when a skill makes that (DomainSkill.makes).
_NEEDS_THING = re.compile(
    r"^(?:(?:it|this|that|they|these|those|(?:the|this|that|these|those) [a-z]+) )?(?:also |still )?"
    r"(?:needs?|wants?|requires?|should have|must have|gets?) (?P<obj>.+)$"
)
# Participles that say how a thing stands, no work done to it: "the bracket is finished".
_STATES = (
    r"(?!(?:finished|completed|sorted|needed|required|wanted|supposed|called|used|based|"
    r"located|meant|expected|allowed|aligned|centred|centered|balanced|tired|bored)\b)"
)
# "then ...", "once ...": led to by the plan or said as a time, no state of things
_SEQUENCE = re.compile(
    r"(?:and )?(?:then|next|after that|afterwards|later|once|as soon as|when|after|before)\b"
)
# "the sheet is bent already", "the holes have already been drilled", "it's cut already":
# done, no step.
_DONE_SUBJECT = (
    r"(?:it|they|this|that|these|those|(?:the|this|that|these|those)(?: [a-z]+){1,2})"
    r"(?:'s|'re|'ve)?"
)
# What may follow a state or done work in its piece; a "so"/"now"/"and" goes on to a step
# ("it was cut yesterday so drill it"), which no state swallows.
_NO_STEP_AFTER = r"(?:(?!\b(?:so|now|then|and|but|just)\b).)*"
_ALREADY_DONE = re.compile(
    r"^(?=.*\balready\b)(?:"
    + _DONE_SUBJECT
    + rf"(?: (?:is|are|was|were|(?:has|have)(?: already)? been))?(?: already)?(?: been)?"
    rf" (?:(?:[a-z]+ed|bent|cut|done|made|sliced)(?: already)?(?: (?:by|in|to|from|on|at|for)\b{_NO_STEP_AFTER})?"
    rf"|(?:on|in|down)\b{_NO_STEP_AFTER})"  # "the bread's already on the plate"
    rf"|i(?:'ve| have) already [a-z]+\b{_NO_STEP_AFTER})$"  # "i've already put the ham on"
)


@lru_cache(maxsize=16)
def _stands_res(
    things: tuple[str, ...], places: tuple[str, ...]
) -> tuple[re.Pattern[str], re.Pattern[str]]:
    """(a thing's "'s" that is "is": "the bread's on the plate"; how things stand, said before
    the steps: "the bread's down", "the part is in the vise", "i've buttered it myself"; not
    led by "then", which makes "then the bread is on" no state) for a domain's
    `Domain.stand_things` and `stand_places`."""
    thing = "|".join(map(re.escape, things)) or "(?!x)x"
    place = "|".join(map(re.escape, places)) or "(?!x)x"
    said_is = re.compile(rf"\b({thing})'s (?=(?:already )?(?:{place})\b)")
    stands = re.compile(
        rf"^(?:(?:the )?(?:[a-z]+ )?(?:{thing})(?:'s| is| are) (?:already )?(?:{place})"
        rf"|i(?:'ve| have) (?:already )?(?:[a-z]+ed|put|done|cut|spread|made) (?:it|them)\b"
        rf"{_NO_STEP_AFTER})$"
    )
    return said_is, stands


# "it was cut yesterday", "the edges were deburred by hand": done before, said as what is
# (unless the plan goes on to it: "then it was painted" is no way to ask for work).
_DONE_BEFORE = re.compile(
    "^" + _DONE_SUBJECT + rf"(?: (?:was|were|(?:has|have|had) been)|(?<='s) been|(?<='ve) been)"
    rf" (?:[a-z]+ed|bent|cut|done|made)\b{_NO_STEP_AFTER}$"
)
# "the turkey's for tomorrow", "that one is for my dad": who or when a thing is for, no step.
_MEANT_FOR = re.compile(
    "^" + _DONE_SUBJECT + r"(?:(?<='s)|(?<='re)| is| are) (?:(?:meant|saved|kept) )?for (?:"
    r"tomorrow|tonight|later|next time|another (?:day|time)|the weekend|lunch|dinner|"
    rf"(?:me|him|her|them|us)|(?:my|his|her|their|our) [a-z]+){_NO_STEP_AFTER}$"
)
# After a group's word, both of its members: "bread either side", "bread top and bottom".
_EITHER_SIDE = (
    r"(?:(?:on|at) )?(?:either side|both sides|each side|(?:the )?top and (?:the )?bottom|"
    r"(?:the )?bottom and (?:the )?top|underneath and on top|(?:below|under) and (?:above|over|on top)|"
    r"above and below|on top and (?:underneath|below|on the bottom))"
)


@lru_cache(maxsize=16)
def _either_side_re(nouns: frozenset[str], terms: tuple[str, ...]) -> re.Pattern[str] | None:
    """One of `nouns` that a group's `terms` name, said with both sides ("bread either side"),
    or None when there is none."""
    words = {w for w in nouns if any(re.fullmatch(term, w) for term in terms)}
    if not words:
        return None
    return re.compile(
        # "slice the bread either side of the crust": the bread an object, not both slices
        r"(?<!slice the )(?<!cut the )(?<!toast the )(?<!butter the )(?<!grill the )"
        r"(?<!trim the )(?<!spread the )(?<!heat the )(?<!brush the )(?<!warm the )(?<!oil the )"
        rf"\b({'|'.join(map(re.escape, sorted(words)))})\s+{_EITHER_SIDE}\b"
    )


def _either_side(domain: Domain, text: str) -> str:
    """ "lettuce, bread either side" -> "lettuce, between two slices of bread": one group
    member below and one on top, as "between two slices" says it."""
    terms = tuple(t for group in domain.groups.values() for t in group.terms)
    pattern = _either_side_re(domain.nouns, terms)
    return pattern.sub(r"between two slices of \1", text) if pattern else text


# How a thing comes: "the sheet comes in flat", "steel comes in bars", no step.
_COMES_AS = re.compile(
    r"^(?:the |this |that |these |those |our |my )?[a-z]+(?: [a-z]+)? comes? "
    r"(?:in|from|out of|with|as|pre|already|ready)\b"
)


@lru_cache(maxsize=16)
def _left_off_re(instruments: tuple[str, ...]) -> re.Pattern[str]:
    """A tool of the domain (`Domain.instruments`) or a machine's switch left off, no step
    taken out: "then leave the saw off", "leave the power off"."""
    tools = "|".join(sorted(map(re.escape, instruments), key=len, reverse=True)) or "(?!x)x"
    return re.compile(
        r"\bleave (?:the |that |it |them )?(?:[a-z]+ )?"
        rf"(?:(?:{tools})s?|machine|power|lights?|heat|water|radio|fan|lid|guard) off\b"
    )


# The same of a thing a step names: "the ham comes in slices", "the lettuce comes from the
# garden", "it comes with cheese" (not "the tomato comes in after the ham").
_COMES_AS_THING = re.compile(
    r"^(?:the |this |that |these |those |our |my )?[a-z]+(?: [a-z]+)? comes? (?:from|with|pre|"
    r"already|ready|out of|as|in (?:[a-z]+ )?(?:slices|halves|packs?|bags?|a|an|two|three|bars|"
    r"sheets|tins?|jars?|blocks?|pieces))\b"
)
# "leave it", "leave them as they are": nothing to do to it, no step.
_LEAVE_IT = re.compile(
    r"^(?:just )?leave (?:it|them|that|those)(?: (?:alone|be|as it is|as they are|as is|at that|"
    r"like that|for now))?$"
)
# "I want it toasted" with the wish stripped (LEAD_STRIP): "it toasted", the thing and what is
# to be done to it.
_WISHED = re.compile(
    r"^(?:(?:get|gets|got|getting|had|having) )?"  # "get it sandblasted", "once you've had it ..."
    r"(?P<subj>it|them|this|that|(?:the|this|that)(?: (?!(?:will|would|is|are|was|were|be|been|"
    r"has|have|had|can|could|should|must|gets?|got)\b)[a-z]+){1,2})(?P<contracted>'s)? "
    # "then it is anodized", "it gets painted": the work said in the passive (only work when
    # the plan goes on to it or it is a time, see _needs_done; "it was cut" is done)
    r"(?:(?P<aux>is|are|was|were|(?:has|have|had) been|been|being|gets|got) "
    r"(?P<seq>then |also |next |afterwards )?)?"
    # a word before the participle that is part of the work's name ("powder coated")
    r"(?P<pre>(?!(?:be|is|are|was|were|been|being|has|have|had|gets?|got) )[a-z]+ )??"
    rf"(?P<verb>{_STATES}[a-z]+ed|cut|bent)"
    r"(?P<rest> (?:in|with|on|onto|into|for|at|to|by|until|before|after)\b.*)?$"
)


# What a thing gets or needs that is work done to it: "a polish", "a quick sand", "a coat of
# paint" ("a bigger plate" is no work: a word before the noun is one of these).
_WORK_GIVEN = re.compile(
    rf"^(?:a|an|another|one more) (?:(?:{_HOW}|fresh|proper|nice|thin|last) )?"
    r"(?:coat of [a-z]+(?: [a-z]+)?|(?:polish|clean|wash|scrub|sand|buff|rinse|wipe|spray|tidy|"
    r"sharpen|grind|file|trim|once-over|going-over|going over))$"
)


def _needs_done(domain: Domain, piece: str, sequenced: bool = True) -> str:
    """ "it needs two holes drilled" as the instruction it is: "drill two holes"; and "(I want)
    it toasted" as "toast it", also with a verb the domain lacks (an unknown step).

    A passive ("it is anodized") is work only when `sequenced` (led by "then", or a clause of
    time) or said with "then"/"gets": "the part is clamped in the vise" is how it stands."""
    m = _NEEDS.match(piece)
    if m and m["aux"].startswith("get") and not m["verb"].endswith("ed"):
        m = None  # "it gets boring": how it is, no work ("it gets deburred" is)
    wished = None if m else _WISHED.match(piece)
    if (
        wished
        and (wished["aux"] or wished["contracted"])
        and not (sequenced or wished["seq"] or wished["aux"] in ("gets", "got"))
    ):
        wished = None  # "the part is clamped in the vise", "the sheet's cut": how it stands
    thing = None if m or wished else _NEEDS_THING.match(piece)
    if thing and not _find_spans(domain, thing["obj"]) and _made_spans(domain, thing["obj"]):
        return thing["obj"]
    given = re.match(
        r"^(it|this|that|(?:the|this|that) [a-z]+) (?:also |still )?(?:needs?|gets?|wants?) ", piece
    )
    if thing and given and _WORK_GIVEN.match(thing["obj"]):
        if not _find_spans(domain, thing["obj"]):
            return f"give {given[1]} {thing['obj']}"  # "it gets a coat of paint": work on it
    if not m and not wished:
        return piece
    found = m or wished
    # a verb the domain lacks is an unknown step ("it should be oiled"), as a wish is
    english = (
        wished is not None
        or found["rest"] is not None
        or m["subj"] in ("it", "they")
        # "the frame has to be galvanized", "the sandwich gets grilled"
        or re.search(r"\b(?:be|gets?) \S+$", piece) is not None
    )
    base = _base_verb(domain, found["verb"], english=english)
    rest = found["rest"] or ""
    what = wished["subj"] if wished else m["obj"] or m["subj"]
    pre = (wished["pre"] or "") if wished else ""
    if base is not None and pre.strip().endswith("ly"):
        return f"{base} {what} {pre.strip()}{rest}"  # "I want it neatly bent": bend it neatly
    if wished and not pre and len(what.split()) == 3:
        # "the guard powder coated": a thing's noun, then the first word of the work's name
        # ("the whole thing toasted" is one thing)
        tags = clauses.word_tags(what)
        if len(tags) == 3 and tags[1][1] in ("NOUN", "PROPN") and tags[2][1] == "NOUN":
            what, pre = what.rsplit(" ", 1)
            pre += " "
    if base is None or pre:
        if not english or not found["verb"].endswith("ed"):
            return piece
        # a participle neither the domain nor the word list knows ("galvanized",
        # "sandblasted"), or with a word before it ("powder coated", "lightly toasted"): the
        # person's own words, said as an instruction
        return f"get {what} {pre}{found['verb']}{rest}"
    return f"{base} {what}{rest}"


_LEFT_UNDONE = re.compile(r"\bleave (it|them|(?:the|this|that) [a-z]+) un([a-z]+)\b")
# "don't paint it until it's bent", "drill it, but not until it's cut": a step put off is still
# asked for, after the clause ("paint it after it's bent"); no step is taken back. Waiting,
# hurrying and the like are no step put off ("don't stop until it shines").
_PUT_OFF = re.compile(
    r"\b(?:don't|do not|dont|never)\s+"
    r"(?!(?:stop|wait|worry|rush|hurry|go|start|begin|move|touch|forget|leave)\b)"
    r"(?P<step>[^,.;:!?]+?)\s+(?:until|till|'til)(?: after)?\s+(?P<when>[^,.;:!?]+)"
)
_NOT_UNTIL = re.compile(r"\bnot\s+(?:until|till|'til)(?: after)?\s+(?P<when>[^,.;:!?]+)")
# The whole of it done: "it's all put together", "everything is finished" (after every step).
_ALL_MADE = re.compile(
    r"(?:(?:it'?s|it is|it'?s been|it has been|they'?re|they are) all (?:put together|assembled|made|"
    r"finished|done|built)|(?:it'?s|it is|it'?s been|it has been) (?:put together|assembled)|"
    r"everything(?:'s| is| has been) (?:put together|assembled|made|finished|done|built|in place)|"
    r"the whole thing(?:'s| is| has been) (?:put together|assembled|made|finished|done|built))"
)
# Put off until it is done: the rest first ("don't paint it until it's done").
_DONE_UNTIL = re.compile(
    r"(?:it'?s|it is|everything'?s|everything is|they'?re|they are)(?: all)? "
    r"(?:done|finished|made|built|ready)"
)
# "hold off on the drilling until ...", "no lettuce until after the ham": "don't ... until"
_HOLD_OFF = re.compile(
    r"\b(?:hold off(?: on)?|(?<![a-z] )no(?! (?:need|point|reason|rush|hurry|more|way|problem|worries)\b))"
    r"\s+(?=[^,.;:!?]+?\s+(?:until|till|'til)\b)"
)
# "don't cut it before the top slice is on": cut it after
_NOT_BEFORE = re.compile(
    r"(?:\b(?:don't|do not|dont)|(?<!\bwe )(?<!\bi )(?<!\bthey )(?<!\byou )\bnever)\s+"
    r"(?!(?:stop|wait|worry|rush|hurry|go|start|begin|move|touch|forget|leave)\b)"
    r"(?P<step>(?:(?!\b(?:until|till|'til)\b)[^,.;:!?])+?)\s+before\s+"
    r"(?P<when>[^,.;:!?]+?)(?=\s+or\b|[,.;:!?]|$)"
)
# A step put off until no step but something else: "put anything on it"
_ANYTHING = re.compile(
    r"(?:put|add|do|place) (?:anything|anything else|something|nothing)"
    r"(?: (?:on|to|with|onto) (?:it|them|that|the [a-z]+))?"
)
# The cost of not doing it so: "..., or it'll all fall apart", no step.
_OR_ELSE = (
    r",?\s+or (?:else )?(?:it'll|it will|it would|it might|it could|they'll|they will|you'll|"
    r"everything will|it all|someone|somebody)\b"
)


@lru_cache(maxsize=16)
def _or_else_re(verbs: frozenset[str]) -> re.Pattern[str]:
    """ "..., or it'll jam" up to the next step: "and then", "then", ", and", or "and" with one of
    the domain's `verbs` ("or it'll dry out and cut it in half": the cut stays)."""
    verb = "|".join(sorted(verbs)) or "(?!x)x"
    return re.compile(
        rf"{_OR_ELSE}(?:(?!\b(?:and then|then)\b|, and\b|\band (?:{verb})\b)[^.;:!?])*"
    )


# ... until the person says so: held back for now, not put off ("don't drill until I tell you").
# "until right before the top slice" is a place, which the plan edits read.
_SAY_SO = re.compile(
    r"^(?:i|i'[a-z]+|we|we'[a-z]+|you hear|you get the|told|further notice|then|later|"
    r"(?:right |just )?before)\b"
)


def _run_on(domain: Domain, text: str) -> str:
    """ "cut it drill it bend it no not bend it": speech with no punctuation, cut where an
    instruction ends on its object and the next begins with a verb or a correction."""
    verbs = "|".join(sorted(domain.verbs)) or "(?!x)x"
    return re.sub(rf"\b(it|them)\s+(?=(?:{verbs}|no|not|wait|sorry|actually)\b)", r"\1, ", text)


def _left_undone(domain: Domain, text: str) -> str:
    """ "leave it uncut" as what it asks: "don't cut it" (a step of the domain's taken out);
    "don't paint it until it's bent" as "paint it after it's bent"."""

    def undone(m: re.Match[str]) -> str:
        word = m[2]
        stems = [word, word[:-2], word[:-1], word[:-3]] if word.endswith("ed") else [word]
        verb = next((w for w in stems if w in domain.verbs or _find_spans(domain, w)), None)
        return f"don't {verb} {m[1]}" if verb else m[0]

    def put_off(m: re.Match[str]) -> str:
        when = m["when"]
        if _SAY_SO.match(when):  # "until I tell you": held back, as "don't" says
            return m[0]
        step = m.groupdict().get("step")
        if step and _ANYTHING.fullmatch(step):
            done = re.fullmatch(r"(it|the [a-z]+)(?:'s| is) ([a-z]+ed)", when)
            if done:  # "don't put anything on the bread until it's toasted": get it toasted
                return f"get {done[1]} {done[2]}"
            if not _SUBJECT.match(when):
                return m[0]  # "don't add anything until the saw stops": as said
            # "don't put anything on it until you've spread the butter": the butter first
            return _SUBJECT.sub("", when)
        if _ALL_MADE.fullmatch(when) or _DONE_UNTIL.fullmatch(when):
            # "... until it's all put together", "don't paint it until it's done": last
            return f"{step} last" if step else "last"
        return f"{step} after {when}" if step else f"after {when}"

    def not_before(m: re.Match[str]) -> str:
        step, when = m["step"], m["when"]
        said_so = r"(?:i|we)(?:'ve| have)? (?:tell|told|say|said|give|gave|signal|ask|asked|let)\b"
        if re.match(rf"{said_so}|you hear|further notice", when):
            return m[0]  # "don't cut it before I tell you": held back
        if _COMINGS_GOINGS.match(when):
            return m[0]  # "don't do anything before I come back": as said
        if _ANYTHING.fullmatch(step):  # "don't put anything on it before the butter"
            return _SUBJECT.sub("", when)
        if re.search(r"\b(?:yourself|myself)\b", step) or re.match(
            r"(?:bother|mind|think|know|care|worry|hesitate|panic|let|make a mess|take (?:too )?long)\b",
            step,
        ):
            return m[0]  # "don't let it cool before ...", "don't cut yourself before lunch"
        return f"{step} after {when}"

    text = _or_else_re(domain.verbs).sub(" ", text)
    # "once they're done deburr them": the clause ends at its state
    text = re.sub(
        r"\b(once|when|after|as soon as) (it'?s|they'?re|it is|they are) (done|finished|ready)\b"
        r"(?!,| [a-z]+ing\b| for\b| with\b)",
        r"\1 \2 \3,",
        text,
    )
    text = _HOLD_OFF.sub(
        lambda m: (
            "don't do " if re.match(r"(?:the |any )?[a-z]{3,}ing\b", text[m.end() :]) else "don't "
        ),
        text,
    )
    # "toast it, but not until it's all put together": toast it last
    text = re.sub(
        rf",?\s*(?:but )?not (?:until|till|'til)(?: after)? {_ALL_MADE.pattern}\b", " last", text
    )
    text = _NOT_UNTIL.sub(put_off, _PUT_OFF.sub(put_off, _NOT_BEFORE.sub(not_before, text)))
    text = re.sub(rf"\b(?:after|once|when|as soon as) {_ALL_MADE.pattern}\b", "last", text)
    return _LEFT_UNDONE.sub(undone, text)


def _strip_hows(domain: Domain, sentence: str) -> str:
    """The sentence without what only says how or why a step is done."""
    after, before = _instrument_res(domain.instruments)
    parts = re.split(r"(,|\band then\b|\bthen\b|\band\b)", sentence)
    parts = [before.sub("", p.strip()) if i % 2 == 0 else p for i, p in enumerate(parts)]
    text = re.sub(r"\s+", " ", _PURPOSE.sub("", after.sub("", " ".join(parts)))).strip()
    for start, end, verb in reversed(clauses.purpose_infinitives(text)):
        if verb not in domain.verbs:  # "... to keep it fresh": why, not what
            text = (text[:start] + text[end:]).strip()
    return re.sub(r"\s+", " ", text)


@lru_cache(maxsize=16)
def _request_res(task_nouns: tuple[str, ...]) -> tuple[re.Pattern[str], re.Pattern[str]]:
    """ "a ham sandwich" as a whole item, and "could you make me a ham sandwich" before steps."""
    nouns = "|".join(task_nouns) or "(?!x)x"
    whole = re.compile(
        r"^(?:(?:make|prepare|build|fix|get|have|want|like|need)\s+)?(?:(?:me|us)\s+)?"
        rf"(?:a|an|my|one|some)\s+(?:[a-z]+\s+){{0,3}}(?:{nouns})$"
    )
    # Removed before splitting, or its "and" would split it into steps.
    clause = re.compile(
        r"^(?:[a-z',]+\s+){0,4}?(?:make|prepare|build|fix|get|have|want|like|need)\s+(?:(?:me|us)\s+)?"
        rf"(?:a|an|my|one|some)\s+(?:[a-z]+\s+){{0,5}}?(?:{nouns})\b[ ,:]*"
    )
    return whole, clause


_REQUEST_VERBS = frozenset(
    ["make", "prepare", "fix", "build", "get", "help", "do", "want", "like", "love", "need",
     "have"]
)  # fmt: skip


DETERMINERS = frozenset(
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
    if len(re.findall(r"(?:^|\s)\d{1,2}\)\s", t)) >= 2:  # "1) saw to 400 2) face it 3) drill"
        t = re.sub(r"(?:^|\s)(?:step\s+)?\d{1,2}\)\s+", ". ", t)
    t = re.sub(r"[\"()\[\]{}*_#]", " ", t)
    t = re.sub(r"\bprior to\b", "before", t)
    t = re.sub(r"\s+[-–—]+\s+", ", ", t)  # a dash between words is a pause
    t = re.sub(r"\s*:\s*", ": ", t)  # a colon ends a request ("a ham sandwich: bread, ...")
    t = re.sub(r"(?m)^\s*(?:\d+[.)]|[-•])\s+", ". ", t)  # numbered or bulleted lists
    t = re.sub(r"\s+", " ", t)
    return t.strip(" ,")


def _said(domain: Domain, text: str) -> str:
    """The text normalized, with a thing's "'s" that says how it stands read as "is" ("the
    bread's on the plate"; "it's" stays as said)."""
    said_is, _ = _stands_res(domain.stand_things, domain.stand_places)
    return said_is.sub(r"\1 is ", normalize(text))


def words(text: str) -> list[str]:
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
        # Inflected forms name the skill too ("drilling", "cutting", "tomatos").
        _TERM_CACHE[term] = re.compile(
            rf"(?<![a-z0-9])(?:{term})(?:s|es|ed|d|ing|ting|ning)?(?![a-z0-9])"
        )
    return _TERM_CACHE[term]


def _is_number(word: str) -> bool:
    return parse_number(word) is not None or bool(re.fullmatch(r"m\d+(?:\.\d+)?", word))


def _value_words(domain: Domain) -> frozenset[str]:
    """Words that carry slot values (choices, units): details of a step, not requests."""
    found: set[str] = set()
    for skill in domain.skills.values():
        for slot in skill.slots:
            v = slot.validator
            for w in (*v.choices, *v.synonyms, *v.units):
                found.update(words(w))
                found.update(w2 + "s" for w2 in words(w))
    return frozenset(found)


_VOCABULARY: dict[int, tuple[Domain, frozenset[str], frozenset[str]]] = {}


def _said_part(term: str) -> str:
    """A term's pattern without its negative lookaheads: "cut(?! (?:a )?threads?)" says "cut";
    "threads" is a word it must not be followed by, no word of the domain."""
    out, i = [], 0
    while i < len(term):
        if term.startswith("(?!", i):
            depth = 0
            while i < len(term):
                depth += {"(": 1, ")": -1}.get(term[i], 0) if term[i - 1 : i] != "\\" else 0
                i += 1
                if depth == 0:
                    break
            continue
        out.append(term[i])
        i += 1
    return "".join(out)


def _vocabulary(domain: Domain) -> tuple[frozenset[str], frozenset[str]]:
    """(words a typo is corrected to, words never corrected): the domain's words and forms."""
    cached = _VOCABULARY.get(id(domain))
    if cached is not None and cached[0] is domain:
        return cached[1], cached[2]
    base: set[str] = set(domain.verbs | domain.nouns) | set(_STRUCTURE_WORDS)
    for skill in domain.skills.values():
        for term in skill.terms:
            base.update(w for w in re.findall(r"[a-z]{3,}", _said_part(term)))
    for group in domain.groups.values():
        for term in group.terms:
            base.update(w for w in re.findall(r"[a-z]{3,}", _said_part(term)))
    base |= {w for w in _value_words(domain) if len(w) >= 3}
    # a tool's name is no word to correct towards ("braze" stays, though the brake bends)
    base -= {w for tool in domain.instruments for w in tool.split()} - domain.verbs - domain.nouns
    known = set(base) | set(domain.fillers) | set(DETERMINERS)
    known |= {w + suffix for w in base for suffix in ("s", "es", "d", "ed", "ing", "r")}
    _VOCABULARY[id(domain)] = (domain, frozenset(base), frozenset(known))
    return frozenset(base), frozenset(known)


@lru_cache(maxsize=1)
def _english_words() -> frozenset[str]:
    """Whole English words of the shared sentence encoder's vocabulary (WordPiece, 30k).

    A word listed there is a real word ("make", "once", "jam"), never a typo to correct.
    """
    path = model_path() / "vocab.txt"
    return frozenset(w for w in path.read_text("utf-8").split() if w.isalpha() and w.islower())


def _edits1(a: str, b: str) -> bool:
    """True when b is one insertion, deletion, substitution or swap away from a."""
    if abs(len(a) - len(b)) > 1 or a == b:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        if len(diff) == 1:
            return True
        return (
            len(diff) == 2
            and diff[1] == diff[0] + 1
            and a[diff[0]] == b[diff[1]]
            and a[diff[1]] == b[diff[0]]
        )
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    return any(long_[:i] + long_[i + 1 :] == short for i in range(len(long_)))


def correct_typos(domain: Domain, text: str) -> str:
    """Words one edit away from exactly one domain word become it ("chese" -> "cheese").

    Words of three letters are corrected only by a swap or a missing letter ("teh", "bnd"),
    so that "jam" never turns into "ham"; a word that is a domain word or a form of one stays.
    """
    base, known = _vocabulary(domain)

    def fix(m: re.Match[str]) -> str:
        w = m.group(0)
        if w in domain.misspellings:
            return domain.misspellings[w]
        if w in known or len(w) < 3 or _is_number(w) or w in _english_words():
            return w
        cands = [b for b in base if _edits1(w, b)]
        if len(w) == 3:
            cands = [b for b in cands if len(b) == 4 or sorted(b) == sorted(w)]
        if len(cands) > 1:  # "thne": "then" (a swap) over "the" (a letter more)
            cands = [b for b in cands if len(b) == len(w)]
        return cands[0] if len(cands) == 1 else w

    return re.sub(r"[a-z]+", fix, text)


@dataclass
class _Item:
    """One piece of an utterance between separators, and what it turned out to be."""

    text: str
    verb: str = ""  # the verb that carries over to later list items
    spans: tuple[_Span, ...] = ()
    leftover: tuple[str, ...] = ()
    negated: bool = False
    before_previous: bool = False
    # more of the same "before that": "before that, drill and deburr the holes" (the deburring)
    before_run: bool = False
    asked: bool = False  # its sentence asks for something ("can I have ...", "... too")
    sentence: int = 0
    # "answer": its sentence answers the person's own question ("What do I feel like? Ham, I
    # think."), a choice whose step is the one said later when it is said again; "asked": a
    # question or a wish before the steps ("Could you add ham?", "I want it bent"), the same
    # unless the later sentence goes on from it ("Then cut it in half.")
    answer: str = ""
    rank: int = 0  # -1: said to come first, +1: said to come last
    # it says only where a step goes ("the lettuce comes first"): said before, it moves there
    moved: bool = False
    # its sentence goes on from the one before ("Then drill it."): no step said again
    continues: bool = False
    take_back: bool = False  # this item replaces the step before it
    action: bool = False  # the parser reads it as an instruction (starts with a verb)
    relation: tuple[str, str] = ("", "")  # ("after"|"before", anchor words)
    restated: bool = False  # "maybe some tomato, yeah tomato": said again, not again added
    only: bool = False  # "don't fasten it, just bend it": "just" names a step, adds none twice
    made: bool = False  # named only by what its skill makes ("two holes": DomainSkill.makes)
    # (sentence, pair, part) in a temporal clause pair (_ordered_chunks); part "" for none.
    # parse_steps keys a place and what goes on it the same way: (-2, n, "sub" | "after").
    clause: tuple[int, int, str] = (-1, -1, "")


def _made_spans(domain: Domain, item: str) -> list[_Span]:
    """Where `item` names what a skill makes ("two holes": drill-hole), for a piece that names
    no skill's words and has no other content; one span, the first such word."""
    for skill in domain.skills.values():
        for word in skill.makes:
            m = re.search(rf"\b{re.escape(word)}\b", item)
            if m:
                return [_Span(m.start(), m.end(), skill.name)]
    return []


def analyse(domain: Domain, item: str) -> tuple[list[_Span], list[str]]:
    """The domain spans an item names and its leftover content words."""
    spans = _find_spans(domain, item)
    rest = _outside(item, spans)
    values = _value_words(domain)
    leftover = [
        w
        for w in words(rest)
        if w not in domain.fillers
        and not (w.endswith("ing") and {w[:-3], w[:-3] + "e", w[:-4]} & domain.fillers)
        and not (w.endswith("ed") and {w[:-2], w[:-1]} & domain.fillers)
        and w not in values
        and w not in DETERMINERS
        and not _is_number(w)
        and not NEGATION.fullmatch(w)
    ]
    return spans, leftover


_NAMING: dict[int, tuple[Domain, dict[str, tuple[str, str]]]] = {}


def _naming_words(domain: Domain) -> dict[str, tuple[str, str]]:
    """Words that name one skill or group alone ("bread", "ham", "cut"): word -> (target,
    phonetic key). The key is Metaphone's (jellyfish), which hears "bred" as "bread" (BRT)."""
    cached = _NAMING.get(id(domain))
    if cached is not None and cached[0] is domain:
        return cached[1]
    naming = {}
    for w in sorted(_vocabulary(domain)[0]):
        spans = _find_spans(domain, w)
        if len(spans) == 1 and (spans[0].start, spans[0].end) == (0, len(w)):
            naming[w] = (spans[0].target, jellyfish.metaphone(w))
    _NAMING[id(domain)] = (domain, naming)
    return naming


def _sounds_like(domain: Domain, word: str, loose: bool) -> str | None:
    """The domain word `word` sounds like, when one target does: the same phonetic key (of
    two sounds or more), or (`loose`) one sound apart from a key of three or more ("red" /
    "bread": the first sound lost, as Whisper loses it)."""
    naming = _naming_words(domain)
    key = jellyfish.metaphone(word)
    if word in naming or len(word) < 3 or not key:
        return None
    hits = {n: t for n, (t, k) in naming.items() if k == key and len(k) >= 2}
    if not hits and loose:
        hits = {
            n: t
            for n, (t, k) in naming.items()
            if len(k) >= 3 and jellyfish.levenshtein_distance(k, key) == 1
        }
    return min(hits) if len(set(hits.values())) == 1 else None


def _hidden_word(domain: Domain, word: str) -> str | None:
    """A domain word of three sounds or more said inside a word that is none ("nantamado":
    "then tomato" run together)."""
    naming = _naming_words(domain)
    hits: dict[str, str] = {}
    for i in range(3, len(word) - 2):
        for part in (word[:i], word[i:]):
            key = jellyfish.metaphone(part)
            hits |= {n: t for n, (t, k) in naming.items() if k == key and len(k) >= 3}
    return min(hits) if len(set(hits.values())) == 1 else None


def _rime(word: str) -> str:
    """The letters from the first vowel on ("bread" -> "ead")."""
    m = re.search(r"[aeiouy]", word)
    return word[m.start() :] if m else word


def _rhyme(domain: Domain, word: str) -> str | None:
    """The domain word `word` rhymes with: the same letters from the first vowel on, and its
    key is that word's with the first sound replaced or one more put before it ("spread" /
    "bread": SPRT / BRT). Whisper hears a list's first "bread" as "spread" when the prompt's
    own words ("spread butter") prime it."""
    naming = _naming_words(domain)
    key = jellyfish.metaphone(word)
    hits = {
        n: t
        for n, (t, k) in naming.items()
        if len(k) >= 3
        and k != key
        and key.endswith(k[1:])
        and len(key) <= len(k) + 1
        and _rime(n) == _rime(word)
    }
    return min(hits) if len(set(hits.values())) == 1 else None


_OBJECTLESS: dict[int, tuple[Domain, frozenset[str]]] = {}


def _objectless_verbs(domain: Domain) -> frozenset[str]:
    """Domain verbs that name a skill only with their object ("spread" needs butter), and
    rhyme with a domain word: alone, or before another skill's thing ("Spread tomato,
    lettuce, ..."), they may be that word misheard."""
    cached = _OBJECTLESS.get(id(domain))
    if cached is not None and cached[0] is domain:
        return cached[1]
    naming = _naming_words(domain)
    verbs = frozenset(v for v in domain.verbs if v not in naming and _rhyme(domain, v))
    _OBJECTLESS[id(domain)] = (domain, verbs)
    return verbs


def hear_again(domain: Domain, text: str) -> str:
    """Undo speech recognition's usual slips before the text is cut into steps.

    - "than" with no comparative is "then" ("bread than lettuce");
    - two words that together sound as one domain word does, and that no verb follows, are
      that word run apart ("let us" for "lettuce"; "let us add ham" stays): joined, so the
      step is asked about as the word they sound like;
    - a verb that names a skill only with its object ("spread" needs butter) and rhymes with a
      domain word, followed straight by another skill's thing with no article ("spread
      tomato"), is its own item ("spread, tomato"), asked about as the word it rhymes with.
    Typed text rarely holds any of these: "spread the cheese" or "spread some jam" stay.
    """
    if re.search(r"\bthan\b", text) and not clauses.compares(text):
        text = re.sub(r"\bthan\b", "then", text)
    naming = _naming_words(domain)
    english = _english_words()
    keys = {k: n for n, (_, k) in naming.items() if len(k) >= 3}
    tokens = list(re.finditer(r"[a-z']+", text))
    joined_at = len(text) + 1  # start of the last pair joined: pairs never overlap
    for m1, m2 in list(pairwise(tokens))[::-1]:
        a, b = m1.group(0), m2.group(0)
        joined = a + b
        if m2.end() > joined_at or text[m1.end() : m2.start()] != " ":
            continue
        if jellyfish.metaphone(joined) not in keys or a in naming or b in naming:
            continue
        if a in domain.verbs or a in ("be", "is", "was", "are", "to"):
            continue  # "file it" is filing, not a run-apart "fold"; "be oiled" is no "bolt"
        if b in ("a", "an", "the"):  # "half a slice" is no run-apart "half"
            continue
        if b in ("it", "them"):  # "blue it" is bluing it, no run-apart "bolt"
            continue
        if joined in english or _find_spans(domain, text[m1.start() : m2.end()]):
            continue
        after = re.match(r" ([a-z]+)", text[m2.end() :])
        if after and clauses.verb_at(text, m2.end() + 1):
            continue
        sep = "," if after else ""
        text = text[: m1.start()] + joined + sep + text[m2.end() :]
        joined_at = m1.start()
    for verb in _objectless_verbs(domain):
        for m in list(re.finditer(rf"(?<![a-z']){verb} (?=[a-z])", text))[::-1]:
            spans = _find_spans(domain, text[m.start() :])
            if spans and spans[0].start == len(verb) + 1 and spans[0].target != "group:" + verb:
                text = text[: m.start() + len(verb)] + "," + text[m.start() + len(verb) :]
    return text


def _replace_word(text: str, word: str, by: str) -> str:
    return " ".join(re.sub(rf"(?<![a-z0-9']){re.escape(word)}(?![a-z0-9'])", by, text).split())


def _near_target(domain: Domain, item: _Item) -> str | None:
    """The one skill or group ("group:<name>") an unknown step's words come close to, or None.

    The words no domain skill explains are read again. One that is no English word is noise
    ("nant cheese") or hides a domain word ("nantamado"); one that sounds like a domain word is
    that word ("bred": bread, as speech recognition mishears it; "red", one sound off, only
    when it is neither a verb nor a noun: "paint the part" is not "bend", "olives" are not
    "halves"); an adjective or adverb the domain has no use for is dropped ("the under slice"),
    and so is a leading verb the domain lacks ("slap some cheese on it"). When what is left
    names exactly one skill or group, the dialog asks whether it is meant instead of taking
    the step as unknown.
    """
    if item.negated or not item.leftover:
        return None
    _, known = _vocabulary(domain)
    english = _english_words()
    text = item.text
    rest = []
    for w in dict.fromkeys(item.leftover):
        if w in english or w in known or _sounds_like(domain, w, loose=False):
            rest.append(w)
        else:
            text = _replace_word(text, w, _hidden_word(domain, w) or "")
    tags = {t: (pos, dep) for t, pos, dep in clauses.word_tags(text)} if text and rest else {}
    for w in rest:
        pos, dep = tags.get(w, ("", ""))
        heard = _sounds_like(domain, w, loose=pos not in ("VERB", "AUX", "NOUN", "PROPN"))
        if heard is None and item.text.split() == [w] and w in _objectless_verbs(domain):
            heard = _rhyme(domain, w)  # "Spread." alone: a misheard "Bread."
        if heard is None and (dep, pos) in (("amod", "ADJ"), ("advmod", "ADV")):
            heard = ""
        if (
            heard is None
            and item.action
            and list(dict.fromkeys(item.leftover)) == [w]
            and text.startswith(w)
            and (pos, dep) == ("VERB", "ROOT")
        ):
            # The one word left is a verb the domain lacks, on a thing it names ("slap some
            # cheese on it", "chuck a slice of bread down"): maybe another way to say that
            # thing's skill, maybe not ("melt the cheese"); asked.
            heard = ""
        if heard is None:
            return None
        text = _replace_word(text, w, heard)
    spans, leftover = analyse(domain, text)
    targets = {s.target for s in spans}
    if leftover or len(targets) != 1 or NEGATION.search(_outside(text, spans)):
        return None
    return targets.pop()


def _outside(text: str, spans: Sequence[_Span]) -> str:
    """`text` with the spans blanked out."""
    for span in reversed(spans):
        text = text[: span.start] + " " + text[span.end :]
    return text


class _Answer(str):
    """A sentence that answers the question before it (`_sentences`)."""


class _Asked(str):
    """A question kept as a request (`_sentences`): "Could you add ham? Bread, ham, bread." """


def _alternatives_answered(question: str, answer: str) -> bool:
    """ "Weld or bolts? Bolts, ...": a question of a few words offering alternatives, and a
    sentence that starts with one of them."""
    options = re.fullmatch(r"((?:[a-z']+ ){0,3}[a-z']+) or ((?:[a-z']+ ){0,3}[a-z']+)", question)
    first = re.match(r"[a-z']+", answer)
    if not options or not first:
        return False
    said = {w for o in options.groups() for w in o.split()[-1:]}
    return word_stem(first[0]) in {word_stem(w) for w in said}


def word_stem(word: str) -> str:
    """A word without its inflection ("toasted", "toasts" and "toast"; "tapping" and "tap")."""
    for suffix in ("ing", "ed", "es", "s"):
        if word.endswith(suffix) and len(word) - len(suffix) >= 3:
            word = word[: -len(suffix)]
            break
    if len(word) > 3 and word[-1] == word[-2]:
        word = word[:-1]
    return word.rstrip("e")


def _sentences(text: str) -> list[str]:
    """The sentences of an utterance, without the questions that are no steps.

    "Butter? No, skip the butter." and "bread, cheese? no, ham": a question followed by an
    answer is the person thinking aloud; its last item is not a step, and the answer's
    yes/no is not either. "Is there mustard?" asks the robot; it is no step. The sentence
    after an answered question is an `_Answer`.
    """
    # a decimal point ("a 6.5 mm hole") ends no sentence
    sentence = r"(?:[^.;!?]|(?<=\d)\.(?=\d))+[.;!?]*"
    parts = [p.strip() for p in re.findall(sentence, text) if p.strip(" .;!?,")]
    out: list[str] = []
    answered_before = False
    for i, part in enumerate(parts):
        question = part.rstrip().endswith("?")
        body = part.rstrip(" .;!?")
        nxt = parts[i + 1] if i + 1 < len(parts) else ""
        answered = (
            question
            and bool(nxt)
            and (
                bool(_ANSWER.match(nxt.lstrip(" ,")))
                or bool(_WH.match(body))
                or _alternatives_answered(body.strip(), nxt.lstrip(" ,"))
            )
        )
        answer, answered_before = answered_before, answered
        if question and _ASKS_ABOUT.match(body.strip()):
            continue
        if question and re.match(
            r"(?:is there )?any chance (?!of\b|you\b|you'|we\b)", body.strip()
        ):
            continue  # "any chance the bread is fresh?" asks; "any chance of a bread, ...?" orders
        if question:  # "..., then butter, and can you reach the tomatoes?": the steps stay
            head, sep, tail = body.rpartition(",")
            if sep and _ASKS_ROBOT.match(re.sub(r"^(?:and|then|so|but) ", "", tail.strip(" ,"))):
                body, question, answered = head, False, False
        if answered:
            pieces = re.split(r",|\bthen\b|\band\b", body)
            body = ",".join(pieces[:-1]) if len(pieces) > 1 and not _WH.match(body) else ""
        answered_before = answered
        if i > 0 and parts[i - 1].rstrip().endswith("?"):
            # "Can you see the plate? Good, bread on it": the answer, or a thanks for it
            body = _ANSWER.sub("", _ACK.sub("", body.lstrip(" ,")))
        if body.strip(" ,"):
            out.append(_Answer(body) if answer else _Asked(body) if question else body)
    return out


# After the task's noun, what is to be done to it: "(get) the bracket anodized", "the sandwich
# lightly toasted", "the part bent to 90".
_DONE_TO_IT = re.compile(
    r"(?:\s+(?:(?:is|are|needs?|has|have|should|must) (?:to )?be|gets?|"
    r"(?:is|are|was|were|(?:has|have) been)(?: (?:then|also|now))?))?"  # "the part is galvanized"
    r"(?:\s+(?!(?:i|you|we|he|she|they|it|is|are|was|were|will|has|have|had)\b)[a-z]+)?"
    rf"\s+(?:{_STATES}[a-z]+ed|cut|bent)"
    r"(?:\s+(?:in|with|on|onto|into|to|for|at|by|until|before|after)\b.*)?\s*$"
)


def _drop_request(domain: Domain, segment: str) -> str:
    """The segment without the request for the task itself ("i'd like a ham sandwich").

    The clause naming the task (its noun, "sandwich", "job") is a request when it does not
    start with an action on it ("cut the sandwich", "wrap the sandwich" are steps); the
    request runs to the end of the noun's phrase ("a sandwich with ham and mustard") and takes
    the rest of its clause along when that holds no step ("let's make a sandwich together").
    """
    if not domain.task_nouns:
        return segment
    nouns = "|".join(domain.task_nouns)
    found = re.search(rf"\b(?:{nouns})s?\b", segment)
    if not found:
        return segment
    bounds = [m.end() for m in re.finditer(r",|\b(?:and then|then)\b", segment[: found.start()])]
    lo = bounds[-1] if bounds else 0
    nxt = re.search(r",|\b(?:and then|then)\b", segment[found.end() :])
    hi = found.end() + nxt.start() if nxt else len(segment)
    # "do me a favor and deburr the part": the noun's own conjunct is the clause when it acts.
    for conj in reversed(list(re.finditer(r"\band\b", segment[lo : found.start()]))):
        rest = segment[lo + conj.end() : hi].strip(" ,")
        if rest and (rest.split()[0] in domain.verbs or clauses.starts_with_action(rest)):
            lo += conj.end()
            break
    clause = segment[lo:hi]
    if _DONE_TO_IT.match(segment[found.end() : hi]):
        return segment  # "get the bracket anodized": work done to the thing, no request
    if any(sp.start <= found.start() - lo < sp.end for sp in _find_spans(domain, clause)):
        return segment  # "cut the sandwich", "screw the parts together": a skill names it
    stripped = LEAD_STRIP.sub("", clause.strip(" ,")).strip(" ,")
    first = stripped.split()[0] if stripped else ""
    parts = stripped.split()
    second = parts[1] if len(parts) > 1 else ""
    acts_on_it = second in DETERMINERS or second in ("it", "this", "my", "your", "our")
    # "rustle me up a sandwich", "whip up a sandwich": made for someone, whatever the verb
    third = parts[2] if len(parts) > 2 else ""
    for_someone = second in ("me", "us") or (second == "up" and third in DETERMINERS | {"me", "us"})
    if (
        not for_someone
        and first not in _REQUEST_VERBS
        and first not in ("for", "with", "about")
        and (acts_on_it or clauses.starts_with_action(stripped))
    ):
        return segment  # "toast the sandwich": an action on it
    end = found.end()
    rest = segment[end:hi]
    # "a sandwich with ham and mustard", "a job for you", "together": all the request's.
    if re.match(r"\s*(?:with|without|for|of|to|that)\b", rest) or (
        not _find_spans(domain, rest) and not clauses.starts_with_action(rest.strip(" ,"))
    ):
        end = hi
    return (segment[:lo] + " " + segment[end:]).strip(" ,")


# Handing the result over ("before you bring it over"): the person's time, no step of the task.
_DELIVER = re.compile(r"^(?:bring|take|carry|hand|give|serve|pass)\s+(?:it|them|that)\b")
# What is done, said of no step: "once it's done" only says when.
_JUST_DONE = re.compile(
    r"^(?:it|they|that|this|the [a-z]+|[a-z]+)(?:'s|'re| is| are) (?:all )?(?:done|finished|ready)$"
)
# The person's comings and goings: "before you go home", "after I get back" say only when.
_COMINGS_GOINGS = re.compile(
    r"^(?:(?:you|i|we|they)(?:'ve| have)? )?(?:go(?:es)? home|"
    r"leave(?! (?:it|them|that|the [a-z]+) (?:to|in|on|for|out|off)\b)|left$|"
    r"head (?:off|home|out)|clock off|knock off|finish (?:for the day|up(?! the\b| it\b))|"
    r"go (?:to|for) (?:lunch|a break)|"
    r"(?:have|take|had|taken) (?:my |a )?(?:lunch|break|coffee|tea|look)|eaten|"
    r"finish(?:ed)? my [a-z]+|get back|come back|(?:eat|serve) (?:it|them))\b"
)


def _ordered_chunks(domain: Domain, sentence: str) -> list[tuple[str, str, int]]:
    """A sentence's chunks in the order they happen ("butter it after you place it" reversed),
    each with its part in a temporal clause pair: "" (none), "sub" (the subordinate clause, a
    step that may only be the reference: "before you put the top slice on, add lettuce" says
    where the lettuce goes), or "after"/"before" (the main clause, and where it goes against
    the subordinate clause's step), and the pair's number in the sentence."""
    chunks = re.split(r",?\s*\b(?=(?:and then|then|after that|next)\b)", sentence)
    out: list[tuple[str, str, int]] = []
    for chunk in chunks:
        # "drill it, but only after it's cut": the "but" joins no second step
        chunk = re.sub(_BUT_WHEN, " ", chunk).strip(" ,")
        if not chunk:
            continue
        parts = (
            clauses.temporal_parts(chunk)
            if re.search(r"\b(?:after|before|once|when|until)\b", chunk)
            else None
        )
        if parts is None:
            out.append((chunk, "", -1))
            continue
        first, then = (
            # "after it's been cut": what is done to the thing, as "it is cut" says it
            re.sub(
                r"(?:\s(?:is|has|have|had|was|were)|'s|'ve|'re) been\b",
                " is",
                re.sub(
                    r"\b(they|these|those)(?:'ve| have| had| were|'re) been\b",
                    r"\1 are",
                    re.sub(r"\b(it|that)'s\b", r"\1 is", _SUBJECT.sub("", p.strip(" ,"))),
                ),
            )
            for p in (parts.first, parts.then)
        )
        # "after you place it": "it" is what the main clause acts on ("the bread").
        pair = [first, then]
        for k in (0, 1):
            a, b = pair[k], pair[1 - k]
            if _PRONOUN.search(a) and not _find_spans(domain, a):
                # "it" is the thing acted on: a shared word of the domain ("the bread") when
                # the other clause has one, else that clause's object.
                spans_b = _find_spans(domain, b)
                grouped = [sp for sp in spans_b if sp.target.startswith("group:")]
                acted = [
                    g
                    for sp in spans_b
                    if sp.target in domain.skills
                    for g in domain.skills[sp.target].acts_on
                ]
                if grouped:
                    obj = b[grouped[0].start : grouped[0].end]
                else:  # "spread butter on the bread once you placed it": what butter acts on
                    obj = acted[0] if acted else clauses.main_object(b)
                if obj and not _PRONOUN.search(obj) and len(obj.split()) <= 3:
                    pair[k] = _PRONOUN.sub(obj, a, count=1)
        sub = first if parts.clause_first else then
        if parts.tail and not (
            _targets(domain, parts.tail) - _targets(domain, then if parts.clause_first else first)
        ):
            # "drill it before you bend it, 6 mm holes": more about the main clause's step
            pair[0 if not parts.clause_first else 1] += ", " + parts.tail
            parts = replace(parts, tail="")
        if parts.lead:
            out.append((parts.lead, "", -1))
        # "make sure it's cut before you bring it over": only a time; so is what a step goes
        # on until ("buff it until it shines", "don't stop until it's fully bent")
        if (
            parts.mark == "until"
            or _DELIVER.match(sub)
            or _COMINGS_GOINGS.match(sub)
            or _JUST_DONE.match(sub)
        ) and not _find_spans(domain, sub):
            out.append((then if parts.clause_first else first, "", -1))
            if parts.tail:
                out.append((parts.tail, "", -1))
            continue
        n = len(out)
        if parts.clause_first:
            out += [(pair[0], "sub", n), (pair[1], "after", n)]
        else:
            out += [(pair[0], "before", n), (pair[1], "sub", n)]
        if parts.tail:
            out.append((parts.tail, "", -1))
    return out


def _joins_unknown(domain: Domain, items: list[_Item], sentence: int, piece: str) -> bool:
    """True when `piece`, said after "and", is a second thing of the unknown step before it
    ("sprinkle salt and pepper over the tomato"): a bare thing no skill names, where the step
    before is an action no skill covers. "drizzle honey and add ham", "sprinkle salt and ham"
    are two steps."""
    if not items or items[-1].sentence != sentence:
        return False
    last = items[-1]
    if last.spans or not last.action or last.negated or last.take_back:
        return False
    if re.search(r"\b(?:it|them)$", last.text):
        return False  # "toast it and serve": the verb's object is said, another step follows
    head = re.split(r"\s+(?:on|onto|over|in|into|to|at|across|around|with)\b", piece)[0]
    return (
        len(head.split()) <= 3
        and head.split()[0] not in domain.verbs
        and not _find_spans(domain, head)
        and clauses.root_pos(piece) == "NOUN"
        and not clauses.starts_with_action(piece)
    )


def _with_split(domain: Domain, pieces: Sequence[str | None]) -> list[str]:
    """ "bread with a smear of pesto": two steps when the words before "with" name one."""
    out: list[str] = []
    for piece in pieces:
        m = re.match(r"^(.+?)\s+with\s+(.+)$", piece or "")
        # ...unless both sides name one step ("close it with bread" is the top bread).
        if (
            m
            and _find_spans(domain, m.group(1))
            and analyse(domain, m.group(1))[1] == []
            and not _targets(domain, m.group(1)) & _targets(domain, m.group(2))
        ):
            out += [m.group(1), m.group(2)]
        else:
            out.append(piece or "")
    return out


def _is_title(domain: Domain, segment: str) -> bool:
    """ "Right, the mounting plate for the pump: cut ...": what comes before a colon with no
    verb and nothing a skill names is what the list is about, no step; so is a request to
    make the thing the list makes ("Could you build it bottom to top: bread, ...")."""
    if _find_spans(domain, segment):
        return False
    head = LEAD_STRIP.sub("", segment.strip(" ,"))
    if head.split(" ", 1)[0] in _REQUEST_VERBS - {"do", "get", "have"}:
        return True
    if clauses.starts_with_action(head):
        return False  # "Toast it: bread, ...": an instruction the tagger reads as a noun
    return not any(
        pos == "AUX" or (pos == "VERB" and dep == "ROOT")
        for _, pos, dep in clauses.word_tags(segment)
    )


def _previews(domain: Domain, segment: str, rest: str) -> bool:
    """ "Don't forget the tomato: bread, tomato, bread.": what comes before a colon names only
    steps the list after it names too, so it says nothing the list does not."""
    head = LEAD_STRIP.sub("", segment.strip(" ,"))
    spans, leftover = analyse(domain, head)
    named = _targets(domain, head)
    return bool(spans) and not leftover and bool(named) and named <= _targets(domain, rest)


# A sentence that asks for something: a request's lead, or an afterthought's marks.
_ASKED_FOR = re.compile(
    r"^(?:and|plus|also|(?:can|could|may) (?:i|we) (?:have|get)|i'?d like|i would like|i want|"
    r"give me(?! a (?:minute|second|sec|moment|break|hand)\b)|(?:is there )?any chance of|please)\b|"
    r"\b(?:too|as well|also|please|on it|on top)$"
)


def _split(domain: Domain, text: str) -> list[_Item]:
    """Cut an utterance into items (one step each, mostly) and carry verbs over lists."""
    items: list[_Item] = []
    sentences = _sentences(text)
    segments = []
    answers: dict[int, str] = {}  # index in `kept` -> "answer" or "asked" (_Item.answer)
    for sent in sentences:
        *heads, last = sent.split(":")
        parts = [
            seg for seg in heads if not _is_title(domain, seg) and not _previews(domain, seg, last)
        ] + [last]
        kind = (
            "answer" if isinstance(sent, _Answer) else "asked" if isinstance(sent, _Asked) else ""
        )
        segments += [(seg, kind) for seg in parts]
    kept = []
    for seg, answer in segments:
        dropped = _drop_request(domain, seg)
        if dropped.strip(" ,"):
            if answer or _WISH.match(dropped):
                answers[len(kept)] = answer or "asked"
            kept.append(dropped)
    request, request_clause = _request_res(domain.task_nouns)
    _, stands = _stands_res(domain.stand_things, domain.stand_places)
    for si, sent in enumerate(kept):
        verb = ""
        before_previous = before_run = False
        pending_rank = 0
        pending_relation = ("", "")
        asked = bool(_ASKED_FOR.search(sent))
        # "on second thought, the cheese first and then the ham": the steps said again move
        rethink = bool(_RETHINK.match(sent))
        sent = _RETHINK.sub("", sent).strip(" ,")
        first_item = len(items)
        sent = _strip_hows(domain, request_clause.sub("", sent))
        sent = _MEANT.sub(r"\g<meant> instead of \g<said>", sent)  # before "when" splits it
        sent = _either_side(domain, sent)
        for chunk, part, pair in _ordered_chunks(domain, sent):
            # "start with bread and ham": every conjunct of the opening comes first
            opening = _OPENING.search(chunk)
            first_run = (
                len([p for p in _SPLIT.split(chunk[: opening.end()]) if p and p.strip(" ,")])
                if opening
                else 0
            )
            cursor = 0  # where in the chunk the last piece ended: what separates the next
            # the plan goes on to it: "..., then it's anodized" (a chunk starts at its "then")
            chunk_led = _SEQUENCE.match(chunk)
            done_before = False
            for n, piece in enumerate(_with_split(domain, _SPLIT.split(chunk))):
                piece = (piece or "").strip(" ,")
                if not piece:
                    continue
                # the chunk's "then" led its first piece; a later piece leads itself
                led = chunk_led if cursor == 0 else _SEQUENCE.match(piece)
                at = chunk.find(piece, cursor)
                joined = at > 0 and chunk[cursor:at].strip(" ") == "and"
                cursor = at + len(piece) if at >= 0 else cursor
                if joined and _joins_unknown(domain, items, si, piece):
                    # "sprinkle salt and pepper over it": one step no skill covers, two things
                    last = items[-1]
                    items[-1] = replace(
                        last,
                        text=f"{last.text} and {piece}",
                        leftover=last.leftover + tuple(analyse(domain, piece)[1]),
                    )
                    continue
                if n < first_run and not _FIRST.search(piece) and not _LAST.search(piece):
                    pending_rank = -1
                if re.fullmatch(
                    r"(?:and )?(?:finally|lastly|last(?: of all)?|to finish|at the (?:very )?end)",
                    piece,
                ):
                    pending_rank = 1
                    continue
                if re.fullmatch(
                    rf"(?:and )?(?:but )?(?:first(?:ly)?|first of all|to (?:start|begin)|{_BEFORE_ALL})",
                    piece,
                ):
                    pending_rank = -1  # "first, though, bend it": the order word stands alone
                    continue
                rank = -1 if _FIRST.search(piece) else 1 if _LAST.search(piece) else pending_rank
                moved = (
                    bool(rank)
                    and not _AGAIN.search(piece)
                    and (
                        bool(_GOES_WHERE.match(piece))
                        # "..., bend it; bend first": said short with its place, the step said
                        or bool(re.fullmatch(r"(?:[a-z]+ ){1,3}(?:first|last)", piece))
                    )
                )
                if moved:  # "the cut comes first": the cut, first
                    piece = re.sub(rf" {_COMING}(?= \S+$)", "", piece)
                pending_rank = 0
                if _SOCIAL.match(piece) or (_MAY.match(piece) and clauses.frees_the_robot(piece)):
                    continue
                piece = re.sub(r"^(?:oh|ah|uh|hmm)\b[ ,]*", "", piece)  # "oh wait, ..."
                take_back = bool(_TAKE_BACK.match(piece))
                if re.fullmatch(r"sorry[ ,!]*", piece) and (
                    (items and items[-1].take_back)
                    or (len(items) > 1 and items[-2].take_back and not items[-2].text)
                ):
                    take_back = False  # "turkey, I mean ham, sorry, ...": sorry for the slip
                if re.fullmatch(r"sorry (?:about|for) (?:that|this|the [a-z]+)[ ,!]*", piece):
                    continue  # "sorry about that": sorry, and no step taken back
                if re.search(r"\b(?:too|also|as well)\b", piece):
                    # "Wait, put cheese in too": an afterthought adds a step, takes none back
                    take_back = False
                    if items and items[-1].take_back and not items[-1].text:
                        items.pop()
                piece = _TAKE_BACK.sub("", piece)
                restated = bool(_RESTATE.match(piece))
                piece = _RESTATE.sub("", piece)
                if _BEFORE_THAT.match(piece):
                    before_previous, before_run = True, False
                    piece = _BEFORE_THAT.sub("", piece)
                only = piece.startswith("just ")
                piece = _TRAIL_STRIP.sub("", LEAD_STRIP.sub("", piece)).strip(" ,")
                piece = _FOR_SOMEONE.sub("", piece)
                after = re.match(r"^after(?:wards)?\s+(.+)$", piece)
                if after and (
                    after[1].split()[0] in domain.verbs or clauses.starts_with_action(after[1])
                ):
                    piece = after[1]  # "after sprinkle some cinnamon": "then", said as "after"
                done_piece = _ALREADY_DONE.match(piece) or (
                    part == "" and not led and (_DONE_BEFORE.match(piece) or stands.match(piece))
                )
                # "it's already been cut and deburred": the participle after it is done too
                if (
                    _MEANT_FOR.match(piece)
                    or _LEAVE_IT.match(piece)
                    or (
                        _COMES_AS.match(piece)
                        # "the tomato comes in after the ham" is the tomato's step
                        and (not _find_spans(domain, piece) or _COMES_AS_THING.match(piece))
                    )
                ):
                    continue
                if done_piece or (
                    done_before
                    and re.fullmatch(
                        r"(?:and )?(?:[a-z]+ed|bent|cut)(?: already| too| as well| both)?", piece
                    )
                ):
                    done_before = True
                    continue  # "the sheet is bent already", "it was cut yesterday": done
                done_before = False
                piece = _needs_done(domain, piece, sequenced=bool(led) or part != "")
                piece = re.sub(
                    r"\s+(?:at the (?:very )?(?:start|end)|first|last|in the end|to finish|"
                    rf"{_BEFORE_ALL})$",
                    "",
                    piece,
                )
                if (_WH.match(piece) and len(piece.split()) <= 2) or _SOCIAL.match(piece):
                    continue
                if clauses.is_discourse_marker(piece):
                    pending_rank = rank  # "first, though, bend it": the order goes on
                    continue  # "though", "however": how the person goes on, no step
                if not piece or request.match(piece):
                    if take_back:
                        items.append(_Item("", take_back=True, sentence=si))
                    continue
                # "after the tomato" alone: a place in the plan, when it names a step and no more
                lone = re.match(r"^(after|before)\s+(?:the\s+)?(.+)$", piece)
                if lone:
                    named, leftover = analyse(domain, lone.group(2))
                    lone = lone if named and not leftover else None
                # "..., and before you add the ham, spread mustard": a clause with its own
                # subject says when the step after it happens
                if lone and re.match(r"(?:you|we|i|it|they)\b", lone.group(2)):
                    pending_relation = (lone.group(1), lone.group(2))
                    continue
                if (
                    lone
                    and items
                    and items[-1].sentence == si
                    and items[-1].spans
                    and not items[-1].relation[0]
                ):
                    # "put cheese in too, after the tomato": where the step before goes
                    items[-1] = replace(items[-1], relation=(lone.group(1), lone.group(2)))
                    continue
                if lone and (not items or items[-1].sentence != si):
                    # "after the tomato, lettuce": where the step after goes
                    pending_relation = (lone.group(1), lone.group(2))
                    continue
                relation, pending_relation = pending_relation, ("", "")
                instead = re.match(r"^(.+?)\s+instead of\s+(?:the )?(.+)$", piece)
                if instead and analyse(domain, instead.group(2))[0]:
                    piece, relation = instead.group(1).strip(" ,"), ("instead", instead.group(2))
                # "..., except the tomato should go on after the cheese": an order, no removal
                rel = None if instead else _RELATIVE.match(_BUT.sub("", piece))
                if rel and not clauses.starts_with_action(rel.group(3)):
                    anchor = rel.group(3)
                    if (
                        re.fullmatch(r"(?:it|that|this|them)", anchor)
                        and items
                        and items[-1].sentence == si
                        and items[-1].spans
                        and not any(sp.target.startswith("group:") for sp in items[-1].spans)
                    ):
                        anchor = items[-1].text  # "the cheese first and the ham after it"
                    if _targets(domain, anchor):  # "after the holes": the drilling
                        piece = re.sub(
                            rf"(?:(?:,?\s+|^)(?:which|that)\s+|\s+|^){_GOES}$",
                            "",
                            rel.group(1).strip(" ,"),
                        ).strip()
                        relation = (rel.group(2), anchor)
                        said = [it for it in items if it.sentence == si and it.spans]
                        if not piece and said and not said[-1].relation[0]:
                            # "the bend, that's 90 degrees, comes after the holes": where the
                            # step said last in the sentence goes
                            at = len(items) - 1 - items[::-1].index(said[-1])
                            items[at] = replace(said[-1], relation=relation)
                            continue
                if not piece:
                    continue
                first = piece.split()[0]
                if first in domain.verbs:
                    # "start with the bread, then the mayo": an opening carries over no verb
                    verb = "" if first in _OPENING_VERBS else first
                spans, leftover = analyse(domain, piece)
                made = False
                if not spans and not leftover:  # "two holes": named by what a skill makes
                    spans = _made_spans(domain, piece)
                    made = bool(spans)
                if spans and leftover:
                    leftover = _undescribed(piece, spans, leftover)
                items.append(
                    _Item(
                        piece,
                        verb=verb,
                        spans=tuple(spans),
                        leftover=tuple(leftover),
                        # "remove the burrs" names a skill; "no tomato" negates one
                        negated=bool(NEGATION.search(_outside(piece, spans)))
                        and not _left_off_re(domain.instruments).search(piece),
                        before_previous=before_previous or before_run,
                        before_run=before_run,
                        asked=asked,
                        sentence=si,
                        answer=answers.get(si, ""),
                        rank=rank,
                        moved=moved,
                        take_back=take_back,
                        action=bool(leftover) and clauses.starts_with_action(piece),
                        relation=relation,
                        restated=restated,
                        only=only,
                        made=made,
                        clause=(si, pair, part),
                    )
                )
                # the rest of the sentence goes before that too, after what it said first
                before_run = before_run or before_previous
                before_previous = False
        if _CONTINUES.match(sent):
            items[first_item:] = [replace(it, continues=True) for it in items[first_item:]]
        if rethink:
            items[first_item:] = [
                replace(it, moved=not _MORE.search(it.text)) for it in items[first_item:]
            ]
    return _without_fetching(items)


# What `_needs_done` makes of work a participle names: "get it galvanized", no fetch.
_GET_DONE = re.compile(
    r"^get (?:it|them|this|that|(?:the|this|that)(?: [a-z]+){1,2}) (?:[a-z]+ )?[a-z]+ed\b"
)


def _without_fetching(items: list[_Item]) -> list[_Item]:
    """Items without a fetch that only leads into the next step of its sentence: one naming no
    skill, or only what that step names too. "Grab a slice of bread, pile ham on it" keeps the
    grab: it is the bread's only step."""
    out = []
    for i, item in enumerate(items):
        nxt = items[i + 1] if i + 1 < len(items) else None
        if (
            nxt is not None
            and item.text.partition(" ")[0] in _FETCH
            # "get the rust off", "get rid of the paint": taking something away, no fetch
            and not re.search(r"\boff$|\brid of\b", item.text)
            and not _GET_DONE.match(item.text)  # "get it sandblasted": work done to it
            and nxt.sentence == item.sentence
            and (nxt.spans or nxt.action)
            and not item.negated
            and not item.take_back
            and {sp.target for sp in item.spans} <= {sp.target for sp in nxt.spans}
        ):
            continue
        out.append(item)
    return out


def _undescribed(item: str, spans: Sequence[_Span], leftover: Sequence[str]) -> list[str]:
    """The leftover words that are more than a description of a thing a span names.

    "put some ripe tomato" is the tomato and "thinly sliced ham" the ham: the robot takes
    what there is, so an adjective the domain has no use for does not make a known step
    unknown (nor a question). A noun ("peanut butter", "wheat bread") or a verb ("toast the
    bread") still does.
    """
    described = {
        word
        for word, head in clauses.descriptive_words(item)
        if any(sp.start <= head < sp.end for sp in spans)
    }
    return [w for w in leftover if w not in described]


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


def _object_placed(
    domain: Domain, steps: list[StepIntent], counts: dict[str, int]
) -> list[StepIntent]:
    """ "butter the bread" before any bread: the bread the skill's own words name as what it
    acts on goes down first. A skill's terms may swallow that thing ("butter the bread" is one
    span), and without this the plan would butter a bread it never placed. A bread named as
    the place ("spread butter on the bread", the skill's own description) is left as said: the
    person says where the step happens, as the description does, not that a bread is wanted."""
    out: list[StepIntent] = []
    for step in steps:
        skill = domain.skills[step.domain_skill] if step.domain_skill else None
        for group in skill.acts_on if skill else ():
            spans = _find_spans(domain, step.detail)
            if (
                counts.get(group, 0) == 0
                and all(sp.target != "group:" + group for sp in spans)  # _objects_first's
                and _names_as_object(domain, group, step.detail)
            ):
                member = _group_member(domain, group, step.detail, counts)
                counts[group] = counts.get(group, 0) + 1
                out.append(StepIntent(domain.skills[member].description, member, {}, step.detail))
        out.append(step)
    return out


def _names_as_object(domain: Domain, group: str, text: str) -> bool:
    """True when one of the group's terms occurs in `text` (inside another skill's span or
    not) other than as a place ("butter the bread", not "butter on the bread")."""
    return any(
        not _WHERE.search(text[: m.start()])
        for term in domain.groups[group].terms
        for m in _term_re(term).finditer(text)
    )


# Where the part or the food goes for a step said as the place alone: "then over to the
# brazing torch", "off to powder coating", "into the oven for an hour", "onto the grill".
_GOES_TO = re.compile(
    r"^(?:(?:over|off|out|across|back|down|straight|right) (?:to|into|onto) (?:the |a )?[a-z]|"
    r"(?:into|onto|to) (?:the|a) [a-z])"
)


def _unknown_text(domain: Domain, item: _Item) -> str:
    """The person's words for a step no domain skill covers, with the list's verb if it lacked one."""
    words_ = item.text.split()
    # "toast the bread" or "grill it" start with a verb; "peanut butter", "some pickles" do not.
    verb_phrase = (
        item.action
        or words_[0] in domain.verbs
        or (
            len(words_) > 1
            and words_[0] not in DETERMINERS
            and words_[1] in (*DETERMINERS, "it", "them")
        )
    )
    if verb_phrase or _GOES_TO.match(item.text):  # "over to the welder" needs no verb
        return item.text
    if _GERUND_WORK.fullmatch(item.text):  # "some light sanding" is no drilling of anything
        return f"{domain.default_verb} {item.text}"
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


# Work named by its gerund, as a thing: "some light sanding", "a bit of polishing".
_GERUND_WORK = re.compile(r"(?:some|a|a bit of|a little|the)(?: [a-z]+)? [a-z]{3,}ing")


def _in_domain(domain: Domain, item: _Item, has_steps: bool) -> bool:
    if item.action or item.spans:
        return True
    if has_steps and item.leftover and _GOES_TO.match(item.text):
        return True
    # Words that are neither an instruction nor a thing are a remark ("careful with the
    # edges", "that would be great"), even with a domain word in them.
    first = item.text.split()[0]
    if has_steps and _GERUND_WORK.fullmatch(item.text):
        return True  # "drill, then some light sanding": the work, named by its gerund
    root = clauses.root_pos(item.text)
    if first not in domain.verbs and (len(item.text.split()) > 1 and root not in ("NOUN", "PROPN")):
        return False
    if set(words(item.text)) & (domain.verbs | domain.nouns):
        return True
    # A short noun phrase in a list of steps ("ham, mustard and cheese") is a step too.
    return has_steps and len(item.leftover) <= 3


def _foreign_object(domain: Domain, item: _Item, skill: str) -> bool:
    """True when a skill whose verb acts on one thing (`DomainSkill.objects`: the kitchen's
    cut, the sandwich) is given a thing the domain does not know as its object ("cut the
    crusts off"); "cut it into triangles" and "slice the whole thing" are that skill."""
    objects = domain.skills[skill].objects
    if not objects or not item.leftover:
        return False
    after = [w for w in words(item.text)[1:] if w not in DETERMINERS]
    return bool(after) and after[0] in item.leftover and after[0] not in objects


def _places(
    domain: Domain, item: _Item, counts: dict[str, int], planned: set[str | None]
) -> list[StepIntent]:
    """The steps that put down the place an unknown step happens on when the plan lacks it
    ("drizzle honey on a slice of bread": the bottom bread)."""
    out = []
    for span in item.spans:
        if not _WHERE.search(item.text[: span.start]):
            continue
        target = span.target
        group = target[len("group:") :] if target.startswith("group:") else None
        members = set(domain.groups[group].sequence) if group else {target}
        if members & planned:
            continue
        skill = _group_member(domain, group, item.text, counts) if group else target
        if group:
            counts[group] = counts.get(group, 0) + 1
        out.append(StepIntent(domain.skills[skill].description, skill, {}, item.text))
    return out


def _where_spans(item: _Item) -> set[int]:
    """Indices of spans that say where a step goes ("ham on the cheese": the cheese)."""
    return {
        i for i, span in enumerate(item.spans) if i > 0 and _WHERE.search(item.text[: span.start])
    }


def _stands_as(domain: Domain, step: StepIntent) -> str | None:
    """The skill whose place in the stack a step takes: its own, or the one it is asked about
    ("Do you mean add cheese?"), unless it starts with an action no domain verb names and puts
    nothing on or over a thing: "sprinkle cress on the ham" goes on the ham, "fry it in butter"
    is no spreading, whatever butter it names."""
    if step.domain_skill is not None or step.near_skill is None:
        return step.domain_skill
    lead = step.text.split(" ", 1)[0]
    led = lead not in domain.verbs and clauses.starts_with_action(step.text)
    if led and not re.search(r"\b(?:on|onto|over|across|on top of)\s+\S", step.text):
        return None
    return step.near_skill


def _stack_key(domain: Domain, step: StepIntent, rank: int, previous: float) -> float:
    skill = _stands_as(domain, step)  # a step asked about stands where it would go
    if rank < 0 and step.domain_skill is None and step.text.split(" ", 1)[0] not in domain.verbs:
        return -1.0  # "wash the lettuce first": an action of its own, before everything
    if skill is not None:
        return domain.stack_order.get(skill, domain.default_stack)
    # A step no domain skill covers keeps its place after the known step said before it.
    return -1.0 if rank < 0 else (99.0 if rank > 0 else previous)


def parse_steps(
    domain: Domain, text: str, prior: Sequence[StepIntent] = (), place_objects: bool = True
) -> tuple[list[StepIntent], list[str]]:
    """Steps named in `text`, in the order they happen, and the pieces that were ignored.

    `prior` is the plan the steps will join (it decides whether a bread is the bottom or the top).
    Items under a negation ("no tomato") are left out. `place_objects`: a thing a skill acts on
    that its words name and the plan lacks goes down first ("butter the bread": the bread);
    off for reading one step's own text (`recognize_step`).
    """
    counts: dict[str, int] = {}
    for step in prior:
        g = _group_of(domain, step.domain_skill)
        if g:
            counts[g] = counts.get(g, 0) + 1
    items = _split(
        domain,
        _run_on(
            domain,
            _left_undone(
                domain,
                hear_again(
                    domain,
                    correct_typos(domain, _unsaid(domain, _FILLERS.sub(" ", _said(domain, text)))),
                ),
            ),
        ),
    )
    # A short noun phrase is a step in a list of steps ("ham, mustard and cheese"), and in a
    # sentence of its own between such sentences ("Bread. Avocado. Tomato."), not elsewhere.
    stepped = {it.sentence for it in items if it.spans or it.action or (it.verb and it.leftover)}
    per_sentence: dict[int, int] = {}
    for it in items:
        per_sentence[it.sentence] = per_sentence.get(it.sentence, 0) + 1
    # ...and asked for in a sentence of its own beside steps ("Can I have some pickles on it?
    # Bread, ham, bread."; "Bread, ham, bread. And some pickles.")
    asked = {it.sentence for it in items if it.asked}
    dictated: set[int] = set()
    while True:  # a dictated list runs on through its items ("Red. Cheese. Let us. Red.")
        more = {
            si
            for si, n in per_sentence.items()
            if n == 1
            and any(
                j in stepped | dictated and (per_sentence.get(j) == 1 or si in asked)
                for j in (si - 1, si + 1)
            )
        }
        if more <= dictated:
            break
        dictated |= more
    # (step, rank, relation) for every step, in spoken order.
    found: list[tuple[StepIntent, int, tuple[str, str]]] = []
    ignored: list[str] = []
    planned = {s.domain_skill for s in prior}
    clause_of: dict[int, tuple[int, int, str]] = {}  # id(step) -> its item's clause
    chosen: set[int] = set()  # id(step) of the steps that answer the person's own question
    continuing: set[int] = set()  # id(step) of the steps of sentences that go on ("Then ...")
    firm: set[int] = set()  # the chosen that answer a question (replaced even by a "Then ...")
    take_back = False
    previous_at = 0  # where the entries of the step said last begin in `found`
    run_end = 0  # where a "before that" run's steps end in `found`
    for k, item in enumerate(items):
        if item.take_back and not item.text:
            take_back = True
            continue
        if _APOLOGY.match(item.text) and not item.spans:
            take_back = False  # "Sorry, I'm a bit nervous": sorry for no step
        if (take_back or item.take_back) and found and not item.spans and not item.leftover:
            # "four holes, no, three holes": the detail is corrected, the step stays.
            last, rank, rel = found[-1]
            detail = f"{item.text} {last.detail}"
            found[-1] = (replace(last, detail=detail), rank, rel)
            take_back = False
            continue
        if (take_back or item.take_back) and found and item.relation[0] != "instead":
            last = found[-1][0]
            if not item.negated or any(sp.target == last.domain_skill for sp in item.spans):
                found.pop()
        take_back = False
        if item.made and found and found[-1][0].domain_skill == item.spans[0].target:
            # "drill the holes, two holes": what the step before makes, said again, is its detail
            last, rank, rel = found[-1]
            found[-1] = (replace(last, detail=f"{last.detail} {item.text}"), rank, rel)
            continue
        if item.made:
            named_next = next((it for it in items[k + 1 :] if it.spans or it.leftover), None)
            if named_next and item.spans[0].target in {sp.target for sp in named_next.spans}:
                continue  # "Holes? Just one. Drill one hole": the step the next words name
        if item.negated:
            # "Bread, ham, cheese, bread. Skip the cheese.": a step said before is taken out
            named = {sp.target for i, sp in enumerate(item.spans) if i not in _where_spans(item)}
            at = [i for i, (s, _, _) in enumerate(found) if s.domain_skill in named]
            dont = bool(item.spans) and bool(_DONT.match(item.text[: item.spans[0].start]))
            rest = words(_outside(item.text, item.spans)[item.spans[0].start :]) if dont else []
            if at and (
                _REMOVES.match(_outside(item.text, item.spans))
                or (dont and set(rest) <= _DONT_REST)
                or _UNWANTED.search(_outside(item.text, item.spans))
            ):
                del found[at[-1]]
            elif (
                not item.spans
                and item.leftover
                and _REMOVES_UNKNOWN.match(item.text)
                and not _qualified_dont(item.text)
            ):
                # "pickle. No, not pickle": an unknown step taken out by its own words
                said = set(item.leftover)
                at = [
                    i
                    for i, (s, _, _) in enumerate(found)
                    if s.domain_skill is None and _said_in(said, s.text)
                ]
                if at:
                    del found[at[-1]]
            ignored.append(item.text)
            continue
        new: list[StepIntent] = []
        first_span = item.spans[0] if item.spans else None
        led_by_skill = (
            first_span is not None
            and first_span.start == 0
            and not first_span.target.startswith("group:")
            and item.text.split()[0] in domain.verbs
        )
        foreign = led_by_skill and _foreign_object(domain, item, item.spans[0].target)
        if item.spans and (not item.leftover or led_by_skill) and not foreign:
            where = _where_spans(item)
            located: list[StepIntent] = []
            closing: list[StepIntent] = []
            for i, span in enumerate(item.spans):
                group = span.target[len("group:") :] if span.target.startswith("group:") else None
                if i in where:
                    members = set(domain.groups[group].sequence) if group else {span.target}
                    if members & planned:
                        continue  # "on the cheese": already there
                if group and re.search(
                    r"\b(?:two|both|2|between)\b", item.text[max(0, span.start - 12) : span.end]
                ):
                    # "cheese between two slices of bread": one below, one on top.
                    for into in (located, closing):
                        skill = domain.groups[group].sequence[
                            min(counts.get(group, 0), len(domain.groups[group].sequence) - 1)
                        ]
                        counts[group] = counts.get(group, 0) + 1
                        into.append(
                            StepIntent(domain.skills[skill].description, skill, {}, item.text)
                        )
                    continue
                if group and re.match(r"(?:it|them)\b", item.text[span.start :]) and found:
                    # "take a slice of bread and put it on the plate": the same bread
                    if _group_of(domain, found[-1][0].domain_skill) == group:
                        continue
                if group:
                    # One mention per item: "another slice of bread on top" is one step.
                    skill = _group_member(domain, group, item.text, counts)
                    counts[group] = counts.get(group, 0) + 1
                else:
                    skill = span.target
                    member_of = _group_of(domain, skill)
                    if member_of is not None:
                        # "bottom bread, lettuce, bread": the next bread is the one after it
                        used = counts.get(member_of, 0)
                        sequence = domain.groups[member_of].sequence
                        if used < len(sequence) and sequence[used] == skill:
                            counts[member_of] = used + 1
                if new and new[-1].domain_skill == skill:
                    continue
                step = StepIntent(domain.skills[skill].description, skill, {}, item.text)
                # "ham on a slice of bread": the place goes down before what goes on it.
                (located if i in where else new).append(step)
            if located and new and not item.clause[2]:
                # "add lettuce on top of the ham": the ham is the place, a reference when the
                # person names it as a step elsewhere too (_references_dropped)
                for st in located:
                    clause_of[id(st)] = (-2, len(found), "sub")
                for st in new:
                    clause_of[id(st)] = (-2, len(found), "after")
            if place_objects:
                new = _object_placed(domain, located + new, counts)
            else:
                new = located + new
            new = _objects_first(domain, new) + closing
        elif item.leftover or item.spans:
            in_list = item.sentence in stepped | dictated
            step_like = _in_domain(domain, item, in_list)
            near = _near_target(domain, item) if step_like or in_list else None
            if foreign:  # "cut the crusts off": asked whether the sandwich's cut is meant
                near = item.spans[0].target
            # "add ham, then the top bred": a list item that sounds like a step is one
            step_like = step_like or near is not None
            # Words to the robot or about the result ("surprise me", "make it tasty") are no
            # step, unless they sound like one ("red": bread).
            # One word between instructions is one, though the tagger reads "anneal" as an
            # adjective ("cut it, anneal, then bend"); among things ("bread, ham, bread,
            # simple") and as praise ("perfect") it is none.
            beside = [it for it in items[max(k - 1, 0) : k + 2] if it is not item]
            lone_word = (
                len(item.text.split()) == 1
                and item.text not in _PRAISE
                and clauses.root_pos(item.text) != "ADV"  # "drill it, twice"
                # "make it bigger": how the step before should come out
                and not (item.text.endswith("er") and clauses.root_pos(item.text) == "ADJ")
                and any(
                    it.sentence == item.sentence
                    and (it.action or it.text.split(" ", 1)[0] in domain.verbs)
                    for it in beside
                    if it.text
                )
            )
            if step_like and (
                near is not None or item.spans or lone_word or not clauses.is_remark(item.text)
            ):
                if near is not None and near.startswith("group:"):
                    group = near[len("group:") :]
                    near = _group_member(domain, group, item.text, counts)
                    counts[group] = counts.get(group, 0) + 1
                # "slap some ham on a slice of bread": the place goes down first, as it does
                # under a step a skill names
                new += _places(domain, item, counts, planned)
                # the lone word is the step's own verb: no verb of the list goes before it
                # (the tagger's guess for a verb alone: a verb, an adjective or, in lower
                # case, a name; "pickles" is a thing, and the list's verb goes before it)
                verb_alone = lone_word and clauses.root_pos(item.text) in ("VERB", "ADJ", "PROPN")
                said = item.text if verb_alone else _unknown_text(domain, item)
                new.append(StepIntent(said, None, {}, item.text, near_skill=near))
            else:
                ignored.append(item.text)
        elif found:
            # Only details ("6 mm wide"): they belong to the step before.
            last, rank, rel = found[-1]
            found[-1] = (replace(last, detail=f"{last.detail} {item.text}"), rank, rel)
            continue
        else:
            ignored.append(item.text)
        for s in new:
            clause_of.setdefault(id(s), item.clause)
            if item.answer:
                chosen.add(id(s))
            if item.answer == "answer":
                firm.add(id(s))
            if item.continues:
                continuing.add(id(s))
        if item.restated and found and [s.domain_skill for s in new] == [found[-1][0].domain_skill]:
            continue
        if item.only and new:
            said = {s.domain_skill for s, _, _ in found}
            if all(s.domain_skill and s.domain_skill in said for s in new):
                continue  # "don't fasten it yet, just bend it": the bend is planned already
        if item.relation[0] == "instead":
            # "bread, ham, bread; actually, cheese instead of ham": replaced where it stood.
            targets = _targets(domain, item.relation[1])
            at = [i for i, (s, _, _) in enumerate(found) if s.domain_skill in targets]
            if at:
                found[at[-1] : at[-1] + 1] = [(s, item.rank, ("", "")) for s in new]
                planned |= {s.domain_skill for s in new}
                continue
        planned |= {s.domain_skill for s in new}
        moves = item.moved or (
            item.relation[0] in ("after", "before") and not _AGAIN.search(item.text)
        )
        if moves and new:
            # "bread, cheese, lettuce, bread, but the lettuce comes first": one lettuce, first;
            # "..., on second thought, the ham after the cheese": the ham moves there
            found = [e for e in found if not any(_same_step(domain, e[0], s) for s in new)]
            previous_at = min(previous_at, len(found))
        entries = [(s, item.rank, item.relation) for s in new]
        if item.before_previous and found:
            # "fasten it last; before that, bend it, and before that, deburr": each "before
            # that" goes before the step said just before it; what follows it in the same
            # sentence ("before that, drill and deburr") after the steps it said first
            at = run_end if item.before_run else min(previous_at, len(found) - 1)
            found[at:at] = entries
            if not item.before_run:
                previous_at = at
            run_end = at + len(entries)
        else:
            if entries and item.clause[2] != "sub":  # "before you pack it, oil it": the oiling
                previous_at = len(found)
            found += entries
    found = _choices_said_again(domain, found, chosen, continuing, firm)
    steps = _said_once(domain, _order(domain, _references_dropped(domain, found, clause_of)))
    return [fill_slots(domain, s) for s in steps], ignored


def _choices_said_again(
    domain: Domain,
    found: list[tuple[StepIntent, int, tuple[str, str]]],
    chosen: set[int],
    continuing: set[int],
    firm: set[int],
) -> list[tuple[StepIntent, int, tuple[str, str]]]:
    """A step that answers the person's own question, said again after it, is the later one:
    "What do I feel like? Ham, I think. Bread, ham, bread." has one ham, in the list's place.
    `chosen` holds the ids of the steps from answer sentences and from questions and wishes
    kept as requests; after one of those (not `firm`, an answer), a step in a sentence that goes
    on from the one before (`continuing`: "Then cut it in half.") is another step."""
    return [
        e
        for i, e in enumerate(found)
        if id(e[0]) not in chosen
        or not any(
            _same_step(domain, e[0], f[0])
            and (id(e[0]) in firm or id(f[0]) not in continuing)
            and not _AGAIN.search(f[0].detail or f[0].text)
            for f in found[i + 1 :]
        )
    ]


def _said_once(domain: Domain, steps: list[StepIntent]) -> list[StepIntent]:
    """A skill a plan does once (`Domain.once`: the top slice) said twice is one step: "the
    bread comes first. Bread, then ham, then bread." A closing skill stays where it is said
    last (after what goes under it), any other where it is said first."""
    drop: set[int] = set()
    for skill in domain.once:
        at = [i for i, s in enumerate(steps) if s.domain_skill == skill]
        drop.update(at[:-1] if skill in domain.closing_skills else at[1:])
    return [s for i, s in enumerate(steps) if i not in drop]


# A step said again on purpose: "more cheese", "drill it again", "another coat".
_AGAIN = re.compile(r"\b(?:again|more|another|second|twice|extra|other|next)\b")
# A step on another thing than the one said before: "butter the top slice before it goes on".
_OTHER_THING = re.compile(r"\b(?:top|bottom|both|each)\b")


def _same_step(domain: Domain, a: StepIntent, b: StepIntent) -> bool:
    """The same step said twice: one skill with the same slots ("a 6 mm hole" is another hole
    than "an 8 mm hole"), or a step no skill covers in the same words."""
    if a.domain_skill != b.domain_skill:
        return False
    if a.domain_skill is None:
        return a.text == b.text
    return dict(fill_slots(domain, a).slots) == dict(fill_slots(domain, b).slots)


def _references_dropped(
    domain: Domain,
    found: list[tuple[StepIntent, int, tuple[str, str]]],
    clause_of: Mapping[int, tuple[int, int, str]],
) -> list[tuple[StepIntent, int, tuple[str, str]]]:
    """A temporal clause's step said again elsewhere is only a reference: "Before you put the
    top slice on, add some lettuce. Bread, ham, top slice." has one top slice, and the lettuce
    goes right before it. The clause's step is dropped and its main clause's steps are placed
    against the step said elsewhere.

    A main clause's step said before in its sentence is that step again, now with its time:
    "paint it, but don't paint it until it's bent" paints once, after the bend ("... and more
    cheese after the ham" adds more)."""
    out = list(found)
    for step, _, _ in found:
        sentence, pair, part = clause_of.get(id(step), (-1, -1, ""))
        said = step.detail or step.text
        if part not in ("after", "before") or _AGAIN.search(said) or _OTHER_THING.search(said):
            continue
        at = next(i for i, e in enumerate(out) if e[0] is step)
        out = [
            e
            for i, e in enumerate(out)
            if not (
                i < at
                and (c := clause_of.get(id(e[0]), (-1, -1, "")))[0] == sentence
                and c[1] != pair
                and _same_step(domain, e[0], step)
            )
        ]
    for step, _, _ in found:
        sentence, pair, part = clause_of.get(id(step), (-1, -1, ""))
        if part != "sub" or step.domain_skill is None:
            continue
        twins = [
            s
            for s, _, _ in out
            if s is not step
            and s.domain_skill == step.domain_skill
            and clause_of.get(id(s), (-1, -1, ""))[:2] != (sentence, pair)
        ]
        if not twins:
            continue
        out = [e for e in out if e[0] is not step]
        if any(clause_of.get(id(s), (-1, -1, "")) == (sentence, pair, "sub") for s, _, _ in out):
            # "once you've drizzled honey over the cheese, put the top on": the clause has a
            # step of its own (the honey), which its main clause's steps follow as said
            continue
        for i, (s, rank, relation) in enumerate(out):
            c = clause_of.get(id(s), (-1, -1, ""))
            if c[:2] == (sentence, pair) and c[2] in ("after", "before") and not relation[0]:
                out[i] = (s, rank, (c[2], "skill:" + step.domain_skill))
    return out


def _order(
    domain: Domain, found: list[tuple[StepIntent, int, tuple[str, str]]]
) -> list[StepIntent]:
    """Spoken order, moved by order words and the domain's stack order (stable sort)."""
    keyed = []
    previous = float(domain.default_stack)
    for index, (step, rank, _) in enumerate(found):
        key = _stack_key(domain, step, rank, previous)
        known = _stands_as(domain, step)
        if known is not None:
            previous = key
        keyed.append(((key, rank if not domain.stack_order or known else 0, index), step))
    keyed.sort(key=lambda kv: kv[0])
    steps = [s for _, s in keyed]
    # "pickles after the ham": next to the step named, or the named step first when absent.
    for step, _, (where, anchor) in found:
        if where not in ("after", "before"):
            continue
        targets = {anchor[6:]} if anchor.startswith("skill:") else _targets(domain, anchor)
        twins = [
            s
            for s in steps
            # "drill an 8 mm hole after you bend it" is no rule about the 6 mm one
            if s is not step and _same_step(domain, s, step)
        ]
        if twins and not _AGAIN.search(step.detail or step.text):
            # "add the cheese after the lettuce. Bread, lettuce, cheese, bread": a rule about a
            # step said elsewhere, no second step; that one is put in its place. So is a step
            # no skill covers said in the same words ("paint it after it's bent. Bend it, then
            # paint it").
            steps.remove(step)
            step = twins[0]
        at = [i for i, s in enumerate(steps) if s.domain_skill in targets and s is not step]
        if not at and anchor.startswith("skill:"):
            continue
        if not at:
            # "put the ham on after the cheese" with no cheese yet: the cheese is a step too.
            anchor_steps, _ = parse_steps(domain, anchor)
            i = steps.index(step) + (0 if where == "after" else 1)
            steps[i:i] = anchor_steps
            continue
        steps.remove(step)
        at = [i for i, s in enumerate(steps) if s.domain_skill in targets]
        pos = at[-1] + 1 if where == "after" else at[0]
        steps.insert(pos, step)
    return steps


def _targets(domain: Domain, phrase: str) -> set[str]:
    """The domain skills a phrase refers to ("the ham", "the bread": either bread; "the
    holes": the skill that makes them)."""
    targets: set[str] = set()
    spans, leftover = analyse(domain, phrase)
    for span in spans:
        if span.target.startswith("group:"):
            targets |= set(domain.groups[span.target[len("group:") :]].sequence)
        else:
            targets.add(span.target)
    if not spans and not leftover:
        words = set(re.findall(r"[a-z]+", phrase))
        targets |= {name for name, skill in domain.skills.items() if words & set(skill.makes)}
    return targets


def recognize_step(domain: Domain, text: str) -> str | None:
    """The domain skill a single step text names, or None ("spread butter on the bread" -> spread-butter)."""
    steps, _ = parse_steps(domain, text, place_objects=False)
    known = {s.domain_skill for s in steps}
    if len(known) == 1 and None not in known:
        return steps[0].domain_skill
    return None


def step_from_text(domain: Domain, text: str) -> StepIntent:
    """One proposed step (an LLM's) in the domain's words when the domain knows it, else as said."""
    clean = normalize(text).rstrip(".")
    known = recognize_step(domain, clean)
    if known is not None:
        return fill_slots(domain, StepIntent(domain.skills[known].description, known, {}, clean))
    steps, _ = parse_steps(domain, clean)
    near = steps[0].near_skill if len(steps) == 1 else None
    return StepIntent(clean, None, {}, clean, near_skill=near)


def suggest_skill_name(domain: Domain, text: str) -> str:
    """A name for a skill learned for this step: the domain's own when it knows the step.

    "spread butter on the bread" -> "spread-butter" in the kitchen; text the domain does not
    know becomes a slug of its words ("add mustard" -> "add-mustard").
    """
    known = recognize_step(domain, text)
    if known is not None:
        return known
    found = re.findall(r"[a-z0-9]+", text.lower())[:6]  # a name, not a sentence
    return slugify(" ".join(found) or "skill")
