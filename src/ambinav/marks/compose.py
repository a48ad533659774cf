"""One image out of the ω views, for VLMs that take a single image (the paper's alternative).

    big = grid(marked, size=(1344, 672))             # 4 x 2 cells, view numbers 1..8
    long = strip(marked, height=240, number_height=28)

Each cell is the view scaled to fit (aspect kept, letterboxed) with its number in a tag at the
top-left corner; ``number_height`` is the number's height in pixels of the output.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ambinav.marks.draw import FONT

BACKGROUND = (24, 24, 24)


def grid(images: list[np.ndarray], cols: int | None = None, size: tuple[int, int] | None = None,
         cell: tuple[int, int] | None = None, numbers: bool = True, start: int = 1,
         number_height: int | None = None, pad: int = 4) -> np.ndarray:
    """Images (each (H, W, 3) uint8) in a grid, row by row: output (H', W', 3) uint8.

    ``cols`` defaults to ceil(sqrt(n)); give the whole ``size`` (width, height) or one ``cell``
    (width, height); by default cells are the first image's size.
    """
    n = len(images)
    if n == 0:
        raise ValueError("grid needs at least one image")
    cols = cols or math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    if cell is None:
        if size is None:
            cell = (images[0].shape[1], images[0].shape[0])
        else:
            cell = ((size[0] - pad * (cols + 1)) // cols, (size[1] - pad * (rows + 1)) // rows)
    cw, ch = cell
    if cw < 8 or ch < 8:
        raise ValueError(f"cells of {cw}x{ch} pixels are too small")
    W = size[0] if size else cols * cw + pad * (cols + 1)
    H = size[1] if size else rows * ch + pad * (rows + 1)
    out = np.full((H, W, 3), BACKGROUND, np.uint8)
    for i, img in enumerate(images):
        r, c = divmod(i, cols)
        x0, y0 = pad + c * (cw + pad), pad + r * (ch + pad)
        out[y0:y0 + ch, x0:x0 + cw] = _cell(img, cw, ch, str(start + i) if numbers else None, number_height)
    return out


def strip(images: list[np.ndarray], height: int | None = None, size: tuple[int, int] | None = None,
          numbers: bool = True, start: int = 1, number_height: int | None = None,
          vertical: bool = False, pad: int = 4) -> np.ndarray:
    """Images side by side (or stacked with ``vertical``): one row or column of cells.

    Give the cell ``height`` (width follows the first image's aspect) or the whole ``size``.
    """
    n = len(images)
    if n == 0:
        raise ValueError("strip needs at least one image")
    h0, w0 = images[0].shape[:2]
    cols, rows = (1, n) if vertical else (n, 1)
    if size is not None:
        return grid(images, cols=cols, size=size, numbers=numbers, start=start,
                    number_height=number_height, pad=pad)
    ch = height or h0
    cw = max(8, round(ch * w0 / h0))
    return grid(images, cols=cols, cell=(cw, ch), numbers=numbers, start=start,
                number_height=number_height, pad=pad)


def _cell(img: np.ndarray, cw: int, ch: int, label: str | None, number_height: int | None) -> np.ndarray:
    """The image scaled to fit cw x ch, letterboxed, with ``label`` in a tag at the top-left."""
    h, w = img.shape[:2]
    s = min(cw / w, ch / h)
    nw, nh = max(1, round(w * s)), max(1, round(h * s))
    interp = cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR
    scaled = cv2.resize(np.ascontiguousarray(img[..., :3], np.uint8), (nw, nh), interpolation=interp)
    out = np.full((ch, cw, 3), BACKGROUND, np.uint8)
    oy, ox = (ch - nh) // 2, (cw - nw) // 2
    out[oy:oy + nh, ox:ox + nw] = scaled
    if label is not None:
        th = number_height or max(12, round(ch / 12))
        thick = max(1, round(th / 12))
        scale = cv2.getFontScaleFromHeight(FONT, th, thick)
        (tw, t_h), base = cv2.getTextSize(label, FONT, scale, thick)
        x1, y1 = ox, oy
        cv2.rectangle(out, (x1, y1), (x1 + tw + 2 * thick + 6, y1 + t_h + base + 6), (255, 255, 255), -1)
        cv2.putText(out, label, (x1 + thick + 3, y1 + t_h + 3), FONT, scale, (0, 0, 0), thick, cv2.LINE_AA)
    return out
