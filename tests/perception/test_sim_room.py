"""Perception on the simulator's own render of a generated meeting room (ambinav.sim.render)."""

import numpy as np
import pytest

from ambinav.errors import NotFoundError
from ambinav.mapping.sweep import load_sweep
from ambinav.perception.base import make_detector, make_segmenter
from ambinav.perception.boxes import box_iou
from ambinav.perception.models import find_model
from ambinav.perception.ssd import MODEL_FILE


@pytest.fixture(scope="session")
def room(tmp_path_factory):
    """meeting-room-1 (seed 0), first snapshot point, 8 views at 640x480 with sensor noise."""
    from ambinav.sim.generate import generate_scene
    from ambinav.sim.render import render_scene

    spec = generate_scene("meeting-room-1", 0)
    spec["snapshot_points"] = spec["snapshot_points"][:1]
    return load_sweep(render_scene(spec, tmp_path_factory.mktemp("room"), noise=True)[0])


def test_ssd_finds_tables_and_chairs_in_the_rendered_room(room):
    try:
        find_model(MODEL_FILE)
    except NotFoundError as e:
        pytest.skip(f"ssd model not fetched ({e})")
    ssd, sim = make_detector("ssd"), make_detector("sim")
    found = {"table": [], "chair": []}
    for view in room.views:
        dets, truth = ssd.detect(view), sim.detect(view)
        for cat in found:
            mine, real = dets[dets.category == cat], truth[truth.category == cat]
            if len(mine) and len(real):
                iou = box_iou(mine.xyxy, real.xyxy).max(axis=1)
                found[cat] += list(mine.score[iou > 0.5])
    # Seen when this was written: tables at 0.46-0.61, chairs at 0.35-0.67.
    for cat, scores in found.items():
        assert scores and max(scores) >= 0.4, (cat, scores)


def test_depth_masks_agree_with_the_instance_masks_in_the_room(room):
    sim, seg = make_detector("sim"), make_segmenter("depth")
    ious = []
    for view in room.views:
        truth = sim.detect(view)
        big = truth[truth.mask.sum(axis=(1, 2)) > 2000]  # what a detector would find at all
        out = seg.segment(view, big)
        ious += list((out.mask & big.mask).sum((1, 2)) / np.maximum((out.mask | big.mask).sum((1, 2)), 1))
    assert len(ious) > 10
    assert np.median(ious) > 0.8 and np.mean(ious) > 0.7, np.round(ious, 2)
