"""The depth segmenter against the simulator's instance masks (IoU), and its bad input."""

import math

import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.perception.base import Detections, make_detector, make_segmenter
from ambinav.perception.boxes import box_iou
from ambinav.perception.depth import pixel_heights

from .conftest import render_sweep


def _ious(pred, true):
    return (pred & true).sum((1, 2)) / np.maximum((pred | true).sum((1, 2)), 1)


@pytest.fixture(scope="session", params=[0.01, "sim"], ids=["gauss1pc", "sensor"])
def noisy_sweep(request):
    """The same corner with 1 % Gaussian depth noise, or the simulator's sensor model (noise
    growing with the square of the distance, readings lost on edges)."""
    return render_sweep([0.0, math.pi / 4, -math.pi / 4], noise=request.param, seed=3)


def test_floor_heights_from_the_camera_pose(sweep):
    view = sweep.views[0]
    z = pixel_heights(view, view.depth)
    floor = view.instances == 0
    bottom = np.zeros_like(floor)
    bottom[-20:] = True  # the bottom rows of the straight view see only floor
    assert np.nanmax(np.abs(z[floor & bottom])) < 0.01
    table = view.instances == 1
    # The table top is 0.74 m high; every pixel of the table is between the floor and its top.
    assert np.nanmax(z[table]) == pytest.approx(0.74, abs=0.02)


@pytest.mark.parametrize("spec", ["depth", "depth:grabcut=0"])
def test_masks_match_the_instance_masks(sweep, spec):
    seg = make_segmenter(spec)
    ious = []
    for view in sweep.views:
        exact = make_detector("sim").detect(view)
        if spec.endswith("grabcut=0"):  # depth alone cannot cut a cup off the table top under it
            exact = exact[~np.isin(exact.category, ["cup", "laptop"])]
        if len(exact):
            ious += list(_ious(seg.segment(view, exact).mask, exact.mask))
    assert len(ious) >= 9
    assert np.mean(ious) > 0.85, ious
    assert np.min(ious) > 0.6, ious  # the occluded chair and cabinet too


def test_masks_with_depth_noise(noisy_sweep):
    seg = make_segmenter("depth")
    ious = []
    for view in noisy_sweep.views:
        exact = make_detector("sim").detect(view)
        ious += list(_ious(seg.segment(view, exact).mask, exact.mask))
    assert np.mean(ious) > 0.8, ious


def test_jittered_boxes_still_give_the_object(sweep):
    view = sweep.views[0]
    exact = make_detector("sim").detect(view)
    jittered = make_detector("sim:jitter=0.08,seed=2").detect(view)
    out = make_segmenter("depth").segment(view, Detections(jittered.xyxy, jittered.score, jittered.category))
    truth = exact.mask[np.searchsorted(exact.instance, jittered.instance)]
    assert np.mean(_ious(out.mask, truth)) > 0.7


def test_holes_nan_zero_and_negative_depth(sweep):
    view = sweep.views[0]
    exact = make_detector("sim").detect(view)
    rng = np.random.default_rng(0)
    depth = view.depth.copy()
    holes = rng.random(depth.shape) < 0.15
    depth[holes] = rng.choice([np.nan, 0.0, -1.0, np.inf], holes.sum())
    holed = type(view)(view.index, view.rgb, depth, view.intrinsics, view.pose, view.mount, view.instances)
    out = make_segmenter("depth").segment(holed, exact)
    # GrabCut fills holes where the colour agrees, so the masks stay whole.
    assert np.mean(_ious(out.mask, exact.mask)) > 0.75


