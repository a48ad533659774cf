"""What Level-1 says about each fused object besides its box: its colour word and its front.

    describe(objects, labels, obs, px, points, table, flat, masks, cams)   # sets .color, .front

Both come from the object's own sampled mask pixels across all the views it was seen in (the
ones whose points lie in its box): the colour by ``ambinav.mapping.colornames`` (a display by
the rim of its mask, its casing, not its picture), the front by ``ambinav.mapping.facing``.
A display (monitor, TV, laptop) also tells which side a camera saw: its picture, lit and
coloured inside the rim, shows only from the front; from behind, the inside of the mask is the
same plain casing as the rim. That evidence turns the front towards the cameras that saw the
screen and away from those that saw the back (a monitor on a desk is often seen from behind).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ambinav.mapping.colornames import (
    MIN_PIXELS,
    NO_COLOR,
    RIM,
    RIMMED,
    exposure_gain,
    name_pixels,
    vote,
)
from ambinav.mapping.facing import fronts
from ambinav.mapping.fusion import FLOOR_CUT, footprint, take_flat

BOX_MARGIN = 0.05  # m; a point this far outside its object's box still describes it
ERODE = 2  # pixels; colour comes from this far inside the mask
SCREEN_CHROMA = 0.25  # share of coloured pixels inside a display's rim that shows its picture
SCREEN_BRIGHTER = 25.0  # or: the inside this much brighter than the rim (0..255), a lit screen
PLAIN_CHROMA = 0.1  # below this share, and
PLAIN_LEVEL = 15.0  # within this brightness of the rim, the inside is casing: its back
MIN_INSIDE = 20  # pixels inside the rim needed to judge the side


def describe(objects, labels: np.ndarray, obs, px: dict, points: np.ndarray, table: dict, flat: list,
             masks: list, cams) -> None:
    """Colour and front of each object (``objects[k]`` is cluster k of ``labels`` (n,), one per
    observation of ``obs``) from its detections' points (N, 3) map frame and pixels ``px`` (u,
    v, view, det arrays (N,)): those lying in the object's box, grown by ``BOX_MARGIN``. Turns
    a box whose front is across its own x axis a quarter, so that x is the front."""
    m = len(objects)
    if m == 0:
        return
    det_obj = np.full(len(table["det"]), -1)
    det_obj[obs.row] = labels
    owner = det_obj[px["det"]]
    centers = np.array([ob.center for ob in objects])
    sizes = np.array([ob.size for ob in objects])
    yaws = np.array([ob.yaw for ob in objects], float)
    k = np.maximum(owner, 0)
    d = points - centers.astype(np.float32)[k]  # float32 like the points: half the memory to gather
    c, s = np.cos(yaws).astype(np.float32)[k], np.sin(yaws).astype(np.float32)[k]
    half = (sizes / 2 + BOX_MARGIN).astype(np.float32)[k]
    inside = ((owner >= 0) & (np.abs(c * d[:, 0] + s * d[:, 1]) <= half[:, 0])
              & (np.abs(c * d[:, 1] - s * d[:, 0]) <= half[:, 1]) & (points[:, 2] > FLOOR_CUT)
              & (np.abs(d[:, 2]) <= half[:, 2]))
    rimmed = np.array([ob.category in RIMMED for ob in objects])
    gains = [exposure_gain(view.rgb) if np.any(px["view"] == fi) else 1.0 for fi, (_, view) in enumerate(flat)]
    display = rimmed[k] & (owner >= 0)  # (N,) pixels of displays: their distance to the mask's outline
    inward = _display_inward(display, px, table, masks)
    words = _colors(np.where(inside, owner, -1), m, px, table, flat, masks, gains, rimmed, inward)
    counts = np.maximum(np.bincount(labels, minlength=m), 1)[:, None]
    viewers = np.stack([np.bincount(labels, cams.centers[obs.view, i], minlength=m) for i in (0, 1)], 1) / counts
    side = screen_sides(display, px, table, flat, gains, inward)[obs.row]  # (n,) per observation
    seen_from = np.zeros((m, 2))  # sum of unit vectors to the cameras that saw the screen, minus the back's
    ray = cams.centers[obs.view, :2] - centers[labels, :2]
    ray /= np.maximum(np.linalg.norm(ray, axis=1, keepdims=True), 1e-9)
    np.add.at(seen_from, labels, side[:, None] * ray)
    seen_from[np.linalg.norm(seen_from, axis=1) < 1e-6] = np.nan
    front = fronts([ob.category for ob in objects], centers, sizes, yaws, points[inside], owner[inside],
                   viewers, seen_from)
    for i, ob in enumerate(objects):
        ob.color = None if ob.category in NO_COLOR else words[i]
        if np.isfinite(front[i]):
            if abs(math.remainder(front[i] - ob.yaw, math.pi)) > math.pi / 4:
                ob.size = ob.size[[1, 0, 2]]  # a quarter turn: the box's own x axis is its front
            ob.front = ob.yaw = float(front[i])  # as in scene specs
            ob.footprint = footprint(ob.center, ob.size, ob.yaw)


def _colors(owner, m: int, px, table, flat, masks, gains, rimmed, inward) -> list[str | None]:
    """The colour word of each of m objects from the pixels ``owner`` (n,) assigns them (-1:
    none), scaled by their view's exposure gain (``gains``, per view): those at least ``ERODE``
    pixels inside their mask each way (edges mix in the background), or, for an object with
    fewer than ``MIN_PIXELS`` of those across all its views (a book, a cup, a far table edge
    on: masks a few pixels thick), the least eroded that leave enough. Objects marked in
    ``rimmed`` (m,) bool (displays) count only their rim where a detection has a mask, by the
    pixels' ``inward`` (dist, width) (see ``_display_inward``)."""
    det_j = table["det"]
    depth_in = np.zeros(len(owner), np.int8)  # how many pixels inside its mask each way, up to ERODE
    rgb = np.zeros((len(owner), 3), np.uint8)
    dist, width = inward
    for fi, (_, view) in enumerate(flat):  # one view's masks are one stack
        sel = np.flatnonzero((owner >= 0) & (px["view"] == fi))
        if not len(sel):
            continue
        u, v = px["u"][sel], px["v"][sel]
        inside = np.full(len(sel), ERODE, np.int8)
        if masks[fi] is not None:
            stack = masks[fi]
            h, w = stack.shape[1:]
            at_row, at_col = det_j[px["det"][sel]] * (h * w) + v * w, det_j[px["det"][sel]] * (h * w) + u
            inside[:] = 0
            ok = np.ones(len(sel), bool)
            for e in range(1, ERODE + 1):
                for du in (e, -e):
                    ok &= take_flat(stack, at_row + np.clip(u + du, 0, w - 1))
                    ok &= take_flat(stack, at_col + np.clip(v + du, 0, h - 1) * w)
                inside[ok] = e
            rim = rimmed[owner[sel]]
            if rim.any():
                # a display's bezel is thinner than the erosion: its rim is measured from the outline
                on_rim = (dist[sel] > 1.0) & (dist[sel] <= 1.0 + width[sel])
                inside = np.where(rim, np.where(on_rim, ERODE, -1), inside)
        depth_in[sel] = inside
        rgb[sel] = np.clip(view.rgb.reshape(-1, 3)[v * view.rgb.shape[1] + u].astype(np.float32) * gains[fi], 0, 255)
    # per object the deepest erosion that leaves MIN_PIXELS pixels (0: every mask pixel)
    at = owner >= 0
    level = np.zeros(m, np.int8)
    for e in range(ERODE, 0, -1):
        enough = np.bincount(owner[at & (depth_in >= e)], minlength=m) >= MIN_PIXELS
        level = np.where((level == 0) & enough, e, level)
    keep = at & (depth_in >= level[np.maximum(owner, 0)])
    own, named = owner[keep], name_pixels(rgb[keep])
    if rimmed.any():
        # casings are black, gray or white; colour on a display's rim is its picture reaching the
        # edge, so it counts only when the rim shows too little casing to name
        casing = named < 3  # words() starts with black, gray, white
        enough = np.bincount(own[casing], minlength=m) >= MIN_PIXELS
        drop = rimmed[own] & ~casing & enough[own]
        own, named = own[~drop], named[~drop]
    return vote(own, named, m)


