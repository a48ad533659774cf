"""From the map-frame points of each detection to one box per physical object.

    obs = estimate_observations(points, det_of_point, table, cams)   # one row per detection
    labels = associate(obs)                                          # (n,) cluster per detection

Position estimate of one detection (``estimator="robust"``, the default):

1. Height band: points below ``FLOOR_CUT`` (floor leaking into the mask) or above
   ``CEILING_CUT`` are dropped.
2. Outliers along the view ray: only the gap-free run of horizontal ranges that holds the
   median is kept (a mask leaking onto the wall behind or a neighbour jumps in range).
3. Trimmed extents: 2-98 % quantiles across the ray give the lateral centre (the silhouette is
   seen whole, unless a side is cut by the image border or an occluder: then the free side and
   the prior's width place it); along the ray the near edge is the 3 % quantile.
4. Visible-surface bias: a camera sees the front of a chair, not its centre. The centre along
   the ray is the near edge plus half the object's depth along the ray, taken from the category
   size prior rotated by the fitted yaw, or half the visible depth when that is larger. When
   an occluder hides the object's lower part (a chair behind a table), its near edge is unknown
   and the centre of the seen depth is used.

``estimator="mean"`` is the paper's: the mean of all projected points (no band, no trimming).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ambinav.geometry.camera import wrap_angle

FLOOR_CUT = 0.04  # m; floor pixels leak into masks; depth noise keeps them below this
CEILING_CUT = 2.6  # m
MIN_POINTS = 12  # fewer valid points than this: the detection is not placed
EDGE_PX = 2.0  # a box this close to the left/right border is truncated
MAX_RANGE = 10.0  # m; farther depth readings are not trusted (as sweep.clean_depth)


def size_prior(category: str) -> np.ndarray | None:
    """(3,) default extents along the object's own x (front), y, z for a known category."""
    from ambinav.sim.scene import CATEGORIES  # the shared category table (plain data)

    info = CATEGORIES.get(category)
    return None if info is None else np.asarray(info.size, float)


@dataclass
class Observations:
    """One placed detection per row (arrays with the detection count n first).

    view (n,) index into the flat camera list; det (n,) detection index within its view;
    category (n,) str; score (n,); bbox (n, 4) pixels; center (n, 3), size (n, 3) along the
    object's own axes, yaw (n,) rad, all in the map frame; weight (n,) trust in the estimate;
    truncated (n,) bool, box cut by the image's left or right border; n_points (n,) inliers;
    visible (n, 4, 2) footprint of the seen points alone (a truncated view's reliable part).
    """

    view: np.ndarray
    det: np.ndarray
    category: np.ndarray
    score: np.ndarray
    bbox: np.ndarray
    center: np.ndarray
    size: np.ndarray
    yaw: np.ndarray
    weight: np.ndarray
    truncated: np.ndarray
    n_points: np.ndarray
    visible: np.ndarray

    def __len__(self) -> int:
        return len(self.view)


@dataclass(frozen=True)
class Cuts:
    """Which sides of a detection's box are cut — by the image border or by something nearer
    in front (an occluder) — so that the seen extent there is only a bound."""

    left: bool = False
    right: bool = False
    top: bool = False
    bottom: bool = False
    bottom_occluded: bool = False  # cut at the bottom by an occluder, not the image border

    @property
    def sideways(self) -> bool:
        return self.left or self.right


def find_cuts(depth: np.ndarray, box, z_near: float, height_of=None, band: int = 3,
              margin: float = 0.15, share: float = 0.3) -> Cuts:
    """Cuts of ``box`` [x1, y1, x2, y2] in a z-depth image (H, W); 0, NaN, negative = no reading.

    A side is cut when the box touches the image border there, or when ``share`` of the valid
    readings in a ``band``-pixel strip just outside it are nearer than ``z_near - margin`` and
    above the floor (``height_of(u, v, z) -> (n,)`` map heights of pixels; the floor beside an
    object is nearer than its back but hides nothing).
    """
    h, w = depth.shape
    x1, y1, x2, y2 = (int(round(float(v))) for v in box)
    x1, y1, x2, y2 = max(x1, 0), max(y1, 0), min(x2, w), min(y2, h)

    def occluded(r0, r1, c0, c1) -> bool:
        strip = depth[r0:r1, c0:c1]
        valid = (strip > 0) & (strip < MAX_RANGE)  # False for NaN too
        n_valid = int(valid.sum())
        if n_valid == 0:
            return False
        rr, cc = np.nonzero(valid & (strip < z_near - margin))
        if len(rr) < share * n_valid:
            return False
        if height_of is not None:
            rr, cc = rr[height_of(cc + c0, rr + r0, strip[rr, cc]) > FLOOR_CUT + 0.03], cc
        return len(rr) >= share * n_valid

    edge = int(EDGE_PX)
    left_b, right_b = x1 <= edge, x2 >= w - edge
    top_b, bottom_b = y1 <= edge, y2 >= h - edge
    bottom_occ = not bottom_b and occluded(y2, y2 + band, x1, x2)
    return Cuts(left=left_b or occluded(y1, y2, max(x1 - band, 0), x1),
                right=right_b or occluded(y1, y2, x2, x2 + band),
                top=top_b or occluded(max(y1 - band, 0), y1, x1, x2),
                bottom=bottom_b or bottom_occ, bottom_occluded=bottom_occ)


