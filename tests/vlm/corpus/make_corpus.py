#!/usr/bin/env python3
"""Writes the answer-parsing corpus (tests/vlm/corpus/answers.jsonl) read by vlm_test.

Every entry: {"name", "text", "format", "kind", optional "image_size": [w, h], "expect": {...}}.
expect is {"ok": true, "action": ..., optional "move", "points", "plan", "relations", "answer",
"thought_contains", "thought_empty"} or {"ok": false, "code": ..., "error_contains": ...}.
The expected values are written here from the source numbers (not from the parser).
Regenerate: python3 tests/vlm/corpus/make_corpus.py
"""
import json
import os

entries = []


def add(name, text, expect, fmt="normalized", kind="tabletop", size=None):
    e = {"name": name, "text": text, "format": fmt, "kind": kind, "expect": expect}
    if size:
        e["image_size"] = size
    entries.append(e)


def move(a, b, thought=None, **kw):
    d = {"ok": True, "action": "move", "move": [list(a), list(b)]}
    if thought is not None:
        d["thought_contains"] = thought
    d.update(kw)
    return d


def err(code, contains):
    return {"ok": False, "code": code, "error_contains": contains}


def done(**kw):
    d = {"ok": True, "action": "done"}
    d.update(kw)
    return d


# ---------------------------------------------------------------- manipulation, normalized
moves = [((0.31, 0.62), (0.55, 0.40)), ((0.12, 0.40), (0.30, 0.41)), ((0.70, 0.52), (0.50, 0.55)),
         ((0.05, 0.95), (0.95, 0.05)), ((0.5, 0.5), (0.25, 0.75)), ((0.0, 1.0), (1.0, 0.0))]
thoughts = [
    "The fork is to the right of the plate, but a place setting puts the fork on the left. The "
    "area left of the plate is free.",
    "The mug blocks the spot where the bowl should go, so I move the mug out of the way first.",
    "All cutlery should be grouped near the plate; the knife is far away on the right edge.",
]


def fp(v, d=2):
    return f"{v:.{d}f}"


def pt(p, d=2):
    return f"({fp(p[0], d)}, {fp(p[1], d)})"


for i, (a, b) in enumerate(moves):
    t = thoughts[i % len(thoughts)]
    add(f"cot_newline_{i}", f"Thought: {t}\nAction: move {pt(a)} to {pt(b)}", move(a, b, t[:30]))
    add(f"cot_one_line_{i}", f"Thought: {t} Action: move {pt(a)} to {pt(b)}.", move(a, b, t[:20]))
    add(f"direct_{i}", f"move {pt(a)} to {pt(b)}", move(a, b, thought_empty=True))
    add(f"direct_action_{i}", f"Action: move {pt(a)} to {pt(b)}", move(a, b, thought_empty=True))
    add(f"bold_{i}", f"**Thought:** {t}\n\n**Action:** move {pt(a)} to {pt(b)}", move(a, b, t[:25]))
    add(f"fenced_{i}", f"```\nThought: {t}\nAction: move {pt(a)} to {pt(b)}\n```", move(a, b, t[:25]))

a, b = (0.31, 0.62), (0.55, 0.40)
add("heading_style", "### Thought\nThe spoon belongs right of the knife.\n\n### Action\nmove (0.31, 0.62) to (0.55, 0.40)",
    move(a, b, "spoon belongs"))
add("brackets_copied", "Thought: [The cup goes to the upper right of the plate.] Action: [move (0.31, 0.62) to (0.55, 0.40)]",
    move(a, b, "upper right"))
