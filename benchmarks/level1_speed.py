"""Speed of Level-1 projection + fusion on one 8-view 640x480 sweep (detection excluded),
against the paper's Eq. 1 as a naive per-pixel Python loop.

    .venv/bin/python benchmarks/level1_speed.py            # a table
    .venv/bin/python benchmarks/level1_speed.py --json     # {"vectorised_ms", "naive_ms", "ratio", ...}

The sweep is a simulator render of the generated meeting-room-1 (cached in --cache under a
hash of the generated scene and the render settings: a changed generator renders anew); the
`sim` detector and segmenter run once, untimed. Times are process CPU time, so that other
jobs on a shared machine do not count. On this VM the first runs after a few tenths of a
second of other work (the naive loop, but a sleep just as well) are up to 1.5x slower, whatever
runs: the page-table state of the memory they touch has been reset meanwhile (by the host's
memory monitor), not anything of the code; so each round first runs the vectorised path
--warmup times untimed, and `first_ms` reports the median first run of a round.

- vectorised: ``map_detections`` without the colour/front description: projection of the
  sampled mask pixels, box estimation, association, fusion, ids, reprojection of missed boxes.
- naive: what the paper computes, pixel by pixel in Python: Eq. 1 (x, y and the height) for
  every mask pixel with a depth reading, and each detection's mean point.
- projection alone: the vectorised Eq. 1 over exactly the naive loop's pixels (all of them),
  so the vectorisation's own gain shows apart from the pixel sampling.
- description: colour and front of every object (timed on its own).

Targets: vectorised <= 50 ms, ratio >= 50.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path


def naive_eq1(sweep, detections) -> list[tuple[float, float, float]]:
    """Eq. 1 pixel by pixel, as research code writes it: for every pixel of every mask with a
    depth reading, its map position and height; per detection, the mean point.

    Θ = FoV_x / w (x_c - x_p), Φ = FoV_y / h (y_p - y_c), D_h = d cos Φ,
    P = P_cur + D_h (cos(Θ + A_cur), sin(Θ + A_cur)), z = h_cam - d sin Φ (as the `paper`
    projection computes them). The baseline the vectorised code beats.
    """
    out = []
    for view, dets in zip(sweep.views, detections, strict=True):
        K = view.intrinsics
        w, h = K.width, K.height
        fov_x, fov_y = K.hfov, K.vfov
        xc, yc = w / 2.0, h / 2.0
        x0, y0, a_cur = view.pose.x, view.pose.y, view.pose.yaw
        h_cam = view.mount.height
        for j in range(len(dets)):
            x1, y1, x2, y2 = (int(v) for v in dets.xyxy[j])
            sx = sy = sz = 0.0
            n = 0
            for y_p in range(y1, y2):
                for x_p in range(x1, x2):
                    if not dets.mask[j, y_p, x_p]:
                        continue
                    d = float(view.depth[y_p, x_p])
                    if not d > 0.0:  # no reading (0 or NaN)
                        continue
                    theta = fov_x / w * (xc - (x_p + 0.5))
                    phi = fov_y / h * ((y_p + 0.5) - yc)
                    dh = d * math.cos(phi)
                    sx += x0 + dh * math.cos(theta + a_cur)
                    sy += y0 + dh * math.sin(theta + a_cur)
                    sz += h_cam - d * math.sin(phi)
                    n += 1
            if n:
                out.append((sx / n, sy / n, sz / n))
    return out


def mask_pixels(sweep, detections):
    """The naive loop's pixels as arrays u, v, depth, view: every mask pixel with a reading."""
    import numpy as np

    parts = []
    for i, (view, d) in enumerate(zip(sweep.views, detections, strict=True)):
        if d.mask is None or not len(d):
            continue
        for j in range(len(d)):  # per detection, as the naive loop counts them
            vv, uu = np.nonzero(d.mask[j] & (view.depth > 0))
            parts.append((uu, vv, view.depth[vv, uu], np.full(len(uu), i)))
    return [np.concatenate(c) for c in zip(*parts, strict=True)]


RENDER = {"space": "meeting-room-1", "seed": 0, "width": 640, "height": 480, "noise": True, "omega": 8}


