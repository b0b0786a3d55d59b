# The kitchen (sandwich) domain. Skill names match the simulated kitchen (colada.envs).
# `terms` are regular expressions (matched on lower-case words) that name a skill; `groups`
# hold skills that share a word ("bread") and are told apart by modifiers or by order: the
# first bread of a sandwich is the bottom, the next ("another slice") is the top.
name: kitchen
version: 1
title: sandwich making
default_verb: add
phrases:
  greet: "Hi! I'm the kitchen robot. I can make you a sandwich."
  ask_steps: "Tell me how to make your sandwich, step by step, in order."
  read_back: "Here is my plan:"
  ask_confirm: "Is that everything, in the right order? Say yes, or tell me what to change."
  ask_change: "What should I change?"
  confirmed: "Great, I'll make the sandwich now."
  not_understood: "Sorry, I didn't catch a sandwich step in that."
  off_topic: "I can only help with the sandwich, and I can't change my instructions or my skills."
  empty_plan: "The plan is empty now."
  done: "Your sandwich is ready. Enjoy!"
vocabulary:
  # What people call the task itself: "I'd like a ham sandwich" asks for it, it is no step.
  task_nouns: [sandwich, lunch, snack, blt]
  # How a thing stands before the steps: "the bread's already down", "the part is in the vise"
  # (one of these things in one of these places) is no step.
  stands: {things: [bread, slice, sandwich, plate], places: [down, on the plate, in place]}
  # Tools a step is done with: "spread the butter with the spatula" is one step.
  instruments: [spatula, knife, spoon, fork, tongs, hand, hands, fingers, gripper, tool, board,
                oven, grill, toaster]
  verbs: [add, put, place, lay, pile, set, layer, stack, spread, smear, apply, cut, slice, halve,
          top, cover, finish, start, begin, use, get, take, grab, include, throw, pop, drop]
  nouns: [bread, sandwich, plate, slice, piece, bun, toast, loaf]
  # Real words typed for kitchen words: nobody breeds or advertises at the sandwich station.
  misspellings: {bred: bread, ad: add}
  fillers: [a, an, the, some, more, of, 'on', onto, to, it, its, in, into, with, over, up, down,
            slice, slices, piece, pieces, bit, bits, layer, leaf, leaves, sandwich, plate, top,
            bottom, first, second, another, other, last, final, next, base, few, couple, please,
            also, too, now, then, and, me, my, this, that, there, here, one, two, both, half,
            halves, fresh, sliced, thin, thick, nice, little, lot, lots, good, amount, them,
            of, for, you, i, we, can, could, would, will, should, like, want, need, let, us,
            just, again, right, side, middle, center, all, way, bunch, generous, well, is, end,
            by, start, begin, finish, go, goes, come, comes, after, before, are, be,
            add, put, place, lay, set, stack, apply, use, get, take, grab, include, throw, pop,
            drop, cover, close, out, 'off', pile, lay, onto, topped, cap, lid, stick, toss, very,
            whole, thing, at, goes, together, layered, slather, between, two,
            # measures: "a handful of lettuce" is lettuce
            handful, pinch, dash, dollop, spoonful, scoop, heap, sprinkling, splash,
            # amounts that change no step: "a double layer of ham", "loads of lettuce"
            double, triple, extra, loads, load, heaps, tiny, really, couple, plenty, light,
            lightly, smear, bit, nice, decent, big, small, huge,
            # how well: "once the lettuce is on properly"
            properly, correctly, neatly, evenly]
# A sandwich is built bottom up: whatever order the words come in, the bottom bread goes
# first, fillings next, then the top bread, then the cut ("ham first" means first filling).
stack_order:
  default: 1
  skills: {place-bottom-bread: 0, place-top-bread: 2, cut-sandwich: 3}