def screen_sides(display: np.ndarray, px: dict, table: dict, flat: list, gains: list, inward) -> np.ndarray:
    """(d,) per detection of ``table``: +1 where it shows a display's screen (the inside of its
    mask, past the rim, coloured or much brighter than the rim: the picture), -1 where it shows
    its back (the inside plain casing like the rim), 0 where it cannot tell (no mask, too few
    pixels, not a display). ``display`` (N,) bool marks the sampled pixels of displays, with
    their ``inward`` (dist, width) (``_display_inward``; NaN without a mask)."""
    side = np.zeros(len(table["det"]), int)
    dist, width = inward
    for fi, (_, view) in enumerate(flat):
        sel = np.flatnonzero(display & (px["view"] == fi) & np.isfinite(dist))
        if not len(sel):
            continue
        u, v, det = px["u"][sel], px["v"][sel], px["det"][sel]
        rgb = np.clip(view.rgb[v, u].astype(np.float32) * gains[fi], 0, 255)
        chroma = name_pixels(rgb.astype(np.uint8)) >= 3  # not black, gray or white
        level = rgb.mean(axis=1)
        d_in, w_in = dist[sel], width[sel]
        for d in np.unique(det).tolist():
            at = det == d
            inner, rim = at & (d_in > 1.0 + w_in), at & (d_in > 1.0) & (d_in <= 1.0 + w_in)
            if np.count_nonzero(inner) < MIN_INSIDE or np.count_nonzero(rim) < MIN_INSIDE // 2:
                continue
            share, brighter = chroma[inner].mean(), level[inner].mean() - level[rim].mean()
            if share >= SCREEN_CHROMA or brighter >= SCREEN_BRIGHTER:
                side[d] = 1
            elif share < PLAIN_CHROMA and abs(brighter) < PLAIN_LEVEL:
                side[d] = -1
    return side


