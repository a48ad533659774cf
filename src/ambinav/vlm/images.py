"""Images as Chat Completions ``image_url`` parts: base64 data URLs with a detail level.

    part = image_part(rgb, detail="high")       # {"type": "image_url", "image_url": {...}}
    data_url_size(part["image_url"]["url"])     # (width, height) read from the header
    crop_box(boxes, (480, 640), margin=0.25)    # [x1, y1, x2, y2] around some boxes

The ``image_url`` object carries ``url`` and ``detail`` only (what servers accept); the pixel
size needed for token accounting is read back from the encoded header.
"""

from __future__ import annotations

import base64
import io

import cv2
import numpy as np

from ambinav.errors import InputError

FORMATS = {"jpeg": ".jpg", "png": ".png"}


def encode(rgb: np.ndarray, fmt: str = "jpeg", quality: int = 90) -> bytes:
    """Encode an (H, W, 3) uint8 RGB image as JPEG or PNG bytes."""
    if fmt not in FORMATS:
        raise InputError(f"unknown image format {fmt!r}; choose jpeg or png.")
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise InputError(f"expected an (H, W, 3) uint8 image, got shape {rgb.shape} {rgb.dtype}.")
    params = [cv2.IMWRITE_JPEG_QUALITY, int(quality)] if fmt == "jpeg" else [cv2.IMWRITE_PNG_COMPRESSION, 3]
    ok, buf = cv2.imencode(FORMATS[fmt], cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), params)
    if not ok:
        raise InputError("the image could not be encoded.")
    return buf.tobytes()


def data_url(rgb: np.ndarray, fmt: str = "jpeg", quality: int = 90) -> str:
    mime = "image/jpeg" if fmt == "jpeg" else "image/png"
    return f"data:{mime};base64," + base64.b64encode(encode(rgb, fmt, quality)).decode("ascii")


def image_part(rgb: np.ndarray, detail: str = "high", fmt: str = "jpeg") -> dict:
    """One ``image_url`` content part for an (H, W, 3) RGB image."""
    if detail not in ("low", "high", "auto"):
        raise InputError(f"unknown image detail {detail!r}; choose low, high or auto.")
    return {"type": "image_url", "image_url": {"url": data_url(rgb, fmt), "detail": detail}}


def decode_data_url(url: str) -> bytes:
    head, sep, body = url.partition(",")
    if not sep or not head.startswith("data:image/") or ";base64" not in head:
        raise InputError("not a base64 image data URL.")
    return base64.b64decode(body)


def data_url_size(url: str) -> tuple[int, int]:
    """(width, height) of a base64 PNG/JPEG data URL, from its header only."""
    from PIL import Image

    with Image.open(io.BytesIO(decode_data_url(url))) as im:
        return im.size


def crop_box(boxes: np.ndarray, shape: tuple[int, int], margin: float = 0.25,
             min_pad: int = 16) -> list[int]:
    """Integer ``[x1, y1, x2, y2]`` around the union of ``boxes`` (n, 4) pixels, grown by
    ``margin`` of its size (at least ``min_pad`` px) on each side and clipped to ``shape`` (H, W)."""
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 4)
    x1, y1 = boxes[:, 0].min(), boxes[:, 1].min()
    x2, y2 = boxes[:, 2].max(), boxes[:, 3].max()
    px = max(min_pad, margin * (x2 - x1))
    py = max(min_pad, margin * (y2 - y1))
    H, W = shape
    out = [int(max(0, np.floor(x1 - px))), int(max(0, np.floor(y1 - py))),
           int(min(W, np.ceil(x2 + px))), int(min(H, np.ceil(y2 + py)))]
    if out[2] <= out[0] or out[3] <= out[1]:
        return [0, 0, W, H]
    return out


def fit_low_detail(crop_wh: tuple[int, int], boxes_wh: np.ndarray, min_side: float = 28.0,
                   limit: int = 512) -> float | None:
    """Scale (<= 1) that makes a crop fit in ``limit`` px (low detail sees 512x512) while every
    marked box keeps a short side of at least ``min_side`` px; None when no such scale exists."""
    w, h = crop_wh
    s = min(1.0, limit / max(w, h))
    sides = np.asarray(boxes_wh, dtype=float).reshape(-1, 2).min(axis=1) if len(boxes_wh) else np.array([1e9])
    return s if sides.min() * s >= min_side or s == 1.0 else None
