"""The sim detector and segmenter on a real MuJoCo render."""

import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.perception.base import Detections, make_detector, make_segmenter
from ambinav.perception.boxes import box_iou, masks_to_xyxy
from ambinav.perception.sim import category_of


def test_exact_boxes_and_masks_match_the_instance_image(sweep):
    view = sweep.views[0]
    dets = make_detector("sim").detect(view)
    ids = dets.meta["scene_ids"]
    assert {"table-1", "chair-1", "chair-2", "cabinet-1"} <= set(ids)
    assert dict(zip(ids, dets.category, strict=True))["table-1"] == "table"
    for i, value in enumerate(dets.instance):
        assert np.array_equal(dets.mask[i], view.instances == value)
    np.testing.assert_array_equal(dets.xyxy, masks_to_xyxy(dets.mask))
    assert np.all(dets.score == 1.0)


def test_a_view_that_shows_no_object_gives_empty_detections(sweep):
    view = sweep.views[2]  # 90 degrees left: only the wall
    dets = make_detector("sim").detect(view)
    assert len(dets) == 0 and dets.mask.shape == (0, *view.depth.shape)


@pytest.mark.parametrize("scene_id, category", [
    ("chair-3", "chair"), ("coffee-table-2", "coffee table"), ("potted plant_4", "potted plant"),
    ("table", "table"), ("lamp12", "lamp"),
])
def test_category_from_scene_id(scene_id, category):
    assert category_of(scene_id) == category


def test_category_table_wins_over_the_id():
    assert category_of("obj-7", {"obj-7": "sofa"}) == "sofa"


def test_faults_are_seeded_and_realistic(sweep):
    view = sweep.views[0]
    exact = make_detector("sim").detect(view)
    a = make_detector("sim:miss=0.3,jitter=0.05,fp=2,seed=4").detect(view)
    b = make_detector("sim:miss=0.3,jitter=0.05,fp=2,seed=4").detect(view)
    c = make_detector("sim:miss=0.3,jitter=0.05,fp=2,seed=5").detect(view)
    np.testing.assert_array_equal(a.xyxy, b.xyxy)
    assert not (len(a) == len(c) and np.allclose(a.xyxy, c.xyxy))
    real = a.instance > 0
    # Jittered boxes stay near the true ones, and masks stay inside their boxes.
    iou = box_iou(a.xyxy[real], exact.xyxy)
    assert np.all(iou.max(axis=1) > 0.6)
    inner, box = masks_to_xyxy(a.mask[real]), a.xyxy[real]
    assert np.all(inner[:, :2] >= np.floor(box[:, :2])) and np.all(inner[:, 2:] <= np.ceil(box[:, 2:]))
    assert len(a.meta["scene_ids"]) == len(a)


def test_miss_rate_one_drops_everything_and_false_positives_come_with_low_scores(sweep):
    view = sweep.views[0]
    assert len([i for i in make_detector("sim:miss=1").detect(view).instance if i > 0]) == 0
    rates = [len(make_detector(f"sim:miss=1,fp=3,seed={s}").detect(view)) for s in range(30)]
    assert 2.0 < np.mean(rates) < 4.0  # Poisson(3)
    fp = make_detector("sim:miss=1,fp=3,seed=1").detect(view)
    assert np.all(fp.instance == -1) and np.all(fp.score < 0.7)
    assert np.all(fp.mask.sum(axis=(1, 2)) > 0)


@pytest.mark.parametrize("spec, words", [
    ("sim:miss=2", "miss"), ("sim:nope=1", "bad option"), ("sim:miss", "bad option"),
    ("sim:seed=x", "seed"),
])
def test_bad_fault_options_are_one_clear_error(spec, words):
    with pytest.raises(InputError, match=words):
        make_detector(spec)


def test_view_without_instance_images_is_a_clear_error(sweep):
    view = sweep.views[0]
    bare = type(view)(view.index, view.rgb, view.depth, view.intrinsics, view.pose, view.mount)
    with pytest.raises(InputError, match="instance images"):
        make_detector("sim").detect(bare)
    with pytest.raises(InputError, match="instance images"):
        make_segmenter("sim").segment(bare, Detections(np.array([[0, 0, 10, 10]]), [1.0], ["chair"]))


def test_sim_segmenter_gives_the_dominant_object_of_any_box(sweep):
    view = sweep.views[0]
    exact = make_detector("sim").detect(view)
    # Looser boxes, one partly outside the image, one outside it entirely, one on bare wall.
    h, w = view.depth.shape
    loose = exact.xyxy + np.array([-6, -6, 6, 6])
    boxes = np.vstack([loose, [[-50, -50, 20, 20]], [[w + 5, 0, w + 40, 30]]])
    dets = Detections(boxes, np.full(len(boxes), 0.5), list(exact.category) + ["chair", "chair"])
    out = make_segmenter("sim").segment(view, dets)
    np.testing.assert_array_equal(out.instance[: len(exact)], exact.instance)
    iou = (out.mask[: len(exact)] & exact.mask).sum((1, 2)) / (out.mask[: len(exact)] | exact.mask).sum((1, 2))
    assert np.all(iou > 0.9)
    assert out.instance[-1] == -1 and not out.mask[-1].any()
    assert out.mask.shape == (len(boxes), h, w)


def test_selecting_detections_keeps_their_scene_ids_aligned(sweep):
    dets = make_detector("sim").detect(sweep.views[0])
    chairs = dets[dets.category == "chair"]
    assert chairs.meta["scene_ids"] == [i for i in dets.meta["scene_ids"] if i.startswith("chair")]
    assert dets[np.array([2, 0])].meta["scene_ids"] == [dets.meta["scene_ids"][2], dets.meta["scene_ids"][0]]
