import json
import os

import pytest

from ambinav.cli import main
from ambinav.mapping.sweep import save_sweep


def run(argv, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    out = capsys.readouterr()
    return e.value.code, out.out, out.err


@pytest.fixture(scope="module")
def render_dir(tmp_path_factory, synth):
    root = tmp_path_factory.mktemp("render")
    save_sweep(synth.make_sweep(synth.MEETING), root / "p1")
    scene = {"room": {"polygon": [[0, 0], [8, 0], [8, 6.5], [0, 6.5]]},
             "objects": [{"id": b.scene_id, "category": b.scene_id.rsplit("-", 1)[0], "position": list(b.center)}
                         for b in synth.MEETING]}
    (root / "scene.json").write_text(json.dumps(scene))
    return root


def test_map_then_map_error(render_dir, tmp_path, capsys):
    out = tmp_path / "map"
    code, stdout, _ = run(["map", str(render_dir), "--out", str(out)], capsys)
    assert code in (0, None) and "objects from 1 sweep" in stdout
    objects = json.loads((out / "objects.json").read_text())
    assert len(objects["objects"]) == 6 and objects["projection"] == "pinhole"
    assert (out / "map_objects.png").is_file() and (out / "marked_p1_0.png").is_file()
    assert len(list(out.glob("marked_p1_*.png"))) == 8
    code, stdout, _ = run(["map-error", str(out / "objects.json"), str(render_dir / "scene.json"), "--json"], capsys)
    res = json.loads(stdout)
    assert {"mean", "std", "min", "max", "found", "n", "by_category"} <= set(res)
    assert res["found"] == 1.0 and res["mean"] < 0.06
    code, stdout, _ = run(["map-error", str(out / "objects.json"), str(render_dir / "scene.json")], capsys)
    assert "Mean Error (m)" in stdout


def test_empty_dir_and_unknown_names_are_one_line_errors(tmp_path, render_dir, capsys):
    (tmp_path / "empty").mkdir()
    for argv in (["map", str(tmp_path / "empty"), "--out", str(tmp_path / "o")],
                 ["map", str(tmp_path / "nowhere"), "--out", str(tmp_path / "o")],
                 ["map", str(render_dir), "--projection", "fisheye", "--out", str(tmp_path / "o")],
                 ["map", str(render_dir), "--detector", "nope", "--out", str(tmp_path / "o")]):
        code, _, err = run(argv, capsys)
        assert code == 2 and err.startswith("error: ") and len(err.strip().splitlines()) == 1


def test_sweep_json_naming_missing_files_is_a_warning(tmp_path, render_dir, capsys):
    import shutil

    sweep = tmp_path / "p1"
    shutil.copytree(render_dir / "p1", sweep)
    (sweep / "rgb_3.png").unlink()
    out = tmp_path / "map"
    code, _, err = run(["map", str(sweep), "--out", str(out)], capsys)
    assert code in (0, None) and "rgb_3.png is missing" in err
    assert any("rgb_3.png" in w for w in json.loads((out / "objects.json").read_text())["warnings"])


def test_map_records_its_sweeps_relative_to_objects_json(render_dir, tmp_path, capsys, monkeypatch):
    import shutil

    from ambinav.mapping.objectmap import ObjectMap
    from ambinav.mapping.sweep import load_sweep

    out = tmp_path / "map"
    run(["map", str(render_dir), "--out", str(out)], capsys)
    raw = json.loads((out / "objects.json").read_text())
    assert raw["sweeps"] == [os.path.relpath(render_dir / "p1", out)]
    # Moved together with its sweeps and read from elsewhere, the map still finds its views.
    moved = tmp_path / "moved"
    shutil.copytree(render_dir, moved / "render")
    shutil.copytree(out, moved / "map")
    monkeypatch.chdir(tmp_path)
    raw["sweeps"] = [os.path.join("..", "render", "p1")]
    (moved / "map" / "objects.json").write_text(json.dumps(raw))
    omap = ObjectMap.load(moved / "map" / "objects.json")
    (path,) = omap.extra["sweeps"]  # as the vlm resolver reads them
    sweep = load_sweep(path)
    assert sweep.id == "p1" and len(sweep.views) == 8


def test_map_error_refuses_unknown_categories_and_bad_radius(render_dir, tmp_path, capsys):
    out = tmp_path / "map"
    run(["map", str(render_dir), "--out", str(out)], capsys)
    args = ["map-error", str(out / "objects.json"), str(render_dir / "scene.json")]
    code, _, err = run([*args, "--categories", "chair,piano"], capsys)
    assert code == 2 and err.startswith("error: ") and "piano" in err and "chair" in err.split(";")[1]
    assert len(err.strip().splitlines()) == 1
    for r in ("-1", "0", "nan"):
        code, _, err = run([*args, "--radius", r], capsys)
        assert code == 2 and "--radius" in err and len(err.strip().splitlines()) == 1
    code, stdout, _ = run([*args, "--categories", "Chair", "--json"], capsys)
    assert code in (0, None) and set(json.loads(stdout)["by_category"]) == {"chair"}