def depth_cluster(r: np.ndarray, gap: float = 0.3) -> np.ndarray:
    """Mask (m,) of the ranges ``r`` (m,) in the same gap-free run as their median: a mask that
    leaks onto the wall behind or a neighbour is cut where the ranges jump by ``gap``."""
    rs = np.sort(r)
    breaks = np.flatnonzero(np.diff(rs) > gap)
    mid = len(rs) // 2
    lo, hi = breaks[breaks < mid], breaks[breaks >= mid]
    r_min = rs[lo[-1] + 1] if len(lo) else -np.inf
    r_max = rs[hi[0]] if len(hi) else np.inf
    return (r >= r_min) & (r <= r_max)


def _quantiles(x: np.ndarray, qs) -> list[float]:
    """Quantiles (nearest rank) of a 1-D array; one sort, cheaper than np.percentile on small sets."""
    xs = np.sort(x)
    n = len(xs) - 1
    return [float(xs[int(round(q * n))]) for q in qs]


def estimate_box(P: np.ndarray, cam: np.ndarray, prior: np.ndarray | None, cuts: Cuts = Cuts(),
                 estimator: str = "robust"):
    """Box of one detection from its map-frame points ``P`` (m, 3) seen from camera centre
    ``cam`` (3,). Returns (center (3,), size (3,), yaw, n_inliers, visible (4, 2)), or None with
    too few points; ``visible`` is the footprint of the seen points alone.

    ``cuts`` says which sides of the box are cut (image border, occluder): there the prior
    size completes the seen extent.
    """
    if estimator == "mean":
        if len(P) < MIN_POINTS:
            return None
        lo, hi = np.percentile(P, [2, 98], axis=0)
        vis = cv2.boxPoints(cv2.minAreaRect(P[:, :2].astype(np.float32))).astype(float)
        return P.mean(axis=0).astype(float), np.maximum(hi - lo, 0.02), 0.0, len(P), vis
    P = P[(P[:, 2] > FLOOR_CUT) & (P[:, 2] < CEILING_CUT)]
    if len(P) < MIN_POINTS:
        return None
    d = P[:, :2] - cam[:2].astype(np.float32)
    keep = depth_cluster(np.hypot(d[:, 0], d[:, 1]))
    P, d = P[keep], d[keep]
    if len(P) < MIN_POINTS:
        return None
    ray = d.mean(axis=0).astype(float)
    ray /= max(np.linalg.norm(ray), 1e-9)
    perp = np.array([-ray[1], ray[0]])  # to the camera's left: image left
    a, s = d @ ray.astype(np.float32), d @ perp.astype(np.float32)
    s_lo, s_hi = _quantiles(s, (0.02, 0.98))
    a_lo, a_hi = _quantiles(a, (0.03, 0.97))
    rect = cv2.minAreaRect(P[:, :2].astype(np.float32))
    yaw, dims = _fit_yaw(rect, prior)
    shape = dims if prior is None else prior[:2]
    rel = yaw - math.atan2(ray[1], ray[0])
    depth_along = abs(shape[0] * math.cos(rel)) + abs(shape[1] * math.sin(rel))
    width_across = abs(shape[0] * math.sin(rel)) + abs(shape[1] * math.cos(rel))
    extent = max(depth_along, a_hi - a_lo)
    if cuts.bottom_occluded:
        along = (a_lo + a_hi) / 2.0  # its near part may hide behind the occluder: no push
    else:
        along = a_lo + extent / 2.0
    across = (s_lo + s_hi) / 2.0
    if width_across > s_hi - s_lo and cuts.left != cuts.right:
        across = s_lo + width_across / 2.0 if cuts.left else s_hi - width_across / 2.0
    xy = cam[:2] + along * ray + across * perp
    if prior is not None:
        dims = np.maximum(dims, prior[:2])
    bottom, top = _quantiles(P[:, 2], (0.01, 0.99))
    if prior is not None and cuts.bottom:
        bottom = max(0.0, min(bottom, top - prior[2]))
    if prior is not None and cuts.top:
        top = max(top, bottom + prior[2])
    if bottom < 0.12:  # standing on the floor; its lowest few cm fell in the floor band
        bottom = 0.0
    h = max(top - bottom, 0.02)
    vis = cv2.boxPoints(rect).astype(float)
    return np.array([xy[0], xy[1], bottom + h / 2.0]), np.array([dims[0], dims[1], h]), yaw, len(P), vis


