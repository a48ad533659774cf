"""The five rooms of the fourth held-out corpus as object maps (objects.json dicts).

    from rooms4 import ROOMS; ROOMS["library"]()     # {"frame": "map", "snapshot_points": [...], ...}

Three are generated scenes (office seed 21, classroom seed 17, meeting-room-1 seed 13) turned into
map objects: ids without the dash (``chair-7`` -> ``chair7``), the ground-truth box, colour, and the
front (the scene's yaw) for chairs, sofas, monitors and tvs. Two are drawn by hand: a library
reading room and a home kitchen with a living room. The viewpoint is the first snapshot point.
"""

from __future__ import annotations

import math

from ambinav.sim.generate import generate_scene
from ambinav.sim.scene import as_scene, object_box

FRONTED = {"chair", "sofa", "monitor", "tv", "armchair", "office chair"}
SCENES = {"office21": ("office", 21), "classroom17": ("classroom", 17), "meeting13": ("meeting-room-1", 13)}


def _r(v, nd=4):
    return round(float(v), nd)


def from_scene(space: str, seed: int) -> dict:
    """A generated scene as an object map: every object, its box, colour and front."""
    scene = as_scene(generate_scene(space, seed))
    objects = []
    for o in scene.objects:
        center, size, yaw = object_box(scene, o.id)
        objects.append({
            "id": o.id.replace("-", ""), "category": o.category,
            "center": [_r(v) for v in center], "size": [_r(v) for v in size], "yaw": _r(yaw),
            "front": _r(yaw) if o.category in FRONTED else None, "color": o.color,
            "attributes": {"style": o.style} if o.style and o.style != "default" else {},
        })
    sp = scene.snapshot_points[0]
    return {"frame": "map", "snapshot_points": [{"id": sp.id, "pose": [_r(v) for v in sp.pose]}],
            "objects": objects}


def _hand(rows: list[tuple], pose: list[float]) -> dict:
    """Rows (id, category, x, y, base z, (sx, sy, sz), yaw in degrees, colour[, attributes]); a base
    given as an id stands the object on that object's top."""
    tops: dict[str, float] = {}
    objects = []
    for row in rows:
        oid, cat, x, y, base, size, yaw_deg, color = row[:8]
        attrs = row[8] if len(row) > 8 else {}
        z0 = tops[base] if isinstance(base, str) else float(base)
        tops[oid] = z0 + size[2]
        yaw = math.radians(yaw_deg)
        objects.append({
            "id": oid, "category": cat, "center": [x, y, _r(z0 + size[2] / 2)], "size": list(size),
            "yaw": _r(yaw), "front": _r(yaw) if cat in FRONTED else None, "color": color,
            "attributes": dict(attrs),
        })
    return {"frame": "map", "snapshot_points": [{"id": "p1", "pose": pose}], "objects": objects}


