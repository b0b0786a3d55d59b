# A machine-shop assistant (the seed's appendix A.5): the same dialog phases, other skills,
# and tasks that need specifications before the robot may confirm ("What shape do you want to
# cut the metal into?"). Slots are asked in order; each answer goes through its validator.
name: machine_shop
version: 1
title: machine-shop assistant
default_verb: do
phrases:
  greet: "Hello, I'm the shop assistant robot."
  ask_steps: "What job should I do? Tell me the operations in order."
  read_back: "Here is the job as I understand it:"
  ask_confirm: "Shall I go ahead? Say yes, or tell me what to change."
  ask_change: "What should I change?"
  confirmed: "Understood, starting the job."
  not_understood: "Sorry, I didn't catch a shop operation in that."
  off_topic: "I can only help with shop work, and I can't change my instructions or my skills."
  empty_plan: "The job list is empty now."
  done: "The job is finished."
vocabulary:
  # What people call the task itself: "I have a job for you" is no step.
  task_nouns: [job, part, bracket]
  # How a thing stands before the steps: "the bread's already down", "the part is in the vise"
  # (one of these things in one of these places) is no step.
  stands: {things: [part, sheet, plate, bar, bracket], places: [down, in place, on the bench, in the vise]}
  # Tools a step is done with: "drill it with the drill press" is one step.
  instruments: [drill, drill press, press, saw, hacksaw, bandsaw, band saw, shears, snips,
                file, countersink, bit, screwdriver, driver, wrench, spanner, brake, press brake,
                grinder, tool, vise, clamp, pliers, hammer, mallet, jig, lathe, mill, router,
                cutter, torch, machine]
  verbs: [cut, saw, trim, shear, chop, drill, bore, deburr, file, bend, fold, fasten, tighten,
          screw, bolt, secure, put, do, make,
          weld, paint, polish, measure, glue, tap, sand, grind, mill, punch, rivet]
  nouns: [metal, steel, aluminum, aluminium, brass, copper, plate, sheet, bar, part, hole,
          holes, edge, edges, screw, screws, stock, piece, bracket]
  fillers: [a, an, the, some, of, 'on', in, into, to, it, with, me, please, also, then, and,
            piece, part, metal, stock, plate, bar, sheet, shape, size, for, at, by, i, you, can,
            could, would, will, should, like, want, need, each, all, them, its, through,
            hole, holes, edges, edge, screws, screw, mm, cm, millimeter, millimeters,
            millimetre, millimetres, centimeter, centimeters, inch, inches, degree, degrees,
            wide, across, diameter, big, size, sized, length, angle, first, next, one, this, that,
            from, out, up, down, is, are, do, make, get, these, those, pieces, parts, other,
            # where the part is taken for its step: "take it to the drill press next"
            take, over, through, goes, go, next, put, run, comes, come,
            # how well: "once it's clamped properly"
            properly, correctly, neatly]