def _fit_yaw(rect, prior: np.ndarray | None) -> tuple[float, np.ndarray]:
    """Yaw and (2,) extents of a minimum-area rectangle (``cv2.minAreaRect`` of the points); the
    rectangle's side matched to the prior's own x axis is the one whose length ratio agrees
    with the prior."""
    (_, _), (w, h), ang = rect
    yaw = math.radians(ang)
    dims = np.array([w, h], float)
    if prior is not None and (w >= h) != (prior[0] >= prior[1]) and abs(prior[0] - prior[1]) > 0.05:
        yaw += math.pi / 2
        dims = dims[::-1].copy()
    # A box is the same under a half turn; keep yaw in [-pi/2, pi/2).
    return float(wrap_angle(2 * yaw) / 2), dims


def footprint(center: np.ndarray, size: np.ndarray, yaw: float) -> np.ndarray:
    """(4, 2) corners of a box's footprint, counter-clockwise, in the map frame."""
    sx, sy = size[0] / 2.0, size[1] / 2.0
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]])
    c, s = math.cos(yaw), math.sin(yaw)
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(center)[:2]


def box_corners(center: np.ndarray, size: np.ndarray, yaw: float) -> np.ndarray:
    """(8, 3) corners of a yawed 3D box."""
    fp = footprint(center, size, yaw)
    z0, z1 = center[2] - size[2] / 2.0, center[2] + size[2] / 2.0
    return np.concatenate([np.c_[fp, np.full(4, z0)], np.c_[fp, np.full(4, z1)]])


def overlap(fp_a: np.ndarray, fp_b: np.ndarray) -> float:
    """Intersection area over the smaller area of two convex footprints (4, 2)."""
    area, _ = cv2.intersectConvexConvex(fp_a.astype(np.float32), fp_b.astype(np.float32))
    small = min(cv2.contourArea(fp_a.astype(np.float32)), cv2.contourArea(fp_b.astype(np.float32)))
    return float(area) / small if small > 1e-9 else 0.0


def associate(obs: Observations, min_overlap: float = 0.3) -> np.ndarray:
    """Cluster label (n,) per observation: one cluster per physical object.

    Greedy in order of decreasing weight (ties by view, detection: deterministic). An
    observation joins the closest cluster of its category whose best footprint it overlaps by
    ``min_overlap`` of the smaller area, whose best footprint holds the centre of the
    observation's seen points (a view cut by the image border completes its box poorly), or whose
    centre lies within half the smaller footprint side, unless the cluster already holds a detection of the same image: one image never
    shows one object twice.
    """
    n = len(obs)
    order = np.lexsort((obs.det, obs.view, -obs.weight))
    labels = np.full(n, -1, int)
    heads: list[int] = []  # the first (most trusted) member of each cluster
    members: list[set] = []
    fps = [footprint(obs.center[i], obs.size[i], obs.yaw[i]) for i in range(n)]
    for i in order.tolist():
        best, best_d = -1, math.inf
        for k, h in enumerate(heads):
            if obs.category[h] != obs.category[i] or int(obs.view[i]) in members[k]:
                continue
            dist = float(np.linalg.norm(obs.center[h, :2] - obs.center[i, :2]))
            if dist >= np.hypot(*obs.size[h, :2]) + np.hypot(*obs.size[i, :2]):
                continue
            near = dist < 0.5 * min(obs.size[h, 0], obs.size[h, 1], obs.size[i, 0], obs.size[i, 1])
            fits = near or overlap(fps[h], fps[i]) >= min_overlap or _holds(fps[h], obs.visible[i])
            if fits and dist < best_d:
                best, best_d = k, dist
        if best < 0:
            heads.append(i)
            members.append({int(obs.view[i])})
            labels[i] = len(heads) - 1
        else:
            members[best].add(int(obs.view[i]))
            labels[i] = best
    return labels


def _holds(fp: np.ndarray, visible: np.ndarray, margin: float = 0.05) -> bool:
    """Whether footprint ``fp`` (4, 2) contains the centre of a seen-points footprint (4, 2)."""
    c = visible.mean(axis=0)
    return cv2.pointPolygonTest(fp.astype(np.float32), (float(c[0]), float(c[1])), True) >= -margin


def fuse_cluster(obs: Observations, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(center (3,), size (3,), yaw, score) of one cluster's observations ``idx``.

    Untruncated views are trusted over views cut by the image border when there are any.
    """
    full = idx[~obs.truncated[idx]]
    use = full if len(full) else idx
    w = obs.weight[use] / obs.weight[use].sum()
    center = (obs.center[use] * w[:, None]).sum(axis=0)
    size = (obs.size[use] * w[:, None]).sum(axis=0)
    best = use[np.argmax(obs.weight[use])]
    return center, size, float(obs.yaw[best]), float(obs.score[idx].max())
