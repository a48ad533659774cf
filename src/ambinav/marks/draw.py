"""Set-of-Mark drawing: each object's box and its id tag on top, in the OpenCV style of the paper.

    marked = annotate(view.rgb, boxes, ["chair1", "table2"], highlight={"chair1"})

Tags are filled rectangles in the box's colour with the id in black or white, whichever
contrasts more. A tag sits above its box's top-left corner when there is room; it is kept
inside the image and, when it would cover a tag already placed, moved to the next free place
(inside the box, below it, right-aligned, then stepped up or down), with a thin leader line
back to its box when it ended up away from it. Colours are fixed per id (a hash), so an object
has the same colour in every view.
"""

from __future__ import annotations

import zlib

import cv2
import numpy as np

FONT = cv2.FONT_HERSHEY_SIMPLEX

# Saturated colours that stay distinct on indoor scenes (RGB).
PALETTE = np.array([
    (230, 25, 75), (60, 180, 75), (255, 225, 25), (0, 130, 200), (245, 130, 48), (145, 30, 180),
    (70, 240, 240), (240, 50, 230), (210, 245, 60), (250, 190, 212), (0, 128, 128), (220, 190, 255),
    (170, 110, 40), (255, 250, 200), (128, 0, 0), (170, 255, 195), (128, 128, 0), (0, 0, 128),
], np.uint8)


def id_color(oid: str) -> tuple[int, int, int]:
    """The fixed RGB colour of an id."""
    return tuple(int(c) for c in PALETTE[zlib.crc32(oid.encode()) % len(PALETTE)])


def text_color(fill) -> tuple[int, int, int]:
    """Black or white, whichever contrasts more with ``fill`` (RGB), by relative luminance."""
    r, g, b = (np.asarray(fill, float) / 255.0) ** 2.2
    return (0, 0, 0) if 0.2126 * r + 0.7152 * g + 0.0722 * b > 0.18 else (255, 255, 255)


def annotate(rgb: np.ndarray, boxes, ids, highlight=None, font_scale: float | None = None,
             color=None) -> np.ndarray:
    """A copy of ``rgb`` (H, W, 3) uint8 with boxes (n, 4) [x1, y1, x2, y2] and their id tags.

    ``highlight``: ids drawn with thicker lines and larger tags (e.g. the current candidates).
    ``font_scale`` defaults to one that reads well at the image's size; ``color`` (RGB) draws
    every box in one colour (the paper's red) instead of a colour per id.
    """
    out = np.ascontiguousarray(rgb, dtype=np.uint8).copy()
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    ids = [str(i) for i in ids]
    if len(ids) != len(boxes):
        raise ValueError("annotate needs one id per box")
    if not len(ids):
        return out
    h, w = out.shape[:2]
    hl = set(highlight or ())
    scale = font_scale or default_font_scale(h, w)
    base_thick = max(1, round(min(h, w) / 480))
    colors = [tuple(int(c) for c in color) if color is not None else id_color(i) for i in ids]
    clipped = np.clip(boxes, 0, [w - 1, h - 1, w - 1, h - 1]).round().astype(int)
    tags, order = layout_tags(boxes, ids, (h, w), hl, scale)
    for k in order[::-1]:  # boxes under their tags; highlighted boxes drawn last, on top
        x1, y1, x2, y2 = clipped[k]
        t = base_thick * (2 if ids[k] in hl else 1)
        cv2.rectangle(out, (x1, y1), (x2, y2), colors[k], t, cv2.LINE_8)
    for k in order:
        s, thick = _font(scale, ids[k] in hl)
        base = cv2.getTextSize(ids[k], FONT, s, thick)[1]
        tx1, ty1, tx2, ty2 = tags[k].astype(int)
        bx1, by1 = clipped[k, :2]
        if abs(ty2 - by1) > ty2 - ty1 or abs(tx1 - bx1) > tx2 - tx1:  # moved away: point back to the box
            cv2.line(out, ((tx1 + tx2) // 2, (ty1 + ty2) // 2), (int(bx1), int(by1)), colors[k], 1, cv2.LINE_AA)
        cv2.rectangle(out, (tx1, ty1), (tx2, ty2), colors[k], -1)
        cv2.putText(out, ids[k], (tx1 + 3, ty2 - base - 2), FONT, s, text_color(colors[k]), thick, cv2.LINE_AA)
    return out


def default_font_scale(h: int, w: int) -> float:
    """An OpenCV font scale whose text reads well on an image of h x w pixels."""
    return max(0.35, 0.45 * min(h, w) / 480)


def _font(scale: float, highlighted: bool) -> tuple[float, int]:
    s = scale * (1.25 if highlighted else 1.0)
    return s, max(1, round(s * 2.2))


def layout_tags(boxes, ids, shape: tuple[int, int], highlight=(), font_scale: float | None = None):
    """Tag rectangles (n, 4) [x1, y1, x2, y2] inside an image of ``shape`` (H, W), one per box,
    and the order they were placed in (highlighted first, then top to bottom, left to right)."""
    h, w = shape
    boxes = np.clip(np.asarray(boxes, float).reshape(-1, 4), 0, [w - 1, h - 1, w - 1, h - 1]).round()
    scale = font_scale or default_font_scale(h, w)
    hl = set(highlight or ())
    order = sorted(range(len(ids)), key=lambda k: (ids[k] not in hl, boxes[k, 1], boxes[k, 0], ids[k]))
    tags = np.zeros((len(ids), 4), float)
    placed = np.zeros((0, 4), float)
    for k in order:
        s, thick = _font(scale, ids[k] in hl)
        (tw, th), base = cv2.getTextSize(ids[k], FONT, s, thick)
        tags[k] = _place(boxes[k], tw + 6, th + base + 4, w, h, placed)
        placed = np.vstack([placed, tags[k]])
    return tags, order


def _place(box, tw: int, th: int, w: int, h: int, placed: np.ndarray) -> np.ndarray:
    """Tag rectangle [x1, y1, x2, y2] for a box: the first candidate inside the image that covers
    no placed tag, else the one covering the least."""
    x1, y1, x2, y2 = (float(v) for v in box)
    cands = [(x1, y1 - th), (x1, y1), (x1, y2), (x2 - tw, y1 - th), (x2 - tw, y1), (x1, y2 - th)]
    for step in range(1, 9):  # then step up, down and sideways from the preferred spot
        cands += [(x1, y1 - th - step * th / 2), (x1, y1 + step * th / 2), (x1 + step * tw / 3, y1 - th),
                  (x1 - step * tw / 3, y1 - th), (x1 + step * tw / 3, y1), (x1 - step * tw / 3, y1)]
    c = np.array(cands, float)
    c[:, 0] = np.clip(c[:, 0], 0, max(w - tw, 0))
    c[:, 1] = np.clip(c[:, 1], 0, max(h - th, 0))
    rects = np.c_[c, c[:, 0] + tw, c[:, 1] + th]
    if not len(placed):
        return rects[0]
    ix = np.clip(np.minimum(rects[:, None, 2], placed[None, :, 2]) - np.maximum(rects[:, None, 0], placed[None, :, 0]), 0, None)
    iy = np.clip(np.minimum(rects[:, None, 3], placed[None, :, 3]) - np.maximum(rects[:, None, 1], placed[None, :, 1]), 0, None)
    cover = (ix * iy).sum(axis=1)
    free = np.flatnonzero(cover == 0)
    return rects[free[0]] if len(free) else rects[int(np.argmin(cover))]
