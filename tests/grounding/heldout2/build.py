"""Writes the second held-out corpus: maps/*.json and corpus.jsonl, expected sets by geometry.

    .venv/bin/python tests/grounding/heldout2/build.py

The maps are two generated scenes (seeds other than 0) turned into object maps and two
rooms drawn by hand (a library, a waiting room, a kitchen, a lab). Every expected candidate set comes from
the predicates of ``Geo`` below (distances, bearings from the viewpoint, heights, colours)
applied to the previous turn's set, never from a resolver; dialogues.py says in words what
each turn means.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np

from ambinav.mapping.objectmap import ObjectMap
from ambinav.sim.generate import generate_scene
from ambinav.sim.scene import as_scene, object_box

HERE = Path(__file__).resolve().parent
FRONTED = {"chair", "sofa", "armchair", "office chair", "bench"}


def scene_map(space: str, seed: int) -> dict:
    """objects.json dict of a generated scene: ids without dashes, true boxes, chairs' fronts."""
    spec = generate_scene(space, seed)
    scene = as_scene(spec)
    objects = []
    for o in spec["objects"]:
        center, size, yaw = object_box(scene, o["id"])
        objects.append({"id": o["id"].replace("-", ""), "category": o["category"],
                        "center": [round(float(v), 3) for v in center],
                        "size": [round(float(v), 3) for v in size], "yaw": round(float(yaw), 3),
                        "front": round(float(yaw), 3) if o["category"] in FRONTED else None,
                        "color": o.get("color")})
    return {"frame": "map", "snapshot_points": spec["snapshot_points"][:1], "objects": objects,
            "source": f"{space} seed {seed}"}


def _obj(oid, cat, x, y, size, color=None, *, z0=0.0, yaw=0.0, front=None, **attrs):
    return {"id": oid, "category": cat, "center": [x, y, round(z0 + size[2] / 2, 3)], "size": list(size),
            "yaw": yaw, "front": front, "color": color, "attributes": attrs}


def library() -> dict:
    """10 x 8 m reading room; the robot stands at the south wall looking north (+y)."""
    N, S, E, W = math.pi / 2, -math.pi / 2, 0.0, math.pi
    chair = (0.5, 0.5, 0.9)
    o = [
        _obj("door1", "door", 0.05, 1.5, (0.08, 1.0, 2.1), "wood", yaw=0.0),
        _obj("window1", "window", 9.95, 4.0, (0.1, 1.6, 1.4), "white", z0=0.9, yaw=W),
        _obj("window2", "window", 9.95, 6.5, (0.1, 1.6, 1.4), "white", z0=0.9, yaw=W),
        _obj("bookshelf1", "bookshelf", 1.5, 7.8, (1.6, 0.35, 2.0), "wood", yaw=S),
        _obj("bookshelf2", "bookshelf", 3.5, 7.8, (1.6, 0.35, 2.0), "wood", yaw=S),
        _obj("bookshelf3", "bookshelf", 5.5, 7.8, (1.6, 0.35, 1.1), "white", yaw=S),
        _obj("bookshelf4", "bookshelf", 7.5, 7.8, (1.6, 0.35, 2.0), "wood", yaw=S),
        _obj("table1", "table", 3.0, 4.0, (1.8, 0.9, 0.75), "brown"),
        _obj("table2", "table", 7.0, 4.0, (1.8, 0.9, 0.75), "white"),
        _obj("chair1", "chair", 3.0, 3.3, chair, "red", yaw=N, front=N),
        _obj("chair2", "chair", 3.0, 4.7, chair, "red", yaw=S, front=S),
        _obj("chair3", "chair", 7.0, 3.3, chair, "blue", yaw=N, front=N),
        _obj("chair4", "chair", 7.0, 4.7, chair, "blue", yaw=S, front=S),
        _obj("chair5", "chair", 8.2, 4.0, chair, "red", yaw=W, front=W),
        _obj("chair6", "chair", 8.5, 0.8, (0.45, 0.45, 1.15), "black", yaw=N, front=N),
        _obj("laptop1", "laptop", 3.3, 4.0, (0.34, 0.25, 0.02), "silver", z0=0.75),
        _obj("book1", "book", 6.6, 4.0, (0.22, 0.16, 0.04), "red", z0=0.75),
        _obj("lamp1", "lamp", 7.5, 4.1, (0.2, 0.2, 0.45), "green", z0=0.75),
        _obj("counter1", "counter", 8.5, 1.5, (1.6, 0.6, 1.05), "wood"),
        _obj("monitor1", "monitor", 8.3, 1.5, (0.5, 0.15, 0.4), "black", z0=1.05),
        _obj("armchair1", "armchair", 1.0, 5.8, (0.8, 0.8, 0.95), "green", yaw=E, front=E),
        _obj("armchair2", "armchair", 9.0, 6.5, (0.8, 0.8, 0.95), "yellow", yaw=W, front=W),
        _obj("floorlamp1", "floor lamp", 1.0, 7.0, (0.3, 0.3, 1.6), "black"),
        _obj("trashcan1", "trash can", 0.4, 0.5, (0.3, 0.3, 0.5), "gray"),
        _obj("trashcan2", "trash can", 9.6, 0.4, (0.3, 0.3, 0.5), "blue"),
        _obj("plant1", "potted plant", 9.6, 7.6, (0.4, 0.4, 1.1), "green"),
        _obj("plant2", "potted plant", 0.4, 4.0, (0.4, 0.4, 0.6), "green"),
    ]
    return {"frame": "map", "snapshot_points": [{"id": "p1", "pose": [5.0, 0.8, N]}], "objects": o,
            "source": "hand-made library"}


