"""Second held-out accuracy of a resolver: dialogues written without reading its code or corpora.

    .venv/bin/python benchmarks/grounding_heldout2.py                  # the map resolver
    .venv/bin/python benchmarks/grounding_heldout2.py --json out.json --failures 60

Plays every dialogue of tests/grounding/heldout2/corpus.jsonl (written by hand, expected sets
by geometry in tests/grounding/heldout2/build.py) through DialogueSession and prints the
correct target %, the correct candidate set per turn %, a breakdown per phrasing tag and map,
and the failures (utterance, expected, got). Issue 4's targets: target >= 95 %, per-turn
sets >= 90 %.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import heldout_scoring  # noqa: E402  (the scorer the held-out benchmarks share)
from heldout_scoring import score  # noqa: E402, F401  (for the tests)

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "grounding" / "heldout2" / "corpus.jsonl"


def load_corpus(path: str | Path = CORPUS) -> list[dict]:
    return heldout_scoring.load_corpus(path)


if __name__ == "__main__":
    sys.exit(heldout_scoring.run(CORPUS, __doc__))
