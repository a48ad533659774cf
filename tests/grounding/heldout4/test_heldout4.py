"""The fourth held-out corpus: its maps and expected sets still follow from the rooms and their
geometry, and the map resolver meets issue 4's targets on it (target >= 95 %, per-turn sets >= 90 %).

    .venv/bin/pytest -q tests/grounding/heldout4
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

from ambinav.mapping.objectmap import ObjectMap

HERE = Path(__file__).resolve().parent
BENCH = HERE.parents[2] / "benchmarks" / "grounding_heldout4.py"


def _load(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="session")
def build():
    sys.path.insert(0, str(HERE))
    try:
        yield _load(HERE / "build.py", "heldout4_build")
    finally:
        sys.path.remove(str(HERE))


@pytest.fixture(scope="session")
def corpus() -> list[dict]:
    return [json.loads(line) for line in (HERE / "corpus.jsonl").read_text(encoding="utf-8").splitlines()]


@pytest.fixture(scope="session")
def played():
    bench = _load(BENCH, "grounding_heldout4_bench")
    return bench.score(bench.load_corpus(HERE / "corpus.jsonl"), "map")


def test_maps_are_the_rooms(build):
    rooms = sys.modules["rooms4"].ROOMS
    for name, make in rooms.items():
        on_disk = ObjectMap.load(HERE / "maps" / f"{name}.json").to_dict()
        assert on_disk == ObjectMap.from_dict(make(), name).to_dict(), name


def test_corpus_is_what_the_geometry_script_writes(build, corpus):
    assert build.build() == corpus


def test_corpus_size_and_maps(corpus):
    assert len(corpus) >= 65
    assert sum(len(it["turns"]) for it in corpus) >= 160
    assert len({it["map"] for it in corpus}) == 5
    assert {it["type"] for it in corpus} == {"A", "B"}
    maps = {name: ObjectMap.load(HERE / name) for name in {it["map"] for it in corpus}}
    assert all(m.viewpoint() is not None for m in maps.values())
    for it in corpus:
        ids = {o.id for o in maps[it["map"]].objects}
        for turn in it["turns"]:
            assert turn["candidates"] and set(turn["candidates"]) <= ids, (it["id"], turn["text"])
        assert it["turns"][-1]["candidates"] == [it["target"]]


# Measured blind on 2026-12-12 10:12 UTC at 173b659: target 88.1 % (118/134), sets per turn 88.0 %
# (184/209). The resolver's authors then fixed the general causes its misses showed (tests/grounding/
# test_causes.py, round 6: 99.3 % / 98.1 % after), so this corpus was tuned on: a regression test
# now, no longer held out (a fifth blind corpus is needed for an independent figure).
def test_map_resolver_target(played):
    assert played["target_pct"] >= 95.0, played["target_pct"]


def test_map_resolver_sets_per_turn(played):
    assert played["turn_set_pct"] >= 90.0, played["turn_set_pct"]
