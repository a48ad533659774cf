"""The demo's perception on the demo room: SSD boxes on objects only the simulator's masks know
(a sofa SSD calls "Chair", a cabinet it calls "Table") make no objects of their own."""

from __future__ import annotations

import numpy as np
import pytest

from ambinav.mapping.sweep import load_sweep
from ambinav.perception.models import model_dirs
from ambinav.perception.ssd import MODEL_FILE

pytestmark = pytest.mark.skipif(not any((d / MODEL_FILE).is_file() for d in model_dirs()),
                                reason="the SSD model is not fetched (make models)")


@pytest.fixture(scope="module")
def demo_map(tmp_path_factory):
    from ambinav.sim.generate import generate_scene
    from ambinav.web.pipeline import map_room, render_room

    spec = generate_scene("meeting-room-1", 0)  # the room `ambinav demo` uses
    paths = render_room(spec, tmp_path_factory.mktemp("demo-room"))
    omap, notes = map_room([load_sweep(p) for p in paths], "ssd")
    return spec, omap, notes


def test_ssd_boxes_on_fallback_objects_make_no_objects(demo_map):
    spec, omap, notes = demo_map
    fallback = [o for o in omap.objects if o.category in omap.extra["sim_fallback"]]
    ssd = [o for o in omap.objects if o.category not in omap.extra["sim_fallback"]]
    assert {"sofa", "cabinet"} <= {o.category for o in fallback}
    for f in fallback:
        for o in ssd:
            d = float(np.linalg.norm(np.asarray(o.center[:2]) - np.asarray(f.center[:2])))
            assert d > 0.3, f"{o.id} ({o.category}) sits on {f.id} ({f.category}), {d:.2f} m apart"
    assert any("dropped" in n and "on a sofa" in n for n in notes), notes


def test_the_real_chairs_stay(demo_map):
    spec, omap, _ = demo_map
    chairs = [o for o in omap.objects if o.category == "chair"]
    assert len(chairs) >= 3
    truth = [np.asarray(o["position"], float) for o in spec["objects"] if o["category"] == "chair"]
    for c in chairs:  # each mapped chair is at a true chair
        assert min(np.linalg.norm(np.asarray(c.center[:2]) - t) for t in truth) < 0.35, c.id
