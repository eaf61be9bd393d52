#!/usr/bin/env python3
"""Writes the seed corpus fuzz/corpus/<target>/seed-* from the tests, docs and data/ (run from the
repository root: python3 fuzz/make_seeds.py). Inputs found by fuzzing are kept beside the seeds as
fuzz/corpus/<target>/found-*; this script never deletes them."""
import gzip
import json
import os
import struct

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "fuzz", "corpus")


def write(target, name, data):
    folder = os.path.join(OUT, target)
    os.makedirs(folder, exist_ok=True)
    if isinstance(data, str):
        data = data.encode("utf-8")
    with open(os.path.join(folder, "seed-" + name), "wb") as f:
        f.write(data)


# coord_text: byte 0 = options (bit 0 accept_full_width, bit 1 allow_empty_list); cases of
# tests/core/coord_text_test.cc.
for i, text in enumerate([
        "(0.81, 0.90)", "(0.5,0.5)", "  ( 0.1 , 0.2 )  ", "(.5, .25)", "(0, 1)", "(1.000, 0.125)",
        "(0.171, 0.265)", "\uff080.5\uff0c0.5\uff09", "(0.3,\u30000.4)",
        "[(0.12, 0.31), (0.31, 0.35)]", " [ (0.06, 0.78) ] ", "(1.2, 0.5)", "(0.5, 0.5) x"]):
    write("coord_text", "%02d" % i, b"\x01" + text.encode("utf-8"))
write("coord_text", "empty-list", b"\x03[]")
write("coord_text", "no-full-width", b"\x00\xef\xbc\x880.5\xef\xbc\x8c0.5\xef\xbc\x89")

# vlm_answer: byte 0 = bits 0-2 the format, bits 3-4 the kind (3: any), bits 5-6 the image size
# (fuzz/src/vlm_targets.cc); the answers of tests/vlm/corpus/answers.jsonl.
FORMATS = ["normalized", "qwen1000", "pixels", "molmo", "auto"]
KINDS = ["tabletop", "navigation", "alignment"]
SIZES = [None, [640, 480], [1280, 720], [1, 1]]
with open(os.path.join(ROOT, "tests", "vlm", "corpus", "answers.jsonl")) as f:
    for line in f:
        r = json.loads(line)
        if r.get("image_size") not in SIZES:
            continue
        head = (FORMATS.index(r["format"]) | KINDS.index(r["kind"]) << 3 |
                SIZES.index(r.get("image_size")) << 5)
        write("vlm_answer", r["name"], bytes([head]) + r["text"].encode("utf-8"))
        if r["name"].endswith("_0"):  # the same answer with the kind unknown
            write("vlm_answer", r["name"] + "-any-kind",
                  bytes([head | 3 << 3]) + r["text"].encode("utf-8"))

# scene_json / task_json: the task of docs/sim.md, with and without a reference layout.
SCENE = {
    "table": {"polygon": [[-0.7, -0.455], [0.7, -0.455], [0.7, 0.455], [-0.7, 0.455]],
              "height_m": 0.75},
    "objects": [
        {"id": "plate_1", "category": "plate", "shape": "cylinder", "size_m": [0.241, 0.241, 0.028],
         "pose": {"x": -0.5207, "y": 0.2605, "yaw_rad": 0.0}, "on": None},
        {"id": "bottle_1", "category": "bottle", "shape": "cylinder",
         "size_m": [0.071, 0.071, 0.206], "pose": {"x": 0.0037, "y": 0.2545, "yaw_rad": 0.0}, "on": None},
        {"id": "laptop_1", "category": "laptop", "shape": "box", "size_m": [0.312, 0.227, 0.022],
         "pose": {"x": 0.1722, "y": -0.1475, "yaw": -0.03}, "on": None}]}
STACKED = json.loads(json.dumps(SCENE))
STACKED["objects"].append(
    {"id": "apple_1", "category": "apple", "shape": "cylinder", "size_m": [0.08, 0.08, 0.08],
     "pose": {"x": -0.5207, "y": 0.2605, "yaw_rad": 0.0}, "on": "plate_1"})
write("scene_json", "docs-sim", json.dumps(SCENE, indent=1))
write("scene_json", "stacked", json.dumps(STACKED))
TASK = {"id": "L1-single_relation-4", "level": 1, "family": "single_relation", "seed": 4,
        "instruction": "Put the plate in front of the bottle.", "step_limit": 12, "scene": SCENE,
        "goal": {"any_of": [[
            {"relation": "in_front_of", "subjects": ["plate_1"], "reference": "bottle_1",
             "margin_m": 0.01},
            {"relation": "within_table", "subjects": []},
            {"relation": "no_overlap", "subjects": []}]]}}
write("task_json", "docs-sim", json.dumps(TASK, indent=1))
with_reference = dict(TASK, reference_layout=STACKED)
write("task_json", "reference-layout", json.dumps(with_reference))
outside = json.loads(json.dumps(TASK))
outside["goal"]["any_of"][0][0] = {"relation": "outside", "subjects": ["plate_1"],
                                   "reference": "bottle_1", "margin_m": 0.0}
