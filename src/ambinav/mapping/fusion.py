"""From the map-frame points of each detection to one box per physical object.

    boxes = estimate_boxes(points, start, cam, prior, cuts)          # one row per detection
    labels = associate(obs)                                          # (n,) cluster per detection

Position estimate of one detection (``estimator="robust"``, the default):

1. Height band: points below ``FLOOR_CUT`` (floor leaking into the mask) or above
   ``CEILING_CUT`` are dropped.
2. Outliers along the view ray: only the gap-free run of horizontal ranges that holds the
   median is kept (a mask leaking onto the wall behind or a neighbour jumps in range).
3. Footprint: the yaw of the rectangle that fits the points best (the closeness criterion of
   L-shape fitting, see ``_fit_yaw``) and the points' trimmed (2-98 %) extents along its axes. Where the points do not show the whole extent (a cabinet seen
   face-on shows no depth, a chair seen from behind only its back), a size prior fills it in,
   scaled down to a narrower silhouette seen whole across the ray. The prior is the room's own
   where enough objects of the category were seen whole from above (a classroom's small
   desks), else the category's.
4. Visible-surface bias: a camera sees the front of a chair, not its centre. The seen extents
   grow to the footprint into the unseen depth behind the visible surface, or, along an axis
   across the ray, out of the image side cut by the border or an occluding contour (see
   ``find_cuts``); evenly when the near edge is hidden (a chair behind a table) or both sides
   are cut.

``estimator="mean"`` is the paper's: the mean of all projected points (no band, no trimming).
"""

from __future__ import annotations

import functools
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
DEPTH_GAP = 0.3  # m; a jump this large in range separates an object from what its mask leaks onto
TOP_MARGIN = 0.12  # m; a top this far below the camera is seen whole, and with it the footprint
BASE_TOL = 0.03  # m; what two views of one object disagree by at close range
NOISE_TOL = 0.004  # m per m^2 of range: depth noise and the mask's edge grow with distance
MIN_WHOLE = 3  # objects of a category seen whole that make a room's own size prior
MIN_SHRINK = 0.3  # the prior is scaled down at most this far to fit a narrow silhouette
UNION_SHARE, UNION_GAIN = 1.3, 0.3  # the views' union is this much (share and m) longer: the union decides
UNION_SHORT = 0.8  # ... when the uncut views' estimate is below this share of the category's usual length
UNION_FAT = 0.15  # m; ... and the union no wider than the estimate by more than this


@functools.cache
def size_prior(category: str) -> np.ndarray | None:
    """(3,) default extents along the object's own x (front), y, z for a known category
    (read-only: one array per category, shared by every caller)."""
    from ambinav.sim.scene import CATEGORIES  # the shared category table (plain data)

    info = CATEGORIES.get(category)
    if info is None:
        return None
    size = np.asarray(info.size, float)
    size.flags.writeable = False
    return size


@functools.cache
def _usual_length(category: str) -> float:
    """The category's usual footprint length (its prior's longer side), NaN when unknown."""
    p = size_prior(category)
    return np.nan if p is None else float(p[:2].max())


@dataclass
class Observations:
    """One placed detection per row (arrays with the detection count n first).

    view (n,) index into the flat camera list; det (n,) detection index within its view;
    category (n,) str; score (n,); bbox (n, 4) pixels; center (n, 3), size (n, 3) along the
    object's own axes, yaw (n,) rad, all in the map frame; weight (n,) trust in the estimate;
    truncated (n,) bool, cut on the left or right (image border or occluder); n_points (n,) inliers;
    visible (n, 4, 2) footprint of the seen points alone (a truncated view's reliable part);
    tol (n,) metres the estimate may be off (``position_tolerance``).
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
    tol: np.ndarray
    row: np.ndarray | None = None  # (n,) index of each row's detection in the caller's table
    code: np.ndarray | None = None  # (n,) int, equal for rows of one category (else computed)

    def __len__(self) -> int:
        return len(self.view)


CUT_SIDES = ("left", "right", "top", "bottom")


def take_flat(a: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``a.reshape(-1)[index]`` (index any shape) without copying a: one 1-D lookup, much
    cheaper than indexing an image by (row, column) arrays."""
    if a.flags.c_contiguous:
        return a.reshape(-1).take(index)
    return a[np.unravel_index(index, a.shape)]


