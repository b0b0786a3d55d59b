# Planner evaluation set (benchmarks/bench_planner.py). One utterance per case, the plan
# expected from it alone, as skill names (aliases below) and "?words" for a step no skill
# covers: that step must come out unknown and contain those words.
# The set is split once into a development half and a held-out half by a fixed hash of the
# text (colada.dialog.evaluation.split_of): rules are tuned on the development half only, and
# the benchmark prints failures for that half only. Every case was written before any tuning.
# `kind` says what the case probes: plain, paraphrase, typo, oov (an ingredient or action
# outside the domain's words), request (a request or greeting sentence around the steps),
# selfanswer (a question the person answers themself), selfcorrect, slice (cutting the
# sandwich vs a slice of bread), order (before/after/first/finally out of spoken order),
# long, short. Speech-recognition cases are in planner_asr.yaml (generated, see there).
version: 1
aliases:
  kitchen: {B: place-bottom-bread, T: place-top-bread, H: add-ham, C: add-cheese, L: add-lettuce,
            O: add-tomato, U: spread-butter, X: cut-sandwich}
  machine_shop: {CUT: cut-metal, DRILL: drill-hole, DEBURR: deburr-edges, BEND: bend-sheet,
                 FASTEN: fasten-screws}
cases:
  # --- kitchen: plain and paraphrased ------------------------------------------------------
  - {kind: plain, domain: kitchen, text: "Put a slice of bread on the plate, add cheese, then put another slice on top.", expect: [B, C, T]}
  - {kind: plain, domain: kitchen, text: "bread, tomato, lettuce, bread", expect: [B, O, L, T]}
  - {kind: plain, domain: kitchen, text: "Place the bottom bread, add ham, add lettuce, place the top bread.", expect: [B, H, L, T]}
  - {kind: paraphrase, domain: kitchen, text: "Lay one piece of bread down, cover it with cheddar, then stick the second piece on top.", expect: [B, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "Grab a slice of bread, pile some ham on it and finish with another slice.", expect: [B, H, T]}
  - {kind: paraphrase, domain: kitchen, text: "Start off with bread on the plate, spread it with butter, then lettuce, then close it.", expect: [B, U, L, T]}
  - {kind: paraphrase, domain: kitchen, text: "One slice of bread, a layer of tomato, a layer of cheese, one more slice of bread.", expect: [B, O, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "Put bread down, throw on some ham and some cheese, cap it with bread.", expect: [B, H, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "Set a slice of bread on the plate. Butter it. Put the top slice on.", expect: [B, U, T]}
  - {kind: paraphrase, domain: kitchen, text: "bottom slice, then the lettuce, then the ham, then the top slice", expect: [B, L, H, T]}
  - {kind: paraphrase, domain: kitchen, text: "Please begin with a piece of bread, put tomato slices on it, and end with bread on top.", expect: [B, O, T]}
  - {kind: paraphrase, domain: kitchen, text: "Place bread, then add a bit of cheese and some lettuce, then add bread on top.", expect: [B, C, L, T]}
  - {kind: paraphrase, domain: kitchen, text: "Put down the first slice, smear butter over it, put ham on, then the other slice goes on top.", expect: [B, U, H, T]}
  - {kind: paraphrase, domain: kitchen, text: "I need bread on the bottom, cheese in the middle and bread on top.", expect: [B, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "Put a slice of bread on the plate and top it with ham, tomato, and a second slice of bread.", expect: [B, H, O, T]}
  - {kind: paraphrase, domain: kitchen, text: "Place the bread on the plate. Next, add the lettuce. After that, the cheese. Then the top bread.", expect: [B, L, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "bread on the plate, butter on the bread, ham on the butter, bread on the ham", expect: [B, U, H, T]}
  - {kind: paraphrase, domain: kitchen, text: "Put the bottom piece down and add tomatoes, then lettuce, then put the lid on with the top piece.", expect: [B, O, L, T]}
  - {kind: paraphrase, domain: kitchen, text: "Can you place one slice of bread, add swiss cheese, and put the other slice over it?", expect: [B, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "Would you put bread on the plate, then ham, then bread again.", expect: [B, H, T]}
  - {kind: paraphrase, domain: kitchen, text: "Bread goes first, then butter, then cheese, then lettuce, then bread.", expect: [B, U, C, L, T]}
  - {kind: paraphrase, domain: kitchen, text: "Okay, slice of bread down, some ham, some tomato, the other slice, and cut it in half.", expect: [B, H, O, T, X]}
  - {kind: paraphrase, domain: kitchen, text: "Place a bun on the plate, add lettuce and tomato, then put the top of the bun on.", expect: [B, L, O, T]}
  - {kind: paraphrase, domain: kitchen, text: "Toss a slice of bread on the plate, layer ham and cheese, finish with bread.", expect: [B, H, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "Put one bread slice down. Put cheese on it. Put another bread slice on the cheese.", expect: [B, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "I'd start with bread, then spread some butter, add tomato and finish with the top slice.", expect: [B, U, O, T]}
  - {kind: paraphrase, domain: kitchen, text: "base slice of bread, lettuce leaves, ham, top slice of bread", expect: [B, L, H, T]}
  - {kind: paraphrase, domain: kitchen, text: "Put a slice of bread on the plate, add two slices of ham and a slice of cheese, then a slice of bread on top.", expect: [B, H, C, T]}
  - {kind: paraphrase, domain: kitchen, text: "lay down some bread and put butter on it and then tomatoes and then more bread", expect: [B, U, O, T]}
  - {kind: paraphrase, domain: kitchen, text: "Add bread to the plate, add cheese, add ham, add bread.", expect: [B, C, H, T]}
  # --- kitchen: short ------------------------------------------------------------------------
  - {kind: short, domain: kitchen, text: "bread ham bread", expect: [B, H, T]}
  - {kind: short, domain: kitchen, text: "cheese sandwich: bread, cheese, bread", expect: [B, C, T]}
  - {kind: short, domain: kitchen, text: "bread, butter, bread", expect: [B, U, T]}
  - {kind: short, domain: kitchen, text: "bread and lettuce and bread", expect: [B, L, T]}
  - {kind: short, domain: kitchen, text: "bread, ham, bread, cut", expect: [B, H, T, X]}
  - {kind: short, domain: kitchen, text: "Bread. Tomato. Bread.", expect: [B, O, T]}
  - {kind: short, domain: kitchen, text: "bottom bread, cheese, top bread", expect: [B, C, T]}
  - {kind: short, domain: kitchen, text: "bread, ham, cheese, tomato, lettuce, bread", expect: [B, H, C, O, L, T]}
  - {kind: short, domain: kitchen, text: "just bread and cheese and more bread please", expect: [B, C, T]}
  - {kind: short, domain: kitchen, text: "bread then ham then bread", expect: [B, H, T]}
  # --- kitchen: long -------------------------------------------------------------------------
  - {kind: long, domain: kitchen, text: "Alright, here's what I'd like. First take a slice of bread and put it on the plate. Then spread a thin layer of butter on it. After that add a couple of slices of ham, then some cheese, and some lettuce. Then put the second slice of bread on top, and finally cut the whole thing in half.", expect: [B, U, H, C, L, T, X]}
  - {kind: long, domain: kitchen, text: "So what I want you to do is put one piece of bread down on the plate, then put some tomato on it, then some cheese on top of the tomato, and then close the sandwich with the other piece of bread, thanks.", expect: [B, O, C, T]}
  - {kind: long, domain: kitchen, text: "Good morning robot. I'm pretty hungry today. Could you put a slice of bread on the plate, add some ham and cheese, put another slice of bread on top and then cut it in half for me? Thank you so much.", expect: [B, H, C, T, X]}
  - {kind: long, domain: kitchen, text: "Let's do this step by step: the bottom bread goes on the plate first, then I want butter spread across it, then lettuce, then tomato, then ham, and then the top bread to close it up.", expect: [B, U, L, O, H, T]}
  - {kind: long, domain: kitchen, text: "Put a slice of bread on the plate and spread butter on it, then add some ham, then cheese, then lettuce, then tomato, then put another slice of bread on top, and then cut the sandwich into two halves.", expect: [B, U, H, C, L, O, T, X]}
  - {kind: long, domain: kitchen, text: "Hi there! I'd love a sandwich today. Please place one slice of bread on the plate, then put a good amount of cheese on it, followed by a few lettuce leaves, and finish it off with the other slice.", expect: [B, C, L, T]}
  - {kind: long, domain: kitchen, text: "OK so I'm thinking, um, bread first obviously, then, uh, some ham, and maybe some tomato, yeah tomato, and then the other bread on top. That's all.", expect: [B, H, O, T]}
  - {kind: long, domain: kitchen, text: "Take a piece of bread, put it on the plate, put cheese on it, put ham on the cheese, put lettuce on the ham, and put another piece of bread on the very top.", expect: [B, C, H, L, T]}
  # --- kitchen: typos ------------------------------------------------------------------------
  - {kind: typo, domain: kitchen, text: "put a slcie of bread on the plate, add chese, then the top slice", expect: [B, C, T]}
  - {kind: typo, domain: kitchen, text: "bread, hamm, lettuce, bread", expect: [B, H, L, T]}
  - {kind: typo, domain: kitchen, text: "plase bread on the plate then add tomatos then bread on top", expect: [B, O, T]}
  - {kind: typo, domain: kitchen, text: "bred, butter, ham, bred", expect: [B, U, H, T]}
  - {kind: typo, domain: kitchen, text: "Put bread down, spred the butter, add letuce, put bread on top.", expect: [B, U, L, T]}
  - {kind: typo, domain: kitchen, text: "bread, cheeze, tomatoe, bread", expect: [B, C, O, T]}
  - {kind: typo, domain: kitchen, text: "first bread thne ham then cheese then bread", expect: [B, H, C, T]}
  - {kind: typo, domain: kitchen, text: "put teh bread on the plate and add ham adn cheese and bread on top", expect: [B, H, C, T]}
  - {kind: typo, domain: kitchen, text: "bread, lettuse, ham, bread, cut in half", expect: [B, L, H, T, X]}
  - {kind: typo, domain: kitchen, text: "Place a slice of bread,add cheese,add ham,place another slice of bread on top", expect: [B, C, H, T]}
  - {kind: typo, domain: kitchen, text: "bread ,tomato , cheese ,bread", expect: [B, O, C, T]}
  - {kind: typo, domain: kitchen, text: "PUT BREAD ON THE PLATE THEN HAM THEN BREAD", expect: [B, H, T]}
  # --- kitchen: out-of-vocabulary ingredients and actions -----------------------------------
  - {kind: oov, domain: kitchen, text: "bread, ham, pickles, bread", expect: [B, H, "?pickles", T]}
  - {kind: oov, domain: kitchen, text: "Put bread on the plate, drizzle some honey on it, then add the top bread.", expect: [B, "?drizzle honey", T]}
  - {kind: oov, domain: kitchen, text: "bread, cheese, squeeze a little lemon juice over it, bread", expect: [B, C, "?squeeze lemon juice", T]}
  - {kind: oov, domain: kitchen, text: "Place a slice of bread, add avocado, add tomato, and top with bread.", expect: [B, "?avocado", O, T]}
  - {kind: oov, domain: kitchen, text: "bread, mayo, ham, bread", expect: [B, "?mayo", H, T]}
  - {kind: oov, domain: kitchen, text: "Put down bread, sprinkle pepper on it, add cheese, then the top slice.", expect: [B, "?sprinkle pepper", C, T]}
  - {kind: oov, domain: kitchen, text: "bread, chicken, lettuce, bread", expect: [B, "?chicken", L, T]}
  - {kind: oov, domain: kitchen, text: "Put a slice of bread on the plate, add ham, season it with salt, add the top slice.", expect: [B, H, "?season salt", T]}
  - {kind: oov, domain: kitchen, text: "bread, tuna, cucumber, bread", expect: [B, "?tuna", "?cucumber", T]}
  - {kind: oov, domain: kitchen, text: "Put bread down, add cheese, then microwave it for ten seconds, then put bread on top.", expect: [B, C, "?microwave", T]}
  - {kind: oov, domain: kitchen, text: "bread, ham, a dash of hot sauce, bread", expect: [B, H, "?hot sauce", T]}
  - {kind: oov, domain: kitchen, text: "Start with bread, add sliced onions, add cheese, and finish with bread.", expect: [B, "?onions", C, T]}
  - {kind: oov, domain: kitchen, text: "bread, ham, cheese, bread, then wrap it in paper", expect: [B, H, C, T, "?wrap paper"]}
  - {kind: oov, domain: kitchen, text: "Put a slice of bread on the plate, sprinkle oregano, add tomato, top with bread.", expect: [B, "?sprinkle oregano", O, T]}
  - {kind: oov, domain: kitchen, text: "bread, spinach, cheese, bread", expect: [B, "?spinach", C, T]}
  - {kind: oov, domain: kitchen, text: "bread, then drizzle olive oil, then tomato, then bread", expect: [B, "?drizzle olive oil", O, T]}
  - {kind: oov, domain: kitchen, text: "Place bread, add ham, add a fried egg, add bread on top.", expect: [B, H, "?fried egg", T]}
  - {kind: oov, domain: kitchen, text: "Put bread on the plate, spread jam on it, put another slice on top.", expect: [B, "?spread jam", T]}
  - {kind: oov, domain: kitchen, text: "bread, ham, cheese, bread, and warm it up in the oven", expect: [B, H, C, T, "?warm oven"]}
  - {kind: oov, domain: kitchen, text: "bread, salami, bread", expect: [B, "?salami", T]}
  - {kind: oov, domain: kitchen, text: "Put a slice of bread down and squeeze some mustard on it, then add ham and the top slice.", expect: [B, "?squeeze mustard", H, T]}
  - {kind: oov, domain: kitchen, text: "Place the bottom bread, add turkey and cranberry sauce, place the top bread.", expect: [B, "?turkey", "?cranberry sauce", T]}
  - {kind: oov, domain: kitchen, text: "bread, cheese, bread, then press it flat", expect: [B, C, T, "?press flat"]}
  - {kind: oov, domain: kitchen, text: "bread, peppers, ham, bread", expect: [B, "?peppers", H, T]}
  - {kind: oov, domain: kitchen, text: "Put bread on the plate, add a pinch of salt, add tomato, add bread.", expect: [B, "?salt", O, T]}
  - {kind: oov, domain: kitchen, text: "Put bread down, rub garlic on it, add tomato, add bread on top.", expect: [B, "?rub garlic", O, T]}
  - {kind: oov, domain: kitchen, text: "bread, bacon, lettuce, tomato, bread", expect: [B, "?bacon", L, O, T]}
  - {kind: oov, domain: kitchen, text: "Put a slice of bread on the plate, add cheese, grate some parmesan over it, then the top slice.", expect: [B, C, "?grate parmesan", T]}
  - {kind: oov, domain: kitchen, text: "bread, ham, bread, and put it in a lunchbox", expect: [B, H, T, "?lunchbox"]}
  - {kind: oov, domain: kitchen, text: "bread, butter, sprinkle sugar, bread", expect: [B, U, "?sprinkle sugar", T]}
  # --- kitchen: requests and greetings around the steps --------------------------------------
  - {kind: request, domain: kitchen, text: "I'd like a ham and cheese sandwich: bread, ham, cheese, bread.", expect: [B, H, C, T]}
  - {kind: request, domain: kitchen, text: "Hello! Could you make me a sandwich? Bread, lettuce, tomato, bread.", expect: [B, L, O, T]}
  - {kind: request, domain: kitchen, text: "I want a tomato sandwich. Put bread down, add tomato, put bread on top.", expect: [B, O, T]}
  - {kind: request, domain: kitchen, text: "Can I have a cheese sandwich please? First bread, then cheese, then bread.", expect: [B, C, T]}
  - {kind: request, domain: kitchen, text: "Make me a BLT-style sandwich without bacon: bread, lettuce, tomato, bread.", expect: [B, L, O, T]}
  - {kind: request, domain: kitchen, text: "Hey robot, how are you? I'd like lunch. Bread, ham, bread.", expect: [B, H, T]}
  - {kind: request, domain: kitchen, text: "Let's make a sandwich together. Place a slice of bread, then cheese, then the top slice.", expect: [B, C, T]}
  - {kind: request, domain: kitchen, text: "I'm in the mood for a ham sandwich with butter: bread, butter, ham, bread.", expect: [B, U, H, T]}
  - {kind: request, domain: kitchen, text: "Could you prepare a veggie sandwich for me? Bread, lettuce, tomato, cheese, bread, please.", expect: [B, L, O, C, T]}
  - {kind: request, domain: kitchen, text: "Thanks for helping. I would like a sandwich with ham. Put bread, ham and another slice of bread.", expect: [B, H, T]}
  - {kind: request, domain: kitchen, text: "Good afternoon. A sandwich please: bottom bread, cheese, top bread. Thanks!", expect: [B, C, T]}
  - {kind: request, domain: kitchen, text: "I need a quick snack. Just bread, butter and bread.", expect: [B, U, T]}
  - {kind: request, domain: kitchen, text: "Please make a sandwich for my daughter. Bread, ham, lettuce, bread, and cut it in half.", expect: [B, H, L, T, X]}
  - {kind: request, domain: kitchen, text: "Hi. I'd like a cheese and tomato sandwich. Bread, cheese, tomato, bread.", expect: [B, C, O, T]}
  # --- kitchen: questions the person answers themself -----------------------------------------
  - {kind: selfanswer, domain: kitchen, text: "Bread first. Butter? No, skip the butter. Then ham and the top bread.", expect: [B, H, T]}
  - {kind: selfanswer, domain: kitchen, text: "Cheese first? No, ham first, then cheese. Bread at the bottom and top of course.", expect: [B, H, C, T]}
  - {kind: selfanswer, domain: kitchen, text: "Put bread down. Should I add tomato? Yes, add tomato. Then bread on top.", expect: [B, O, T]}
  - {kind: selfanswer, domain: kitchen, text: "bread, ham, lettuce? no, no lettuce, just bread on top", expect: [B, H, T]}
  - {kind: selfanswer, domain: kitchen, text: "What goes first? The bread. Then cheese, then the other slice.", expect: [B, C, T]}
  - {kind: selfanswer, domain: kitchen, text: "Place a slice of bread. Do I want lettuce? Sure, add lettuce. Then the top slice.", expect: [B, L, T]}
  - {kind: selfanswer, domain: kitchen, text: "Bread, then what, ham? Yes, ham. Then bread.", expect: [B, H, T]}
  - {kind: selfanswer, domain: kitchen, text: "Put bread down, then cheese. Tomato too? No, not today. Close it with bread.", expect: [B, C, T]}
  - {kind: selfanswer, domain: kitchen, text: "Should we cut it? Yes. So bread, ham, bread and cut it in half.", expect: [B, H, T, X]}
  - {kind: selfanswer, domain: kitchen, text: "Bread, butter, and then... mustard? No, we don't have that. Ham, then bread.", expect: [B, U, H, T]}
  # --- kitchen: self-corrections --------------------------------------------------------------
  - {kind: selfcorrect, domain: kitchen, text: "bread, ham, no wait, cheese, then bread", expect: [B, C, T]}
  - {kind: selfcorrect, domain: kitchen, text: "Put bread down, add tomato, sorry, I mean lettuce, then bread on top.", expect: [B, L, T]}
  - {kind: selfcorrect, domain: kitchen, text: "bread, cheese, actually make that ham, bread", expect: [B, H, T]}
  - {kind: selfcorrect, domain: kitchen, text: "Place bread, add lettuce, no, tomato, place the top bread.", expect: [B, O, T]}
  - {kind: selfcorrect, domain: kitchen, text: "bread, butter, ham, I mean cheese, bread", expect: [B, U, C, T]}
  - {kind: selfcorrect, domain: kitchen, text: "Put a slice of bread on the plate, add ham, oops, not ham, add cheese, then the top slice.", expect: [B, C, T]}
  # --- kitchen: slicing the sandwich vs a slice of bread --------------------------------------
  - {kind: slice, domain: kitchen, text: "bread, ham, bread, then slice the sandwich", expect: [B, H, T, X]}
  - {kind: slice, domain: kitchen, text: "Put a slice of bread down, add cheese, add another slice, and slice it.", expect: [B, C, T, X]}
  - {kind: slice, domain: kitchen, text: "One slice of bread, one slice of cheese, one slice of bread, then slice it down the middle.", expect: [B, C, T, X]}
  - {kind: slice, domain: kitchen, text: "bread, tomato, bread, halve the sandwich", expect: [B, O, T, X]}
  - {kind: slice, domain: kitchen, text: "Place a slice of bread, add ham, place a second slice of bread, cut the sandwich.", expect: [B, H, T, X]}
  - {kind: slice, domain: kitchen, text: "bread, lettuce, bread, and cut it diagonally", expect: [B, L, T, X]}
  - {kind: slice, domain: kitchen, text: "Put a slice of ham on a slice of bread, then a slice of cheese, then a slice of bread.", expect: [B, H, C, T]}
  - {kind: slice, domain: kitchen, text: "bread, ham, bread, slice it into two", expect: [B, H, T, X]}
  - {kind: slice, domain: kitchen, text: "Put one slice down, a slice of tomato on it, the second slice on top, then slice the whole sandwich in half.", expect: [B, O, T, X]}
  - {kind: slice, domain: kitchen, text: "bread, cheese, bread, cut into halves", expect: [B, C, T, X]}
  - {kind: slice, domain: kitchen, text: "Lay a slice of bread, add two slices of tomato, lay another slice of bread on top and then split the sandwich.", expect: [B, O, T, X]}
  - {kind: slice, domain: kitchen, text: "Slice the sandwich in half once you've put ham between two slices of bread.", expect: [B, H, T, X]}
  # --- kitchen: order words ------------------------------------------------------------------
  - {kind: order, domain: kitchen, text: "Butter the bread after you place it on the plate, then add ham and the top slice.", expect: [B, U, H, T]}
  - {kind: order, domain: kitchen, text: "Before you add the cheese, put a slice of bread on the plate. Then the top slice.", expect: [B, C, T]}
  - {kind: order, domain: kitchen, text: "Add ham after you put the bread down, then put bread on top.", expect: [B, H, T]}
  - {kind: order, domain: kitchen, text: "Put the top slice on last. Start with bread, then cheese and tomato.", expect: [B, C, O, T]}
  - {kind: order, domain: kitchen, text: "Add the lettuce, but first put bread on the plate. Finally the top bread.", expect: [B, L, T]}
  - {kind: order, domain: kitchen, text: "Cut it in half at the end. Bread, ham, bread.", expect: [B, H, T, X]}
  - {kind: order, domain: kitchen, text: "Spread butter on the bread once you have placed it, then tomato, then the other slice.", expect: [B, U, O, T]}
  - {kind: order, domain: kitchen, text: "Add cheese, but before that add ham, and before everything place the bread. Then bread on top.", expect: [B, H, C, T]}
  - {kind: order, domain: kitchen, text: "Finally, cut it. Before that put the top bread on. First of all, bread and ham.", expect: [B, H, T, X]}
  - {kind: order, domain: kitchen, text: "After placing the bottom bread, add tomato, then lettuce, then the top bread.", expect: [B, O, L, T]}
  - {kind: order, domain: kitchen, text: "Put the ham on after the cheese. Bread first, and the top bread last.", expect: [B, C, H, T]}
  - {kind: order, domain: kitchen, text: "Add tomato before the lettuce. Bread at the start, bread at the end.", expect: [B, O, L, T]}
  - {kind: order, domain: kitchen, text: "First put down the bread. Second, the cheese. Third, the ham. Lastly the other bread.", expect: [B, C, H, T]}
  - {kind: order, domain: kitchen, text: "Once the bread is on the plate, spread butter, then add ham, then bread on top.", expect: [B, U, H, T]}
  - {kind: order, domain: kitchen, text: "Before cutting it in half, put bread, cheese and another bread.", expect: [B, C, T, X]}
  - {kind: order, domain: kitchen, text: "Put the top bread on after you add the lettuce. Start with the bottom bread.", expect: [B, L, T]}
  # --- kitchen: mixed ------------------------------------------------------------------------
  - {kind: mixed, domain: kitchen, text: "I'd like a sandwich with ham and mustard: bread, ham, mustard, bread.", expect: [B, H, "?mustard", T]}
  - {kind: mixed, domain: kitchen, text: "Bread, then pesto? Yes, pesto. Then tomato and bread.", expect: [B, "?pesto", O, T]}
  - {kind: mixed, domain: kitchen, text: "Hi! Bread, butter, drizzle honey, bread, then slice it in half.", expect: [B, U, "?drizzle honey", T, X]}
  - {kind: mixed, domain: kitchen, text: "Toast the bread first, then put it on the plate, add cheese and close it with another slice.", expect: ["?toast bread", B, C, T]}
  - {kind: mixed, domain: kitchen, text: "bread, hummus, no wait, cheese, then bread", expect: [B, C, T]}
  - {kind: mixed, domain: kitchen, text: "Add pickles after the ham. Bread, ham, bread.", expect: [B, H, "?pickles", T]}
  - {kind: mixed, domain: kitchen, text: "Can you make a sandwich? Put bread on the plate, add olives, add cheese, then put another slice on top and cut it.", expect: [B, "?olives", C, T, X]}
  - {kind: mixed, domain: kitchen, text: "bread, ham, bread. Oh and sprinkle salt on the ham before the top bread.", expect: [B, H, "?sprinkle salt", T]}
  - {kind: mixed, domain: kitchen, text: "Put a slice of bread down, squeeze ketchup on it, add ham, then slice the sandwich once the top bread is on.", expect: [B, "?squeeze ketchup", H, T, X]}
  - {kind: mixed, domain: kitchen, text: "Well, bread at the bottom, then lettuce, then, let me think, cheese, and bread on top.", expect: [B, L, C, T]}
  - {kind: mixed, domain: kitchen, text: "Put bread on the plate. Add ham. Add cheese. Add lettuce. Add tomato. Add bread.", expect: [B, H, C, L, O, T]}
  - {kind: mixed, domain: kitchen, text: "Layer: bread, butter, ham, cheese, bread. Cut diagonally.", expect: [B, U, H, C, T, X]}
  - {kind: mixed, domain: kitchen, text: "Just put some cheese between two slices of bread.", expect: [B, C, T]}
  - {kind: mixed, domain: kitchen, text: "Make it simple: bread, tomato, bread.", expect: [B, O, T]}
  - {kind: mixed, domain: kitchen, text: "bread, some ham, a few leaves of lettuce, a slice of tomato, the last slice of bread", expect: [B, H, L, O, T]}
  - {kind: mixed, domain: kitchen, text: "Put bread on the plate, put jalapenos on it, then add cheese and top it with bread.", expect: [B, "?jalapenos", C, T]}
  # --- machine shop -------------------------------------------------------------------------
  - {kind: plain, domain: machine_shop, text: "cut the steel plate, then drill a hole in it", expect: [CUT, DRILL]}
  - {kind: plain, domain: machine_shop, text: "Drill two holes, deburr the edges and fasten the screws.", expect: [DRILL, DEBURR, FASTEN]}
  - {kind: plain, domain: machine_shop, text: "bend the sheet to 90 degrees and then fasten the screws", expect: [BEND, FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Saw the aluminum bar into a 100 mm square, then file the sharp edges.", expect: [CUT, DEBURR]}
  - {kind: paraphrase, domain: machine_shop, text: "Bore a 6 mm hole through the bracket and tighten the screws.", expect: [DRILL, FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Fold the copper sheet to 45 degrees.", expect: [BEND]}
  - {kind: paraphrase, domain: machine_shop, text: "First cut a steel disc, then deburr it, then drill four holes.", expect: [CUT, DEBURR, DRILL]}
  - {kind: paraphrase, domain: machine_shop, text: "Please remove the burrs from the part, then bend it to 30 degrees.", expect: [DEBURR, BEND]}
  - {kind: paraphrase, domain: machine_shop, text: "I need the brass cut into a hexagon and two holes drilled.", expect: [CUT, DRILL]}
  - {kind: paraphrase, domain: machine_shop, text: "Cut the metal, bend it, and screw the parts together.", expect: [CUT, BEND, FASTEN]}
  - {kind: short, domain: machine_shop, text: "cut, drill, deburr", expect: [CUT, DRILL, DEBURR]}
  - {kind: short, domain: machine_shop, text: "drill then fasten", expect: [DRILL, FASTEN]}
  - {kind: short, domain: machine_shop, text: "Just deburr it.", expect: [DEBURR]}
  - {kind: long, domain: machine_shop, text: "Okay, for this job I want you to cut the steel stock into a 200 mm rectangle, then drill three 8 mm holes along one side, deburr all the edges, bend the plate to 90 degrees and finally fasten the M6 screws.", expect: [CUT, DRILL, DEBURR, BEND, FASTEN]}
  - {kind: long, domain: machine_shop, text: "Good morning. We have a bracket to make today. Start by cutting the aluminium, then bend it, and after that drill the holes.", expect: [CUT, BEND, DRILL]}
  - {kind: typo, domain: machine_shop, text: "cut the steal then dril a hole", expect: [CUT, DRILL]}
  - {kind: typo, domain: machine_shop, text: "deburr teh edges and fastn the screws", expect: [DEBURR, FASTEN]}
  - {kind: typo, domain: machine_shop, text: "bnd the sheet then drill", expect: [BEND, DRILL]}
  - {kind: oov, domain: machine_shop, text: "cut the plate, then weld the two pieces together", expect: [CUT, "?weld"]}
  - {kind: oov, domain: machine_shop, text: "Drill a hole, then tap the thread, then fasten the screw.", expect: [DRILL, "?tap thread", FASTEN]}
  - {kind: oov, domain: machine_shop, text: "deburr the edges and polish the surface", expect: [DEBURR, "?polish surface"]}
  - {kind: oov, domain: machine_shop, text: "Cut the brass, sand it smooth, then drill a hole.", expect: [CUT, "?sand smooth", DRILL]}
  - {kind: oov, domain: machine_shop, text: "bend the sheet and then paint it red", expect: [BEND, "?paint red"]}
  - {kind: oov, domain: machine_shop, text: "Measure the bar, cut it, and deburr it.", expect: ["?measure bar", CUT, DEBURR]}
  - {kind: oov, domain: machine_shop, text: "Drill two holes and rivet the bracket on.", expect: [DRILL, "?rivet bracket"]}
  - {kind: oov, domain: machine_shop, text: "cut the steel, grind the weld seam, fasten the screws", expect: [CUT, "?grind weld seam", FASTEN]}
  - {kind: oov, domain: machine_shop, text: "Punch a slot in the sheet, then bend it.", expect: ["?punch slot", BEND]}
  - {kind: oov, domain: machine_shop, text: "drill the hole, then countersink it", expect: [DRILL, "?countersink"]}
  - {kind: request, domain: machine_shop, text: "I have a job for you. Cut the copper and drill a hole.", expect: [CUT, DRILL]}
  - {kind: request, domain: machine_shop, text: "Hello! Can you help me with a part? Bend the sheet, then deburr it.", expect: [BEND, DEBURR]}
  - {kind: request, domain: machine_shop, text: "We need a mounting bracket made. Cut it from steel, drill the holes, fasten the screws.", expect: [CUT, DRILL, FASTEN]}
  - {kind: selfanswer, domain: machine_shop, text: "Cut the plate. Should you deburr it? Yes, deburr it. Then drill.", expect: [CUT, DEBURR, DRILL]}
  - {kind: selfanswer, domain: machine_shop, text: "Drill first? No, cut first, then drill.", expect: [CUT, DRILL]}
  - {kind: selfcorrect, domain: machine_shop, text: "cut the plate, bend it, no wait, drill it, then fasten the screws", expect: [CUT, DRILL, FASTEN]}
  - {kind: selfcorrect, domain: machine_shop, text: "Drill a hole, sorry, I mean deburr the edges.", expect: [DEBURR]}
  - {kind: order, domain: machine_shop, text: "Deburr the edges after you cut the plate.", expect: [CUT, DEBURR]}
  - {kind: order, domain: machine_shop, text: "Before you bend the sheet, drill two holes in it.", expect: [DRILL, BEND]}
  - {kind: order, domain: machine_shop, text: "Fasten the screws last. First cut the steel, then drill.", expect: [CUT, DRILL, FASTEN]}
  - {kind: order, domain: machine_shop, text: "Drill the holes once the part is cut, and deburr at the end.", expect: [CUT, DRILL, DEBURR]}
  - {kind: mixed, domain: machine_shop, text: "Cut the steel, then anodize it, then fasten the screws.", expect: [CUT, "?anodize", FASTEN]}
  - {kind: mixed, domain: machine_shop, text: "Hi, I need a part: cut the aluminum, weld a tab on, drill a hole.", expect: [CUT, "?weld tab", DRILL]}
  - {kind: mixed, domain: machine_shop, text: "Drill a hole in the part, then clean off the oil.", expect: [DRILL, "?clean oil"]}
  - {kind: mixed, domain: machine_shop, text: "cut it to a 50 mm circle then deburr then bend to 20 degrees", expect: [CUT, DEBURR, BEND]}
  - {kind: mixed, domain: machine_shop, text: "Tighten the screws after drilling the holes.", expect: [DRILL, FASTEN]}
  # --- machine shop, second batch: written 2026-12-18, before any run on them, because the
  # held-out half had 5 unknown flags (one false flag moved its precision by 0.2) ------------
  - {kind: plain, domain: machine_shop, text: "Cut the aluminum sheet and bend it to 60 degrees.", expect: [CUT, BEND]}
  - {kind: plain, domain: machine_shop, text: "drill a 5 mm hole, then deburr the edges", expect: [DRILL, DEBURR]}
  - {kind: plain, domain: machine_shop, text: "Cut the copper bar, drill two holes and fasten the screws.", expect: [CUT, DRILL, FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Saw off a 300 mm piece of steel and smooth the sharp edges.", expect: [CUT, DEBURR]}
  - {kind: paraphrase, domain: machine_shop, text: "Put a 90 degree bend in the sheet.", expect: [BEND]}
  - {kind: paraphrase, domain: machine_shop, text: "Make a hole in the bracket with the drill, then screw it down.", expect: [DRILL, FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Could you trim the brass to a triangle and then knock the burrs off?", expect: [CUT, DEBURR]}
  - {kind: paraphrase, domain: machine_shop, text: "Tighten up all the bolts on the bracket.", expect: [FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Take the sharp burrs off the edges and drill a hole.", expect: [DEBURR, DRILL]}
  - {kind: short, domain: machine_shop, text: "bend, fasten", expect: [BEND, FASTEN]}
  - {kind: short, domain: machine_shop, text: "Drill it.", expect: [DRILL]}
  - {kind: short, domain: machine_shop, text: "saw and deburr", expect: [CUT, DEBURR]}
  - {kind: long, domain: machine_shop, text: "Alright, here's what I need: take the brass stock, cut it into a 120 mm circle, drill six 4 mm holes around the edge, then deburr everything and we're done.", expect: [CUT, DRILL, DEBURR]}
  - {kind: long, domain: machine_shop, text: "So the customer wants a small bracket. Please cut an 80 mm square of steel, fold it to 90 degrees, drill two 6 mm holes in it and tighten the screws at the end.", expect: [CUT, BEND, DRILL, FASTEN]}
  - {kind: typo, domain: machine_shop, text: "cutt the alumnium and drll two holes", expect: [CUT, DRILL]}
  - {kind: typo, domain: machine_shop, text: "deburr the edgs then bend teh sheet", expect: [DEBURR, BEND]}
  - {kind: typo, domain: machine_shop, text: "fasen the screws", expect: [FASTEN]}
  - {kind: oov, domain: machine_shop, text: "Cut the sheet, then laser engrave the logo.", expect: [CUT, "?engrave logo"]}
  - {kind: oov, domain: machine_shop, text: "Drill a hole and chamfer the edge.", expect: [DRILL, "?chamfer"]}
  - {kind: oov, domain: machine_shop, text: "bend the plate, then powder coat it", expect: [BEND, "?powder coat"]}
  - {kind: oov, domain: machine_shop, text: "Heat treat the steel, then drill it.", expect: ["?heat treat", DRILL]}
  - {kind: oov, domain: machine_shop, text: "Cut the bar and thread the end.", expect: [CUT, "?thread end"]}
  - {kind: oov, domain: machine_shop, text: "Drill the holes, then glue the rubber feet on.", expect: [DRILL, "?glue rubber feet"]}
  - {kind: oov, domain: machine_shop, text: "cut the aluminum, then clean it with alcohol, then bend it", expect: [CUT, "?clean alcohol", BEND]}
  - {kind: oov, domain: machine_shop, text: "Weld the corners and grind them flat.", expect: ["?weld corners", "?grind flat"]}
  - {kind: oov, domain: machine_shop, text: "Cut the plate, then polish it to a mirror finish.", expect: [CUT, "?polish"]}
  - {kind: request, domain: machine_shop, text: "Hey robot, I've got a quick job. Drill a hole in the plate.", expect: [DRILL]}
  - {kind: request, domain: machine_shop, text: "Could you do me a favor and deburr the part, then fasten the screws?", expect: [DEBURR, FASTEN]}
  - {kind: request, domain: machine_shop, text: "I'd like a bracket, please: cut the steel and bend it.", expect: [CUT, BEND]}
  - {kind: selfanswer, domain: machine_shop, text: "Bend it? Yes, bend it to 45 degrees, then fasten the screws.", expect: [BEND, FASTEN]}
  - {kind: selfanswer, domain: machine_shop, text: "Deburr it too? No, just cut and drill.", expect: [CUT, DRILL]}
  - {kind: selfcorrect, domain: machine_shop, text: "Bend the sheet, no wait, deburr it first, then bend it.", expect: [DEBURR, BEND]}
  - {kind: selfcorrect, domain: machine_shop, text: "Fasten the screws, sorry, drill the holes first, then fasten.", expect: [DRILL, FASTEN]}
  - {kind: order, domain: machine_shop, text: "After deburring, bend the sheet to 90 degrees.", expect: [DEBURR, BEND]}
  - {kind: order, domain: machine_shop, text: "Drill the holes before you cut the plate.", expect: [DRILL, CUT]}
  - {kind: order, domain: machine_shop, text: "Finally fasten the screws; first, though, bend the bracket.", expect: [BEND, FASTEN]}
  - {kind: order, domain: machine_shop, text: "Cut the steel, and deburr it before drilling.", expect: [CUT, DEBURR, DRILL]}
  - {kind: mixed, domain: machine_shop, text: "Cut a hexagon from the brass, then stamp the part number on it, then deburr.", expect: [CUT, "?stamp number", DEBURR]}
  - {kind: mixed, domain: machine_shop, text: "Thanks! Now drill two holes and after that inspect them.", expect: [DRILL, "?inspect"]}
  - {kind: mixed, domain: machine_shop, text: "bend the sheet to 15 degrees, then bend it again to 30", expect: [BEND, BEND]}
  # --- machine shop, third batch: written 2026-12-18 after the second batch's held-out half
  # scored 32/39 (its failures unread), before any run on them; only their development half
  # may be tuned on -------------------------------------------------------------------------
  - {kind: paraphrase, domain: machine_shop, text: "Trim the steel sheet to 150 mm and clean up the edges.", expect: [CUT, DEBURR]}
  - {kind: paraphrase, domain: machine_shop, text: "Put two holes in the bracket.", expect: [DRILL]}
  - {kind: paraphrase, domain: machine_shop, text: "Shear the aluminum sheet, then fold it in half.", expect: [CUT, BEND]}
  - {kind: paraphrase, domain: machine_shop, text: "Bolt the bracket to the plate.", expect: [FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Break the sharp edges and put the screws in.", expect: [DEBURR, FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Cut the bar to length, then bore a 10 mm hole through it.", expect: [CUT, DRILL]}
  - {kind: paraphrase, domain: machine_shop, text: "Secure the cover with four screws.", expect: [FASTEN]}
  - {kind: paraphrase, domain: machine_shop, text: "Get rid of the burrs, then bend the tab up 90 degrees.", expect: [DEBURR, BEND]}
  - {kind: plain, domain: machine_shop, text: "Deburr the part and bend it to 120 degrees.", expect: [DEBURR, BEND]}
  - {kind: plain, domain: machine_shop, text: "Drill three holes and deburr them.", expect: [DRILL, DEBURR]}
  - {kind: plain, domain: machine_shop, text: "Cut the brass plate into a rectangle.", expect: [CUT]}
  - {kind: short, domain: machine_shop, text: "drill, bend, fasten", expect: [DRILL, BEND, FASTEN]}
  - {kind: short, domain: machine_shop, text: "cut it", expect: [CUT]}
  - {kind: short, domain: machine_shop, text: "Fasten them.", expect: [FASTEN]}
  - {kind: long, domain: machine_shop, text: "Right, so here's the plan for the enclosure: saw the aluminum sheet down to 250 mm, drill the four mounting holes, file down the edges so nobody gets cut, bend both flanges to 90 degrees, and screw the lid on at the end.", expect: [CUT, DRILL, DEBURR, BEND, FASTEN]}
  - {kind: long, domain: machine_shop, text: "Today I need a simple spacer: cut a 40 mm circle out of the brass and drill one 8 mm hole in the middle, that's all.", expect: [CUT, DRILL]}
  - {kind: typo, domain: machine_shop, text: "dril the hole and deburr the edjes", expect: [DRILL, DEBURR]}
  - {kind: typo, domain: machine_shop, text: "bennd the sheet to 90 and tigthen the screws", expect: [BEND, FASTEN]}
  - {kind: typo, domain: machine_shop, text: "cut teh steel", expect: [CUT]}
  - {kind: oov, domain: machine_shop, text: "Cut the tube, then flare the end.", expect: [CUT, "?flare end"]}
  - {kind: oov, domain: machine_shop, text: "Drill the holes and press in the bearings.", expect: [DRILL, "?press bearings"]}
  - {kind: oov, domain: machine_shop, text: "Bend the sheet and spray it with primer.", expect: [BEND, "?spray primer"]}
  - {kind: oov, domain: machine_shop, text: "Anneal the copper, then bend it.", expect: ["?anneal", BEND]}
  - {kind: oov, domain: machine_shop, text: "Deburr the edges, then wrap the part in foil.", expect: [DEBURR, "?wrap foil"]}
  - {kind: oov, domain: machine_shop, text: "Cut the plate and label it with a marker.", expect: [CUT, "?label marker"]}
  - {kind: oov, domain: machine_shop, text: "Solder the wires, then fasten the cover.", expect: ["?solder wires", FASTEN]}
  - {kind: oov, domain: machine_shop, text: "Drill a hole, then ream it to size.", expect: [DRILL, "?ream"]}
  - {kind: request, domain: machine_shop, text: "Hi there, I have a part that needs work. Drill it and deburr it.", expect: [DRILL, DEBURR]}
  - {kind: request, domain: machine_shop, text: "Can you make me a bracket? Cut the steel, then bend it.", expect: [CUT, BEND]}
  - {kind: request, domain: machine_shop, text: "I need some help in the shop today: just fasten the screws on this part.", expect: [FASTEN]}
  - {kind: selfanswer, domain: machine_shop, text: "Should I cut it first? Yes. Cut it, then drill it.", expect: [CUT, DRILL]}
  - {kind: selfanswer, domain: machine_shop, text: "Bend it now? No, deburr it and then bend it.", expect: [DEBURR, BEND]}
  - {kind: selfcorrect, domain: machine_shop, text: "Drill two holes, no, three holes, then deburr.", expect: [DRILL, DEBURR]}
  - {kind: selfcorrect, domain: machine_shop, text: "Bend the sheet, actually no, cut the sheet.", expect: [CUT]}
  - {kind: order, domain: machine_shop, text: "Before fastening the screws, deburr the edges.", expect: [DEBURR, FASTEN]}
  - {kind: order, domain: machine_shop, text: "Bend the sheet once you have drilled the holes.", expect: [DRILL, BEND]}
  - {kind: order, domain: machine_shop, text: "Start by cutting the steel; drill it afterwards.", expect: [CUT, DRILL]}
  - {kind: order, domain: machine_shop, text: "Deburr last, but first cut the plate and drill it.", expect: [CUT, DRILL, DEBURR]}
  - {kind: mixed, domain: machine_shop, text: "Cut the sheet, then check it with calipers, then bend it.", expect: [CUT, "?check calipers", BEND]}
  - {kind: mixed, domain: machine_shop, text: "Drill the holes and let me know when you're done.", expect: [DRILL]}
  - {kind: mixed, domain: machine_shop, text: "Fold the tab, careful not to crack it, and fasten the screws.", expect: [BEND, FASTEN]}
  - {kind: mixed, domain: machine_shop, text: "Cut the steel, then weld it, then paint it.", expect: [CUT, "?weld", "?paint"]}
