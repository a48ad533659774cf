"""``ambinav bench tokens`` on a small dataset whose map names its sweep."""

import json

import pytest

from ambinav.cli import main
from ambinav.mapping.sweep import save_sweep
from ambinav.vlm.bench_tokens import token_report


@pytest.fixture(scope="module")
def dataset(tmp_path_factory, kit):
    root = tmp_path_factory.mktemp("visdia")
    omap, sweep = kit.make_room()
    save_sweep(sweep, root / "room" / "p1")
    omap.extra["sweeps"] = ["p1"]  # relative to the map file
    omap.save(root / "room" / "objects.json")
    items = [
        {"id": "b1", "space": "room", "map": "room/objects.json", "snapshot_point": "p1", "type": "B",
         "target": "chair4", "turns": [
             {"text": "Please go to the chair.", "candidates": ["chair1", "chair2", "chair3", "chair4"]},
             {"text": "A black one.", "candidates": ["chair1", "chair4"]},
             {"text": "The one behind you.", "candidates": ["chair4"]}]},
        {"id": "a1", "space": "room", "map": "room/objects.json", "snapshot_point": "p1", "type": "A",
         "target": "chair2", "turns": [
             {"text": "Go to the red chair at the table.", "candidates": ["chair2"]},
             {"text": "It is next to the table.", "candidates": ["chair2"]}]},
    ]
    path = root / "dataset.json"
    path.write_text(json.dumps({"name": "tiny", "version": 1, "items": items}))
    return path


def test_focused_is_cheaper_and_still_shows_the_target(dataset, tmp_path):
    r = token_report(dataset, cache=tmp_path)
    multi, focused = r["strategies"]["multi"], r["strategies"]["focused"]
    assert r["dialogues"] == 2 and multi["turns"] == focused["turns"] == 5
    # multi: every turn re-sends the 8 views at high detail, 255 tokens each (320 x 240: one tile)
    assert multi["image_tokens"] == 5 * 8 * 255 and multi["per_dialogue"] == 5 * 8 * 255 / 2
    assert focused["target_shown"] == 1.0 and multi["target_shown"] == 1.0
    assert focused["failed_turns"] == 0 and multi["failed_turns"] == 0
    assert r["ratio"] >= 4 and r["ratio"] == pytest.approx(multi["image_tokens"] / focused["image_tokens"], rel=1e-3)
    assert multi["requests"] == 5 + 2  # one per turn plus each dialogue's mission parse


def test_command_prints_json(dataset, tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        main(["bench", "tokens", str(dataset), "--json", "--cache", str(tmp_path)])
    assert e.value.code == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["strategies"]) == {"multi", "focused"} and out["ratio"] >= 4
    assert {"image_tokens", "per_dialogue"} <= set(out["strategies"]["focused"])


def test_command_bad_dataset(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        main(["bench", "tokens", str(tmp_path / "nope.json")])
    assert e.value.code == 2 and "no such dataset" in capsys.readouterr().err


def test_command_compares_any_strategies(dataset, tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        main(["bench", "tokens", str(dataset), "--strategy", "grid", "--strategy", "sequential",
              "--cache", str(tmp_path)])
    out = capsys.readouterr().out
    assert e.value.code == 0 and "grid" in out and "sequential" in out and "ratio" not in out
    with pytest.raises(SystemExit) as e:
        main(["bench", "tokens", str(dataset), "--strategy", "mosaic"])
    assert e.value.code == 2 and "unknown strategy" in capsys.readouterr().err
