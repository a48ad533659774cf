"""``ambinav mission ...`` end to end on a small room: add, list, cancel, run, goal, bad input."""

import json

import pytest

from ambinav.cli import main
from ambinav.mapping.objectmap import ObjectMap
from ambinav.navigation.sim import SceneWorld, scene_grid

SCENE = {"name": "box", "room": {"polygon": [[0, 0], [6, 0], [6, 4], [0, 4]]},
         "objects": [{"id": "cabinet-1", "category": "cabinet", "position": [3.0, 2.0], "yaw": 0.0,
                      "size": [0.6, 1.0, 1.0]},
                     {"id": "chair-1", "category": "chair", "position": [5.0, 3.0], "yaw": 3.14159}],
         "snapshot_points": [{"id": "p1", "pose": [1.0, 2.0, 0.0]}]}


@pytest.fixture
def room(tmp_path):
    (tmp_path / "scene.json").write_text(json.dumps(SCENE))
    scene_grid(SceneWorld.from_scene(SCENE)).save(tmp_path / "map.yaml")
    ObjectMap.from_dict({"objects": [
        {"id": "cabinet1", "category": "cabinet", "center": [3.0, 2.0, 0.5], "size": [0.6, 1.0, 1.0], "yaw": 0.0},
        {"id": "chair1", "category": "chair", "center": [5.0, 3.0, 0.45], "size": [0.55, 0.55, 0.9],
         "yaw": 3.14159, "front": 3.14159}],
        "snapshot_points": [{"id": "p1", "pose": [1.0, 2.0, 0.0]}]}).save(tmp_path / "objects.json")
    return tmp_path


def run(capsys, *args):
    try:
        main(list(args))
        code = 0
    except SystemExit as e:
        code = e.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_add_list_cancel_run(room, capsys):
    common = ["--map", str(room / "objects.json"), "--grid", str(room / "map.yaml"), "--db", str(room / "m.db")]
    code, out, _ = run(capsys, "mission", "add", "chair1", *common, "--json")
    assert code == 0
    m1 = json.loads(out)
    assert m1["status"] == "scheduled" and m1["goal"][0] < 5.0 - 0.27  # in front of the chair (west)
    code, out, _ = run(capsys, "mission", "add", "cabinet1", *common, "--at", "in 2 hours")
    assert code == 0 and out.startswith("m2 scheduled cabinet1 at ")
    code, out, err = run(capsys, "mission", "add", "chair99", *common)
    assert code == 2 and err == "error: there is no object 'chair99' in the map.\n"
    code, out, err = run(capsys, "mission", "add", "chair1", *common, "--at", "2001-01-01T10:00")
    assert code == 2 and "is in the past" in err and err.count("\n") == 1
    code, out, _ = run(capsys, "mission", "cancel", "m2", "--db", str(room / "m.db"))
    assert out.strip() == "m2: cancelled"
    code, out, _ = run(capsys, "mission", "run", "--db", str(room / "m.db"), "--scene", str(room / "scene.json"),
                       "--until-idle", "--poll", "0.05")
    assert code == 0 and "m1 succeeded chair1: arrived" in out and out.strip().endswith("1 mission(s) run")
    code, out, _ = run(capsys, "mission", "list", "--db", str(room / "m.db"), "--all", "--json")
    rows = {d["id"]: d for d in map(json.loads, out.splitlines())}
    assert {k: v["status"] for k, v in rows.items()} == {"m1": "succeeded", "m2": "cancelled", "m3": "failed"}
    code, out, _ = run(capsys, "mission", "show", "m1", "--db", str(room / "m.db"))
    assert [e["status"] for e in json.loads(out)["events"]] == ["pending", "scheduled", "active", "succeeded"]


def test_goal_command_and_malformed_map(room, capsys):
    code, out, _ = run(capsys, "mission", "goal", "cabinet1", "--map", str(room / "objects.json"),
                       "--grid", str(room / "map.yaml"), "--from", "1,2")
    d = json.loads(out)
    assert code == 0 and d["side"] == "nearest" and d["goal"][0] < 3.0 - 0.3 and d["length"] > 0.5
    (room / "bad.yaml").write_text("image: map.pgm\nresolution: 0.05\norigin: [0, 0]\n")
    code, _, err = run(capsys, "mission", "goal", "cabinet1", "--map", str(room / "objects.json"),
                       "--grid", str(room / "bad.yaml"))
    assert code == 2 and "origin [x, y, yaw]" in err