def library() -> dict:
    """A 10 x 8 m reading room. The robot stands near the south wall looking north (+y): the
    bookshelves line the far wall, two long reading tables fill the middle, armchairs by the
    west window, the librarian's desk by the door in the south-east."""
    chair = (0.5, 0.5, 0.9)
    rows = [
        ("door1", "door", 9.0, 0.04, 0, (0.08, 1.0, 2.1), 90, "wood"),
        ("clock1", "clock", 9.0, 0.05, 2.25, (0.05, 0.35, 0.35), 90, "black"),
        ("window1", "window", 0.05, 2.0, 0.9, (0.1, 1.5, 1.4), 0, "white"),
        ("window2", "window", 9.95, 5.5, 0.9, (0.1, 1.5, 1.4), 180, "white"),
        ("bookshelf1", "bookshelf", 1.5, 7.75, 0, (0.4, 1.8, 2.0), -90, "wood"),
        ("bookshelf2", "bookshelf", 3.6, 7.75, 0, (0.4, 1.8, 2.0), -90, "wood"),
        ("bookshelf3", "bookshelf", 6.4, 7.75, 0, (0.4, 1.8, 2.0), -90, "white"),
        ("bookshelf4", "bookshelf", 8.5, 7.75, 0, (0.4, 1.8, 1.2), -90, "black"),
        ("stool1", "stool", 6.4, 7.0, 0, (0.4, 0.4, 0.45), 0, "red"),
        # two long reading tables, long side along x
        ("table1", "table", 3.0, 4.5, 0, (2.4, 1.0, 0.75), 0, "wood"),
        ("table2", "table", 7.0, 4.5, 0, (2.4, 1.0, 0.75), 0, "wood"),
        # table1: three chairs on the north side, two on the south side, one at the west head
        ("chair1", "chair", 2.2, 5.35, 0, chair, -90, "green"),
        ("chair2", "chair", 3.0, 5.35, 0, chair, -90, "green"),
        ("chair3", "chair", 3.8, 5.35, 0, chair, -90, "red"),
        ("chair4", "chair", 2.2, 3.65, 0, chair, 90, "green"),
        ("chair5", "chair", 3.8, 3.65, 0, chair, 90, "green"),
        ("chair6", "chair", 1.4, 4.5, 0, chair, 0, "black"),
        # table2: two chairs on each long side
        ("chair7", "chair", 6.4, 5.35, 0, chair, -90, "red"),
        ("chair8", "chair", 7.6, 5.35, 0, chair, -90, "green"),
        ("chair9", "chair", 6.4, 3.65, 0, chair, 90, "green"),
        ("chair10", "chair", 7.6, 3.65, 0, chair, 90, "blue"),
        ("lamp1", "desk lamp", 2.0, 4.5, "table1", (0.2, 0.2, 0.45), 0, "green"),
        ("lamp2", "desk lamp", 8.0, 4.5, "table2", (0.2, 0.2, 0.45), 0, "brass"),
        ("book1", "book", 3.0, 4.3, "table1", (0.22, 0.16, 0.04), 10, "red"),
        ("book2", "book", 3.6, 4.7, "table1", (0.22, 0.16, 0.04), -20, "blue"),
        ("book3", "book", 6.5, 4.4, "table2", (0.22, 0.16, 0.04), 5, "green"),
        ("book4", "book", 8.05, 4.12, "table2", (0.22, 0.16, 0.04), 30, "yellow"),
        ("laptop1", "laptop", 7.2, 4.6, "table2", (0.25, 0.34, 0.02), 0, "silver"),
        ("backpack1", "backpack", 3.3, 4.5, 0, (0.22, 0.32, 0.45), 0, "black"),
        # reading corner by the west window
        ("armchair1", "armchair", 0.8, 1.5, 0, (0.8, 0.8, 1.0), 45, "brown"),
        ("armchair2", "armchair", 0.8, 2.8, 0, (0.8, 0.8, 1.0), -30, "blue"),
        ("sidetable1", "side table", 0.6, 2.15, 0, (0.4, 0.4, 0.55), 0, "white"),
        ("floorlamp1", "floor lamp", 0.35, 3.6, 0, (0.3, 0.3, 1.7), 0, "black"),
        ("backpack2", "backpack", 1.5, 1.0, 0, (0.22, 0.32, 0.45), 0, "red"),
        ("mug1", "mug", 0.6, 2.15, "sidetable1", (0.1, 0.08, 0.1), 0, "white"),
        # the librarian's desk by the door, its screen facing the room (north)
        ("desk1", "desk", 8.4, 1.8, 0, (0.8, 1.6, 0.75), 90, "white"),
        ("officechair1", "office chair", 8.4, 1.0, 0, (0.6, 0.6, 1.1), 90, "black"),
        ("monitor1", "monitor", 8.4, 1.75, "desk1", (0.2, 0.55, 0.4), -90, "black"),
        ("trashcan1", "trash can", 9.6, 1.2, 0, (0.3, 0.3, 0.5), 0, "gray"),
        ("sofa1", "sofa", 9.5, 3.5, 0, (0.9, 2.0, 0.85), 180, "green"),
        ("painting1", "painting", 9.97, 3.5, 1.3, (0.03, 1.2, 0.8), 180, "blue"),
        ("plant1", "potted plant", 0.4, 7.6, 0, (0.45, 0.45, 1.1), 0, "green"),
        ("plant2", "potted plant", 9.6, 7.6, 0, (0.35, 0.35, 0.6), 0, "green"),
    ]
    return _hand(rows, [5.0, 1.0, round(math.pi / 2, 4)])


