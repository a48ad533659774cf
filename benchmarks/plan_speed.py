"""Planning speed across the cafeteria at 0.05 m cells (target: <= 20 ms a plan).

    .venv/bin/python benchmarks/plan_speed.py [--json] [--repeat 20] [--python-astar]

Uses simgen's cafeteria (ambinav.sim.generate) when it is there, else a 20 x 14 m hall of
round tables with four chairs each. A plan = A* on the inflated costmap + simplification,
between far corners of the free space; the costmap is built once per map (as on a robot).
``--python-astar`` also times the pure-Python heapq A* on the same queries, which is why the
default backend is pyastar2d.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time

import numpy as np
from scipy import ndimage

from ambinav.errors import AmbinavError
from ambinav.geometry.camera import Pose2D
from ambinav.navigation.costmap import build_costmap
from ambinav.navigation.planner import path_length, plan
from ambinav.navigation.sim import SceneWorld, scene_grid


def cafeteria_scene() -> tuple[dict, str]:
    try:
        from ambinav.sim.generate import generate_scene

        return generate_scene("cafeteria", seed=0), "sim.generate cafeteria"
    except (ImportError, RuntimeError, AmbinavError) as e:  # the generator is another team's work
        print(f"(sim.generate cafeteria unavailable: {e}; using the built-in hall)", file=sys.stderr)
    objects = []
    n = 0
    for i, x in enumerate(np.arange(2.5, 18.0, 3.0)):
        for j, y in enumerate(np.arange(2.5, 12.5, 3.0)):
            objects.append({"id": f"table{i}{j}", "category": "table", "style": "round", "position": [x, y],
                            "yaw": 0.0, "size": [0.9, 0.9, 0.75]})
            for k in range(4):
                a = k * math.pi / 2
                n += 1
                objects.append({"id": f"chair{n}", "category": "chair",
                                "position": [x + 0.85 * math.cos(a), y + 0.85 * math.sin(a)],
                                "yaw": a + math.pi})
    return ({"name": "cafeteria", "room": {"polygon": [[0, 0], [20, 0], [20, 14], [0, 14]]},
             "objects": objects, "snapshot_points": [{"id": "p1", "pose": [1.0, 1.0, 0.0]}]},
            "built-in 20 x 14 m hall")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--python-astar", action="store_true")
    args = ap.parse_args()
    spec, source = cafeteria_scene()
    world = SceneWorld.from_scene(spec)
    grid = scene_grid(world, 0.05)
    t0 = time.perf_counter()
    cmap = build_costmap(grid)
    t_costmap = time.perf_counter() - t0
    # the largest connected free space (a crowded hall leaves islands the robot cannot reach)
    labels, _ = ndimage.label(np.isfinite(cmap.weights), structure=np.ones((3, 3), bool))
    free = np.argwhere(labels == np.argmax(np.bincount(labels.ravel())[1:]) + 1)
    xy = cmap.to_world(free)
    # the farthest-apart free cells along both diagonals: "across the cafeteria"
    queries = []
    for sgn in (1, -1):
        key = xy[:, 0] + sgn * xy[:, 1]
        a, b = xy[np.argmin(key)], xy[np.argmax(key)]
        queries += [(a, b), (b, a)]
    results = {}
    for backend in ["pyastar2d"] + (["python"] if args.python_astar else []):
        times, lengths = [], []
        reps = args.repeat if backend == "pyastar2d" else 2
        for a, b in queries:
            plan(cmap, Pose2D(*a), Pose2D(*b), planner=backend)  # warm-up
            for _ in range(reps):
                t = time.perf_counter()
                p = plan(cmap, Pose2D(*a), Pose2D(*b), planner=backend)
                times.append(time.perf_counter() - t)
            lengths.append(path_length(p))
        results[backend] = {"median_ms": round(1000 * statistics.median(times), 2),
                            "max_ms": round(1000 * max(times), 2), "plans": len(times),
                            "mean_path_m": round(float(np.mean(lengths)), 2)}
    out = {"map": source, "cells": list(grid.shape), "resolution": grid.resolution,
           "costmap_ms": round(1000 * t_costmap, 1), "target_ms": 20.0, **results,
           "meets_target": results["pyastar2d"]["median_ms"] <= 20.0}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"map: {source}, {grid.shape[1]} x {grid.shape[0]} cells at {grid.resolution} m; "
              f"costmap {out['costmap_ms']} ms")
        for k, r in results.items():
            print(f"{k:10s} median {r['median_ms']:7.2f} ms  max {r['max_ms']:7.2f} ms  "
                  f"({r['plans']} plans, path {r['mean_path_m']} m)")
        print(f"target <= 20 ms: {'met' if out['meets_target'] else 'NOT met'}")


if __name__ == "__main__":
    main()
