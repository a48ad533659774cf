import math

import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.mapping.level1 import build_object_map, map_detections, marked_views, perceive
from ambinav.mapping.sweep import View
from ambinav.perception.base import Detections


@pytest.fixture()
def errors(synth):
    def errors(omap):
        return {o.extra["scene_id"]: float(np.hypot(*(o.xy - synth.truth[o.extra["scene_id"]].center)))
                for o in omap.objects}
    return errors


def test_every_object_once_with_centimetre_error(meeting_sweep, synth, errors):
    omap = build_object_map([meeting_sweep])
    err = errors(omap)
    assert sorted(err) == sorted(synth.truth)  # one map object per scene object, none twice
    assert len(omap.objects) == len(synth.truth)
    assert np.mean(list(err.values())) < 0.05 and max(err.values()) < 0.2
    table = omap.get("table1")
    np.testing.assert_allclose(table.size, [1.6, 0.8, 0.75], atol=0.08)
    assert table.footprint.shape == (4, 2)
    assert {(v.sweep, v.view) for v in table.views} >= {("p1", 2)}


def test_ids_are_numbered_by_bearing_from_the_first_snapshot_point(meeting_sweep):
    omap = build_object_map([meeting_sweep])
    again = build_object_map([meeting_sweep])
    assert [o.id for o in omap.objects] == [o.id for o in again.objects]
    chairs = [o for o in omap.objects if o.category == "chair"]
    assert [o.id for o in chairs] == ["chair1", "chair2", "chair3", "chair4"]
    # chair-1 is straight ahead (view 0), then counter-clockwise: chair-2, chair-3, chair-4.
    assert [o.extra["scene_id"] for o in chairs] == ["chair-1", "chair-2", "chair-3", "chair-4"]


def test_two_snapshot_points_fuse_into_one_object_each(synth, errors):
    boxes, make = synth.MEETING, synth.make_sweep
    a = make(boxes, pose=(4.0, 3.2, 0.0), sweep_id="p1", noise=0.003, seed=1)
    b = make(boxes, pose=(3.0, 2.5, 0.5), sweep_id="p2", noise=0.003, seed=2)
    omap = build_object_map([a, b])
    err = errors(omap)
    assert len(omap.objects) == len(synth.truth) and sorted(err) == sorted(synth.truth)
    assert np.mean(list(err.values())) < 0.10
    assert {v.sweep for v in omap.get("table1").views} == {"p1", "p2"}
    assert [s.id for s in omap.snapshot_points] == ["p1", "p2"]


def test_depth_noise_keeps_the_mean_error_under_10_cm(synth, errors):
    boxes, make = synth.MEETING, synth.make_sweep
    sweep = make(boxes, noise=0.01, seed=3)  # sigma = 1 cm at 1 m, 9 cm at 3 m
    err = errors(build_object_map([sweep]))
    assert np.mean(list(err.values())) < 0.10


def test_visible_surface_bias_is_corrected(synth):
    # A cabinet seen face-on: its points lie on the front face, 0.225 m before its centre.
    box = synth.Box("cabinet-1", (6.0, 3.2), (0.45, 0.9, 1.0), 0.0)
    sweep = synth.make_sweep([box])
    robust = build_object_map([sweep]).objects[0]
    naive = build_object_map([sweep], estimator="mean").objects[0]
    assert abs(robust.center[0] - 6.0) < 0.05
    assert abs(naive.center[0] - 6.0) > 0.18


def test_mask_leaks_onto_floor_and_wall_are_rejected(meeting_sweep, errors):
    dets, _ = perceive([meeting_sweep])
    for d in dets[0]:  # a segmenter that floods the whole box
        h, w = d.mask.shape[1:] if d.mask is not None else (0, 0)
        u, v = np.arange(w) + 0.5, np.arange(h) + 0.5
        d.mask = ((u[None, None] >= d.xyxy[:, 0, None, None]) & (u[None, None] < d.xyxy[:, 2, None, None])
                  & (v[None, :, None] >= d.xyxy[:, 1, None, None]) & (v[None, :, None] < d.xyxy[:, 3, None, None]))
    err = errors(map_detections([meeting_sweep], dets))
    chairs = [e for k, e in err.items() if k.startswith("chair")]
    assert np.mean(chairs) < 0.15


