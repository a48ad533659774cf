"""Which way objects face (``MapObject.front``), from the geometry of their points.

    front = fronts(categories, centers, sizes, yaws, points, owner, viewers)   # (m,) rad, NaN: none

How a category's front is found (``FRONT_FROM``):

- ``back``: the tall part is at the back — a chair's or sofa's backrest, a laptop's screen. The
  front points from the centroid of the object's high points (above ``HIGH`` of its height)
  to its centre, along the box axis where that offset is the larger share of the half extent.
- ``viewer``: objects on or in a wall and furniture that stands against one (whiteboards, TVs,
  doors, windows, cabinets, shelves, counters) face away from the wall, towards the free side:
  the side of their thin (depth) axis the cameras that saw them stand on.

Either way the direction is snapped to the box's axes: the nearest of the four for ``back``,
the nearer end of the depth axis (own x) for ``viewer``. Categories not listed (tables, cups,
plants...) get no front.

A display can say more (``seen_from``: the sum of unit vectors to the cameras that saw its
screen, minus those to the cameras that saw its back; see ``ambinav.mapping.describe``): a
monitor faces that way rather than towards every camera (one on a desk is often seen from
behind), and a laptop whose backrest rule points away from it takes the box axis nearest it.
"""

from __future__ import annotations

import numpy as np

from ambinav.geometry.camera import wrap_angle

FRONT_FROM: dict[str, str] = {
    "chair": "back", "sofa": "back", "laptop": "back",
    "whiteboard": "viewer", "tv": "viewer", "monitor": "viewer", "door": "viewer", "window": "viewer",
    "cabinet": "viewer", "shelf": "viewer", "counter": "viewer",
}
HIGH = 0.7  # share of the height above which a point belongs to the backrest
MIN_HIGH = 8  # fewer high points than this: no front from the back
MIN_OFFSET = 0.03  # m; a backrest centroid this close to the centre says nothing


def fronts(categories, centers: np.ndarray, sizes: np.ndarray, yaws: np.ndarray, points: np.ndarray,
           owner: np.ndarray, viewers: np.ndarray, seen_from: np.ndarray | None = None) -> np.ndarray:
    """(m,) front yaw (rad, map frame) of m objects, NaN where unknown.

    categories (m,) str; centers, sizes (m, 3) and yaws (m,) their boxes; points (N, 3) map-frame
    points of their masks with owner (N,) the object index of each (-1: none); viewers (m, 2) the
    mean position of the cameras that saw each object; seen_from (m, 2) optional direction the
    front is known to lie towards (NaN rows: unknown).
    """
    m = len(centers)
    out = np.full(m, np.nan)
    if m == 0:
        return out
    how = np.array([FRONT_FROM.get(str(c), "") for c in categories])
    bottom = centers[:, 2] - sizes[:, 2] / 2.0
    sel = owner >= 0
    o, p = owner[sel], points[sel]
    high = p[:, 2] > bottom[o] + HIGH * sizes[o, 2]
    n_high = np.bincount(o[high], minlength=m)
    with np.errstate(invalid="ignore", divide="ignore"):
        hx = np.bincount(o[high], p[high, 0], minlength=m) / n_high
        hy = np.bincount(o[high], p[high, 1], minlength=m) / n_high
    back = np.c_[centers[:, 0] - hx, centers[:, 1] - hy]
    use_back = (how == "back") & (n_high >= MIN_HIGH) & (np.hypot(back[:, 0], back[:, 1]) >= MIN_OFFSET)
    # The offset in the box's own axes, as a share of its half extent there: a sofa's backrest
    # lies at one end of its short axis, and seen from one end only the near half of it shows,
    # which pulls the centroid along the long axis by more metres but a smaller share.
    c, s = np.cos(yaws), np.sin(yaws)
    with np.errstate(invalid="ignore", divide="ignore"):
        nx = (c * back[:, 0] + s * back[:, 1]) / np.maximum(sizes[:, 0] / 2, 1e-3)
        ny = (c * back[:, 1] - s * back[:, 0]) / np.maximum(sizes[:, 1] / 2, 1e-3)
    quarter = np.where(np.abs(nx) >= np.abs(ny), np.where(nx >= 0, 0, 2), np.where(ny >= 0, 1, -1))
    out = np.where(use_back, wrap_angle(yaws + quarter * np.pi / 2), out)
    known = np.zeros(m, bool) if seen_from is None else np.all(np.isfinite(seen_from), axis=1)
    if known.any():
        # a backrest rule pointing away (over 90 degrees) from the side the screen was seen on takes
        # the axis nearest that side
        toward = np.arctan2(seen_from[:, 1], seen_from[:, 0])
        wrong = use_back & known & (np.cos(out - toward) < 0)
        out = np.where(wrong, wrap_angle(yaws + np.round((toward - yaws) / (np.pi / 2)) * np.pi / 2), out)
    view = np.where(known[:, None], seen_from, viewers - centers[:, :2])
    use_view = (how == "viewer") & np.all(np.isfinite(view), axis=1)
    half = np.round((np.arctan2(view[:, 1], view[:, 0]) - yaws) / np.pi)
    return np.where(use_view, wrap_angle(yaws + half * np.pi), out)
