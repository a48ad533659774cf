"""Held-out accuracy of a resolver on dialogues its author never saw.

    .venv/bin/python benchmarks/grounding_heldout.py                 # the map resolver
    .venv/bin/python benchmarks/grounding_heldout.py --json out.json --failures 40

Plays every dialogue of tests/grounding/heldout/corpus.jsonl (written by hand, expected sets
by geometry: tests/grounding/heldout/dialogues.py) through DialogueSession and prints
the correct target %, the correct candidate set per turn %, a breakdown per relation
and the failures (utterance, expected, got). Issue 4's targets: target >= 95 %,
per-turn sets >= 90 %.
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

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "grounding" / "heldout" / "corpus.jsonl"


def load_corpus(path: str | Path = CORPUS) -> list[dict]:
    path = Path(path)
    items = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
    for it in items:
        it["map"] = str((path.parent / it["map"]).resolve())
    return items


def score(items: list[dict], resolver: str = "map") -> dict:
    """Play every item; return the figures and the failures.

    A turn is correct when the resolver's candidate set equals the expected one; an item's
    target is correct when the single remaining candidate after the last turn is the target.
    """
    maps: dict[str, ObjectMap] = {}
    turns_ok = turns_n = targets_ok = silent = 0
    per_rel: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    per_map: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    failures = []
    t0 = time.perf_counter()
    for it in items:
        omap = maps.setdefault(it["map"], ObjectMap.load(it["map"]))
        session = DialogueSession(omap, resolver=resolver, viewpoint=omap.viewpoint())
        for k, turn in enumerate(it["turns"]):
            res = session.turn(turn["text"])
            got = sorted(res.candidates)
            silent += not (res.reply or "").strip()
            ok = got == sorted(turn["candidates"])
            turns_ok += ok
            turns_n += 1
            for rel in turn["relations"]:
                per_rel[rel][0] += ok
                per_rel[rel][1] += 1
            space = Path(it["map"]).stem
            per_map[space][0] += ok
            per_map[space][1] += 1
            if not ok:
                failures.append({"id": it["id"], "turn": k + 1, "text": turn["text"],
                                 "relations": turn["relations"], "expected": turn["candidates"],
                                 "got": got, "not_understood": list(res.not_understood),
                                 "reply": res.reply[:200]})
        targets_ok += session.target == it["target"]
    return {
        "resolver": resolver, "dialogues": len(items), "turns": turns_n,
        "target_pct": round(100.0 * targets_ok / max(1, len(items)), 1),
        "turn_set_pct": round(100.0 * turns_ok / max(1, turns_n), 1),
        "per_relation": {k: {"ok": v[0], "n": v[1]} for k, v in sorted(per_rel.items())},
        "per_map": {k: {"ok": v[0], "n": v[1]} for k, v in sorted(per_map.items())},
        "turns_without_reply": silent,
        "seconds": round(time.perf_counter() - t0, 2),
        "failures": failures,
    }


def _short(ids: list[str], n: int = 6) -> str:
    return "[" + ", ".join(ids[:n]) + (f", ... {len(ids)} in all" if len(ids) > n else "") + "]"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--corpus", default=str(CORPUS))
    ap.add_argument("--resolver", default="map")
    ap.add_argument("--failures", type=int, default=1000, help="how many failures to list")
    ap.add_argument("--json", help="write the figures and failures as JSON here")
    args = ap.parse_args(argv)
    out = score(load_corpus(args.corpus), args.resolver)
    print(f"held-out corpus: {out['dialogues']} dialogues, {out['turns']} turns, "
          f"resolver {out['resolver']!r}, {out['seconds']} s")
    print(f"correct target:          {out['target_pct']:5.1f} %   (issue 4: >= 95 %)")
    print(f"correct set per turn:    {out['turn_set_pct']:5.1f} %   (issue 4: >= 90 %)")
    print("per relation (turns correct / turns):")
    for rel, v in out["per_relation"].items():
        print(f"  {rel:16s} {v['ok']:3d} / {v['n']:3d}")
    print("per map:")
    for space, v in out["per_map"].items():
        print(f"  {space:16s} {v['ok']:3d} / {v['n']:3d}")
    fails = out["failures"]
    print(f"failures ({len(fails)}):")
    for f in fails[:args.failures]:
        print(f"  {f['id']} turn {f['turn']} [{', '.join(f['relations'])}] {f['text']!r}\n"
              f"      expected {_short(f['expected'])}  got {_short(f['got'])}"
              + (f"  not understood: {f['not_understood']}" if f["not_understood"] else ""))
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
