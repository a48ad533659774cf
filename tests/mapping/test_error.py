import json

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.mapping.error import format_table, level1_error, load_truth
from ambinav.mapping.objectmap import MapObject, ObjectMap


def _scene(tmp_path, objects):
    p = tmp_path / "scene.json"
    p.write_text(json.dumps({"room": {"polygon": [[0, 0], [5, 0], [5, 5]]}, "objects": objects}))
    return p


def _obj(oid, cat, x, y, scene_id=None):
    return MapObject(oid, cat, np.array([x, y, 0.4]), extra={} if scene_id is None else {"scene_id": scene_id})


def test_matching_by_scene_id_then_nearest_within_radius(tmp_path):
    truth = load_truth(_scene(tmp_path, [
        {"id": "chair-1", "category": "chair", "position": [1, 1]},
        {"id": "chair-2", "category": "chair", "position": [2, 1]},
        {"id": "table-1", "category": "table", "position": [3, 3]},
        {"id": "cup-1", "category": "cup", "position": [4, 4]}]))
    omap = ObjectMap([
        _obj("chair1", "chair", 1.1, 1.0, "chair-1"),
        _obj("chair2", "chair", 1.3, 1.0, "chair-1"),  # a duplicate: the nearer one wins
        _obj("chair3", "chair", 2.0, 1.2),  # no scene id: nearest chair within 0.5 m
        _obj("table1", "table", 3.4, 3.0),
        _obj("cup1", "cup", 4.9, 4.0)])  # too far
    res = level1_error(omap, truth)
    assert res["n"] == 3 and res["found"] == pytest.approx(0.75)
    assert res["mean"] == pytest.approx((0.1 + 0.2 + 0.4) / 3, abs=1e-3)
    assert res["min"] == pytest.approx(0.1, abs=1e-3) and res["max"] == pytest.approx(0.4, abs=1e-3)
    assert res["by_category"]["chair"]["n"] == 2 and res["by_category"]["cup"]["found"] == 0
    assert res["unmatched_objects"] == 2
    only = level1_error(omap, truth, categories=["chair"])
    assert only["n"] == 2 and set(only["by_category"]) == {"chair"}
    table = format_table(res)
    assert "Mean Error (m)" in table and "Standard Deviation (m)" in table and "3/4" in table


def test_bad_scene_files_are_one_clear_error(tmp_path):
    with pytest.raises(NotFoundError):
        load_truth(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(InputError, match="not valid JSON"):
        load_truth(bad)
    with pytest.raises(InputError, match=r"objects\[0\]"):
        load_truth(_scene(tmp_path, [{"id": "a", "category": "chair", "position": [float("nan"), 1]}]))
