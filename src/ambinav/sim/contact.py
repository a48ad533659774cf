"""Contact sheets: the ω views of a snapshot point in a numbered grid, for a person to look at.

    sheet = contact_sheet([v.rgb for v in sweep.views], title="meeting-room-1 / p1")
"""

from __future__ import annotations

import math

import cv2
import numpy as np


def contact_sheet(images: list[np.ndarray], title: str = "", thumb_width: int = 320,
                  cols: int | None = None) -> np.ndarray:
    """(H, W, 3) uint8 grid of the images, each numbered in its top-left corner, view 0 first."""
    n = len(images)
    cols = cols or (4 if n == 8 else math.ceil(math.sqrt(n)))
    rows = math.ceil(n / cols)
    h0, w0 = images[0].shape[:2]
    tw = min(thumb_width, w0)
    th = round(h0 * tw / w0)
    bar = 28 if title else 0
    sheet = np.full((bar + rows * (th + 4) + 4, cols * (tw + 4) + 4, 3), 30, np.uint8)
    if title:
        cv2.putText(sheet, title, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (235, 235, 235), 1, cv2.LINE_AA)
    for i, img in enumerate(images):
        r, c = divmod(i, cols)
        y, x = bar + 4 + r * (th + 4), 4 + c * (tw + 4)
        sheet[y:y + th, x:x + tw] = cv2.resize(img, (tw, th), interpolation=cv2.INTER_AREA)
        label = f"{i}  {360 * i // n} deg"
        (lw, lh), _ = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.5, 1)
        cv2.rectangle(sheet, (x, y), (x + lw + 10, y + lh + 10), (0, 0, 0), -1)
        cv2.putText(sheet, label, (x + 5, y + lh + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return sheet
