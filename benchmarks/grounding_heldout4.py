"""Fourth held-out accuracy of a resolver, on dialogues its authors have not seen.

    .venv/bin/python benchmarks/grounding_heldout4.py                    # the map resolver
    .venv/bin/python benchmarks/grounding_heldout4.py --failures 80 --json h4.json

Plays every dialogue of tests/grounding/heldout4/corpus.jsonl (written by hand over an office, a
classroom and a meeting room from the scene generator, a library reading room and a home kitchen
with a living room; expected sets by geometry in tests/grounding/heldout4/build.py) through
DialogueSession from each map's first snapshot point. Prints the correct target % (the dialogue
ends on exactly its target), the correct candidate set per turn % (the set equals the expected one
exactly), both per dialogue type, per map and per phrasing tag, then the failures grouped by the
phrasing they test. Issue 4's targets: target >= 95 %, per-turn sets >= 90 %.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import heldout_scoring  # noqa: E402  (the scorer the held-out benchmarks share)
from heldout_scoring import score  # noqa: E402, F401  (for the tests)

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "grounding" / "heldout4" / "corpus.jsonl"


def load_corpus(path: str | Path = CORPUS) -> list[dict]:
    return heldout_scoring.load_corpus(path)


if __name__ == "__main__":
    sys.exit(heldout_scoring.run(CORPUS, __doc__))
