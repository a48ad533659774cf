"""The hand-written corpus: correct target >= 95 %, correct candidate set per turn >= 90 %."""

from pathlib import Path

from ambinav.grounding.corpus import load_corpus, score_corpus

CORPUS = Path(__file__).parent / "corpus"


def test_corpus_is_large_and_covers_the_five_spaces():
    dialogues = load_corpus(CORPUS)
    assert sum(len(d["turns"]) for d in dialogues) >= 300
    files = {d["file"] for d in dialogues}
    for space in ("meeting-room-1", "office", "meeting-room-2", "classroom", "cafeteria"):
        assert f"{space}.yaml" in files


def test_corpus_accuracy():
    r = score_corpus(CORPUS)
    assert r["target_accuracy"] >= 0.95, r["failures"][:5]
    assert r["turn_accuracy"] >= 0.90, r["failures"][:5]
