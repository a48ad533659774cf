"""Colour names from rendered views: pixels inside each object's box, white-balanced, named in CIELAB."""

import math

import numpy as np
import pytest

from ambinav.mapping.colors import PROTOTYPES, name_colors, name_pixels, pick_name


def test_prototypes_name_themselves_and_colourful_parts_win():
    names = list(PROTOTYPES)
    rgb = np.array([PROTOTYPES[n] for n in names], np.uint8)
    assert [names[i] for i in name_pixels(rgb)] == names
    # a yellow chair on a black base: 30 % yellow pixels, 70 % black
    idx = np.array([names.index("yellow")] * 30 + [names.index("black")] * 70)
    assert pick_name(idx) == "yellow"
    assert pick_name(np.array([names.index("gray")] * 30 + [names.index("white")] * 70)) == "white"


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene

    spec = {"name": "colours", "seed": 0, "room": {"polygon": [[0, 0], [6, 0], [6, 5], [0, 5]]},
            "objects": [{"id": "chair-1", "category": "chair", "position": [4.2, 1.6], "yaw": math.pi,
                         "color": "red"},
                        {"id": "chair-2", "category": "chair", "position": [4.2, 3.4], "yaw": math.pi,
                         "color": "blue"},
                        {"id": "sofa-1", "category": "sofa", "position": [1.0, 2.5], "yaw": 0.0,
                         "color": "green"}],
            "snapshot_points": [{"id": "p1", "pose": [2.5, 2.5, 0.0]}]}
    out = tmp_path_factory.mktemp("colours")
    sweeps = [load_sweep(p) for p in render_scene(spec, out, width=160, height=120)]
    return build_object_map(sweeps), sweeps


def test_rendered_objects_get_their_colours(rendered):
    omap, sweeps = rendered
    for o in omap.objects:
        o.color = None
    assert name_colors(omap, sweeps) == len(omap.objects)
    got = {o.extra["scene_id"]: o.color for o in omap.objects}
    assert got == {"chair-1": "red", "chair-2": "blue", "sofa-1": "green"}
    # colours already known are kept unless asked
    omap.objects[0].color = "pink"
    assert name_colors(omap, sweeps) == 0 and omap.objects[0].color == "pink"
