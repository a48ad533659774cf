"""Time per simulated RGB-D view (RGB + z-depth + instance mask) in each of the paper's five spaces.

    .venv/bin/python benchmarks/render_speed.py [--views 8] [--width 640 --height 480] [--seed 0] [--json]

Target: <= 0.5 s per 640x480 view on a 2-core CPU (Mesa software EGL), cafeteria included.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from ambinav.geometry.camera import CameraIntrinsics, Pose2D  # noqa: E402
from ambinav.mapping.sweep import view_yaws  # noqa: E402
from ambinav.sim.generate import SPACES, generate_scene  # noqa: E402
from ambinav.sim.lidar import lidar_map  # noqa: E402
from ambinav.sim.render import DEFAULT_HFOV, Simulator  # noqa: E402
from ambinav.sim.scene import SceneSpec  # noqa: E402

TARGET_S = 0.5


def bench_space(space: str, seed: int, views: int, width: int, height: int) -> dict:
    scene = SceneSpec.model_validate(generate_scene(space, seed))
    t0 = time.perf_counter()
    sim = Simulator(scene, CameraIntrinsics.from_fov(width, height, DEFAULT_HFOV))
    build = time.perf_counter() - t0
    x, y, yaw = scene.snapshot_points[0].pose
    sim.view(Pose2D(x, y, yaw))  # warm-up: first draw uploads textures
    times = []
    for vyaw in view_yaws(yaw, views):
        t = time.perf_counter()
        sim.view(Pose2D(x, y, vyaw))
        times.append(time.perf_counter() - t)
    t = time.perf_counter()
    lidar_map(sim.world, [p.pose[:2] for p in scene.snapshot_points])
    lidar = time.perf_counter() - t
    out = {"space": space, "objects": len(scene.objects), "geoms": int(sim.world.model.ngeom),
           "build_s": round(build, 3), "view_mean_s": round(statistics.mean(times), 4),
           "view_median_s": round(statistics.median(times), 4), "view_max_s": round(max(times), 4),
           "lidar_map_s": round(lidar, 3), "points": len(scene.snapshot_points)}
    sim.close()
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--views", type=int, default=8)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--spaces", nargs="*", default=list(SPACES))
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    rows = [bench_space(s, a.seed, a.views, a.width, a.height) for s in a.spaces]
    worst = max(r["view_mean_s"] for r in rows)
    summary = {"width": a.width, "height": a.height, "views": a.views, "target_s": TARGET_S,
               "worst_view_mean_s": worst, "meets_target": worst <= TARGET_S, "spaces": rows}
    if a.json:
        print(json.dumps(summary, indent=1))
        return
    print(f"{a.width}x{a.height}, {a.views} views per space, RGB + depth + instances")
    print(f"{'space':<16}{'objects':>8}{'geoms':>7}{'build s':>9}{'view mean s':>13}{'median':>8}{'max':>8}{'lidar s':>9}")
    for r in rows:
        print(f"{r['space']:<16}{r['objects']:>8}{r['geoms']:>7}{r['build_s']:>9.2f}{r['view_mean_s']:>13.3f}"
              f"{r['view_median_s']:>8.3f}{r['view_max_s']:>8.3f}{r['lidar_map_s']:>9.2f}")
    print(f"worst mean {worst:.3f} s per view; target {TARGET_S} s: {'met' if worst <= TARGET_S else 'NOT met'}")


if __name__ == "__main__":
    main()
