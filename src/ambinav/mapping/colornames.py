"""Colour words for objects, from the RGB pixels inside their masks across views.

    color_name(pixels)          # (n, 3) uint8 RGB -> "red", "gray", ... or None

Every pixel is named, then the object takes the name most of its pixels carry (a red chair on
a black base is red; a laptop half silver, half black screen is whichever shows more). A pixel
is achromatic when its CIELAB chroma is low: then its lightness alone names it white, gray or
black. Otherwise it takes the nearest chromatic entry of ``PALETTE`` in CIELAB, lightness
weighted down (shading changes lightness far more than hue). Level-1 hands over white-balanced
pixels away from the mask's edge (``exposure_gain``; see ``ambinav.mapping.level1``).

``PALETTE`` holds the colour words of the simulator's palette (``ambinav.sim.scene.COLORS``,
the words its scenes and dialogues use) with their sRGB values, each with the basic word the
map stores (``BASIC``): the resolver's vocabulary folds shades into basic terms ("navy" and
"teal" are blue, "wood" is brown, "cream" is beige, "silver" is gray).
"""

from __future__ import annotations

import cv2
import numpy as np

# word: (sRGB in [0, 1], basic word stored in the map)
PALETTE: dict[str, tuple[tuple[float, float, float], str]] = {
    "red": ((0.75, 0.10, 0.10), "red"),
    "orange": ((0.92, 0.45, 0.08), "orange"),
    "yellow": ((0.95, 0.80, 0.15), "yellow"),
    "green": ((0.15, 0.55, 0.20), "green"),
    "dark green": ((0.08, 0.30, 0.12), "green"),
    "blue": ((0.12, 0.30, 0.75), "blue"),
    "light blue": ((0.50, 0.72, 0.92), "blue"),
    "navy": ((0.08, 0.12, 0.35), "blue"),
    "teal": ((0.05, 0.50, 0.50), "blue"),
    "purple": ((0.45, 0.18, 0.60), "purple"),
    "pink": ((0.93, 0.55, 0.70), "pink"),
    "brown": ((0.40, 0.24, 0.12), "brown"),
    "wood": ((0.66, 0.48, 0.30), "brown"),
    "dark wood": ((0.36, 0.22, 0.12), "brown"),
    "beige": ((0.85, 0.76, 0.60), "beige"),
    "cream": ((0.93, 0.90, 0.80), "beige"),
}
# Achromatic words, named by lightness alone.
GRAYS = {"black": "black", "dark gray": "gray", "gray": "gray", "light gray": "gray", "silver": "gray",
         "white": "white", "grey": "gray", "dark grey": "gray", "light grey": "gray"}
BASIC = {**{w: b for w, (_, b) in PALETTE.items()}, **GRAYS}

# A window's pixels show what lies outside it, not its frame: it gets no colour.
NO_COLOR = {"window"}
# A display shows its picture, which outvotes a black casing seen from the front: these are
# named by their rim (bezel, base, stand), the pixels just inside the mask's outline.
RIMMED = {"laptop", "monitor", "tv"}
RIM = 0.12  # the rim's width, as a share of the shorter side of the detection's box (at least 2 px)
CHROMA_MIN = 12.0  # CIELAB chroma below this is a gray
BLACK_BELOW = 16.0  # CIELAB lightness, after white balance
WHITE_ABOVE = 67.0
L_WEIGHT = 0.35  # lightness counts this much against hue in the distance to a palette entry
MIN_PIXELS = 10
MIN_SHARE = 0.3  # the winning word must name this share of the pixels

_WORDS = ["black", "gray", "white"] + sorted({b for _, b in PALETTE.values()})
_CHROMATIC = list(PALETTE)
_LAB = cv2.cvtColor(np.array([PALETTE[w][0] for w in _CHROMATIC], np.float32).reshape(1, -1, 3),
                    cv2.COLOR_RGB2Lab)[0]
_TO_WORD = np.array([_WORDS.index(PALETTE[w][1]) for w in _CHROMATIC])


