"""2D LiDAR in the simulated world and the occupancy maps built from it.

    ranges = scan(world, (4.0, 3.2))                   # (n_rays,) metres, inf = no return
    grid = lidar_map(world, [(4.0, 3.2)])              # log-odds map from the snapshot points
    gt = ground_truth_map(scene)                       # occupancy from the geometry itself

Both maps share one frame: the room's bounding box plus a margin, ``RESOLUTION`` per cell.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ambinav.mapping.occupancy import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from ambinav.sim.scene import (
    ROBOT_HEIGHT,
    SceneSpec,
    _points_in_polygon,
    _points_in_rect,
    base_height,
    footprint,
)
from ambinav.sim.world import LIDAR_GROUPS, WALL_T, World

RESOLUTION = 0.05  # m per cell
LIDAR_HEIGHT = 0.25  # m
N_RAYS = 1440  # 0.25°: neighbouring beams land < 5 cm apart up to 11 m
MAX_RANGE = 12.0  # m
L_FREE, L_OCC, L_MIN, L_MAX = -0.4, 2.0, -4.0, 4.0
OCC_THRESH, FREE_THRESH = 0.5, -0.3


def ray_angles(n_rays: int = N_RAYS) -> np.ndarray:
    """(n_rays,) beam angles in the map frame, counter-clockwise from +x."""
    return np.arange(n_rays) * (2 * math.pi / n_rays)


def scan(world: World, xy, height: float = LIDAR_HEIGHT, n_rays: int = N_RAYS,
         max_range: float = MAX_RANGE, rng: np.random.Generator | None = None,
         sigma: float = 0.01) -> np.ndarray:
    """A 360° scan from ``xy`` at ``height``: (n_rays,) ranges in metres, inf where nothing is hit.
    With ``rng``, Gaussian range noise of ``sigma`` metres is added."""
    a = ray_angles(n_rays)
    vec = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1).ravel()
    pnt = np.array([xy[0], xy[1], height], float)
    geomid = np.zeros(n_rays, np.int32)
    dist = np.zeros(n_rays, float)
    mujoco.mj_multiRay(world.model, world.data, pnt, vec, LIDAR_GROUPS, True, -1, geomid, dist,
                       None, n_rays, max_range)
    r = np.where((geomid >= 0) & (dist >= 0) & (dist <= max_range), dist, np.inf)
    if rng is not None:
        r = r + rng.normal(0.0, sigma, r.shape) * np.isfinite(r)
    return r


def map_frame(scene: SceneSpec, resolution: float = RESOLUTION, margin: float = 0.5) -> tuple[tuple[float, float, float], tuple[int, int]]:
    """Origin (x, y, 0) of the lower-left cell and (rows, cols) covering the room plus a margin."""
    poly = np.asarray(scene.room.polygon, float)
    lo, hi = poly.min(0) - margin, poly.max(0) + margin
    lo = np.floor(lo / resolution) * resolution
    cols, rows = np.ceil((hi - lo) / resolution).astype(int)
    return (float(lo[0]), float(lo[1]), 0.0), (int(rows), int(cols))


def integrate(grid_logodds: np.ndarray, origin, resolution: float, xy, ranges: np.ndarray,
              max_range: float = MAX_RANGE) -> None:
    """Add one scan taken at ``xy`` to a (rows, cols) float log-odds array, in place.

    Cells a beam passes through get ``L_FREE`` once per beam; the cell it ends in ``L_OCC``.
    """
    rows, cols = grid_logodds.shape
    a = ray_angles(len(ranges))
    hit = np.isfinite(ranges)
    reach = np.where(hit, ranges, max_range)
    step = resolution / 2
    t = np.arange(0, reach.max() + step, step)  # (m,)
    free = t[None, :] < (reach[:, None] - resolution * 0.75)  # (n, m) samples short of the hit
    px = xy[0] + np.cos(a)[:, None] * t[None]
    py = xy[1] + np.sin(a)[:, None] * t[None]
    c = np.floor((px - origin[0]) / resolution).astype(np.int64)
    r = np.floor((py - origin[1]) / resolution).astype(np.int64)
    ok = free & (r >= 0) & (r < rows) & (c >= 0) & (c < cols)
    beam = np.broadcast_to(np.arange(len(a))[:, None], ok.shape)
    flat = np.unique(beam[ok] * (rows * cols) + r[ok] * cols + c[ok]) % (rows * cols)
    np.add.at(grid_logodds.reshape(-1), flat, L_FREE)
    hx, hy = xy[0] + np.cos(a[hit]) * ranges[hit], xy[1] + np.sin(a[hit]) * ranges[hit]
    hc = np.floor((hx - origin[0]) / resolution).astype(np.int64)
    hr = np.floor((hy - origin[1]) / resolution).astype(np.int64)
    okh = (hr >= 0) & (hr < rows) & (hc >= 0) & (hc < cols)
    np.add.at(grid_logodds, (hr[okh], hc[okh]), L_OCC)
    np.clip(grid_logodds, L_MIN, L_MAX, out=grid_logodds)


def to_grid(logodds: np.ndarray, origin, resolution: float) -> OccupancyGrid:
    """Trinary occupancy grid from log-odds (occupied above OCC_THRESH, free below FREE_THRESH)."""
    data = np.full(logodds.shape, UNKNOWN, np.int8)
    data[logodds < FREE_THRESH] = FREE
    data[logodds > OCC_THRESH] = OCCUPIED
    return OccupancyGrid(data, resolution, tuple(origin))


def lidar_map(world: World, points, resolution: float = RESOLUTION,
              rng: np.random.Generator | None = None) -> OccupancyGrid:
    """Log-odds occupancy map from a 360° scan at each (x, y) in ``points``."""
    origin, shape = map_frame(world.scene, resolution)
    L = np.zeros(shape, np.float32)
    for xy in points:
        integrate(L, origin, resolution, xy, scan(world, xy, rng=rng))
    return to_grid(L, origin, resolution)


def ground_truth_map(scene: SceneSpec, resolution: float = RESOLUTION) -> OccupancyGrid:
    """Occupancy from the geometry: walls (a band of WALL_T outside the polygon) and the
    footprints of everything the robot could hit are occupied, the rest of the room is free,
    beyond the walls is unknown. A cell counts as occupied when its centre is within half a
    cell of a wall or footprint, so thin objects still show."""
    origin, (rows, cols) = map_frame(scene, resolution)
    poly = np.asarray(scene.room.polygon, float)
    rr, cc = np.mgrid[0:rows, 0:cols]
    centres = np.stack([origin[0] + (cc.ravel() + 0.5) * resolution,
                        origin[1] + (rr.ravel() + 0.5) * resolution], axis=1)
    inside = _points_in_polygon(centres, poly, 0.0)
    near_wall = _points_in_polygon(centres, poly, WALL_T + resolution / 2)
    data = np.full(rows * cols, UNKNOWN, np.int8)
    data[near_wall] = OCCUPIED
    interior = inside & ~_near_boundary(centres, poly, resolution / 2)
    data[interior] = FREE
    for o in scene.objects:
        if o.category == "window" or base_height(scene, o) >= ROBOT_HEIGHT:
            continue
        fp = footprint(o)
        lo, hi = fp.min(0) - resolution, fp.max(0) + resolution
        sel = np.flatnonzero((centres[:, 0] >= lo[0]) & (centres[:, 0] <= hi[0])
                             & (centres[:, 1] >= lo[1]) & (centres[:, 1] <= hi[1]))
        data[sel[_points_in_rect(centres[sel], fp, resolution / 2)]] = OCCUPIED
    return OccupancyGrid(data.reshape(rows, cols), resolution, origin)


def _near_boundary(pts: np.ndarray, poly: np.ndarray, tol: float) -> np.ndarray:
    from ambinav.sim.scene import _dist_to_boundary

    return _dist_to_boundary(pts, poly) <= tol
