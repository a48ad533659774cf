"""Level-1 accuracy per space: mean 2D centre error (m) and share found, on simulator renders
with depth noise, for `sim` perception and for `ssd` + `depth`, each with the `pinhole`
projection and the paper's Eq. 1 (`paper`) beside it, plus the paper's own estimate (Eq. 1 and
the mean of the object's points).

    .venv/bin/python benchmarks/level1_accuracy.py                       # all five spaces
    .venv/bin/python benchmarks/level1_accuracy.py --spaces meeting-room-1,office --json

Targets: sim perception <= 0.10 m; ssd + depth <= 0.25 m on the objects SSD finds (chair,
table). Renders are cached in --cache.

With the `sim pinhole` run it also scores the objects' descriptions against the scene: the
share of colour words right (the scene's colour folded to its basic word, windows left out)
and the share of fronts within 45 degrees of the scene yaw (objects with a front).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

SSD_CATEGORIES = ["chair", "table"]
RUNS = [  # (name, detector, segmenter, projection, estimator, categories)
    ("sim pinhole", "sim", "sim", "pinhole", "robust", None),
    ("sim paper", "sim", "sim", "paper", "robust", None),
    ("sim paper-mean", "sim", "sim", "paper", "mean", None),
    ("ssd+depth pinhole", "ssd", "depth", "pinhole", "robust", SSD_CATEGORIES),
    ("ssd+depth paper", "ssd", "depth", "paper", "robust", SSD_CATEGORIES),
]


def render(space: str, cache: Path, width: int, height: int) -> tuple[Path, Path]:
    from ambinav.sim.generate import write_scene
    from ambinav.sim.render import render_scene

    root = cache / f"{space}-{width}x{height}"
    scene = root / "scene.json"
    if not scene.is_file():
        write_scene(space, 0, scene)
    if not (root / "render" / "map.yaml").is_file():
        render_scene(scene, root / "render", width=width, height=height)
    return scene, root / "render"


def describe_score(omap, scene_path: Path) -> dict:
    """Shares of colour words and fronts (within 45 degrees) that agree with the scene."""
    import math

    from ambinav.mapping.colornames import BASIC, NO_COLOR
    from ambinav.mapping.facing import FRONT_FROM
    from ambinav.sim.scene import load_scene

    truth = {o.id: o for o in load_scene(scene_path).objects}
    colors, fronts = [], []
    for o in omap.objects:
        t = truth.get(o.extra.get("scene_id"))
        if t is None:
            continue
        if t.color and t.category not in NO_COLOR:
            colors.append(o.color == BASIC.get(t.color, t.color))
        if t.category in FRONT_FROM:
            fronts.append(o.front is not None and abs(math.remainder(o.front - t.yaw, 2 * math.pi)) <= math.pi / 4)
    return {"color": sum(colors) / max(len(colors), 1), "n_color": len(colors),
            "front": sum(fronts) / max(len(fronts), 1), "n_front": len(fronts)}


def main(argv=None) -> int:
    from ambinav.mapping.cli import find_sweep_dirs
    from ambinav.mapping.error import level1_error, load_truth
    from ambinav.mapping.level1 import map_detections, perceive
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.generate import SPACES

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spaces", default=",".join(SPACES), help="comma-separated space names")
    ap.add_argument("--runs", default=",".join(r[0] for r in RUNS), help="comma-separated run names")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "ambinav-level1-accuracy")
    args = ap.parse_args(argv)
    wanted = set(args.runs.split(","))
    results: dict = {}
    for space in args.spaces.split(","):
        scene, render_dir = render(space, args.cache, args.width, args.height)
        sweeps = [load_sweep(p) for p in find_sweep_dirs([render_dir])]
        truth = load_truth(scene)
        cache: dict = {}
        results[space] = {}
        for name, det, seg, proj, est, cats in RUNS:
            if name not in wanted:
                continue
            if (det, seg) not in cache:
                cache[det, seg] = perceive(sweeps, det, seg)[0]
            omap = map_detections(sweeps, cache[det, seg], projection=proj, estimator=est)
            res = level1_error(omap, truth, cats)
            results[space][name] = {k: res[k] for k in ("mean", "std", "min", "max", "found", "n")}
            if name == "sim pinhole":
                results[space]["describe"] = describe_score(omap, scene)
            if not args.json:
                r = results[space][name]
                mean = "-" if r["mean"] is None else f"{r['mean']:.3f}"
                print(f"{space:16s} {name:20s} mean {mean:>6s} m  std {r['std'] or 0:.3f}  "
                      f"max {r['max'] or 0:.3f}  found {r['n']}/{res['scene_objects']}", flush=True)
                if name == "sim pinhole":
                    dsc = results[space]["describe"]
                    print(f"{space:16s} {'colour, front':20s} colour {dsc['color']:.3f} of {dsc['n_color']}  "
                          f"front within 45 deg {dsc['front']:.3f} of {dsc['n_front']}", flush=True)
    if args.json:
        print(json.dumps(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
