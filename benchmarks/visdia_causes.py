"""The root causes of the VisDia-Sim misses, each as a minimal example that passes once it is fixed.

    .venv/bin/python benchmarks/visdia_causes.py [--json]

Each case is a hand-made object map (or a rendered scene) and a dialogue taken from a failed
VisDia-Sim item, cut down to what makes it fail. The class says where the cause lies:
(a) Level-1 (object missing, misplaced, merged, wrong colour or front), (b) the resolver
misreading a phrasing or a relation. (The generator's own mistakes (c) and the runner's id
mapping (d) are fixed in ambinav.bench and tested in tests/bench.)
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from ambinav.dialogue.session import DialogueSession
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint

VIEW = Pose2D(0.0, 0.0, 0.0)  # the speaker at the origin, looking along +x


def _map(objs: list[MapObject]) -> ObjectMap:
    return ObjectMap(objs, [SnapshotPoint("p1", VIEW)])


def _chair(i: int, x: float, y: float, top: float = 0.9, color: str = "brown", side: float = 0.55) -> MapObject:
    return MapObject(f"chair{i}", "chair", np.array([x, y, top / 2]), np.array([side, side, top]), 0.0,
                     color=color)


def _play(omap: ObjectMap, turns: list[str]) -> list[list[str]]:
    s = DialogueSession(omap, viewpoint=VIEW)
    return [sorted(s.turn(t).candidates) for t in turns]


def high_chairs() -> tuple[list[str], list[str]]:
    """meeting-room-2: three bar stools (top 1.05 m, seat 0.76 m) at a bar table among seven
    office chairs (top 0.90 m). 'A high chair' kept all ten while the resolver split a
    category only on a gap of 15 % of the largest value (0.15 m of 1.05 m is 14.3 %),
    although the ten tops form two tight groups 0.15 m apart."""
    objs = [_chair(i, 2.0 + 0.7 * i, -1.0, 0.9 + 0.01 * (i % 3)) for i in range(1, 8)]
    objs += [_chair(i, 2.0 + 0.7 * (i - 7), 1.0, 1.05, side=0.45) for i in range(8, 11)]
    got = _play(_map(objs), ["Please go to the chair.", "Hmm, I mean a high chair."])[-1]
    return got, ["chair10", "chair8", "chair9"]


def taller_than_the_others() -> tuple[list[str], list[str]]:
    """meeting-room-2: the same chairs; 'It should be taller than the others.' keeps all ten
    ("There is no other one to choose"): 'the others' is read as a correction ('another one'),
    not as the comparison class of 'taller'."""
    objs = [_chair(i, 2.0 + 0.7 * i, -1.0, 0.9 + 0.01 * (i % 3)) for i in range(1, 8)]
    objs += [_chair(i, 2.0 + 0.7 * (i - 7), 1.0, 1.05, side=0.45) for i in range(8, 11)]
    got = _play(_map(objs), ["Please go to the chair.", "It should be taller than the others."])[-1]
    return got, ["chair10", "chair8", "chair9"]


def furthest_to_the_right() -> tuple[list[str], list[str]]:
    """cafeteria: 'the chair furthest to the right' -> "I did not catch what 'furthest to'
    refers to" (read as 'furthest to <landmark>'); 'the rightmost chair' works."""
    objs = [_chair(1, 3.0, 1.5, color="green"), _chair(2, 3.0, -1.5, color="green"), _chair(3, 6.0, 4.0, color="red")]
    got = _play(_map(objs), ["Help me find a green chair.", "Sorry, the chair furthest to the right."])[-1]
    return got, ["chair2"]


def rectangular_table() -> tuple[list[str], list[str]]:
    """cafeteria: 'a rectangular table' -> "I did not understand: rectangular" (and so for
    'square' and 'round'). The map gives each table's footprint (size), which tells a 2.2 x
    0.85 m top from a 1.1 x 1.1 m one; round from square needs Level-1 to record the shape (a)."""
    objs = [MapObject(f"table{i}", "table", np.array([3.0, 2.0 * i - 3, 0.37]), np.array(s + [0.75]), 0.0)
            for i, s in enumerate([[2.2, 0.85], [1.1, 1.1], [1.1, 1.1], [2.1, 0.84]], start=1)]
    got = _play(_map(objs), ["Navigate to a rectangular table."])[-1]
    return got, ["table1", "table4"]


def closest_one_to() -> tuple[list[str], list[str]]:
    """cafeteria: after 'Please go to a black chair.', 'It should be the closest one to the
    blue trash can.' switches the request to the trash can ("Now looking for the trash can")."""
    objs = [_chair(1, 3.0, 1.0, color="black"), _chair(2, 6.0, -2.0, color="black"), _chair(3, 4.0, 3.0, color="red"),
            MapObject("trash_can1", "trash can", np.array([3.0, 2.0, 0.3]), np.array([0.4, 0.4, 0.6]), 0.0,
                      color="blue")]
    got = _play(_map(objs), ["Please go to a black chair.", "It should be the closest one to the blue trash can."])[-1]
    return got, ["chair1"]


