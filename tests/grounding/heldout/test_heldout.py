"""The map resolver on the held-out corpus (dialogues its author never saw).

The figures come from benchmarks/grounding_heldout.py; issue 4 asks for a correct target in
>= 95 % of the dialogues and a correct candidate set in >= 90 % of the turns.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

from ambinav.mapping.objectmap import ObjectMap

HERE = Path(__file__).parent
ROOT = HERE.parents[2]


def _load(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def bench():
    return _load("grounding_heldout_bench", ROOT / "benchmarks" / "grounding_heldout.py")


@pytest.fixture(scope="module")
def items(bench):
    return bench.load_corpus(HERE / "corpus.jsonl")


@pytest.fixture(scope="module")
def figures(bench, items):
    return bench.score(items, "map")


def test_corpus_is_big_enough_and_every_dialogue_ends_on_one_target(items):
    assert len(items) >= 60
    assert sum(len(it["turns"]) for it in items) >= 150
    for it in items:
        omap = ObjectMap.load(it["map"])
        ids = {o.id for o in omap.objects}
        assert omap.viewpoint() is not None
        assert it["turns"][-1]["candidates"] == [it["target"]]
        for t in it["turns"]:
            assert t["candidates"] and set(t["candidates"]) <= ids, (it["id"], t["text"])


def test_corpus_matches_its_geometry():
    """corpus.jsonl is what dialogues.py computes from the maps (rerun it after editing)."""
    sys.path.insert(0, str(HERE))
    try:
        dialogues = _load("heldout_dialogues", HERE / "dialogues.py")
        fresh = dialogues.expected()
    finally:
        sys.path.remove(str(HERE))
    stored = [json.loads(line) for line in (HERE / "corpus.jsonl").read_text().splitlines() if line.strip()]
    assert fresh == stored


def test_every_turn_is_played_and_answered(figures, items):
    assert figures["turns"] == sum(len(it["turns"]) for it in items)
    assert figures["turns_without_reply"] == 0


# Measured unseen on 2026-12-12: target 81.8 %, sets per turn 87.0 %. The resolver's authors then
# fixed the general causes this corpus showed, so it is a regression test now, no longer held out
# (the independent figure is heldout3's).


def test_target_rate_meets_issue_4(figures):
    assert figures["target_pct"] >= 95.0, figures["failures"][:5]


def test_turn_set_rate_meets_issue_4(figures):
    assert figures["turn_set_pct"] >= 90.0, figures["failures"][:5]
