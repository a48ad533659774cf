"""The scorer the held-out grounding benchmarks share (benchmarks/grounding_heldout*.py).

    from heldout_scoring import load_corpus, score, run
    figures = score(load_corpus("tests/grounding/heldout3/corpus.jsonl"), "map")

A corpus is JSON lines, one dialogue each: ``{"id", "map" (relative to the file), "target",
"turns": [{"text", "candidates", "relations"?}], "type"?, "tags"?}``. Every dialogue is played
through DialogueSession from the map's first snapshot point; a turn is right when its
candidate set equals the expected one exactly, a dialogue when it ends on its target (or on
none where the target is null). Issue 4's targets: target >= 95 %, per-turn sets >= 90 %.
"""

from __future__ import annotations

import argparse
import json
import time
from collections import defaultdict
from pathlib import Path

from ambinav.dialogue.session import DialogueSession
from ambinav.mapping.objectmap import ObjectMap


def load_corpus(path: str | Path) -> list[dict]:
    """The dialogues of a corpus file, each ``map`` made absolute (it is relative to the file)."""
    path = Path(path)
    items = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
    for it in items:
        it["map"] = str((path.parent / it["map"]).resolve())
    return items


def score(items: list[dict], resolver: str = "map") -> dict:
    """Play every dialogue; return the figures, tallies per type, tag (the dialogue's tags and
    the turn's relations) and map, and every failure."""
    maps: dict[str, ObjectMap] = {}
    turns_ok = turns_n = targets_ok = silent = 0
    tally: dict[str, dict[str, list[int]]] = {k: defaultdict(lambda: [0, 0]) for k in ("type", "tag", "map")}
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
            silent += not (res.reply or "").strip()
            turns_ok += ok
            turns_n += 1
            tags = [*it.get("tags", []), *turn.get("relations", [])]
            for kind, key in [("map", name), ("type", it.get("type")), *(("tag", t) for t in tags)]:
                if key is not None:
                    tally[kind][key][0] += ok
                    tally[kind][key][1] += 1
            if not ok:
                failures.append({"id": it["id"], "map": name, "turn": k + 1, "text": turn["text"], "tags": tags,
                                 "expected": sorted(turn["candidates"]), "got": got,
                                 "not_understood": list(res.not_understood), "reply": (res.reply or "")[:200]})
        targets_ok += session.target == it["target"]
    as_dict = lambda t: {k: {"ok": v[0], "n": v[1]} for k, v in sorted(t.items())}  # noqa: E731
    return {
        "resolver": resolver, "dialogues": len(items), "turns": turns_n,
        "target_pct": round(100.0 * targets_ok / max(1, len(items)), 1),
        "turn_set_pct": round(100.0 * turns_ok / max(1, turns_n), 1),
        "per_type": as_dict(tally["type"]), "per_tag": as_dict(tally["tag"]), "per_map": as_dict(tally["map"]),
        "turns_without_reply": silent, "seconds": round(time.perf_counter() - t0, 2), "failures": failures,
    }


def _short(ids: list[str], n: int = 6) -> str:
    return "[" + ", ".join(ids[:n]) + (f", ... {len(ids)} in all" if len(ids) > n else "") + "]"


def run(corpus: Path, doc: str, argv: list[str] | None = None) -> int:
    """The command line of a held-out benchmark over ``corpus``: the figures, the tallies and
    the first ``--failures`` failures; ``--json FILE`` writes them all."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--resolver", default="map", help="map, vlm:MODEL or hybrid:MODEL")
    ap.add_argument("--corpus", default=str(corpus))
    ap.add_argument("--failures", type=int, default=40, help="how many failures to print")
    ap.add_argument("--json", help="write the figures and every failure here")
    args = ap.parse_args(argv)
    r = score(load_corpus(args.corpus), args.resolver)
    print(f"{Path(args.corpus).parent.name}: {r['dialogues']} dialogues, {r['turns']} turns, "
          f"resolver {r['resolver']!r}, {r['seconds']} s")
    print(f"correct target       {r['target_pct']:5.1f} %   (issue 4: >= 95 %)")
    print(f"correct set per turn {r['turn_set_pct']:5.1f} %   (issue 4: >= 90 %)")
    for kind in ("type", "map"):
        if r[f"per_{kind}"]:
            print(f"per {kind}:", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r[f"per_{kind}"].items()))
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
