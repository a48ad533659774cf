"""Colour names for the objects of a map, from the pixels of their views that fall inside their box.

    n = name_colors(omap, sweeps)      # fills MapObject.color ("red", "gray", ...) where it is None

For each view an object was seen in, the pixels of its box whose depth back-projects into the
object's 3D box (so neither the wall behind nor a chair in front counts) are white-balanced
per view and named by the nearest basic colour in CIELAB; the object takes its most frequent
colourful name (a yellow chair on a black base is yellow), else its most frequent name. The words are the basic colour terms people use.
"""

from __future__ import annotations

from collections import Counter

import cv2
import numpy as np

from ambinav.geometry.projection import Cameras, backproject
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.sweep import Sweep

# Basic colour terms and prototype sRGB values (0..255).
PROTOTYPES: dict[str, tuple[int, int, int]] = {
    "black": (25, 25, 25), "white": (235, 235, 235), "gray": (128, 128, 128),
    "red": (190, 35, 35), "orange": (235, 125, 30), "yellow": (235, 205, 40),
    "green": (45, 140, 55), "blue": (40, 80, 195), "purple": (120, 50, 160),
    "pink": (235, 140, 175), "brown": (115, 70, 35),
}
_NAMES = list(PROTOTYPES)
_LAB = cv2.cvtColor(np.array([PROTOTYPES[n] for n in _NAMES], np.float32).reshape(1, -1, 3) / 255.0,
                    cv2.COLOR_RGB2Lab)[0]
# Lightness varies with the light far more than hue does: it weighs less in the distance.
_WEIGHTS = np.array([0.35, 1.0, 1.0], np.float32)
MIN_PIXELS = 40
MIN_SHARE = 0.35  # the winning name must cover this share of the object's pixels
# People name a thing by its colourful part ("the yellow chair" has a black base and wheels).
MIN_CHROMATIC_SHARE = 0.2
_NEUTRAL = {"black", "white", "gray"}


def name_pixels(rgb: np.ndarray) -> np.ndarray:
    """(n,) index into the colour names of each (n, 3) uint8 RGB pixel."""
    lab = cv2.cvtColor(rgb.reshape(1, -1, 3).astype(np.float32) / 255.0, cv2.COLOR_RGB2Lab)[0]
    d = (((lab[:, None, :] - _LAB[None]) ** 2) * _WEIGHTS).sum(axis=2)
    return np.argmin(d, axis=1)


def white_balance(rgb: np.ndarray) -> np.ndarray:
    """The view scaled so its bright surfaces are near white (indoor light darkens every colour)."""
    ref = float(np.percentile(rgb.max(axis=2), 98))
    gain = np.clip(230.0 / max(ref, 1.0), 1.0, 2.5)
    return np.clip(rgb.astype(np.float32) * gain, 0, 255).astype(np.uint8)


def name_colors(omap: ObjectMap, sweeps: list[Sweep], overwrite: bool = False,
                projection: str = "pinhole") -> int:
    """Fill ``color`` of the objects that lack one (all with ``overwrite``); returns how many were named.

    Needs each object's 3D box (center, size, yaw) and its views; objects without them are left alone.
    """
    views = {(s.id, v.index): v for s in sweeps for v in s.views}
    balanced: dict[tuple[str, int], np.ndarray] = {}
    named = 0
    for o in omap.objects:
        if (o.color is not None and not overwrite) or o.size is None or not o.views:
            continue
        pixels = []
        for ref in o.views:
            view = views.get((ref.sweep, ref.view))
            if view is None:
                continue
            if (ref.sweep, ref.view) not in balanced:
                balanced[(ref.sweep, ref.view)] = white_balance(view.rgb)
            pixels.append(_inside_pixels(o, view, balanced[(ref.sweep, ref.view)], ref.bbox, projection))
        px = np.concatenate(pixels) if pixels else np.zeros((0, 3), np.uint8)
        if len(px) < MIN_PIXELS:
            continue
        name = pick_name(name_pixels(px))
        if name is not None:
            o.color = name
            named += 1
    return named


def pick_name(indices: np.ndarray) -> str | None:
    """The colour name of an object from its pixels' names (indices into the names), or None."""
    counts = Counter(_NAMES[i] for i in indices.tolist())
    total = sum(counts.values())
    chromatic = [(n, c) for n, c in counts.most_common() if n not in _NEUTRAL]
    if chromatic and chromatic[0][1] / total >= MIN_CHROMATIC_SHARE:
        return chromatic[0][0]
    name, count = counts.most_common(1)[0]
    return name if count / total >= MIN_SHARE else None


def _inside_pixels(o, view, rgb: np.ndarray, bbox, projection: str) -> np.ndarray:
    """(m, 3) pixels of the box whose 3D points lie inside the object's (slightly shrunk) box."""
    h, w = view.depth.shape
    x1, y1 = max(int(bbox[0]), 0), max(int(bbox[1]), 0)
    x2, y2 = min(int(np.ceil(bbox[2])), w), min(int(np.ceil(bbox[3])), h)
    if x2 <= x1 or y2 <= y1:
        return np.zeros((0, 3), np.uint8)
    vv, uu = np.mgrid[y1:y2, x1:x2]
    z = view.depth[y1:y2, x1:x2].reshape(-1)
    ok = np.isfinite(z) & (z > 0)
    if not ok.any():
        return np.zeros((0, 3), np.uint8)
    u, v = uu.reshape(-1)[ok], vv.reshape(-1)[ok]
    pts = backproject(u, v, z[ok], np.zeros(len(u), int), Cameras.from_views([view]), projection)
    c, s = np.cos(o.yaw or 0.0), np.sin(o.yaw or 0.0)
    d = pts[:, :2] - o.center[:2]
    local = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)
    half = 0.45 * o.size  # 90 % of the box: its edges hold the background
    bottom = o.center[2] - o.size[2] / 2.0
    inside = (np.all(np.abs(local) <= half[:2], axis=1) & (pts[:, 2] >= bottom + 0.03)
              & (pts[:, 2] <= o.center[2] + half[2]))
    return rgb[v[inside], u[inside]]
