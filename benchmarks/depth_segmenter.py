"""Mask quality and speed of the depth segmenter against the simulator's instance masks.

    .venv/bin/python benchmarks/depth_segmenter.py [--spaces office,cafeteria] [--json]

For each space (generated with seed 0, first snapshot point, 8 views at 640x480, depth noise
on) every scene object with more than --min-pixels visible pixels gets its exact box from the
sim detector; the segmenter (``--segmenter``, default ``depth``) must find its mask inside it.
Prints the mean and median IoU with the instance mask per space, the share of masks with IoU
> 0.5, and the time per object. ``--json`` prints one line ``{"spaces": {...}, "mean_iou",
"median_iou", "ms_per_object"}``.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def _render(space: str, out: Path):
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.generate import generate_scene
    from ambinav.sim.render import render_scene

    spec = generate_scene(space, 0)
    spec["snapshot_points"] = spec["snapshot_points"][:1]
    return load_sweep(render_scene(spec, out / space, noise=True)[0])


def main(argv=None) -> int:
    from ambinav.perception.base import make_detector, make_segmenter
    from ambinav.sim.generate import SPACES

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spaces", default=",".join(SPACES))
    ap.add_argument("--segmenter", default="depth")
    ap.add_argument("--min-pixels", type=int, default=2000)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    sim, seg = make_detector("sim"), make_segmenter(args.segmenter)
    out, all_ious, seconds = {}, [], 0.0
    with tempfile.TemporaryDirectory(prefix="depth_seg_") as tmp:
        for space in args.spaces.split(","):
            sweep = _render(space, Path(tmp))
            ious = []
            for view in sweep.views:
                truth = sim.detect(view)
                truth = truth[truth.mask.sum(axis=(1, 2)) > args.min_pixels]
                t = time.process_time()
                got = seg.segment(view, truth)
                seconds += time.process_time() - t
                inter = (got.mask & truth.mask).sum((1, 2))
                ious += list(inter / np.maximum((got.mask | truth.mask).sum((1, 2)), 1))
            all_ious += ious
            out[space] = {"objects": len(ious), "mean_iou": round(float(np.mean(ious)), 3),
                          "median_iou": round(float(np.median(ious)), 3),
                          "over_0.5": round(float(np.mean(np.array(ious) > 0.5)), 3)}
    result = {"segmenter": args.segmenter, "spaces": out, "mean_iou": round(float(np.mean(all_ious)), 3),
              "median_iou": round(float(np.median(all_ious)), 3),
              "ms_per_object": round(1000 * seconds / max(1, len(all_ious)), 1)}
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"segmenter {args.segmenter} vs instance masks (objects > {args.min_pixels} px, 640x480, noise on)")
    print(f"{'space':16} {'objects':>7} {'mean IoU':>8} {'median':>7} {'IoU>0.5':>7}")
    for space, r in out.items():
        print(f"{space:16} {r['objects']:7d} {r['mean_iou']:8.3f} {r['median_iou']:7.3f} {r['over_0.5']:7.3f}")
    print(f"all: mean IoU {result['mean_iou']}, median {result['median_iou']}, "
          f"{result['ms_per_object']} ms CPU per object")
    return 0


if __name__ == "__main__":
    sys.exit(main())