def waiting_room() -> dict:
    """7 x 6 m waiting room; the robot stands by the entrance (south) looking north (+y)."""
    N, S, E, W = math.pi / 2, -math.pi / 2, 0.0, math.pi
    chair = (0.5, 0.5, 0.85)
    o = [
        _obj("door1", "door", 3.5, 0.03, (1.0, 0.06, 2.1), "glass", yaw=N),
        _obj("door2", "door", 6.97, 5.0, (0.06, 0.9, 2.1), "white", yaw=W),
        _obj("window1", "window", 0.03, 3.0, (0.06, 1.8, 1.2), "white", z0=1.0, yaw=E),
        _obj("window2", "window", 3.0, 5.97, (1.5, 0.06, 1.2), "white", z0=1.0, yaw=S),
    ]
    for i, (y, c) in enumerate([(1.5, "blue"), (2.2, "blue"), (2.9, "orange"), (3.6, "blue")]):
        o.append(_obj(f"chair{i + 1}", "chair", 0.4, y, chair, c, yaw=E, front=E))
    for i, (x, c) in enumerate([(2.0, "gray"), (2.7, "gray"), (3.4, "gray"), (4.1, "black")]):
        o.append(_obj(f"chair{i + 5}", "chair", x, 5.6, chair, c, yaw=S, front=S))
    o += [
        _obj("sofa1", "sofa", 6.5, 2.5, (0.9, 2.0, 0.85), "brown", yaw=W, front=W),
        _obj("armchair1", "armchair", 5.3, 3.9, (0.8, 0.8, 0.95), "green", yaw=N, front=N),
        _obj("tv1", "tv", 5.3, 5.95, (1.2, 0.08, 0.7), "black", z0=1.3, yaw=S),
        _obj("coffeetable1", "coffee table", 2.0, 3.0, (1.0, 0.6, 0.45), "black"),
        _obj("cup1", "cup", 1.8, 3.0, (0.08, 0.08, 0.1), "white", z0=0.45),
        _obj("magazine1", "book", 2.2, 3.05, (0.3, 0.22, 0.02), "yellow", z0=0.45),
        _obj("sidetable1", "side table", 0.5, 5.5, (0.5, 0.5, 0.55), "wood"),
        _obj("lamp1", "lamp", 0.5, 5.5, (0.25, 0.25, 0.5), "white", z0=0.55),
        _obj("counter1", "counter", 5.6, 0.9, (1.6, 0.6, 1.05), "wood"),
        _obj("monitor1", "monitor", 5.4, 0.9, (0.5, 0.15, 0.4), "black", z0=1.05),
        _obj("watercooler1", "water cooler", 0.4, 0.4, (0.35, 0.35, 1.2), "white"),
        _obj("trashcan1", "trash can", 1.0, 0.3, (0.3, 0.3, 0.5), "gray"),
        _obj("trashcan2", "trash can", 6.6, 5.6, (0.3, 0.3, 0.5), "black"),
        _obj("plant1", "potted plant", 0.4, 4.4, (0.4, 0.4, 1.2), "green"),
        _obj("plant2", "potted plant", 6.6, 3.9, (0.35, 0.35, 0.5), "green"),
    ]
    return {"frame": "map", "snapshot_points": [{"id": "p1", "pose": [3.5, 0.8, N]}], "objects": o,
            "source": "hand-made waiting room"}


