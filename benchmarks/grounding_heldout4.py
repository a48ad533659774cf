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

import argparse
import json
import sys
import time
from collections import defaultdict
from pathlib import Path

from ambinav.dialogue.session import DialogueSession
from ambinav.mapping.objectmap import ObjectMap

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "grounding" / "heldout4" / "corpus.jsonl"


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
    """Play every dialogue turn by turn; a turn is right when its candidate set equals the expected
    one exactly, a dialogue when the session's target is the expected target. A turn that raises
    counts as wrong and its error is kept (the resolver must never raise on text)."""
    maps: dict[str, ObjectMap] = {}
    turns_ok = turns_n = targets_ok = 0
    per_tag: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    per_map: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    per_type: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    targets_by_map: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    failures = []
    t0 = time.perf_counter()
    for it in items:
        omap = maps.setdefault(it["map"], ObjectMap.load(it["map"]))
        session = DialogueSession(omap, resolver=resolver)
        name = Path(it["map"]).stem
        for k, turn in enumerate(it["turns"]):
            error = None
            try:
                res = session.turn(turn["text"])
                got, nu, reply = sorted(res.candidates), list(res.not_understood), res.reply or ""
            except Exception as e:  # a bug in the resolver: record it, keep playing
                got, nu, reply, error = [], [], "", f"{type(e).__name__}: {e}"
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
                                 "not_understood": nu, "reply": reply[:200], "error": error})
            if error:
                break
        hit = error is None and session.target == it["target"]
        targets_ok += hit
        _tally(targets_by_map, name, hit)
    as_dict = lambda t: {k: {"ok": v[0], "n": v[1]} for k, v in sorted(t.items())}  # noqa: E731
    return {
        "resolver": resolver, "dialogues": len(items), "turns": turns_n,
        "target_pct": round(100.0 * targets_ok / max(1, len(items)), 1),
        "targets_ok": targets_ok,
        "turn_set_pct": round(100.0 * turns_ok / max(1, turns_n), 1),
        "turns_ok": turns_ok,
        "per_type": as_dict(per_type), "per_tag": as_dict(per_tag), "per_map": as_dict(per_map),
        "targets_per_map": as_dict(targets_by_map),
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
    print(f"correct target       {r['target_pct']:5.1f} %  ({r['targets_ok']}/{r['dialogues']}; issue 4: >= 95 %)")
    print(f"correct set per turn {r['turn_set_pct']:5.1f} %  ({r['turns_ok']}/{r['turns']}; issue 4: >= 90 %)")
    print("per type (turns):", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r["per_type"].items()))
    print("per map (turns):", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r["per_map"].items()))
    print("per map (targets):", ", ".join(f"{k} {v['ok']}/{v['n']}" for k, v in r["targets_per_map"].items()))
    print("per tag (turns right / turns):")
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


if __name__ == "__main__":
    sys.exit(main())
