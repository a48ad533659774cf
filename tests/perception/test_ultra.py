"""The ultralytics adapters (yolo:PATH, sam:PATH): errors always, a random-weight YOLO when installed."""

import importlib.util

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.perception.base import make_detector, make_segmenter
from ambinav.perception.ultra import scene_category


def _ultralytics_or_skip():
    """Skip, saying why, when the optional extra cannot be imported here."""
    if importlib.util.find_spec("ultralytics") is None:
        pytest.skip("ultralytics is not installed (optional extra 'ultralytics'; its torchvision "
                    "needs a matching torch build, which this machine's CPU-only torch lacks)")
    try:
        import os

        os.environ.setdefault("YOLO_OFFLINE", "true")
        import ultralytics  # noqa: F401
    except Exception as e:  # a broken torch / torchvision pair raises at import
        pytest.skip(f"ultralytics does not import here: {type(e).__name__}: {e}")


def test_coco_names_become_scene_categories():
    assert scene_category("dining table") == "table"
    assert scene_category("couch") == "sofa"
    assert scene_category("Chair") == "chair"


@pytest.mark.parametrize("make, spec", [(make_detector, "yolo"), (make_segmenter, "sam")])
def test_weights_are_required_and_must_exist(make, spec, tmp_path):
    with pytest.raises(InputError, match="needs a weights file"):
        make(spec)
    with pytest.raises(NotFoundError, match="do not exist"):
        make(f"{spec}:{tmp_path / 'missing.pt'}")


def test_without_the_extra_the_error_says_how_to_install_it(tmp_path):
    if importlib.util.find_spec("ultralytics") is not None:
        pytest.skip("ultralytics is installed; this checks the message shown without it")
    weights = tmp_path / "w.pt"
    weights.write_bytes(b"x")
    with pytest.raises(InputError, match="ambinav\\[ultralytics\\]"):
        make_detector(f"yolo:{weights}")


def test_random_weight_yolo_runs_through_the_adapter(tmp_path, big_view):
    _ultralytics_or_skip()
    from ultralytics import YOLO

    path = tmp_path / "yolov8n-random.pt"
    YOLO("yolov8n.yaml").save(str(path))  # built from the packaged yaml: no download
    det = make_detector(f"yolo:{path}", conf=0.0)
    dets = det.detect(big_view)
    h, w = big_view.depth.shape
    assert dets.xyxy.shape == (len(dets), 4) and len(dets.category) == len(dets)
    assert np.all(dets.xyxy[:, [0, 2]] <= w) and np.all(dets.xyxy[:, [1, 3]] <= h)