def lab(rgb: np.ndarray) -> np.ndarray:
    """(n, 3) CIELAB (L 0..100) of (n, 3) uint8 sRGB pixels."""
    return cv2.cvtColor(np.asarray(rgb, np.uint8).reshape(1, -1, 3).astype(np.float32) / 255.0,
                        cv2.COLOR_RGB2Lab)[0]


def _name_lab(L: np.ndarray) -> np.ndarray:
    chroma = np.hypot(L[:, 1], L[:, 2])
    gray = np.where(L[:, 0] < BLACK_BELOW, 0, np.where(L[:, 0] > WHITE_ABOVE, 2, 1))
    d = (((L[:, None, :] - _LAB[None]) * np.array([L_WEIGHT, 1.0, 1.0], np.float32)) ** 2).sum(axis=2)
    return np.where(chroma < CHROMA_MIN, gray, _TO_WORD[np.argmin(d, axis=1)])


_LUT_BITS = 5
_lut: np.ndarray | None = None


def name_pixels(rgb: np.ndarray) -> np.ndarray:
    """(n,) index into ``words()`` naming each (n, 3) uint8 RGB pixel.

    Through a table over RGB quantised to 5 bits a channel (built once, on first use): naming
    is then one lookup per pixel.
    """
    global _lut
    if _lut is None:
        q = (np.arange(1 << _LUT_BITS) + 0.5) * (256 >> _LUT_BITS)
        grid = np.stack(np.meshgrid(q, q, q, indexing="ij"), -1).reshape(-1, 3)
        _lut = _name_lab(lab(grid.astype(np.uint8))).astype(np.uint8)
    q = np.asarray(rgb, np.uint8).reshape(-1, 3) >> (8 - _LUT_BITS)
    return _lut[(q[:, 0].astype(np.int32) << (2 * _LUT_BITS)) | (q[:, 1].astype(np.int32) << _LUT_BITS) | q[:, 2]]


def words() -> list[str]:
    """The basic colour words ``name_pixels`` indexes."""
    return list(_WORDS)


def color_name(rgb: np.ndarray) -> str | None:
    """The basic colour word of an object from its (n, 3) uint8 RGB pixels, or None when there
    are fewer than ``MIN_PIXELS`` or no word names ``MIN_SHARE`` of them."""
    rgb = np.asarray(rgb).reshape(-1, 3)
    return vote(np.zeros(len(rgb), int), name_pixels(rgb), 1)[0]


def exposure_gain(rgb: np.ndarray, q: float = 0.9, target: float = 235.0, max_gain: float = 3.0,
                  step: int = 8) -> float:
    """The factor that brings a view's (H, W, 3) uint8 bright surfaces (the ``q`` quantile of
    the brightest channel over every ``step``-th pixel, saturated lamps left out) near white:
    indoor light and exposure darken every colour by about as much, and rooms are mostly light
    walls. Never below 1."""
    sub = rgb[::step, ::step]
    top = np.maximum(np.maximum(sub[..., 0], sub[..., 1]), sub[..., 2]).ravel()  # not .max(axis=2): slow on 3
    lit = top[top < 250]
    ref = float(np.partition(lit, int(q * (len(lit) - 1)))[int(q * (len(lit) - 1))]) if lit.size else 255.0
    return min(max(target / max(ref, 1.0), 1.0), max_gain)


def white_balance(rgb: np.ndarray) -> np.ndarray:
    """A view (H, W, 3) uint8 scaled by its ``exposure_gain``."""
    return np.clip(rgb.astype(np.float32) * exposure_gain(rgb), 0, 255).astype(np.uint8)


def vote(owner: np.ndarray, named: np.ndarray, m: int) -> list[str | None]:
    """The colour word of each of m objects from its pixels' names: ``owner`` (n,) object index
    and ``named`` (n,) index into ``words()`` of every pixel (see ``color_name``)."""
    k = len(_WORDS)
    counts = np.bincount(owner * k + named, minlength=m * k).reshape(m, k)
    best = counts.argmax(axis=1)
    total = counts.sum(axis=1)
    good = (total >= MIN_PIXELS) & (counts[np.arange(m), best] >= MIN_SHARE * total)
    return [_WORDS[b] if g else None for b, g in zip(best.tolist(), good.tolist(), strict=True)]
