"""What each object category looks like: a few MuJoCo primitives in the object's own frame.

    parts = object_parts(obj)     # list[Part], x = the object's front, z up, origin on its base

Every builder takes the object's size (sx, sy, sz) and colour and keeps the part count
modest (a cafeteria holds ~150 chairs and must render in well under a second).
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ambinav.sim.scene import COLORS, SceneObject, color_rgb

RGB = tuple[float, float, float]

METAL = (0.62, 0.63, 0.66)
DARK_METAL = (0.20, 0.20, 0.22)
PAGES = (0.93, 0.91, 0.85)
TERRACOTTA = (0.66, 0.33, 0.20)
SOIL = (0.23, 0.15, 0.09)
LEAF = (0.16, 0.45, 0.15)


@dataclass
class Part:
    """One geom. ``size`` follows MJCF (half extents for boxes, radius + half length for
    cylinders); ``fromto`` replaces pos/size[1] for capsules and cylinders; ``euler`` in radians."""

    type: str
    size: tuple[float, ...]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rgb: RGB = (0.5, 0.5, 0.5)
    euler: tuple[float, float, float] | None = None
    fromto: tuple[float, ...] | None = None
    material: str | None = None
    shiny: float = 0.2
    xyaxes: tuple[float, ...] | None = None
    decal: bool = False  # textured plane: rendered and segmented, ignored by the LiDAR


def box(pos, half, rgb, **kw) -> Part:
    return Part("box", tuple(half), tuple(pos), rgb, **kw)


def cyl(pos, radius, half_h, rgb, **kw) -> Part:
    return Part("cylinder", (radius, half_h), tuple(pos), rgb, **kw)


def rod(a, b, radius, rgb, kind="capsule", **kw) -> Part:
    return Part(kind, (radius,), rgb=rgb, fromto=(*a, *b), **kw)


def sphere(pos, radius, rgb, **kw) -> Part:
    return Part("sphere", (radius,), tuple(pos), rgb, **kw)


def ellipsoid(pos, radii, rgb, **kw) -> Part:
    return Part("ellipsoid", tuple(radii), tuple(pos), rgb, **kw)


def decal(pos, half_w, half_h, material, up=(0.0, 0.0, 1.0)) -> Part:
    """A textured rectangle (MJCF plane) facing the object's +x: the image's width runs along
    +y (a viewer's right) and its height along ``up``."""
    return Part("plane", (half_w, half_h, 0.01), tuple(pos), (1, 1, 1),
                xyaxes=(0.0, 1.0, 0.0, *up), material=material, decal=True)


def shade(rgb: RGB, f: float) -> RGB:
    """Darker (f < 1) or lighter (f > 1) version of a colour."""
    if f <= 1:
        return tuple(c * f for c in rgb)  # type: ignore[return-value]
    return tuple(c + (1 - c) * (f - 1) for c in rgb)  # type: ignore[return-value]


def _legs_color(rgb: RGB, color: str) -> RGB:
    return rgb if color in ("wood", "dark wood", "brown", "black") else METAL


# --- seating --------------------------------------------------------------------------------

def chair_office(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    seat_z = 0.51 * sz
    r = 0.45 * min(sx, sy)
    parts = [cyl((0, 0, 0.075), 0.045, 0.012, DARK_METAL)]
    for k in range(5):  # star base with casters
        a = 2 * math.pi * k / 5 + math.pi / 5
        tip = (r * math.cos(a), r * math.sin(a))
        parts.append(rod((0, 0, 0.075), (tip[0], tip[1], 0.06), 0.018, DARK_METAL))
        parts.append(sphere((tip[0], tip[1], 0.03), 0.028, (0.05, 0.05, 0.05)))
    parts += [
        cyl((0, 0, (0.08 + seat_z - 0.05) / 2), 0.024, (seat_z - 0.13) / 2, METAL, shiny=0.8),
        box((0.02, 0, seat_z - 0.02), (0.42 * sx, 0.44 * sy, 0.035), c),
        box((-0.40 * sx, 0, seat_z + 0.10), (0.02, 0.05, 0.09), DARK_METAL),
        box((-0.41 * sx, 0, 0.5 * (seat_z + sz) + 0.06), (0.035, 0.40 * sy, 0.5 * (sz - seat_z) - 0.06), c,
            euler=(0, -0.12, 0)),
    ]
    for side in (-1, 1):  # armrests
        y = side * 0.43 * sy
        parts.append(box((0.0, y, seat_z + 0.10), (0.015, 0.015, 0.10), DARK_METAL))
        parts.append(box((0.04, y, seat_z + 0.205), (0.15, 0.03, 0.015), DARK_METAL))
    return parts


def chair_four_leg(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    seat_z = 0.52 * sz
    legc = _legs_color(shade(c, 0.7), o.color or "")
    hx, hy = 0.42 * sx, 0.42 * sy
    parts = [box((0.02 * sx, 0, seat_z), (0.46 * sx, 0.47 * sy, 0.025), c)]
    for lx in (-hx, hx):
        for ly in (-hy, hy):
            parts.append(box((lx, ly, (seat_z - 0.025) / 2), (0.018, 0.018, (seat_z - 0.025) / 2), legc))
    for ly in (-hy, hy):  # back posts rise from the rear legs
        parts.append(box((-hx, ly, seat_z + (sz - seat_z) / 2), (0.018, 0.018, (sz - seat_z) / 2), legc))
    parts.append(box((-hx, 0, sz - 0.12), (0.02, hy, 0.10), c))
    parts.append(box((-hx, 0, seat_z + 0.12), (0.015, hy, 0.03), c))
    return parts


def chair_high(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    """A bar chair: tall legs, a foot ring and a low back."""
    seat_z = 0.72 * sz
    r = 0.4 * min(sx, sy)
    parts = [cyl((0, 0, seat_z), 0.46 * min(sx, sy), 0.035, c)]
    for k in range(4):
        a = math.pi / 4 + k * math.pi / 2
        parts.append(rod((0.55 * r * math.cos(a), 0.55 * r * math.sin(a), seat_z - 0.04),
                         (r * 1.05 * math.cos(a), r * 1.05 * math.sin(a), 0.01), 0.014, METAL, shiny=0.8))
    fr = 0.82 * r
    for k in range(4):  # foot ring as four bars
        a0, a1 = k * math.pi / 2 + math.pi / 4, (k + 1) * math.pi / 2 + math.pi / 4
        parts.append(rod((fr * math.cos(a0), fr * math.sin(a0), 0.30 * sz),
                         (fr * math.cos(a1), fr * math.sin(a1), 0.30 * sz), 0.01, METAL, shiny=0.8))
    back_h = sz - seat_z - 0.04
    for ly in (-0.3 * sy, 0.3 * sy):
        parts.append(box((-0.40 * sx, ly, seat_z + back_h / 2), (0.012, 0.012, back_h / 2), METAL))
    parts.append(box((-0.42 * sx, 0, sz - 0.07), (0.02, 0.38 * sy, 0.07), c))
    return parts


def sofa(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    seat_h, arm_w = 0.42 * sz / 0.85, min(0.16, 0.12 * sy)
    back_d = 0.2 * sx
    n = 1 if o.style == "armchair" else max(2, round(sy / 0.65))
    parts = [
        box((0, 0, 0.06 + (seat_h - 0.16) / 2), (sx / 2, sy / 2, (seat_h - 0.16) / 2), shade(c, 0.8)),
        box((-sx / 2 + back_d / 2, 0, sz / 2 + 0.03), (back_d / 2, sy / 2, sz / 2 - 0.03), c),
    ]
    for side in (-1, 1):
        parts.append(box((0, side * (sy / 2 - arm_w / 2), 0.06 + (0.62 * sz - 0.06) / 2),
                         (sx / 2, arm_w / 2, (0.62 * sz - 0.06) / 2), c))
        for lx in (-sx / 2 + 0.06, sx / 2 - 0.06):
            parts.append(cyl((lx, side * (sy / 2 - 0.06), 0.03), 0.025, 0.03, (0.15, 0.1, 0.06)))
    inner = sy - 2 * arm_w
    w = inner / n
    cush = shade(c, 1.12)
    for k in range(n):  # seat and back cushions with gaps so they read as cushions
        y = -inner / 2 + w * (k + 0.5)
        parts.append(box((back_d / 2, y, seat_h - 0.06), ((sx - back_d) / 2 - 0.01, w / 2 - 0.012, 0.07), cush))
        parts.append(box((-sx / 2 + back_d + 0.07, y, seat_h + 0.22), (0.07, w / 2 - 0.015, 0.17), cush,
                         euler=(0, -0.15, 0)))
    return parts


# --- tables and storage ---------------------------------------------------------------------

def table(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    t = 0.03
    # white tables have white powder-coated frames: grey legs would outweigh a thin top in view
    legc = shade(c, 0.95) if o.color == "white" else _legs_color(shade(c, 0.75), o.color or "")
    if o.style == "round":
        r = min(sx, sy) / 2
        return [cyl((0, 0, sz - t / 2), r, t / 2, c),
                cyl((0, 0, (sz - t) / 2), 0.04, (sz - t) / 2, legc, shiny=0.6),
                cyl((0, 0, 0.015), 0.28 * r + 0.1, 0.015, legc, shiny=0.6)]
    parts = [box((0, 0, sz - t / 2), (sx / 2, sy / 2, t / 2), c)]
    ix, iy = sx / 2 - 0.07, sy / 2 - 0.07
    for lx in (-ix, ix):
        for ly in (-iy, iy):
            parts.append(box((lx, ly, (sz - t) / 2), (0.025, 0.025, (sz - t) / 2), legc))
    parts.append(box((0, iy, sz - t - 0.04), (ix, 0.012, 0.04), legc))
    parts.append(box((0, -iy, sz - t - 0.04), (ix, 0.012, 0.04), legc))
    return parts


def desk(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    t = 0.03
    side = shade(c, 0.85)
    return [
        box((0, 0, sz - t / 2), (sx / 2, sy / 2, t / 2), c),
        box((0, sy / 2 - 0.02, (sz - t) / 2), (sx / 2 - 0.02, 0.02, (sz - t) / 2), side),
        box((0, -sy / 2 + 0.02, (sz - t) / 2), (sx / 2 - 0.02, 0.02, (sz - t) / 2), side),
        box((-sx / 2 + 0.03, 0, sz - 0.25), (0.012, sy / 2 - 0.04, 0.2), side),  # modesty panel
        box((0.0, -sy / 2 + 0.24, sz - t - 0.28), (sx / 2 - 0.06, 0.2, 0.28), side),  # drawer unit
        box((sx / 2 - 0.055, -sy / 2 + 0.24, sz - t - 0.12), (0.004, 0.17, 0.09), shade(c, 0.7)),
        box((sx / 2 - 0.055, -sy / 2 + 0.24, sz - t - 0.37), (0.004, 0.17, 0.11), shade(c, 0.7)),
    ]


def coffee_table(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    t = 0.035
    parts = [box((0, 0, sz - t / 2), (sx / 2, sy / 2, t / 2), c),
             box((0, 0, 0.12), (sx / 2 - 0.05, sy / 2 - 0.05, 0.012), shade(c, 0.85))]
    for lx in (-sx / 2 + 0.04, sx / 2 - 0.04):
        for ly in (-sy / 2 + 0.04, sy / 2 - 0.04):
            parts.append(box((lx, ly, (sz - t) / 2), (0.025, 0.025, (sz - t) / 2), shade(c, 0.7)))
    return parts


def cabinet(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    parts = [box((0, 0, 0.05), (sx / 2 - 0.02, sy / 2 - 0.02, 0.05), shade(c, 0.4)),
             box((-0.025, 0, 0.05 + (sz - 0.05) / 2), (sx / 2 - 0.025, sy / 2, (sz - 0.05) / 2), c)]
    n = 2 if sy > 0.6 else 1
    w = sy / n
    for k in range(n):  # doors with a gap and a handle each
        y = -sy / 2 + w * (k + 0.5)
        parts.append(box((sx / 2 - 0.04, y, 0.1 + (sz - 0.13) / 2), (0.01, w / 2 - 0.008, (sz - 0.13) / 2),
                         shade(c, 1.06)))
        hy = y + (w / 2 - 0.06) * (1 if k == 0 and n == 2 else -1)
        parts.append(box((sx / 2 - 0.012, hy, 0.6 * sz), (0.012, 0.008, 0.08), METAL, shiny=0.9))
    return parts


def shelf(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    """A bookcase: sides, back, boards, and runs of books of mixed colours and heights."""
    t = 0.02
    parts = [box((-sx / 2 + 0.005, 0, sz / 2), (0.005, sy / 2, sz / 2), shade(c, 0.8))]
    for ly in (-sy / 2 + t / 2, sy / 2 - t / 2):
        parts.append(box((0, ly, sz / 2), (sx / 2, t / 2, sz / 2), c))
    levels = max(2, round(sz / 0.38))
    rng = np.random.default_rng(zlib.crc32(o.id.encode()))
    palette = [COLORS[n] for n in ("red", "blue", "green", "yellow", "navy", "orange", "white", "brown", "black")]
    gap = (sz - 0.06) / levels
    for k in range(levels + 1):
        z = 0.04 + k * gap
        parts.append(box((0, 0, z), (sx / 2, sy / 2 - t, t / 2), c))
        if k == levels:
            break
        y = -sy / 2 + t + float(rng.uniform(0, 0.1))
        for _ in range(int(rng.integers(2, 5))):  # a few runs of books, some gaps between
            w = float(rng.uniform(0.08, 0.22))
            if y + w > sy / 2 - t:
                break
            hb = min(gap - t - 0.02, float(rng.uniform(0.18, 0.28)))
            parts.append(box((-0.01, y + w / 2, z + t / 2 + hb / 2), (sx / 2 - 0.04, w / 2, hb / 2),
                             palette[int(rng.integers(len(palette)))]))
            y += w + float(rng.uniform(0.0, 0.12))
    return parts


def counter(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    top = (0.25, 0.25, 0.27) if o.color in ("white", "wood", "beige", "cream") else (0.85, 0.85, 0.82)
    parts = [box((-0.02, 0, 0.05), (sx / 2 - 0.06, sy / 2 - 0.02, 0.05), (0.08, 0.08, 0.08)),
             box((-0.02, 0, 0.1 + (sz - 0.14) / 2), (sx / 2 - 0.04, sy / 2 - 0.01, (sz - 0.14) / 2), c),
             box((0, 0, sz - 0.02), (sx / 2, sy / 2, 0.02), top, shiny=0.6)]
    n = max(1, round(sy / 0.6))
    w = sy / n
    for k in range(n):
        y = -sy / 2 + w * (k + 0.5)
        parts.append(box((sx / 2 - 0.055, y, 0.1 + (sz - 0.16) / 2), (0.006, w / 2 - 0.01, (sz - 0.16) / 2 - 0.01),
                         shade(c, 0.92)))
    return parts


# --- wall things ----------------------------------------------------------------------------

def whiteboard(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    frame = (0.75, 0.76, 0.78)
    stand = o.style == "stand"
    bz0 = 0.75 if stand else 0.0  # board bottom in the object frame
    bh = sz - bz0 if stand else sz
    bx = 0.0 if stand else -sx / 2 + 0.014
    parts = [box((bx, 0, bz0 + bh / 2), (0.012, sy / 2 - 0.02, bh / 2 - 0.02), (0.97, 0.97, 0.97), shiny=0.5)]
    for side in (-1, 1):
        parts.append(box((bx + 0.004, side * (sy / 2 - 0.01), bz0 + bh / 2), (0.018, 0.012, bh / 2), frame))
        parts.append(box((bx + 0.004, 0, bz0 + bh / 2 + side * (bh / 2 - 0.01)), (0.018, sy / 2, 0.012), frame))
    tray = min(0.04, (sx / 2 - bx - 0.024) / 2) if not stand else 0.035
    parts.append(box((bx + 0.022 + tray, 0, bz0 + 0.02), (tray, 0.3 * sy, 0.008), frame))  # marker tray
    parts.append(box((bx + 0.022 + tray, 0.12 * sy, bz0 + 0.035), (0.008, 0.06, 0.008), COLORS["blue"]))
    if _has_writing(o):
        parts.append(decal((bx + 0.0125, 0, bz0 + bh / 2), sy / 2 - 0.04, bh / 2 - 0.04,
                           f"board{zlib.crc32(o.id.encode()) % 3}"))
    if stand:
        for side in (-1, 1):
            y = side * (sy / 2 - 0.02)
            parts.append(box((0, y, bz0 / 2 + bh / 4), (0.015, 0.015, bz0 / 2 + bh / 4), frame))
            parts.append(box((0, y, 0.04), (sx / 2 - 0.03, 0.02, 0.015), frame))
            for lx in (-sx / 2 + 0.04, sx / 2 - 0.04):
                parts.append(sphere((lx, y, 0.025), 0.025, (0.1, 0.1, 0.1)))
    return parts


def _has_writing(o: SceneObject) -> bool:
    flag = (o.model_extra or {}).get("writing")
    return bool(flag) if flag is not None else zlib.crc32(o.id.encode()) % 4 != 0


def window(sx, sy, sz, c: RGB, o: SceneObject, wall_t: float = 0.15) -> list[Part]:
    """A window in a wall opening. The object frame's x = 0 is the wall's room-side surface;
    the frame, glass and sill stay inside the box [-sx/2, sx/2] (the wall's reveal beyond it
    belongs to the wall)."""
    f = 0.05
    back, front = -sx / 2, min(sx / 2, 0.02)
    d, xc = front - back, (front + back) / 2
    parts = []
    for side in (-1, 1):
        parts.append(box((xc, side * (sy / 2 - f / 2), sz / 2), (d / 2, f / 2, sz / 2), c))
        parts.append(box((xc, 0, sz / 2 + side * (sz / 2 - f / 2)), (d / 2, sy / 2, f / 2), c))
    parts.append(box((back + 0.03, 0, sz / 2), (0.025, 0.02, sz / 2 - f), c))  # mullion
    parts.append(box((sx / 4, 0, f / 2), (sx / 4, sy / 2, f / 2), c))  # sill
    parts.append(decal((back + 0.004, 0, sz / 2), sy / 2 - f, sz / 2 - f, "outside"))
    return parts


def door(sx, sy, sz, c: RGB, o: SceneObject, wall_t: float = 0.15) -> list[Part]:
    """A closed door in a wall opening with its casing; all inside the box [-sx/2, sx/2]."""
    casing = (0.93, 0.93, 0.9) if o.color not in ("white", "cream") else (0.55, 0.45, 0.35)
    cw = 0.06  # casing width
    panel_x = -sx / 2 + 0.022
    parts = [box((panel_x, 0, (sz - cw) / 2), (0.02, sy / 2 - cw, (sz - cw) / 2), c)]
    for side in (-1, 1):
        parts.append(box((0.0, side * (sy / 2 - cw / 2), sz / 2), (sx / 2, cw / 2, sz / 2), casing))
    parts.append(box((0.0, 0, sz - cw / 2), (sx / 2, sy / 2, cw / 2), casing))
    hy = sy / 2 - cw - 0.08
    knob = min(0.05, sx / 2 - panel_x - 0.02)
    parts.append(cyl((panel_x + 0.02 + knob / 2, hy, 1.0), 0.022, knob / 2, METAL, euler=(0, math.pi / 2, 0),
                     shiny=0.9))
    parts.append(box((panel_x + 0.02 + knob - 0.006, hy - 0.05, 1.0), (0.006, 0.06, 0.01), METAL, shiny=0.9))
    for z in (0.3 * sz, 0.72 * sz):  # recessed panels
        parts.append(box((panel_x + 0.021, 0, z), (0.002, sy / 2 - cw - 0.1, 0.17 * sz), shade(c, 0.9)))
    return parts


def tv(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    stand = o.style == "stand"
    sh = min(sz, 0.6 * sy) if stand else sz
    z0 = sz - sh
    bx = 0.0 if stand else -sx / 2 + 0.03
    parts = [box((bx, 0, z0 + sh / 2), (0.03, sy / 2, sh / 2), (0.04, 0.04, 0.045), shiny=0.7),
             decal((bx + 0.031, 0, z0 + sh / 2), sy / 2 - 0.02, sh / 2 - 0.02, "tvscreen")]
    if stand:
        parts += [box((0, 0, z0 / 2), (0.03, 0.05, z0 / 2), DARK_METAL),
                  box((0, 0, 0.015), (sx / 2 - 0.02, 0.35 * sy, 0.015), DARK_METAL)]
    return parts


# --- small things ---------------------------------------------------------------------------

def monitor(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    sh = 0.66 * sz
    return [box((0, 0, 0.008), (0.09, 0.12, 0.008), c),
            box((-0.02, 0, 0.2 * sz), (0.012, 0.03, 0.2 * sz), c),
            box((0, 0, sz - sh / 2), (0.018, sy / 2, sh / 2), c, shiny=0.5),
            decal((0.0185, 0, sz - sh / 2), sy / 2 - 0.012, sh / 2 - 0.012, "screen")]


def laptop(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    base_t = 0.012
    lid = sz - base_t
    tilt = 0.3  # lid leans back from vertical
    # the lid hinges at the back edge of the base and leans back by `tilt`
    hx = -sx / 2 + math.sin(tilt) * lid + 0.006
    cx, cz = hx - math.sin(tilt) * lid / 2, base_t + math.cos(tilt) * lid / 2
    return [box(((hx + sx / 2) / 2, 0, base_t / 2), ((sx / 2 - hx) / 2, sy / 2, base_t / 2), c, shiny=0.6),
            box(((hx + sx / 2) / 2 + 0.01, 0, base_t + 0.0005), ((sx / 2 - hx) / 2 - 0.03, sy / 2 - 0.03, 0.001),
                (0.1, 0.1, 0.1)),
            box((cx, 0, cz), (0.005, sy / 2, lid / 2), c, euler=(0, -tilt, 0), shiny=0.6),
            decal((cx + 0.0055 * math.cos(tilt), 0, cz + 0.0055 * math.sin(tilt)), sy / 2 - 0.015, lid / 2 - 0.015,
                  "screen", up=(-math.sin(tilt), 0.0, math.cos(tilt)))]


def keyboard(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    return [box((0, 0, sz / 2), (sx / 2, sy / 2, sz / 2), c),
            box((0, 0, sz), (sx / 2 - 0.01, sy / 2 - 0.01, 0.002), shade(c, 0.6 if c[0] > 0.5 else 2.2))]


def cup(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    r = min(sx, sy) / 2
    return [cyl((0, 0, sz / 2), r, sz / 2, c, shiny=0.5),
            cyl((0, 0, sz - 0.002), r - 0.005, 0.002, (0.25, 0.14, 0.07)),
            cyl((0, 0, 0.55 * sz), r + 0.003, 0.22 * sz, shade(c, 0.8))]  # sleeve


def mug(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    r = min(sx - 0.025, sy) / 2
    cx = 0.0125
    hx = cx - r - 0.018
    return [cyl((cx, 0, sz / 2), r, sz / 2, c, shiny=0.6),
            cyl((cx, 0, sz - 0.002), r - 0.006, 0.002, (0.2, 0.11, 0.05)),
            rod((cx - r, 0, 0.8 * sz), (hx, 0, 0.75 * sz), 0.007, c),
            rod((hx, 0, 0.75 * sz), (hx, 0, 0.3 * sz), 0.007, c),
            rod((hx, 0, 0.3 * sz), (cx - r, 0, 0.25 * sz), 0.007, c)]


def bottle(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    r = min(sx, sy) / 2
    body = 0.62 * sz
    return [cyl((0, 0, body / 2), r, body / 2, c, shiny=0.8),
            ellipsoid((0, 0, body), (r, r, 0.12 * sz), c, shiny=0.8),
            cyl((0, 0, body + 0.16 * sz), 0.35 * r, 0.1 * sz, c, shiny=0.8),
            cyl((0, 0, sz - 0.04 * sz), 0.4 * r, 0.04 * sz, (0.95, 0.95, 0.95)),
            cyl((0, 0, 0.45 * body), r + 0.002, 0.2 * body, (0.95, 0.95, 0.92))]  # label


def book(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    return [box((0, 0, sz / 2), (sx / 2, sy / 2, sz / 2), c),
            box((0.006, 0, sz / 2), (sx / 2 - 0.003, sy / 2 - 0.006, sz / 2 - 0.005), PAGES)]


def backpack(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    body_h = 0.82 * sz
    return [box((0, 0, body_h / 2), (sx / 2 - 0.03, sy / 2, body_h / 2), c),
            ellipsoid((0, 0, body_h), (sx / 2 - 0.03, sy / 2, 0.12 * sz), c),
            box((sx / 2 - 0.04, 0, 0.3 * sz), (0.04, 0.4 * sy, 0.18 * sz), shade(c, 0.8)),
            box((sx / 2 - 0.0, 0, 0.35 * sz), (0.004, 0.35 * sy, 0.004), (0.1, 0.1, 0.1)),
            rod((-0.02, -0.05, sz - 0.02), (-0.02, 0.05, sz - 0.02), 0.01, shade(c, 0.6)),
            box((-sx / 2 + 0.02, 0.3 * sy, 0.5 * sz), (0.012, 0.025, 0.36 * sz), shade(c, 0.55)),
            box((-sx / 2 + 0.02, -0.3 * sy, 0.5 * sz), (0.012, 0.025, 0.36 * sz), shade(c, 0.55))]


def potted_plant(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    r = min(sx, sy) / 2
    pot_h = 0.3 * sz
    leaf = c if o.color and o.color != "green" else LEAF
    s = zlib.crc32(o.id.encode())
    parts = [cyl((0, 0, pot_h / 2), 0.62 * r, pot_h / 2, TERRACOTTA),
             cyl((0, 0, pot_h - 0.01), 0.66 * r, 0.015, shade(TERRACOTTA, 0.9)),
             cyl((0, 0, pot_h - 0.005), 0.58 * r, 0.006, SOIL),
             rod((0, 0, pot_h), (0, 0, 0.7 * sz), 0.012 + 0.01 * r, (0.3, 0.2, 0.1))]
    for k in range(5):  # foliage clumps around the top
        a = 2 * math.pi * k / 5 + (s % 7) * 0.3
        rr = 0.5 * r if k else 0.0
        z = (0.62 + 0.1 * ((s >> k) % 3)) * sz if k else 0.8 * sz
        parts.append(ellipsoid((rr * math.cos(a), rr * math.sin(a), min(z, sz - 0.45 * r)),
                               (0.5 * r, 0.5 * r, 0.42 * r), shade(leaf, 0.8 + 0.1 * (k % 3))))
    return parts


def trash_can(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    r = min(sx, sy) / 2
    return [cyl((0, 0, sz / 2), 0.9 * r, sz / 2 - 0.015, c, shiny=0.4),
            cyl((0, 0, sz - 0.015), r, 0.015, shade(c, 0.7)),
            cyl((0, 0, sz + 0.0005), 0.82 * r, 0.001, (0.05, 0.05, 0.05)),
            cyl((0, 0, 0.02), 0.93 * r, 0.02, shade(c, 0.7))]


def umbrella(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    """A closed umbrella standing on its tip: a folded canopy, a shaft and a J handle."""
    r = min(sx, sy) / 2
    parts = [rod((0, 0, 0.0), (0, 0, sz - 0.12), 0.008, DARK_METAL)]
    for k, (z0, z1, rad) in enumerate([(0.10, 0.35, 0.035), (0.30, 0.55, 0.05), (0.5, 0.7, 0.06),
                                        (0.65, 0.78, 0.045)]):
        parts.append(cyl((0, 0, (z0 + z1) / 2 * sz), min(rad, 0.3 * r + 0.02) * (1.0 + 0.05 * k),
                         (z1 - z0) / 2 * sz, c, shiny=0.4))
    parts.append(box((0, 0, 0.52 * sz), (0.02, 0.004, 0.03), shade(c, 0.6)))  # strap
    top = sz - 0.12
    parts += [rod((0, 0, top), (0, 0, sz - 0.04), 0.012, (0.12, 0.08, 0.05)),
              rod((0, 0, sz - 0.04), (0.07, 0, sz - 0.04), 0.012, (0.12, 0.08, 0.05)),
              rod((0.07, 0, sz - 0.04), (0.08, 0, sz - 0.1), 0.012, (0.12, 0.08, 0.05))]
    return parts


def lamp(sx, sy, sz, c: RGB, o: SceneObject) -> list[Part]:
    r = min(sx, sy) / 2
    return [cyl((0, 0, 0.012), 0.5 * r, 0.012, c),
            rod((0, 0, 0.02), (0, 0, 0.7 * sz), 0.008, METAL),
            cyl((0, 0, 0.82 * sz), 0.8 * r, 0.15 * sz, c)]


def chair(sx, sy, sz, c, o):
    return {"office": chair_office, "four-leg": chair_four_leg, "high": chair_high}[o.style](sx, sy, sz, c, o)


BUILDERS: dict[str, Callable[..., list[Part]]] = {
    "chair": chair, "table": table, "desk": desk, "sofa": sofa, "coffee table": coffee_table,
    "cabinet": cabinet, "shelf": shelf, "counter": counter, "whiteboard": whiteboard,
    "window": window, "door": door, "tv": tv, "umbrella": umbrella, "cup": cup, "mug": mug,
    "bottle": bottle, "laptop": laptop, "monitor": monitor, "book": book, "backpack": backpack,
    "potted plant": potted_plant, "trash can": trash_can, "keyboard": keyboard, "lamp": lamp,
}


def object_parts(obj: SceneObject, **kw) -> list[Part]:
    """The geoms of one object in its own frame (x front, z up, origin on its base centre)."""
    sx, sy, sz = obj.size
    builder = BUILDERS[obj.category]
    rgb = color_rgb(obj.color or "gray")
    if obj.category in ("window", "door"):
        return builder(sx, sy, sz, rgb, obj, **kw)
    return builder(sx, sy, sz, rgb, obj)