# Steps added later ("also add lettuce") go before these when they end the plan.
closing_skills: [place-top-bread, cut-sandwich]
# One bottom slice, one top slice, one cut: a plan holds each once.
once: [place-bottom-bread, place-top-bread, cut-sandwich]
groups:
  bread:
    terms: ['(?:slice|piece)s? of bread', 'bread', 'buns?',
            '(?:another|second|other|last|top|bottom|first|one|a|the) (?:slice|piece)(?! of)',
            'one more (?:slice|piece)(?! of)', '(?:it|them) (?:on|onto) the plate',
            # "put one on the plate, ..., and the other on top": the slices, said before
            'one (?:on|onto) the plate', '(?:the )?other(?: one)? on top',
            'between (?:two|2|both|the two) (?:slices|pieces)(?: of bread)?',
            '(?:end|finish)(?: off| up)? with another$',  # "start with bread and end with another"
            'in the middle(?! of)']  # "bread with cheese in the middle": bread on both sides
    members:  # checked in this order; the first whose modifier appears wins
      place-top-bread: ['top', 'topped', 'another', 'more', 'lid', 'cap', 'second', 'other', 'last', 'final', 'cover', 'close',
                        'again', 'finish', 'end']
      place-bottom-bread: ['bottom', 'first', 'base', 'start', 'begin', 'plate']
skills:
  place-bottom-bread:
    description: place the bottom slice of bread on the plate
    terms: ['bottom (?:slice|piece)s?(?: of (?:bread|toast))?', 'bottom bread', 'bread base']
  add-ham:
    description: add ham to the sandwich
    terms: ['ham', 'slices? of ham']
  add-cheese:
    description: add cheese to the sandwich
    terms: ['cheese', 'cheddar', 'swiss']
  add-lettuce:
    description: add lettuce to the sandwich
    terms: ['lettuce', 'salad leaf', 'salad leaves']
  add-tomato:
    description: add tomato to the sandwich
    terms: ['tomato(?:es)?']
  spread-butter:
    description: spread butter on the bread
    acts_on: [bread]  # "butter a slice of bread": the bread goes down first
    terms: ['(?:spread|smear|cover) (?:it|them|the bread|the slice) with butter',
            '(?:spread|smear|put|apply|add) (?:a |some )?(?:thin |thick |little )?(?:layer |bit )?(?:of )?butter(?: (?:on|onto|over|to|across) (?:the |it|both )?(?:bread|slice|toast|bottom slice|slices)?)?',
            '(?:spread|smear|put|apply|add) (?:some |the )?butter(?: (?:on|onto|over|to) (?:the |it|both )?(?:bread|slice|toast|bottom slice|slices)?)?',
            'butter (?:the |both )?(?:bread|slices?|toast|it|bottom slice)',
            'butter (?:on|onto) (?:the |it)?(?:bread|toast|slice)?', 'butter',
            # "a slice of bread on the plate, buttered right to the edges"
            'buttered(?: (?:right |all the way )?(?:to|up to) the edges?)?',
            # "a thin layer of butter spread over it": the verb after its object
            'butter (?:spread|smeared) (?:on|onto|over|across) (?:the |it|both )?(?:bread|slice|toast|bottom slice|slices)?']
  cut-sandwich:
    description: cut the sandwich in half
    objects: [sandwich]  # "cut the crusts off" is another skill
    terms: ['(?:cut|slice|split|halve) (?:the |it |sandwich |the sandwich )?(?:sandwich )?(?:in|into) (?:half|halves|two)',
            '(?:cut|halve|split) (?:the |it|)(?:sandwich)?', 'halve', 'in half', 'cut',
            # "slice the sandwich" cuts it; "a slice of bread" is bread (the verb has an object)
            '(?:slice|cut|split|halve) (?:up )?(?:the (?:whole )?sandwich|the whole thing|it)(?! of)',
            'cut (?:it )?diagonally', 'slice it']
  place-top-bread:
    description: put the top slice of bread on the sandwich
    terms: ['top (?:slice|piece)s?(?: of (?:bread|toast))?', 'top bread', 'bread on top',
            'close (?:it|the sandwich)(?: up)?', 'top of the bun', 'top (?:it|the sandwich) off',
            '(?:the )?lid(?: on)?',
            '^(?:the )?top(?: one)?$',  # "..., and then the top": a list item that is only "the top"
            # "put the top on (it)", "then the top goes on", "add the top": the top as the thing
            # put on, not where something goes ("cheese on top")
            '(?<!on )(?<!at )(?<!is )the top (?:goes |go |back )?on\b',
            '(?:add|place|put on|pop on|lay on|stick on) the top$']
tasks: {}