write("task_json", "outside", json.dumps(outside))

# placement_json: the problem of docs/solvers.md.
PROBLEM = {
    "region": [[-0.6, -0.4], [0.6, -0.4], [0.6, 0.4], [-0.6, 0.4]], "clearance_m": 0.01,
    "objects": [
        {"id": "plate_1", "shape": "cylinder", "size_m": [0.26, 0.26],
         "current_pose": {"x": 0.3, "y": 0.1, "yaw_rad": 0.0},
         "candidate_pose": {"x": 0.0, "y": -0.1, "yaw_rad": 0.0}, "movable": True},
        {"id": "laptop_1", "shape": "box", "size_m": [0.34, 0.24],
         "current_pose": {"x": 0.1, "y": 0.0, "yaw_rad": 0.3}, "movable": False}],
    "constraints": [{"relation": "left_of", "subjects": ["plate_1"], "reference": "laptop_1",
                     "margin_m": 0.01}]}
write("placement_json", "docs-solvers", json.dumps(PROBLEM, indent=1))
minimal = {"region": PROBLEM["region"], "objects": [
    {"id": "cup", "shape": "cylinder", "size_m": [0.08, 0.08], "current_pose": {"x": 0, "y": 0}}]}
write("placement_json", "minimal", json.dumps(minimal))

# movingai_map / movingai_scenario: data/maps/movingai (small maps whole, scenarios' first lines).
MOVINGAI = os.path.join(ROOT, "data", "maps", "movingai")
for name in ["maze-32-32-4.map", "room-32-32-4.map"]:
    with open(os.path.join(MOVINGAI, name), "rb") as f:
        write("movingai_map", name, f.read())
write("movingai_map", "tiny.map", "type octile\nheight 2\nwidth 3\nmap\n.@G\nS.T\n")
for name in ["maze-32-32-4.scen", "den312d.scen"]:
    with open(os.path.join(MOVINGAI, name), "rb") as f:
        write("movingai_scenario", name, b"".join(f.readlines()[:8]))

# house_json: the smallest house of data/houses/procthor/tiny-val.jsonl.gz and the one-room house
# of tests/sim/house_test.cc (assets of the fuzz target's small database).
with gzip.open(os.path.join(ROOT, "data", "houses", "procthor", "tiny-val.jsonl.gz"), "rt") as f:
    houses = [line.strip() for line in f if line.strip()]
write("house_json", "procthor-smallest", min(houses, key=len))
ONE_ROOM = """{"rooms": [{"id": "room|1", "roomType": "Bedroom", "floorPolygon": [
  {"x": 0, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 3},
  {"x": 0, "y": 0, "z": 3}]}],
 "walls": [{"id": "wall|1|0|0|4|0", "roomId": "room|1", "polygon": [
  {"x": 0, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 0}, {"x": 0, "y": 2.5, "z": 0},
  {"x": 4, "y": 2.5, "z": 0}]}],
 "doors": [], "windows": [], "objects": [
  {"id": "1|0", "assetId": "Sofa_99", "position": {"x": 2, "y": 0.45, "z": 1},
   "rotation": {"x": 0, "y": 0, "z": 0},
   "children": [
     {"id": "1|0|0", "assetId": "Mug_1", "position": {"x": 2, "y": 0.95, "z": 1},
      "rotation": {"x": 0, "y": 180, "z": 0}}]},
  {"id": "ObjaChest|1|1", "assetId": "dcb7ad91d814485f", "objectType": "ObjaChest",
   "position": {"x": 1, "y": 0.3, "z": 2}, "rotation": {"x": 0, "y": 90, "z": 0}}],
 "metadata": {"agent": {"position": {"x": 1, "y": 0.9, "z": 1}, "rotation": {"x": 0, "y": 90, "z": 0}}}}"""
write("house_json", "one-room", ONE_ROOM)

# asset_database: a few types of data/houses/procthor/asset-database.json, whole entries.
with open(os.path.join(ROOT, "data", "houses", "procthor", "asset-database.json")) as f:
    database = json.load(f)
small = {t: database[t][:2] for t in ["Mug", "Sofa", "Fridge"] if t in database}
write("asset_database", "procthor-three-types", json.dumps(small))

# room_priors: vlm/data/room_priors.json cut to a few object types.
with open(os.path.join(ROOT, "vlm", "data", "room_priors.json")) as f:
    priors = json.load(f)
priors["objects"] = {k: priors["objects"][k] for k in list(priors["objects"])[:6]}
write("room_priors", "embedded-cut", json.dumps(priors, indent=1))

# replay_file: the records of tests/vlm/replay_test.cc.
write("replay_file", "mixed.jsonl",
      '{"episode_id": "a", "step": 0, "answer": "Action: done"}\n'
      '{"episode_id": "a", "step": 1, "answer": "Action: move (0.1, 0.2)"}\n'
      '{"episode_id": "a", "step": 2, "error": {"code": "unavailable", "message": "timeout"}}\n'
      '{"episode_id": "b", "step": 0, "kind": "navigation", "answer": '
      '"I should go to (300, 820) to find the bed.", "format": "qwen1000"}\n'
      '{"episode_id": "b", "step": 1, "kind": "alignment", "answer": "(1.5, 0.2)"}\n')
