"""Scene specs: defaults, geometry helpers, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.sim.scene import (
    CATEGORIES,
    COLORS,
    SceneSpec,
    footprint,
    load_scene,
    object_box,
    save_scene,
)

NEEDED = ["chair", "table", "desk", "sofa", "coffee table", "cabinet", "whiteboard", "window", "door",
          "umbrella", "cup", "mug", "bottle", "laptop", "monitor", "book", "backpack", "potted plant", "tv",
          "trash can", "counter", "shelf"]


def test_category_table_covers_the_paper_spaces():
    for cat in NEEDED:
        info = CATEGORIES[cat]
        assert len(info.size) == 3 and all(s > 0 for s in info.size)
        assert all(c in COLORS for c in info.colors)
    assert set(CATEGORIES["chair"].styles) == {"office", "four-leg", "high"}


def test_defaults_are_filled_and_deterministic(room_dict):
    del room_dict["objects"][6]["color"]  # sofa
    a = SceneSpec.model_validate(room_dict)
    b = SceneSpec.model_validate(room_dict)
    sofa = a.object("sofa-1")
    assert sofa.size == CATEGORIES["sofa"].size and sofa.style == "three-seat"
    assert sofa.color in CATEGORIES["sofa"].colors and sofa.color == b.object("sofa-1").color
    assert a.object("chair-3").size == CATEGORIES["chair"].style_sizes["high"]


def test_objects_on_a_table_stand_on_its_top(room):
    c, size, _ = object_box(room, "cup-1")
    assert c[2] - size[2] / 2 == pytest.approx(0.75)
    c, size, _ = object_box(room, "table-1")
    assert c.tolist() == pytest.approx([3.5, 3.4, 0.375])


def test_windows_and_doors_snap_onto_their_wall(room):
    win = room.object("window-1")  # given at y = 0.0 on the south wall
    assert win.position == pytest.approx((3.5, 0.0))
    assert win.yaw == pytest.approx(math.pi / 2)  # faces into the room (+y)
    door = room.object("door-1")  # east wall, faces -x
    assert abs(math.cos(door.yaw) + 1) < 1e-6
    c, _, _ = object_box(room, "window-1")
    assert c[2] == pytest.approx(0.9 + 1.3 / 2)


def test_footprint_corners_follow_yaw(room):
    fp = footprint(room.object("chair-1"))  # 0.55 x 0.55 turned by 90°
    assert fp.min(0) == pytest.approx([3.0 - 0.275, 2.55 - 0.275], abs=1e-3)
    assert fp.max(0) == pytest.approx([3.0 + 0.275, 2.55 + 0.275], abs=1e-3)


def test_save_and_load_round_trip_keeps_unknown_fields(room_dict, tmp_path):
    room_dict["objects"][0]["facing"] = "nobody"
    room_dict["author"] = "test"
    path = save_scene(room_dict, tmp_path / "s.json")
    back = load_scene(path)
    assert back.to_dict() == SceneSpec.model_validate(room_dict).to_dict()
    assert back.to_dict()["author"] == "test" and back.to_dict()["objects"][0]["facing"] == "nobody"


@pytest.mark.parametrize("mutate, words", [
    (lambda d: d["objects"][0].update(style="hexagonal"), ["table-1", "style", "hexagonal"]),
    (lambda d: d["objects"][1].update(color="ultraviolet"), ["chair-1", "color", "ultraviolet"]),
    (lambda d: d["objects"][1].update(id="table-1"), ["table-1", "twice"]),
    (lambda d: d["objects"][4].update(on="cup-1"), ["cup-1", "on"]),
    (lambda d: d["objects"][4].update(position=[4.6, 3.4]), ["cup-1", "hangs off", "table-1"]),
    (lambda d: d["objects"][0].update(position=[float("nan"), 3.4]), ["table-1", "position"]),
    (lambda d: d["room"].update(polygon=[[0, 0], [1, 1]]), ["room.polygon", "3 corners"]),
    (lambda d: d["objects"][0].update(size=[1.8, 0.9, 3.5]), ["table-1", "ceiling"]),
    (lambda d: d["snapshot_points"][1].update(pose=[0.1, 3.2, 0]), ["p2", "wall"]),
    (lambda d: d["snapshot_points"][1].update(pose=[30, 3.2, 0]), ["p2", "outside"]),
    (lambda d: d["objects"][2].update(on="chair-1"), ["chair-2", "hangs off"]),
])
def test_validation_names_the_object_and_field(mutate, words, room_dict):
    mutate(room_dict)
    with pytest.raises(InputError) as e:
        SceneSpec.model_validate(room_dict)
    msg = str(e.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_concave_room_rejects_furniture_across_the_inner_corner():
    spec = {"room": {"polygon": [[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]},
            "objects": [{"id": "t", "category": "table", "position": [3.2, 3.2], "size": [1.0, 1.0, 0.75]}]}
    with pytest.raises(InputError, match="outside the room"):
        SceneSpec.model_validate(spec)
    spec["objects"][0]["position"] = [2.0, 2.0]
    SceneSpec.model_validate(spec)


def test_lookups_raise_not_found(room):
    with pytest.raises(NotFoundError):
        room.object("nope")
    with pytest.raises(NotFoundError):
        room.point("p9")
    with pytest.raises(NotFoundError):
        load_scene("/nonexistent/scene.json")


def test_cafeteria_scale_validation_is_fast():
    import time

    objs = []
    for i in range(12):
        for j in range(12):
            objs.append({"id": f"c{i}-{j}", "category": "chair", "position": [1 + i * 1.0, 1 + j * 1.0]})
    spec = {"room": {"polygon": [[0, 0], [14, 0], [14, 14], [0, 14]]}, "objects": objs}
    t = time.perf_counter()
    SceneSpec.model_validate(spec)
    assert time.perf_counter() - t < 2.0
    assert np.isfinite(t)


def test_things_may_stand_on_a_chair_seat():
    spec = {"room": {"polygon": [[0, 0], [5, 0], [5, 5], [0, 5]]},
            "objects": [{"id": "c", "category": "chair", "position": [2, 2], "style": "high"},
                        {"id": "b", "category": "backpack", "position": [2, 2], "on": "c", "size": [0.2, 0.3, 0.4]},
                        {"id": "c2", "category": "chair", "position": [3.5, 2]},
                        {"id": "b2", "category": "book", "position": [3.5, 2.0], "on": "c2"},
                        {"id": "b3", "category": "book", "position": [3.5, 2.05], "on": "c2"}]}
    with pytest.raises(InputError, match="'b2' overlaps object 'b3'"):
        SceneSpec.model_validate(spec)  # two things on one seat still may not overlap
    spec["objects"].pop()
    scene = SceneSpec.model_validate(spec)
    seat = object_box(scene, "b")[0][2] - 0.2
    assert seat == pytest.approx(0.755 * CATEGORIES["chair"].style_sizes["high"][2])


@pytest.mark.parametrize("style", ["three-seat", "armchair"])
def test_things_may_stand_on_a_sofa_seat_but_not_off_it(style):
    spec = {"room": {"polygon": [[0, 0], [5, 0], [5, 5], [0, 5]]},
            "objects": [{"id": "s", "category": "sofa", "style": style, "position": [2, 2]},
                        {"id": "b", "category": "backpack", "position": [2, 2.15], "on": "s"},
                        {"id": "u", "category": "book", "position": [2, 1.8], "on": "s"}]}
    scene = SceneSpec.model_validate(spec)
    sofa = scene.object("s")
    bottom = object_box(scene, "b")[0][2] - scene.object("b").size[2] / 2
    assert bottom == pytest.approx(0.51 * sofa.size[2])  # on the cushion, inside the sofa's box
    spec["objects"][1]["position"] = [2, 2 + sofa.size[1] / 2]
    with pytest.raises(InputError, match="'b': its footprint hangs off 's'"):
        SceneSpec.model_validate(spec)
