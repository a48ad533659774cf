"""A* over a costmap, then line-of-sight path simplification.

    path = plan(cmap, start=Pose2D(1.0, 1.0), goal=Pose2D(6.0, 4.5))   # (n, 2) map-frame xy

Two A* backends give the same cost: ``pyastar2d`` (C++, the default: 30-50x faster than Python
here, see benchmarks/plan_speed.py) and ``python`` (heapq over the same 8-connected cost model,
kept as the reference the tests compare against). The cost of a move is the weight of the
cell entered (diagonal and straight moves cost the same, as in pyastar2d), so raw paths
zig-zag; ``simplify`` replaces them with the fewest straight segments that keep a clearance
of at least the robot radius plus ``slack``.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable

import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.navigation.costmap import Costmap

PLANNERS: dict[str, Callable[[np.ndarray, tuple[int, int], tuple[int, int]], np.ndarray | None]] = {}


def register_planner(name: str):
    def deco(fn):
        PLANNERS[name] = fn
        return fn
    return deco


@register_planner("pyastar2d")
def astar_pyastar2d(weights: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> np.ndarray | None:
    """(n, 2) int (row, col) cells from start to goal, or None when there is no path."""
    import pyastar2d

    return pyastar2d.astar_path(weights, start, goal, allow_diagonal=True)


@register_planner("python")
def astar_python(weights: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> np.ndarray | None:
    """Reference A*: heapq, 8-connected, Chebyshev heuristic (admissible for weights >= 1)."""
    rows, cols = weights.shape
    w = weights.ravel()
    s, g = start[0] * cols + start[1], goal[0] * cols + goal[1]
    gr, gc = goal
    cost = {s: 0.0}
    parent = {s: -1}
    heap = [(0.0, s)]
    steps = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]
    closed = set()
    while heap:
        _, cur = heapq.heappop(heap)
        if cur == g:
            break
        if cur in closed:
            continue
        closed.add(cur)
        r, c = divmod(cur, cols)
        base = cost[cur]
        for dr, dc in steps:
            nr, nc = r + dr, c + dc
            if 0 <= nr < rows and 0 <= nc < cols:
                n = nr * cols + nc
                wn = w[n]
                if wn == math.inf:
                    continue
                new = base + wn
                if new < cost.get(n, math.inf):
                    cost[n] = new
                    parent[n] = cur
                    heapq.heappush(heap, (new + max(abs(nr - gr), abs(nc - gc)), n))
    if g not in parent:
        return None
    out = [g]
    while parent[out[-1]] != -1:
        out.append(parent[out[-1]])
    return np.array([divmod(i, cols) for i in out[::-1]], dtype=np.int32)


def path_cost(weights: np.ndarray, cells: np.ndarray) -> float:
    """Sum of the weights of the cells entered after the first (the A* objective)."""
    return float(weights[cells[1:, 0], cells[1:, 1]].sum())


def plan(costmap: Costmap, start, goal, *, planner: str = "pyastar2d", simplify_path: bool = True,
         slack: float = 0.08) -> np.ndarray:
    """(n, 2) map-frame waypoints from start to goal (both Pose2D or (x, y)), n >= 2.

    InputError when the start or goal is off the map, the goal is inside an obstacle (or
    closer to one than the robot radius), or no path connects them.
    """
    if planner not in PLANNERS:
        raise InputError(f"unknown planner {planner!r}; choose one of: {', '.join(sorted(PLANNERS))}.")
    sxy, gxy = _xy(start, "start"), _xy(goal, "goal")
    rc = costmap.to_cells(np.stack([sxy, gxy]))
    inside = costmap.inside(rc)
    for ok, name, xy in ((inside[0], "start", sxy), (inside[1], "goal", gxy)):
        if not ok:
            raise InputError(f"the {name} ({xy[0]:.2f}, {xy[1]:.2f}) lies off the map.")
    s, g = (int(rc[0, 0]), int(rc[0, 1])), (int(rc[1, 0]), int(rc[1, 1]))
    if costmap.obstacle[g]:
        raise InputError(f"the goal ({gxy[0]:.2f}, {gxy[1]:.2f}) lies inside an obstacle.")
    if not np.isfinite(costmap.weights[g]):
        raise InputError(f"the goal ({gxy[0]:.2f}, {gxy[1]:.2f}) is {costmap.clearance[g]:.2f} m from an "
                         f"obstacle, closer than the robot radius {costmap.robot_radius:.2f} m.")
    if costmap.obstacle[s]:
        raise InputError(f"the start ({sxy[0]:.2f}, {sxy[1]:.2f}) lies inside an obstacle.")
    weights = _escape_start(costmap, s)
    cells = PLANNERS[planner](weights, s, g)
    if cells is None or len(cells) == 0:
        raise InputError(f"no path from ({sxy[0]:.2f}, {sxy[1]:.2f}) to ({gxy[0]:.2f}, {gxy[1]:.2f}): "
                         "the goal is not reachable.")
    pts = costmap.to_world(cells)
    pts[0], pts[-1] = sxy, gxy
    if simplify_path:
        pts = simplify(costmap, pts, slack=slack)
    return pts if len(pts) >= 2 else np.stack([sxy, gxy])


def _escape_start(costmap: Costmap, s: tuple[int, int]) -> np.ndarray:
    """Weights where a robot that starts inside the inflated zone (but not in an obstacle) may
    drive out of it: such cells near the start become expensive instead of forbidden."""
    if np.isfinite(costmap.weights[s]):
        return costmap.weights
    w = costmap.weights.copy()
    r = int(math.ceil(costmap.robot_radius / costmap.resolution)) + 1
    r0, r1 = max(0, s[0] - r), min(w.shape[0], s[0] + r + 1)
    c0, c1 = max(0, s[1] - r), min(w.shape[1], s[1] + r + 1)
    patch = w[r0:r1, c0:c1]
    free = ~costmap.obstacle[r0:r1, c0:c1] & ~np.isfinite(patch)
    patch[free] = 50.0
    return w


def segment_clear(costmap: Costmap, a, b, min_clearance: float) -> bool:
    """Whether the segment from ``a`` (2,) to ``b`` (2,) keeps ``min_clearance`` metres from
    every obstacle, sampled every half cell: clearance changes by at most 1 m per metre, so
    between samples it dips at most a quarter cell below them (the ``slack`` of ``simplify``
    covers that)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    k = max(2, int(math.ceil(np.linalg.norm(b - a) / (costmap.resolution / 2))) + 1)
    t = np.linspace(0.0, 1.0, k)[:, None]
    return bool((costmap.clearance_at(a + (b - a) * t) >= min_clearance - 1e-6).all())


