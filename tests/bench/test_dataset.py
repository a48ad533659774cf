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