def find_cuts(depths: list, masks: list, boxes: np.ndarray, view: np.ndarray, det: np.ndarray,
              z_near: np.ndarray, height_of=None, band: int = 3, lines: int = 20, margin: float = 0.15,
              share: float = 0.3) -> dict[str, np.ndarray]:
    """Which sides of n detection boxes are cut — by the image border or by something nearer in
    front (an occluder) — so that the seen extent there is only a bound. All boxes at once.

    depths: z-depth image (H, W) per view (0, NaN, negative = no reading); masks: per view the
    (k, H, W) bool masks of its detections, or None; boxes (n, 4) [x1, y1, x2, y2]; view (n,),
    det (n,) each box's view and index among that view's masks; z_near (n,) a near depth of the
    object, its edge where there is no mask; ``height_of(u, v, z, view) -> (...)`` map heights
    of pixels. On ``lines`` lines across each side (rows for left and right, columns for top and
    bottom) where the object reaches that edge (its mask within ``band`` pixels of it), the side
    is cut when on ``share`` of them a reading in the ``band`` pixels just outside is nearer than
    the object's edge there by ``margin`` (and, below it, above the floor: the floor just below an
    object is nearer than it but hides nothing; beside it, the floor in the same rows lies
    farther): an occluding contour.

    Returns (n,) bool arrays ``left, right, top, bottom`` and ``bottom_occluded`` (cut at the
    bottom by an occluder, not the image border).
    """
    n = len(boxes)
    if n == 0:
        return {k: np.zeros(0, bool) for k in (*CUT_SIDES, "bottom_occluded")}
    i32 = np.int32  # (indices into one image or mask stack)
    shape = np.array([depths[i].shape if depths[i] is not None else (1, 1) for i in view.tolist()], i32)
    h, w = shape[:, 0], shape[:, 1]
    b = np.round(np.asarray(boxes, float)).astype(i32)
    x1, y1 = np.minimum(np.maximum(b[:, 0], 0), w), np.minimum(np.maximum(b[:, 1], 0), h)  # (as np.clip)
    x2, y2 = np.minimum(np.maximum(b[:, 2], x1), w), np.minimum(np.maximum(b[:, 3], y1), h)
    t = (np.arange(lines) + 0.5) / lines
    rows = (y1[:, None] + t * (y2 - y1)[:, None]).astype(i32)[:, None, :]  # (n, 1, K)
    cols = (x1[:, None] + t * (x2 - x1)[:, None]).astype(i32)[:, None, :]
    order = np.argsort(view, kind="stable")  # one view's boxes as one slice (usually already so)
    if np.any(order != np.arange(n)):
        inv = np.argsort(order)
        return {k: v[inv] for k, v in find_cuts(depths, masks, boxes[order], view[order], det[order],
                                                 np.asarray(z_near)[order], height_of, band, lines,
                                                 margin, share).items()}
    k_in = np.arange(band, dtype=i32)
    c = lambda a: a[:, None, None]  # noqa: E731 - per-box value against (n, band, K)
    H, W = c(h), c(w)
    shape4 = (4, n, band, lines)  # side, box, band across the side, line along it (innermost)
    # Per side, the rows and columns just inside and just outside it: the lines along it
    # (n, 1, K) lie in the box (the last row or column at most, clipped), the band across it
    # (n, band, 1) is clipped to the image before the two broadcast into flat indices.
    clip = lambda a, hi: np.minimum(np.maximum(a, 0), hi - 1)  # noqa: E731 - np.clip is slow on small arrays
    row_w = np.minimum(rows, H - 1) * W  # (n, 1, K)
    col = np.minimum(cols, W - 1)
    wc, hc = w[:, None], h[:, None]
    across = {"in": (x1[:, None] + k_in, x2[:, None] - 1 - k_in, y1[:, None] + k_in, y2[:, None] - 1 - k_in),
              "out": (x1[:, None] - 1 - k_in, x2[:, None] + k_in, y1[:, None] - 1 - k_in, y2[:, None] + k_in)}
    lin = np.empty((2, *shape4), np.intp)  # inside, outside (take wants intp: no conversion pass)
    for li, (left, right, top, bottom) in zip(lin, across.values(), strict=True):
        np.add(row_w, clip(left, wc)[:, :, None], out=li[0])
        np.add(row_w, clip(right, wc)[:, :, None], out=li[1])
        np.add((clip(top, hc) * wc)[:, :, None], col, out=li[2])
        np.add((clip(bottom, hc) * wc)[:, :, None], col, out=li[3])
    lin_in = lin[0]
    # only the coordinate across a side can leave the image
    left, right, top, bottom = across["out"]
    outside = np.stack([left < 0, right >= wc, top < 0, bottom >= hc])[..., None]  # (4, n, band, 1)
    r_out = clip(bottom, hc)[:, :, None]  # the bottom's, for the floor test
    c_out = col
    z_io = np.full((2, *shape4), np.nan, np.float32)  # readings inside and outside each side
    zi, zo = z_io
    mi = np.ones(shape4, bool)
    bounds = np.flatnonzero(np.diff(view)) + 1
    for a, b in zip([0, *bounds.tolist()], [*bounds.tolist(), n], strict=True):
        fi, sel = int(view[a]), slice(a, b)
        d = depths[fi]
        if d is None:
            continue
        z_io[:, :, sel] = take_flat(d, lin[:, :, sel])
        if masks[fi] is not None:
            stack = masks[fi]
            mi[:, sel] = take_flat(stack, det[sel][None, :, None, None] * (stack.shape[1] * stack.shape[2])
                                   + lin_in[:, sel])
    np.copyto(zo, np.float32(np.nan), where=outside)
    own = mi & (zi > 0) & (zi < MAX_RANGE)
    inner = np.where(own, zi, np.float32(np.inf))
    edge = inner[:, :, 0]  # (4, n, K): the object's nearest edge reading (a loop: the band is short)
    for k in range(1, band):
        edge = np.minimum(edge, inner[:, :, k])
    no_mask = np.array([masks[fi] is None for fi in view.tolist()])
    edge = np.where(no_mask[None, :, None], np.asarray(z_near, np.float32)[None, :, None], edge)
    near = (zo > 0) & (zo < edge[:, :, None, :] - margin)  # False for NaN (no reading) too
    if height_of is not None and near[3].any():  # only below an object is the floor nearer
        with np.errstate(invalid="ignore"):
            near[3] &= height_of(c_out, r_out, zo[3], c(view)) > FLOOR_CUT + 0.03
    reach = np.isfinite(edge)
    hit = near[:, :, 0]
    for k in range(1, band):
        hit = hit | near[:, :, k]
    hits = np.count_nonzero(hit & reach, axis=2)
    occluded = hits >= np.maximum(share * np.count_nonzero(reach, axis=2), 1)  # (4, n)
    border = np.stack([x1 <= EDGE_PX, x2 >= w - EDGE_PX, y1 <= EDGE_PX, y2 >= h - EDGE_PX])
    out = {side: border[i] | occluded[i] for i, side in enumerate(CUT_SIDES)}
    out["bottom_occluded"] = ~border[3] & occluded[3]
    return out


