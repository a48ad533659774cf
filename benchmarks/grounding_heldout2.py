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

import argparse
import json
import sys
import time
from collections import defaultdict
from pathlib import Path

from ambinav.dialogue.session import DialogueSession
from ambinav.mapping.objectmap import ObjectMap

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "grounding" / "heldout2" / "corpus.jsonl"


def load_corpus(path: str | Path = CORPUS) -> list[dict]:
    path = Path(path)
    items = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
    for it in items:
        it["map"] = str((path.parent / it["map"]).resolve())
    return items


def score(items: list[dict], resolver: str = "map") -> dict:
    """Play every item; a turn is right when its candidate set equals the expected one exactly."""
    maps: dict[str, ObjectMap] = {}
    turns_ok = turns_n = targets_ok = 0
    per_tag: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    per_map: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    failures = []
    t0 = time.perf_counter()
    for it in items:
        omap = maps.setdefault(it["map"], ObjectMap.load(it["map"]))
        session = DialogueSession(omap, resolver=resolver)
        for k, turn in enumerate(it["turns"]):
            res = session.turn(turn["text"])
            got = sorted(res.candidates)
            ok = got == sorted(turn["candidates"])
            turns_ok += ok
            turns_n += 1
            per_map[Path(it["map"]).stem][0] += ok
            per_map[Path(it["map"]).stem][1] += 1
            for tag in it["tags"]:
                per_tag[tag][0] += ok
                per_tag[tag][1] += 1
            if not ok:
                failures.append({"id": it["id"], "map": Path(it["map"]).stem, "turn": k + 1,
                                 "text": turn["text"], "tags": it["tags"], "expected": turn["candidates"],
                                 "got": got, "not_understood": list(res.not_understood),
                                 "reply": (res.reply or "")[:160]})
        targets_ok += session.target == it["target"]
    return {
        "resolver": resolver, "dialogues": len(items), "turns": turns_n,
        "target_pct": round(100.0 * targets_ok / max(1, len(items)), 1),
        "turn_set_pct": round(100.0 * turns_ok / max(1, turns_n), 1),
        "per_tag": {k: {"ok": v[0], "n": v[1]} for k, v in sorted(per_tag.items())},
        "per_map": {k: {"ok": v[0], "n": v[1]} for k, v in sorted(per_map.items())},
        "seconds": round(time.perf_counter() - t0, 2),
        "failures": failures,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolver", default="map")
    ap.add_argument("--corpus", default=str(CORPUS))
    ap.add_argument("--failures", type=int, default=30, help="how many failures to print")
    ap.add_argument("--json", help="write the figures and all failures here")
    args = ap.parse_args(argv)
    r = score(load_corpus(args.corpus), args.resolver)
    print(f"resolver {r['resolver']}: {r['dialogues']} dialogues, {r['turns']} turns, {r['seconds']} s")
    print(f"correct target       {r['target_pct']:5.1f} %   (issue 4: >= 95 %)")
    print(f"correct set per turn {r['turn_set_pct']:5.1f} %   (issue 4: >= 90 %)")
    print("per tag (turns right / turns):")
    for tag, v in r["per_tag"].items():
        print(f"  {tag:16s} {v['ok']:3d}/{v['n']:3d}")
    print("per map:", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r["per_map"].items()))
    print(f"failures ({len(r['failures'])}):")
    for f in r["failures"][:args.failures]:
        print(f"  {f['id']} t{f['turn']} [{f['map']}] {f['text']!r}: expected {f['expected']}, got {f['got']}"
              + (f"; not understood {f['not_understood']}" if f["not_understood"] else ""))
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
