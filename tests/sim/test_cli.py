"""``ambinav sim render`` / ``sim generate`` through the real command line entry point."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ambinav.cli import main
from ambinav.mapping.sweep import load_sweep


def _run(argv, capsys) -> tuple[int, str, str]:
    try:
        main(argv)
        code = 0
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else 1
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def _break(room: dict, case: str) -> dict:
    objs = room["objects"]
    if case == "unknown category":
        objs[1]["category"] = "spaceship"
    elif case == "overlap":
        objs[2]["position"] = [3.2, 2.6]  # onto chair-1
    elif case == "outside":
        objs[7]["position"] = [7.3, 1.2]
    elif case == "point in furniture":
        room["snapshot_points"][0]["pose"] = [3.5, 3.4, 0.0]
    elif case == "missing field":
        del objs[6]["position"]
    elif case == "bad number":
        objs[0]["size"] = [1.8, "wide", 0.75]
    elif case == "unknown support":
        objs[4]["on"] = "table-9"
    elif case == "window off the wall":
        objs[9]["position"] = [3.5, 2.0]
    return room


BAD = [  # (case, words the one-line error must contain)
    ("unknown category", ["chair-1", "category", "spaceship"]),
    ("overlap", ["chair-2", "chair-1", "overlaps"]),
    ("outside", ["cabinet-1", "outside"]),
    ("point in furniture", ["p1", "table-1"]),
    ("missing field", ["sofa-1", "position", "missing"]),
    ("bad number", ["table-1", "size"]),
    ("unknown support", ["cup-1", "on", "table-9"]),
    ("window off the wall", ["window-1", "wall"]),
]


@pytest.mark.parametrize("case, words", BAD, ids=[c for c, _ in BAD])
def test_bad_scene_gives_one_line_and_exit_2(case, words, room_dict, tmp_path, capsys):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(_break(room_dict, case)))
    code, out, err = _run(["sim", "render", str(path), "--out", str(tmp_path / "out")], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for w in words:
        assert w in lines[0], lines[0]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("text, words", [
    ('{"room": {"polygon": [[0,0],[4,0],[4,4]]}, "objects": [', ["not valid JSON", "line 1"]),
    ("[1, 2, 3]", ["expected a JSON object"]),
    ('{"objects": []}', ["room", "missing"]),
    ("\xff\xfe", ["UTF-8"]),
])
def test_malformed_file_gives_one_line(text, words, tmp_path, capsys):
    path = tmp_path / "scene.json"
    path.write_bytes(text.encode("latin-1"))
    code, _, err = _run(["sim", "render", str(path), "--out", str(tmp_path / "out")], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    for w in words:
        assert w in err


def test_missing_scene_file(tmp_path, capsys):
    code, _, err = _run(["sim", "render", str(tmp_path / "nope.json"), "--out", str(tmp_path)], capsys)
    assert code == 2 and "no such scene file" in err


def test_render_command_writes_sweeps_maps_and_sheets(room_dict, tmp_path, capsys):
    room_dict["snapshot_points"] = room_dict["snapshot_points"][:1]
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(room_dict))
    out = tmp_path / "out"
    code, stdout, err = _run(["sim", "render", str(path), "--out", str(out), "--omega", "4", "--width", "96",
                              "--height", "72", "--no-noise"], capsys)
    assert code == 0, err
    sweep = load_sweep(out / "p1")
    assert len(sweep.views) == 4 and sweep.views[0].rgb.shape == (72, 96, 3)
    assert np.diff([v.pose.yaw for v in sweep.views]) == pytest.approx([np.pi / 2] * 3)
    for name in ("map.yaml", "map.pgm", "map_gt.yaml", "map_gt.pgm", "contact_p1.png", "contact.png"):
        assert (out / name).is_file(), name
    assert str(out / "p1") in stdout


def test_render_rejects_bad_options(room_dict, tmp_path, capsys):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(room_dict))
    code, _, err = _run(["sim", "render", str(path), "--out", str(tmp_path / "o"), "--omega", "0"], capsys)
    assert code == 2 and "omega" in err
    code, _, err = _run(["sim", "render", str(path), "--out", str(tmp_path / "o"), "--width", "5"], capsys)
    assert code == 2 and "image size" in err
    code, _, err = _run(["sim", "render", str(path), "--out", str(tmp_path / "o"), "--cam-height", "nan"], capsys)
    assert code == 2 and "camera height" in err
    code, _, err = _run(["sim", "render", str(path), "--out", str(tmp_path / "o"), "--pitch", "2"], capsys)
    assert code == 2 and "pitch" in err


def test_render_into_a_file_path_is_a_user_error(room_dict, tmp_path, capsys):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(room_dict))
    code, _, err = _run(["sim", "render", str(path), "--out", str(path)], capsys)
    assert code == 2 and "not a directory" in err


def test_generate_command_writes_a_valid_scene(tmp_path, capsys):
    pytest.importorskip("ambinav.sim.generate")
    from ambinav.sim.scene import load_scene

    code, stdout, err = _run(["sim", "generate", "--space", "meeting-room-2", "--seed", "1", "--out",
                              str(tmp_path)], capsys)
    assert code == 0, err
    scene = load_scene(tmp_path / "scene.json")
    assert len(scene.snapshot_points) == 3
    code, _, err = _run(["sim", "generate", "--space", "moon-base", "--out", str(tmp_path)], capsys)
    assert code == 2 and "moon-base" in err


def test_render_over_an_old_folder_and_map_refuses_mixed_scenes(tmp_path, room_dict, capsys):
    import shutil

    out = tmp_path / "render"
    first = tmp_path / "first.json"
    first.write_text(json.dumps(room_dict))  # points p1, p2
    small = ["--width", "48", "--height", "36", "--omega", "2", "--no-noise"]
    assert _run(["sim", "render", str(first), "--out", str(out), *small], capsys)[0] == 0
    assert (out / "p2" / "sweep.json").is_file()
    kept = tmp_path / "old_p2"
    shutil.copytree(out / "p2", kept)
    other = dict(room_dict, name="other-room", snapshot_points=room_dict["snapshot_points"][:1])
    second = tmp_path / "second.json"
    second.write_text(json.dumps(other))
    (out / "robot").mkdir()
    (out / "robot" / "sweep.json").write_text(json.dumps({"id": "robot"}))  # not rendered: not ours
    assert _run(["sim", "render", str(second), "--out", str(out), *small], capsys)[0] == 0
    # the earlier scene's p2 is gone, and p1 says which scene it shows
    assert not (out / "p2").exists() and not (out / "contact_p2.png").exists()
    assert (out / "robot" / "sweep.json").is_file()
    shutil.rmtree(out / "robot")
    meta = json.loads((out / "p1" / "sweep.json").read_text())
    assert meta["scene"] == "other-room" and len(meta["scene_hash"]) == 12
    shutil.copytree(kept, out / "p2")  # a leftover the user put back by hand
    code, _, err = _run(["map", str(out), "--out", str(tmp_path / "map")], capsys)
    assert code == 2 and err.startswith("error: ") and len(err.strip().splitlines()) == 1
    assert "'other-room'" in err and "'test-room'" in err and "--allow-mixed" in err
    code, stdout, _ = _run(["map", str(out), "--out", str(tmp_path / "map"), "--allow-mixed"], capsys)
    assert code == 0 and "from 2 sweep(s)" in stdout
    # same name, another version of the scene (moved chair): refused too
    shutil.rmtree(out / "p2")
    room_dict["objects"][1]["position"] = [2.6, 2.4]
    room_dict["name"] = "other-room"
    third = tmp_path / "third.json"
    third.write_text(json.dumps(room_dict))
    assert _run(["sim", "render", str(third), "--out", str(tmp_path / "v2"), *small], capsys)[0] == 0
    code, _, err = _run(["map", str(out / "p1"), str(tmp_path / "v2" / "p2"), "--out", str(tmp_path / "m2")],
                        capsys)
    assert code == 2 and "different versions of scene 'other-room'" in err
