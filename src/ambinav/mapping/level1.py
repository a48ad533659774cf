"""Level-1 mapping: sweeps -> detections -> masks -> map-frame points -> one object per thing.

    omap = build_object_map([load_sweep("out/render/p1")], detector="sim", segmenter="sim")
    omap.save("out/map/objects.json")
    images = marked_views(omap, sweep)          # one marked RGB image per view

Ids are ``<category><k>`` (``chair7``; spaces in a category become ``_``), numbered from 1 per
category in this order: by bearing from the first snapshot point, counter-clockwise, starting
half a view step clockwise of its heading (so view 0's objects come first); ties by distance.

Each object keeps the views and boxes it was detected in. Where a view shows a fused object that
the detector missed there (in frame, not hidden behind nearer depth), the object's 3D box is
projected into that view so the marks agree across views; such views are listed in
``extra["reprojected"]`` as ``"<sweep>/<view>"``. ``extra["scene_id"]`` names the scene object
whose instance pixels dominate the object's masks (simulator sweeps only; for evaluation — a
resolver must never read it).

Each object also gets a ``color`` word (``ambinav.mapping.colornames``) and, for categories
with a front (chairs, sofas, whiteboards, cabinets...), its ``front`` yaw
(``ambinav.mapping.facing``); then the box is turned so that its own x axis is the front, as in
scene specs.
"""

from __future__ import annotations

import math
from collections import Counter
from operator import itemgetter

import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.projection import Cameras, backproject, project_points
from ambinav.mapping.fusion import (
    MAX_RANGE,
    Observations,
    associate,
    estimate_boxes,
    find_cuts,
    footprints,
    fuse_clusters,
    position_tolerance,
    size_prior,
    take_flat,
)
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint, ViewRef
from ambinav.mapping.sweep import Sweep
from ambinav.perception.base import Detections, make_detector, make_segmenter
from ambinav.perception.boxes import box_iou

MAX_POINTS = 800  # sampled pixels per detection


def build_object_map(sweeps: list[Sweep], detector="sim", segmenter="sim",
                     projection: str = "pinhole", estimator: str = "robust") -> ObjectMap:
    """Detect, segment, back-project and fuse the objects of one or more sweeps of a space.

    ``detector`` / ``segmenter`` are backend names (``"ssd"``, ``"depth"``) or backend objects;
    ``segmenter=None`` keeps the detector's own masks.
    """
    detections, warnings = perceive(sweeps, detector, segmenter)
    omap = map_detections(sweeps, detections, projection=projection, estimator=estimator)
    omap.warnings[:0] = warnings
    return omap


def perceive(sweeps: list[Sweep], detector="sim", segmenter="sim") -> tuple[list[list[Detections]], list[str]]:
    """Detections with masks for every view of every sweep (``[sweep][view]``) and warnings.

    A view the backend rejects (an ``InputError``) gets no detections and a warning.
    """
    det = make_detector(detector) if isinstance(detector, str) else detector
    seg = make_segmenter(segmenter) if isinstance(segmenter, str) else segmenter
    out, warnings = [], []
    for sweep in sweeps:
        per_view = []
        for view in sweep.views:
            h, w = view.depth.shape[:2]
            try:
                d = det.detect(view)
                if seg is not None and len(d):
                    d = seg.segment(view, d)
            except InputError as e:
                warnings.append(f"{sweep.id} view {view.index}: skipped by the detector: {e}")
                d = Detections.empty(h, w)
            per_view.append(d)
        out.append(per_view)
    return out, warnings