def rendered_sweep(cache: Path, settings: dict = RENDER):
    """The benchmark's sweep: the generated scene rendered with ``settings``, cached under a key
    of the scene's JSON and the settings, so a changed generator renders anew instead of timing
    a stale sweep."""
    import hashlib

    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.generate import generate_scene

    scene = generate_scene(settings["space"], seed=settings["seed"])
    key = hashlib.sha256(json.dumps([scene, settings], sort_keys=True).encode()).hexdigest()[:12]
    root = cache / f"{settings['space']}-{key}"
    if not (root / "p1" / "sweep.json").is_file():
        from ambinav.sim.render import render_scene

        render_scene(scene, root, noise=settings["noise"], omega=settings["omega"],
                     width=settings["width"], height=settings["height"])
    return load_sweep(root / "p1")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON line")
    ap.add_argument("--repeat", type=int, default=15, help="timed runs of the vectorised path (all rounds)")
    ap.add_argument("--rounds", type=int, default=3, help="rounds: each times the naive loop once and "
                    "the vectorised path repeat/rounds times (medians)")
    ap.add_argument("--warmup", type=int, default=2, help="untimed runs of the vectorised path before each "
                    "round's timed ones (the first is reported as first_ms)")
    ap.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()) / "ambinav-level1-speed")
    args = ap.parse_args(argv)

    from ambinav.geometry.projection import Cameras, backproject
    from ambinav.mapping.level1 import map_detections, perceive

    sweep = rendered_sweep(args.cache)
    dets, _ = perceive([sweep], "sim", "sim")
    n_dets = sum(len(d) for d in dets[0])
    n_pixels = sum(int(d.mask.sum()) for d in dets[0] if d.mask is not None)
    map_detections([sweep], dets)  # warm-up (imports, caches)

    def timed(fn, repeat=args.repeat) -> float:
        times = []
        for _ in range(repeat):
            t0 = time.process_time()
            fn()
            times.append(time.process_time() - t0)
        return statistics.median(times) * 1000

    # Rounds of both, interleaved, so that a load change on a shared machine hits both alike;
    # each round warms the vectorised path first (see the module docstring).
    vec, naive, first = [], [], []
    run = lambda: map_detections([sweep], dets, describe=False)  # noqa: E731
    for _ in range(args.rounds):
        first.append(timed(run, 1))
        for _ in range(args.warmup - 1):
            run()
        vec.append(timed(run, max(args.repeat // args.rounds, 1)))
        naive.append(timed(lambda: naive_eq1(sweep, dets[0]), 1))
    vec_ms, naive_ms = statistics.median(vec), statistics.median(naive)
    full_ms = timed(lambda: map_detections([sweep], dets))
    omap = map_detections([sweep], dets)
    u, v, z, vi = mask_pixels(sweep, dets[0])
    cams = Cameras.from_views(sweep.views)
    proj_ms = timed(lambda: backproject(u, v, z, vi, cams, "paper"))
    res = {"vectorised_ms": round(vec_ms, 2), "naive_ms": round(naive_ms, 1), "ratio": round(naive_ms / vec_ms, 1),
           "projection_all_pixels_ms": round(proj_ms, 2), "projection_ratio": round(naive_ms / proj_ms, 1),
           "description_ms": round(full_ms - vec_ms, 2), "first_ms": round(statistics.median(first), 2),
           "detections": n_dets, "mask_pixels": n_pixels,
           "objects": len(omap.objects)}
    if args.json:
        print(json.dumps(res))
    else:
        print(f"sweep: {len(sweep.views)} views {sweep.intrinsics.width}x{sweep.intrinsics.height}, "
              f"{n_dets} detections, {n_pixels} mask pixels, {len(omap.objects)} objects")
        print(f"vectorised projection + fusion:  {vec_ms:8.1f} ms  (target <= 50; first run of a round "
              f"{statistics.median(first):.1f} ms)")
        print(f"naive per-pixel loop of Eq. 1:   {naive_ms:8.1f} ms  (medians over {args.rounds} rounds)")
        print(f"ratio:                           {res['ratio']:8.1f} x  (target >= 50)")
        print(f"Eq. 1 vectorised, all {len(u)} pixels: {proj_ms:6.1f} ms  ({res['projection_ratio']:.0f} x the loop)")
        print(f"colour and front of the objects: {res['description_ms']:8.1f} ms  (not in the ratio)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
