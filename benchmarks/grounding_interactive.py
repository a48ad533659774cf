"""The robot's questions against the simulated user: how often, and in how many turns, it reaches each object.

    .venv/bin/python benchmarks/grounding_interactive.py [MAP.json ...] [--max-turns 6] [--json]

For every object of every map (default: the corpus maps in tests/grounding/corpus), a dialogue
starts with "Please go to the <category>." and the simulated user answers each question
truthfully from the same map until one candidate is left or the turns run out.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from ambinav.dialogue.session import DialogueSession  # noqa: E402
from ambinav.dialogue.simuser import SimulatedUser  # noqa: E402
from ambinav.mapping.objectmap import ObjectMap  # noqa: E402


def play(omap: ObjectMap, max_turns: int) -> dict:
    reached, turns, failed = 0, [], []
    for o in omap.objects:
        s = DialogueSession(omap, max_turns=max_turns)
        user = SimulatedUser(omap, o.id)
        res = s.turn(f"Please go to the {o.category}.")
        while s.target is None and not s.done:
            res = s.turn(user.answer(res))
        ok = s.target == o.id
        reached += ok
        turns.append(len(s.ctx.turns))
        if not ok:
            failed.append(o.id)
    return {"objects": len(omap.objects), "reached": reached, "mean_turns": round(statistics.fmean(turns), 2)
            if turns else 0.0, "failed": failed}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("maps", nargs="*", type=Path)
    ap.add_argument("--max-turns", type=int, default=6)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    paths = a.maps or sorted((ROOT / "tests/grounding/corpus").glob("*.json"))
    out = {p.stem if p.name != "objects.json" else str(p): play(ObjectMap.load(p), a.max_turns) for p in paths}
    total = sum(r["objects"] for r in out.values())
    hit = sum(r["reached"] for r in out.values())
    summary = {"objects": total, "reached": hit, "rate": round(hit / max(total, 1), 4),
               "mean_turns": round(statistics.fmean([r["mean_turns"] for r in out.values()]), 2) if out else 0}
    if a.json:
        print(json.dumps({"maps": out, **summary}))
        return
    for name, r in out.items():
        print(f"{name:24s} {r['reached']:4d} / {r['objects']:4d} reached, {r['mean_turns']:.2f} turns"
              + (f"  failed: {', '.join(r['failed'][:6])}" if r["failed"] else ""))
    print(f"{'all':24s} {hit:4d} / {total:4d} reached ({summary['rate']:.1%}), {summary['mean_turns']:.2f} turns per map")


if __name__ == "__main__":
    main()
