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

import argparse
import json
import sys
import time
from collections import defaultdict
from pathlib import Path

from ambinav.dialogue.session import DialogueSession
from ambinav.mapping.objectmap import ObjectMap

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "grounding" / "heldout3" / "corpus.jsonl"


def load_corpus(path: str | Path = CORPUS) -> list[dict]:
    """The dialogues of a corpus file, each ``map`` made absolute (it is relative to the file)."""
    path = Path(path)
    items = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
    for it in items:
        it["map"] = str((path.parent / it["map"]).resolve())
    return items


def _tally(table: dict, key: str, ok: bool) -> None:
    table[key][0] += int(ok)
    table[key][1] += 1


def score(items: list[dict], resolver: str = "map") -> dict:
    """Play every dialogue; a turn is right when its candidate set equals the expected one exactly."""
    maps: dict[str, ObjectMap] = {}
    turns_ok = turns_n = targets_ok = 0
    per_tag: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    per_map: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    per_type: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    failures = []
    t0 = time.perf_counter()
    for it in items:
        omap = maps.setdefault(it["map"], ObjectMap.load(it["map"]))
        session = DialogueSession(omap, resolver=resolver)
        name = Path(it["map"]).stem
        for k, turn in enumerate(it["turns"]):
            res = session.turn(turn["text"])
            got = sorted(res.candidates)
            ok = got == sorted(turn["candidates"])
            turns_ok += ok
            turns_n += 1
            _tally(per_map, name, ok)
            _tally(per_type, it["type"], ok)
            for tag in it["tags"]:
                _tally(per_tag, tag, ok)
            if not ok:
                failures.append({"id": it["id"], "map": name, "turn": k + 1, "text": turn["text"],
                                 "tags": it["tags"], "expected": sorted(turn["candidates"]), "got": got,
                                 "not_understood": list(res.not_understood), "reply": (res.reply or "")[:200]})
        targets_ok += session.target == it["target"]
    as_dict = lambda t: {k: {"ok": v[0], "n": v[1]} for k, v in sorted(t.items())}  # noqa: E731
    return {
        "resolver": resolver, "dialogues": len(items), "turns": turns_n,
        "target_pct": round(100.0 * targets_ok / max(1, len(items)), 1),
        "turn_set_pct": round(100.0 * turns_ok / max(1, turns_n), 1),
        "per_type": as_dict(per_type), "per_tag": as_dict(per_tag), "per_map": as_dict(per_map),
        "seconds": round(time.perf_counter() - t0, 2), "failures": failures,
    }


def _short(ids: list[str]) -> str:
    return str(ids) if len(ids) <= 6 else f"[{len(ids)} ids: {', '.join(ids[:4])}, ...]"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolver", default="map", help="map, vlm:MODEL or hybrid:MODEL")
    ap.add_argument("--corpus", default=str(CORPUS))
    ap.add_argument("--failures", type=int, default=40, help="how many failures to print")
    ap.add_argument("--json", help="write the figures and every failure here")
    args = ap.parse_args(argv)
    r = score(load_corpus(args.corpus), args.resolver)
    print(f"resolver {r['resolver']}: {r['dialogues']} dialogues, {r['turns']} turns, {r['seconds']} s")
    print(f"correct target       {r['target_pct']:5.1f} %   (issue 4: >= 95 %)")
    print(f"correct set per turn {r['turn_set_pct']:5.1f} %   (issue 4: >= 90 %)")
    print("per type:", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r["per_type"].items()))
    print("per map:", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r["per_map"].items()))
    print("per tag (turns right / turns):")
    for tag, v in r["per_tag"].items():
        print(f"  {tag:20s} {v['ok']:3d}/{v['n']:3d}")
    print(f"failures ({len(r['failures'])}):")
    for f in r["failures"][:args.failures]:
        print(f"  {f['id']} t{f['turn']} {f['text']!r}: expected {_short(f['expected'])}, got {_short(f['got'])}"
              + (f"; not understood {f['not_understood']}" if f["not_understood"] else ""))
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
