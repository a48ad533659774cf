"""``sim render`` at 320x240 then ``ambinav map`` through the command line, on a frozen
meeting-room-1 scene (tests/mapping/data): colours and fronts are named, the long table is
placed, the sofa against the wall faces the room."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from ambinav.cli import main
from ambinav.mapping.colornames import NO_COLOR
from ambinav.mapping.error import level1_error, load_truth
from ambinav.mapping.objectmap import ObjectMap

SCENE = Path(__file__).parent / "data" / "meeting_room_1.json"


def _run(argv) -> None:
    try:
        main(argv)
    except SystemExit as e:
        assert e.code in (0, None), argv


@pytest.fixture(scope="module")
def lowres_map(tmp_path_factory):
    root = tmp_path_factory.mktemp("mr1-320")
    _run(["sim", "render", str(SCENE), "--out", str(root / "render"), "--width", "320", "--height", "240"])
    _run(["map", str(root / "render"), "--out", str(root / "map")])
    return ObjectMap.load(root / "map" / "objects.json"), json.loads((root / "map" / "objects.json").read_text())


def test_map_command_names_colours_and_fronts(lowres_map):
    omap, raw = lowres_map
    coloured = [o for o in raw["objects"] if o["category"] not in NO_COLOR]
    named = [o for o in coloured if o.get("color")]
    assert len(named) >= 0.8 * len(coloured)
    assert any(o["category"] == "chair" and o["color"] == "red" for o in raw["objects"])
    chairs = [o for o in raw["objects"] if o["category"] == "chair"]
    assert sum(o.get("front") is not None for o in chairs) >= 0.8 * len(chairs)


def test_long_table_at_320x240(lowres_map):
    omap, _ = lowres_map
    res = level1_error(omap, load_truth(SCENE))
    assert res["by_category"]["table"]["max"] < 0.3  # was 0.67 m: the far half of the top was cut off
    assert res["mean"] < 0.08


def test_sofa_against_the_wall_faces_the_room_at_320x240(lowres_map):
    omap, _ = lowres_map
    scene = json.loads(SCENE.read_text())
    sofa_yaw = next(o["yaw"] for o in scene["objects"] if o["category"] == "sofa")
    sofa = next(o for o in omap.objects if o.category == "sofa")
    assert sofa.front is not None and abs(math.remainder(sofa.front - sofa_yaw, 2 * math.pi)) < math.pi / 4


@pytest.fixture(scope="module")
def map_160(tmp_path_factory):
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene

    (p1,) = render_scene(SCENE, tmp_path_factory.mktemp("mr1-160"), width=160, height=120, noise=False)
    return build_object_map([load_sweep(p1)])


def test_long_table_cut_in_every_view_keeps_its_length_at_160x120(map_160):
    table = next(o for o in json.loads(SCENE.read_text())["objects"] if o["category"] == "table")
    fused = [o for o in map_160.objects if o.extra.get("scene_id") == table["id"]]
    longest = max(float(max(o.size[:2])) for o in fused)
    assert abs(longest - max(table["size"][:2])) < 0.2  # was 2.67 m of 2.95: a mean of lower bounds


def test_no_object_is_mapped_twice_at_160x120(map_160):
    # the table's sliver at the border of one view placed its prior-sized box 1.4 m off; it
    # missed the cluster's first member (itself cut, short of that end) and became a second table
    ids = [o.extra.get("scene_id") for o in map_160.objects]
    assert len(ids) == len(set(ids))
    assert sum(o.category == "table" for o in map_160.objects) == 1


def test_nearly_square_armchair_is_not_stretched_to_the_sofa_prior(tmp_path):
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene

    scene = Path(__file__).parent / "data" / "meeting_room_1_armchair.json"  # an armchair among sofas
    (p1,) = render_scene(scene, tmp_path, width=640, height=480)
    omap = build_object_map([load_sweep(p1)])
    arm = next(o for o in json.loads(scene.read_text())["objects"] if o["style"] == "armchair")
    (fused,) = [o for o in omap.objects if o.extra.get("scene_id") == arm["id"]]
    assert max(fused.size[:2]) < 1.0  # was 1.54 m: the sofa prior's length along the unseen depth
    assert math.dist(fused.center[:2], arm["position"]) < 0.12  # was 0.31 m
