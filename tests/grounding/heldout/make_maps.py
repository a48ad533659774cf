"""Object maps of the held-out corpus: five generated spaces and two rooms of our own.

    .venv/bin/python tests/grounding/heldout/make_maps.py     # rewrites tests/grounding/heldout/maps/

Generated spaces are converted from their ground-truth scene spec (no Level-1 noise): ids lose
their dashes (``chair-7`` -> ``chair7``), ``front`` is the scene yaw for objects that face
somewhere (a chair's seat opening, a whiteboard's writing side), the viewpoint is the
scene's first snapshot point. The kitchen and the lab are written by hand below.
The maps are stored, not rebuilt by the tests: after the generator changes, a rerun can move
or renumber objects, and dialogues.py must then be rerun and its dialogues re-read.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from ambinav.sim.generate import generate_scene
from ambinav.sim.scene import as_scene, object_box

HERE = Path(__file__).parent
MAPS = HERE / "maps"
SPACES = {"meeting-room-1": 0, "office": 0, "meeting-room-2": 0, "classroom": 0, "cafeteria": 0}
# Categories whose scene yaw is a real front (DESIGN: size x axis = front).
FACING = {"chair", "sofa", "whiteboard", "window", "door", "tv", "monitor", "cabinet", "shelf",
          "counter", "laptop"}


def map_id(scene_id: str) -> str:
    return scene_id.replace("-", "")


def scene_map(space: str, seed: int) -> dict:
    spec = generate_scene(space, seed)
    scene = as_scene(spec)
    objects = []
    for o in scene.objects:
        center, size, yaw = object_box(scene, o.id)
        objects.append({
            "id": map_id(o.id), "category": o.category,
            "center": [round(float(v), 3) for v in center], "size": [round(float(v), 3) for v in size],
            "yaw": round(float(yaw), 4), "front": round(float(yaw), 4) if o.category in FACING else None,
            "color": o.color, "attributes": {"style": o.style} if o.style not in (None, "default") else {},
            "scene_id": o.id,  # for reading the corpus only; resolvers must never use it
        })
    return {"frame": "map", "source": f"generate_scene({space!r}, seed={seed})",
            "snapshot_points": [{"id": spec["snapshot_points"][0]["id"],
                                 "pose": spec["snapshot_points"][0]["pose"]}],
            "objects": objects}


def _obj(oid, cat, x, y, z0, size, yaw=0.0, color=None, front=None, **attrs):
    """A hand-made object: footprint centre (x, y), bottom height z0, size (sx, sy, sz)."""
    return {"id": oid, "category": cat, "center": [x, y, round(z0 + size[2] / 2, 3)],
            "size": list(size), "yaw": yaw, "front": front, "color": color, "attributes": attrs}


PI = math.pi
HALF = PI / 2


def kitchen() -> dict:
    """A 6 x 5 m kitchen: counter along the north wall, a dining table with four chairs,
    a bar counter with stools, a fridge, a sofa corner. Robot at the south door looking north."""
    o = [
        _obj("door1", "door", 3.0, 0.04, 0.0, (0.08, 1.0, 2.1), HALF, "white", HALF),
        _obj("window1", "window", 0.04, 3.0, 0.9, (0.1, 1.4, 1.3), 0.0, "white", 0.0),
        _obj("window2", "window", 5.96, 3.5, 0.9, (0.1, 1.2, 1.3), PI, "white", PI),
        _obj("counter1", "counter", 3.0, 4.65, 0.0, (0.7, 3.0, 0.92), -HALF, "white", -HALF),
        _obj("fridge1", "refrigerator", 5.5, 4.6, 0.0, (0.7, 0.7, 1.85), -HALF, "silver", -HALF),
        _obj("sink1", "sink", 2.2, 4.7, 0.92, (0.5, 0.6, 0.2), -HALF, "silver"),
        _obj("microwave1", "microwave", 4.1, 4.75, 0.92, (0.4, 0.5, 0.3), -HALF, "black", -HALF),
        _obj("kettle1", "kettle", 3.3, 4.7, 0.92, (0.2, 0.2, 0.25), 0.0, "red"),
        _obj("mug1", "mug", 2.8, 4.55, 0.92, (0.1, 0.08, 0.1), 0.0, "blue"),
        _obj("mug2", "mug", 3.6, 4.6, 0.92, (0.1, 0.08, 0.1), 0.0, "white"),
        # dining table in the west half with four chairs, two on each long side
        _obj("table1", "table", 1.6, 2.4, 0.0, (1.4, 0.8, 0.75), 0.0, "wood"),
        _obj("chair1", "chair", 1.25, 1.7, 0.0, (0.45, 0.45, 0.9), HALF, "red", HALF),
        _obj("chair2", "chair", 1.95, 1.7, 0.0, (0.45, 0.45, 0.9), HALF, "black", HALF),
        _obj("chair3", "chair", 1.25, 3.1, 0.0, (0.45, 0.45, 0.9), -HALF, "black", -HALF),
        _obj("chair4", "chair", 1.95, 3.1, 0.0, (0.45, 0.45, 0.9), -HALF, "white", -HALF),
        _obj("bowl1", "bowl", 1.3, 2.4, 0.75, (0.2, 0.2, 0.08), 0.0, "green"),
        _obj("cup1", "cup", 1.9, 2.5, 0.75, (0.08, 0.08, 0.1), 0.0, "red"),
        _obj("cup2", "cup", 1.6, 2.2, 0.75, (0.08, 0.08, 0.1), 0.0, "white"),
        # bar counter (island) in the east half, three high stools on its south side
        _obj("island1", "kitchen island", 4.2, 2.8, 0.0, (1.8, 0.7, 0.95), 0.0, "gray"),
        _obj("stool1", "bar stool", 3.6, 2.15, 0.0, (0.4, 0.4, 0.78), HALF, "black", HALF),
        _obj("stool2", "bar stool", 4.2, 2.15, 0.0, (0.4, 0.4, 0.78), HALF, "black", HALF),
        _obj("stool3", "bar stool", 4.8, 2.15, 0.0, (0.4, 0.4, 0.78), HALF, "yellow", HALF),
        _obj("bottle1", "bottle", 4.6, 2.85, 0.95, (0.07, 0.07, 0.28), 0.0, "green"),
        # seating corner, south-east
        _obj("sofa1", "sofa", 5.45, 1.0, 0.0, (0.9, 1.8, 0.85), PI, "blue", PI),
        _obj("armchair1", "armchair", 4.2, 0.55, 0.0, (0.8, 0.8, 0.85), HALF, "brown", HALF),
        _obj("plant1", "potted plant", 0.35, 0.4, 0.0, (0.4, 0.4, 1.1), 0.0, "green"),
        _obj("trashcan1", "trash can", 0.35, 4.65, 0.0, (0.35, 0.35, 0.6), 0.0, "gray"),
    ]
    return {"frame": "map", "source": "hand-made kitchen",
            "snapshot_points": [{"id": "p1", "pose": [3.0, 0.9, HALF]}], "objects": o}


def lab() -> dict:
    """A 9 x 6 m lab: two long benches running east-west with stools and monitors, a fume hood,
    shelves on the west wall. Robot in the east aisle looking west."""
    o = [
        _obj("door1", "door", 8.96, 1.0, 0.0, (0.08, 1.0, 2.1), PI, "gray", PI),
        _obj("window1", "window", 4.5, 5.96, 0.9, (0.1, 2.0, 1.2), -HALF, "white", -HALF),
        _obj("whiteboard1", "whiteboard", 4.5, 0.04, 0.85, (0.05, 1.8, 1.2), HALF, "white", HALF),
        _obj("hood1", "fume hood", 0.45, 4.8, 0.0, (0.8, 1.5, 2.2), 0.0, "white", 0.0),
        _obj("shelf1", "shelf", 0.25, 1.5, 0.0, (0.4, 1.0, 2.0), 0.0, "gray", 0.0),
        _obj("shelf2", "shelf", 0.25, 2.8, 0.0, (0.4, 1.0, 1.0), 0.0, "wood", 0.0),
        # north bench y = 4.0, south bench y = 2.0; both from x = 2.5 to 6.5
        _obj("bench1", "workbench", 4.5, 4.0, 0.0, (4.0, 0.8, 0.9), 0.0, "white"),
        _obj("bench2", "workbench", 4.5, 2.0, 0.0, (4.0, 0.8, 0.9), 0.0, "dark wood"),
        # monitors on the north bench, facing south
        _obj("monitor1", "monitor", 3.2, 4.2, 0.9, (0.2, 0.56, 0.45), -HALF, "black", -HALF),
        _obj("monitor2", "monitor", 4.5, 4.2, 0.9, (0.2, 0.56, 0.45), -HALF, "black", -HALF),
        _obj("monitor3", "monitor", 5.8, 4.2, 0.9, (0.2, 0.56, 0.6), -HALF, "silver", -HALF),
        _obj("microscope1", "microscope", 3.6, 2.0, 0.9, (0.3, 0.25, 0.4), 0.0, "white"),
        _obj("laptop1", "laptop", 5.4, 2.0, 0.9, (0.25, 0.34, 0.02), -HALF, "silver", -HALF),
        _obj("box1", "box", 2.9, 1.95, 0.9, (0.4, 0.3, 0.25), 0.0, "brown"),
        _obj("box2", "box", 4.5, 4.75, 0.0, (0.8, 0.5, 0.5), 0.0, "brown"),  # on the floor behind bench1
        _obj("box3", "box", 4.5, 2.0, 0.0, (0.5, 0.4, 0.35), 0.0, "blue"),  # under bench2
        # stools: three south of the north bench (between the benches), two south of bench2
        _obj("stool1", "stool", 3.2, 3.35, 0.0, (0.4, 0.4, 0.65), HALF, "black", HALF),
        _obj("stool2", "stool", 4.5, 3.35, 0.0, (0.4, 0.4, 0.65), HALF, "black", HALF),
        _obj("stool3", "stool", 5.8, 3.35, 0.0, (0.4, 0.4, 0.65), HALF, "orange", HALF),
        _obj("stool4", "stool", 3.6, 1.35, 0.0, (0.4, 0.4, 0.65), HALF, "black", HALF),
        _obj("stool5", "stool", 5.4, 1.35, 0.0, (0.4, 0.4, 0.65), HALF, "orange", HALF),
        _obj("chair1", "office chair", 7.6, 4.9, 0.0, (0.6, 0.6, 1.1), PI, "black", PI),
        _obj("desk1", "desk", 8.5, 4.9, 0.0, (0.7, 1.4, 0.75), PI, "gray"),
        _obj("computer1", "computer", 8.6, 5.4, 0.75, (0.4, 0.2, 0.45), PI, "black", PI),
        _obj("printer1", "printer", 8.6, 3.4, 0.0, (0.5, 0.45, 0.4), PI, "white", PI),
        _obj("trashcan1", "trash can", 8.6, 0.35, 0.0, (0.35, 0.35, 0.55), 0.0, "black"),
        _obj("trashcan2", "trash can", 1.6, 0.35, 0.0, (0.35, 0.35, 0.55), 0.0, "blue"),
        _obj("extinguisher1", "fire extinguisher", 8.9, 2.0, 0.4, (0.15, 0.15, 0.5), PI, "red"),
    ]
    return {"frame": "map", "source": "hand-made lab",
            "snapshot_points": [{"id": "p1", "pose": [7.6, 3.0, PI]}], "objects": o}


def main() -> None:
    MAPS.mkdir(exist_ok=True)
    maps = {space: scene_map(space, seed) for space, seed in SPACES.items()}
    maps.update({"kitchen": kitchen(), "lab": lab()})
    for name, m in maps.items():
        (MAPS / f"{name}.json").write_text(json.dumps(m, indent=1), encoding="utf-8")
        print(f"{name}: {len(m['objects'])} objects")


if __name__ == "__main__":
    main()
