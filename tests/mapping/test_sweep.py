"""Sweep directories (DESIGN.md): round trip and the faults a hand-made or robot sweep.json has."""

import json

import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D
from ambinav.mapping.sweep import Sweep, View, load_sweep, save_sweep

K = CameraIntrinsics(32, 24, 30.0, 30.0, 16.0, 12.0)


@pytest.fixture
def sweep_dir(tmp_path):
    rng = np.random.default_rng(0)
    views = [View(i, rng.integers(0, 255, (24, 32, 3), dtype=np.uint8),
                  np.full((24, 32), 1.5 + i, np.float32), K, Pose2D(1.0, 2.0, 0.785 * i), CameraMount(pitch=0.1))
             for i in range(3)]
    return save_sweep(Sweep("p1", Pose2D(1.0, 2.0, 0.0), views), tmp_path / "p1")


def edit(path, change):
    meta = json.loads((path / "sweep.json").read_text())
    change(meta)
    (path / "sweep.json").write_text(json.dumps(meta))


def test_round_trip(sweep_dir):
    s = load_sweep(sweep_dir)
    assert [v.index for v in s.views] == [0, 1, 2] and s.warnings == []
    assert s.views[2].depth[0, 0] == pytest.approx(3.5) and s.views[0].mount.pitch == pytest.approx(0.1)


@pytest.mark.parametrize("change, words", [
    (lambda m: m.update(mount="high"), "mount: expected an object with x, y, height and pitch, got 'high'"),
    (lambda m: m["mount"].update(height="tall"), "mount: x, y, height and pitch must be numbers"),
    (lambda m: m["mount"].update(pitch=float("nan")), "mount: x, y, height and pitch must be finite"),
    (lambda m: m["intrinsics"].update(fx=float("nan")), "intrinsics: width, height, fx and fy must be positive"),
    (lambda m: m["intrinsics"].update(cx=float("inf")), "intrinsics: cx and cy must be finite"),
])
def test_malformed_camera_fields_name_the_field(sweep_dir, change, words):
    edit(sweep_dir, change)
    with pytest.raises(InputError, match=words):
        load_sweep(sweep_dir)


def test_bad_and_repeated_view_indices_skip_that_view(sweep_dir):
    def change(m):
        m["views"][1]["index"] = 0
        m["views"][2]["index"] = "two"
    edit(sweep_dir, change)
    s = load_sweep(sweep_dir)
    assert [v.index for v in s.views] == [0]
    assert s.warnings == ["view 0 skipped: index 0 appears twice in 'views'",
                          "views[2] skipped: index 'two' is not a whole number >= 0"]


def test_no_readable_view_states_each_reason_once(sweep_dir):
    edit(sweep_dir, lambda m: m["intrinsics"].update(width=10))
    with pytest.raises(InputError) as e:
        load_sweep(sweep_dir)
    assert str(e.value).endswith("no readable view (views 0, 1, 2: image is 32x24 but intrinsics say 10x24).")


def test_millimetre_depth_is_read_as_metres(sweep_dir):
    for i in range(3):
        np.save(sweep_dir / f"depth_{i}.npy", np.full((24, 32), 1500 + 1000 * i, np.uint16))
    s = load_sweep(sweep_dir)
    assert s.views[1].depth.dtype == np.float32 and s.views[1].depth[0, 0] == pytest.approx(2.5)
    assert s.warnings == ["depth files hold integers; read as millimetres"]


def test_text_depth_skips_the_view(sweep_dir):
    np.save(sweep_dir / "depth_1.npy", np.full((24, 32), "far"))
    s = load_sweep(sweep_dir)
    assert [v.index for v in s.views] == [0, 2]
    assert s.warnings == ["view 1 skipped: depth_1.npy holds <U3 values, expected float32 metres"]


def test_a_sweep_of_colour_images_only(tmp_path):
    import cv2

    from ambinav.mapping.objectmap import ObjectMap
    from ambinav.mapping.sweep import image_sweep, map_image_sweeps

    for i in range(4):
        cv2.imwrite(str(tmp_path / f"color_image_{i}.jpg"), np.full((48, 64, 3), 40 * i, np.uint8))
    s = image_sweep("p1", Pose2D(1.0, 2.0, 0.5), [tmp_path / f"color_image_{i}.jpg" for i in range(4)])
    assert [v.index for v in s.views] == [0, 1, 2, 3] and s.views[0].rgb.shape == (48, 64, 3)
    assert np.isnan(s.views[2].depth).all() and s.views[2].pose.yaw == pytest.approx(0.5 + np.pi)
    assert s.views[0].intrinsics.hfov == pytest.approx(np.radians(70))
    # an imported map names its images beside objects.json; they become its sweep from anywhere
    (tmp_path / "objects.json").write_text(json.dumps({
        "images": [f"color_image_{i}.jpg" for i in range(4)], "snapshot_points": [{"id": "p1", "pose": [1, 2, 0]}],
        "objects": [{"id": "chair1", "category": "chair", "center": [1, 3],
                     "views": [{"sweep": "p1", "view": 2, "bbox": [1, 1, 20, 20]}]}]}))
    (sweep,) = map_image_sweeps(ObjectMap.load(tmp_path / "objects.json"))
    assert sweep.id == "p1" and len(sweep.views) == 4
    with pytest.raises(InputError, match="not a readable image"):
        image_sweep("p1", Pose2D(0, 0), [tmp_path / "objects.json"])
    assert map_image_sweeps(ObjectMap.from_dict({"objects": []})) == []
