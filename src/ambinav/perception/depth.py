"""Segmenter ``depth``: inside each box, the depth-consistent region of the object, refined by GrabCut.

    seg = make_segmenter("depth")                 # or "depth:grabcut=0" for the depth region only
    dets = seg.segment(view, make_detector("ssd").detect(view))
    dets.mask                                     # (n, H, W) bool; dets.meta["warnings"]

Per box, all over whole pixel arrays:

1. Missing readings are filled from their nearest neighbour, and the floor is removed by
   height in the map frame (the view's T_map_cam is known).
2. The box and the area around it are cut into depth-connected parts at steps of inverse
   depth (planes stay whole even at grazing angles; only the far side of a step is cut, so
   thin legs survive).
3. Candidates: the parts around each mode of the depth histogram (weighted to the box
   centre), and the parts that lie wholly inside the box. The winner fills the box best and
   has the least of itself outside it (an occluder in front, the wall behind and the next
   object all spread beyond the box), and is no wider than the category can be.
4. GrabCut on the RGB crop, seeded with it (sure foreground = the eroded region, sure
   background = around the box, the floor and what lies well behind), adds what depth missed
   (holes, edges) where depth does not contradict it. When depth finds little of its own (a
   whiteboard flush with its wall, a cup whose base meets the table top), GrabCut runs from
   the box alone.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from scipy import ndimage

from ambinav.errors import InputError
from ambinav.mapping.sweep import clean_depth
from ambinav.perception.base import Detections, parse_options, register_segmenter
from ambinav.perception.boxes import crop_slices


def fill_holes(d: np.ndarray, size: int = 5) -> np.ndarray:
    """Depth (H, W) with missing readings (NaN) set to the nearest valid depth in a size x size
    window: sensors drop pixels on edges and grazing surfaces, and the holes would cut a surface
    into pieces. The nearest, not the mean, so that a hole between an object and the wall
    behind it does not bridge the two with in-between depths."""
    valid = np.isfinite(d)
    if valid.all():
        return d
    near = cv2.erode(np.where(valid, d, np.float32(1e6)).astype(np.float32), np.ones((size, size), np.uint8))
    out = d.copy()
    fill = ~valid & (near < 1e5)
    out[fill] = near[fill]
    return out


def pixel_points(view, depth: np.ndarray) -> np.ndarray:
    """Map-frame points (3, H, W), metres, of every pixel of a z-depth image (H, W); NaN where no depth."""
    K = view.intrinsics
    h, w = depth.shape
    T = view.T_map_cam
    # The point at z-depth d along pixel (u, v) is d * (R @ [x_n, y_n, 1]) + t.
    xn = (np.arange(w) + 0.5 - K.cx) / K.fx
    yn = (np.arange(h) + 0.5 - K.cy) / K.fy
    R = T[:3, :3, None, None]
    ray = R[:, 0] * xn[None, None, :] + R[:, 1] * yn[None, :, None] + R[:, 2]
    return depth[None] * ray + T[:3, 3, None, None]


def pixel_heights(view, depth: np.ndarray) -> np.ndarray:
    """Height above the floor (map z, metres) of every pixel (H, W) of a z-depth image; NaN where no depth."""
    return pixel_points(view, depth)[2]


def category_prior(category: str) -> tuple[float | None, bool]:
    """(largest footprint diagonal in m, whether it may be flush with what holds it) of a
    category, from ambinav.sim.scene.CATEGORIES: wall things (whiteboards, doors) and small
    things that stand on others (cups, laptops, books); a category it does not know: (None, True)."""
    try:
        from ambinav.sim.scene import CATEGORIES
    except ImportError:
        return None, True
    info = CATEGORIES.get(str(category))
    if info is None:
        return None, True
    sizes = [info.size, *info.style_sizes.values()]
    small = info.surface is None and info.size[2] <= 0.6
    return max(float(np.hypot(sx, sy)) for sx, sy, _ in sizes), info.wall or small


class DepthSegmenter:
    """Depth-consistent object masks inside boxes; see the module docstring.

    floor: height (m) below which a pixel is floor (plus 1% of its depth for sensor noise);
    step: a depth step between neighbouring pixels, as focal length (px) times the change of
    inverse depth (1/m): planes have constant inverse-depth gradients, so a table top seen at a
    grazing angle stays whole while a chair 0.2 m in front of a wall at 3 m is cut (f/d^2 * 0.2
    = 10 at 640 px); depth sensor noise grows like d^2, so this test is as strict near as far;
    bin: histogram bin (m); grabcut: refine with OpenCV GrabCut; max_side: GrabCut works on the
    crop scaled to at most this many pixels a side (it is the slow part).
    """

    name = "depth"

    def __init__(self, *, floor: float = 0.03, step: float = 4.0, bin: float = 0.05, grabcut: bool = True,
                 iterations: int = 2, max_side: int = 96, max_range: float = 10.0):
        self.floor, self.step, self.bin, self.grabcut = float(floor), float(step), float(bin), bool(grabcut)
        self.iterations, self.max_side, self.max_range = int(iterations), int(max_side), float(max_range)
        for key, ok in (("floor", math.isfinite(self.floor)), ("step", 0 < self.step < math.inf),
                        ("bin", 0 < self.bin < math.inf), ("iterations", self.iterations >= 1),
                        ("max_side", self.max_side >= 8), ("max_range", 0 < self.max_range < math.inf)):
            if not ok:
                raise InputError(f"segmenter depth: {key}={getattr(self, key)} is out of range.")

    def segment(self, view, detections: Detections) -> Detections:
        depth = np.asarray(view.depth)
        rgb = np.asarray(view.rgb)
        if depth.ndim != 2 or rgb.shape[:2] != depth.shape:
            raise InputError(f"view {view.index}: rgb {rgb.shape[:2]} and depth {depth.shape} "
                             "must have the same height and width.")
        h, w = depth.shape
        raw = clean_depth(depth, self.max_range)
        measured = np.isfinite(raw)
        d = fill_holes(raw)
        xyz = pixel_points(view, d)
        z = xyz[2]
        inv_step = self.step / (0.5 * (view.intrinsics.fx + view.intrinsics.fy))
        floor = z < self.floor + 0.01 * d  # NaN compares False: no reading is not floor
        n = len(detections)
        masks = np.zeros((n, h, w), bool)
        warnings = list(detections.meta.get("warnings", []))
        for i in range(n):
            sl = crop_slices(detections.xyxy[i], w, h)
            if sl is None:
                warnings.append(f"view {view.index}: box {i} lies outside the image; empty mask.")
                continue
            diag, flush = category_prior(detections.category[i])
            m = self._segment_box(d, floor, rgb, sl, inv_step, xyz, diag, flush, measured)
            if m is None:
                warnings.append(f"view {view.index}: box {i} ({detections.category[i]}) has no valid "
                                "depth above the floor; empty mask.")
                continue
            if not m.any():
                warnings.append(f"view {view.index}: box {i} ({detections.category[i]}) holds nothing "
                                "that stands apart in depth (mostly what lies around it); empty mask.")
            masks[i][sl] = m
        out = detections[np.arange(n)]
        out.mask = masks
        out.meta["warnings"] = warnings
        return out

    def _segment_box(self, d, floor, rgb, sl, inv_step: float, xyz, diag: float | None, flush: bool,
                     measured) -> np.ndarray | None:
        """Mask of the object in one box (the crop ``sl`` of the full-image depth d, floor mask and
        map points xyz (3, H, W)), or None when the crop has no usable depth. diag: the largest
        footprint diagonal (m) the box's category has, if known; flush: it may be flush with what
        holds it (a wall, a table top), so colour alone may have to find it."""
        dc, fc = d[sl], floor[sl]
        valid = np.isfinite(dc) & ~fc
        if valid.sum() < max(4, 0.01 * dc.size):
            return None
        parts = _Parts(d, floor, sl, inv_step)
        # Candidates: the depth-connected region around each depth mode, and everything in the
        # box that stays inside it (an occluded object split into pieces).
        candidates = [(parts.around(d0), share) for d0, share in self._depth_modes(dc, valid)]
        candidates.append((parts.contained(), 0.0))
        best, best_score, best_out = None, -np.inf, 1.0
        for keep, share in candidates:
            region = keep[parts.labels]
            if region.sum() < 4:
                continue
            # A tight box holds its object: the object fills the box and does not go on far past
            # it. An occluder in front, the wall behind or the next object at the side fill much
            # of a box too, but most of each lies outside it.
            score = _fill(region) - parts.outside(keep) + 0.25 * share
            if diag:
                # A region wider than the category can be is something else (a table top
                # in front of a chair, the floor-to-wall sweep behind a cup).
                score -= max(0.0, _extent(xyz[:2, sl[0], sl[1]], region) / (1.3 * diag + 0.2) - 1.0)
            if score > best_score:
                best, best_score, best_out = region, score, parts.outside(keep)
        if best is None or best_out > 0.5:
            # Depth finds little of its own in the box: colour alone, GrabCut seeded with the
            # box against what surrounds it (a whiteboard flush with its wall, a cup on a table).
            # When nearly all of what fills the box lies outside it, as for a false detection or
            # a chair hidden by the one in front, only such flush things get a mask.
            if (flush or best_out <= 0.7) and self.grabcut and min(dc.shape) >= 8:
                return self._refine(rgb, sl, np.zeros_like(valid), fc, measured[sl], np.ones_like(valid),
                                    from_box=True)
            return np.zeros_like(valid)
        if best is None:
            return None
        if self.grabcut and min(dc.shape) >= 8:
            span = dc[best]
            lo, hi = np.percentile(span, 1), np.percentile(span, 99)
            far = dc > hi + 0.3
            plausible = (dc >= lo - 0.1) & (dc <= hi + 0.1)
            best = self._refine(rgb, sl, best, fc | far, measured[sl], plausible)
        return best

    def _depth_modes(self, d: np.ndarray, valid: np.ndarray, k: int = 4) -> list[tuple[float, float]]:
        """Up to k peaks of the depth histogram weighted towards the box centre, as
        (depth, share of the weight), the heaviest first."""
        bh, bw = d.shape
        yy = (np.arange(bh)[:, None] + 0.5) / bh - 0.5
        xx = (np.arange(bw)[None, :] + 0.5) / bw - 0.5
        centre = np.exp(-(xx ** 2 + yy ** 2) / (2 * 0.3 ** 2))
        dv, wts = d[valid], centre[valid]
        lo = dv.min()
        nb = max(1, int(np.ceil((dv.max() - lo) / self.bin)) + 1)
        hist, edges = np.histogram(dv, bins=nb, range=(lo, lo + nb * self.bin), weights=wts)
        hist = np.convolve(hist, [0.25, 0.5, 0.25], mode="same")
        padded = np.concatenate([[-1.0], hist, [-1.0]])
        peaks = np.flatnonzero((hist >= padded[:-2]) & (hist > padded[2:]) & (hist > 0))
        peaks = peaks[np.argsort(-hist[peaks])][:k]
        total = hist.sum()
        out = []
        for p in peaks:
            near = (dv >= edges[max(p - 1, 0)]) & (dv <= edges[min(p + 2, nb)])
            out.append((float(np.median(dv[near])) if near.any() else float(edges[p]), float(hist[p] / total)))
        return out

    def _refine(self, rgb, sl, region, background, measured, plausible, from_box: bool = False) -> np.ndarray:
        """GrabCut over the box crop and a margin around it, seeded with the depth region (or,
        from_box, with the whole box as probable foreground, as GrabCut's own rectangle mode)."""
        H, W = rgb.shape[:2]
        r0, r1, c0, c1 = sl[0].start, sl[0].stop, sl[1].start, sl[1].stop
        bh, bw = r1 - r0, c1 - c0
        m = max(2, int(0.1 * max(bh, bw)))
        R0, R1, C0, C1 = max(r0 - m, 0), min(r1 + m, H), max(c0 - m, 0), min(c1 + m, W)
        gc = np.full((R1 - R0, C1 - C0), cv2.GC_BGD, np.uint8)
        inner = gc[r0 - R0: r1 - R0, c0 - C0: c1 - C0]
        inner[:] = cv2.GC_PR_FGD if from_box else cv2.GC_PR_BGD
        inner[region] = cv2.GC_PR_FGD
        core = cv2.erode(region.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
        inner[core] = cv2.GC_FGD
        inner[background & ~region] = cv2.GC_BGD
        if (gc == cv2.GC_BGD).sum() < 8 or not (from_box or (inner == cv2.GC_FGD).any()):
            return region
        img = np.ascontiguousarray(rgb[R0:R1, C0:C1, ::-1])
        s = min(1.0, self.max_side / max(img.shape[:2]))
        if s < 1.0:
            size = (max(8, round(img.shape[1] * s)), max(8, round(img.shape[0] * s)))
            img_s = cv2.resize(img, size, interpolation=cv2.INTER_AREA)
            gc_s = cv2.resize(gc, size, interpolation=cv2.INTER_NEAREST)
        else:
            img_s, gc_s = img, gc
        bgd, fgd = np.zeros((1, 65), np.float64), np.zeros((1, 65), np.float64)
        try:
            cv2.grabCut(img_s, gc_s, None, bgd, fgd, self.iterations, cv2.GC_INIT_WITH_MASK)
        except cv2.error:  # degenerate colour models (a flat crop): keep the depth region
            return region
        if s < 1.0:
            gc_s = cv2.resize(gc_s, (img.shape[1], img.shape[0]), interpolation=cv2.INTER_NEAREST)
        fg = np.isin(gc_s, (cv2.GC_FGD, cv2.GC_PR_FGD))[r0 - R0: r1 - R0, c0 - C0: c1 - C0]
        # GrabCut fills what depth missed (holes, edges) where the depth does not contradict it; it
        # does not take away the depth region, whose thin parts (legs) it tends to lose to the floor.
        fg = (fg & ~background & (plausible | ~measured)) | region
        # Keep the connected parts of the result that hold the depth region (from_box: the largest).
        n, labels = cv2.connectedComponents(fg.astype(np.uint8), connectivity=8)
        hits = np.bincount(labels[(fg if from_box else region) & fg], minlength=n)
        hits[0] = 0
        if hits.max(initial=0) == 0:
            return region
        return (hits >= 0.05 * hits.max())[labels] & fg


class _Parts:
    """The depth-connected parts of a box and the area around it (half the box size on each
    side): components of the valid pixels cut at depth steps (only the far side of a step is
    cut, so thin near parts such as legs survive). ``labels`` (h, w) covers the box only."""

    def __init__(self, d: np.ndarray, floor: np.ndarray, sl, inv_step: float, margin: float = 0.5):
        H, W = d.shape
        r0, r1, c0, c1 = sl[0].start, sl[0].stop, sl[1].start, sl[1].stop
        mr, mc = int(margin * (r1 - r0)) + 1, int(margin * (c1 - c0)) + 1
        R0, R1, C0, C1 = max(r0 - mr, 0), min(r1 + mr, H), max(c0 - mc, 0), min(c1 + mc, W)
        de = d[R0:R1, C0:C1]
        valid = np.isfinite(de) & ~floor[R0:R1, C0:C1]
        dd = np.where(valid, de, 1e6)  # no reading: a step to every neighbour
        inv = np.where(valid, 1.0 / np.where(valid, de, 1.0), -1.0)
        step = np.zeros_like(valid)
        dx = np.abs(np.diff(inv, axis=1)) > inv_step
        dy = np.abs(np.diff(inv, axis=0)) > inv_step
        right_far, down_far = dd[:, 1:] > dd[:, :-1], dd[1:, :] > dd[:-1, :]
        step[:, 1:] |= dx & right_far
        step[:, :-1] |= dx & ~right_far
        step[1:, :] |= dy & down_far
        step[:-1, :] |= dy & ~down_far
        smooth = valid & ~step
        self.n, labels = cv2.connectedComponents(smooth.astype(np.uint8), connectivity=4)
        inner = (slice(r0 - R0, r1 - R0), slice(c0 - C0, c1 - C0))
        self.labels, self.smooth, self.dc = labels[inner], smooth[inner], de[inner]
        self.total = np.bincount(labels.ravel(), minlength=self.n)  # pixels in the box and around it
        self.size = np.bincount(self.labels.ravel(), minlength=self.n)  # pixels in the box
        self.total[0] = self.size[0] = 0
        self.med = np.full(self.n, np.inf)
        present = np.flatnonzero(self.size)
        if len(present):
            self.med[present] = ndimage.median(dd[inner], self.labels, present)
        self.big = self.size >= max(4, 0.005 * self.labels.size)

    def outside(self, keep: np.ndarray) -> float:
        """Share of the kept components' pixels that lie around the box rather than in it."""
        total = self.total[keep].sum()
        return float(1.0 - self.size[keep].sum() / total) if total else 0.0

    def around(self, d0: float) -> np.ndarray:
        """Components (bool (n,)) holding the pixels near depth d0 close to the box centre, plus
        smaller pieces at the same depth that stay in the box (parts split by an occluder)."""
        bh, bw = self.dc.shape
        band_width = 0.1 + 0.03 * d0
        band = self.smooth & (np.abs(self.dc - d0) < band_width)
        core = np.zeros_like(band)
        core[bh // 5: bh - bh // 5, bw // 5: bw - bw // 5] = True
        seed = band & core if (band & core).any() else band
        hits = np.bincount(self.labels[seed], minlength=self.n)
        hits[0] = 0
        keep = hits >= 0.2 * hits.max(initial=0)
        keep[0] = False
        if not keep.any():
            return keep
        lo, hi = self.med[keep].min() - band_width, self.med[keep].max() + band_width
        keep |= self.big & (self.med >= lo) & (self.med <= hi) & (self._out() < 0.3)
        return keep

    def contained(self) -> np.ndarray:
        """The sizeable components (bool (n,)) that lie mostly in the box, at about the depth of
        the largest of them (one object seen in pieces around an occluder)."""
        keep = self.big & (self._out() < 0.3)
        if keep.any():
            d0 = self.med[np.flatnonzero(keep)[np.argmax(self.size[keep])]]
            keep &= np.abs(self.med - d0) < 0.3 + 0.1 * d0
        return keep

    def _out(self) -> np.ndarray:
        return 1.0 - self.size / np.maximum(self.total, 1)


def _extent(xy: np.ndarray, region: np.ndarray) -> float:
    """Robust footprint diagonal (m) of a region's map points xy (2, h, w): 2nd to 98th percentiles."""
    pts = xy[:, region]
    pts = pts[:, np.isfinite(pts).all(axis=0)]
    if pts.shape[1] < 4:
        return 0.0
    lo, hi = np.percentile(pts, [2, 98], axis=1)
    return float(np.hypot(*(hi - lo)))


def _fill(region: np.ndarray) -> float:
    """How well the region fills the crop: the share of the crop its bounding box covers, times
    the square root of the share of that bounding box it covers (scattered bits fill badly)."""
    rows, cols = np.flatnonzero(region.any(axis=1)), np.flatnonzero(region.any(axis=0))
    bbox = (rows[-1] - rows[0] + 1) * (cols[-1] - cols[0] + 1)
    return bbox / region.size * np.sqrt(region.sum() / bbox)


def _flag(value: str) -> bool:
    low = value.lower()
    if low not in ("0", "false", "no", "off", "1", "true", "yes", "on"):
        raise ValueError(value)
    return low in ("1", "true", "yes", "on")


@register_segmenter("depth")
def _make_depth(arg: str = "", **kwargs) -> DepthSegmenter:
    opts = parse_options(arg, {"floor": float, "bin": float, "grabcut": _flag,
                               "iterations": int, "max_side": int, "step": float}, "segmenter depth")
    return DepthSegmenter(**{**opts, **kwargs})