def _display_inward(display: np.ndarray, px: dict, table: dict, masks: list) -> tuple[np.ndarray, np.ndarray]:
    """(dist, width) (N,) for the sampled pixels marked ``display`` (N,) bool: see ``_inward``
    (NaN elsewhere and where the detection has no mask)."""
    dist, width = np.full(len(display), np.nan), np.full(len(display), np.nan)
    views = px["view"]
    for fi in np.unique(views[display]).tolist():
        if masks[fi] is None:
            continue
        sel = np.flatnonzero(display & (views == fi))
        dist[sel], width[sel] = _inward(masks[fi], table["det"][px["det"][sel]], px["u"][sel], px["v"][sel],
                                        np.ones(len(sel), bool))
    return dist, width


def _inward(stack: np.ndarray, j: np.ndarray, u: np.ndarray, v: np.ndarray,
            sel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(dist, width) (n,) of the pixels (u, v) of detections j (n,) in ``stack`` (d, H, W) where
    ``sel`` (n,): their distance in pixels to the mask's outline, and the rim's width there
    (``RIM`` of the shorter side of the mask's box, at least 2). A display's bezel and casing
    lie within 1 < dist <= 1 + width (the outermost pixel mixes with the background), its
    picture further in. NaN where not ``sel``."""
    dist, width = np.full(len(u), np.nan), np.full(len(u), np.nan)
    for d in np.unique(j[sel]).tolist():
        at = np.flatnonzero(sel & (j == d))
        rows, cols = np.flatnonzero(stack[d].any(axis=1)), np.flatnonzero(stack[d].any(axis=0))
        y0, x0 = rows[0], cols[0]
        crop = np.pad(stack[d, y0:rows[-1] + 1, x0:cols[-1] + 1], 1).astype(np.uint8)
        inward = cv2.distanceTransform(crop, cv2.DIST_L2, 3)  # pixels to the outline
        width[at] = max(2.0, RIM * (min(crop.shape) - 2))
        dist[at] = inward[v[at] - y0 + 1, u[at] - x0 + 1]
    return dist, width
