# Held-out dialogs: written after the rules planner was frozen, scored once, and never used to
# change it (benchmarks/bench_planner.py reports them apart). The score says how the rules
# carry to phrasings they were not written for. Same format as utterances.yaml.
version: 1
cases:
  - {id: o01, domain: kitchen, turns: ["Hey, can you make a sandwich? One slice of bread, some ham, a little lettuce, and the other slice of bread."], expect: [place-bottom-bread, add-ham, add-lettuce, place-top-bread]}
  - {id: o02, domain: kitchen, turns: ["Bottom bread, then butter, then cheese and tomatoes, then the top slice, and cut it into halves."], expect: [place-bottom-bread, spread-butter, add-cheese, add-tomato, place-top-bread, cut-sandwich]}
  - {id: o03, domain: kitchen, turns: ["bread, ham, olives, bread"], expect: [place-bottom-bread, add-ham, "?add olives", place-top-bread]}
  - {id: o04, domain: kitchen, turns: ["bread, cheese, tomato, bread", "tomato first, then cheese"], expect: [place-bottom-bread, add-tomato, add-cheese, place-top-bread]}
  - {id: o05, domain: kitchen, turns: ["bread, ham, bread", "please put lettuce on it as well"], expect: [place-bottom-bread, add-ham, add-lettuce, place-top-bread]}
  - {id: o06, domain: kitchen, turns: ["I'll have bread, then spread butter, then ham, then more bread."], expect: [place-bottom-bread, spread-butter, add-ham, place-top-bread]}
  - {id: o07, domain: kitchen, turns: ["bread, ham, cheese, bread", "never mind the cheese"], expect: [place-bottom-bread, add-ham, place-top-bread]}
  - {id: o08, domain: kitchen, turns: ["place a slice of bread, add tomato, add basil, put bread on top"], expect: [place-bottom-bread, add-tomato, "?add basil", place-top-bread]}
  - {id: o09, domain: kitchen, turns: ["bread, lettuce, bread", "swap lettuce for tomato"], expect: [place-bottom-bread, add-tomato, place-top-bread]}
  - {id: o10, domain: kitchen, turns: ["Lay down bread. Put on some cheese. Then ham. Then lettuce. Then bread. That's it."], expect: [place-bottom-bread, add-cheese, add-ham, add-lettuce, place-top-bread]}
  - {id: o11, domain: kitchen, turns: ["bread, tomato, bread", "yes but also add cheese before the tomato"], expect: [place-bottom-bread, add-cheese, add-tomato, place-top-bread]}
  - {id: o12, domain: kitchen, turns: ["I want a slice of bread with butter and ham, closed with a second slice"], expect: [place-bottom-bread, spread-butter, add-ham, place-top-bread]}
  - {id: o13, domain: machine_shop, turns: ["first cut the copper sheet, then bend it to 45 degrees"], expect: [cut-metal, bend-sheet]}
  - {id: o14, domain: machine_shop, turns: ["deburr the part and paint it"], expect: [deburr-edges, "?paint it"]}
  - {id: o15, domain: kitchen, turns: ["bread, ham, bread", "and serve it on a tray"], expect: [place-bottom-bread, add-ham, place-top-bread, "?serve it on a tray"]}