def simplify(costmap: Costmap, pts: np.ndarray, *, slack: float = 0.08) -> np.ndarray:
    """String pulling: from each kept point, jump to the farthest later point in sight (found
    by bisection over the raw path, so a plan stays within a few ms).

    "In sight" means the segment keeps ``robot_radius + slack`` clearance, or, near a start or
    goal inside the soft zone, no less clearance than the raw path has there."""
    pts = np.asarray(pts, float)
    if len(pts) <= 2:
        return pts
    need = costmap.robot_radius + slack
    raw = costmap.clearance_at(pts)
    out = [pts[0]]
    i, n = 0, len(pts)
    while i < n - 1:
        def visible(j: int, i: int = i) -> bool:
            return segment_clear(costmap, pts[i], pts[j], min(need, raw[i:j + 1].min()))

        lo, hi = i + 1, n - 1
        if visible(hi):
            lo = hi
        else:
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if visible(mid):
                    lo = mid
                else:
                    hi = mid
        i = lo
        out.append(pts[i])
    return np.array(out)


def path_length(path: np.ndarray) -> float:
    """Length (m) of a polyline (n, 2)."""
    path = np.asarray(path, float)
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum()) if len(path) > 1 else 0.0


def _xy(p, name: str) -> np.ndarray:
    if isinstance(p, Pose2D):
        return np.array([p.x, p.y])
    arr = np.asarray(p, dtype=float).reshape(-1)
    if arr.shape[0] < 2 or not np.all(np.isfinite(arr[:2])):
        raise InputError(f"the {name} must be finite [x, y] metres, got {p!r}.")
    return arr[:2].copy()