def test_paper_projection_is_less_accurate(meeting_sweep, errors):
    pin = errors(build_object_map([meeting_sweep], projection="pinhole"))
    paper = errors(build_object_map([meeting_sweep], projection="paper"))
    assert np.mean(list(paper.values())) > 2 * np.mean(list(pin.values()))


def test_missed_detections_are_reprojected_so_marks_agree(meeting_sweep):
    dets, _ = perceive([meeting_sweep])
    # The detector misses the table in view 1 (it saw it in views 2 and 3).
    d1 = dets[0][1]
    keep = d1.category != "table"
    assert not keep.all()
    dets[0][1] = d1[keep]
    omap = map_detections([meeting_sweep], dets)
    table = omap.get("table1")
    assert "p1/1" in table.extra["reprojected"]
    (box,) = [v.bbox for v in table.views if v.view == 1]
    true = d1.xyxy[~keep][0]
    inter = np.clip(np.minimum(box[2:], true[2:]) - np.maximum(box[:2], true[:2]), 0, None).prod()
    union = np.prod(np.subtract(box[2:], box[:2])) + np.prod(true[2:] - true[:2]) - inter
    assert inter / union > 0.6


def test_bad_depth_and_boxes_are_skipped_with_warnings(synth):
    boxes, make = synth.MEETING, synth.make_sweep
    sweep = make(boxes)
    dets, _ = perceive([sweep])
    v0 = sweep.views[0]
    d0 = dets[0][0]
    # NaN, zero and negative depth over half the first chair; no valid depth under the second.
    x1, y1, x2, y2 = d0.xyxy[0].astype(int)
    v0.depth[y1:y2, x1:(x1 + x2) // 2] = np.nan
    v0.depth[y1:y2, (x1 + x2) // 2:x2:2] = 0.0
    v0.depth[y1:y2, (x1 + x2) // 2 + 1:x2:2] = -1.0
    bx = d0.xyxy[1].astype(int)
    v0.depth[bx[1]:bx[3], bx[0]:bx[2]] = np.nan
    # A box partly outside the image, and one wholly outside.
    extra = Detections([[-40, 10, 30, 60], [500, 500, 600, 600]], [0.9, 0.9], ["chair", "chair"],
                       np.zeros((2,) + v0.depth.shape, bool))
    extra.mask[0, 10:60, 0:30] = True
    d3 = dets[0][3]
    dets[0][3] = Detections(np.concatenate([d3.xyxy, extra.xyxy]), np.concatenate([d3.score, extra.score]),
                            np.concatenate([d3.category, extra.category]), np.concatenate([d3.mask, extra.mask]))
    omap = map_detections([sweep], dets)
    text = " | ".join(omap.warnings)
    assert "no valid depth" in text
    assert "outside the image" in text
    assert "no detections" in text  # views 4 and 6 face empty walls
    assert any(o.extra.get("scene_id") == "chair-1" for o in omap.objects)  # half its depth was enough
    assert all(np.all(np.isfinite(o.center)) for o in omap.objects)


def test_rgb_and_depth_of_different_sizes_skip_the_view(synth):
    boxes, make = synth.MEETING, synth.make_sweep
    sweep = make(boxes)
    dets, _ = perceive([sweep])
    v = sweep.views[2]
    sweep.views[2] = View(v.index, v.rgb[:-10], v.depth, v.intrinsics, v.pose, v.mount, v.instances)
    omap = map_detections([sweep], dets)
    assert any("differ in size" in w for w in omap.warnings)
    assert all(ref.view != 2 or "reprojected" in o.extra for o in omap.objects for ref in o.views)


def test_no_sweep_or_twice_the_same_id_is_an_error(meeting_sweep):
    with pytest.raises(InputError):
        map_detections([], [])
    dets, _ = perceive([meeting_sweep])
    with pytest.raises(InputError, match="p1"):
        map_detections([meeting_sweep, meeting_sweep], [dets[0], dets[0]])


def test_marked_views_draw_all_or_only_the_chosen_ids(meeting_sweep):
    omap = build_object_map([meeting_sweep])
    full = marked_views(omap, meeting_sweep)
    only = marked_views(omap, meeting_sweep, ids=["table1"])
    assert len(full) == len(meeting_sweep.views) and full[0].shape == meeting_sweep.views[0].rgb.shape
    raw = meeting_sweep.views[0].rgb
    assert (full[0] != raw).any()  # chair1 is in view 0
    assert (only[0] == raw).all()  # the table is not
    assert (only[2] != raw).any()


def test_yaw_of_an_elongated_object_follows_its_long_side(synth):
    box = synth.Box("table-1", (6.0, 3.4), (1.6, 0.8, 0.75), math.radians(30))
    obj = build_object_map([synth.make_sweep([box], width=240, height=180)]).objects[0]
    assert abs(((obj.yaw - math.radians(30)) + math.pi / 2) % math.pi - math.pi / 2) < math.radians(8)


def test_paper_projection_fuses_each_object_once_across_snapshot_points(synth):
    boxes, make = synth.MEETING, synth.make_sweep
    a = make(boxes, pose=(4.0, 3.2, 0.0), sweep_id="p1", noise=0.003, seed=1, pitch=0.15)
    b = make(boxes, pose=(3.0, 2.5, 0.5), sweep_id="p2", noise=0.003, seed=2, pitch=0.15)
    omap = build_object_map([a, b], projection="paper")
    # Eq. 1 ignores the pitch: every view misplaces an object differently, yet one object each.
    assert sorted(o.extra["scene_id"] for o in omap.objects) == sorted(synth.truth)


def test_occluding_contours_cut_a_side_and_farther_neighbours_do_not():
    from ambinav.mapping.fusion import find_cuts

    depth = np.full((60, 80), 5.0, np.float32)
    mask = np.zeros((2, 60, 80), bool)
    depth[20:40, 30:50] = 3.0  # the object
    mask[0, 20:40, 30:50] = True
    depth[15:45, 20:30] = 2.0  # nearer, just left of it: hides its left part
    depth[20:40, 50:60] = 4.0  # farther, right of it: hides nothing
    depth[40:44, 30:50] = np.nan  # no readings below it
    cuts = find_cuts([depth], [mask], np.array([[30, 20, 50, 40]]), np.array([0]), np.array([0]),
                     np.array([3.0]))
    assert cuts["left"][0] and not cuts["right"][0] and not cuts["top"][0] and not cuts["bottom"][0]
    # A box at the image border is cut there; one with nothing valid around it nowhere else.
    cuts = find_cuts([depth], [mask], np.array([[0, 20, 20, 40], [30, 20, 50, 40]]), np.array([0, 0]),
                     np.array([1, 1]), np.array([3.0, 3.0]))
    assert cuts["left"][0] and not cuts["right"][1]


def test_small_desks_are_sized_from_their_points_not_the_table_prior(synth):
    # A classroom's desks: far smaller than the category's 1.6 x 0.8 m table.
    desks = [synth.Box(f"table-{i}", (5.2, 1.2 + 1.0 * i), (0.62, 0.46, 0.72), 0.0, color=(150, 110, 60))
             for i in range(4)] + [synth.Box("table-9", (6.2, 4.0), (0.62, 0.46, 0.72), 0.3, color=(150, 110, 60))]
    sweep = synth.make_sweep(desks, width=320, height=240)
    omap = build_object_map([sweep])
    truth = {b.scene_id: b for b in desks}
    assert sorted(o.extra["scene_id"] for o in omap.objects) == sorted(truth)
    for o in omap.objects:
        assert max(o.size[:2]) < 0.8  # never the 1.6 x 0.8 table prior
        assert np.hypot(*(o.xy - truth[o.extra["scene_id"]].center)) < 0.12