def map_detections(sweeps: list[Sweep], detections: list[list[Detections]], projection: str = "pinhole",
                   estimator: str = "robust", stride: int = 1, max_points: int | None = MAX_POINTS,
                   describe: bool = True) -> ObjectMap:
    """The object map of sweeps whose detections are known (``detections[sweep][view]``), with
    each object's colour and front unless ``describe`` is False.

    Each detection uses every k-th mask pixel in both directions, k >= ``stride`` and large
    enough that its box holds at most ``max_points`` sampled pixels (None: every pixel). The
    robust statistics need a few hundred points; a near chair has tens of thousands.
    """
    if not sweeps:
        raise InputError("no sweep to map.")
    ids = [s.id for s in sweeps]
    if len(set(ids)) != len(ids):
        raise InputError(f"two sweeps share the id {Counter(ids).most_common(1)[0][0]!r}; "
                         "each snapshot point needs its own id.")
    warnings = [f"{s.id}: {w}" for s in sweeps for w in s.warnings]
    flat = [(si, v) for si, s in enumerate(sweeps) for v in s.views]
    flat_dets = [detections[si][vi] for si, s in enumerate(sweeps) for vi in range(len(s.views))]
    cams = Cameras.from_views([v for _, v in flat])
    px, table, depths = _gather_pixels(sweeps, flat, flat_dets, stride, max_points, warnings)
    points = backproject(px["u"], px["v"], px["z"], px["view"], cams, projection)
    masks = [d.mask for d in flat_dets]
    obs, inst = _observe(points, px, table, depths, masks, cams, flat, sweeps, estimator, projection,
                         warnings)
    objects, labels = _fuse(obs, inst, flat, sweeps)
    if describe:
        from ambinav.mapping.describe import describe as describe_objects

        describe_objects(objects, labels, obs, px, points, table, flat, masks, cams)
    _number(objects, sweeps)
    _reproject_missed(objects, obs, flat, sweeps, cams)
    sps = [SnapshotPoint(s.id, s.pose) for s in sweeps]
    return ObjectMap(objects=objects, snapshot_points=sps, warnings=warnings)


