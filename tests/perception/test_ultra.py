"""The ultralytics adapters (yolo:PATH, sam:PATH).

Errors and the box/mask helpers run here; the models run in an interpreter that has torch and
ultralytics (this one, $AMBINAV_ULTRA_PYTHON, or .venv-ultra from `make ultra`, which `make test`
builds) through ultra_worker.py, on random-weight models built from ultralytics' packaged
architectures and a real MuJoCo render: YOLOv8n (COCO names), YOLOv8n-seg, a one-class FastSAM
and MobileSAM. Random weights say nothing of accuracy; these tests check shapes, the category
mapping, the mask/box bookkeeping, the errors and that nothing reaches the network.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.mapping.sweep import Sweep, save_sweep
from ambinav.perception.base import make_detector, make_segmenter
from ambinav.perception.boxes import crop_slices
from ambinav.perception.ultra import best_mask_per_box, box_masks, scene_category

from .conftest import OBJECTS, ROBOT

ROOT = Path(__file__).resolve().parents[2]
WORKER = Path(__file__).with_name("ultra_worker.py")


def ultra_python() -> str | None:
    """This interpreter when it has ultralytics, else $AMBINAV_ULTRA_PYTHON or .venv-ultra's (a
    broken one fails the tests below with its error, rather than skipping them)."""
    if importlib.util.find_spec("ultralytics") is not None:
        return sys.executable
    for cand in (os.environ.get("AMBINAV_ULTRA_PYTHON"), str(ROOT / ".venv-ultra" / "bin" / "python")):
        if cand and Path(cand).is_file():
            return cand
    return None


@pytest.fixture(scope="session")
def ultra(tmp_path_factory, big_view):
    """(interpreter, work dir, sweep dir, the worker's figures) — one run for all the tests below."""
    python = ultra_python()
    if python is None:
        why = ("no interpreter with ultralytics here: run `make ultra` (.venv-ultra; `make test` "
               "builds it) or set AMBINAV_ULTRA_PYTHON")
        if os.environ.get("CI"):  # make test builds .venv-ultra first, so CI must have one
            pytest.fail(why)
        pytest.skip(why)
    base = tmp_path_factory.mktemp("ultra")
    sweep_dir = save_sweep(Sweep("p1", ROBOT, [big_view], dict(enumerate(OBJECTS, start=1))), base / "p1")
    work = base / "work"
    proc = subprocess.run([python, str(WORKER), str(sweep_dir), str(work)], capture_output=True,
                          text=True, timeout=900, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return python, work, sweep_dir, json.loads(proc.stdout.strip().splitlines()[-1])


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
        pytest.skip("ultralytics is installed in this interpreter; this checks the message shown without it")
    weights = tmp_path / "w.pt"
    weights.write_bytes(b"x")
    with pytest.raises(InputError, match="make ultra"):
        make_detector(f"yolo:{weights}")


def test_box_masks_cover_the_pixels_of_crop_slices():
    boxes = np.array([[10.2, 5.0, 30.7, 19.1], [-5, -5, 8, 400], [50, 50, 50, 60]], np.float32)
    got = box_masks(boxes, 40, 60)
    assert got.shape == (3, 40, 60) and got.dtype == bool
    for box, mask in zip(boxes, got, strict=True):
        want = np.zeros((40, 60), bool)
        sl = crop_slices(box, 60, 40)
        if sl is not None:
            want[sl] = True
        assert np.array_equal(mask, want)
    assert not got[2].any()  # zero width


def test_each_box_takes_the_mask_that_best_fills_it():
    h, w = 50, 80
    masks = np.zeros((4, h, w), bool)
    masks[0, 10:30, 10:30] = True   # fills box A
    masks[1, 5:45, 5:75] = True     # covers everything, fills nothing well
    masks[2, 12:20, 50:70] = True   # fills box B
    masks[3, 0:2, 0:2] = True       # touches no box
    boxes = np.array([[10, 10, 30, 30], [50, 12, 70, 20], [0, 46, 3, 50]], np.float32)
    got, iou = best_mask_per_box(masks, boxes)
    assert got.shape == (3, h, w)
    assert np.array_equal(got[0], masks[0]) and np.array_equal(got[1], masks[2])
    assert iou[0] == pytest.approx(1.0) and iou[1] == pytest.approx(1.0)
    assert not got[2].any() and np.isnan(iou[2])
    empty, none = best_mask_per_box(np.zeros((0, h, w), bool), boxes)
    assert empty.shape == (3, h, w) and not empty.any() and np.isnan(none).all()


@pytest.mark.slow
def test_ultralytics_stays_offline(ultra):
    *_, r = ultra
    assert r["network"] == [], r["network"]
    assert r["versions"]["torch"].startswith("2.14.1") and r["versions"]["ultralytics"] == "8.4.190"


@pytest.mark.slow
def test_random_weight_yolo_runs_through_the_adapter(ultra):
    *_, r = ultra
    h, w = r["image"][:2]
    d = r["yolo"]
    assert d["n"] > 0  # conf 0: the random model's every box up to max_det
    assert d["xyxy_shape"] == [d["n"], 4] and d["score_shape"] == [d["n"]]
    assert d["xyxy_min"] >= 0 and d["x_max"] <= w and d["y_max"] <= h
    mapped = {scene_category(c) for c in r["coco_names"]}
    assert set(d["categories"]) <= mapped and "dining table" not in d["categories"]
    assert d["mask_shape"] is None and d["meta"]["detector"] == "yolo"
    assert r["yolo_again"]["n"] == d["n"] and r["yolo_again"]["categories"] == d["categories"]


@pytest.mark.slow
def test_a_segmentation_yolo_keeps_image_sized_masks(ultra):
    *_, r = ultra
    d = r["yolo_seg"]
    assert d["n"] > 0 and d["mask_shape"] == [d["n"], *r["image"][:2]] and d["mask_dtype"] == "bool"
    assert max(d["mask_pixels"]) > 0


@pytest.mark.slow
def test_nothing_above_conf_is_an_empty_detection(ultra):
    *_, r = ultra
    d = r["yolo_strict"]
    assert d["n"] == 0 and d["xyxy_shape"] == [0, 4] and d["meta"]["detector"] == "yolo"


@pytest.mark.slow
def test_sam_gives_each_box_its_mask_inside_it(ultra):
    *_, r = ultra
    n = r["prompts"]["n"]
    d = r["mobile_sam"]
    assert n > 0 and d["n"] == n and d["mask_shape"] == [n, *r["image"][:2]]
    assert d["categories"] == r["prompts"]["categories"]  # the detections themselves unchanged
    assert d["outside_box"] == 0 and all(p > 0 for p in d["mask_pixels"])
    assert len(d["mask_score"]) == n and None not in d["mask_score"]
    assert d["meta"] == {"detector": "sim", "segmenter": "sam"}


@pytest.mark.slow
def test_masks_sam_drops_leave_the_others_on_their_boxes(ultra):
    *_, r = ultra
    d, full = r["mobile_sam_strict"], r["mobile_sam"]
    kept = [s is not None for s in d["mask_score"]]
    assert 0 < sum(kept) < len(kept)  # the per-box path ran
    for keep, pixels, score in zip(kept, d["mask_pixels"], d["mask_score"], strict=True):
        assert (pixels > 0) if keep else (pixels == 0)
        assert score is None or score >= r["strict_conf"] - 1e-6
    assert min(r["strict_vs_all_iou"]) > 0.98  # the same mask as when all boxes were asked at once
    kept_scores = [s for s, k in zip(full["mask_score"], kept, strict=True) if k]
    assert np.allclose(kept_scores, [s for s in d["mask_score"] if s is not None], atol=1e-4)


@pytest.mark.slow
def test_fastsam_masks_stay_in_their_boxes(ultra):
    *_, r = ultra
    d = r["fastsam"]
    n = r["prompts"]["n"]
    assert d["n"] == n and d["mask_shape"] == [n, *r["image"][:2]] and d["outside_box"] == 0
    assert len(d["mask_score"]) == n


@pytest.mark.slow
def test_bad_weight_files_are_one_line_errors(ultra):
    *_, r = ultra
    e = r["errors"]
    assert "is not a usable YOLO model" in e["yolo_junk"]
    assert "is not a usable SAM model" in e["sam_junk"]
    assert "name a SAM weights file after its model" in e["sam_unnamed"]
    assert all("\n" not in m for m in e.values())


@pytest.mark.slow
def test_the_map_command_takes_sam_weights(ultra, tmp_path):
    python, work, sweep_dir, _ = ultra
    script = Path(python).with_name("ambinav")
    cmd = [str(script)] if script.is_file() else [python, "-c", "from ambinav.cli import main; main()"]
    out = tmp_path / "map"
    proc = subprocess.run([*cmd, "map", str(sweep_dir), "--detector", "sim", "--segmenter",
                           f"sam:{work / 'mobile_sam.pt'}", "--out", str(out)], capture_output=True,
                          text=True, timeout=600, cwd=ROOT, env={**os.environ, "YOLO_CONFIG_DIR": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr[-3000:]
    objects = json.loads((out / "objects.json").read_text())["objects"]
    assert objects and (out / "marked_p1_0.png").is_file()
    proc = subprocess.run([*cmd, "map", str(sweep_dir), "--detector", f"yolo:{work / 'junk' / 'mobile_sam.pt'}",
                           "--out", str(out)], capture_output=True, text=True, timeout=600, cwd=ROOT,
                          env={**os.environ, "YOLO_CONFIG_DIR": str(tmp_path)})
    assert proc.returncode == 2 and proc.stderr.startswith("error: ") and "Traceback" not in proc.stderr