def _sorted_rows(A: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """The kept entries of each row of A (..., n, M) (keep (n, M)) in ascending order, inf after."""
    return np.sort(np.where(keep, A, np.float32(np.inf)), axis=-1)


def _pick(As: np.ndarray, counts: np.ndarray, q: float) -> np.ndarray:
    """(..., n) the q quantile (nearest rank) of each row of ``_sorted_rows`` output As with
    counts (n,) kept entries; rows with none (not placed anyway) read 0, to keep the math finite."""
    rank = np.round(q * np.maximum(counts - 1, 0)).astype(int)
    return np.where(counts > 0, As[..., np.arange(As.shape[-2]), rank], 0.0).astype(float)


def _row_quantiles(A: np.ndarray, keep: np.ndarray, counts: np.ndarray, qs) -> list[np.ndarray]:
    """Per-row quantiles (nearest rank) of the kept entries of A (..., n, M): one sort for all
    rows (and stacked arrays), one (..., n) array per q."""
    As = _sorted_rows(A, keep)
    return [_pick(As, counts, q) for q in qs]


def estimate_boxes(P: np.ndarray, start: np.ndarray, cam: np.ndarray, prior: np.ndarray,
                   cuts: dict[str, np.ndarray], estimator: str = "robust",
                   group: np.ndarray | None = None, max_points: int = 400) -> dict[str, np.ndarray]:
    """Boxes of n detections at once from their map-frame points.

    P (N, 3) points grouped by detection (detection i owns ``P[start[i]:start[i + 1]]``), cam
    (n, 3) camera centre of each detection's view, prior (n, 3) category size prior (NaN rows
    where unknown), cuts: (n,) bool arrays ``left, right, top, bottom, bottom_occluded`` (see
    ``find_cuts``), group (n,) optional labels (the category) of rows that share a size: where
    ``MIN_WHOLE`` of a group are seen whole, their upper-quartile footprint replaces the prior for the
    group's partly hidden rows (a classroom's desks are alike, and unlike the default table).
    Returns (n, ...) arrays: center (3), size (3), yaw, n_points, visible (4, 2) footprint of the
    seen points, whole (seen whole), and ok (enough points to place it).
    """
    n = len(start) - 1
    counts = np.diff(start)
    # Rows hold at most max_points points, spread evenly over a longer detection's.
    M = max(min(int(counts.max(initial=0)), max_points), 2)
    take = np.minimum(counts, M)
    # exactly (col counts) // take: a float quotient is never within rounding of the next integer
    # (1 / take); float32 while col counts < 2^24 (exact, and its rounding below 1 / M)
    ft = np.float32 if M * int(counts.max(initial=0)) < 1 << 24 else np.float64
    col = np.arange(M, dtype=ft)
    q = col * counts[:, None].astype(ft)
    q /= np.maximum(take, 1)[:, None].astype(ft)
    src = q.astype(np.intp)  # (take wants intp: no conversion pass per lookup)
    src += start[:-1, None]
    # the points as rows x, y, z with one more column for the padding: x, y 0 (finite, so that
    # masked sums stay plain products), the height NaN
    N = len(P)
    PT = np.empty((3, N + 1), np.float32)
    PT[:, :N] = np.asarray(P, np.float32).T
    PT[:, N] = 0.0, 0.0, np.nan
    src = np.where(col >= take[:, None], N, src)  # (n, M)
    X, Y, Z = (a.take(src) for a in PT)
    rows = np.arange(n)
    if estimator == "mean":
        keep = np.isfinite(Z)
    else:
        keep = (Z > FLOOR_CUT) & (Z < CEILING_CUT)  # the height band; False on padding
    dx, dy = X - cam[:, :1].astype(np.float32), Y - cam[:, 1:2].astype(np.float32)
    if estimator != "mean":
        # Outliers along the ray: keep the gap-free run of ranges that holds the median.
        # ranges (np.hypot is several times slower), dropped entries at infinity
        r = dx * dx
        r += dy * dy
        np.sqrt(r, out=r)
        r += np.where(keep, np.float32(0.0), np.float32(np.inf))
        rs = np.sort(r, axis=1)
        nv = keep.sum(axis=1)
        with np.errstate(invalid="ignore"):
            gaps = np.subtract(rs[:, 1:], rs[:, :-1]) > DEPTH_GAP  # the jump to the padding counts too
        # the last gap before the median and the first after it (few gaps: work on their list)
        g_row, g_col = np.divmod(np.flatnonzero(gaps), M - 1)  # row-major: each row's gaps in order
        before = g_col < (nv // 2)[g_row]
        lo, hi = np.full(n, -1), np.full(n, M - 1)
        r_b, c_b, r_a, c_a = g_row[before], g_col[before], g_row[~before], g_col[~before]
        last = np.ones(len(r_b), bool)  # a row's last gap before its median
        np.not_equal(r_b[1:], r_b[:-1], out=last[:-1])
        first = np.ones(len(r_a), bool)  # and its first one after
        np.not_equal(r_a[1:], r_a[:-1], out=first[1:])
        lo[r_b[last]], hi[r_a[first]] = c_b[last], c_a[first]
        r_min = np.where(lo >= 0, rs[rows, np.minimum(lo + 1, M - 1)], -np.inf)
        keep &= (r >= r_min[:, None]) & (r <= rs[rows, hi][:, None])
    nk = keep.sum(axis=1)
    ok = nk >= MIN_POINTS
    safe = np.maximum(nk, 1)
    out = {"n_points": nk, "ok": ok, "yaw": np.zeros(n), "center": np.zeros((n, 3)),
           "size": np.zeros((n, 3)), "visible": np.zeros((n, 4, 2)), "whole": np.zeros(n, bool)}
    # The footprint the points show: the yaw that best fits a rectangle to them, and their
    # trimmed extents along its two axes (camera at the origin; noise and leaks trimmed), with
    # the extent across the mean ray (image left positive) and the heights in the same sort.
    yaw = _fit_yaw(dx, dy, keep, nk=nk)
    cy, sy = np.cos(yaw).astype(np.float32)[:, None], np.sin(yaw).astype(np.float32)[:, None]
    kept = keep.astype(np.float32)
    ray = np.stack([np.einsum("ij,ij->i", dx, kept), np.einsum("ij,ij->i", dy, kept)], 1) / safe[:, None]
    ray /= np.maximum(np.sqrt(np.add.reduce(ray * ray, axis=1, keepdims=True)), 1e-9)  # (as np.linalg.norm)
    perp = np.stack([-ray[:, 1], ray[:, 0]], 1)  # to the camera's left: image left
    px_, py_ = perp.astype(np.float32).T
    As = np.empty((4, n, M), np.float32)  # filled in place, sorted in place: one buffer
    np.multiply(dx, cy, out=As[0])
    As[0] += dy * sy
    np.multiply(dy, cy, out=As[1])
    As[1] -= dx * sy
    np.multiply(dx, px_[:, None], out=As[2])
    As[2] += dy * py_[:, None]
    As[3] = Z
    As += np.where(keep, np.float32(0.0), np.float32(np.inf))  # dropped entries to the end: far faster than As[:, ~keep] = inf
    As.sort(axis=-1)
    (ox_lo, oy_lo, s_lo, _), (ox_hi, oy_hi, s_hi, _) = _pick(As, nk, 0.02), _pick(As, nk, 0.98)
    bottom, top = _pick(As[3], nk, 0.01), _pick(As[3], nk, 0.99)
    # The own x axis is the prior's: the rectangle's side whose length ratio agrees with it.
    has_prior = np.isfinite(prior[:, 0])
    prior0 = np.where(has_prior[:, None], prior, 0.0)
    turn = has_prior & (np.abs(prior0[:, 0] - prior0[:, 1]) > 0.05) & (
        (ox_hi - ox_lo >= oy_hi - oy_lo) != (prior0[:, 0] >= prior0[:, 1]))
    if estimator != "mean":
        turn = _square_turn(turn, has_prior, prior0, yaw, ox_hi - ox_lo, oy_hi - oy_lo, ray, s_hi - s_lo,
                            cuts["left"] | cuts["right"])
    yaw = np.where(turn, yaw + np.pi / 2, yaw)  # a quarter turn: x' = y, y' = -x
    ox_lo, ox_hi, oy_lo, oy_hi = (np.where(turn, oy_lo, ox_lo), np.where(turn, oy_hi, ox_hi),
                                  np.where(turn, -ox_hi, oy_lo), np.where(turn, -ox_lo, oy_hi))
    half = yaw >= np.pi / 2  # a box is the same under a half turn; keep yaw in [-pi/2, pi/2)
    yaw = np.where(half, yaw - np.pi, yaw)
    ox_lo, ox_hi, oy_lo, oy_hi = (np.where(half, -ox_hi, ox_lo), np.where(half, -ox_lo, ox_hi),
                                  np.where(half, -oy_hi, oy_lo), np.where(half, -oy_lo, oy_hi))
    cos, sin = np.cos(yaw), np.sin(yaw)
    axes = np.stack([np.column_stack([cos, sin]), np.column_stack([-sin, cos])], axis=1)  # (n, 2, 2)
    corners = np.stack([np.stack([ox_hi, ox_lo, ox_lo, ox_hi], 1), np.stack([oy_hi, oy_hi, oy_lo, oy_lo], 1)], 2)
    out["visible"] = cam[:, None, :2] + corners @ axes
    out["yaw"] = yaw
    if estimator == "mean":
        lo_q, hi_q = _row_quantiles(np.stack([X, Y, Z]), keep, nk, (0.02, 0.98))
        for k, A in enumerate((X, Y, Z)):
            out["center"][:, k] = np.where(keep, A, 0).sum(axis=1) / safe
        out["size"] = np.maximum(hi_q - lo_q, 0.02).T.copy()
        return out
    seen = np.column_stack([ox_hi - ox_lo, oy_hi - oy_lo])
    rel = yaw - np.arctan2(ray[:, 1], ray[:, 0])
    c, s_ = np.abs(np.cos(rel)), np.abs(np.sin(rel))
    # Looking down on its top from in front, the camera sees the whole footprint of a table or
    # a chair (not from behind: then only its back). Where a category is seen whole often
    # enough, those footprints (their upper quartile: some of them are a chair's back alone)
    # are the room's size prior; else the category's.
    sideways = cuts["left"] | cuts["right"]
    whole = (cam[:, 2] - top >= TOP_MARGIN) & ~sideways & ~cuts["top"] & ~cuts["bottom_occluded"] & ok
    if group is not None:
        prior0 = prior0.copy()
        group = np.asarray(group)
        if group.dtype.kind not in "iu" or (len(group) and group.min() < 0):  # labels as codes 0..k-1
            group = np.unique(group, return_inverse=True)[1].reshape(-1)
        seen_whole = np.bincount(group[whole & has_prior])  # per group (a category shares its prior)
        for g in np.flatnonzero(seen_whole >= MIN_WHOLE).tolist():
            alike = whole & (group == g)
            v = np.sort(seen[alike], axis=0)
            q = 0.75 * (len(v) - 1)  # the upper quartile, interpolated
            lo = int(q)
            prior0[group == g, :2] = v[lo] + (q - lo) * (v[min(lo + 1, len(v) - 1)] - v[lo])
    # The prior fills in what the points do not show (the depth of a cabinet seen face-on),
    # scaled down when the silhouette, seen whole across the ray, is narrower than the prior's.
    wide = prior0[:, 0] * s_ + prior0[:, 1] * c
    with np.errstate(divide="ignore", invalid="ignore"):
        shrink = np.where(sideways, 1.0, np.minimum(np.maximum((s_hi - s_lo) / wide, MIN_SHRINK), 1.0))
    fill = prior0[:, :2] * np.where(np.isnan(shrink), 1.0, shrink)[:, None]  # (no inf: clipped)
    dims = np.maximum(seen, fill)
    # Grow the seen extents to the footprint: into the unseen depth behind the visible surface,
    # or out of the image side that cuts the object; evenly where the near edge is hidden (a
    # chair behind a table) or both sides are cut.
    far = (axes @ ray[:, :, None])[..., 0]
    side = (axes @ perp[:, :, None])[..., 0]
    lateral = np.abs(side) > np.abs(far)
    one_side = (cuts["left"] != cuts["right"])[:, None]
    toward = np.where(far >= 0, 1.0, -1.0)
    toward = np.where(cuts["bottom_occluded"][:, None] & ~lateral, 0.0, toward)
    toward = np.where(lateral, 0.0, toward)
    out_of = np.where(side >= 0, 1.0, -1.0) * np.where(cuts["left"], 1.0, -1.0)[:, None]
    toward = np.where(lateral & one_side, out_of, toward)
    lo, hi = np.column_stack([ox_lo, oy_lo]), np.column_stack([ox_hi, oy_hi])
    grow = np.maximum(dims - (hi - lo), 0.0)
    mid = (lo + hi) / 2 + toward * grow / 2  # (n, 2) centre in the own axes, camera at 0
    xy = cam[:, :2] + (mid[:, None, :] @ axes)[:, 0]
    ph = prior0[:, 2]
    bottom = np.where(has_prior & cuts["bottom"], np.maximum(0.0, np.minimum(bottom, top - ph)), bottom)
    top = np.where(has_prior & cuts["top"], np.maximum(top, bottom + ph), top)
    bottom = np.where(bottom < 0.12, 0.0, bottom)  # on the floor; its lowest cm fell in the floor band
    h = np.maximum(top - bottom, 0.02)
    dims = np.maximum(dims, 0.02)
    out["whole"] = whole
    out.update(center=np.column_stack([xy, bottom + h / 2]), size=np.column_stack([dims, h]), yaw=yaw)
    return out


def _square_turn(turn, has_prior, prior, yaw, ex, ey, ray, across, sideways, near: float = 1.15):
    """``turn`` where the seen footprint (extents ex, ey along the fitted yaw) is nearly square:
    its side ratio then says nothing about which side is the prior's x (an armchair among
    sofas), so the quarter turn is the one whose prior-filled box (as ``estimate_boxes`` fills
    it) is the smaller. ray (n, 2) unit mean view ray, across (n,) seen extent across it."""
    square = has_prior & (np.maximum(ex, ey) <= near * np.maximum(np.minimum(ex, ey), 1e-3))
    if not square.any():
        return turn
    area = []
    for q, seen in ((0.0, np.column_stack([ex, ey])), (np.pi / 2, np.column_stack([ey, ex]))):
        rel = yaw + q - np.arctan2(ray[:, 1], ray[:, 0])
        wide = prior[:, 0] * np.abs(np.sin(rel)) + prior[:, 1] * np.abs(np.cos(rel))
        with np.errstate(divide="ignore", invalid="ignore"):
            shrink = np.where(sideways, 1.0, np.minimum(np.maximum(across / wide, MIN_SHRINK), 1.0))
        area.append(np.prod(np.maximum(seen, prior[:, :2] * np.where(np.isnan(shrink), 1.0, shrink)[:, None]), axis=1))
    return np.where(square & (np.abs(area[0] - area[1]) > 1e-6), area[1] < area[0], turn)


def _fit_yaw(dx: np.ndarray, dy: np.ndarray, keep: np.ndarray, coarse: int = 12, d0: float = 0.05,
             max_points: int = 120, nk: np.ndarray | None = None) -> np.ndarray:
    """(n,) yaw in [0, pi/2) of the rectangle that best fits each row's kept points (n, M).

    The closeness criterion of L-shape fitting (Zhang et al., IV 2017): the angle whose
    rectangle has the points nearest its edges, each point scoring 1 / max(distance to the
    nearest edge, ``d0``); searched over ``coarse`` angles, the best refined by a parabola.
    A minimum-area rectangle turns diagonal when a box shows a long face and a short one; this
    does not. At most ``max_points`` points per row; ``nk`` (n,) the rows' kept counts, if known.
    """
    n, M = dx.shape
    # max_points spread evenly over each row's kept points (a short row repeats some of them),
    # gathered points-outer (m, n) as the closeness search lays them out
    flat = np.flatnonzero(keep)
    if nk is None:
        nk = np.count_nonzero(keep, axis=1)
    m = min(max_points, M)
    first = np.cumsum(nk) - nk
    pick = first + ((np.arange(m) + 0.5)[:, None] * nk / m).astype(int)  # (m, n)
    src = flat[np.minimum(pick, max(len(flat) - 1, 0))] if len(flat) else np.zeros((m, n), int)
    x, y = (np.where(nk > 0, a.reshape(-1)[src], 0.0) for a in (dx, dy))  # (m, n)
    step = np.pi / 2 / coarse
    score = _closeness(x, y, np.arange(coarse) * step, d0)
    i = np.argmax(score, axis=1)
    rows = np.arange(n)
    # The peak of the parabola through the best angle and its two neighbours (the angles wrap).
    lo, mid, hi = score[rows, (i - 1) % coarse], score[rows, i], score[rows, (i + 1) % coarse]
    curve = lo - 2 * mid + hi
    with np.errstate(divide="ignore", invalid="ignore"):
        shift = np.where(curve < 0, 0.5 * (lo - hi) / curve, 0.0)
    return (i + np.minimum(np.maximum(shift, -0.5), 0.5)) * step % (np.pi / 2)


def _closeness(x, y, t: np.ndarray, d0: float) -> np.ndarray:
    """(n, a) closeness score of n rows of m points x, y (m, n) for angles t (a,)."""
    m, n = x.shape
    k = len(t)
    # The points along each rectangle axis, laid out (m, n a): points outer, so that the
    # extremes are reductions over rows (far faster than over m short rows), in buffers reused
    # in place (fresh temporaries of this size cost more than the arithmetic).
    c = np.broadcast_to(np.cos(t).astype(np.float32), (n, k)).reshape(-1)  # (n a,): the angles per row
    s = np.broadcast_to(np.sin(t).astype(np.float32), (n, k)).reshape(-1)
    X = np.repeat(x, k, axis=1)  # (m, n a)
    Y = np.repeat(y, k, axis=1)
    along = np.multiply(X, c)
    tmp = np.multiply(Y, s)
    along += tmp
    across = np.multiply(Y, c, out=Y)
    np.multiply(X, s, out=tmp)
    across -= tmp
    for a in (along, across):  # the distance to the nearer edge along this axis
        np.subtract(a.max(axis=0), a, out=tmp)
        a -= a.min(axis=0)
        np.minimum(a, tmp, out=a)
    d = np.minimum(along, across, out=along)
    np.maximum(d, np.float32(d0), out=d)
    np.reciprocal(d, out=d)
    # summed along the points in memory order, as over an (n, a, m) array (the same bits)
    return np.ascontiguousarray(d.T).sum(axis=1).reshape(n, k)


def footprint(center: np.ndarray, size: np.ndarray, yaw: float) -> np.ndarray:
    """(4, 2) corners of a box's footprint, counter-clockwise, in the map frame."""
    return footprints(np.asarray(center)[None], np.asarray(size)[None], np.array([yaw]))[0]


def footprints(center: np.ndarray, size: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """(n, 4, 2) footprint corners of n boxes: center (n, 2+), size (n, 2+), yaw (n,)."""
    half = np.asarray(size, float)[:, :2] / 2.0
    c, s = np.cos(yaw), np.sin(yaw)
    # corners (x, y) = (+-hx, +-hy) rotated: c x - s y, s x + c y, with the signs outside the
    # products (exact), so each corner is one addition of two of these four
    a, b, e, f = c * half[:, 0], s * half[:, 1], s * half[:, 0], c * half[:, 1]
    out = np.empty((len(half), 4, 2))
    out[:, 0, 0], out[:, 1, 0], out[:, 2, 0], out[:, 3, 0] = a - b, -a - b, -a + b, a + b
    out[:, 0, 1], out[:, 1, 1], out[:, 2, 1], out[:, 3, 1] = e + f, -e + f, -e - f, e - f
    out += np.asarray(center, float)[:, None, :2]
    return out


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
    observation's seen points (a view cut by the image border completes its box poorly), or
    whose centre lies within half the smaller footprint side, unless the cluster already holds
    a detection of the same image: one image never shows one object twice. An observation cut
    by the border or an occluder may also join a cluster one of whose later members' footprints
    holds its seen points: a long table cut in every view at low resolution has views that each
    reach a different part of it, and the first member need not reach the part this one saw. Each test allows
    for the two observations' position errors ``obs.tol``: footprints grow by it, distances
    shrink by it (a thin whiteboard seen twice; the paper's projection, which places one object
    differently in every view).
    """
    n = len(obs)
    order = np.lexsort((obs.det, obs.view, -obs.weight))
    labels = np.full(n, -1, int)
    grown = obs.size[:, :2] + 2 * obs.tol[:, None]
    fps = footprints(obs.center, grown, obs.yaw).astype(np.float32)
    own = footprints(obs.center, obs.size, obs.yaw).astype(np.float32)  # not grown: for the members' test
    # Pairs that could be one object at all: same category, footprints' circles touch.
    dist = np.hypot(obs.center[:, None, 0] - obs.center[None, :, 0], obs.center[:, None, 1] - obs.center[None, :, 1])
    gap = dist - obs.tol[:, None] - obs.tol[None, :]
    radius = np.hypot(obs.size[:, 0], obs.size[:, 1])
    side = obs.size[:, :2].min(axis=1)
    cat = obs.code if obs.code is not None else np.unique(np.asarray(obs.category), return_inverse=True)[1].reshape(-1)
    maybe = (cat[:, None] == cat[None, :]) & (gap < radius[:, None] + radius[None, :])
    # the loop is Python over plain lists: per observation only the ones it could pair with
    # (h, distance, gap) for every partner h of each observation
    partners: list[list[tuple]] = [[] for _ in range(n)]
    hs, js = np.nonzero(maybe & ~np.eye(n, dtype=bool))
    for h, i, d, g in zip(hs.tolist(), js.tolist(), dist[hs, js].tolist(), gap[hs, js].tolist(), strict=True):
        partners[i].append((h, d, g))
    seen_c = obs.visible.mean(axis=1).tolist()  # (n, 2) centre of each observation's seen points
    views, cut = obs.view.tolist(), obs.truncated.tolist()
    # plain lists and per-row arrays: element access on numpy arrays costs more than the tests
    side = side.tolist()
    fps, own = list(fps), list(own)
    areas: dict[int, float] = {}

    def area(i: int) -> float:
        if i not in areas:
            areas[i] = cv2.contourArea(fps[i])
        return areas[i]

    def overlaps(h: int, i: int) -> bool:  # ``overlap(fps[h], fps[i]) >= min_overlap``
        small = min(area(h), area(i))
        share = float(cv2.intersectConvexConvex(fps[h], fps[i])[0]) / small if small > 1e-9 else 0.0
        return share >= min_overlap
    cluster = [-1] * n  # of each observation placed so far
    head = [False] * n  # the first (most trusted) member of its cluster
    seen_in: list[set] = []  # the images each cluster was seen in
    for i in order.tolist():
        best = None  # (distance, cluster) of the nearest member that admits it
        vi = views[i]
        for h, d, g in partners[i]:
            k = cluster[h]
            if k < 0 or vi in seen_in[k]:
                continue
            if best is not None and (d, k) >= best:
                continue
            if head[h]:
                fits = g < 0.5 * min(side[h], side[i]) or overlaps(h, i) or _holds(fps[h], seen_c[i])
            else:  # a cut view's own box is poor: what it saw may lie in another member's box
                fits = cut[i] and _holds(own[h], seen_c[i])
            if fits:
                best = (d, k)
        if best is None:
            best = (0.0, len(seen_in))
            seen_in.append(set())
            head[i] = True
        cluster[i] = best[1]
        seen_in[best[1]].add(vi)
    labels[:] = cluster
    return labels


def position_tolerance(r: np.ndarray, model_error: np.ndarray) -> np.ndarray:
    """(n,) metres two estimates of one object may differ by: depth noise at range ``r`` (n,)
    plus ``model_error`` (n,), how far the projection model is from the camera's geometry there."""
    return BASE_TOL + NOISE_TOL * np.square(r) + model_error


def _holds(fp: np.ndarray, c: np.ndarray, margin: float = 0.05) -> bool:
    """Whether footprint ``fp`` (4, 2) contains the point c (2,) (a seen-points footprint's centre)."""
    return cv2.pointPolygonTest(np.asarray(fp, np.float32), (float(c[0]), float(c[1])), True) >= -margin


def fuse_clusters(obs: Observations, labels: np.ndarray) -> tuple[np.ndarray, ...]:
    """(center (m, 3), size (m, 3), yaw (m,), score (m,)) of m clusters: observations labelled
    0..m-1 (``associate``). Per cluster as ``fuse_cluster``, the plain cases all at once."""
    m = int(labels.max()) + 1 if len(labels) else 0
    full = ~obs.truncated
    count = np.bincount(labels, minlength=m)
    has_full = np.bincount(labels, full, minlength=m) > 0
    w = np.where(np.where(has_full[labels], full, True), obs.weight, 0.0)
    wsum = np.maximum(np.bincount(labels, w, minlength=m), 1e-12)
    # weighted sums per cluster and coordinate, one count over (cluster, coordinate) bins
    # (each bin sums its observations in their order, as a count per coordinate does)
    bins = (labels[:, None] * 3 + np.arange(3)).reshape(-1)
    center = np.bincount(bins, (w[:, None] * obs.center).reshape(-1), minlength=3 * m).reshape(m, 3) / wsum[:, None]
    size = np.bincount(bins, (w[:, None] * obs.size).reshape(-1), minlength=3 * m).reshape(m, 3) / wsum[:, None]
    order = np.lexsort((-w, labels))
    starts = np.concatenate([[0], np.cumsum(count)[:-1]]) if m else np.zeros(0, int)
    first = order[starts]
    yaw = obs.yaw[first].astype(float)
    score = np.maximum.reduceat(obs.score[order], starts) if m else np.zeros(0)
    # An uncut view that saw only part of the object (hidden by what no detector found) is
    # outreached by the union of what all views saw: the union decides, as for an object cut
    # in every view.
    c, s = np.cos(yaw)[labels, None], np.sin(yaw)[labels, None]
    rel = obs.visible - center[labels, None, :2]  # (n, 4, 2)
    spans = []
    # what the cut views saw (an uncut view that disagrees with another is a mismatch, not evidence)
    for a in (rel[..., 0] * c + rel[..., 1] * s, rel[..., 1] * c - rel[..., 0] * s):  # (n, 4) along, across
        lo = np.where(full, np.inf, a.min(axis=1))
        hi = np.where(full, -np.inf, a.max(axis=1))
        spans.append((np.maximum.reduceat(hi[order], starts) - np.minimum.reduceat(lo[order], starts))
                     if m else np.zeros(0))
    x_long = size[:, 0] >= size[:, 1]
    union_long, union_wide = np.where(x_long, spans[0], spans[1]), np.where(x_long, spans[1], spans[0])
    est_long, est_wide = size[:, :2].max(axis=1), size[:, :2].min(axis=1)
    # beyond what the views' own position errors spread the union by
    spread = 2 * (np.maximum.reduceat(obs.tol[order], starts) if m else np.zeros(0))
    # and only where the uncut views' estimate is short of the category's usual size: a long
    # union of a small thing is two things, or one seen in wildly different places
    usual = np.array([_usual_length(str(c)) for c in obs.category[first].tolist()], float)
    with np.errstate(invalid="ignore"):
        short = est_long < UNION_SHORT * usual
    # and the union longer, not fatter: views that leak onto neighbours or disagree spread it both ways
    outreached = has_full & (count > 1) & short & (union_long > UNION_SHARE * est_long + spread) & (
        union_long > est_long + UNION_GAIN + spread) & (union_wide <= est_wide + UNION_FAT + spread)
    for k in np.flatnonzero((~has_full & (count > 1)) | outreached).tolist():  # the union
        center[k], size[k], yaw[k], score[k] = fuse_cluster(obs, np.flatnonzero(labels == k), union=True)
    return center, size, yaw, score


def fuse_cluster(obs: Observations, idx: np.ndarray,
                 union: bool = False) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(center (3,), size (3,), yaw, score) of one cluster's observations ``idx``.

    Untruncated views are trusted over views cut by the image border when there are any. An
    object too large for any one view (a long table across three views, cut in each) shows
    more of itself in the union of the views' seen footprints: when that union's rectangle is
    longer than the weighted estimate, its footprint is used (each side at least the estimate's).
    ``union`` asks for that test even when some view is uncut (``fuse_clusters`` does when the
    union outreaches the uncut views' estimate: they saw only part of it).
    """
    full = idx[~obs.truncated[idx]]
    use = full if len(full) else idx
    w = obs.weight[use] / obs.weight[use].sum()
    center = (obs.center[use] * w[:, None]).sum(axis=0)
    size = (obs.size[use] * w[:, None]).sum(axis=0)
    best = use[np.argmax(obs.weight[use])]
    yaw = float(obs.yaw[best])
    if len(idx) > 1 and (union or not len(full)):
        (cx, cy), (a, b), ang = cv2.minAreaRect(obs.visible[idx].reshape(-1, 2).astype(np.float32))
        if max(a, b) > 1.02 * max(size[0], size[1]):
            long_x = (size[0] >= size[1]) == (a >= b)  # keep the object's own x on its longer side
            yaw = float(wrap_angle(2 * (math.radians(ang) + (0 if long_x else math.pi / 2))) / 2)
            center = np.array([cx, cy, center[2]])
            # Every view's extent is only a bound: the union's, or the estimate's where larger
            # (the unseen depth the size prior filled in).
            size = np.maximum(np.array([a, b, size[2]] if long_x else [b, a, size[2]]), size)
    return center, size, yaw, float(obs.score[idx].max())
