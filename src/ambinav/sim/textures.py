"""Procedural textures (PNG bytes) for floors, ceilings, whiteboard writing, screens and the
view out of a window. Deterministic: the same name gives the same image.

    png = TEXTURES["wood"]()      # bytes of a PNG
"""

from __future__ import annotations

from collections.abc import Callable

import cv2
import numpy as np


def _png(img_rgb: np.ndarray) -> bytes:
    ok, buf = cv2.imencode(".png", cv2.cvtColor(img_rgb.astype(np.uint8), cv2.COLOR_RGB2BGR))
    assert ok
    return buf.tobytes()


def _noise(rng: np.random.Generator, h: int, w: int, scale: int) -> np.ndarray:
    """Smooth value noise in [0, 1], (h, w)."""
    small = rng.random((h // scale + 2, w // scale + 2)).astype(np.float32)
    return cv2.resize(small, (w, h), interpolation=cv2.INTER_CUBIC).clip(0, 1)


def wood() -> bytes:
    """Plank floor, 500x500 texels = 2 m x 2 m (planks 0.2 m wide)."""
    rng = np.random.default_rng(1)
    h = w = 500
    img = np.zeros((h, w, 3), np.float32)
    ph = h // 10
    for k in range(10):
        base = np.array([176, 132, 88]) * rng.uniform(0.85, 1.08)
        off = rng.integers(0, w)
        y0 = k * ph
        # grain: thin streaks along the plank (vary across rows, stretched along columns)
        streaks = cv2.resize(rng.random((ph, 6)).astype(np.float32), (w, ph), interpolation=cv2.INTER_LINEAR)
        band = (0.94 + 0.10 * streaks + 0.04 * (_noise(rng, ph, w, 16) - 0.5))[..., None] * base
        xs = np.arange(w)
        seam = (xs + off) % (w // 2) < 2  # plank ends
        band[:, seam] *= 0.8
        band[:1] *= 0.8
        img[y0:y0 + ph] = band
    return _png(img.clip(0, 255))


def carpet() -> bytes:
    rng = np.random.default_rng(2)
    n = rng.random((256, 256, 1)).astype(np.float32) * 0.25 + _noise(rng, 256, 256, 16)[..., None] * 0.15
    return _png((np.array([88, 96, 112]) * (0.85 + n)).clip(0, 255))


def tile() -> bytes:
    rng = np.random.default_rng(3)
    img = np.ones((256, 256, 3), np.float32) * np.array([214, 212, 205])
    img *= (0.95 + 0.08 * _noise(rng, 256, 256, 32))[..., None]
    img[::128] = img[:, ::128] = (150, 148, 142)
    img[1::128] = img[:, 1::128] = (160, 158, 152)
    return _png(img.clip(0, 255))


def ceiling() -> bytes:
    """Acoustic ceiling tiles, 256x256 texels = 1.2 m x 1.2 m (two tiles)."""
    rng = np.random.default_rng(4)
    img = np.ones((256, 256, 3), np.float32) * 236
    img *= (0.96 + 0.05 * rng.random((256, 256)))[..., None]
    img[::128] = img[:, ::128] = 170
    img[1::128] = img[:, 1::128] = 180
    return _png(img.clip(0, 255))


def wall() -> bytes:
    rng = np.random.default_rng(5)
    n = 0.97 + 0.03 * _noise(rng, 256, 256, 8) + 0.015 * rng.random((256, 256))
    return _png((255 * n[..., None] * np.ones(3)).clip(0, 255))


def _board(seed: int) -> bytes:
    """Whiteboard writing: marker text, boxes, arrows, a chart; white where nothing is drawn."""
    rng = np.random.default_rng(10 + seed)
    h, w = 512, 768
    img = np.full((h, w, 3), 247, np.uint8)
    inks = [(20, 40, 160), (30, 30, 30), (180, 30, 30), (20, 120, 50)]
    words = ["Q3 roadmap", "TODO:", "- fix map", "- test nav", "Sprint 12", "ideas", "deadline Fri",
             "x = v t", "meeting 2pm", "goals", "demo!", "API v2", "review", "budget"]
    y = 60
    for _ in range(int(rng.integers(3, 7))):
        ink = inks[int(rng.integers(len(inks)))]
        x = int(rng.integers(30, 200))
        cv2.putText(img, words[int(rng.integers(len(words)))], (x, y), cv2.FONT_HERSHEY_SCRIPT_SIMPLEX,
                    float(rng.uniform(1.3, 2.0)), ink, 3, cv2.LINE_AA)
        y += int(rng.integers(60, 90))
        if y > h - 40:
            break
    if seed % 3 != 1:  # a boxed diagram with arrows
        x0, y0 = int(rng.integers(430, 520)), int(rng.integers(40, 120))
        cv2.rectangle(img, (x0, y0), (x0 + 150, y0 + 70), inks[0], 3)
        cv2.rectangle(img, (x0, y0 + 200), (x0 + 150, y0 + 270), inks[2], 3)
        cv2.arrowedLine(img, (x0 + 75, y0 + 72), (x0 + 75, y0 + 196), inks[1], 3, tipLength=0.1)
    else:  # a bar chart
        base = 440
        cv2.line(img, (470, base), (730, base), inks[1], 3)
        cv2.line(img, (470, base), (470, 200), inks[1], 3)
        for k in range(5):
            top = base - int(rng.integers(40, 220))
            cv2.rectangle(img, (490 + 45 * k, top), (520 + 45 * k, base), inks[(k % 2) * 2], 3)
    return _png(cv2.cvtColor(img, cv2.COLOR_BGR2RGB))


def screen() -> bytes:
    """A desktop: blue wallpaper, a window with text lines, a taskbar."""
    h, w = 256, 448
    yy = np.linspace(0, 1, h)[:, None, None]
    img = (np.array([30, 80, 170]) * (1 - yy) + np.array([90, 160, 220]) * yy) * np.ones((1, w, 1))
    img = img.astype(np.uint8).copy()
    cv2.rectangle(img, (60, 40), (300, 190), (245, 245, 245), -1)
    cv2.rectangle(img, (60, 40), (300, 58), (60, 60, 70), -1)
    for k in range(6):
        cv2.line(img, (75, 75 + 18 * k), (75 + (180 if k % 2 else 220), 75 + 18 * k), (90, 90, 100), 3)
    cv2.rectangle(img, (0, h - 18), (w, h), (25, 25, 30), -1)
    return _png(img)


def tvscreen() -> bytes:
    """A presentation slide on a TV."""
    h, w = 256, 448
    img = np.full((h, w, 3), 235, np.uint8)
    cv2.rectangle(img, (0, 0), (w, 50), (20, 60, 130), -1)
    cv2.putText(img, "Welcome", (20, 36), cv2.FONT_HERSHEY_SIMPLEX, 1.1, (255, 255, 255), 2, cv2.LINE_AA)
    for k in range(4):
        cv2.circle(img, (40, 90 + 38 * k), 6, (20, 60, 130), -1)
        cv2.line(img, (60, 90 + 38 * k), (60 + 200 - 25 * k, 90 + 38 * k), (60, 60, 60), 4)
    cv2.rectangle(img, (300, 80), (420, 220), (200, 120, 40), -1)
    return _png(img)


def outside() -> bytes:
    """The view out of a window: sky, clouds, trees and a lawn."""
    rng = np.random.default_rng(6)
    h, w = 256, 256
    yy = np.linspace(0, 1, h)[:, None, None]
    img = (np.array([120, 170, 230]) * (1 - yy) + np.array([200, 225, 245]) * yy) * np.ones((1, w, 1))
    cloud = _noise(rng, h, w, 32)
    img = img + (np.clip(cloud - 0.6, 0, 1) * 400)[..., None] * (yy < 0.5)
    img = img.clip(0, 255).astype(np.uint8).copy()
    horizon = int(0.62 * h)
    for _ in range(9):
        cx, r = int(rng.integers(0, w)), int(rng.integers(22, 45))
        col = tuple(int(v) for v in np.array([40, 100, 45]) * rng.uniform(0.7, 1.2))
        cv2.circle(img, (cx, horizon - r // 2), r, col, -1)
    img[horizon:] = (np.array([90, 140, 70]) * (0.9 + 0.2 * _noise(rng, h - horizon, w, 16))[..., None]).astype(np.uint8)
    return _png(img)


TEXTURES: dict[str, Callable[[], bytes]] = {
    "wood": wood, "carpet": carpet, "tile": tile, "ceiling": ceiling, "wall": wall,
    "board0": lambda: _board(0), "board1": lambda: _board(1), "board2": lambda: _board(2),
    "screen": screen, "tvscreen": tvscreen, "outside": outside,
}