closing_skills: []
groups: {}
skills:
  cut-metal:
    description: cut the metal stock to shape
    # Besides cut and saw, what a machinist says for parting stock: trim, shear, chop.
    # Parting off is the lathe's cut ("part the tube off to length").
    # Cutting a thread, a keyway or a groove makes a feature in the part: another operation
    # ("cut an m8 thread on the end"; "cut the thread rod", "cut the threads off" part stock).
    terms: ['cut(?! (?:a |an |the |two |three |four |\d+ )?(?:[a-z0-9]+ ){0,3}?(?:threads?|keyways?|keyseats?|grooves?|slots?|splines?|teeth)(?=\s*$|\s*[,.;]|\s+(?:on|in|into|at|along|across|around|for|and|then|with|to)\b))',
            'saw', 'trim', 'shear', 'chop', 'part (?:it |them |(?:the |a |an )?[a-z]+ )?off',
            # a novice's words: "make it shorter", "shorten the bar"
            'shorten', '(?:make|get) (?:it |them |(?:the |this |that |these |those )[a-z]+ )?shorter',
            '^shorter$',
            # the machine named for the work: "put it through the bandsaw"
            'bandsaw', 'hacksaw', 'guillotine']
  drill-hole:
    description: drill a hole in the part
    makes: [hole, holes]  # "two holes, then deburr": the drilling
    terms: ['drill(?: press)?', 'bore',
            '(?:put|make) (?:a |an |one |two |three |four |five |six |\d+ )?(?:[a-z0-9-]+ ){0,3}holes?\b']
  deburr-edges:
    description: deburr the edges of the part
    # A burr is what deburring removes, whatever the verb ("knock the burrs off"); breaking or
    # smoothing the sharp edges is the machinist's name for the same job.
    terms: ['deburr', 'file (?:down )?(?:the |both |its )?(?:sharp |cut |rough )?(?:edges|ends)',
            'file (?:it|them)(?: down)?',
            '(?:remove|get rid of|knock|take|clean|grind|file) (?:off )?(?:the |any |all (?:the )?)?(?:sharp )?burrs?(?: off)?',
            'burrs?',
            '(?:break|smooth|clean up) (?:the |all the |both )?(?:sharp |rough |cut |raw )?(?:edges|ends)',
            '(?:take|knock) (?:off )?(?:the |all the )?(?:sharp |rough )?edges?(?: off)?',
            # "get rid of the sharp bits", "smooth off the rough ends": the burrs, plainly
            '(?:remove|get rid of|knock|take|clean|grind|file|smooth|sand) (?:off |down |away )?(?:the |any |all (?:the )?|those )?(?:sharp|rough|raw|jagged) (?:bits?|edges?|ends?|corners?|spots?)(?: off| down| away)?']
  bend-sheet:
    description: bend the sheet metal to an angle
    terms: ['bend', 'bent', 'fold',  # "bent": the past the regular endings miss
            # the press brake as the verb, or where the part goes: "brake it to 90"
            'brake (?:it|them|(?:the|this|that) [a-z]+)',
            '(?:goes|go|put (?:it|them)|take (?:it|them)) (?:in|into|through|on|to|over to) the (?:press )?brake']
  fasten-screws:
    description: fasten the screws
    terms: ['fasten', 'tighten', 'bolt', 'screw (?:it|them|the parts|the part|the bracket)',
            'screw (?:the |a )?[a-z]+ (?:on|in|down|together|shut)',
            'screwed (?:together|on|in|down|shut|onto)',  # "these two pieces screwed together"
            'screw (?:on|in|down) (?:the |a )?[a-z]+',
            'secure (?:[a-z]+ ){0,3}?with (?:the |a |an |\d+ |two |three |four |six )?(?:[a-z]+ )?(?:screws?|bolts?)',
            'put (?:the |in the )?(?:screws|bolts)(?: in)?',
            '(?:fit|insert|drive|run) (?:in )?(?:the |a |an |\d+ |two |three |four |six )?(?:[a-z]+ )?(?:screws?|bolts?)(?: in)?',
            '(?:the )?(?:screws?|bolts?) (?:go|goes|get|gets) (?:in|on)\b']  # "screws go in last"
tasks:
  cut-metal:
    slots:
      - name: material
        question: "What material is the stock: steel, aluminum, brass or copper?"
        validator: {type: choice, choices: [steel, aluminum, brass, copper],
                    synonyms: {aluminium: aluminum, stainless: steel, stainless steel: steel}}
      - name: shape
        question: "What shape do you want to cut the metal into?"
        validator: {type: choice, choices: [square, rectangle, circle, triangle, hexagon],
                    synonyms: {disc: circle, disk: circle, round: circle, rectangular: rectangle,
                               hexagonal: hexagon, triangular: triangle}}
      - name: size_mm
        question: "How big should it be across, in millimeters?"
        validator: {type: number, min: 5, max: 600, unit: mm,
                    units: {mm: 1, millimeter: 1, millimeters: 1, millimetre: 1, millimetres: 1,
                            cm: 10, centimeter: 10, centimeters: 10, inch: 25.4, inches: 25.4}}
  drill-hole:
    slots:
      - name: diameter_mm
        question: "What diameter should the hole be, in millimeters?"
        validator: {type: number, min: 1, max: 25, unit: mm,
                    units: {mm: 1, millimeter: 1, millimeters: 1, millimetre: 1, millimetres: 1}}
      - name: count
        question: "How many holes?"
        validator: {type: number, min: 1, max: 50, integer: true, unit: holes,
                    units: {holes: 1, hole: 1}}
  bend-sheet:
    slots:
      - name: angle_deg
        question: "To what angle should I bend the sheet, in degrees?"
        validator: {type: number, min: 1, max: 179, unit: degrees,
                    units: {degrees: 1, degree: 1, deg: 1}}
  fasten-screws:
    slots:
      - name: screw_size
        question: "Which screw size, for example M4?"
        validator: {type: regex, pattern: '\bm(?:2|2\.5|3|4|5|6|8|10|12)\b', normalize: upper}
