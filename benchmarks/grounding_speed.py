"""Time per dialogue turn of the map resolver with 500 objects in the map (target: <= 5 ms).

    .venv/bin/python benchmarks/grounding_speed.py [--objects 500] [--repeat 20] [--json]

The map is a large cafeteria laid out here: rows of square tables with four chairs each,
stools, windows, doors, bins and plants, with colours and sizes. Each dialogue is replayed
from its first turn; the figure is the time of ``DialogueSession.turn`` (parse, resolve,
reply, question), first turns (mission parsing) reported apart.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from ambinav.dialogue.session import DialogueSession  # noqa: E402
from ambinav.mapping.objectmap import ObjectMap  # noqa: E402

DIALOGUES = [
    ["Please go to the chair.", "Hmm, I mean a red one.", "the one closest to the door"],
    ["Find the chair next to the table by the window", "the second from the left"],
    ["Go to the stool", "the one on the right", "no, the other one"],
    ["Go to the table closest to you", "not that one, the brown one"],
    ["the chair between the plant and the door", "the high one"],
    ["Go to the black chair facing the window", "the last one"],
    ["At 3 pm, bring me the cup on the table", "the one on the left"],
]


def big_map(n: int, seed: int = 0) -> ObjectMap:
    rng = np.random.default_rng(seed)
    objs = []
    cols = 10
    k = 0
    while len(objs) + 5 <= n - 20:
        x, y = 2.0 + 3.0 * (k % cols), 2.0 + 3.0 * (k // cols)
        objs.append({"id": f"T{k}", "category": "table", "center": [x, y, 0.375], "size": [1, 1, 0.75],
                     "color": ["white", "brown"][k % 2]})
        for s, (dx, dy, fr) in enumerate(((0, .8, -1.57), (0, -.8, 1.57), (.8, 0, 3.14), (-.8, 0, 0.0))):
            objs.append({"id": f"C{k}{'nsew'[s]}", "category": "chair", "center": [x + dx, y + dy, 0.45],
                         "size": [.45, .45, .9 if rng.random() > .1 else 1.2], "front": fr,
                         "color": str(rng.choice(["black", "red", "blue", "gray"]))})
        k += 1
    rows = k // cols + 1
    extra = [("window", 1.2), ("door", 2.0), ("trash can", .6), ("potted plant", 1.0), ("cup", .1), ("stool", .75)]
    i = 0
    while len(objs) < n:
        cat, h = extra[i % len(extra)]
        objs.append({"id": f"X{i}", "category": cat, "center": [float(rng.uniform(0, 3 * cols + 2)),
                     float(rng.uniform(0, 3 * rows + 2)), h / 2], "size": [.4, .4, h]})
        i += 1
    return ObjectMap.from_dict({"objects": objs, "snapshot_points": [{"id": "p1", "pose": [15.0, 0.2, 1.57]}]})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=500)
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    omap = big_map(a.objects)
    DialogueSession(omap).turn("warm up the chair")  # imports, dateparser
    first, later = [], []
    for _ in range(a.repeat):
        for d in DIALOGUES:
            s = DialogueSession(omap)
            for j, text in enumerate(d):
                t0 = time.perf_counter()
                s.turn(text)
                (first if j == 0 else later).append(1000 * (time.perf_counter() - t0))
    every = first + later
    out = {"objects": len(omap.objects), "turns": len(every),
           "ms_per_turn_median": round(statistics.median(every), 3),
           "ms_per_turn_mean": round(statistics.fmean(every), 3),
           "ms_per_turn_p95": round(float(np.percentile(every, 95)), 3),
           "ms_first_turn_median": round(statistics.median(first), 3),
           "ms_later_turn_median": round(statistics.median(later), 3)}
    if a.json:
        print(json.dumps(out))
    else:
        for key, v in out.items():
            print(f"{key:24s} {v}")


if __name__ == "__main__":
    main()
