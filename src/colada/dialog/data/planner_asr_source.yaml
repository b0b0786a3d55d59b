# Spoken requests for the speech-recognition part of the planner evaluation. Each `text` is
# synthesized by the project's TTS (piper's joe voice and espeak-ng) and transcribed by its
# Whisper (faster-whisper tiny.en, prompted with the domain's phrases as `colada chat --speech`
# does): `python benchmarks/bench_planner.py --make-asr` writes planner_asr.yaml from it, once.
# The planner sees the transcripts, never these texts. Aliases as in planner_eval.yaml.
version: 1
cases:
  - {domain: kitchen, text: "Put a slice of bread on the plate, then add ham and cheese, then put another slice on top.", expect: [B, H, C, T]}
  - {domain: kitchen, text: "Bread, lettuce, tomato, bread.", expect: [B, L, O, T]}
  - {domain: kitchen, text: "First the bottom bread, then spread the butter, then the ham, then the top bread.", expect: [B, U, H, T]}
  - {domain: kitchen, text: "I'd like a cheese sandwich. Bread, cheese, and bread, and cut it in half.", expect: [B, C, T, X]}
  - {domain: kitchen, text: "Put bread down, add pickles, then the top slice.", expect: [B, "?pickles", T]}
  - {domain: kitchen, text: "Place the bread, drizzle some honey on it, and put bread on top.", expect: [B, "?drizzle honey", T]}
  - {domain: kitchen, text: "Butter the bread after you place it on the plate, then add tomato and the other slice.", expect: [B, U, O, T]}
  - {domain: kitchen, text: "Bread, ham, bread, then slice the sandwich.", expect: [B, H, T, X]}
  - {domain: kitchen, text: "Can you put down a piece of bread, add lettuce, add ham, and close it with bread?", expect: [B, L, H, T]}
  - {domain: kitchen, text: "Start with bread. Add some mustard. Add cheese. Finish with bread.", expect: [B, "?mustard", C, T]}
  - {domain: kitchen, text: "Bread, then tomato, then cheese, then bread, then cut it.", expect: [B, O, C, T, X]}
  - {domain: kitchen, text: "Hello robot. Please make me a sandwich with ham and lettuce. Bread, ham, lettuce, bread.", expect: [B, H, L, T]}
  - {domain: kitchen, text: "Put bread on the plate, sprinkle some salt, add tomato, then bread on top.", expect: [B, "?sprinkle salt", O, T]}
  - {domain: kitchen, text: "Bread, cheese? No, ham. Then bread.", expect: [B, H, T]}
  - {domain: kitchen, text: "Before you add the cheese, put bread on the plate. Then the top slice.", expect: [B, C, T]}
  - {domain: kitchen, text: "Bread, avocado, tomato, bread.", expect: [B, "?avocado", O, T]}
  - {domain: machine_shop, text: "Cut the steel plate, then drill two holes.", expect: [CUT, DRILL]}
  - {domain: machine_shop, text: "Deburr the edges and then fasten the screws.", expect: [DEBURR, FASTEN]}
  - {domain: machine_shop, text: "Bend the sheet to ninety degrees, then weld the corner.", expect: [BEND, "?weld corner"]}
  - {domain: machine_shop, text: "Drill a hole after you cut the aluminum.", expect: [CUT, DRILL]}
