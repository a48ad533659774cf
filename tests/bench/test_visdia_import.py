"""The importer on a small space folder written in the published VisDia layout."""

import csv
import json
import math

import cv2
import numpy as np
import pytest

from ambinav.bench.dataset import load_dataset
from ambinav.bench.metrics import item_a
from ambinav.bench.visdia_import import category_of, import_visdia, object_id, space_name
from ambinav.errors import InputError, NotFoundError
from ambinav.mapping.objectmap import ObjectMap

OBJECTS = [("chair_7", 1.5, 2.0), ("chair_8", 2.5, 2.1), ("whiteboard_2", 0.2, 3.0),
           ("coffee_table_1", 3.0, 0.5)]


def _write_space(root, name, dialogues, pose_rows=(("x", "y", "yaw"), ("4.0", "3.2", "1.5708"))):
    space = root / name
    (space / "RGB_image").mkdir(parents=True)
    (space / "Object_Bounding_Box").mkdir()
    for i in range(8):
        cv2.imwrite(str(space / "RGB_image" / f"color_image_{i}.jpg"), np.full((24, 32, 3), 20 * i, np.uint8))
    with (space / "Object_coordinate_points.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["Objects", "x-coordinate", "y-coordinate"])
        w.writerows(OBJECTS)
    labelme = {"version": "5.4.1", "flags": {}, "imagePath": "..\\RGB_image\\color_image_3.jpg",
               "imageData": None, "imageHeight": 24, "imageWidth": 32,
               "shapes": [{"label": "chair7", "points": [[20, 18], [4, 2]], "group_id": None,
                           "shape_type": "rectangle", "flags": {}},
                          {"label": "whiteboard2", "points": [[1, 1], [9, 6]], "group_id": None,
                           "shape_type": "rectangle", "flags": {}},
                          {"label": "door", "points": [[1, 1], [2, 2], [3, 1]], "group_id": None,
                           "shape_type": "polygon", "flags": {}}]}
    (space / "Object_Bounding_Box" / "color_image_3.json").write_text(json.dumps(labelme))
    with (space / "robot_pose.csv").open("w", newline="") as f:
        csv.writer(f).writerows(pose_rows)
    for fname, rows in dialogues.items():
        with (space / fname).open("w", newline="", encoding="utf-8") as f:
            csv.writer(f).writerows(rows)
    return space


@pytest.fixture
def visdia(tmp_path):
    src = tmp_path / "VisDia"
    _write_space(src, "Meeting_room_I", {"Type_A.csv": [
        ["Question", "Ground Truth", "First Dialogue Turn", "Second Dialogue Turn", "Third Dialogue Turn"],
        ["1", "chair 7", "Help me find the chair closest to the whiteboard.",
         "It also needs to be the closest to the cabinet.", ""],
        ["2", "chair 8", "Go to the chair by the coffee table.", "", ""]]})
    _write_space(src, "Meeting_room_II", {"Type_B.csv": [
        ["Question", "First Dialogue Turn", "Object Count (1st Turn)", "Second Dialogue Turn",
         "Object Count (2dn Turn)"],
        ["1", "Please go to the chair.", "2", "Hmm, I mean the one right of the whiteboard.", "1"]]},
        pose_rows=(("position.x", "position.y", "orientation.z", "orientation.w"),
                   ("1.0", "2.0", str(math.sin(0.25)), str(math.cos(0.25)))))
    return src


def test_names_are_normalised():
    assert object_id("chair 7") == object_id("chair_7") == object_id("Chair7") == "chair7"
    assert category_of("coffee_table_1") == "coffee table" and category_of("whiteboard2") == "whiteboard"
    assert space_name("Meeting_room_II") == "meeting-room-2"


def test_import_a_folder_of_spaces(visdia, tmp_path):
    ds = import_visdia(visdia, tmp_path / "out")
    assert {it.space for it in ds.items} == {"meeting-room-1", "meeting-room-2"}
    again = load_dataset(tmp_path / "out" / "dataset.json")
    assert [it.id for it in again.items] == [it.id for it in ds.items]

    a1, a2, b1 = sorted(again.items, key=lambda it: it.id)
    assert a1.type == "A" and a1.target == "chair7" and len(a1.turns) == 2
    assert a1.truth == [["chair7"], ["chair7"]]
    assert len(a2.turns) == 1
    # type B keeps counts, not ids: the metrics that need ids cannot be computed
    assert b1.type == "B" and b1.target is None and b1.truth is None
    assert [t.count for t in b1.turns] == [2, 1]

    omap = ObjectMap.load(again.resolve(a1.map))
    chair = omap.get("chair7")
    assert chair.category == "chair" and np.allclose(chair.xy, [1.5, 2.0])
    assert [(v.view, v.bbox) for v in chair.views] == [(3, [4.0, 2.0, 20.0, 18.0])]
    assert omap.get("coffeetable1").category == "coffee table"
    assert omap.snapshot_points[0].pose.as_list() == pytest.approx([4.0, 3.2, 1.5708])
    assert len(omap.extra["images"]) == 8
    assert (again.root / omap.extra["images"][0]).is_file()
    mr2 = ObjectMap.load(again.resolve(b1.map))
    assert mr2.snapshot_points[0].pose.yaw == pytest.approx(0.5)
    # a type-A item is scored from its target alone
    assert item_a([["chair7", "chair8"], ["chair7"]], a1.target)["SR"] == 0.5


def test_import_one_space_folder(visdia, tmp_path):
    ds = import_visdia(visdia / "Meeting_room_I", tmp_path / "one.json")
    assert {it.space for it in ds.items} == {"meeting-room-1"}
    assert (tmp_path / "one.json").is_file()


def test_bad_input_gets_one_sentence(tmp_path, visdia):
    with pytest.raises(NotFoundError):
        import_visdia(tmp_path / "nope", tmp_path / "out")
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="neither a VisDia space folder"):
        import_visdia(tmp_path / "empty", tmp_path / "o")
    bad = visdia / "Meeting_room_I" / "Object_coordinate_points.csv"
    bad.write_text("Objects,x-coordinate,y-coordinate\nchair_7,one,2\n")
    with pytest.raises(InputError, match="line 2.*not numbers"):
        import_visdia(visdia / "Meeting_room_I", tmp_path / "out")
    bad.write_text("Objects,x-coordinate,y-coordinate\nchair_7,1,2\n")


