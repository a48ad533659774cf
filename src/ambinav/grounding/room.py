"""The room's corners, for "the plant in the corner": from the best outline objects.json leads to.

    corners, source = room_corners(omap)    # (k, 2) map-frame vertices, "occupancy"

In order of preference:
1. ``"room": {"polygon": [[x, y], ...]}`` in objects.json (a dataset's or a scene's outline);
2. the occupancy map (``map.yaml`` + ``map.pgm``) next to the sweeps the map was made from
   (``"sweeps"`` in objects.json; ``ambinav sim render`` and a robot's recording put it in the
   sweeps' parent folder): the convex hull of the occupied cells (the walls the LiDAR hit) -
   its bounding rectangle when the hull nearly fills it (an unseen corner comes back), else the
   hull simplified to its corners;
3. with neither, the bounding box of the objects and the snapshot points - a guess: the walls
   may stand well beyond the outermost objects.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ambinav.errors import AmbinavError
from ambinav.mapping.objectmap import ObjectMap

SIMPLIFY_M = 0.25  # m: outline wiggles smaller than this are not corners
RECTANGULAR = 0.93  # a hull filling this share of its bounding rectangle is taken as a rectangular room


def room_corners(omap: ObjectMap) -> tuple[np.ndarray, str]:
    """``(k, 2)`` corners of the room in the map frame and where they came from."""
    poly = _polygon(omap.extra.get("room"))
    if poly is not None:
        return poly, "room polygon"
    for path in _occupancy_files(omap):
        try:
            corners = occupancy_corners(path)
        except (AmbinavError, OSError, ValueError):
            continue  # an unreadable map is no worse than none
        if corners is not None:
            return corners, "occupancy"
    pts = [omap.centers()[:, :2]] + [np.array([[s.pose.x, s.pose.y]]) for s in omap.snapshot_points]
    xy = np.concatenate(pts) if len(omap.objects) else np.zeros((1, 2))
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]), "bounding box"


def occupancy_corners(yaml_path: str | Path) -> np.ndarray | None:
    """Corners ``(k, 2)`` of the convex hull of an occupancy map's occupied cells, None if too few."""
    import cv2

    from ambinav.mapping.occupancy import OCCUPIED, OccupancyGrid

    grid = OccupancyGrid.load(yaml_path)
    rc = np.argwhere(grid.data == OCCUPIED)
    if len(rc) < 3:
        return None
    xy = grid.cell_to_world(rc).astype(np.float32)
    hull = cv2.convexHull(xy)
    rect = cv2.minAreaRect(hull)
    if cv2.contourArea(hull) >= RECTANGULAR * rect[1][0] * rect[1][1]:
        # most rooms are rectangles: a corner the LiDAR never saw is where the walls would meet
        return cv2.boxPoints(rect).astype(float)
    simple = cv2.approxPolyDP(hull, SIMPLIFY_M, True).reshape(-1, 2)
    return simple.astype(float) if len(simple) >= 3 else None


def _polygon(room) -> np.ndarray | None:
    if not isinstance(room, dict):
        return None
    try:
        poly = np.asarray(room.get("polygon"), float)
    except (TypeError, ValueError):
        return None
    if poly.ndim != 2 or poly.shape[0] < 3 or poly.shape[1] != 2 or not np.isfinite(poly).all():
        return None
    return poly


def _occupancy_files(omap: ObjectMap) -> list[Path]:
    sweeps = omap.extra.get("sweeps")
    out: list[Path] = []
    for s in sweeps if isinstance(sweeps, list) else []:
        if not isinstance(s, str):
            continue
        for cand in (Path(s).parent / "map.yaml", Path(s) / "map.yaml"):
            if cand.is_file() and cand not in out:
                out.append(cand)
    return out
