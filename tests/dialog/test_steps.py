"""The shared step parser on the failure kinds of issue 16, with the real spaCy parser."""

from __future__ import annotations

import pytest

from colada.dialog import load_domain
from colada.dialog.evaluation import (
    CaseResult,
    answer_questions,
    label_matches,
    load_eval_set,
    split_of,
    unknown_flag_counts,
)
from colada.dialog.grounding import PlanStep
from colada.dialog.steps import (
    correct_typos,
    hear_again,
    parse_steps,
    recognize_step,
    step_from_text,
)

KITCHEN = load_domain("kitchen")
SHOP = load_domain("machine_shop")


def labels(domain, text):
    steps, _ = parse_steps(domain, text)
    return [s.domain_skill or "?" + s.text for s in steps]


def assert_plan(got, expected):
    """`got` is `expected` step for step; an expected "?words" is met by an unknown step
    holding those words."""
    assert len(got) == len(expected), got
    for g, e in zip(got, expected):
        assert g == e or (e.startswith("?") and g.startswith("?") and e[1:] in g), got


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # an action outside the domain's words is a step, in the person's words
        ("Put bread on the plate, drizzle some honey on it, then add the top bread.",
         ["place-bottom-bread", "?drizzle some honey on it", "place-top-bread"]),
        ("bread, ham, brush some olive oil over it, bread",
         ["place-bottom-bread", "add-ham", "?brush some olive oil over it", "place-top-bread"]),
        # a request sentence before the steps is not a step
        ("I'd like a ham and cheese sandwich, please: bread, ham, cheese, bread.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # a question the person answers is not a step
        ("Bread first. Butter? No, skip the butter. Then ham and the top bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        ("Lettuce? No. Bread, ham, bread.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a step taken back is not a step
        ("bread, cheese, no wait, tomato, then bread", ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        # slicing the sandwich is not a slice of bread
        ("bread, ham, bread, then slice the sandwich",
         ["place-bottom-bread", "add-ham", "place-top-bread", "cut-sandwich"]),
        ("Lay a slice of cheese on a slice of bread, then a slice of tomato, then a slice of bread.",
         ["place-bottom-bread", "add-cheese", "add-tomato", "place-top-bread"]),
        # order words order the steps
        ("Spread butter on the bread after you put it on the plate, then add cheese.",
         ["place-bottom-bread", "spread-butter", "add-cheese"]),
        ("Just put some cheese between two slices of bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # a question to the robot, a replacement said in passing, "with" joining two steps
        ("Start with bread. Is there mustard? Never mind. Add ham and put bread on top.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        ("bread, ham, bread; actually, cheese instead of ham",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        ("bread with a smear of pesto and some ham, then the other slice",
         ["place-bottom-bread", "?add a smear of pesto", "add-ham", "place-top-bread"]),
        ("lay bread, ham, cheese, then close it with bread",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # remarks around the steps are no steps; things in a list are, whatever their words
        ("bread, ham, bread, that would be great, thanks a lot - nothing fancy",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        ("bread, peanut butter, jelly, a dash of hot sauce, bread",
         ["place-bottom-bread", "?add peanut butter", "?add jelly", "?add a dash of hot sauce",
          "place-top-bread"]),
    ],
)  # fmt: skip
def test_kitchen_failure_kinds(text, expected):
    assert labels(KITCHEN, text) == expected


def test_shop_order_words_and_unknown_operations():
    assert labels(SHOP, "Deburr it last. First bend the sheet, then drill.") == [
        "bend-sheet",
        "drill-hole",
        "deburr-edges",
    ]
    assert labels(SHOP, "Before you bend the sheet, drill two holes in it.") == [
        "drill-hole",
        "bend-sheet",
    ]
    assert labels(SHOP, "Drill a hole, then tap the thread, then fasten the screw.") == [
        "drill-hole",
        "?tap the thread",
        "fasten-screws",
    ]
    assert labels(SHOP, "Drill a hole, careful with the edges, then deburr.") == [
        "drill-hole",
        "deburr-edges",
    ]
    # a corrected detail corrects the slot, not the step
    steps, _ = parse_steps(SHOP, "drill four holes, uh, no, three holes, then fasten the screws")
    assert [(s.domain_skill, s.slots.get("count")) for s in steps] == [
        ("drill-hole", 3),
        ("fasten-screws", None),
    ]
    # "I have a job for you" asks for the task; it is no operation
    assert labels(SHOP, "We have a job today. Cut the brass and bend it.") == [
        "cut-metal",
        "bend-sheet",
    ]


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a verb of two words, the first a noun, is still an action: kept, never dropped
        (SHOP, "Spot weld the corners, then drill a hole.", ["?spot weld the corners", "drill-hole"]),
        (SHOP, "Cut the bar, then sand blast it.", ["cut-metal", "?sand blast it"]),
        (KITCHEN, "Bread, then vacuum seal the ham, then bread.",
         ["place-bottom-bread", "?vacuum seal the ham", "place-top-bread"]),
        # asking a favour is no step, and it does not swallow the step joined to it by "and"
        (SHOP, "Would you do me a favour and bend the part?", ["bend-sheet"]),
        (KITCHEN, "Do me a favor and put the bread on the plate, then add ham.",
         ["place-bottom-bread", "add-ham"]),
        # a connective alone is no step; an order word alone still orders the step after it
        (SHOP, "Deburr the edges; first, however, cut the plate.", ["cut-metal", "deburr-edges"]),
        (KITCHEN, "bread, ham, anyway, cheese, bread",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # ...but a thing the tagger calls an adverb alone is a step in a list
        (KITCHEN, "bread, jelly, bread", ["place-bottom-bread", "?add jelly", "place-top-bread"]),
    ],
)  # fmt: skip
def test_compound_verbs_favours_and_connectives(domain, text, expected):
    assert labels(domain, text) == expected


def test_the_machinists_words_for_known_operations():
    # a burr is what deburring removes, whatever the verb; "get rid of" here is no negation
    assert labels(SHOP, "Trim the bar and smooth the rough edges.") == ["cut-metal", "deburr-edges"]
    assert labels(SHOP, "Get rid of any burrs, then bolt it to the frame.") == [
        "deburr-edges",
        "fasten-screws",
    ]
    assert labels(SHOP, "Make three holes in the plate and secure it with two bolts.") == [
        "drill-hole",
        "fasten-screws",
    ]


def near(domain, text):
    steps, _ = parse_steps(domain, text)
    return [(s.domain_skill or "?" + s.text, s.near_skill) for s in steps]


def test_misheard_words_are_asked_about_as_the_skill_they_sound_like():
    # Whisper's transcripts of "Bread, then tomato, then cheese, then bread, then cut it."
    # (the development half of planner_asr.yaml) begin "Bred.": the kitchen lists that slip
    # as bread. "Brad" it does not list; it sounds as "bread" does, so it is asked about, and
    # the later bread is the top one.
    assert near(KITCHEN, "Bred. Then tomato.") == [
        ("place-bottom-bread", None),
        ("add-tomato", None),
    ]
    assert near(KITCHEN, "Brad. Then tomato. Then cheese. Then bread. Then cut it.") == [
        ("?add brad", "place-bottom-bread"),
        ("add-tomato", None),
        ("add-cheese", None),
        ("place-top-bread", None),
        ("cut-sandwich", None),
    ]
    # no English word: noise ("nant"), or a domain word run into another ("nantamado");
    # "red" is one sound from "bread"
    assert near(KITCHEN, "Bread. Nantamado. Nant cheese. Nant red. Nantat.") == [
        ("place-bottom-bread", None),
        ("?add nantamado", "add-tomato"),
        ("?add nant cheese", "add-cheese"),
        ("?add nant red", "place-top-bread"),
        # "then cut it", run together: a dictated list runs on, so it is heard, not dropped,
        # though nothing in it says it is the cut
        ("?add nantat", None),
    ]
    # an adjective the domain has no use for: the slice is still the other bread
    assert near(KITCHEN, "Put bread on the plate. Add tomato and the under slice.")[-1] == (
        "?add the under slice",
        "place-top-bread",
    )
    # the OpenAI-compatible planner's steps are read the same way
    assert step_from_text(KITCHEN, "add brad").near_skill == "place-bottom-bread"


def test_speech_recognition_slips_are_heard_again():
    # Whisper tiny.en's slips on synthesized speech, from transcripts made for this change
    # (not the evaluation set's): "lettuce" run apart, "then" as "than", a list's first
    # "bread" as "spread" (the prompt's "spread butter" primes it).
    assert hear_again(KITCHEN, "bread than lettuce. then ham.") == "bread then lettuce. then ham."
    assert hear_again(KITCHEN, "more ham than cheese") == "more ham than cheese"
    assert hear_again(KITCHEN, "bread let us tomato bread") == "bread letus, tomato bread"
    assert near(KITCHEN, "Red. Cheese. Let us. Red.") == [
        ("?add red", "place-bottom-bread"),
        ("add-cheese", None),
        ("?add letus", "add-lettuce"),
        ("?add red", "place-top-bread"),
    ]
    assert near(KITCHEN, "Spread tomato, lettuce, cheese, bread, and slice it.") == [
        ("?spread", "place-bottom-bread"),
        ("add-tomato", None),
        ("add-lettuce", None),
        ("add-cheese", None),
        ("place-top-bread", None),
        ("cut-sandwich", None),
    ]
    assert near(KITCHEN, "Spread lettuce. Tomato. Spread.") == [
        ("?spread", "place-bottom-bread"),
        ("add-lettuce", None),
        ("add-tomato", None),
        ("?spread", "place-top-bread"),
    ]
    # typed words that only look like these stay as they are
    for text in ("let us add ham, then bread", "spread some jam, then ham",
                 "spread the cheese on the bread", "bread, spread butter, ham, bread"):  # fmt: skip
        assert hear_again(KITCHEN, text) == text
    assert labels(KITCHEN, "bread, ham, spread it with butter")[-1] == "spread-butter"


def test_real_words_are_not_heard_as_domain_words_they_do_not_sound_like():
    for domain, text in [
        (KITCHEN, "bread, jam, bread"),  # "jam" is jam, not ham
        (KITCHEN, "bread, some olives, bread"),  # a noun one sound off "halves" stays itself
        (KITCHEN, "bread, peanut butter, bread"),  # a noun before the domain's word
        (KITCHEN, "bread, add red onion, bread"),  # "onion" is not the domain's
        (SHOP, "Bend the sheet, then paint the part."),  # a verb is never "bend"
        (SHOP, "Bend the sheet, then weld the corner."),  # nor "fold"
    ]:
        assert [n for _, n in near(domain, text)] == [None] * len(near(domain, text)), text


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # words about the result or to the robot are no step
        (KITCHEN, "Bread, ham and cheese, bread, make it tasty.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread, simple.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread, surprise me.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Could you help me out? Bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Let's do this: bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "bread, ham, bread, and that's it, thank you robot",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "Cut the plate, keep it clean, then deburr.", ["cut-metal", "deburr-edges"]),
        (SHOP, "Cut the steel and bend it. Sounds good?", ["cut-metal", "bend-sheet"]),
        # ...but an instruction on a thing is, known or not, and so is a change asked for
        (SHOP, "Bend the sheet, then paint it red.", ["bend-sheet", "?paint it red"]),
        (SHOP, "Drill a hole, then make it bigger.", ["drill-hole", "?drill bigger"]),
        (KITCHEN, "Bread, ham, bread, and wash your hands first.",
         ["?wash your hands", "place-bottom-bread", "add-ham", "place-top-bread"]),
    ],
)  # fmt: skip
def test_remarks_are_no_steps(domain, text, expected):
    assert labels(domain, text) == expected


def test_a_word_that_only_describes_a_known_thing_keeps_it_known():
    # Utterances written for this rule, not taken from the evaluation set: an adjective or
    # adverb on a thing the domain names is no reason to flag the step or ask about it.
    assert near(KITCHEN, "Okay so basically bread, then ham, then bread.") == [
        ("place-bottom-bread", None),
        ("add-ham", None),
        ("place-top-bread", None),
    ]
    assert labels(KITCHEN, "Bread on the plate, then some ripe tomato, then layer on some "
                  "thinly sliced ham, then more bread.") == [
        "place-bottom-bread", "add-tomato", "add-ham", "place-top-bread",
    ]  # fmt: skip
    # ...but a noun ("peanut butter"), a verb ("toast") or a change ("less") is more than that
    assert labels(KITCHEN, "bread, peanut butter, bread") == [
        "place-bottom-bread", "?add peanut butter", "place-top-bread",
    ]  # fmt: skip
    assert labels(KITCHEN, "toast the bread") == ["?toast the bread"]
    assert labels(KITCHEN, "bread, less cheese, bread")[1] == "?add less cheese"


def test_the_bread_a_skill_acts_on_goes_down_first_when_its_words_name_it_so():
    # "butter the bread" is one span of spread-butter; the bread it names as its object is
    # placed first, as for "butter a slice of bread", unless a bread is already there.
    for text in ("butter the bread, add ham, top bread",
                 "butter the bottom slice, add ham, put the top slice on"):  # fmt: skip
        assert labels(KITCHEN, text) == [
            "place-bottom-bread", "spread-butter", "add-ham", "place-top-bread",
        ], text  # fmt: skip
    assert labels(KITCHEN, "bread, butter the bread, ham, bread") == [
        "place-bottom-bread", "spread-butter", "add-ham", "place-top-bread",
    ]  # fmt: skip
    prior, _ = parse_steps(KITCHEN, "bread, ham, bread")
    steps, _ = parse_steps(KITCHEN, "butter the bread", prior)
    assert [s.domain_skill for s in steps] == ["spread-butter"]
    assert labels(KITCHEN, "butter it, add ham") == ["spread-butter", "add-ham"]
    # a bread named as the place is left as said, as in the skill's own description
    assert labels(KITCHEN, "Spread butter on the bread.") == ["spread-butter"]


def test_new_ways_to_say_a_known_step():
    # Utterances written for this change: a verb the domain lacks on a thing it names is asked
    # about as that thing's skill ("slap some cheese on it": maybe add cheese, maybe not, as
    # "melt the cheese" is not); a measure ("a handful of") and "the lid" are the domain's.
    assert near(KITCHEN, "Put the bread down. Slap some cheese on it. Lid on.") == [
        ("place-bottom-bread", None),
        ("?slap some cheese on it", "add-cheese"),
        ("place-top-bread", None),
    ]
    assert near(KITCHEN, "melt the cheese") == [("?melt the cheese", "add-cheese")]
    assert labels(KITCHEN, "Start with a slice of bread, add some sliced tomatoes and a "
                  "handful of lettuce, then top it off.") == [
        "place-bottom-bread", "add-tomato", "add-lettuce", "place-top-bread",
    ]  # fmt: skip
    assert labels(KITCHEN, "I'll have ham and cheese on bread please") == [
        "place-bottom-bread", "add-ham", "add-cheese",
    ]  # fmt: skip
    # a remark whose words sound like a skill's is still a remark ("good" / "cut": KT)
    assert labels(SHOP, "Cut the steel and bend it. Sounds good?") == ["cut-metal", "bend-sheet"]


def test_an_ingredient_named_with_a_participle_is_never_dropped():
    # The tagger reads "grated carrot" alone as a verb with its object; it is a thing in a
    # list of steps, so it is an unknown step, not a remark.
    for text in ("bread, grated carrot, bread", "bread, smoked salmon, bread",
                 "bread, sliced cucumber, bread"):  # fmt: skip
        got = labels(KITCHEN, text)
        assert len(got) == 3 and got[1].startswith("?add "), (text, got)


def test_typos_are_corrected_only_towards_domain_words():
    assert correct_typos(KITCHEN, "put a slcie of bread, add chese and letuce thne ham") == (
        "put a slice of bread, add cheese and lettuce then ham"
    )
    # real words stay, even one letter from a domain word ("jam" / "ham", "once" / "one")
    assert correct_typos(KITCHEN, "spread jam once you have the bread") == (
        "spread jam once you have the bread"
    )
    assert recognize_step(SHOP, "dril a hole") == "drill-hole"


def test_evaluation_set_is_large_varied_and_split_by_a_fixed_hash():
    cases = load_eval_set()
    kitchen = [c for c in cases if c["domain"] == "kitchen"]
    shop = [c for c in cases if c["domain"] == "machine_shop"]
    assert len(kitchen) >= 150 and len(shop) >= 40
    assert {c["kind"] for c in kitchen} >= {
        "oov", "request", "selfanswer", "selfcorrect", "slice", "order", "typo", "asr", "long", "short",
    }  # fmt: skip
    for domain_cases in (kitchen, shop):
        halves = {c["split"] for c in domain_cases}
        assert halves == {"dev", "heldout"}
    # The split is a function of the text alone: it never moves when cases are added.
    assert split_of("bread, ham, pickles, bread") == split_of("  Bread, ham,  pickles, bread ")
    assert [split_of(t) for t in ("bread ham bread", "bread, ham, bread")] == ["dev", "heldout"]


def test_a_truthful_person_answers_the_robots_questions():
    expected = ["place-bottom-bread", "add-cheese", "?add bacon", "place-top-bread"]
    steps = [
        PlanStep("place the bottom slice of bread on the plate", "place-bottom-bread", 1.0),
        PlanStep("add nant cheese", None, 0.72, candidate="add-cheese"),  # meant: yes
        PlanStep("add bacon", None, 0.57, candidate="add-ham"),  # bacon is what they meant: no
        PlanStep("add red", None, 0.47, candidate="place-bottom-bread"),  # already there: no
    ]
    answered, asked, yes = answer_questions(expected, steps)
    assert answered == ("place-bottom-bread", "add-cheese", "?add bacon", "?add red")
    assert (asked, yes) == (3, 1)


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a tool a step is done with is no step, even when its name holds a skill's word
        (SHOP, "Bore the plate with a cordless drill, then file the edges with the file.",
         ["drill-hole", "deburr-edges"]),
        (SHOP, "Grab the hacksaw and cut the tube, then bend it.", ["cut-metal", "bend-sheet"]),
        (KITCHEN, "Bread, smear butter on it using the spatula, bread.",
         ["place-bottom-bread", "spread-butter", "place-top-bread"]),
        # ...but "with" a thing that is no tool still names a step ("bread with pesto")
        (KITCHEN, "bread with pesto, then bread",
         ["place-bottom-bread", "?add pesto", "place-top-bread"]),
        # why a step is done is no step, and its "don't" or "cut" negate or add nothing
        (SHOP, "File the edges so that nobody cuts a finger, then bend it.",
         ["deburr-edges", "bend-sheet"]),
        (KITCHEN, "Bread, cheese so it doesn't slide, bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # asking to be told, or for care, is no step
        (SHOP, "Cut the bar and tell me when it is finished.", ["cut-metal"]),
        (SHOP, "Bend it, keep me posted.", ["bend-sheet"]),
        (KITCHEN, "Bread, ham, bread. Take your time, no hurry.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # "scratch that" takes back the step before it
        (SHOP, "Drill it, scratch that, bend it.", ["bend-sheet"]),
        # what needs doing, said of the part, is the step
        (SHOP, "The edges need deburring and the sheet has to be bent.",
         ["deburr-edges", "bend-sheet"]),
        # taking a thing up leads into the step done with it...
        (SHOP, "Take the steel bar and saw it in half.", ["cut-metal"]),
        (KITCHEN, "Get the bread and put one slice on the plate, then ham, then bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # ...unless it is the thing's only step
        (KITCHEN, "Grab a slice of bread, put ham on it, then the other slice.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
    ],
)  # fmt: skip
def test_tools_purposes_news_and_fetching_are_no_steps(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a rule about a step the list names too orders it and adds no second step
        (KITCHEN, "Add the cheese after the lettuce. Bread, lettuce, cheese, bread.",
         ["place-bottom-bread", "add-lettuce", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, cheese, lettuce, bread. Add the cheese after the lettuce.",
         ["place-bottom-bread", "add-lettuce", "add-cheese", "place-top-bread"]),
        # ...while a step the rule alone names is still added
        (KITCHEN, "Bread, cheese, bread. Put ham on before the cheese.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # what the list is about, before a colon, is no step
        (SHOP, "Right, the mounting plate for the pump: cut the sheet and bolt the pump on.",
         ["cut-metal", "fasten-screws"]),
        (KITCHEN, "Sandwich time: bottom bread, lettuce, top bread.",
         ["place-bottom-bread", "add-lettuce", "place-top-bread"]),
        # ...but a request before one keeps the unknown step it names after it
        (KITCHEN, "I'd like a sandwich with ham and mustard: bread, ham, mustard, bread.",
         ["place-bottom-bread", "add-ham", "?add mustard", "place-top-bread"]),
        # a verb of the domain is never half of a run-apart word ("file it" is no "fold")
        (SHOP, "saw it, drill it, file it", ["cut-metal", "drill-hole", "deburr-edges"]),
        (SHOP, "Screw the hinge on after you've bent the sheet.", ["bend-sheet", "fasten-screws"]),
        (SHOP, "Remove the burrs and screw on the cover.", ["deburr-edges", "fasten-screws"]),
        (SHOP, "Take the edge off the plate and bend it.", ["deburr-edges", "bend-sheet"]),
        # the bread after the bottom bread is the top one
        (KITCHEN, "bottom bread, lettuce, bread",
         ["place-bottom-bread", "add-lettuce", "place-top-bread"]),
        (KITCHEN, "top bread last, bread, ham", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # telling the robot to listen, or what it may do once done, is no step...
        (KITCHEN, "Okay robot, listen carefully. Bread first. Then butter. Then bread.",
         ["place-bottom-bread", "spread-butter", "place-top-bread"]),
        (KITCHEN, "Bread, cheese, bread, and you can relax after that.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # ...but what it may do to a thing is one
        (KITCHEN, "Bread, ham, and you can toast it.", ["place-bottom-bread", "add-ham", "?toast it"]),
        (SHOP, "Drill it, then you can bend it.", ["drill-hole", "bend-sheet"]),
        # a greeting or a motto alone is no step
        (SHOP, "Morning. Could you drill the holes in this plate for me?", ["drill-hole"]),
        (SHOP, "Deburr everything, safety first.", ["deburr-edges"]),
    ],
)  # fmt: skip
def test_rules_titles_and_machinists_words(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # a temporal clause's step said again elsewhere only says where the other step goes
        ("Before you close it, add some cheese. Bread, ham, top slice.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        ("After you put the bread down, butter it. Bread, ham, bread.",
         ["place-bottom-bread", "spread-butter", "add-ham", "place-top-bread"]),
        # ...and is a step when it is said nowhere else
        ("Before you put the top slice on, add tomato.", ["add-tomato", "place-top-bread"]),
        # a skill a plan does once said twice is one step
        ("Bread, ham, bread, bread on top.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        ("Bread, lettuce, bread, and cut it, and cut it.",
         ["place-bottom-bread", "add-lettuce", "place-top-bread", "cut-sandwich"]),
        # the sandwich's cut, however it is cut
        ("Bread, ham, bread, then cut it into triangles.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "cut-sandwich"]),
    ],
)  # fmt: skip
def test_clause_references_and_steps_done_once(text, expected):
    assert labels(KITCHEN, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # why a step is done, as an infinitive, is no step
        (SHOP, "Bend the tab to fit the frame, then drill it.", ["bend-sheet", "drill-hole"]),
        # the place a step goes on, named as a step elsewhere too, is that step
        (KITCHEN, "Put the cheese on top of the ham to keep it warm. Bread, ham, cheese, bread.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Put the ham on the cheese. Bread, cheese, ham, bread.",
         ["place-bottom-bread", "add-cheese", "add-ham", "place-top-bread"]),
        # a reminder is the step it reminds of, never a negated one
        (KITCHEN, "Bread, cheese, and don't forget to butter it first, then bread.",
         ["place-bottom-bread", "spread-butter", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, and remember to add ham, then bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "Drill it and don't forget to deburr it.", ["drill-hole", "deburr-edges"]),
        # what comes before a colon and the list after it names again is said once
        (KITCHEN, "Don't forget the tomato: bread, tomato, bread.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        (KITCHEN, "Cut it at the end: bread, cheese, bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread", "cut-sandwich"]),
        # the place an unknown step happens on goes down first when the plan lacks it
        (KITCHEN, "Drizzle honey on a slice of bread, then add ham and the top slice.",
         ["place-bottom-bread", "?add drizzle honey on a slice of bread", "add-ham",
          "place-top-bread"]),
        (KITCHEN, "Put bread on the plate, drizzle some honey on it, then add the top bread.",
         ["place-bottom-bread", "?drizzle some honey on it", "place-top-bread"]),
    ],
)  # fmt: skip
def test_purposes_places_reminders_and_previews(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # an afterthought adds a step, and where it goes may follow on its own
        (KITCHEN, "Bread, cheese, bread. Oh wait, add ham too, before the cheese.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # a step taken out after the list is taken out wherever it stands...
        (KITCHEN, "Bread, ham, tomato, bread. Actually, leave out the tomato.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # ...but "not too much" only says how much
        (KITCHEN, "Bread, tomato, bread, but not too much tomato.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        # "it's" in a temporal clause is the thing the other clause acts on
        (KITCHEN, "Butter the bread once it's on the plate, then cheese, then bread.",
         ["place-bottom-bread", "spread-butter", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Could we have bread, ham and bread?",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a rare verb before "it" is an action the tagger missed, kept as an unknown step
        (SHOP, "Cut the bar, deburr it, and unscrew it.",
         ["cut-metal", "deburr-edges", "?unscrew it"]),
    ],
)  # fmt: skip
def test_afterthoughts_removals_and_rare_verbs(domain, text, expected):
    assert labels(domain, text) == expected


def test_another_object_for_the_cut_and_a_list_item_that_sounds_like_a_step_are_asked_about():
    # "cut the crusts off" is no cut of the sandwich: an unknown step, asked about
    steps, _ = parse_steps(KITCHEN, "Cut the crusts off at the end: bread, cheese, bread.")
    assert [s.domain_skill for s in steps] == [
        "place-bottom-bread",
        "add-cheese",
        "place-top-bread",
        None,
    ]
    assert (steps[-1].text, steps[-1].near_skill) == ("cut the crusts off", "cut-sandwich")
    # "the top brad" in a list is not dropped: asked about as the top slice
    steps, ignored = parse_steps(KITCHEN, "bread, cheese, then the top brad")
    assert ignored == []
    assert [(s.domain_skill, s.near_skill) for s in steps] == [
        ("place-bottom-bread", None),
        ("add-cheese", None),
        (None, "place-top-bread"),
    ]


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a lone "after the tomato" opening a sentence places the step that follows it
        (KITCHEN, "Bread, tomato, bread. After the tomato, lettuce.",
         ["place-bottom-bread", "add-tomato", "add-lettuce", "place-top-bread"]),
        # every conjunct of "start with X and Y" comes first, wherever the words stand
        (KITCHEN, "Cheese and then the top bread. Start with bread and ham.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # a pseudo-cleft around the list is no step
        (KITCHEN, "So what I'd like you to do is bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a list item that is only "the top" is the top slice
        (KITCHEN, "Bread, cheese, and then the top.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # the verb after its object
        (KITCHEN, "Bread, then a thin layer of butter spread over it, then ham, then bread.",
         ["place-bottom-bread", "spread-butter", "add-ham", "place-top-bread"]),
        (SHOP, "Cut the bar, then smooth both cut ends.", ["cut-metal", "deburr-edges"]),
    ],
)  # fmt: skip
def test_places_by_position_openings_clefts_and_late_verbs(domain, text, expected):
    assert labels(domain, text) == expected


def test_real_words_the_domain_names_as_slips_are_corrected():
    # "bred" and "ad" are English words, so only the domain's own list turns them
    assert correct_typos(KITCHEN, "ad ham on the bred") == "add ham on the bread"
    assert correct_typos(SHOP, "ad a bred") == "ad a bred"


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # "would you mind ..." is a polite lead-in, no step
        (KITCHEN, "Would you mind making bread, cheese, bread?",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Do you mind putting ham on bread, then bread?",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a request to make the thing, before a colon, is what the list is about
        (KITCHEN, "Could you make it like this: bread, lettuce, bread.",
         ["place-bottom-bread", "add-lettuce", "place-top-bread"]),
        (KITCHEN, "Please prepare it in this order: bread, tomato, bread.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        # ...but a head a skill names is still a step
        (SHOP, "Make two holes: one at each end.", ["drill-hole"]),
        # making a hole is drilling it, with or without where it goes (it was dropped)
        (SHOP, "Make a hole.", ["drill-hole"]),
        (SHOP, "Make a 6 mm hole, then deburr it.", ["drill-hole", "deburr-edges"]),
        # "Right," opening an instruction is a discourse marker
        (SHOP, "Right, cut the bar and deburr it.", ["cut-metal", "deburr-edges"]),
    ],
)  # fmt: skip
def test_polite_lead_ins_requests_before_a_colon_right_and_made_holes(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # a wish for what is done to it is that step, known or not (it was dropped)
        ("I want it toasted.", ["?toast it"]),
        ("Bread, ham, bread, and I'd like it grilled.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?grill it"]),
        ("I want it buttered: bread, ham, bread.",
         ["place-bottom-bread", "spread-butter", "add-ham", "place-top-bread"]),
        # an instruction before a colon, though the tagger reads its verb as a noun
        ("Toast it: bread, cheese, bread.",
         ["place-bottom-bread", "?toast it", "add-cheese", "place-top-bread"]),
    ],
)  # fmt: skip
def test_a_wished_state_is_the_step_that_makes_it(text, expected):
    assert labels(KITCHEN, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # "don't" before a step's own words takes the step out (it stayed in the plan)
        (SHOP, "Cut it and drill it. Don't drill it.", ["cut-metal"]),
        (KITCHEN, "Bread, cheese, bread, then cut it. Don't cut it.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # ...not when it only says how the step is done
        (KITCHEN, "Bread, cheese, bread. Don't cut it too thin, cut it in half.",
         ["place-bottom-bread", "add-cheese", "place-top-bread", "cut-sandwich"]),
        # "leave it uncut" is "don't cut it"
        (KITCHEN, "Bread, ham, bread, then cut it, no, leave it uncut.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # "hang on" takes back like "wait"; "just bend it" names a planned step, adds none
        (SHOP, "Bend it and fasten it, hang on, don't fasten it yet, just bend it.", ["bend-sheet"]),
        (SHOP, "Cut it, drill it, no wait, don't drill it, just bend it.", ["cut-metal", "bend-sheet"]),
        # "I said X but I meant Y": Y where X was, also with "when"
        (KITCHEN, "Bread, cheese, bread. Oh, I said cheese when I meant ham.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
    ],
)  # fmt: skip
def test_a_step_taken_out_by_dont_leave_it_undone_or_i_meant(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a passive temporal clause is the step it names (it was dropped, or unknown)
        (SHOP, "Drill it once it has been cut.", ["cut-metal", "drill-hole"]),
        (SHOP, "Drill the plate, but only after it's been bent.", ["bend-sheet", "drill-hole"]),
        # "but"/"except" before an order says the order, it removes nothing
        (KITCHEN, "Bread, tomato, cheese, bread, but the tomato goes on after the cheese.",
         ["place-bottom-bread", "add-cheese", "add-tomato", "place-top-bread"]),
        (KITCHEN, "Add cheese, but before that add ham, and before everything place the bread.",
         ["place-bottom-bread", "add-ham", "add-cheese"]),
        # "prior to" is "before"
        (KITCHEN, "Prior to adding the cheese, butter the bread. Then the top slice.",
         ["place-bottom-bread", "spread-butter", "add-cheese", "place-top-bread"]),
        # "at the very end"; the shop's "screws go in"
        (SHOP, "The screws go in at the very end; cut it, then bend it.",
         ["cut-metal", "bend-sheet", "fasten-screws"]),
    ],
)  # fmt: skip
def test_passive_temporal_clauses_but_before_an_order_and_prior_to(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # greetings, thanks and favours asked are no steps
        (KITCHEN, "Hiya! Bread, ham, bread, cheers.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "Got a little favour to ask. Cut the bar and deburr it.", ["cut-metal", "deburr-edges"]),
        # a sandwich made for someone is the request, whatever the verb
        (KITCHEN, "Could you knock me up a sandwich? Bread, lettuce, bread.",
         ["place-bottom-bread", "add-lettuce", "place-top-bread"]),
        (KITCHEN, "Would you be a dear and fetch me a sandwich? Bread, lettuce, bread.",
         ["place-bottom-bread", "add-lettuce", "place-top-bread"]),
        # ...a thing done to the sandwich is a step
        (KITCHEN, "Bread, cheese, bread, then toast the sandwich.",
         ["place-bottom-bread", "add-cheese", "place-top-bread", "?toast the sandwich"]),
        (KITCHEN, "When you have a minute, could I have bread with cheese and another slice on top?",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (KITCHEN, "I fancy some ham, then bread on top.", ["add-ham", "place-top-bread"]),
        # parting off is cutting; "to length" is a detail like "to size"
        (SHOP, "Part it off to length and deburr the end.", ["cut-metal", "deburr-edges"]),
    ],
)  # fmt: skip
def test_greetings_favours_requests_for_someone_and_parting_off(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # "give me" leads a request; it was one unknown step with the bread and cheese in it
        ("Give me bread with ham, please.", ["place-bottom-bread", "add-ham"]),
        ("Give me a minute. Bread, ham, bread.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a filling "in the middle" has bread on both sides, said once
        ("Bread with cheese in the middle, then cut it.",
         ["place-bottom-bread", "add-cheese", "place-top-bread", "cut-sandwich"]),
        ("Bread on the bottom, tomato in the middle and bread on top.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        ("Put cheese in the middle of the bread.", ["place-bottom-bread", "add-cheese"]),
    ],
)  # fmt: skip
def test_give_me_leads_a_request_and_a_filling_in_the_middle_is_closed(text, expected):
    assert labels(KITCHEN, text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # what a skill makes, named alone, is its step (these lost the drilling)
        ("Need two holes.", ["drill-hole"]),
        ("Cut the plate. It needs two holes.", ["cut-metal", "drill-hole"]),
        ("Two holes, then deburr.", ["drill-hole", "deburr-edges"]),
        ("The bracket needs four holes and a bend.", ["drill-hole", "bend-sheet"]),
        # ...and no second step beside the skill's own words
        ("Drill the holes, two holes, 5 mm.", ["drill-hole"]),
        ("Holes? Two. Drill them, then deburr.", ["drill-hole", "deburr-edges"]),
        ("Deburr the holes after you drill them.", ["drill-hole", "deburr-edges"]),
    ],
)  # fmt: skip
def test_what_a_skill_makes_named_alone_is_its_step(text, expected):
    assert labels(SHOP, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # speech with no punctuation is cut where an instruction ends on "it" (all was dropped)
        (SHOP, "bend it drill it no not drill it fasten it", ["bend-sheet", "fasten-screws"]),
        # "after this", and "after" before a verb, are "then" (the cinnamon was dropped)
        (KITCHEN, "Bread, after this some ham, after this bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, cheese. After spread some mustard on it. Bread.",
         ["place-bottom-bread", "add-cheese", "?spread some mustard on it", "place-top-bread"]),
        # a reason, a hedge and a "yeah" are no steps; "put X instead" replaces
        (KITCHEN, "Bread, lettuce because it is healthy, then bread.",
         ["place-bottom-bread", "add-lettuce", "place-top-bread"]),
        (KITCHEN, "Bread, tomato, 3 slices maybe, bread yeah.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread. No ham, put cheese instead.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # an unknown step taken back by its words; what the person does not want is taken out
        (KITCHEN, "Bread, olives, bread. Not olives, sorry.", ["place-bottom-bread", "place-top-bread"]),
        (KITCHEN, "Bread, sour cream, bread. No sour cream.", ["place-bottom-bread", "place-top-bread"]),
        (KITCHEN, "Bread, ham, cheese, bread. The ham I don't want.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread, but not too much ham.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # indirect requests lead into the steps
        (KITCHEN, "Would it be possible to have bread, ham and bread?",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "If you have a moment, cut the bar and drill it.", ["cut-metal", "drill-hole"]),
        (SHOP, "I would appreciate it if you could bend the sheet.", ["bend-sheet"]),
        (SHOP, "Grind off the burrs and bend it.", ["deburr-edges", "bend-sheet"]),
    ],
)  # fmt: skip
def test_run_on_speech_after_as_then_reasons_hedges_and_indirect_requests(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # who is spoken to is no step, and "could you do bread, ..." lists the steps
        (KITCHEN, "Panda, could you do bread, cheese and bread?",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Robot, how much cheese? Lots. So bread, cheese, bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # a word broken off abandons its clause; a stammered word is said once
        (KITCHEN, "Put the ch- sorry, the ham on the bread, then the top slice.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "Bend the sh- actually, before that, drill it. Then bend it.", ["drill-hole", "bend-sheet"]),
        (SHOP, "Bend it, and, and then put the the bolts in.", ["bend-sheet", "fasten-screws"]),
        # "sorry" for nothing takes no step back; "no, no X" still takes X out
        (KITCHEN, "Bread, tomato, bread. Sorry, I'm new at this.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        (KITCHEN, "bread, cheese, ham? no, no ham, just bread on top",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # teaching talk is about the robot: the step around it stays, its anchor too
        (KITCHEN, "You won't know this one yet, but after the ham, add olives. Bread first, bread last.",
         ["place-bottom-bread", "add-ham", "?add olives", "place-top-bread"]),
        (SHOP, "Cut it, then anodize it, which you haven't learned yet.", ["cut-metal", "?anodize it"]),
        # a wished result is its step; handing the result over is no step
        (KITCHEN, "Bread, ham, bread, and make sure it's cut before you serve it.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "cut-sandwich"]),
        (KITCHEN, "Does it need butter? Hmm, yes. Bread, butter, bread.",
         ["place-bottom-bread", "spread-butter", "place-top-bread"]),
        # places said plainly; what the task is made of after "itself is"
        (KITCHEN, "Ham straight on the bread, then bread covering it all.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "The sandwich itself is bread, lettuce, bread; cut it at the end.",
         ["place-bottom-bread", "add-lettuce", "place-top-bread", "cut-sandwich"]),
        (SHOP, "Drill it once the part is cut.", ["cut-metal", "drill-hole"]),
        # an action of its own said first comes before everything
        (KITCHEN, "Rinse the tomato first, then bread, tomato, bread.",
         ["?rinse the tomato", "place-bottom-bread", "add-tomato", "place-top-bread"]),
        # each "before that" goes before the step said just before it
        (SHOP, "Bolt it at the end; before that, drill it, and before that, cut it.",
         ["cut-metal", "drill-hole", "fasten-screws"]),
        # a novice's words for the shop's skills
        (SHOP, "Shorten the bar and smooth down the rough edges.", ["cut-metal", "deburr-edges"]),
        (SHOP, "Make the strip shorter, then get rid of the jagged bits.", ["cut-metal", "deburr-edges"]),
        (SHOP, "I want those pieces screwed together.", ["fasten-screws"]),
    ],
)  # fmt: skip
def test_vocatives_restarts_teaching_talk_and_a_novices_words(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a work order read out: the ops in their numbers' order, whatever order they are said in
        (SHOP, "Op 20 is the drilling, op 10 is the saw cut. Do them in op order.",
         ["cut-metal", "drill-hole"]),
        (SHOP, "Job number 12. Operation 10 shear it, operation 20 brake it to 45, operation 30 fit two bolts.",
         ["cut-metal", "bend-sheet", "fasten-screws"]),
        (SHOP, "Op 10 saw, op 20 anodize, op 30 drill.", ["cut-metal", "?do anodize", "drill-hole"]),
        # a thanks after a question is no answer to it: the question asked for a step
        (SHOP, "Can you deburr it? Great, then bend it.", ["deburr-edges", "bend-sheet"]),
        (SHOP, "Skip the drilling and the painting, just cut it.", ["cut-metal"]),
        # "get the scale off" takes something away: a step, no fetch before the next one
        (SHOP, "Get the scale off, then drill it.", ["?get the scale off", "drill-hole"]),
        (SHOP, "I don't know the names, but make it shorter.", ["cut-metal"]),
        # the machine a step is done on names it; a tolerance and a decimal point are details
        (SHOP, "Run it through the bandsaw, then over to the drill press.", ["cut-metal", "drill-hole"]),
        (SHOP, "Drill a 4.2 mm hole, give or take a tenth, then deburr.", ["drill-hole", "deburr-edges"]),
        # safety remarks and who does it in a recipe told are no steps
        (SHOP, "Goggles on. Bend it, watch your fingers, then you bolt it.", ["bend-sheet", "fasten-screws"]),
        (KITCHEN, "What I usually do is bread, then he'd add the ham, then bread. Do it that way.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a question to the robot inside a list, and its answer, are no steps
        (KITCHEN, "Bread, ham, and can you see the lettuce? Great, lettuce, then bread.",
         ["place-bottom-bread", "add-ham", "add-lettuce", "place-top-bread"]),
        # "would you mind spreading": the request and its verb; what is skipped is each thing named
        (KITCHEN, "Would you mind spreading butter on a slice of bread? Then the top slice.",
         ["place-bottom-bread", "spread-butter", "place-top-bread"]),
        (KITCHEN, "Bread, ham, tomato, cheese, bread, but skip the tomato and the cheese.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # amounts change no step; "half a slice" is no speech slip
        (KITCHEN, "Bread, loads of ham, three or four leaves of lettuce, half a slice of cheese, bread.",
         ["place-bottom-bread", "add-ham", "add-lettuce", "add-cheese", "place-top-bread"]),
        (KITCHEN, "bread, tomatoe, jsut a tiny bit of butter, bread",
         ["place-bottom-bread", "add-tomato", "spread-butter", "place-top-bread"]),
    ],
)  # fmt: skip
def test_work_orders_machines_safety_remarks_questions_and_amounts(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a broken-off word abandons its own clause only, not the steps before it in the sentence
        (SHOP, "Cut it, polish it and then dri- no, deburr it.", ["cut-metal", "?polish it", "deburr-edges"]),
        # "no ham and add pickles" takes out the ham, not the pickles
        (KITCHEN, "Bread, no ham and add pickles, then bread.",
         ["place-bottom-bread", "?add pickles", "place-top-bread"]),
        # a pronoun or "top" said on both sides of a comma is two words, not a stammer
        (SHOP, "Drill the plate, then deburr it, it needs polishing too.",
         ["drill-hole", "deburr-edges", "?polish it"]),
        # a typo is not corrected towards a tool's name: "braze" is no "brake"
        (SHOP, "Cut it, then braze it.", ["cut-metal", "?braze it"]),
        # a question about the things at a list's end keeps every step before it
        (KITCHEN, "Bread, then butter, is the knife clean? Yes, then ham and bread.",
         ["place-bottom-bread", "spread-butter", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, ham, and is it okay to add pickles too?",
         ["place-bottom-bread", "add-ham", "?add pickles"]),
        # handing over names a step when it names a machine; a tolerance ends at a clause
        (SHOP, "Deburr it before you take it to the drill press.", ["deburr-edges", "drill-hole"]),
        (SHOP, "Cut it to 250 mm plus or minus 1 mm before you drill it.", ["cut-metal", "drill-hole"]),
        # a safety remark is short and whole; "cool" after a question is a verb, no thanks
        (SHOP, "Wear the gloves while you polish it, then cut it.",
         ["?wear the gloves while you polish it", "cut-metal"]),
        (KITCHEN, "Bread, ham, bread. Is it warm? Cool it in the fridge.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?cool it in the fridge"]),
        # "before that" after a remark goes before the step said last
        (SHOP, "Fasten it last; before that, bend it, make it look nice, and before that, deburr it.",
         ["deburr-edges", "bend-sheet", "fasten-screws"]),
        # "do the polishing" is the polishing, with no verb carried over
        (SHOP, "Cut it, do the polishing, then drill it.", ["cut-metal", "?polish", "drill-hole"]),
    ],
)  # fmt: skip
def test_readings_never_swallow_a_step_said_beside_them(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # the place a step happens, said alone, is that step, with no verb carried onto it
        (SHOP, "Cut the bar, then over to the welder, then deburr.",
         ["cut-metal", "?over to the welder", "deburr-edges"]),
        (KITCHEN, "Bread, cheese, bread, then into the oven for a minute.",
         ["place-bottom-bread", "add-cheese", "place-top-bread", "?into the oven for a minute"]),
        # a state it should be in, with a verb the domain lacks, is an unknown step (they were dropped)
        (SHOP, "Cut it; it should be oiled before it goes on the shelf.", ["cut-metal", "?oil it"]),
        (KITCHEN, "Bread, ham, bread, and it should be wrapped in foil.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?wrap it in foil"]),
        (KITCHEN, "Bread, ham, bread, and I want the whole thing grilled.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?grill the whole thing"]),
        # "final step:" is an order word; "before that" after a clause's reference
        (SHOP, "Final step: paint it. Cut it and drill it.", ["cut-metal", "drill-hole", "?paint it"]),
        (SHOP, "Before you box it, polish it; before that, bend it.", ["bend-sheet", "?polish it", "?box it"]),
        # "..., and before you add the ham, spread X": when the next step happens
        (KITCHEN, "Lay a slice of bread down, and before you add the cheese, smear some jam on it. Then the top slice.",
         ["place-bottom-bread", "?smear some jam on it", "add-cheese", "place-top-bread"]),
    ],
)  # fmt: skip
def test_a_place_a_wished_state_and_a_clause_before_a_step_keep_unknown_steps(
    domain, text, expected
):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # work a participle names that no word list knows, said as done to the part (dropped)
        (SHOP, "Get it sandblasted first, then drill the two holes.", ["?get it sandblasted", "drill-hole"]),
        (SHOP, "Get the bracket anodized and then fasten it.", ["?get the bracket anodized", "fasten-screws"]),
        (SHOP, "It should be galvanized once it's bent.", ["bend-sheet", "?get it galvanized"]),
        (SHOP, "The frame needs to be galvanized.", ["?get the frame galvanized"]),
        (SHOP, "Bolt the guard on once you've had it powder coated, and cut it to size before any of that.",
         ["cut-metal", "?get the guard powder coated", "fasten-screws"]),
        # a fetch stays a fetch, a known verb stays a step
        (SHOP, "Get it bent and then drill it.", ["bend-sheet", "drill-hole"]),
        # "X it" is a verb and its object, no run-apart word ("blue it" is no "bolt")
        (SHOP, "Bend the hook, then blue it and oil it.", ["bend-sheet", "?blue it", "?oil it"]),
        # cutting a thread or a keyway makes a feature: another operation than parting stock
        (SHOP, "Saw the rod to length, then cut a thread on one end.", ["cut-metal", "?cut a thread on one end"]),
        (SHOP, "Cut the shaft to 150 and then cut a keyway in it.", ["cut-metal", "?cut a keyway in it"]),
        (SHOP, "Cut the bar to 200 mm.", ["cut-metal"]),
        # a list numbered "1) 2) 3)" in one line
        (SHOP, "1) saw to 400 2) face off both ends 3) drill 4) deburr",
         ["cut-metal", "?face off both ends", "drill-hole", "deburr-edges"]),
        # a compound verb whose first word the tagger takes for a name
        (SHOP, "Saw it, centre punch the hole positions, drill them.",
         ["cut-metal", "?centre punch the hole positions", "drill-hole"]),
        # an unknown step taken back by "don't" or by its gerund
        (SHOP, "Drill it and tap it, no wait, don't tap it, ream it instead.", ["drill-hole", "?ream it"]),
        (KITCHEN, "Bread, butter, ham, bread, and toast it, actually forget the toasting, just cut it.",
         ["place-bottom-bread", "spread-butter", "add-ham", "place-top-bread", "cut-sandwich"]),
        (SHOP, "Drill it, then don't oil it.", ["drill-hole"]),
        # two things of one unknown step; "and" before a step or a known thing still splits
        (KITCHEN, "Bread, ham, then sprinkle a bit of salt and pepper over the ham, then bread.",
         ["place-bottom-bread", "add-ham", "?sprinkle a bit of salt and pepper over the ham", "place-top-bread"]),
        (KITCHEN, "Bread, sprinkle salt and ham, bread.",
         ["place-bottom-bread", "?sprinkle salt", "add-ham", "place-top-bread"]),
        # a request asked as a chance
        (KITCHEN, "Morning! Any chance of a bread, tomato, lettuce, bread? Cheers.",
         ["place-bottom-bread", "add-tomato", "add-lettuce", "place-top-bread"]),
        (KITCHEN, "Is there any chance of some ham on bread, with bread on top?",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # the clause before a step has a step of its own: it stays before the main clause's
        (KITCHEN, "Once you've drizzled the honey over the cheese, put the top slice on. Bread and cheese first.",
         ["place-bottom-bread", "add-cheese", "?drizzled the honey over the cheese", "place-top-bread"]),
        (KITCHEN, "Put the top slice on after you drizzle the honey. Start with bread and cheese.",
         ["place-bottom-bread", "add-cheese", "?drizzle the honey", "place-top-bread"]),
        # a step led by a verb of its own is no spreading for the butter it names
        (KITCHEN, "Bread, cheese, bread, then fry it in butter.",
         ["place-bottom-bread", "add-cheese", "place-top-bread", "?fry it in butter"]),
        (KITCHEN, "Bread, ham, bread, and also sprinkle some cress on the ham.",
         ["place-bottom-bread", "add-ham", "?sprinkle some cress on the ham", "place-top-bread"]),
        # "last of all" alone; "before that" holds for the rest of its sentence; "before any of that"
        (SHOP, "Last of all, oil it; before that, drill and deburr the holes.", ["drill-hole", "deburr-edges", "?oil it"]),
        (SHOP, "Paint it at the end. Before that, cut it and drill it and deburr it.",
         ["cut-metal", "drill-hole", "deburr-edges", "?paint it"]),
        (SHOP, "Fasten it last; before that, bend it, and before that, deburr it.",
         ["deburr-edges", "bend-sheet", "fasten-screws"]),
        (SHOP, "Drill it and bend it. Before all that, cut it.", ["cut-metal", "drill-hole", "bend-sheet"]),
        (SHOP, "Bend it, and cut it before any of that.", ["cut-metal", "bend-sheet"]),
    ],
)  # fmt: skip
def test_participles_features_take_backs_and_before_that_runs(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # one word between instructions is a step, though the tagger reads it as an adjective
        (SHOP, "Cut it, anneal, then bend.", ["cut-metal", "?anneal", "bend-sheet"]),
        (SHOP, "Drill, ream, tap.", ["drill-hole", "?ream", "?tap"]),
        # ...among things, and as praise, none
        (KITCHEN, "Bread, ham, bread, simple.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread, perfect.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # an opening carries no verb over
        (KITCHEN, "Start with the bread, then the mayo, then lettuce and bread.",
         ["place-bottom-bread", "?add the mayo", "add-lettuce", "place-top-bread"]),
        # passives with "gets" and "is to be"; work it gets or wants
        (KITCHEN, "Bread, ham, bread, then the sandwich gets grilled.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?grill the sandwich"]),
        (SHOP, "The part is to be painted after bending.", ["bend-sheet", "?paint the part"]),
        (SHOP, "Cut and then it wants a good scrub.", ["cut-metal", "?give it a good scrub"]),
        (SHOP, "It gets a coat of paint.", ["?give it a coat of paint"]),
        (SHOP, "It needs two holes.", ["drill-hole"]),
        (KITCHEN, "Bread, ham, bread. It needs a bigger plate.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "Bend it, and then we'll need it sprayed.", ["bend-sheet", "?spray it"]),
        # a step named by its gerund and where it comes
        (SHOP, "Drill the holes; countersinking comes after that.", ["drill-hole", "?do the countersinking"]),
        (SHOP, "Cut it. The welding is next, then bend it.", ["cut-metal", "?weld", "bend-sheet"]),
        (SHOP, "Next up is the milling, then drill.", ["?mill", "drill-hole"]),
        (SHOP, "Drill and then some light sanding.", ["drill-hole", "?do some light sanding"]),
        (SHOP, "Cut it, then it goes to the brake.", ["cut-metal", "bend-sheet"]),
        # a rare verb the tagger takes for a name, with its object after it
        (KITCHEN, "Bread, tomato, then scatter some basil leaves over it, bread.",
         ["place-bottom-bread", "add-tomato", "?scatter some basil leaves over it", "place-top-bread"]),
    ],
)  # fmt: skip
def test_lone_words_gerunds_passives_and_where_it_goes(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    ("domain", "text", "expected"),
    [
        # a "don't" that says how takes no step back
        (SHOP, "Paint it, but don't paint the holes.", ["?paint it"]),
        (KITCHEN, "Bread, ham, bread, and toast it, but don't toast the bottom.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?toast it"]),
        # "and" before a second verb or after a pronoun object is two steps
        (KITCHEN, "Bread, ham, bread, then toast it and serve.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?toast it", "?serve"]),
        (SHOP, "Sand it and prime.", ["?sand it", "?prime"]),
        # a sentence adverb or a noun before "the" is no verb
        (SHOP, "Drill it. Apparently the holes are 6 mm.", ["drill-hole"]),
        (KITCHEN, "Bread, ham, bread. Thanks a million!", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # stock named by a feature's word is cut ("the thread rod", "the threads off")
        (SHOP, "Cut the thread rod to 300 mm.", ["cut-metal"]),
        (SHOP, "Cut the threads off, then deburr.", ["cut-metal", "deburr-edges"]),
        (SHOP, "Cut an M8 thread on the end.", ["?cut an m8 thread on the end"]),
        # a thing in -ing is no work; "everything" is no thing
        (KITCHEN, "Bread, ham, then the filling is next, then bread.",
         ["place-bottom-bread", "add-ham", "?add the filling", "place-top-bread"]),
        (SHOP, "Cut it, everything is first.", ["cut-metal"]),
        # how it will be, and what it needs that is no work, are no steps
        (SHOP, "Drill it. It gets boring after a while.", ["drill-hole"]),
        (SHOP, "It will be painted by the customer.", []),
        (SHOP, "The part will be shipped on Friday.", []),
        (KITCHEN, "Bread, ham, bread. It needs a minute.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # the task's noun with a participle of someone's doing is a request, or a remark
        (KITCHEN, "Can I have the sandwich I ordered? Bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "The bracket is finished, just deburr it.", ["deburr-edges"]),
        # a chance asked about is no order
        (KITCHEN, "Is there any chance the bread is fresh? Bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Any chance of some pickles on it? Bread, ham, bread.",
         ["place-bottom-bread", "?add some pickles on it", "add-ham", "place-top-bread"]),
        # a thing asked for in a sentence of its own beside the steps is a step
        (KITCHEN, "Can I have some pickles on it? Bread, ham, bread.",
         ["place-bottom-bread", "?add some pickles on it", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread. And some pickles.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?add some pickles"]),
        (KITCHEN, "Bread, ham, bread. My favourite.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a list of the verb's objects keeps the verb
        (SHOP, "Paint it, then the frame.", ["?paint it", "?paint the frame"]),
        (KITCHEN, "Toast the bread, then add ham and pickles, then close the sandwich",
         ["?toast the bread", "add-ham", "?add pickles", "place-top-bread"]),
        # an order word after a clause stays out of it
        (SHOP, "Bend it after you drill it last.", ["drill-hole", "bend-sheet"]),
        # "step 1)" is a number; a name is no compound verb; an adverb says how
        (SHOP, "Step 1) cut it, step 2) drill it.", ["cut-metal", "drill-hole"]),
        (SHOP, "Saw it, Bob check the hole positions, drill them.", ["cut-metal", "drill-hole"]),
        (SHOP, "I want it neatly bent.", ["bend-sheet"]),
        (SHOP, "Drill a hole, then make it bigger.", ["drill-hole", "?drill bigger"]),
    ],
)  # fmt: skip
def test_readings_of_the_review_keep_remarks_objects_and_orders(domain, text, expected):
    assert labels(domain, text) == expected


def test_a_dropped_step_may_be_counted_with_its_words_matched_up_to_inflection():
    assert not label_matches("?toasted", "?toast the whole thing")
    assert label_matches("?toasted", "?toast the whole thing", inflections=True)
    assert label_matches("?tapping", "?tap it for an m5 bolt", inflections=True)
    assert not label_matches("?pickles", "?add olives", inflections=True)
    assert not label_matches("add-ham", "add-hams", inflections=True)  # skills stay exact
    result = CaseResult("k1", ("add-ham", "?toasted"), ("add-ham", "?toast it"))
    assert unknown_flag_counts([result]) == (1, 0, 1, 1)
    assert unknown_flag_counts([result], inflections=True) == (1, 1, 1, 0)
    assert not result.ok  # the exact sequence is never matched loosely


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # a step put off until something is done is still a step, after it
        (SHOP, "Paint it, but don't paint it until it's bent.", ["bend-sheet", "?paint it"]),
        (SHOP, "Bend the sheet. Don't paint it until it's bent.", ["bend-sheet", "?paint it"]),
        (SHOP, "Don't paint it until you've bent it.", ["bend-sheet", "?paint it"]),
        (SHOP, "Don't deburr it until it's drilled. Drill it.", ["drill-hole", "deburr-edges"]),
        (SHOP, "Drill it, but not until it's bent.", ["bend-sheet", "drill-hole"]),
        (KITCHEN, "Bread, ham, bread. Don't add the cheese until the ham is on.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Don't cut it until it's closed. Bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "cut-sandwich"]),
        (KITCHEN, "Don't drizzle the honey until the cheese is on. Bread, cheese, bread.",
         ["place-bottom-bread", "add-cheese", "?drizzle the honey", "place-top-bread"]),
        # what a step goes on until is no step; waiting is no step put off
        (SHOP, "Cut it, then bend it. Don't stop until it's fully bent.", ["cut-metal", "bend-sheet"]),
        (KITCHEN, "Toast the bread until it's golden, then add ham and the top slice.",
         ["?toast the bread", "add-ham", "place-top-bread"]),
        # a step said again with its time is the same step, placed by that time
        (SHOP, "Paint it after it is bent. Bend it, then paint it.", ["bend-sheet", "?paint it"]),
        (SHOP, "Bend it, paint it, but paint it after you deburr it, deburr it.",
         ["bend-sheet", "deburr-edges", "?paint it"]),
        (KITCHEN, "Bread, then cheese, but don't add the cheese until the ham is on, then bread.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        (SHOP, "Drill it, then paint it, then drill it again and paint it again.",
         ["drill-hole", "?paint it", "drill-hole", "?paint it again"]),
        # a list around a clause keeps its places ("..., bread" is the top slice, after)
        (KITCHEN, "Bread, cheese, ham, but add the cheese after you add the ham, bread.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # "the top" put on is the top slice
        (KITCHEN, "Bread, ham, and put the top on.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, ham, then put the top on after the cheese.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, ham, then the top goes on.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, cheese on top, then bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # "the holes are drilled" is the drilling, not work no skill covers
        (SHOP, "After the holes are drilled, deburr it.", ["drill-hole", "deburr-edges"]),
        (SHOP, "Once the holes are drilled, polish it.", ["drill-hole", "?polish it"]),
    ],
)  # fmt: skip
def test_steps_put_off_said_again_and_the_top_put_on(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # work said in the passive is a step; one no skill covers is asked about
        (SHOP, "Cut the bracket, then it is anodized.", ["cut-metal", "?get it anodized"]),
        (SHOP, "Drill it, then the part is galvanized.", ["drill-hole", "?get the part galvanized"]),
        (SHOP, "After it had been painted, bend it.", ["?paint it", "bend-sheet"]),
        (SHOP, "Cut it, then it gets painted.", ["cut-metal", "?paint it"]),
        # work done already is no step; a state is no work
        (SHOP, "The sheet is bent already, so just drill it.", ["drill-hole"]),
        (SHOP, "The holes have already been drilled, so deburr them.", ["deburr-edges"]),
        (KITCHEN, "The bread is buttered already, so add ham and the top slice.",
         ["add-ham", "place-top-bread"]),
        (KITCHEN, "The ham is sliced, add it to the bread.", ["place-bottom-bread", "add-ham"]),
        (SHOP, "The bracket is finished, just deburr it.", ["deburr-edges"]),
    ],
)  # fmt: skip
def test_work_said_in_the_passive_and_work_done_already(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # held back for the person's say-so is no step put off; a wait the robot cannot see
        # is left as said
        (SHOP, "Cut the metal and don't drill until I tell you.", ["cut-metal"]),
        (KITCHEN, "Bread, ham, and don't cut it until I tell you.", ["place-bottom-bread", "add-ham"]),
        (SHOP, "Cut it to 100 mm, but don't bend it until I've checked it.", ["cut-metal"]),
        (SHOP, "Do not bend it till you've cut it.", ["cut-metal", "bend-sheet"]),
        (KITCHEN, "Don't butter it until it's on the plate.", ["place-bottom-bread", "spread-butter"]),
        (KITCHEN, "Don't add the tomato until right before the top slice. Bread, ham, tomato, bread.",
         ["place-bottom-bread", "add-ham", "add-tomato", "place-top-bread"]),
        # an until clause that names work keeps it
        (SHOP, "Wait until it's been cut, then drill it.", ["cut-metal", "drill-hole"]),
        # a step on another thing, or with other slots, is another step
        (KITCHEN, "Bread, butter, ham, then butter the top slice before you put it on.",
         ["place-bottom-bread", "spread-butter", "add-ham", "spread-butter", "place-top-bread"]),
        (SHOP, "Drill a 6 mm hole, bend it, and drill an 8 mm hole after you bend it.",
         ["drill-hole", "bend-sheet", "drill-hole"]),
        (KITCHEN, "Bread, cheese, ham, and more cheese after the ham, then bread.",
         ["place-bottom-bread", "add-cheese", "add-ham", "add-cheese", "place-top-bread"]),
        # more about the main clause's step after the clause stays with it
        (SHOP, "Drill it before you bend it, 6 mm holes.", ["drill-hole", "bend-sheet"]),
        # "on top on the ham" is a place
        (KITCHEN, "Bread, ham, then put cheese on top on the ham, then bread.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # a passive that says how a thing stands, or what was done, is no step
        (SHOP, "It has been cut. Drill it.", ["drill-hole"]),
        (SHOP, "The edges were deburred by hand, bend it.", ["bend-sheet"]),
        (SHOP, "The part is clamped in the vise, now drill it.", ["drill-hole"]),
        (SHOP, "The steel is cold rolled, cut it to 200 mm.", ["cut-metal"]),
        (SHOP, "It was cut yesterday, now bend it.", ["bend-sheet"]),
        (SHOP, "It's already bent, so drill two holes.", ["drill-hole"]),
        (SHOP, "Cut the bracket, and then it's powder coated.", ["cut-metal", "?get it powder coated"]),
    ],
)  # fmt: skip
def test_the_review_of_put_off_restated_and_passive_steps(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # how things stand before the steps is no step; the same words as a time are one
        (KITCHEN, "The bread is on the plate, now add ham and the top slice.",
         ["add-ham", "place-top-bread"]),
        (KITCHEN, "I've buttered it myself, so just ham and the top slice.",
         ["add-ham", "place-top-bread"]),
        (SHOP, "It's already been cut and deburred, just bend it.", ["bend-sheet"]),
        (KITCHEN, "As soon as the bread's on the plate, butter it, then ham.",
         ["place-bottom-bread", "spread-butter", "add-ham"]),
        (KITCHEN, "Once the bread is on the plate, spread butter, then add ham, then bread on top.",
         ["place-bottom-bread", "spread-butter", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread on the plate, ham, bread.", ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "Cut it, and deburred edges please.", ["cut-metal", "deburr-edges"]),
        # "all it needs now is ...": the steps
        (SHOP, "All it needs now is a bend and two holes.", ["bend-sheet", "drill-hole"]),
    ],
)  # fmt: skip
def test_how_things_stand_and_all_it_needs(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    "domain,text,done",
    [
        (KITCHEN, "The ham's on it now, add cheese.", "add-ham"),
        (KITCHEN, "The bread's buttered, add ham.", "spread-butter"),
        (SHOP, "The sheet's cut, drill it.", "cut-metal"),
        (SHOP, "It was cut yesterday so drill it.", None),
    ],
)
def test_a_state_said_with_an_apostrophe_plans_no_work_and_keeps_the_step_after_it(
    domain, text, done
):
    got = labels(domain, text)
    assert done not in got
    assert any(
        step.startswith("?") or step in ("add-cheese", "add-ham", "drill-hole") for step in got
    )


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # "no rush" after a question is no answer to it: the question's step stays
        (SHOP, "Could you bend this sheet? No rush.", ["bend-sheet"]),
        (SHOP, "Can you drill it? No worries if not.", ["drill-hole"]),
        # "sorry" after a correction is for the slip; alone it still takes a step back
        (KITCHEN, "Bread, salami, I mean cheese, sorry, the salami is for later, then the top slice.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, ham, sorry, cheese, then bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # bread on both sides is both slices
        (KITCHEN, "Cheese and tomato with bread on both sides.",
         ["place-bottom-bread", "add-cheese", "add-tomato", "place-top-bread"]),
        (KITCHEN, "ham and lettuce, bread top and bottom",
         ["place-bottom-bread", "add-ham", "add-lettuce", "place-top-bread"]),
        (KITCHEN, "Bread, tomato, bread, ta.", ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        # the answer to one's own question, said again in the list, is the list's step
        (KITCHEN, "What goes on it? Tomato, I think. So bread, tomato, bread.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        (SHOP, "Screws or rivets? Screws. So bend it, then screw it on.",
         ["bend-sheet", "fasten-screws"]),
        (SHOP, "Glue or bolts? Bolts.", ["fasten-screws"]),
        # what is left out, left alone or said about someone else is no step
        (KITCHEN, "Bread, ham, bread. Actually leave the ham out.",
         ["place-bottom-bread", "place-top-bread"]),
        (SHOP, "Drill it and leave it at that.", ["drill-hole"]),
        (KITCHEN, "Bread, cheese, bread. She doesn't want tomato, she says.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread, and it doesn't need butter.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # a wish said for someone is the step; the bread said buttered is buttered
        (KITCHEN, "Bread, ham, bread. He'd like it toasted.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?toast"]),
        (KITCHEN, "A slice of bread, buttered to the edges, then cheese and the top.",
         ["place-bottom-bread", "spread-butter", "add-cheese", "place-top-bread"]),
        (SHOP, "First you cut it, then you drill it.", ["cut-metal", "drill-hole"]),
    ],
)  # fmt: skip
def test_no_rush_slips_both_sides_own_answers_and_talk_about_others(domain, text, expected):
    assert_plan(labels(domain, text), expected)


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # where a step goes, said of a step planned already, moves it: one step, not two
        (KITCHEN, "Bread, cheese, lettuce, bread, but the lettuce comes first.",
         ["place-bottom-bread", "add-lettuce", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Bread, ham, tomato, bread. The ham goes on last.",
         ["place-bottom-bread", "add-tomato", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, ham, tomato, bread; ham first.",
         ["place-bottom-bread", "add-ham", "add-tomato", "place-top-bread"]),
        (SHOP, "Cut it, drill it, bend it; the bending comes first.",
         ["bend-sheet", "cut-metal", "drill-hole"]),
        (SHOP, "Drill it and deburr it, the deburring goes last.", ["drill-hole", "deburr-edges"]),
        # more of it said with its place is another step
        (SHOP, "Drill two holes and deburr them, then drill one more hole last.",
         ["drill-hole", "deburr-edges", "drill-hole"]),
        # a step not said before, with its place, is a step there
        (KITCHEN, "Bread, ham, bread. The cheese goes first.",
         ["place-bottom-bread", "add-cheese", "add-ham", "place-top-bread"]),
        # "after the holes": after the step that makes them
        (SHOP, "Bend the tab and drill the holes. The bend comes after the holes.",
         ["drill-hole", "bend-sheet"]),
        (SHOP, "Cut it, bend it, drill it. The drilling comes before the bend.",
         ["cut-metal", "drill-hole", "bend-sheet"]),
    ],
)  # fmt: skip
def test_where_a_step_goes_said_of_it_moves_it(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # the person's comings and goings only say when
        (SHOP, "Bend the tabs and fasten the panel before you go home.", ["bend-sheet", "fasten-screws"]),
        (SHOP, "Once I get back, drill it.", ["drill-hole"]),
        (SHOP, "Drill it before you paint it.", ["drill-hole", "?paint"]),
        (KITCHEN, "Before I leave, make me bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # work done already, said with "already" after the last participle
        (SHOP, "It was cut and deburred already, so bend it.", ["bend-sheet"]),
        (SHOP, "Cut it and file the ends.", ["cut-metal", "deburr-edges"]),
        # held off until something is done: put off; until the person says so: held back
        (SHOP, "Hold off on the bending until I've measured it, then bend it and deburr it.",
         ["bend-sheet", "deburr-edges"]),
        (SHOP, "Cut it, and hold off on the painting until it's deburred.",
         ["cut-metal", "deburr-edges", "?painting"]),
        (KITCHEN, "Bread, ham, bread. No cut until I say.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
    ],
)  # fmt: skip
def test_comings_and_goings_done_already_and_held_off(domain, text, expected):
    assert_plan(labels(domain, text), expected)


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # after it is all put together: after every step
        (KITCHEN, "Grill it, but not until it's all put together: bread, cheese, bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread", "?grill"]),
        (SHOP, "Paint it once it's all finished: cut, drill, bend.",
         ["cut-metal", "drill-hole", "bend-sheet", "?paint"]),
        # "one on the plate ... the other on top": the two slices
        (KITCHEN, "Put one on the plate, add ham, and put the other on top.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # thinking again moves the steps said again; a new one is added
        (KITCHEN, "Bread, ham, tomato, bread. On second thought, the tomato first and the ham after it.",
         ["place-bottom-bread", "add-tomato", "add-ham", "place-top-bread"]),
        (SHOP, "Cut it, drill it, bend it. Come to think of it, bend it and then drill it.",
         ["cut-metal", "bend-sheet", "drill-hole"]),
        (KITCHEN, "Bread, ham, bread. On second thought, add cheese too.",
         ["place-bottom-bread", "add-ham", "add-cheese", "place-top-bread"]),
        # "after the cheese", said of a step planned already, moves it; "more" adds one
        (KITCHEN, "Bread, ham, cheese, bread. Put the ham after the cheese.",
         ["place-bottom-bread", "add-cheese", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, ham, cheese, bread, and more ham after the cheese.",
         ["place-bottom-bread", "add-ham", "add-cheese", "add-ham", "place-top-bread"]),
    ],
)  # fmt: skip
def test_after_it_is_all_made_the_other_slice_and_thinking_again(domain, text, expected):
    assert_plan(labels(domain, text), expected)


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # a question kept as a request, said again in the list, is one step
        (KITCHEN, "Could you add some cheese? No rush. Bread, cheese, bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (SHOP, "Bend it? No rush. Cut it, bend it, fasten it.",
         ["cut-metal", "bend-sheet", "fasten-screws"]),
        # "no worries" / "no problem" after a question answers it
        (KITCHEN, "Lettuce? No worries, skip it.", []),
        (SHOP, "Cut it to 50? No problem, then drill it.", ["drill-hole"]),
        # the answer's step stays when the later one is more of it
        (KITCHEN, "Ham? Yes, ham. Then cheese, then more ham.", ["add-ham", "add-cheese", "add-ham"]),
        (SHOP, "What first? Drill it. Then bend it, then drill it again.",
         ["drill-hole", "bend-sheet", "drill-hole"]),
        # a wish before the list, said again in it, is one step
        (KITCHEN, "My son likes tomato. Bread, tomato, bread.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        # left out somewhere or for a while is no step taken out; a machine left off neither
        (KITCHEN, "Bread, ham, bread, then leave the ham out of the fridge.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?leave"]),
        (SHOP, "Cut it with the saw, then leave the saw off.", ["cut-metal", "?leave"]),
        (KITCHEN, "Bread, ham, tomato, bread, leave the tomato off.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # "the ham for my dad" is the ham; "the ham is for my dad" is no step
        (KITCHEN, "Bread, then the ham for my son, then bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Bread, cheese, bread; the cheese is for my son.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        # more of it, said with its place, is another step
        (KITCHEN, "Bread, ham, cheese, bread, and more cheese goes on last.",
         ["place-bottom-bread", "add-ham", "add-cheese", "add-cheese", "place-top-bread"]),
        # how a thing comes is no step; where a step comes is its place
        (SHOP, "Steel comes in bars. Cut the bar.", ["cut-metal"]),
        (SHOP, "The cut comes first, then drill, then deburr.",
         ["cut-metal", "drill-hole", "deburr-edges"]),
        (SHOP, "Cut, drill, the screws go in last.", ["cut-metal", "drill-hole", "fasten-screws"]),
        (SHOP, "Cut, bend, drill. The bend has to go last.", ["cut-metal", "drill-hole", "bend-sheet"]),
        (SHOP, "Bend the tab and drill two holes. The bend, that's 45 degrees, comes after the holes.",
         ["drill-hole", "bend-sheet"]),
        # bread either side of a thing is both slices; the bread as an object is not
        (KITCHEN, "Put bread either side of the cheese.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (KITCHEN, "Toast the bread on both sides, then ham.",
         ["?toast the bread on both sides", "add-ham"]),
        # "sorry" after "no wait": for the slip; "sorry about that" takes nothing back
        (KITCHEN, "Bread, cheese, no wait, tomato, sorry, bread.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        (KITCHEN, "Bread, ham, bread. Sorry about that.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # "she wants ...", "he likes ...": wishes
        (SHOP, "She wants it drilled.", ["drill-hole"]),
        (KITCHEN, "He wants bread, cheese and bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
    ],
)  # fmt: skip
def test_the_review_of_answers_wishes_leaving_out_and_where_steps_come(domain, text, expected):
    assert_plan(labels(domain, text), expected)


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # "don't X before Y" is X after Y; what it would cost otherwise is no step
        (KITCHEN, "Bread, ham, bread, and don't cut it before it's closed.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "cut-sandwich"]),
        (SHOP, "Don't bend it before it's drilled or it'll crack.", ["drill-hole", "bend-sheet"]),
        # put off until no step but the other one: that one
        (KITCHEN, "Bread on the plate, but don't add anything until you've buttered it, then ham.",
         ["place-bottom-bread", "spread-butter", "add-ham"]),
        # how well it is done is no word of a step
        (KITCHEN, "Bread and cheese. Once the cheese is on properly, add the top slice.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
    ],
)  # fmt: skip
def test_not_before_anything_until_and_how_well(domain, text, expected):
    assert labels(domain, text) == expected


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # going on from a question or a wish ("Then ..."), a step said again is another one
        (SHOP, "Can you cut the tube? Then deburr it and cut it again.",
         ["cut-metal", "deburr-edges", "cut-metal"]),
        (KITCHEN, "Could you add tomato? Then ham, then tomato.", ["add-tomato", "add-ham", "add-tomato"]),
        (SHOP, "I need you to drill it. Then bend it, then drill it.",
         ["drill-hole", "bend-sheet", "drill-hole"]),
        # an answer is replaced even by a step said in a "then" sentence
        (SHOP, "Holes or slots? Holes. Bend it. Then drill the holes.", ["bend-sheet", "drill-hole"]),
        # a question or a wish said again in a fresh list is one step
        (KITCHEN, "Would you add cheese? Bread, cheese, bread.",
         ["place-bottom-bread", "add-cheese", "place-top-bread"]),
        (SHOP, "My boss wants it deburred. Cut it, deburr it.", ["cut-metal", "deburr-edges"]),
        # "no problem if not" keeps the question's step
        (KITCHEN, "Can you add lettuce? No problem if not.", ["add-lettuce"]),
        # "leave X out of it / for now" takes X out
        (KITCHEN, "Bread, ham, cheese, bread, but leave the cheese out of it.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (SHOP, "Cut, drill, deburr, and leave the drilling out for now.", ["cut-metal", "deburr-edges"]),
        # thinking again with more of it adds it
        (KITCHEN, "Bread, cheese, bread. On second thought, extra cheese.",
         ["place-bottom-bread", "add-cheese", "add-cheese", "place-top-bread"]),
        # "once they're done" is after the step just said, not after everything
        (SHOP, "Drill the holes, and once they're done, deburr, then bend.",
         ["drill-hole", "deburr-edges", "bend-sheet"]),
        # "comes" as a step's coming; a thing that comes some way is no step
        (SHOP, "Next comes the bend.", ["bend-sheet"]),
        (SHOP, "Come and cut it.", ["cut-metal"]),
        (KITCHEN, "Bread, ham, and the tomato comes in after the ham, then bread.",
         ["place-bottom-bread", "add-ham", "add-tomato", "place-top-bread"]),
        (KITCHEN, "The ham comes in slices. Bread, ham, bread.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # the bread either side of a thing, with "the"
        (KITCHEN, "Put the bread either side of the tomato.",
         ["place-bottom-bread", "add-tomato", "place-top-bread"]),
        # a thing left to cool, "no need to wait", "make me happy": as they were
        (SHOP, "Before you leave it to cool, bend it.", ["bend-sheet", "?leave it to cool"]),
        (SHOP, "Bend it, no need to wait until it cools.", ["bend-sheet"]),
        (KITCHEN, "Make me happy and add ham.", ["add-ham"]),
        (KITCHEN, "Bread, cheese for my dad, bread.", ["place-bottom-bread", "add-cheese", "place-top-bread"]),
    ],
)  # fmt: skip
def test_the_second_review_of_requests_said_again_leaving_out_and_coming(domain, text, expected):
    assert_plan(labels(domain, text), expected)


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # "or it'll ..." ends at the next step
        (SHOP, "Clamp it or it'll slip and then drill two holes.", ["?clamp", "drill-hole"]),
        (KITCHEN, "Put the top on or it'll dry out and cut it in half.",
         ["place-top-bread", "cut-sandwich"]),
        # "don't X before Y": only work is put off; the person's say-so holds it back
        (KITCHEN, "Don't let it cool before you butter it.", ["spread-butter"]),
        (SHOP, "Don't cut yourself before lunch. Drill it.", ["drill-hole"]),
        (SHOP, "Don't bend it before I tell you.", []),
        (SHOP, "Don't deburr it before we've drilled it.", ["drill-hole", "deburr-edges"]),
        (KITCHEN, "Don't put anything on the bread before the butter.", ["spread-butter"]),
        # put off until a state: the step it needs
        (KITCHEN, "Don't add anything until it's buttered.", ["spread-butter"]),
        # "leave X out" with a time or a place is no removal
        (KITCHEN, "Bread, ham, bread, and leave the ham out at room temperature.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "?leave"]),
        # "the other end", "drill it second": places, not more of it
        (SHOP, "Cut both ends, drill it. On second thought, cut the other end first.",
         ["cut-metal", "drill-hole"]),
        # "once it's done" with no comma, and of no step
        (SHOP, "Drill the holes, once they're done deburr them, then bend it.",
         ["drill-hole", "deburr-edges", "bend-sheet"]),
        (KITCHEN, "Butter the bread, once it's done add the ham.",
         ["place-bottom-bread", "spread-butter", "add-ham"]),
        (SHOP, "Don't paint it until it's done: cut it and drill it.", ["cut-metal", "drill-hole", "?paint"]),
        # a thing that comes out of somewhere is no step
        (KITCHEN, "The butter comes out of the fridge. Bread, butter, ham, bread.",
         ["place-bottom-bread", "spread-butter", "add-ham", "place-top-bread"]),
        # the bread either side, said as placed; brushed on both sides is no slice
        (KITCHEN, "I want the bread either side of the ham.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        (KITCHEN, "Brush the bread on both sides with butter, then ham.",
         ["?brush the bread on both sides", "add-ham"]),
        # leaving the shop is a time; finishing up the holes is work
        (SHOP, "Drill it before you leave the shop.", ["drill-hole"]),
        (SHOP, "Make me several holes.", ["drill-hole"]),
    ],
)  # fmt: skip
def test_the_third_review_of_or_else_not_before_leaving_and_done(domain, text, expected):
    assert_plan(labels(domain, text), expected)


@pytest.mark.parametrize(
    "domain,text,expected",
    [
        # "never X before Y" said to the robot, and any X that is work, puts X off
        (KITCHEN, "Never add the tomato before the cheese.", ["add-cheese", "add-tomato"]),
        (SHOP, "Don't take the burrs off before the bend.", ["bend-sheet", "deburr-edges"]),
        (KITCHEN, "Don't cut my sandwich before the top bread is on.",
         ["place-top-bread", "cut-sandwich"]),
        # held back until the person has said so; the person's comings and goings say when
        (KITCHEN, "Don't cut it before I've told you.", []),
        (SHOP, "Before I've left, drill the hole.", ["drill-hole"]),
        # "leave X off" with a word after it still takes X out
        (KITCHEN, "Add ham, cheese and tomato. Leave the tomato off it.", ["add-ham", "add-cheese"]),
        (KITCHEN, "Add ham and cheese. Leave the cheese off mine.", ["add-ham"]),
        # a tool of the domain left off (its `instruments`), or used, is no step of its own
        (SHOP, "Cut it, then leave the bandsaw off.", ["cut-metal", "?leave the bandsaw off"]),
        (KITCHEN, "Use the oven to warm the bread, then add ham.", ["?warm the bread", "add-ham"]),
        # the bread either side of the ham, led by anything but a verb that works on the bread
        (KITCHEN, "The bread either side of the ham please.",
         ["place-bottom-bread", "add-ham", "place-top-bread"]),
        # the consequence ends where the next step begins
        (KITCHEN, "Add ham, or it would be just bread and cheese.", ["add-ham"]),
        # "done" before a gerund is no clause's end
        (KITCHEN, "Bread, ham, bread. Once it's done toasting, cut it.",
         ["place-bottom-bread", "add-ham", "place-top-bread", "cut-sandwich"]),
    ],
)  # fmt: skip
def test_the_fourth_review_of_never_before_left_off_and_or_else(domain, text, expected):
    assert_plan(labels(domain, text), expected)