add("verbose_verb", "Thought: Fork first.\nAction: Move the fork from (0.31, 0.62) to (0.55, 0.40).", move(a, b, "Fork first"))
add("pick_place", "Thought: ok\nAction: pick up the object at (0.31, 0.62) and place it at (0.55, 0.40)", move(a, b))
add("arrow", "Action: (0.31, 0.62) -> (0.55, 0.40)", move(a, b))
add("lower_case_labels", "thought: the bowl is misplaced\naction: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "bowl is misplaced"))
add("upper_case_labels", "THOUGHT: the bowl is misplaced\nACTION: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "bowl"))
add("next_action_label", "Reasoning: the glass goes upper right.\nNext action: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "glass goes"))
add("answer_label", "Thought: napkin under the fork\nAnswer: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "napkin"))
add("final_answer_label", "Let me think. The plate should be centred.\nFinal Answer: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "plate should be centred"))
add("preamble_rationale", "The knife must be right of the plate and that spot is free.\nAction: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "knife must be right"))
add("trailing_explanation", "Thought: x\nAction: move (0.31, 0.62) to (0.55, 0.40). This keeps the fork (the silver one) next to the plate.", move(a, b))
add("thought_with_coordinates", "Thought: The plate at (0.50, 0.50) is centred; the fork at (0.31, 0.62) is on the wrong side.\nAction: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "plate at (0.50, 0.50)"))
add("multi_line_thought", "Thought: First, the plate is in the middle.\nSecond, the fork is on the right.\nThird, the left is free.\nAction: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "Third, the left is free"))
add("full_width", "Thought: 叉子应该在盘子左边。\nAction: move （0.31，0.62） to （0.55，0.40）", move(a, b, "叉子"))
add("no_spaces", "Action: move (0.31,0.62) to (0.55,0.40)", move(a, b))
add("extra_spaces", "Action:   move ( 0.31 , 0.62 ) to ( 0.55 , 0.40 )  ", move(a, b))
add("three_decimals", "Action: move (0.312, 0.625) to (0.550, 0.400)", move((0.312, 0.625), (0.55, 0.4)))
add("leading_dot", "Action: move (.31, .62) to (.55, .40)", move(a, b))
add("crlf", "Thought: windows line ends\r\nAction: move (0.31, 0.62) to (0.55, 0.40)\r\n", move(a, b, "windows"))
add("inline_code", "Action: `move (0.31, 0.62) to (0.55, 0.40)`", move(a, b))
add("bullet_labels", "- Thought: the cup is too close to the edge\n- Action: move (0.31, 0.62) to (0.55, 0.40)", move(a, b, "too close"))
add("json_structured", json.dumps({"thought": "The fork goes left of the plate.", "action": "move (0.31, 0.62) to (0.55, 0.40)"}),
    move(a, b, "fork goes left"))
add("json_structured_done", json.dumps({"thought": "Everything is in place.", "action": "done"}), done(thought_contains="in place"))
add("json_in_fence", "```json\n" + json.dumps({"thought": "t", "action": "move (0.31, 0.62) to (0.55, 0.40)"}) + "\n```", move(a, b))
add("inline_plan_word", "Thought: My Plan: fork first, then the knife. Answer: it is simple.\nAction: move (0.31, 0.62) to (0.55, 0.40)",
    move(a, b, "My Plan: fork first"))
add("inline_relations_word", "Thought: Relations: the fork must be left of the plate.\nAction: done", done(thought_contains="Relations: the fork"))
add("same_action_twice", "Action: move (0.31, 0.62) to (0.55, 0.40)\nAction: move (0.31, 0.62) to (0.55, 0.40)", move(a, b))

for i, text in enumerate(["Action: done", "Action: Done.", "Action: [done]", "Action: stop", "Action: finished",
                          "done", "Done", "Thought: The table is set: fork left, knife right, glass upper right.\nAction: done",
                          "Action: The task is complete.", "**Action:** DONE", "Action: done - the layout matches the instruction",
                          "Thought: nothing left\nAction: task complete"]):
    add(f"done_{i}", text, done())

# Plan and Relations.
add("plan_relations",
    "Thought: Fork left, knife right.\nAction: move (0.31, 0.62) to (0.55, 0.40)\n"
    "Plan: move (0.31, 0.62) to (0.55, 0.40); move (0.20, 0.30) to (0.25, 0.70)\n"
    "Relations: (0.55, 0.40) left_of (0.60, 0.45); (0.70, 0.52) near (0.50, 0.55)",
    move(a, b, "Fork left", plan=[[[0.31, 0.62], [0.55, 0.40]], [[0.20, 0.30], [0.25, 0.70]]],
         relations=[{"relation": "left_of", "subject": [0.55, 0.40], "reference": [0.60, 0.45]},
                    {"relation": "near", "subject": [0.70, 0.52], "reference": [0.50, 0.55]}]))
add("plan_only",
    "Thought: t\nAction: move (0.31, 0.62) to (0.55, 0.40)\nPlan: move (0.31, 0.62) to (0.55, 0.40)",
    move(a, b, plan=[[[0.31, 0.62], [0.55, 0.40]]]))
add("relations_spelled_out",
    "Thought: t\nAction: move (0.31, 0.62) to (0.55, 0.40)\nRelations: (0.31, 0.62) left of (0.50, 0.50); "
    "(0.10, 0.10) in front of (0.20, 0.20); (0.30, 0.30) on (0.40, 0.40); (0.60, 0.60) behind (0.70, 0.70)",
    move(a, b, relations=[{"relation": "left_of", "subject": [0.31, 0.62], "reference": [0.5, 0.5]},
                          {"relation": "in_front_of", "subject": [0.1, 0.1], "reference": [0.2, 0.2]},
                          {"relation": "on", "subject": [0.3, 0.3], "reference": [0.4, 0.4]},
                          {"relation": "behind", "subject": [0.6, 0.6], "reference": [0.7, 0.7]}]))
add("plan_multiline_bold",
    "**Thought:** stack the bowls\n**Action:** move (0.31, 0.62) to (0.55, 0.40)\n**Plan:** move (0.31, 0.62) to (0.55, 0.40); "
    "move (0.80, 0.20) to (0.55, 0.40)\n**Relations:** (0.31, 0.62) on (0.55, 0.40)",
    move(a, b, plan=[[[0.31, 0.62], [0.55, 0.40]], [[0.80, 0.20], [0.55, 0.40]]],
         relations=[{"relation": "on", "subject": [0.31, 0.62], "reference": [0.55, 0.40]}]))
add("json_plan",
    json.dumps({"thought": "t", "action": "move (0.31, 0.62) to (0.55, 0.40)",
                "plan": ["move (0.31, 0.62) to (0.55, 0.40)", "move (0.20, 0.30) to (0.25, 0.70)"],
                "relations": ["(0.55, 0.40) right_of (0.10, 0.45)"]}),
    move(a, b, plan=[[[0.31, 0.62], [0.55, 0.40]], [[0.20, 0.30], [0.25, 0.70]]],
         relations=[{"relation": "right_of", "subject": [0.55, 0.40], "reference": [0.10, 0.45]}]))

# ---------------------------------------------------------------- manipulation, malformed
add("missing_action", "Thought: The fork should go to the left of the plate at (0.20, 0.50).", err("invalid_argument", "missing action"))
add("missing_action_bold", "**Thought:** I think the cup should move.", err("invalid_argument", "missing action"))
add("one_point", "Thought: t\nAction: move (0.31, 0.62)", err("invalid_argument", "one point"))
add("one_point_direct", "move the cup to (0.55, 0.40)", err("invalid_argument", "one point"))
add("three_points", "Action: move (0.31, 0.62) to (0.55, 0.40) to (0.10, 0.10)", err("invalid_argument", "3 points"))
add("no_coordinates", "Action: move the fork to the left of the plate", err("invalid_argument", "no coordinates"))
add("out_of_range_x", "Action: move (1.20, 0.62) to (0.55, 0.40)", err("out_of_range", "1.20"))
add("out_of_range_y", "Action: move (0.31, 0.62) to (0.55, 1.01)", err("out_of_range", "1.01"))
add("negative", "Action: move (-0.10, 0.62) to (0.55, 0.40)", err("invalid_argument", "-0.10"))
add("nan", "Action: move (nan, 0.62) to (0.55, 0.40)", err("invalid_argument", "nan"))
add("inf", "Action: move (0.31, inf) to (0.55, 0.40)", err("invalid_argument", "inf"))
add("exponent", "Action: move (3.1e-1, 0.62) to (0.55, 0.40)", err("invalid_argument", "3.1e-1"))
add("conflicting_actions", "Thought: t\nAction: move (0.31, 0.62) to (0.55, 0.40)\nAction: move (0.10, 0.20) to (0.30, 0.40)",
    err("invalid_argument", "two conflicting actions"))
add("conflicting_done_and_move", "Action: move (0.31, 0.62) to (0.55, 0.40)\nAction: done", err("invalid_argument", "two conflicting actions"))
add("done_with_coordinates", "Action: done (0.31, 0.62) to (0.55, 0.40)", err("invalid_argument", "says done"))
add("empty", "", err("invalid_argument", "empty"))
add("whitespace_only", "  \n\t ", err("invalid_argument", "empty"))
add("garbage", "I'm sorry, but I can't help with that request.", err("invalid_argument", "no coordinates"))
add("empty_action", "Thought: thinking hard\nAction:", err("invalid_argument", "empty"))
add("bbox", "Action: move [0.31, 0.62, 0.40, 0.70] to (0.55, 0.40)", err("invalid_argument", "bounding box"))
add("three_numbers", "Action: move (0.31, 0.62, 0.1) to (0.55, 0.40)", err("invalid_argument", "3 numbers"))
add("plan_first_differs", "Thought: t\nAction: move (0.31, 0.62) to (0.55, 0.40)\nPlan: move (0.10, 0.10) to (0.20, 0.20)",
    err("invalid_argument", "differs from the Action"))
add("plan_one_point", "Thought: t\nAction: move (0.31, 0.62) to (0.55, 0.40)\nPlan: move (0.31, 0.62) to (0.55, 0.40); move (0.2, 0.3)",
    err("invalid_argument", "Plan entry 2"))
add("plan_with_done_action", "Action: done\nPlan: move (0.31, 0.62) to (0.55, 0.40)", err("invalid_argument", "Action is done"))
add("relation_unknown", "Action: move (0.31, 0.62) to (0.55, 0.40)\nRelations: (0.55, 0.40) above (0.60, 0.45)",
    err("invalid_argument", "unknown relation"))
add("relation_one_point", "Action: move (0.31, 0.62) to (0.55, 0.40)\nRelations: (0.55, 0.40) near the plate",
    err("invalid_argument", "Relations entry 1"))
add("plan_out_of_range", "Action: move (0.31, 0.62) to (0.55, 0.40)\nPlan: move (0.31, 0.62) to (0.55, 0.40); move (0.2, 0.3) to (1.5, 0.2)",
    err("out_of_range", "1.5"))
add("integers_in_normalized", "Action: move (310, 620) to (550, 400)", err("out_of_range", "310"))
add("molmo_in_normalized", 'Action: move <point x="31.0" y="62.0" alt="fork">fork</point> to <point x="55.0" y="40.0" alt="spot">spot</point>',
    err("invalid_argument", "molmo"))

# ---------------------------------------------------------------- qwen1000
qmoves = [((310, 620), (550, 400)), ((0, 1000), (1000, 0)), ((125, 875), (500, 500)), ((42, 7), (999, 13))]
for i, (qa, qb) in enumerate(qmoves):
    na = (qa[0] / 1000, qa[1] / 1000)
    nb = (qb[0] / 1000, qb[1] / 1000)
    add(f"qwen_explicit_{i}", f"Thought: The bowl goes next to the plate.\nAction: move ({qa[0]}, {qa[1]}) to ({qb[0]}, {qb[1]})",
        move(na, nb, "bowl"), fmt="qwen1000")
    add(f"qwen_auto_{i}", f"Action: move ({qa[0]}, {qa[1]}) to ({qb[0]}, {qb[1]})", move(na, nb), fmt="auto")
add("qwen_box_tokens", "Action: move <|box_start|>(310,620)<|box_end|> to <|box_start|>(550,400)<|box_end|>",
    move((0.31, 0.62), (0.55, 0.40)), fmt="qwen1000")
add("qwen_out_of_range", "Action: move (1200, 620) to (550, 400)", err("out_of_range", "[0, 1000]"), fmt="qwen1000")
add("qwen_auto_over_1000", "Action: move (1200, 620) to (550, 400)", err("out_of_range", "above 1000"), fmt="auto")
add("qwen_nav", "I should go to (300, 820) to find the dishwasher.", {"ok": True, "action": "goto", "points": [[0.3, 0.82]]},
    fmt="qwen1000", kind="navigation")
add("qwen_alignment_list", "Detected chair(s): [(120, 340), (560, 780)]",
    {"ok": True, "action": "points", "points": [[0.12, 0.34], [0.56, 0.78]], "answer": "chair"}, fmt="qwen1000", kind="alignment")
add("qwen_brackets_point", "[310, 620]", {"ok": True, "action": "points", "points": [[0.31, 0.62]]}, fmt="qwen1000", kind="alignment")
add("qwen_negative", "Action: move (-5, 620) to (550, 400)", err("out_of_range", "[0, 1000]"), fmt="qwen1000")

# ---------------------------------------------------------------- pixels (Qwen2.5-VL)
W, H = 640, 480
add("pixels_move", "Thought: t\nAction: move (320, 240) to (480, 120)", move((0.5, 0.5), (0.75, 0.25)), fmt="pixels", size=[W, H])
add("pixels_json_points", '```json\n[\n  {"point_2d": [320, 240], "label": "mug"},\n  {"point_2d": [64, 48], "label": "mug"}\n]\n```',
    {"ok": True, "action": "points", "points": [[0.5, 0.5], [0.1, 0.1]]}, fmt="pixels", kind="alignment", size=[W, H])
add("pixels_nav", "Thought: The kitchen is probably through the door on the left.\nAction: I should go to (160, 420) to find the dishwasher.",
    {"ok": True, "action": "goto", "points": [[0.25, 0.875]], "thought_contains": "kitchen"}, fmt="pixels", kind="navigation", size=[W, H])
add("pixels_no_size", "Action: move (320, 240) to (480, 120)", err("invalid_argument", "image size"), fmt="pixels")
add("pixels_outside", "Action: move (700, 240) to (480, 120)", err("out_of_range", "[0, 640] x [0, 480]"), fmt="pixels", size=[W, H])
add("pixels_auto_large", "Action: move (1600, 900) to (320, 450)", move((0.8333333333333334, 0.9375), (0.16666666666666666, 0.46875)),
    fmt="auto", size=[1920, 960])
add("pixels_auto_ambiguous", "Action: move (320, 240) to (480, 120)", err("invalid_argument", "cannot tell"), fmt="auto", size=[W, H])
add("pixels_decimal", "Action: move (320.5, 240.0) to (480, 120)", move((320.5 / 640, 0.5), (0.75, 0.25)), fmt="pixels", size=[W, H])
add("pixels_auto_decimals_large", "Action: move (1100.5, 700) to (320, 450)", move((1100.5 / 1280, 700 / 960), (0.25, 450 / 960)),
    fmt="auto", size=[1280, 960])

# ---------------------------------------------------------------- Molmo
add("molmo_point_alignment", '<point x="43.0" y="58.0" alt="couch">couch</point>',
    {"ok": True, "action": "points", "points": [[0.43, 0.58]]}, fmt="molmo", kind="alignment")
add("molmo_points_alignment", '<points x1="10.5" y1="20.0" x2="30.0" y2="40.0" alt="fork">fork</points>',
    {"ok": True, "action": "points", "points": [[0.105, 0.2], [0.3, 0.4]]}, fmt="molmo", kind="alignment")
add("molmo_auto_alignment", 'The couch is here: <point x="6.0" y="78.0" alt="couch">couch</point>',
    {"ok": True, "action": "points", "points": [[0.06, 0.78]]}, fmt="auto", kind="alignment")
add("molmo_move", 'Thought: move the fork left.\nAction: move <point x="31.0" y="62.0" alt="fork">fork</point> to <point x="55.0" y="40.0" alt="free spot">free spot</point>',
    move((0.31, 0.62), (0.55, 0.40), "fork left"), fmt="molmo")
add("molmo_points_move", 'Action: move <points x1="31" y1="62" x2="55" y2="40" alt="fork to spot">fork to spot</points>',
    move((0.31, 0.62), (0.55, 0.40)), fmt="auto")
add("molmo_nav", 'Thought: the kitchen is left.\nAction: I should go to <point x="30.0" y="82.0" alt="floor">floor</point> to find the dishwasher.',
    {"ok": True, "action": "goto", "points": [[0.3, 0.82]]}, fmt="molmo", kind="navigation")
add("molmo_out_of_range", '<point x="143.0" y="58.0" alt="couch">couch</point>', err("out_of_range", "[0, 100]"), fmt="molmo", kind="alignment")
add("molmo_missing_y", '<point x="43.0" alt="couch">couch</point>', err("invalid_argument", "needs both x and y"), fmt="molmo", kind="alignment")
add("molmo_unterminated", '<point x="43.0" y="58.0"', err("invalid_argument", "unterminated"), fmt="molmo", kind="alignment")
add("molmo_mixed_auto", '<point x="43.0" y="58.0" alt="a">a</point> and (0.10, 0.20)', err("invalid_argument", "mixes"), fmt="auto", kind="alignment")
add("molmo_single_quotes", "<point x='43.5' y='58.25' alt='mug'>mug</point>", {"ok": True, "action": "points", "points": [[0.435, 0.5825]]},
    fmt="molmo", kind="alignment")
add("molmo_nan", '<point x="nan" y="58.0" alt="couch">couch</point>', err("invalid_argument", "nan"), fmt="molmo", kind="alignment")

# ---------------------------------------------------------------- auto, normalized and ambiguous
add("auto_normalized", "Action: move (0.31, 0.62) to (0.55, 0.40)", move(a, b), fmt="auto")
add("auto_normalized_with_ones", "Action: move (0.31, 1) to (0, 0.40)", move((0.31, 1.0), (0.0, 0.4)), fmt="auto")
add("auto_only_integers_0_1", "Action: move (0, 1) to (1, 0)", err("invalid_argument", "cannot tell"), fmt="auto")
add("auto_decimals_above_one", "Action: move (43.5, 58.0) to (12.0, 30.0)", err("invalid_argument", "cannot tell"), fmt="auto")
add("auto_mixed_scales", "Action: move (0.31, 0.62) to (550, 400)", err("invalid_argument", "cannot tell"), fmt="auto")
add("auto_no_points_done", "Action: done", done(), fmt="auto")

# ---------------------------------------------------------------- navigation
nav = [(0.30, 0.82, "dishwasher"), (0.55, 0.91, "bed"), (0.12, 0.77, "toilet"), (0.66, 0.70, "sofa")]
for i, (x, y, target) in enumerate(nav):
    p = [x, y]
    add(f"nav_cot_{i}", f"Thought: The {target} is most likely in another room. Given the layout, the door on the left leads there.\n"
        f"Action: I should go to ({fp(x)}, {fp(y)}) to find the {target}.",
        {"ok": True, "action": "goto", "points": [p], "thought_contains": "most likely"}, kind="navigation")
    add(f"nav_direct_{i}", f"I should go to ({fp(x)}, {fp(y)}) to find the {target}.",
        {"ok": True, "action": "goto", "points": [p], "thought_empty": True}, kind="navigation")
    add(f"nav_one_line_{i}", f"Thought: kitchen adjacent to dining area. Action: I should go to ({fp(x)}, {fp(y)}) to find the {target}.",
        {"ok": True, "action": "goto", "points": [p]}, kind="navigation")
add("nav_paper_example", "Thought: The dishwasher is most likely located in the kitchen area. Given the layout, the kitchen could be "
    "adjacent to the dining area. ... Action: I should go to (0.30, 0.82) to find the dishwasher.",
    {"ok": True, "action": "goto", "points": [[0.30, 0.82]], "thought_contains": "kitchen area"}, kind="navigation")
add("nav_brackets", "Thought: [go to the hallway] Action: [I should go to (0.30, 0.82) to find the dishwasher.]",
    {"ok": True, "action": "goto", "points": [[0.30, 0.82]]}, kind="navigation")
add("nav_bold", "**Thought:** The bedroom door is on the right.\n**Action:** I should go to (0.71, 0.88) to find the bed.",
    {"ok": True, "action": "goto", "points": [[0.71, 0.88]]}, kind="navigation")
add("nav_repeated_point", "Action: I should go to (0.30, 0.82) to find the dishwasher. Going to (0.30, 0.82) is safe.",
    {"ok": True, "action": "goto", "points": [[0.30, 0.82]]}, kind="navigation")
add("nav_two_points", "Action: I should go to (0.30, 0.82) or (0.60, 0.90) to find the dishwasher.", err("invalid_argument", "2 different points"),
    kind="navigation")
add("nav_no_point", "Thought: hmm\nAction: I should go to the kitchen to find the dishwasher.", err("invalid_argument", "no coordinates"),
    kind="navigation")
add("nav_missing_action", "Thought: The dishwasher is probably in the kitchen, which could be at (0.30, 0.82).", err("invalid_argument", "missing action"),
    kind="navigation")
add("nav_out_of_range", "I should go to (0.30, 1.82) to find the dishwasher.", err("out_of_range", "1.82"), kind="navigation")
add("nav_stop", "Thought: The dishwasher is right in front of me.\nAction: stop", done(thought_contains="right in front"), kind="navigation")
add("nav_full_width", "Thought: 洗碗机可能在厨房。\nAction: I should go to （0.30，0.82） to find the dishwasher.",
    {"ok": True, "action": "goto", "points": [[0.30, 0.82]]}, kind="navigation")
add("nav_conflicting", "Action: I should go to (0.30, 0.82) to find the dishwasher.\nAction: I should go to (0.50, 0.60) to find the dishwasher.",
    err("invalid_argument", "two conflicting actions"), kind="navigation")
add("nav_json", json.dumps({"thought": "Kitchen is ahead.", "action": "I should go to (0.45, 0.90) to find the fridge."}),
    {"ok": True, "action": "goto", "points": [[0.45, 0.90]], "thought_contains": "Kitchen"}, kind="navigation")
add("nav_garbage", "The image shows a living room with a couch.", err("invalid_argument", "no coordinates"), kind="navigation")
add("nav_pixels_auto_large", "I should go to (1500, 1000) to find the bed.", {"ok": True, "action": "goto", "points": [[0.78125, 1000 / 1080]]},
    fmt="auto", kind="navigation", size=[1920, 1080])

# ---------------------------------------------------------------- navigation view adjustments
# The project's grammar (docs/vlm.md): instead of a point, "I should turn left / turn right / look
# around to find the X."
def adjust(a, **kw):
    d = {"ok": True, "action": "adjust_view", "adjustment": a, "points": []}
    d.update(kw)
    return d


for i, (words, a, target) in enumerate([("turn left", "turn_left", "bed"), ("turn right", "turn_right", "sofa"),
                                        ("look around", "look_around", "alarm clock")]):
    add(f"nav_adjust_cot_{a}_0", f"Thought: The hallway is not in view; the {target} is probably in a room behind me.\n"
        f"Action: I should {words} to find the {target}.", adjust(a, thought_contains="hallway"), kind="navigation")
    add(f"nav_adjust_bare_{a}", words, adjust(a, thought_empty=True), kind="navigation")
add("nav_adjust_to_the_left", "Action: [I should turn to the left to find the toilet.]", adjust("turn_left"), kind="navigation")
add("nav_adjust_json", json.dumps({"thought": "Nothing useful ahead.", "action": "I should look around to find the fridge."}),
    adjust("look_around", thought_contains="Nothing useful"), kind="navigation")
add("nav_adjust_target_named_left", "I should turn right to find the left shoe.", adjust("turn_right"), kind="navigation")
add("nav_adjust_no_direction", "Action: I should turn to find the bed.", err("invalid_argument", "without a direction"), kind="navigation")
add("nav_adjust_turn_around", "Action: I should turn around to find the bed.", err("invalid_argument", "turns around"), kind="navigation")
add("nav_adjust_two", "Action: turn left, then turn right", err("invalid_argument", "two different view adjustments"), kind="navigation")
add("nav_adjust_with_point", "Action: I should turn left and go to (0.30, 0.82) to find the bed.",
    err("invalid_argument", "gives coordinates"), kind="navigation")
add("nav_adjust_conflicting", "Action: turn left\nAction: I should go to (0.30, 0.82) to find the bed.",
    err("invalid_argument", "two conflicting actions"), kind="navigation")

# ---------------------------------------------------------------- alignment
def answer(text, **kw):
    d = {"ok": True, "action": "answer", "answer": text}
    d.update(kw)
    return d


def points(ps, **kw):
    d = {"ok": True, "action": "points", "points": [list(p) for p in ps]}
    d.update(kw)
    return d


add("align_object_name", "couch", answer("couch"), kind="alignment")
add("align_object_brackets", "[couch]", answer("couch"), kind="alignment")
add("align_object_sentence", "The object is a coffee table.", answer("The object is a coffee table"), kind="alignment")
add("align_yes", "yes", answer("yes"), kind="alignment")
add("align_yes_cap", "Yes.", answer("yes"), kind="alignment")
add("align_no", "no", answer("no"), kind="alignment")
add("align_no_bracket", "[no]", answer("no"), kind="alignment")
add("align_yes_sentence", "Yes, a collision will occur because the mug is in the way.", answer("yes"), kind="alignment")
add("align_no_point", "No, (0.45, 0.97) is not navigable.", answer("no"), kind="alignment")
add("align_relation_sentence", "The plate is positioned to the lower left of the mug.",
    answer("The plate is positioned to the lower left of the mug"), kind="alignment")
add("align_relation_bold", "**The fork is positioned to the left of the plate.**", answer("The fork is positioned to the left of the plate"),
    kind="alignment")
add("align_detected_one", "Detected couch(s): [(0.06, 0.78)]", points([(0.06, 0.78)], answer="couch"), kind="alignment")
add("align_detected_many", "Detected chair(s): [(0.10, 0.20), (0.50, 0.60), (0.85, 0.62)]",
    points([(0.1, 0.2), (0.5, 0.6), (0.85, 0.62)], answer="chair"), kind="alignment")
add("align_detected_empty", "Detected lamp(s): []", points([], answer="lamp"), kind="alignment")
add("align_detected_two_words", "Detected dining table(s): [(0.40, 0.55)]", points([(0.4, 0.55)], answer="dining table"), kind="alignment")
add("align_point", "(0.57, 0.55)", points([(0.57, 0.55)]), kind="alignment")
add("align_point_period", "(0.80, 0.85).", points([(0.8, 0.85)]), kind="alignment")
add("align_point_sentence", "The navigable point is (0.80, 0.85).", points([(0.8, 0.85)]), kind="alignment")
add("align_point_answer_label", "Answer: (0.57, 0.55)", points([(0.57, 0.55)]), kind="alignment")
add("align_point_out_of_range", "(1.57, 0.55)", err("out_of_range", "1.57"), kind="alignment")
add("align_point_nan", "(NaN, 0.55)", err("invalid_argument", "NaN"), kind="alignment")
add("align_empty", "", err("invalid_argument", "empty"), kind="alignment")
add("align_list_bad", "Detected couch(s): [(0.06, 0.78), (0.5)]", err("invalid_argument", "one number"), kind="alignment")
add("molmo_with_plain", "Action: move (0.31, 0.62) to (0.55, 0.40)", err("invalid_argument", "parsed as molmo"), fmt="molmo")
add("align_list_full_width", "Detected couch(s): [（0.06，0.78）]", points([(0.06, 0.78)], answer="couch"), kind="alignment")
add("align_three_decimals", "(0.175, 0.262)", points([(0.175, 0.262)]), kind="alignment")
add("align_point_auto_qwen", "(570, 550)", points([(0.57, 0.55)]), fmt="auto", kind="alignment")
add("align_json_qwen_points", '[{"point_2d": [570, 550], "label": "notebook"}]', points([(0.57, 0.55)]), fmt="qwen1000", kind="alignment")

here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "answers.jsonl"), "w", encoding="utf-8") as f:
    for e in entries:
        f.write(json.dumps(e, ensure_ascii=False) + "\n")
print(len(entries), "entries")