def _fake_bridge():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).parents[1] / "navigation" / "fake_rosbridge.py"
    spec = importlib.util.spec_from_file_location("fake_rosbridge", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.FakeRosbridge


def test_robot_map_and_sweep_over_rosbridge(tmp_path, capsys):
    from ambinav.mapping.occupancy import OccupancyGrid
    from ambinav.mapping.sweep import load_sweep

    with _fake_bridge()() as b:
        code, out, err = run(capsys, "robot", "map", "--out", str(tmp_path / "map.yaml"), "--port", str(b.port))
        assert code == 0, err
        assert OccupancyGrid.load(tmp_path / "map.yaml").shape == (2, 3)
        code, out, err = run(capsys, "robot", "sweep", "--out", str(tmp_path / "p1"), "--omega", "2",
                             "--port", str(b.port), "--depth", "/camera/depth/image_raw", "--max-turn", "3")
        assert code == 0, err
    sweep = load_sweep(tmp_path / "p1")
    assert len(sweep.views) == 2 and sweep.views[0].mount.height == 1.1


def test_missions_keep_absolute_paths_so_a_runner_elsewhere_finds_them(room, capsys, monkeypatch):
    monkeypatch.chdir(room)
    code, out, err = run(capsys, "mission", "add", "chair1", "--map", "objects.json", "--grid", "map.yaml",
                         "--db", "m.db", "--json")
    assert code == 0, err
    m = json.loads(out)
    assert m["map"] == str(room / "objects.json") and m["grid"] == str(room / "map.yaml")
    monkeypatch.chdir(room.parent)
    code, out, err = run(capsys, "mission", "run", "--db", str(room / "m.db"), "--scene", str(room / "scene.json"),
                         "--until-idle", "--poll", "0.05")
    assert code == 0 and "m1 succeeded chair1" in out, err


@pytest.mark.parametrize("args, message", [
    (["goal", "cabinet1", "--from", "x,y"], "error: --from needs x,y (numbers), got 'x,y'.\n"),
    (["goal", "cabinet1", "--from", "3"], "error: --from needs x,y (numbers), got '3'.\n"),
    (["goal", "cabinet1", "--from", "1,nan"], "error: --from needs x,y (numbers), got '1,nan'.\n"),
    (["run", "--start", "a,b"], "error: --start needs x,y or x,y,yaw_deg (numbers), got 'a,b'.\n"),
    (["add", "cabinet1", "--side", "nan"], "error: --side must be a finite angle in degrees, got nan.\n"),
])
def test_malformed_numbers_are_one_line(room, capsys, args, message):
    files = {"goal": ["--map", str(room / "objects.json"), "--grid", str(room / "map.yaml")],
             "add": ["--map", str(room / "objects.json"), "--grid", str(room / "map.yaml"), "--db", str(room / "m.db")],
             "run": ["--scene", str(room / "scene.json"), "--db", str(room / "m.db"), "--until-idle"]}[args[0]]
    code, _, err = run(capsys, "mission", *args, *files)
    assert code == 2 and err == message


@pytest.mark.parametrize("make, words", [
    (lambda d: d, "is a directory"),
    (lambda d: (d / "scene.json"), "not a mission database"),
    (lambda d: d / "scene.json" / "m.db", "not a directory"),
])
def test_unusable_database_is_one_line(room, capsys, make, words):
    code, _, err = run(capsys, "mission", "list", "--db", str(make(room)))
    assert code == 2 and err.startswith("error: ") and err.count("\n") == 1 and words.lower() in err.lower()


@pytest.mark.parametrize("args, message", [
    (["sweep", "--out", "p1", "--omega", "0"], "error: --omega must be at least 1, got 0.\n"),
    (["sweep", "--out", "p1", "--max-turn", "0"], "error: --max-turn must be a positive turn rate in rad/s, got 0.0.\n"),
    (["sweep", "--out", "p1", "--turn", "wiggle"], "error: --turn must be cmd_vel or spin, got 'wiggle'.\n"),
    (["map", "--out", "map.yaml", "--ros", "3"], "error: --ros must be 1 or 2, got 3.\n"),
])
def test_robot_options_checked_before_connecting(tmp_path, capsys, args, message):
    # port 1: nothing listens; the option error must come first
    code, _, err = run(capsys, "robot", *args[:2], str(tmp_path / args[2]), *args[3:], "--port", "1")
    assert code == 2 and err == message


def test_a_mission_whose_map_is_gone_fails_alone(room, capsys):
    import shutil

    shutil.copy(room / "objects.json", room / "gone.json")
    db = ["--db", str(room / "m.db")]
    for target, omap in (("chair1", "gone.json"), ("cabinet1", "objects.json")):
        code, _, err = run(capsys, "mission", "add", target, "--map", str(room / omap), "--grid", str(room / "map.yaml"),
                           *db)
        assert code == 0, err
    (room / "gone.json").unlink()
    code, out, err = run(capsys, "mission", "run", *db, "--scene", str(room / "scene.json"), "--until-idle",
                         "--poll", "0.05")
    assert code == 0, err
    assert f"m1 failed    chair1: {room / 'gone.json'}: no such object map file." in out
    assert "m2 succeeded cabinet1" in out