def kitchen() -> dict:
    """6 x 5 m kitchen; the robot stands at the south wall looking north at the counter."""
    N, S, E, W = math.pi / 2, -math.pi / 2, 0.0, math.pi
    chair = (0.45, 0.45, 0.9)
    o = [
        _obj("door1", "door", 5.97, 1.5, (0.06, 0.9, 2.1), "white", yaw=W),
        _obj("window1", "window", 0.02, 2.5, (0.06, 1.4, 1.1), "white", z0=1.0, yaw=E),
        _obj("counter1", "counter", 3.0, 4.7, (4.0, 0.6, 0.9), "wood"),
        _obj("shelf1", "shelf", 3.0, 4.85, (2.0, 0.3, 0.04), "white", z0=1.6),
        _obj("kettle1", "kettle", 1.5, 4.7, (0.2, 0.15, 0.25), "silver", z0=0.9),
        _obj("microwave1", "microwave", 4.5, 4.75, (0.5, 0.35, 0.3), "white", z0=0.9),
        _obj("mug1", "mug", 2.2, 4.6, (0.1, 0.08, 0.1), "red", z0=0.9),
        _obj("mug2", "mug", 2.6, 4.6, (0.1, 0.08, 0.1), "blue", z0=0.9),
        _obj("mug3", "mug", 3.0, 4.6, (0.1, 0.08, 0.1), "red", z0=0.9),
        _obj("cup1", "cup", 2.4, 4.85, (0.08, 0.08, 0.1), "white", z0=1.64),
        _obj("cup2", "cup", 4.0, 4.6, (0.08, 0.08, 0.1), "white", z0=0.9),
        _obj("bowl2", "bowl", 3.5, 4.6, (0.16, 0.16, 0.07), "white", z0=0.9),
        _obj("fridge1", "fridge", 5.6, 4.6, (0.7, 0.7, 1.8), "white"),
        _obj("table1", "table", 3.0, 2.5, (1.0, 1.0, 0.75), "white", shape="round"),
        _obj("rug1", "rug", 3.0, 2.5, (2.0, 2.0, 0.01), "gray"),
        _obj("bowl1", "bowl", 3.2, 2.4, (0.15, 0.15, 0.06), "blue", z0=0.01),
        _obj("bowl3", "bowl", 2.8, 2.6, (0.18, 0.18, 0.07), "green", z0=0.75),
        _obj("chair1", "chair", 2.3, 2.5, chair, "red", yaw=E, front=E),
        _obj("chair2", "chair", 3.7, 2.5, chair, "red", yaw=W, front=W),
        _obj("chair3", "chair", 3.0, 3.2, chair, "blue", yaw=S, front=S),
        _obj("chair4", "chair", 3.0, 1.8, chair, "blue", yaw=N, front=N),
        _obj("barstool1", "bar stool", 1.0, 3.9, (0.4, 0.4, 0.75), "black"),
        _obj("barstool2", "bar stool", 1.8, 3.9, (0.4, 0.4, 0.75), "black"),
        _obj("trashcan1", "trash can", 5.7, 3.8, (0.3, 0.3, 0.6), "green"),
        _obj("trashcan2", "trash can", 0.3, 0.3, (0.3, 0.3, 0.5), "gray"),
    ]
    return {"frame": "map", "snapshot_points": [{"id": "p1", "pose": [3.0, 0.6, N]}], "objects": o,
            "source": "hand-made kitchen"}


