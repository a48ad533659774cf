"""Box arithmetic shared by the backends: clipping, integer crops, IoU and class-aware NMS.

    keep = nms(xyxy, score, groups=category_index, iou=0.45)
"""

from __future__ import annotations

import cv2
import numpy as np


def clip_xyxy(xyxy: np.ndarray, width: int, height: int) -> np.ndarray:
    """Boxes (n, 4) [x1, y1, x2, y2] clipped to the image, as float32; x2 >= x1 and y2 >= y1 kept."""
    b = np.asarray(xyxy, np.float32).reshape(-1, 4).copy()
    b[:, [0, 2]] = np.clip(b[:, [0, 2]], 0, width)
    b[:, [1, 3]] = np.clip(b[:, [1, 3]], 0, height)
    b[:, 2] = np.maximum(b[:, 2], b[:, 0])
    b[:, 3] = np.maximum(b[:, 3], b[:, 1])
    return b


def crop_slices(box, width: int, height: int) -> tuple[slice, slice] | None:
    """Row and column slices of the pixels a box covers (pixel-corner convention), None if empty."""
    x1, y1, x2, y2 = clip_xyxy(box, width, height)[0]
    c0, r0 = int(np.floor(x1)), int(np.floor(y1))
    c1, r1 = int(np.ceil(x2)), int(np.ceil(y2))
    if c1 <= c0 or r1 <= r0:
        return None
    return slice(r0, r1), slice(c0, c1)


def box_area(xyxy: np.ndarray) -> np.ndarray:
    b = np.asarray(xyxy, np.float32).reshape(-1, 4)
    return np.clip(b[:, 2] - b[:, 0], 0, None) * np.clip(b[:, 3] - b[:, 1], 0, None)


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU matrix (n, m) of boxes a (n, 4) and b (m, 4)."""
    a = np.asarray(a, np.float32).reshape(-1, 4)
    b = np.asarray(b, np.float32).reshape(-1, 4)
    lt = np.maximum(a[:, None, :2], b[None, :, :2])
    rb = np.minimum(a[:, None, 2:], b[None, :, 2:])
    inter = np.prod(np.clip(rb - lt, 0, None), axis=2)
    union = box_area(a)[:, None] + box_area(b)[None, :] - inter
    return np.where(union > 0, inter / np.maximum(union, 1e-12), 0.0)


def masks_to_xyxy(masks: np.ndarray) -> np.ndarray:
    """Tight boxes (n, 4) around boolean masks (n, H, W); an empty mask gives [0, 0, 0, 0]."""
    masks = np.asarray(masks, bool)
    n = len(masks)
    out = np.zeros((n, 4), np.float32)
    if n == 0:
        return out
    rows, cols = masks.any(axis=2), masks.any(axis=1)
    has = rows.any(axis=1)
    h, w = masks.shape[1:]
    out[:, 0] = np.argmax(cols, axis=1)
    out[:, 2] = w - np.argmax(cols[:, ::-1], axis=1)
    out[:, 1] = np.argmax(rows, axis=1)
    out[:, 3] = h - np.argmax(rows[:, ::-1], axis=1)
    out[~has] = 0
    return out


def nms(xyxy: np.ndarray, score: np.ndarray, groups: np.ndarray | None = None,
        iou: float = 0.45) -> np.ndarray:
    """Indices of the boxes kept by non-maximum suppression within each group, best score first."""
    b = np.asarray(xyxy, np.float32).reshape(-1, 4)
    if len(b) == 0:
        return np.zeros(0, np.int64)
    s = np.asarray(score, np.float32).reshape(-1)
    g = np.zeros(len(b), np.int32) if groups is None else np.asarray(groups, np.int32)
    xywh = np.column_stack([b[:, :2], b[:, 2:] - b[:, :2]])
    keep = cv2.dnn.NMSBoxesBatched(xywh.tolist(), s.tolist(), g.tolist(), 0.0, float(iou))
    keep = np.asarray(keep, np.int64).reshape(-1)
    return keep[np.argsort(-s[keep], kind="stable")]