def is_on_the_left_side_of() -> tuple[list[str], list[str]]:
    """cafeteria: 'The table I want is on the left side of the door.' (and 'It is on the left
    side of the door.') keeps every table ("None of the candidates is ..."), while 'It should
    be on the left side of the door.' and 'The table I want is to the left of the door.' pick
    the one on the left: 'is' + 'on the left side of' is misread."""
    objs = [MapObject(f"table{i}", "table", np.array([x, y, 0.37]), np.array([1.1, 1.1, 0.75]), 0.0)
            for i, (x, y) in enumerate([(-1.0, 8.0), (3.0, 8.0), (3.0, 4.0)], start=1)]
    objs.append(MapObject("door1", "door", np.array([0.5, 10.0, 1.0]), np.array([0.1, 0.9, 2.0]), -math.pi / 2,
                          front=-math.pi / 2))
    got = _play(_map(objs), ["Go to the table.", "The table I want is on the left side of the door."])[-1]
    return got, ["table1"]


def not_that_one() -> tuple[list[str], list[str]]:
    """Interactive meeting-room-2 / office: the robot names a wrong object, the user says 'No,
    not that one, the brown small chair on the right.'; the robot goes back to the one it named
    before, and the two alternate until the turns run out: 'not that one' does not rule out
    the objects the user has already turned down."""
    objs = [_chair(1, 3.0, 1.2, side=0.45), _chair(2, 3.0, -1.2, side=0.45), _chair(3, 3.0, -2.4, side=0.45),
            _chair(4, 3.0, 0.0), _chair(5, 4.0, 2.0)]
    s = DialogueSession(_map(objs), viewpoint=VIEW)
    s.turn("Please go to a chair.")
    named = [s.turn("The brown small one on the right.").candidates]
    for _ in range(2):
        named.append(s.turn("No, not that one, the brown small chair on the right.").candidates)
    turned_down = {c for picks in named[:-1] for c in picks}
    ok = "a chair not turned down before"
    seq = " then ".join("/".join(p) for p in named)
    return [ok if not set(named[-1]) & turned_down else f"a chair turned down again ({seq})"], [ok]


def black_laptop_screen() -> tuple[list[str], list[str]]:
    """office (Level-1 colour): black laptops and the black monitor are stored as 'blue' — the
    lit screen outvotes the black casing — so 'the black laptop furthest from the cabinet'
    falls back to the blue or gray ones and names a silver laptop. Rendered check: the
    colour Level-1 gives a black laptop whose screen faces the camera."""
    import tempfile
    from pathlib import Path

    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene

    scene = {"name": "laptop", "seed": 0, "room": {"polygon": [[-1, -2], [4, -2], [4, 2], [-1, 2]], "height": 2.6},
             "objects": [{"id": "table-1", "category": "table", "position": [1.6, 0.0], "yaw": 0.0,
                          "size": [0.8, 1.2, 0.75], "color": "white"},
                         {"id": "laptop-1", "category": "laptop", "position": [1.6, 0.0], "yaw": math.pi,
                          "color": "black", "on": "table-1"}],
             "snapshot_points": [{"id": "p1", "pose": [0.0, 0.0, 0.0]}]}
    with tempfile.TemporaryDirectory() as tmp:
        render_scene(scene, Path(tmp), width=320, height=240, omega=8)
        omap = build_object_map([load_sweep(Path(tmp) / "p1")], "sim", "sim")
    return [o.color or "-" for o in omap.objects if o.category == "laptop"], ["black"]


CASES = {"high_chairs": ("b", high_chairs), "taller_than_the_others": ("b", taller_than_the_others), "furthest_to_the_right": ("b", furthest_to_the_right),
         "rectangular_table": ("b", rectangular_table), "closest_one_to": ("b", closest_one_to),
         "is_on_the_left_side_of": ("b", is_on_the_left_side_of),
         "not_that_one": ("b", not_that_one), "black_laptop_screen": ("a", black_laptop_screen)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--only", default=None, help="comma-separated case names")
    args = ap.parse_args(argv)
    rows = []
    for name, (cls, fn) in CASES.items():
        if args.only and name not in args.only.split(","):
            continue
        got, want = fn()
        rows.append({"case": name, "class": cls, "ok": got == want, "got": got, "want": want,
                     "why": " ".join(fn.__doc__.split())})
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        for r in rows:
            print(f"({r['class']}) {r['case']:24s} {'fixed' if r['ok'] else 'FAILS'}  got {r['got']} want {r['want']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
