"""Level-1 names every object's colour it can from its own mask pixels across views: large
objects from pixels well inside their masks, small and thin ones (a book lying flat, a cup, a
bottle) from the pixels they have."""

import math

import pytest

from ambinav.mapping.colornames import BASIC


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene

    def thing(i, cat, xy, color, on="table-1"):
        return {"id": f"{cat}-{i}", "category": cat, "position": list(xy), "yaw": 0.3, "color": color, "on": on}

    spec = {"name": "colours", "seed": 0, "room": {"polygon": [[0, 0], [6, 0], [6, 5], [0, 5]]},
            "objects": [{"id": "chair-1", "category": "chair", "position": [4.2, 1.6], "yaw": math.pi,
                         "color": "red"},
                        {"id": "chair-2", "category": "chair", "position": [4.2, 3.4], "yaw": math.pi,
                         "color": "blue"},
                        {"id": "sofa-1", "category": "sofa", "position": [1.0, 2.5], "yaw": 0.0, "color": "green"},
                        {"id": "table-1", "category": "table", "position": [2.5, 3.9], "yaw": 0.0,
                         "size": [1.2, 0.7, 0.75], "color": "white"},
                        thing(1, "book", (2.2, 3.8), "red"), thing(1, "cup", (2.6, 3.8), "yellow"),
                        thing(1, "bottle", (2.9, 3.9), "green")],
            "snapshot_points": [{"id": "p1", "pose": [2.5, 2.2, 0.0]}]}
    out = tmp_path_factory.mktemp("colours")
    sweeps = [load_sweep(p) for p in render_scene(spec, out, width=160, height=120)]
    return build_object_map(sweeps), {o["id"]: o["color"] for o in spec["objects"]}


def test_rendered_objects_get_their_colours(rendered):
    omap, truth = rendered
    got = {o.extra["scene_id"]: o.color for o in omap.objects}
    assert set(got) == set(truth)
    assert got == {sid: BASIC[c] for sid, c in truth.items()}


def test_small_and_thin_objects_are_named_too(rendered):
    # at 160x120 their masks are a few pixels thick: eroded by the usual margin, a cup keeps none
    omap, _ = rendered
    small = {o.category: o.color for o in omap.objects if o.category in ("book", "cup", "bottle")}
    assert small == {"book": "red", "cup": "yellow", "bottle": "green"}
