"""The second held-out corpus: current with its geometry, and the map resolver's figures on it."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]


def _load(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def figures():
    bench = _load("grounding_heldout2_bench", ROOT / "benchmarks" / "grounding_heldout2.py")
    return bench.score(bench.load_corpus(HERE / "corpus.jsonl"), "map")


def test_corpus_is_rebuilt_from_geometry(tmp_path):
    sys.path.insert(0, str(HERE))
    try:
        build = _load("heldout2_build", HERE / "build.py")
        build.build(tmp_path)
    finally:
        sys.path.remove(str(HERE))
    assert (tmp_path / "corpus.jsonl").read_text() == (HERE / "corpus.jsonl").read_text()
    for m in (tmp_path / "maps").glob("*.json"):
        assert json.loads(m.read_text()) == json.loads((HERE / "maps" / m.name).read_text())
    items = [json.loads(x) for x in (HERE / "corpus.jsonl").read_text().splitlines()]
    assert len(items) >= 60 and sum(len(i["turns"]) for i in items) >= 150


def test_turn_sets_meet_issue_target(figures):
    assert figures["turn_set_pct"] >= 90.0, figures["failures"][:10]


# Measured unseen on 2026-12-12: 87.8 % targets, 91.5 % sets. Since used to fix general causes,
# so a regression test now (the independent figure is heldout3's).
def test_targets_meet_issue_target(figures):
    assert figures["target_pct"] >= 95.0, figures["failures"][:10]
