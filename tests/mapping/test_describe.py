import math

import numpy as np
import pytest

from ambinav.mapping.colornames import BASIC, color_name, name_pixels, words
from ambinav.mapping.facing import FRONT_FROM
from ambinav.mapping.level1 import build_object_map, map_detections, perceive
from ambinav.sim.scene import object_box


@pytest.fixture(scope="module")
def room_map(rendered_room):
    scene, sweeps = rendered_room
    return scene, build_object_map(sweeps)


def test_rendered_room_objects_placed_with_colours_and_fronts(room_map):
    scene, omap = room_map
    truth = {o.id: o for o in scene.objects}
    assert sorted(o.extra["scene_id"] for o in omap.objects) == sorted(truth)
    err = [np.hypot(*(o.xy - object_box(scene, o.extra["scene_id"])[0][:2])) for o in omap.objects]
    assert np.mean(err) < 0.10
    named = [(o.color, BASIC[truth[o.extra["scene_id"]].color]) for o in omap.objects
             if truth[o.extra["scene_id"]].color]
    assert sum(a == b for a, b in named) >= 0.8 * len(named)
    faced = [o for o in omap.objects if o.category in FRONT_FROM]
    assert {o.category for o in faced} == {"chair", "sofa", "cabinet", "whiteboard"}
    within = [abs(math.remainder(o.front - truth[o.extra["scene_id"]].yaw, 2 * math.pi)) <= math.pi / 4
              for o in faced if o.front is not None]
    assert len(within) == len(faced) and sum(within) >= 0.8 * len(faced)
    assert all(o.front is None for o in omap.objects if o.category == "table")


def test_a_front_turns_the_box_so_its_own_x_axis_is_the_front(room_map):
    _, omap = room_map
    board = next(o for o in omap.objects if o.category == "whiteboard")
    assert board.size[0] < 0.15 < board.size[1]  # thin along its front, as in scene specs
    assert board.yaw == board.front
    assert abs(math.remainder(board.front - (-math.pi / 2), 2 * math.pi)) < math.radians(10)  # off the wall


def test_small_desks_are_sized_from_their_points_not_the_table_prior(room_map):
    _, omap = room_map
    desks = [o for o in omap.objects if o.category == "table"]
    assert len(desks) == 3
    for d in desks:
        assert max(d.size[:2]) < 0.8 and min(d.size[:2]) < 0.6  # the prior is 1.6 x 0.8


def test_describe_false_leaves_colour_and_front_unset(rendered_room):
    _, sweeps = rendered_room
    omap = map_detections(sweeps, perceive(sweeps)[0], describe=False)
    assert all(o.color is None and o.front is None for o in omap.objects)


@pytest.mark.parametrize("rgb, word", [((190, 30, 30), "red"), ((35, 75, 190), "blue"), ((40, 140, 50), "green"),
                                       ((240, 240, 235), "white"), ((20, 20, 22), "black"),
                                       ((128, 128, 130), "gray"), ((170, 120, 75), "brown"),
                                       ((235, 200, 40), "yellow"), ((235, 115, 20), "orange")])
def test_pixels_are_named_in_basic_colour_words(rgb, word):
    assert words()[int(name_pixels(np.array([rgb], np.uint8))[0])] == word
    assert color_name(np.tile(np.array(rgb, np.uint8), (40, 1))) == word


def test_too_few_or_too_mixed_pixels_get_no_colour():
    assert color_name(np.zeros((3, 3), np.uint8)) is None
    mixed = np.array([(190, 30, 30), (35, 75, 190), (40, 140, 50), (240, 240, 235)] * 10, np.uint8)
    assert color_name(mixed) is None  # each word names a quarter, less than MIN_SHARE
    assert color_name(np.zeros((0, 3), np.uint8)) is None


@pytest.mark.parametrize("yaw", [math.pi, math.pi / 2])
def test_a_display_is_named_by_its_casing_not_its_picture(tmp_path, yaw):
    # a black laptop and monitor with their lit (blue) screens turned to the camera, or aside
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene

    def device(i, cat, y, color):
        return {"id": f"{cat}-{i}", "category": cat, "position": [1.6, y], "yaw": yaw, "color": color, "on": "table-1"}

    scene = {"name": "displays", "seed": 0, "room": {"polygon": [[-1, -2], [4, -2], [4, 2], [-1, 2]], "height": 2.6},
             "objects": [{"id": "table-1", "category": "table", "position": [1.6, 0.0], "yaw": 0.0,
                          "size": [0.8, 1.2, 0.75], "color": "white"},
                         device(1, "laptop", -0.3, "black"), device(1, "monitor", 0.3, "black")],
             "snapshot_points": [{"id": "p1", "pose": [0.0, 0.0, 0.0]}]}
    render_scene(scene, tmp_path, width=320, height=240, omega=8)
    omap = build_object_map([load_sweep(tmp_path / "p1")])
    assert {o.category: o.color for o in omap.objects} == {"laptop": "black", "monitor": "black", "table": "white"}


def test_a_monitor_seen_from_behind_faces_away_from_the_camera(tmp_path):
    # two monitors on a desk, one turned to the camera and one turned away (its back in view):
    # the picture inside the rim shows only from the front, so the front is not "towards the viewer"
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene

    def monitor(i, y, yaw):
        return {"id": f"monitor-{i}", "category": "monitor", "position": [1.7, y], "yaw": yaw, "color": "black",
                "on": "table-1"}

    scene = {"name": "monitors", "seed": 0, "room": {"polygon": [[-1, -2], [4, -2], [4, 2], [-1, 2]], "height": 2.6},
             "objects": [{"id": "table-1", "category": "table", "position": [1.7, 0.0], "yaw": 0.0,
                          "size": [0.8, 1.6, 0.75], "color": "white"},
                         monitor(1, -0.4, math.pi), monitor(2, 0.4, 0.2)],
             "snapshot_points": [{"id": "p1", "pose": [0.0, 0.0, 0.0]}]}
    render_scene(scene, tmp_path, width=320, height=240, omega=8)
    omap = build_object_map([load_sweep(tmp_path / "p1")])
    yaw = {o["id"]: o["yaw"] for o in scene["objects"]}
    got = {o.extra["scene_id"]: o.front for o in omap.objects if o.category == "monitor"}
    assert set(got) == {"monitor-1", "monitor-2"}
    for sid, front in got.items():
        assert front is not None and abs(math.remainder(front - yaw[sid], 2 * math.pi)) < math.pi / 4, sid
