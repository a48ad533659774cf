"""generate_dataset on real renders: dataset.json, scenes, sweeps and maps, all paths resolving."""

import json

import pytest

from ambinav.bench.dataset import load_dataset
from ambinav.errors import InputError, NotFoundError
from ambinav.mapping.sweep import load_sweep
from ambinav.sim.scene import load_scene


def test_generated_dataset_is_complete(small_dataset):
    ds = load_dataset(small_dataset / "dataset.json")
    assert [(s, sum(it.space == s for it in ds.items)) for s in ds.spaces()] == [
        ("meeting-room-1", 4), ("meeting-room-2", 4)]
    for it in ds.items:
        scene = load_scene(ds.resolve(it.scene))
        render = ds.resolve(it.render)
        assert (render / "map.yaml").is_file()
        sweep = load_sweep(render / it.snapshot_point)
        assert len(sweep.views) == 8 and sweep.views[0].rgb.shape == (120, 160, 3)
        ids = {o.id for o in scene.objects}
        assert it.target in ids and all(set(t.candidates) <= ids for t in it.turns)
    raw = json.loads((small_dataset / "dataset.json").read_text())
    assert raw["name"] == "visdia-sim" and raw["version"] == 1
    assert set(raw["items"][0]) >= {"id", "space", "scene", "snapshot_point", "type", "target", "turns"}
    assert set(raw["items"][0]["turns"][0]) >= {"text", "candidates"}


def test_bad_dataset_files(tmp_path):
    with pytest.raises(NotFoundError):
        load_dataset(tmp_path / "missing.json")
    p = tmp_path / "d.json"
    p.write_text("{not json")
    with pytest.raises(InputError, match="not valid JSON"):
        load_dataset(p)
    p.write_text(json.dumps({"items": [{"id": "x", "space": "s", "type": "C", "turns": [{"text": "hi"}]}]}))
    with pytest.raises(InputError, match="type must be 'A' or 'B'"):
        load_dataset(p)
    p.write_text(json.dumps({"items": [{"id": "x", "space": "s", "type": "B", "turns": []}]}))
    with pytest.raises(InputError, match="non-empty list"):
        load_dataset(p)


def test_scale_makes_more_items_from_other_seeds(tmp_path, scene_factory):
    from ambinav.bench.generate import generate_dataset

    ds = generate_dataset(tmp_path, 2, width=64, height=48, plan=[("meeting-room-2", "B", 2)],
                          scene_factory=scene_factory)
    assert [it.id for it in ds.items] == ["mr2-b-01", "mr2-b-02", "mr2-s1-b-01", "mr2-s1-b-02"]
    assert {it.scene for it in ds.items} == {"scenes/meeting-room-2.json", "scenes/meeting-room-2-s1.json"}
    assert ds.items[2].extra["seed"] == 1


def test_command_line_errors_are_one_sentence(tmp_path):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "ambinav.cli", "bench", "run", str(tmp_path / "none.json"),
                        "--out", str(tmp_path / "o")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip().startswith("error:") and "no such dataset" in r.stderr
    assert "Traceback" not in r.stderr
