"""Time the ssd detector on one 8-view sweep (target: <= 0.5 s for the 8 views on this machine).

    .venv/bin/python benchmarks/ssd_speed.py [SWEEP_DIR] [--repeats 5] [--json]

Without SWEEP_DIR it renders the built-in meeting room (meeting-room-1, first snapshot point,
640x480) with the simulator. The figure is the median over the repeats of detecting all
views, after one warm-up view (model load and XNNPACK set-up are not counted; they are
reported separately). Also prints the detections per category and the mean score, so a
speed-up that breaks detection shows.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

TARGET_S = 0.5


def _sweep(path: str | None):
    from ambinav.mapping.sweep import load_sweep

    if path:
        return load_sweep(path)
    from ambinav.sim.generate import generate_scene
    from ambinav.sim.render import render_scene

    spec = generate_scene("meeting-room-1", 0)
    spec["snapshot_points"] = spec["snapshot_points"][:1]
    out = Path(tempfile.mkdtemp(prefix="ssd_speed_"))
    return load_sweep(render_scene(spec, out, omega=8, width=640, height=480)[0])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", nargs="?", help="a sweep directory (default: render the meeting room)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json", action="store_true", help="print one JSON line")
    args = ap.parse_args(argv)

    from ambinav.errors import AmbinavError
    from ambinav.perception.base import make_detector

    try:
        sweep = _sweep(args.sweep)
        t0 = time.perf_counter()
        det = make_detector("ssd")
        det.detect(sweep.views[0])
        load_s = time.perf_counter() - t0
    except AmbinavError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    times, dets = [], []
    for _ in range(max(1, args.repeats)):
        t = time.perf_counter()
        dets = [det.detect(v) for v in sweep.views]
        times.append(time.perf_counter() - t)
    total = statistics.median(times)
    counts = Counter(c for d in dets for c in d.category)
    scores = [float(s) for d in dets for s in d.score]
    result = {"views": len(sweep.views), "seconds": round(total, 4),
              "ms_per_view": round(1000 * total / len(sweep.views), 2), "target_s": TARGET_S,
              "ok": total <= TARGET_S, "load_s": round(load_s, 3), "detections": dict(sorted(counts.items())),
              "mean_score": round(sum(scores) / len(scores), 3) if scores else None}
    if args.json:
        print(json.dumps(result))
    else:
        print(f"ssd on {result['views']} views: {total:.3f} s ({result['ms_per_view']} ms/view; "
              f"target <= {TARGET_S} s: {'ok' if result['ok'] else 'MISSED'}); model load {load_s:.2f} s")
        print(f"detections: {result['detections']}, mean score {result['mean_score']}")
    return 0 if result["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
