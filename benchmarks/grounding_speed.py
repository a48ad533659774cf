"""Time per dialogue turn of the map resolver with 500 objects in the map (target: <= 5 ms).

    .venv/bin/python benchmarks/grounding_speed.py [--objects 500] [--repeat 20] [--json]
    .venv/bin/python benchmarks/grounding_speed.py --repeat 10 --against 4a7c1e0   # before / after

The map is a large cafeteria laid out here: rows of square tables with four chairs each,
stools, windows, doors, bins and plants, with colours and sizes. Each dialogue is replayed
from its first turn; the figure is the time of ``DialogueSession.turn`` (parse, resolve,
reply, question), first turns (mission parsing, often a question over hundreds of
candidates) reported apart, and the slowest turn kind by its median. The map's one-time
preparation (arrays, pairwise gaps, vocabulary, the date parser's first load) is paid by a
warm-up turn and reported as ``ms_cold_first_turn``. ``--against REV`` runs the same
benchmark on the source of an older commit (``git archive``) in a subprocess and prints both.
Wall-clock figures include the time other processes take the CPU away; ``cpu_ms_*`` do not.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if "--src" in sys.argv:  # the source tree to time (an older commit's, for --against)
    sys.path.insert(0, sys.argv[sys.argv.index("--src") + 1])
else:
    sys.path.insert(0, str(ROOT / "src"))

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
    ["In ten minutes, take the red chair by the window to the kitchen", "the one closest to you"],
    ["Go to the one by the door", "the chair", "not the one on the left"],
    ["the stool next to the table closest to you", "the other one"],
    ["Tomorrow morning, check the chair in the corner", "the third one from the left"],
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


def measure(n_objects: int, repeat: int) -> dict:
    omap = big_map(n_objects)
    t0 = time.perf_counter()
    DialogueSession(omap).turn("at 3 pm go to the chair")  # imports, map preparation, the date parser
    cold = 1000 * (time.perf_counter() - t0)
    first, later, cpu = [], [], []
    kinds: dict[tuple[int, int], list[float]] = {}
    kinds_cpu: dict[tuple[int, int], list[float]] = {}
    for _ in range(repeat):
        for k, d in enumerate(DIALOGUES):
            s = DialogueSession(omap)
            for j, text in enumerate(d):
                t0, c0 = time.perf_counter(), time.process_time()
                s.turn(text)
                ms = 1000 * (time.perf_counter() - t0)
                cpu.append(1000 * (time.process_time() - c0))
                (first if j == 0 else later).append(ms)
                kinds.setdefault((k, j), []).append(ms)
                kinds_cpu.setdefault((k, j), []).append(cpu[-1])
    every = first + later
    slow = max(kinds, key=lambda kj: statistics.median(kinds[kj]))
    slow_cpu = max(kinds_cpu, key=lambda kj: statistics.median(kinds_cpu[kj]))
    return {"objects": len(omap.objects), "turns": len(every),
            "ms_per_turn_median": round(statistics.median(every), 3),
            "ms_per_turn_mean": round(statistics.fmean(every), 3),
            "ms_per_turn_p95": round(float(np.percentile(every, 95)), 3),
            "ms_first_turn_median": round(statistics.median(first), 3),
            "ms_first_turn_p95": round(float(np.percentile(first, 95)), 3),
            "ms_later_turn_median": round(statistics.median(later), 3),
            "ms_slowest_kind_median": round(statistics.median(kinds[slow]), 3),
            "slowest_kind": DIALOGUES[slow[0]][slow[1]],
            # CPU time of this process: what the turn costs when the machine is shared
            "cpu_ms_per_turn_median": round(statistics.median(cpu), 3),
            "cpu_ms_per_turn_p95": round(float(np.percentile(cpu, 95)), 3),
            "cpu_ms_slowest_kind_median": round(statistics.median(kinds_cpu[slow_cpu]), 3),
            "cpu_slowest_kind": DIALOGUES[slow_cpu[0]][slow_cpu[1]],
            "ms_cold_first_turn": round(cold, 1)}


def measure_at(rev: str, args: list[str]) -> dict:
    """The same benchmark on the source of commit ``rev``, in a fresh interpreter."""
    with tempfile.TemporaryDirectory() as tmp:
        tar = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src"], capture_output=True, check=True)
        subprocess.run(["tar", "-x", "-C", tmp], input=tar.stdout, check=True)
        got = subprocess.run([sys.executable, __file__, "--src", f"{tmp}/src", "--json", *args],
                             capture_output=True, text=True, check=True)
    return json.loads(got.stdout)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=500)
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--against", metavar="REV", help="also time the source of this commit (before / after)")
    ap.add_argument("--src", help=argparse.SUPPRESS)
    a = ap.parse_args()
    after = measure(a.objects, a.repeat)
    before = measure_at(a.against, ["--objects", str(a.objects), "--repeat", str(a.repeat)]) if a.against else None
    if a.json:
        print(json.dumps(after if before is None else {"before": before, "after": after, "against": a.against}))
        return
    if before is None:
        for key, v in after.items():
            print(f"{key:24s} {v}")
        return
    print(f"{'':24s} {'before (' + a.against + ')':>22s} {'after':>22s}")
    for key, v in after.items():
        print(f"{key:24s} {str(before.get(key, '-')):>22s} {str(v):>22s}")


if __name__ == "__main__":
    main()