def test_a_bad_row_is_skipped_with_its_line_and_the_rest_imported(tmp_path, visdia):
    space = visdia / "Meeting_room_I"
    (space / "Type_B.csv").write_text(
        "Question,First Dialogue Turn,Object Count (1st Turn),Second Dialogue Turn,Object Count (2dn Turn)\n"
        "1,Go to the chair.,many,,\n"
        "2,,,The one by the table.,1\n"
        "3,Go to the chair.,2,The one by the whiteboard.,1\n")
    with (space / "Type_A.csv").open("a") as f:
        f.write("3,chair 99,Go to the chair.,,\n4,,Go to the chair.,,\n")
    ds = import_visdia(space, tmp_path / "out")
    assert sorted(it.id for it in ds.items) == ["meeting-room-1-a-1", "meeting-room-1-a-2", "meeting-room-1-b-3"]
    warnings = ds.extra["warnings"]
    assert any("Type_B.csv: line 2: object count 'many'" in w and w.endswith("skipped") for w in warnings)
    assert any("Type_B.csv: line 3: a dialogue turn is empty before the last one; skipped" in w for w in warnings)
    assert any("Type_A.csv: line 4: ground truth 'chair 99' is not in" in w for w in warnings)
    assert any("Type_A.csv: line 5: the ground truth is empty; skipped" in w for w in warnings)


def test_an_imported_dataset_runs_with_counts_marked(visdia, tmp_path):
    from ambinav.bench.runner import RunConfig, run_benchmark

    import_visdia(visdia, tmp_path / "ds")
    report = run_benchmark(tmp_path / "ds", tmp_path / "run", RunConfig("map"))
    a, b = report["spaces"]["meeting-room-1"], report["spaces"]["meeting-room-2"]
    assert a["n"] == 2 and a["T"] is not None
    assert b["n"] == 1 and b["T"] is None and b["not_computable"] == 1
    row = next(r for r in report["items"] if r["type"] == "B")
    assert row["truth"] is None and row["metrics"]["not_computable"] == ["AR", "NS", "T"]
    assert len(row["predictions"]) == 2


def test_nothing_importable_is_an_error(tmp_path, visdia):
    space = visdia / "Meeting_room_I"
    (space / "Type_A.csv").write_text("Question,Ground Truth,First Dialogue Turn\n1,chair 42,Go to the chair.\n")
    with pytest.raises(InputError, match=r"no dialogue could be imported \(.*'chair 42' is not in"):
        import_visdia(space, tmp_path / "out")
