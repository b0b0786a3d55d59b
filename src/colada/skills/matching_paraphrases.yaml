# Labelled paraphrases for calibrating SkillMatcher's threshold (benchmarks/bench_matching.py).
# Each set: the skills a library offers (name -> description) and step texts, each labelled
# with the skill it means or null when no offered skill covers it. The step texts are what a
# planner hands the matcher: a person's phrasing of one step, or an LLM's free-text step.
# Hard negatives sit close to a skill in words but ask for something else ("toast the bread").
version: 1
sets:
  - name: kitchen
    skills:
      place-bottom-bread: place the bottom slice of bread on the plate
      add-ham: add ham to the sandwich
      add-cheese: add cheese to the sandwich
      add-lettuce: add lettuce to the sandwich
      add-tomato: add tomato to the sandwich
      spread-butter: spread butter on the bread
      cut-sandwich: cut the sandwich in half
      place-top-bread: put the top slice of bread on the sandwich
    steps:
      - [place the bottom slice of bread on the plate, place-bottom-bread]
      - [put a slice of bread on the plate, place-bottom-bread]
      - [lay the first piece of bread down on the plate, place-bottom-bread]
      - [start with a slice of bread on the plate, place-bottom-bread]
      - [place the bottom bread, place-bottom-bread]
      - [add ham to the sandwich, add-ham]
      - [put a slice of ham on the bread, add-ham]
      - [add some ham, add-ham]
      - [layer the ham on, add-ham]
      - [place ham on the sandwich, add-ham]
      - [add cheese to the sandwich, add-cheese]
      - [put a slice of cheese on it, add-cheese]
      - [add some cheese, add-cheese]
      - [place the cheese on the ham, add-cheese]
      - [add a cheese slice to the sandwich, add-cheese]
      - [add lettuce to the sandwich, add-lettuce]
      - [put some lettuce on, add-lettuce]
      - [add a lettuce leaf, add-lettuce]
      - [place lettuce on the sandwich, add-lettuce]
      - [add some greens like lettuce, add-lettuce]
      - [add tomato to the sandwich, add-tomato]
      - [put a tomato slice on it, add-tomato]
      - [add some tomatoes, add-tomato]
      - [place tomato slices on the sandwich, add-tomato]
      - [add a slice of tomato, add-tomato]
      - [spread butter on the bread, spread-butter]
      - [butter the bread, spread-butter]
      - [spread some butter on the slice, spread-butter]
      - [apply butter to the bread, spread-butter]
      - [put butter on the bread, spread-butter]
      - [cut the sandwich in half, cut-sandwich]
      - [slice the sandwich in half, cut-sandwich]
      - [cut it in two, cut-sandwich]
      - [halve the sandwich, cut-sandwich]
      - [cut the sandwich into two halves, cut-sandwich]
      - [put the top slice of bread on the sandwich, place-top-bread]
      - [put another slice of bread on top, place-top-bread]
      - [place the second slice of bread on top, place-top-bread]
      - [cover it with a slice of bread, place-top-bread]
      - [finish with the top bread, place-top-bread]
      - [add mustard, null]
      - [spread mustard on the bread, null]
      - [add pickles, null]
      - [toast the bread, null]
      - [add mayonnaise, null]
      - [spread jam on the bread, null]
      - [add onions, null]
      - [add bacon, null]
      - [add turkey, null]
      - [grill the sandwich, null]
      - [wrap the sandwich, null]
      - [put the sandwich in a box, null]
      - [pour a glass of milk, null]
      - [add salt and pepper, null]
      - [add a fried egg, null]
      - [wash the plate, null]
      - [add peanut butter, null]
      - [add cucumber slices, null]
      - [heat the sandwich in the microwave, null]
      - [add chicken, null]
  - name: machine-shop
    skills:
      cut-metal: cut the metal stock to shape
      drill-hole: drill a hole in the part
      deburr-edges: deburr the edges of the part
      bend-sheet: bend the sheet metal to an angle
      fasten-screws: fasten the screws
    steps:
      - [cut the metal stock to shape, cut-metal]
      - [cut the steel plate, cut-metal]
      - [saw the aluminum bar to size, cut-metal]
      - [cut the metal into a square, cut-metal]
      - [drill a hole in the part, drill-hole]
      - [drill a 6 mm hole, drill-hole]
      - [bore a hole through the plate, drill-hole]
      - [deburr the edges of the part, deburr-edges]
      - [file down the sharp edges, deburr-edges]
      - [remove the burrs from the edges, deburr-edges]
      - [bend the sheet metal to an angle, bend-sheet]
      - [bend the sheet to ninety degrees, bend-sheet]
      - [fold the metal sheet, bend-sheet]
      - [fasten the screws, fasten-screws]
      - [tighten the screws, fasten-screws]
      - [screw the parts together, fasten-screws]
      - [weld the joint, null]
      - [paint the part, null]
      - [polish the surface, null]
      - [measure the part, null]
      - [glue the pieces together, null]
      - [sweep the floor, null]
      - [tap a thread in the hole, null]
      - [anodize the aluminum, null]