write("replay_file", "formats.jsonl",
      '{"episode_id": "ep-7", "step": 0, "format": "qwen1000", '
      '"answer": "Action: move (310, 620) to (550, 400)"}\n\n'
      '{"episode_id": "ep-7", "step": 1, "format": "pixels", "image_size": [640, 480], '
      '"answer": "Action: move (320, 240) to (480, 120)"}\n')

# cloud_pcd / cloud_ply: small clouds written by hand, in each encoding PCL reads.
PTS = [(0.1, 0.2, 0.9, 0xff0000, 1), (0.2, 0.2, 0.95, 0x00ff00, 1), (-0.1, 0.0, 1.0, 0x0000ff, 2),
       (float("nan"), float("nan"), float("nan"), 0, 0)]


def pcd_header(fields, sizes, types, counts, width, height, data):
    return ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS %s\nSIZE %s\n"
            "TYPE %s\nCOUNT %s\nWIDTH %d\nHEIGHT %d\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\n"
            "DATA %s\n" % (fields, sizes, types, counts, width, height, width * height, data))


ascii = pcd_header("x y z rgb label", "4 4 4 4 4", "F F F F U", "1 1 1 1 1", 4, 1, "ascii")
for x, y, z, rgb, label in PTS:
    rgbf = struct.unpack("<f", struct.pack("<I", rgb))[0]
    ascii += "%r %r %r %r %d\n" % (x, y, z, rgbf, label)
write("cloud_pcd", "ascii-xyzrgb-label.pcd", ascii.replace("nan", "nan"))
binary = pcd_header("x y z", "4 4 4", "F F F", "1 1 1", 2, 2, "binary").encode()
for x, y, z, _, _ in PTS:
    binary += struct.pack("<fff", x, y, z)
write("cloud_pcd", "binary-organized.pcd", binary)
mm = pcd_header("x y z", "8 8 8", "F F F", "1 1 1", 3, 1, "ascii")
mm += "100 200 900\n200 200 950\n-100 0 1000\n"
write("cloud_pcd", "ascii-double-mm.pcd", mm)

ply = ("ply\nformat ascii 1.0\ncomment hand-written\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
       "property uchar blue\nend_header\n0.1 0.2 0.9 255 0 0\n0.2 0.2 0.95 0 255 0\n"
       "-0.1 0 1 0 0 255\n")
write("cloud_ply", "ascii-xyzrgb.ply", ply)
plyb = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n").encode()
for x, y, z, _, _ in PTS[:3]:
    plyb += struct.pack("<fff", x, y, z)
plyb += struct.pack("<Biii", 3, 0, 1, 2)
write("cloud_ply", "binary-xyz-face.ply", plyb)

# studio_request: byte 0 = route (0 table/task, 1 solvers/example, 2 solvers/refine, 3 house/list,
# 4 house/episodes, 5 job control), then the body, as docs/studio.md shows them.
STUDIO = [
    (0, "task-generated", {"level": 2, "family": "put_on", "seed": 3}),
    (0, "task-file", {"path": "task.json"}),
    (0, "task-outside", {"path": "../../etc/passwd"}),
    (0, "task-bad-level", {"level": 9}),
    (0, "task-unknown-family", {"family": "juggling"}),
    (1, "example", {"seed": 3, "objects": 6}),
    (2, "refine", {"solver": "fast", "problem": {
        "region": [[-0.5, -0.3], [0.5, -0.3], [0.5, 0.3], [-0.5, 0.3]], "clearance_m": 0.01,
        "objects": [
            {"id": "a", "shape": "box", "size_m": [0.1, 0.1], "movable": True,
             "current_pose": {"x": 0.0, "y": 0.0, "yaw_rad": 0.0},
             "candidate_pose": {"x": 0.0, "y": 0.0, "yaw_rad": 0.0}},
            {"id": "b", "shape": "cylinder", "size_m": [0.08, 0.08], "movable": True,
             "current_pose": {"x": 0.3, "y": 0.0, "yaw_rad": 0.0},
             "candidate_pose": {"x": 0.02, "y": 0.0, "yaw_rad": 0.0}}],
        "constraints": [{"relation": "left_of", "subjects": ["a"], "reference": "b",
                         "margin_m": 0.02}]}}),
    (3, "house-list", {"path": "houses.jsonl.gz"}),
    (4, "house-episodes", {"path": "task.json", "index": 0, "count": 2, "seed": 1}),
    (5, "control", {"job": "j0123456789abcdef", "action": "goto", "point": [0.5, 0.5]}),
]
for route, name, body in STUDIO:
    write("studio_request", name, bytes([route]) + json.dumps(body).encode())
write("studio_request", "malformed", b"\x00{\"level\": 2,")
