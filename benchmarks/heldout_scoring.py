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
    the turn's relations) and map, and every failure. A turn that raises counts as wrong, its
    error is kept and its dialogue ends there (the resolver must never raise on text)."""
    maps: dict[str, ObjectMap] = {}
    turns_ok = turns_n = targets_ok = silent = 0
    tally: dict[str, dict[str, list[int]]] = {k: defaultdict(lambda: [0, 0])
                                              for k in ("type", "tag", "map", "target")}
    failures = []
    t0 = time.perf_counter()
    for it in items:
        omap = maps.setdefault(it["map"], ObjectMap.load(it["map"]))
        session = DialogueSession(omap, resolver=resolver)
        name = Path(it["map"]).stem
        error = None
        for k, turn in enumerate(it["turns"]):
            try:
                res = session.turn(turn["text"])
                got, nu, reply = sorted(res.candidates), list(res.not_understood), res.reply or ""
            except Exception as e:  # a bug in the resolver: record it, keep playing the others
                got, nu, reply, error = [], [], "", f"{type(e).__name__}: {e}"
            ok = got == sorted(turn["candidates"])
            silent += not reply.strip()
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
                                 "not_understood": nu, "reply": reply[:200], "error": error})
            if error:
                break
        hit = error is None and session.target == it["target"]
        targets_ok += hit
        tally["target"][name][0] += hit
        tally["target"][name][1] += 1
    as_dict = lambda t: {k: {"ok": v[0], "n": v[1]} for k, v in sorted(t.items())}  # noqa: E731
    return {
        "resolver": resolver, "dialogues": len(items), "turns": turns_n,
        "target_pct": round(100.0 * targets_ok / max(1, len(items)), 1), "targets_ok": targets_ok,
        "turn_set_pct": round(100.0 * turns_ok / max(1, turns_n), 1), "turns_ok": turns_ok,
        "per_type": as_dict(tally["type"]), "per_tag": as_dict(tally["tag"]), "per_map": as_dict(tally["map"]),
        "targets_per_map": as_dict(tally["target"]),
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
    print(f"correct target       {r['target_pct']:5.1f} %  ({r['targets_ok']}/{r['dialogues']}; issue 4: >= 95 %)")
    print(f"correct set per turn {r['turn_set_pct']:5.1f} %  ({r['turns_ok']}/{r['turns']}; issue 4: >= 90 %)")
    for key, label in (("per_type", "per type (turns)"), ("per_map", "per map (turns)"),
                       ("targets_per_map", "per map (targets)")):
        if r[key]:
            print(f"{label}:", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r[key].items()))
    print("per tag (turns right / turns), worst first:")
    for tag, v in sorted(r["per_tag"].items(), key=lambda kv: (kv[1]["ok"] / kv[1]["n"], kv[0])):
        print(f"  {tag:20s} {v['ok']:3d}/{v['n']:3d}")
    print(f"failures ({len(r['failures'])}):")
    for f in r["failures"][:args.failures]:
        why = f" ERROR {f['error']}" if f["error"] else ""
        why += f"; not understood {f['not_understood']}" if f["not_understood"] else ""
        print(f"  {f['id']} t{f['turn']} [{', '.join(f['tags'])}] {f['text']!r}: "
              f"expected {_short(f['expected'])}, got {_short(f['got'])}{why}")
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=1), encoding="utf-8")
    return 0