def _gather_pixels(sweeps, flat, flat_dets, min_stride, max_points, warnings):
    """All usable mask pixels of all detections: dict of (n,) arrays u, v, z, view, det, inst;
    points of one detection are contiguous, detections in view order. ``table`` holds the placed
    detections' arrays: view (flat view index), det (index in its view), bbox (m, 4), category,
    score; ``depths`` the depth image per flat view (None if skipped)."""
    depths = [None] * len(flat)
    for fi, ((si, view), d) in enumerate(zip(flat, flat_dets, strict=True)):
        where = f"{sweeps[si].id} view {view.index}"
        h, w = view.depth.shape[:2]
        if view.rgb.shape[:2] != (h, w):
            warnings.append(f"{where} skipped: rgb {view.rgb.shape[1]}x{view.rgb.shape[0]} and "
                            f"depth {w}x{h} differ in size.")
        elif len(d) == 0:
            warnings.append(f"{where}: no detections.")
        elif d.mask is not None and d.mask.shape[1:] != (h, w):
            warnings.append(f"{where} skipped: masks are {d.mask.shape[2]}x{d.mask.shape[1]}, "
                            f"the image {w}x{h}.")
        else:
            depths[fi] = view.depth
    usable = [fi for fi, dep in enumerate(depths) if dep is not None]
    lens = [len(flat_dets[fi]) for fi in usable]
    fis = np.repeat(np.array(usable, int), lens)
    js = np.concatenate([np.arange(n) for n in lens]) if usable else np.zeros(0, int)
    xyxy = np.concatenate([flat_dets[fi].xyxy for fi in usable]).astype(float) if usable else np.zeros((0, 4))
    hw = np.array([depths[fi].shape[:2] for fi in fis.tolist()], int).reshape(-1, 2)
    flat_px, counts, sampled = _sample([flat_dets[fi].mask for fi in fis.tolist()], js, xyxy, hw, min_stride,
                                       max_points)
    say = lambda i, why: warnings.append(  # noqa: E731
        f"{sweeps[flat[fis[i]][0]].id} view {flat[fis[i]][1].index}: {flat_dets[fis[i]].category[js[i]]} "
        f"detection {js[i]} skipped: {why}")
    for i in np.flatnonzero(~sampled).tolist():
        say(i, f"its box {[round(float(v)) for v in xyxy[i]]} is outside the image.")
    # Depth at each pixel by one flat lookup per image, much cheaper than (row, column)
    # indexing: one view's pixels are contiguous.
    z = np.zeros(len(flat_px), np.float32)
    pstart = np.concatenate([[0], np.cumsum(counts)])
    dstart = np.searchsorted(fis, usable + [len(flat)])
    for fi, a, b in zip(usable, pstart[dstart[:-1]].tolist(), pstart[dstart[1:]].tolist(), strict=True):
        z[a:b] = take_flat(flat[fi][1].depth, flat_px[a:b])
    # The readings kept are those with a value (not 0, NaN, negative, inf or out of range).
    ok = (z > 0) & (z < MAX_RANGE)
    kept = np.zeros(len(fis), int)  # per detection
    filled = counts > 0
    if filled.any():
        kept[filled] = np.add.reduceat(ok, pstart[:-1][filled], dtype=int)
    placed = kept > 0  # a detection with a valid reading
    for i in np.flatnonzero(sampled & ~placed).tolist():
        say(i, "no valid depth in its mask.")
    cats = np.concatenate([flat_dets[fi].category for fi in usable])[placed] if usable else np.zeros(0, object)
    scores = np.concatenate([flat_dets[fi].score for fi in usable])[placed] if usable else np.zeros(0)
    table = {"view": fis[placed], "det": js[placed], "bbox": xyxy[placed],
             "category": np.array([str(c) for c in cats.tolist()], object), "score": scores.astype(float)}
    # Per kept point its view and detection row (int32, repeated by the kept counts) and its
    # instance value (looked up for the kept pixels only).
    i32 = np.int32
    every = bool(ok.all())
    keep = flat_px if every else flat_px[ok]
    widths = np.unique(hw[:, 1])
    width = i32(widths[0]) if len(widths) == 1 else np.repeat(hw[:, 1].astype(i32), kept)
    v = keep // width  # (by a scalar: vectorised, unlike divmod)
    u = keep - v * width
    inst = np.zeros(len(keep), np.int32)  # uint16 instance values
    kstart = np.concatenate([[0], np.cumsum(kept)])
    for fi, a, b in zip(usable, kstart[dstart[:-1]].tolist(), kstart[dstart[1:]].tolist(), strict=True):
        if flat[fi][1].instances is not None:
            inst[a:b] = take_flat(flat[fi][1].instances, keep[a:b])
    px = {"u": u, "v": v, "z": z if every else z[ok], "view": np.repeat(fis.astype(i32), kept),
          "det": np.repeat((np.cumsum(placed) - 1).astype(i32), kept), "inst": inst}
    return px, table, depths


