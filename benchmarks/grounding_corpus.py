"""Accuracy of the offline map resolver on the hand-written corpus.

    .venv/bin/python benchmarks/grounding_corpus.py [tests/grounding/corpus] [--json] [--failures]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from ambinav.grounding.corpus import score_corpus  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", default=str(ROOT / "tests/grounding/corpus"))
    ap.add_argument("--resolver", default="map")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--failures", action="store_true", help="list the turns that came out wrong")
    a = ap.parse_args()
    r = score_corpus(Path(a.folder), a.resolver)
    if a.json:
        print(json.dumps(r if a.failures else {k: v for k, v in r.items() if k != "failures"}, indent=1))
        return
    print(f"dialogues {r['dialogues']}  turns {r['turns']}  targets {r['targets']}")
    print(f"candidate sets per turn correct: {r['turn_accuracy']:.3f}")
    print(f"target correct:                  {r['target_accuracy']:.3f}")
    if a.failures:
        for f in r["failures"]:
            print(f"  {f['file']} #{f['dialogue']}: {f['text']!r}\n     want {f['want']}\n     got  {f['got']}")


if __name__ == "__main__":
    main()
