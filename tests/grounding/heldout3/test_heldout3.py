"""The third held-out corpus: its expected sets still follow from the maps' geometry, and the map
resolver meets issue 4's targets on it (target >= 95 %, per-turn sets >= 90 %).

    .venv/bin/pytest -q tests/grounding/heldout3
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

from ambinav.mapping.objectmap import ObjectMap

HERE = Path(__file__).resolve().parent
BENCH = HERE.parents[2] / "benchmarks" / "grounding_heldout3.py"


def _load(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="session")
def corpus() -> list[dict]:
    return [json.loads(line) for line in (HERE / "corpus.jsonl").read_text(encoding="utf-8").splitlines()]


@pytest.fixture(scope="session")
def played(corpus):
    bench = _load(BENCH, "grounding_heldout3_bench")
    return bench.score(bench.load_corpus(HERE / "corpus.jsonl"), "map")


def test_corpus_is_what_the_geometry_script_writes(corpus):
    sys.path.insert(0, str(HERE))
    try:
        build = _load(HERE / "build.py", "heldout3_build")
        assert build.build() == corpus
    finally:
        sys.path.remove(str(HERE))


def test_corpus_size_and_maps(corpus):
    assert len(corpus) >= 60
    assert sum(len(it["turns"]) for it in corpus) >= 150
    maps = {name: ObjectMap.load(HERE / name) for name in {it["map"] for it in corpus}}
    assert all(m.viewpoint() is not None for m in maps.values())
    for it in corpus:
        ids = {o.id for o in maps[it["map"]].objects}
        for turn in it["turns"]:
            assert turn["candidates"] and set(turn["candidates"]) <= ids, (it["id"], turn["text"])
        assert it["turns"][-1]["candidates"] == [it["target"]]


# Measured unseen on 2026-12-12 07:45 UTC at 9ac1b62: target 88.8 % (143/161), sets per turn 91.1 %.
# The resolver's authors then fixed the general causes its misses showed (tests/grounding/
# test_causes.py, round 4), so this corpus was tuned on: a regression test now, no longer held out
# (the independent figure is heldout4's).
def test_map_resolver_target(played):
    assert played["target_pct"] >= 95.0, played["target_pct"]


def test_map_resolver_sets_per_turn(played):
    assert played["turn_set_pct"] >= 90.0, played["turn_set_pct"]