def _sample(masks: list, js: np.ndarray, xyxy: np.ndarray, hw: np.ndarray, min_stride: int, max_points):
    """The sampled pixels of n detections as flat indices ``v * w + u`` into their images (one
    detection's contiguous, in row-major order), each one's pixel count (n,) and whether it was
    sampled at all (n,) bool (a box less than 2 pixels wide or high inside the image is not).

    masks: per detection its view's (k, H, W) mask stack or None (then every box pixel counts);
    js (n,) the detection's index in it; xyxy (n, 4) boxes; hw (n, 2) image height, width.
    Each detection uses every k-th pixel in both directions, k >= ``min_stride`` and large
    enough that its box holds at most ``max_points`` samples (None: every pixel), on the stride
    lattice so that pixels of overlapping boxes coincide.
    """
    n = len(js)
    wh = hw[:, ::-1]
    # (np.clip is slow on small arrays: minimum(maximum(.)) is what it computes)
    lo = np.minimum(np.maximum(np.floor(xyxy[:, :2]), 0), wh).astype(int)  # first column, row
    hi = np.maximum(np.minimum(np.maximum(np.ceil(xyxy[:, 2:]), 0), wh).astype(int), lo)  # past the last
    stride = np.full(n, min_stride)
    if max_points:
        stride = np.maximum(stride, np.ceil(np.sqrt(np.prod(hi - lo, axis=1) / max_points)).astype(int))
    first = -(-lo // stride[:, None]) * stride[:, None]
    sampled = ((hi - lo) >= 2).all(axis=1)
    out, lattice = [], []  # lattice: columns, stride, origin
    rows = np.flatnonzero(sampled)
    boxes = np.column_stack([lo, hi, first, stride, hw[:, 1]])[rows].tolist()
    js = js.tolist()
    for i, (a0, b0, a1, b1, cs, rs, k, w) in zip(rows.tolist(), boxes, strict=True):
        mask, j = masks[i], js[i]
        if mask is None:
            nc = (a1 - cs + k - 1) // k
            idx = np.arange(((b1 - rs + k - 1) // k) * nc)
        else:
            # Sampled by its box, a mask that fills little of it (a table half hidden by
            # chairs keeps a thin top) falls apart into range gaps: resample it by its own
            # pixel count, at most twice as densely.
            # (a contiguous copy of the lattice counts and searches far faster than a strided view)
            grid = None
            if max_points and k > min_stride:  # (at the finest stride there is nothing to resample)
                grid = np.ascontiguousarray(mask[j, rs:b1:k, cs:a1:k])
                found = np.count_nonzero(grid)
                k2 = max(min_stride, -(-k // 2), math.ceil(math.sqrt(found * k * k / max_points)))
                if k2 < k:
                    k, rs, cs = k2, -(-b0 // k2) * k2, -(-a0 // k2) * k2
                    grid = None
            if grid is None:
                grid = np.ascontiguousarray(mask[j, rs:b1:k, cs:a1:k])
            nc = grid.shape[1]
            idx = grid.ravel().nonzero()[0]  # 1-D: far faster than a 2-D nonzero
        out.append(idx)
        lattice.append((len(idx), nc, k, rs * w + cs))
    counts = np.zeros(n, int)
    if not out:
        return np.zeros(0, int), counts, sampled
    lattice = np.array(lattice, int)
    counts[rows] = lattice[:, 0]
    # The flat image index of lattice index idx = r nc + c is (r k + rs) w + c k + cs
    # = r k (w - nc) + idx k + origin, for all at once, in int32 (images below 2^31 pixels); the
    # row r = idx // nc by a float quotient, exact while (idx + 0.5) / nc stays farther from an
    # integer (0.5 / nc) than the quotient's rounding (float32 below 2^22 positions).
    idx = np.concatenate(out)
    i32 = np.int32
    nc, step, k, origin = (np.repeat(c.astype(i32), lattice[:, 0]) for c in (
        lattice[:, 1], lattice[:, 2] * (hw[rows, 1] - lattice[:, 1]), lattice[:, 2], lattice[:, 3]))
    ii = idx.astype(i32)
    half = np.float32(0.5) if len(ii) and ii.max() < 1 << 22 else 0.5
    flat = ((ii + half) / nc).astype(i32)
    flat *= step
    ii *= k
    flat += ii
    flat += origin
    return flat, counts, sampled
def _observe(points, px, table, depths, masks, cams, flat, sweeps, estimator, projection, warnings):
    """Observations (one per placed detection) and each one's dominant (instance value, pixels)."""
    fis, js, boxes, cats, scores = (table[k] for k in ("view", "det", "bbox", "category", "score"))
    n = len(fis)
    start = np.searchsorted(px["det"], np.arange(n + 1))
    z, z_near = px["z"], np.zeros(n, np.float32)
    for g in np.flatnonzero([masks[f] is None for f in fis]).tolist():  # boxes without a mask
        a, b = start[g], start[g + 1]
        z_near[g] = np.partition(z[a:b], (b - a) // 10)[(b - a) // 10]
    cuts = find_cuts(depths, masks, boxes, fis, js, z_near, _height_fn(cams))
    names = sorted(set(cats.tolist()))  # as np.unique, without sorting an object array
    code = {c: i for i, c in enumerate(names)}
    group = np.array([code[c] for c in cats.tolist()], int)
    priors = np.array([_prior_or_nan(c) for c in names], float).reshape(-1, 3)[group]
    est = estimate_boxes(points, start, cams.centers[fis].reshape(-1, 3), priors, cuts, estimator, group)
    inst = _dominant_instance(px, n)
    for g in np.flatnonzero(~est["ok"]).tolist():
        si, view = flat[fis[g]]
        warnings.append(f"{sweeps[si].id} view {view.index}: {cats[g]} detection {js[g]} skipped: "
                        "too few points with valid depth in the object's height band.")
    k = np.flatnonzero(est["ok"])
    if len(k) == n:  # all placed: no row selection
        k = slice(None)
    truncated = (cuts["left"] | cuts["right"])[k]
    obs = Observations(
        view=fis[k], det=js[k], category=cats[k], score=scores[k], bbox=boxes[k],
        center=est["center"][k], size=est["size"][k], yaw=est["yaw"][k],
        weight=est["n_points"][k] * np.maximum(scores[k], 0.05) * np.where(truncated, 0.15, 1.0),
        truncated=truncated, n_points=est["n_points"][k], visible=est["visible"][k],
        tol=_tolerance(px, start, cams, projection, est["center"], fis)[k], row=np.arange(n)[k], code=group[k])
    return obs, [inst[g] for g in obs.row.tolist()]


def _tolerance(px, start, cams: Cameras, projection: str, center, fis) -> np.ndarray:
    """(n,) position tolerance per detection: depth noise at its range, plus how far the chosen
    projection puts its mean pixel from where the exact camera geometry does (0 for pinhole)."""
    n = len(start) - 1
    r = np.hypot(*(center[:, :2] - cams.centers[fis, :2]).T)
    model_error = np.zeros(n)
    if projection != "pinhole" and n:
        counts = np.maximum(np.diff(start), 1)
        mean = {k: np.add.reduceat(px[k].astype(float), start[:-1]) / counts for k in ("u", "v", "z")}
        u, v = np.round(mean["u"]).astype(int), np.round(mean["v"]).astype(int)
        exact = backproject(u, v, mean["z"], fis, cams, "pinhole")
        model = backproject(u, v, mean["z"], fis, cams, projection)
        model_error = np.hypot(*(model[:, :2] - exact[:, :2]).T)
    return position_tolerance(r, model_error)


def _prior_or_nan(category: str) -> np.ndarray:
    p = size_prior(category)
    return np.full(3, np.nan) if p is None else p


def _height_fn(cams: Cameras):
    """Map heights of pixels (u, v) with z-depth z in views ``view`` (the pinhole model's third
    row): per view a plane in (u, v) scaled by z, ``z (a_u u + a_v v + a_0) + t``."""
    fx, fy, cx, cy = cams.K.T
    R, t = cams.T_map_cam[:, 2, :3], cams.T_map_cam[:, 2, 3]
    coef = np.stack([R[:, 0] / fx, R[:, 1] / fy, R[:, 2] + R[:, 0] * (0.5 - cx) / fx + R[:, 1] * (0.5 - cy) / fy, t])

    def height(u, v, z, view):
        a_u, a_v, a_0, t_ = coef[:, view]
        return (a_u * u + a_v * v + a_0) * z + t_
    return height


def _dominant_instance(px, n: int) -> list[tuple[int, int]]:
    """Per detection, the most frequent non-zero instance value under its pixels, and its count."""
    inst, det = px["inst"], px["det"]
    top = int(inst.max(initial=0))
    if top == 0:
        return [(0, 0)] * n
    if (top + 1) * n <= 1 << 20:  # one count table (detection, value), value 0 left out
        values = np.arange(top + 1)
        counts = np.bincount(det * (top + 1) + inst, minlength=n * (top + 1)).reshape(n, top + 1)
    else:  # large instance values: number the ones present first
        values, code = np.unique(inst, return_inverse=True)
        counts = np.bincount(det * len(values) + code.reshape(-1), minlength=n * len(values)).reshape(n, -1)
    counts[:, values == 0] = 0  # (value 0 is the first column when values are 0..top)
    best = counts.argmax(axis=1)
    top = counts[np.arange(n), best]
    values = values.tolist()
    return [(int(values[b]), c) if c else (0, 0) for b, c in zip(best.tolist(), top.tolist(), strict=True)]


def _fuse(obs: Observations, inst, flat, sweeps) -> tuple[list[MapObject], np.ndarray]:
    """One object per cluster of observations (in cluster order) and each observation's cluster."""
    labels = associate(obs)
    centers, sizes, yaws, scores = fuse_clusters(obs, labels)
    m = len(centers)
    views: list[list[ViewRef]] = [[] for _ in range(m)]
    votes: list[dict] = [{} for _ in range(m)]
    # plain lists: element access on numpy arrays costs far more than the work here
    view_of, label_of, bboxes = obs.view.tolist(), labels.tolist(), obs.bbox.tolist()
    for i in np.lexsort((obs.det, obs.view, labels)).tolist():
        si, view = flat[view_of[i]]
        k = label_of[i]
        views[k].append(ViewRef(sweeps[si].id, view.index, bboxes[i]))
        value, count = inst[i]
        scene_id = sweeps[si].instance_ids.get(value) if value else None
        if scene_id is not None:
            votes[k][scene_id] = votes[k].get(scene_id, 0) + count
    first = {k: i for i, k in reversed(list(enumerate(label_of)))}
    fps = footprints(centers, sizes, yaws)
    cats, yaw_of, score_of = obs.category.tolist(), yaws.tolist(), scores.tolist()
    # the most votes, the first counted among equals (as Counter.most_common)
    objects = [MapObject(id="", category=str(cats[first[k]]), center=centers[k], size=sizes[k],
                         yaw=float(yaw_of[k]), score=float(score_of[k]), views=views[k], footprint=fps[k],
                         extra={"scene_id": max(votes[k].items(), key=itemgetter(1))[0]} if votes[k] else {})
               for k in range(m)]
    return objects, labels


def _number(objects: list[MapObject], sweeps: list[Sweep]) -> None:
    """Give ids ``<category><k>`` in the documented bearing order from the first snapshot point."""
    origin = sweeps[0].pose
    step = 2 * math.pi / max(len(sweeps[0].views), 1)
    start = origin.yaw - step / 2

    xy = [(float(o.center[0]), float(o.center[1])) for o in objects]  # plain floats: the same sums, faster

    def key(i: int):
        dx, dy = xy[i][0] - origin.x, xy[i][1] - origin.y
        bearing = (math.atan2(dy, dx) - start) % (2 * math.pi)
        return (objects[i].category, round(bearing, 4), round(math.hypot(dx, dy), 4))

    counts: Counter = Counter()
    for o in [objects[i] for i in sorted(range(len(objects)), key=key)]:
        counts[o.category] += 1
        o.id = f"{o.category.replace(' ', '_')}{counts[o.category]}"
    objects.sort(key=lambda o: (o.category, int(o.id[len(o.category):])))


def _reproject_missed(objects, obs, flat, sweeps, cams, min_area: float = 0.003,
                      min_agree: float = 0.25) -> None:
    """Add the projected 3D box (clipped to the image) to the views that show an object its
    detector missed.

    A view shows the box when the box is in front of the camera, its part inside the image
    covers ``min_area`` of the image (and 6 pixels each way), ``min_agree`` of the valid depth inside it lies
    within the box's depth range (nothing nearer hides it, and it is not empty space), and no
    detection of the same category covers the same place there.
    """
    if not objects:
        return
    center, size = np.array([o.center for o in objects]), np.array([o.size for o in objects])
    corners = np.empty((len(objects), 8, 3))  # the boxes' bottom then top corners
    corners[:, :4, :2] = corners[:, 4:, :2] = footprints(center, size, np.array([o.yaw for o in objects], float))
    corners[:, :4, 2] = (center[:, 2] - size[:, 2] / 2)[:, None]
    corners[:, 4:, 2] = (center[:, 2] + size[:, 2] / 2)[:, None]
    seen = {(r.sweep, r.view, k) for k, o in enumerate(objects) for r in o.views}
    boxes_in: dict = {}  # (sweep, view, category) -> the detected boxes there
    for o in objects:
        for r in o.views:
            boxes_in.setdefault((r.sweep, r.view, o.category), []).append(r.bbox)
    uv, z = project_points(corners, cams)  # (V, m, 8, 2), (V, m, 8)
    image = cams.size[:, None, :]
    # u, v as contiguous (2, V, m, 8): reduced over their last axis, much faster than strided
    uv_ = np.ascontiguousarray(np.moveaxis(uv, -1, 0))
    lo = np.maximum(np.moveaxis(uv_.min(axis=3), 0, -1), 0)  # (V, m, 2) clipped boxes
    hi = np.minimum(np.moveaxis(uv_.max(axis=3), 0, -1), image)
    wh = hi - lo
    shows = ((z.min(axis=2) > 0.2) & (wh >= 6).all(axis=2)
             & (wh.prod(axis=2) >= min_area * image.prod(axis=2)))  # (V, m)
    for fi, k in np.argwhere(shows).tolist():
        si, view = flat[fi]
        key = (sweeps[si].id, view.index)
        o = objects[k]
        if (*key, k) in seen:
            continue
        cx1, cy1, cx2, cy2 = (float(v) for v in (*lo[fi, k], *hi[fi, k]))
        same = boxes_in.get((*key, o.category))
        if same and box_iou(np.array([cx1, cy1, cx2, cy2]), np.array(same)).max() > 0.5:
            continue  # the detector saw it there, as another object: no second box
        step = max(1, int(math.sqrt((cx2 - cx1) * (cy2 - cy1) / 2000)))  # a sample is enough
        crop = view.depth[int(cy1):int(math.ceil(cy2)):step, int(cx1):int(math.ceil(cx2)):step]
        valid = crop[(crop > 0) & (crop < MAX_RANGE)]
        if len(valid) == 0:
            continue
        zk = z[fi, k]
        agree = np.mean((valid >= zk.min() - 0.15) & (valid <= zk.max() + 0.15))
        if agree < min_agree:
            continue
        o.views.append(ViewRef(key[0], key[1], [cx1, cy1, cx2, cy2]))
        boxes_in.setdefault((*key, o.category), []).append(o.views[-1].bbox)
        o.extra.setdefault("reprojected", []).append(f"{key[0]}/{key[1]}")


def marked_views(omap: ObjectMap, sweep: Sweep, ids=None, highlight=None) -> list[np.ndarray]:
    """One marked RGB image (H, W, 3) per view of ``sweep``: every object seen there (or only
    ``ids``) with its box and id tag; ``highlight`` ids are drawn emphasised."""
    from ambinav.marks.draw import annotate

    wanted = None if ids is None else set(ids)
    out = []
    for view in sweep.views:
        boxes, names = [], []
        for o in omap.objects:
            if wanted is not None and o.id not in wanted:
                continue
            for r in o.views:
                if r.sweep == sweep.id and r.view == view.index:
                    boxes.append(r.bbox)
                    names.append(o.id)
                    break
        out.append(annotate(view.rgb, np.asarray(boxes, float).reshape(-1, 4), names, highlight))
    return out
