"""Third held-out accuracy of a resolver, on dialogues its authors have not seen.

    .venv/bin/python benchmarks/grounding_heldout3.py                    # the map resolver
    .venv/bin/python benchmarks/grounding_heldout3.py --json h3.json --failures 80

Plays every dialogue of tests/grounding/heldout3/corpus.jsonl (written by hand over a classroom,
a cafeteria, a meeting room, a hotel lobby and a workshop; expected sets by geometry in
tests/grounding/heldout3/build.py) through DialogueSession from the map's first snapshot point
and prints the correct target %, the correct candidate set per turn %, both per dialogue type,
per phrasing tag and per map, and the failures (utterance, expected, got, what the resolver did
not understand). Issue 4's targets: target >= 95 %, per-turn sets >= 90 %.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import heldout_scoring  # noqa: E402  (the scorer the held-out benchmarks share)
from heldout_scoring import score  # noqa: E402, F401  (for the tests)

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "grounding" / "heldout3" / "corpus.jsonl"


def load_corpus(path: str | Path = CORPUS) -> list[dict]:
    return heldout_scoring.load_corpus(path)


if __name__ == "__main__":
    sys.exit(heldout_scoring.run(CORPUS, __doc__))
