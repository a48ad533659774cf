"""Whether a change to Level-1 mapping keeps its maps: every object of the five generated spaces'
renders (sim and ssd + depth perception, both projections, both estimators, and a dense run
without sampling), at full precision, saved to a folder and compared with an earlier save.

    .venv/bin/python benchmarks/level1_same_maps.py --save /tmp/maps-before     # before the change
    .venv/bin/python benchmarks/level1_same_maps.py --against /tmp/maps-before  # after it

Prints the number of differing files and the largest numeric difference; exit status 1 when a
file differs by more than --tol (default 1e-6) or in anything that is not a number. Renders
and detections are cached in --cache (the level1_accuracy renders by default), so both runs map
the very same detections.
"""

from __future__ import annotations

import argparse
import json
import pickle
import sys
import tempfile
from pathlib import Path

RUNS = [  # (name, detector, segmenter, projection, estimator, stride, max_points)
    ("sim-pinhole", "sim", "sim", "pinhole", "robust", 1, 800),
    ("sim-pinhole-dense", "sim", "sim", "pinhole", "robust", 2, None),
    ("sim-paper", "sim", "sim", "paper", "robust", 1, 800),
    ("sim-paper-mean", "sim", "sim", "paper", "mean", 1, 800),
    ("sim-pinhole-mean", "sim", "sim", "pinhole", "mean", 1, 800),
    ("ssd-pinhole", "ssd", "depth", "pinhole", "robust", 1, 800),
    ("ssd-paper", "ssd", "depth", "paper", "robust", 1, 800),
]


def raw(omap) -> dict:
    """The map at full precision (objects.json rounds)."""
    import numpy as np

    vec = lambda a: None if a is None else np.asarray(a, float).tolist()  # noqa: E731
    return {"warnings": omap.warnings, "objects": [
        {"id": o.id, "category": o.category, "center": vec(o.center), "size": vec(o.size), "yaw": o.yaw,
         "front": o.front, "color": o.color, "score": o.score, "attributes": o.attributes,
         "views": [[r.sweep, r.view, [float(v) for v in r.bbox]] for r in o.views],
         "footprint": vec(o.footprint), "extra": o.extra} for o in omap.objects]}


class Differ(Exception):
    """Two maps differ (the message names where)."""


def compare(a, b, tol: float, path: str = "") -> float:
    """The largest numeric difference between two JSON values; ``Differ`` naming the first
    place where they differ otherwise (or by more than tol)."""
    if isinstance(a, dict):
        if not isinstance(b, dict) or a.keys() != b.keys():
            raise Differ(f"{path}: keys differ")
        return max([compare(a[k], b[k], tol, f"{path}.{k}") for k in a] or [0.0])
    if isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            raise Differ(f"{path}: lengths differ")
        return max([compare(x, y, tol, f"{path}[{i}]") for i, (x, y) in enumerate(zip(a, b, strict=True))] or [0.0])
    if isinstance(a, float) or isinstance(b, float):
        d = abs(float(a) - float(b))
        if not d <= tol:
            raise Differ(f"{path}: {a} and {b}")
        return d
    if a != b:
        raise Differ(f"{path}: {a!r} and {b!r}")
    return 0.0


def main(argv=None) -> int:
    from ambinav.mapping.cli import find_sweep_dirs
    from ambinav.mapping.level1 import map_detections, perceive
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.generate import SPACES

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--save", type=Path, help="folder to write the maps to")
    ap.add_argument("--against", type=Path, help="folder of an earlier --save to compare with")
    ap.add_argument("--spaces", default=",".join(SPACES))
    ap.add_argument("--fast", action="store_true", help="sim perception only")
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "ambinav-level1-accuracy")
    args = ap.parse_args(argv)
    if not args.save and not args.against:
        ap.error("give --save DIR, --against DIR or both")
    sys.path.insert(0, str(Path(__file__).parent))
    from level1_accuracy import render

    maps = {}
    for space in args.spaces.split(","):
        _, render_dir = render(space, args.cache, 640, 480)
        sweeps = [load_sweep(p) for p in find_sweep_dirs([render_dir])]
        for name, det, seg, proj, est, stride, max_points in RUNS:
            if args.fast and det != "sim":
                continue
            cached = args.cache / f"{space}-640x480" / f"detections-{det}-{seg}.pkl"
            if cached.is_file():
                dets = pickle.loads(cached.read_bytes())
            else:
                dets = perceive(sweeps, det, seg)[0]
                cached.write_bytes(pickle.dumps(dets))
            omap = map_detections(sweeps, dets, projection=proj, estimator=est, stride=stride,
                                  max_points=max_points)
            maps[f"{space}_{name}.json"] = raw(omap)
    if args.save:
        args.save.mkdir(parents=True, exist_ok=True)
        for fname, m in maps.items():
            (args.save / fname).write_text(json.dumps(m, indent=1, default=float))
        print(f"saved {len(maps)} maps to {args.save}")
    if args.against:
        bad, worst = 0, 0.0
        for fname, m in maps.items():
            old = args.against / fname
            if not old.is_file():
                print(f"{fname}: not in {args.against}")
                bad += 1
                continue
            try:
                worst = max(worst, compare(json.loads(old.read_text()), json.loads(json.dumps(m, default=float)), args.tol))
            except Differ as e:
                print(f"{fname}: {e}")
                bad += 1
        print(f"{len(maps)} maps against {args.against}: {bad} differ, largest difference {worst:.2e}")
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