def lab() -> dict:
    """8 x 6 m lab with two long benches; the robot stands at the west end looking east (+x)."""
    N, S, E = math.pi / 2, -math.pi / 2, 0.0
    oc = (0.6, 0.6, 1.0)
    o = [
        _obj("door1", "door", 0.03, 5.0, (0.06, 0.9, 2.1), "white", yaw=E),
        _obj("window1", "window", 4.0, 0.03, (2.0, 0.06, 1.2), "white", z0=1.0, yaw=N),
        _obj("whiteboard1", "whiteboard", 4.0, 5.97, (2.0, 0.04, 1.1), "white", z0=0.9, yaw=S),
        _obj("bench1", "lab bench", 4.5, 4.5, (5.0, 0.8, 0.9), "gray"),
        _obj("bench2", "lab bench", 4.5, 1.5, (5.0, 0.8, 0.9), "gray"),
        _obj("microscope1", "microscope", 2.8, 4.5, (0.25, 0.35, 0.4), "black", z0=0.9),
        _obj("microscope2", "microscope", 4.5, 4.5, (0.25, 0.35, 0.4), "black", z0=0.9),
        _obj("microscope3", "microscope", 6.2, 4.5, (0.25, 0.35, 0.4), "white", z0=0.9),
        _obj("laptop2", "laptop", 3.6, 4.4, (0.34, 0.25, 0.02), "silver", z0=0.9),
        _obj("monitor1", "monitor", 3.0, 1.5, (0.55, 0.15, 0.4), "black", z0=0.9),
        _obj("monitor2", "monitor", 5.5, 1.5, (0.55, 0.15, 0.4), "black", z0=0.9),
        _obj("laptop1", "laptop", 4.2, 1.4, (0.34, 0.25, 0.02), "silver", z0=0.9),
        _obj("oc1", "office chair", 3.0, 3.6, oc, "black", yaw=N, front=N),
        _obj("oc2", "office chair", 4.5, 3.6, oc, "black", yaw=N, front=N),
        _obj("oc3", "office chair", 3.0, 2.4, oc, "gray", yaw=S, front=S),
        _obj("oc4", "office chair", 5.5, 2.4, oc, "gray", yaw=S, front=S),
        _obj("stool1", "stool", 6.2, 3.6, (0.4, 0.4, 0.65), "white"),
        _obj("fumehood1", "fume hood", 7.6, 3.0, (0.8, 1.5, 2.2), "white"),
        _obj("extinguisher1", "fire extinguisher", 7.8, 5.7, (0.2, 0.2, 0.6), "red"),
        _obj("extinguisher2", "fire extinguisher", 0.2, 0.3, (0.2, 0.2, 0.6), "red"),
        _obj("cabinet1", "cabinet", 2.0, 0.25, (1.2, 0.5, 0.9), "gray"),
        _obj("cabinet2", "cabinet", 6.0, 0.25, (1.2, 0.5, 0.9), "gray"),
    ]
    return {"frame": "map", "snapshot_points": [{"id": "p1", "pose": [1.0, 3.0, E]}], "objects": o,
            "source": "hand-made lab"}


MAPS = {
    "meeting1_s3": lambda: scene_map("meeting-room-1", 3),
    "office_s7": lambda: scene_map("office", 7),
    "library": library,
    "waiting": waiting_room,
    "kitchen": kitchen,
    "lab": lab,
}


