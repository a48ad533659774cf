"""The ssd detector: anchors and decoding, the class table, and the real model on a MuJoCo render."""

import math
import shutil

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.perception.base import make_detector
from ambinav.perception.boxes import box_iou
from ambinav.perception.models import find_model
from ambinav.perception.ssd import (
    DEFAULT_CATEGORIES,
    LABELS_FILE,
    MODEL_FILE,
    OI_TO_CATEGORY,
    OIDV4_LABELS,
    SSDDetector,
    decode_boxes,
    ssd_anchors,
)


def _model_or_skip():
    try:
        return find_model(MODEL_FILE)
    except NotFoundError as e:
        pytest.skip(f"ssd model not fetched ({e}); `make models` fetches it")


def test_anchors_follow_mediapipe_ssd_layout():
    a = ssd_anchors()
    assert a.shape == (1917, 4)
    # Lowest layer: 19x19 cells x 3 anchors (scale 0.1 at ratio 1, then 0.2 at ratios 2 and 0.5).
    np.testing.assert_allclose(a[0], [0.5 / 19, 0.5 / 19, 0.1, 0.1], rtol=1e-6)
    np.testing.assert_allclose(a[1, 2:], [0.2 / math.sqrt(2), 0.2 * math.sqrt(2)], rtol=1e-6)
    np.testing.assert_allclose(a[3, :2], [0.5 / 19, 1.5 / 19], rtol=1e-6)
    # Then 10x10, 5x5, 3x3, 2x2, 1x1 cells with 6 anchors; the last is the interpolated scale
    # sqrt(0.95 * 1.0) of the top layer, centred.
    assert 19 * 19 * 3 + 6 * (100 + 25 + 9 + 4 + 1) == 1917
    np.testing.assert_allclose(a[-1], [0.5, 0.5, math.sqrt(0.95), math.sqrt(0.95)], rtol=1e-6)
    assert np.all(a[:, 2:] > 0) and np.all((a[:, :2] > 0) & (a[:, :2] < 1))


def test_zero_encoding_decodes_to_the_anchor_and_scales_apply():
    anchors = np.array([[0.5, 0.4, 0.2, 0.1]], np.float32)
    np.testing.assert_allclose(decode_boxes(np.zeros((1, 4)), anchors)[0], [0.35, 0.4, 0.45, 0.6], atol=1e-6)
    # ty = 10 moves the centre by one anchor height; th = 5 * ln 2 doubles the height.
    moved = decode_boxes(np.array([[10.0, 0, 5 * math.log(2), 0]]), anchors)[0]
    np.testing.assert_allclose(moved, [0.35, 0.5, 0.45, 0.9], atol=1e-6)


def test_every_label_has_an_entry_in_the_one_table():
    assert set(OIDV4_LABELS) == set(OI_TO_CATEGORY)
    assert OI_TO_CATEGORY["Desk"] == OI_TO_CATEGORY["Table"] == "table"
    assert OI_TO_CATEGORY["Mug"] == OI_TO_CATEGORY["Coffee cup"] == "cup"
    assert OI_TO_CATEGORY["Computer monitor"] == "monitor" and OI_TO_CATEGORY["Chair"] == "chair"


@pytest.fixture(scope="module")
def ssd():
    _model_or_skip()
    return make_detector("ssd")


def test_finds_the_table_and_chairs_in_a_render(ssd, big_view):
    dets = ssd.detect(big_view)
    truth = make_detector("sim").detect(big_view)
    assert dets.xyxy.dtype == np.float32 and len(dets.score) == len(dets)
    for cat in ("table", "chair"):
        mine = dets[dets.category == cat]
        real = truth[truth.category == cat]
        assert len(mine) and mine.score.max() >= 0.35, (cat, mine.score)
        iou = box_iou(mine.xyxy, real.xyxy)
        assert iou.max() > 0.6, (cat, iou)
    # Boxes are inside the image, ordered by score, and no two of one category overlap much.
    h, w = big_view.depth.shape
    assert np.all(dets.xyxy >= 0) and np.all(dets.xyxy[:, [0, 2]] <= w) and np.all(dets.xyxy[:, [1, 3]] <= h)
    for cat in set(dets.category):
        same = dets.xyxy[dets.category == cat]
        iou = box_iou(same, same) - np.eye(len(same))
        assert iou.max(initial=0) <= 0.45 + 1e-6


def test_blank_image_gives_nothing_and_filters_work(ssd, big_view):
    blank = type(big_view)(0, np.full_like(big_view.rgb, 128), big_view.depth, big_view.intrinsics,
                           big_view.pose, big_view.mount)
    nothing = ssd.detect(blank)
    assert len(nothing) == 0 and nothing.mask.shape == (0, *big_view.depth.shape)
    only = SSDDetector(categories={"chair"})
    assert set(only.detect(big_view).category) == {"chair"}
    assert set(ssd.detect(big_view).category) <= DEFAULT_CATEGORIES
    everything = SSDDetector(categories="all", min_score=0.1)
    assert not set(everything.detect(big_view).category) <= DEFAULT_CATEGORIES  # chair legs as shoes


def test_model_lookup_by_env_and_by_path(tmp_path, monkeypatch):
    src = _model_or_skip()
    shutil.copy(src, tmp_path / MODEL_FILE)
    monkeypatch.setenv("AMBINAV_MODELS", str(tmp_path))
    assert find_model(MODEL_FILE) == tmp_path / MODEL_FILE
    assert find_model(MODEL_FILE, tmp_path) == tmp_path / MODEL_FILE
    det = make_detector(f"ssd:{tmp_path / MODEL_FILE}")
    assert det.labels == OIDV4_LABELS  # no label map beside it: the built-in one


def test_missing_model_says_how_to_get_it(tmp_path, monkeypatch):
    monkeypatch.setenv("AMBINAV_MODELS", str(tmp_path))
    monkeypatch.setattr("ambinav.perception.models.REPO_MODELS", tmp_path / "none")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(NotFoundError, match="make models"):
        make_detector("ssd")
    with pytest.raises(NotFoundError, match="does not exist"):
        make_detector(f"ssd:{tmp_path / 'nope.tflite'}")


def test_a_file_that_is_no_model_is_a_clear_error(tmp_path, big_view):
    bad = tmp_path / MODEL_FILE
    bad.write_bytes(b"not a flatbuffer" * 64)
    (tmp_path / LABELS_FILE).write_text("\n".join(OIDV4_LABELS))
    with pytest.raises(InputError, match="not a usable TFLite model"):
        make_detector(f"ssd:{bad}")  # when it is made: not as a skipped view per view (a run of 0 objects)


def test_bad_rgb_is_a_clear_error(ssd, big_view):
    gray = type(big_view)(0, big_view.rgb[..., 0], big_view.depth, big_view.intrinsics, big_view.pose,
                          big_view.mount)
    with pytest.raises(InputError, match="expected \\(H, W, 3\\)"):
        ssd.detect(gray)


def test_making_the_detector_prints_no_runtime_notes():
    import subprocess
    import sys

    path = _model_or_skip()
    # in a fresh process: the runtime prints its note once per process
    code = f"from ambinav.perception.ssd import _interpreter; _interpreter({str(path)!r}, 1)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "INFO:" not in r.stderr and "XNNPACK" not in r.stderr