def test_box_without_valid_depth_gets_an_empty_mask_and_a_warning(sweep):
    view = sweep.views[0]
    exact = make_detector("sim").detect(view)
    k = exact.meta["scene_ids"].index("chair-1")
    depth = view.depth.copy()
    x1, y1, x2, y2 = exact.xyxy[k].astype(int)
    depth[y1 - 3:y2 + 3, x1 - 3:x2 + 3] = np.nan  # and around it, so no hole filling reaches in
    blind = type(view)(view.index, view.rgb, depth, view.intrinsics, view.pose, view.mount)
    out = make_segmenter("depth").segment(blind, exact)
    assert not out.mask[k].any()
    elsewhere = box_iou(exact.xyxy, exact.xyxy[k:k + 1])[:, 0] == 0  # boxes clear of the blind one
    assert elsewhere.sum() >= 2 and out.mask[elsewhere].any(axis=(1, 2)).all()
    assert any(f"box {k} " in w and "no valid depth" in w for w in out.meta["warnings"])


def test_boxes_partly_or_wholly_outside_the_image(sweep):
    view = sweep.views[0]
    h, w = view.depth.shape
    exact = make_detector("sim").detect(view)
    table = exact.xyxy[list(exact.category).index("table")]
    boxes = np.array([table + [-400, 0, 0, 0], [w + 10, 10, w + 50, 40], [5, 5, 5, 40]])
    out = make_segmenter("depth").segment(view, Detections(boxes, [0.5] * 3, ["table"] * 3))
    assert out.mask.shape == (3, h, w)
    assert out.mask[0].any() and not out.mask[1:].any()
    assert sum("outside the image" in m for m in out.meta["warnings"]) == 2


def test_no_detections(sweep):
    view = sweep.views[0]
    out = make_segmenter("depth").segment(view, Detections.empty())
    assert len(out) == 0 and out.mask.shape == (0, *view.depth.shape)


def test_rgb_and_depth_of_different_sizes_is_a_clear_error(sweep):
    view = sweep.views[0]
    bad = type(view)(view.index, view.rgb[:-4], view.depth, view.intrinsics, view.pose, view.mount)
    with pytest.raises(InputError, match="same height and width"):
        make_segmenter("depth").segment(bad, Detections(np.array([[0, 0, 10, 10]]), [1.0], ["chair"]))


def test_options(sweep):
    seg = make_segmenter("depth:grabcut=off,max_side=64")
    assert not seg.grabcut and seg.max_side == 64
    with pytest.raises(InputError, match="max_side"):
        make_segmenter("depth:max_side=big")


@pytest.mark.parametrize("spec, words", [
    ("depth:grabcut=x", "option grabcut needs a value like 0/1"),  # was read as "on"
    ("depth:bin=0", "bin=0.0 is out of range"),  # was an OverflowError inside numpy
    ("depth:bin=-1", "bin=-1.0 is out of range"),
    ("depth:step=nan", "step=nan is out of range"),
    ("depth:iterations=0", "iterations=0 is out of range"),
    ("depth:max_side=0", "max_side=0 is out of range"),
    ("depth:floor=inf", "floor=inf is out of range"),
    ("depth:iterations=2.5", "option iterations needs an integer"),
    ("sim:x=1", "segmenter sim takes no options"),  # was a TypeError
])
def test_bad_segmenter_options_are_one_clear_error(spec, words):
    with pytest.raises(InputError, match=words):
        make_segmenter(spec)


def test_a_false_box_on_bare_wall_gets_no_mask(sweep):
    view = sweep.views[2]  # 90 degrees left: wall and floor only
    box = np.array([[100, 60, 180, 140]])
    out = make_segmenter("depth").segment(view, Detections(box, [0.4], ["chair"]))
    assert not out.mask.any()
    assert any("stands apart in depth" in w for w in out.meta["warnings"])


def test_small_things_on_the_table_get_their_own_masks(sweep):
    view = sweep.views[0]
    exact = make_detector("sim").detect(view)
    small = exact[np.isin(exact.category, ["cup", "laptop"])]
    assert len(small) == 2
    out = make_segmenter("depth").segment(view, small)
    assert np.all(_ious(out.mask, small.mask) > 0.75)