class Geo:
    """Geometric predicates over one map, seen from its first snapshot point.

    Bearings are in the viewer's frame: ``side(o)`` > 0 is to the viewer's left, in metres.
    """

    def __init__(self, omap: ObjectMap):
        self.omap = omap
        self.o = omap.by_id
        vp = omap.viewpoint()
        self.vx, self.vy, self.vyaw = vp.x, vp.y, vp.yaw

    def cat(self, *cats: str) -> set[str]:
        return {o.id for o in self.omap.objects if o.category in cats}

    def xy(self, a: str) -> np.ndarray:
        return self.o[a].xy

    def d(self, a: str, b: str) -> float:
        """Distance between the footprints' centres (m)."""
        return float(np.linalg.norm(self.xy(a) - self.xy(b)))

    def gap(self, a: str, b: str) -> float:
        """Distance from a's centre to b's footprint rectangle (m)."""
        ob = self.o[b]
        rel = self.xy(a) - ob.xy
        c, s = math.cos(ob.yaw or 0.0), math.sin(ob.yaw or 0.0)
        local = np.array([c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]])
        half = ob.size[:2] / 2 if ob.size is not None else np.zeros(2)
        return float(np.linalg.norm(np.maximum(np.abs(local) - half, 0.0)))

    def side(self, a: str) -> float:
        dx, dy = self.xy(a) - (self.vx, self.vy)
        return -math.sin(self.vyaw) * dx + math.cos(self.vyaw) * dy

    def ahead(self, a: str) -> float:
        dx, dy = self.xy(a) - (self.vx, self.vy)
        return math.cos(self.vyaw) * dx + math.sin(self.vyaw) * dy

    def bearing(self, a: str) -> float:
        """Angle from the viewer's heading, counter-clockwise (left) positive."""
        return math.atan2(self.side(a), self.ahead(a))

    def me(self, a: str) -> float:
        return float(np.hypot(*(self.xy(a) - (self.vx, self.vy))))

    def top(self, a: str) -> float:
        return self.o[a].height

    def color(self, s: set[str], *colors: str) -> set[str]:
        return {a for a in s if self.o[a].color in colors}

    def where(self, s: set[str], pred) -> set[str]:
        return {a for a in s if pred(a)}

    def ranked(self, s: set[str], key) -> list[str]:
        vals = sorted((key(a), a) for a in s)
        for (v1, _), (v2, _) in zip(vals, vals[1:], strict=False):
            assert abs(v2 - v1) > 0.05, f"ranking too close to call: {vals}"
        return [a for _, a in vals]

    def least(self, s: set[str], key, n: int = 1) -> set[str]:
        """The n-th smallest by key; it must stand clear of its neighbours in the ranking."""
        vals = sorted((key(a), a) for a in s)
        i = n - 1
        for j in (i - 1, i + 1):
            if 0 <= j < len(vals):
                assert abs(vals[j][0] - vals[i][0]) > 0.05, f"ranking too close to call: {vals}"
        return {vals[i][1]}

    def most(self, s: set[str], key, n: int = 1) -> set[str]:
        return self.least(s, lambda a: -key(a), n)

    def near(self, s: set[str], anchor: str, r: float = 0.7) -> set[str]:
        """Those within r m of the anchor's footprint; nothing may sit in the grey zone r..2r."""
        out = {a for a in s if a != anchor and self.gap(a, anchor) <= r}
        grey = {a for a in s if a != anchor and r < self.gap(a, anchor) < 2 * r}
        assert not grey, f"near {anchor}: {sorted(grey)} neither clearly near nor far"
        return out

    def on(self, s: set[str], support: str) -> set[str]:
        sup = self.o[support]
        return {a for a in s if self.gap(a, support) < 0.01
                and abs(self.o[a].center[2] - self.o[a].size[2] / 2 - sup.height) < 0.05}

    def facing(self, s: set[str], target: str, tol_deg: float = 20.0) -> set[str]:
        out = set()
        for a in s:
            f = self.o[a].front
            dx, dy = self.xy(target) - self.xy(a)
            ang = abs((math.atan2(dy, dx) - f + math.pi) % (2 * math.pi) - math.pi)
            out |= {a} if ang < math.radians(tol_deg) else set()
        return out

    def between(self, s: set[str], a: str, b: str) -> set[str]:
        """Those whose centre projects inside segment a-b and lies within a third of its length of it."""
        pa, pb = self.xy(a), self.xy(b)
        ab = pb - pa
        L = float(np.linalg.norm(ab))
        out = set()
        for c in s - {a, b}:
            t = float(np.dot(self.xy(c) - pa, ab) / L**2)
            off = abs(float(np.cross(ab, self.xy(c) - pa)) / L)
            out |= {c} if 0.1 < t < 0.9 and off < L / 3 else set()
        return out


def build(out: Path = HERE) -> None:
    """Write out/maps/*.json and out/corpus.jsonl (the test rebuilds them to check they are current)."""
    from dialogues import DIALOGUES  # noqa: PLC0415  (the dialogues sit beside this script)

    (out / "maps").mkdir(parents=True, exist_ok=True)

    geos = {}
    for name, make in MAPS.items():
        (out / "maps" / f"{name}.json").write_text(json.dumps(make(), indent=1), encoding="utf-8")
        geos[name] = Geo(ObjectMap.load(out / "maps" / f"{name}.json"))
    lines, n_turns = [], 0
    for i, dlg in enumerate(DIALOGUES):
        g = geos[dlg["map"]]
        cur: set[str] | None = None
        turns = []
        for text, rule in dlg["turns"]:
            cur = set(rule(g, cur))
            assert cur, f"dialogue {i} ({text!r}) leaves nothing"
            turns.append({"text": text, "candidates": sorted(cur)})
        n_turns += len(turns)
        target = dlg.get("target") or (next(iter(cur)) if len(cur) == 1 else None)
        assert target and cur == {target}, f"dialogue {i} ends with {sorted(cur)}, target {target}"
        kinds = sorted({k for t, _ in dlg["turns"] for k in re.findall(r"\w+", dlg.get("tags", ""))})
        lines.append(json.dumps({"id": f"h2-{i + 1:03d}", "map": f"maps/{dlg['map']}.json",
                                 "type": dlg.get("type", "B"), "tags": kinds, "turns": turns,
                                 "target": target}))
    (out / "corpus.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"{len(lines)} dialogues, {n_turns} utterances over {len(MAPS)} maps")


if __name__ == "__main__":
    import sys

    sys.path.insert(0, str(HERE))
    build()
