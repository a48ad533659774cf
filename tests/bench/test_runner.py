"""bench run end to end on real renders: Level-1 maps, the map resolver, report, cache and resume."""

import json

import numpy as np
import pytest

from ambinav.bench import metrics
from ambinav.bench.dataset import load_dataset
from ambinav.bench.runner import RunConfig, run_benchmark, scene_id_map
from ambinav.errors import InputError
from ambinav.mapping.objectmap import MapObject, ObjectMap


@pytest.fixture(scope="session")
def fixed_run(small_dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    return out, run_benchmark(small_dataset, out, RunConfig("map", "sim"))


def test_report_holds_what_is_needed_to_recompute_the_metrics(fixed_run, small_dataset):
    out, report = fixed_run
    ds = load_dataset(small_dataset)
    assert set(report["spaces"]) == {"meeting-room-1", "meeting-room-2"}
    a, b = report["spaces"]["meeting-room-1"], report["spaces"]["meeting-room-2"]
    assert a["type"] == "A" and a["n"] == 4 and {"SR", "AS", "T"} <= set(a)
    assert b["type"] == "B" and b["n"] == 4 and {"AR", "NS", "T"} <= set(b)
    items = {it.id: it for it in ds.items}
    for row in report["items"]:
        item = items[row["id"]]
        assert len(row["predictions"]) == len(item.turns) and row["truth"] == item.truth
        if row["type"] == "A":
            m = metrics.item_a(row["predictions"], row["target"], k=len(row["truth"]))
        else:
            m = metrics.item_b(row["predictions"], row["truth"], row["target"])
        assert m["T"] == pytest.approx(row["metrics"]["T"], abs=1e-4)
    mean_t = np.mean([r["metrics"]["T"] for r in report["items"] if r["space"] == "meeting-room-2"])
    assert b["T"] == pytest.approx(mean_t, abs=1e-3)
    # predictions are scene ids, like the truth
    scene_ids = {o["id"] for o in json.loads((small_dataset / "scenes" / "meeting-room-1.json").read_text())["objects"]}
    assert all(set(p) <= scene_ids for r in report["items"] for p in r["predictions"])
    # Level-1 error per space, over the objects the robot could see
    l1 = report["level1"]["meeting-room-1"]
    assert l1["found_share"] > 0.8 and 0 <= l1["min"] <= l1["mean"] <= l1["max"] < 0.5
    for name in ("report.json", "report.md", "scores.png", "level1_errors.png"):
        assert (out / name).is_file()
    md = (out / "report.md").read_text()
    assert "meeting-room-1" in md and "0.667" in md  # beside the paper's GPT-4o T


def test_an_interrupted_run_resumes(fixed_run, small_dataset):
    out, report = fixed_run
    cached = sorted((out / "items").glob("*.json"))
    assert len(cached) == 8
    stamps = {p.name: p.stat().st_mtime_ns for p in cached}
    cached[0].unlink()  # as if the run had stopped before this item
    cached[1].write_text('{"id": "half-writ')  # or while writing this one
    again = run_benchmark(small_dataset, out, RunConfig("map", "sim"))
    changed = {p.name for p in (out / "items").glob("*.json") if p.stat().st_mtime_ns != stamps.get(p.name)}
    assert changed == {cached[0].name, cached[1].name}
    assert again["spaces"] == report["spaces"]


def test_a_regenerated_dataset_is_played_again(fixed_run, small_dataset, tmp_path):
    import shutil

    out, report = fixed_run
    data, runs = tmp_path / "data", tmp_path / "runs"
    shutil.copytree(small_dataset, data)
    shutil.copytree(out, runs)
    ds = json.loads((data / "dataset.json").read_text())
    ds["items"][0]["turns"][-1]["text"] = "Hmm, the one nobody has mentioned yet."
    (data / "dataset.json").write_text(json.dumps(ds))
    stamps = {p.name: p.stat().st_mtime_ns for p in (runs / "items").glob("*.json")}
    again = run_benchmark(data, runs, RunConfig("map", "sim"))
    changed = {p.name for p in (runs / "items").glob("*.json") if p.stat().st_mtime_ns != stamps[p.name]}
    assert changed == {f"{ds['items'][0]['id']}.json"}  # the edited item only, from the cached map
    row = next(r for r in again["items"] if r["id"] == ds["items"][0]["id"])
    assert row["texts"][-1] == "Hmm, the one nobody has mentioned yet."


def test_lambdas_apply_without_replaying(fixed_run, small_dataset):
    out, report = fixed_run
    other = run_benchmark(small_dataset, out, RunConfig("map", "sim", lambdas={"lambda_ar": 1.0, "lambda_ns": 0.0}))
    b = other["spaces"]["meeting-room-2"]
    assert b["T"] == pytest.approx(b["AR"], abs=1e-3)


def test_interactive_mode_reports_turns(small_dataset, tmp_path):
    report = run_benchmark(small_dataset, tmp_path, RunConfig("map", "sim", mode="interactive", max_turns=4))
    inter = report["interactive"]
    assert set(inter) == {"meeting-room-1", "meeting-room-2"}
    for s in inter.values():
        assert s["n"] == 4 and 0 <= s["success_rate"] <= 1 and 0 <= s["fixed_success_rate"] <= 1
        assert s["mean_turns"] is None or 1 <= s["mean_turns"] <= 4
    rows = [r["interactive"] for r in report["items"]]
    assert all(len(r["predictions"]) <= 4 and (r["turns"] is None) != r["success"] for r in rows)
    assert "Interactive" in (tmp_path / "report.md").read_text()


def test_scene_id_map_uses_masks_then_distance():
    omap = ObjectMap([MapObject("chair1", "chair", np.array([1.0, 1.0, 0.4]), extra={"scene_id": "chair-9"}),
                      MapObject("chair2", "chair", np.array([3.1, 0.0, 0.4])),
                      MapObject("chair3", "chair", np.array([6.0, 6.0, 0.4]))])
    truth = {"chair-9": np.array([1.0, 1.2]), "chair-2": np.array([3.0, 0.2])}
    assert scene_id_map(omap, truth) == {"chair1": "chair-9", "chair2": "chair-2", "chair3": "?chair3"}


def test_bad_run_options():
    with pytest.raises(InputError, match="unknown mode"):
        RunConfig(mode="chatty")
    with pytest.raises(InputError, match="unknown projection"):
        RunConfig(projection="fisheye")
    with pytest.raises(InputError, match="unknown weight"):
        RunConfig(lambdas={"lambda_x": 1})


@pytest.mark.parametrize("kw, words", [
    ({"lambdas": {"lambda_sr": 2.0}}, "--lambda-sr must be between 0 and 1"),
    ({"lambdas": {"lambda_ns": float("nan")}}, "--lambda-ns must be between 0 and 1"),
    ({"mode": "interactive", "max_turns": 0}, "--max-turns must be at least 1"),
])
def test_out_of_range_run_options(kw, words):
    with pytest.raises(InputError, match=words):
        RunConfig(**kw)


def test_an_empty_dataset_is_refused(tmp_path):
    (tmp_path / "dataset.json").write_text(json.dumps({"name": "none", "version": 1, "items": []}))
    with pytest.raises(InputError, match="has no items"):
        run_benchmark(tmp_path, tmp_path / "out")


def test_an_unknown_snapshot_point_fails_that_item_only(fixed_run, small_dataset, tmp_path):
    import shutil

    out, report = fixed_run
    data, runs = tmp_path / "data", tmp_path / "runs"
    shutil.copytree(small_dataset, data)
    shutil.copytree(out, runs)
    ds = json.loads((data / "dataset.json").read_text())
    ds["items"][0]["snapshot_point"] = "p9"
    (data / "dataset.json").write_text(json.dumps(ds))
    again = run_benchmark(data, runs, RunConfig("map", "sim"))
    rows = {r["id"]: r for r in again["items"]}
    bad = rows[ds["items"][0]["id"]]
    assert "snapshot point 'p9' is not in its scene" in bad["error"]
    assert all("error" not in r for i, r in rows.items() if i != ds["items"][0]["id"])