def home() -> dict:
    """A 12 x 7 m open kitchen (west half) and living room (east half). The robot stands at the
    south wall in the middle looking north (+y): the kitchen is on its left, the sofa and tv on its
    right."""
    rows = [
        ("door1", "door", 6.0, 6.96, 0, (0.08, 1.0, 2.1), -90, "white"),
        ("window1", "window", 11.95, 5.2, 0.9, (0.1, 1.6, 1.3), 180, "white"),
        ("window2", "window", 2.5, 6.95, 1.0, (0.1, 1.4, 1.2), -90, "white"),
        # kitchen along the west wall
        ("fridge1", "fridge", 0.4, 6.2, 0, (0.7, 0.75, 1.85), 0, "silver"),
        ("counter1", "counter", 0.35, 4.2, 0, (0.65, 3.0, 0.9), 0, "white"),
        ("stove1", "stove", 0.35, 1.9, 0, (0.65, 0.75, 0.9), 0, "black"),
        ("kettle1", "kettle", 0.35, 5.1, "counter1", (0.2, 0.2, 0.25), 0, "red"),
        ("toaster1", "toaster", 0.35, 4.5, "counter1", (0.2, 0.3, 0.2), 0, "silver"),
        ("microwave1", "microwave", 0.35, 3.2, "counter1", (0.4, 0.5, 0.3), 0, "black"),
        ("pot1", "pot", 0.35, 1.75, "stove1", (0.3, 0.3, 0.2), 0, "silver"),
        ("trashcan1", "trash can", 1.0, 0.4, 0, (0.35, 0.35, 0.6), 0, "white"),
        # the island with three bar stools on its east side
        ("island1", "kitchen island", 2.2, 4.2, 0, (0.9, 2.0, 0.95), 0, "white"),
        ("stool1", "bar stool", 2.95, 3.5, 0, (0.4, 0.4, 0.75), 180, "black"),
        ("stool2", "bar stool", 2.95, 4.2, 0, (0.4, 0.4, 0.75), 180, "black"),
        ("stool3", "bar stool", 2.95, 4.9, 0, (0.4, 0.4, 0.75), 180, "white"),
        ("bowl1", "bowl", 2.2, 4.6, "island1", (0.3, 0.3, 0.12), 0, "blue"),
        # dining table, long side along y, four chairs and one at the north head
        ("table1", "dining table", 4.3, 3.4, 0, (0.9, 1.8, 0.75), 0, "wood"),
        ("chair1", "chair", 3.6, 2.9, 0, (0.45, 0.45, 0.95), 0, "wood"),
        ("chair2", "chair", 3.6, 3.9, 0, (0.45, 0.45, 0.95), 0, "wood"),
        ("chair3", "chair", 5.0, 2.9, 0, (0.45, 0.45, 0.95), 180, "white"),
        ("chair4", "chair", 5.0, 3.9, 0, (0.45, 0.45, 0.95), 180, "wood"),
        ("chair5", "chair", 4.3, 4.6, 0, (0.45, 0.45, 1.2), -90, "wood", {"style": "high back"}),
        ("basket1", "basket", 4.3, 3.0, 0, (0.35, 0.3, 0.3), 0, "brown"),
        ("mug1", "mug", 4.1, 3.0, "table1", (0.1, 0.08, 0.1), 0, "red"),
        ("mug2", "mug", 4.5, 3.8, "table1", (0.1, 0.08, 0.1), 0, "white"),
        ("vase1", "vase", 4.3, 3.4, "table1", (0.15, 0.15, 0.3), 0, "blue"),
        # living room: sofa facing the tv on the east wall, coffee table between
        ("tv1", "tv", 11.9, 3.2, 0.9, (0.1, 1.4, 0.8), 180, "black"),
        ("tvstand1", "tv stand", 11.75, 3.2, 0, (0.45, 1.6, 0.5), 180, "wood"),
        ("sofa1", "sofa", 8.2, 3.2, 0, (0.9, 2.2, 0.85), 0, "gray"),
        ("painting1", "painting", 7.7, 3.2, 1.5, (0.03, 1.2, 0.7), 0, "yellow"),
        ("coffeetable1", "coffee table", 9.9, 3.2, 0, (0.6, 1.2, 0.45), 0, "wood"),
        ("armchair1", "armchair", 10.0, 5.3, 0, (0.85, 0.85, 0.95), -90, "red"),
        ("armchair2", "armchair", 10.0, 1.1, 0, (0.85, 0.85, 0.95), 90, "blue"),
        ("cushion1", "cushion", 7.95, 2.6, "sofa1", (0.15, 0.4, 0.4), 0, "red"),
        ("cushion2", "cushion", 7.95, 3.8, "sofa1", (0.15, 0.4, 0.4), 0, "yellow"),
        ("cushion3", "cushion", 10.0, 5.4, "armchair1", (0.15, 0.4, 0.35), -90, "yellow"),
        ("remote1", "remote", 9.8, 3.0, "coffeetable1", (0.05, 0.18, 0.03), 0, "black"),
        ("mug3", "mug", 10.05, 3.5, "coffeetable1", (0.1, 0.08, 0.1), 0, "yellow"),
        ("dogbed1", "dog bed", 11.3, 0.6, 0, (0.8, 0.6, 0.2), 0, "brown"),
        ("floorlamp1", "floor lamp", 8.2, 4.7, 0, (0.35, 0.35, 1.6), 0, "white"),
        ("floorlamp2", "floor lamp", 11.6, 6.6, 0, (0.35, 0.35, 1.6), 0, "black"),
        ("bookshelf1", "bookshelf", 8.5, 6.8, 0, (0.35, 1.4, 1.9), -90, "white"),
        ("plant1", "potted plant", 7.2, 6.6, 0, (0.4, 0.4, 1.2), 0, "green"),
        ("plant2", "potted plant", 11.6, 0.4, 0, (0.4, 0.4, 0.7), 0, "green"),
    ]
    return _hand(rows, [6.0, 0.8, round(math.pi / 2, 4)])


ROOMS = {"office21": lambda: from_scene(*SCENES["office21"]),
         "classroom17": lambda: from_scene(*SCENES["classroom17"]),
         "meeting13": lambda: from_scene(*SCENES["meeting13"]),
         "library": library, "home": home}
