"""The five spaces of the paper (Sec. 4-A), as furnishing recipes over a Layout.

    lay = SPACES["classroom"].build(np.random.default_rng(3))
    lay.count("chair")      # about 40

Each recipe draws the room size, the arrangement and the colours from ``rng`` and builds the
room in a canonical frame (its long side along x); generate.py then turns or mirrors it and
picks the snapshot points. A recipe returns None when a draw does not fit the room, and the
generator draws again.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ambinav.sim.scene import CATEGORIES
from ambinav.sim.spaces_layout import (
    GAP,
    Layout,
    Spot,
    default_size,
    facing,
    rect_corners,
    rect_spots,
    round_spots,
    seat,
)


@dataclass(frozen=True)
class Space:
    """One space of the paper: its floor area (m²), the number of snapshot points, the recipe,
    and the counts a generated room keeps (category -> (min, max))."""

    name: str
    area: float
    points: int
    build: Callable[[np.random.Generator], Layout | None]
    counts: dict[str, tuple[int, int]]
    clearance: float = 0.45
    min_sep: float = 2.0


# ---- small helpers ----------------------------------------------------------------------------

def _dims(rng: np.random.Generator, area: float, aspect: tuple[float, float]) -> tuple[float, float]:
    """Width (x) and depth (y) of a rectangular room of about ``area`` m², width/depth in ``aspect``."""
    a = area * rng.uniform(0.96, 1.04)
    r = rng.uniform(*aspect)
    w = math.sqrt(a * r)
    return round(w, 2), round(a / w, 2)


def _color(rng: np.random.Generator, category: str) -> str:
    """A colour from the category's palette, the usual one (first) most often."""
    colors = CATEGORIES[category].colors
    if len(colors) == 1 or rng.random() < 0.35:
        return colors[0]
    return colors[int(rng.integers(1, len(colors)))]


def chair_colors(rng: np.random.Generator, n_main: int = 1, odd: float = 0.2) -> Callable[[], str]:
    """A room's chair colours: one or two main colours and, with probability ``odd``, another,
    so that "the red chair" picks out one or a few."""
    palette = ["black", "blue", "red", "gray", "green", "orange", "wood", "white", "yellow",
               "navy", "purple", "teal", "dark gray", "beige"]
    order = rng.permutation(len(palette))
    main = [palette[i] for i in order[:n_main]]
    others = [palette[i] for i in order[n_main:]]

    def pick() -> str:
        if rng.random() < odd:
            return others[int(rng.integers(len(others)))]
        return main[int(rng.integers(len(main)))]

    return pick


def _things_on(lay: Layout, support: dict, n: int, categories: tuple[str, ...]) -> None:
    """Scatter ``n`` small objects drawn from ``categories`` on a table, counter or cabinet."""
    for _ in range(n):
        cat = categories[int(lay.rng.integers(len(categories)))]
        style = "small" if cat == "potted plant" else None
        lay.on_top(support, cat, color=_color(lay.rng, cat), style=style)


def _workplace(lay: Layout, table: dict, chair: dict, p_screen: float = 0.7,
               screens: tuple[str, ...] = ("monitor", "laptop")) -> None:
    """Office things in front of a seat: a monitor and keyboard or a laptop facing the chair, a mug."""
    rng = lay.rng
    t = np.array(table["position"], float)
    c = np.array(chair["position"], float)
    toward = facing(tuple(c), tuple(t))                  # from the chair into the table
    screen_yaw = toward + math.pi                         # the screen faces the chair
    u = np.array([math.cos(toward), math.sin(toward)])
    edge = _edge_point(table, c, toward)
    if rng.random() < p_screen:
        if "monitor" in screens and rng.random() < 0.55:
            lay.on_top(table, "monitor", color=_color(rng, "monitor"), near=tuple(edge + u * 0.45),
                       yaw=screen_yaw + rng.normal(0, 0.1))
            lay.on_top(table, "keyboard", color=_color(rng, "keyboard"), near=tuple(edge + u * 0.15),
                       yaw=screen_yaw + rng.normal(0, 0.05))
        else:
            lay.on_top(table, "laptop", color=_color(rng, "laptop"), near=tuple(edge + u * 0.22),
                       yaw=screen_yaw + rng.normal(0, 0.15))
    if rng.random() < 0.5:
        cat = ("mug", "cup", "bottle", "book")[int(rng.integers(4))]
        lay.on_top(table, cat, color=_color(rng, cat))


def _edge_point(table: dict, p: np.ndarray, toward: float) -> np.ndarray:
    """Where the line from ``p`` along ``toward`` enters the table's footprint (map frame)."""
    t = np.array(table["position"], float)
    u = np.array([math.cos(toward), math.sin(toward)])
    c, s = math.cos(table["yaw"]), math.sin(table["yaw"])
    o = p - t
    o = np.array([c * o[0] + s * o[1], -s * o[0] + c * o[1]])
    r = np.array([c * u[0] + s * u[1], -s * u[0] + c * u[1]])
    half = np.array(table["size"][:2], float) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (-half - o) / r, (half - o) / r
    t_in = float(np.nanmax(np.minimum(t1, t2)))
    return p + u * max(t_in, 0.0)


def _backpack_by(lay: Layout, chair: dict) -> dict | None:
    """A backpack on the floor beside a chair, leaning at its side."""
    cx, cy = chair["position"]
    for _ in range(6):
        side = chair["yaw"] + float(lay.rng.choice([-1, 1])) * math.pi / 2
        r = chair["size"][1] / 2 + 0.2 + lay.rng.uniform(0.0, 0.1)
        xy = (cx + r * math.cos(side), cy + r * math.sin(side))
        bag = lay.add("backpack", xy, side + math.pi / 2 + lay.rng.normal(0, 0.3), color=_color(lay.rng, "backpack"))
        if bag is not None:
            return bag
    return None


def _fill_seats(lay: Layout, tables: list[dict], total: int, style: str, color: Callable[[], str]) -> None:
    """Chairs that found no room at their spots take free ones at these tables, up to ``total``."""
    spare = [(t, sp) for t in tables for sp in rect_spots(t, (3, 3), heads=(True, True))]
    for k in lay.rng.permutation(len(spare)):
        if lay.count("chair") >= total:
            break
        seat(lay, spare[k][0], spare[k][1], color=color(), style=style, mess=0.3)


def _wall_chairs(lay: Layout, n: int, style: str, color: Callable[[], str],
                 walls: tuple[int, ...] = (0, 1, 2, 3), tries: int = 200) -> int:
    """Line up to ``n`` spare chairs against the walls, facing the room; returns how many fit."""
    placed = 0
    for _ in range(tries):
        if placed == n:
            break
        wall = walls[int(lay.rng.integers(len(walls)))]
        chair = lay.against_wall("chair", wall, float(lay.rng.uniform(0.08, 0.92)), color=color(),
                                 style=style, turn=float(lay.rng.normal(0, 0.08)))
        if chair is not None:
            placed += 1
    return placed


def _corners_decor(lay: Layout, n_plants: int, n_bins: int) -> None:
    """Potted plants in corners and along walls, trash cans by the walls."""
    rng = lay.rng
    for cat, n in (("potted plant", n_plants), ("trash can", n_bins)):
        for _ in range(n):
            for _ in range(30):
                wall = int(rng.integers(4))
                at = float(rng.choice([rng.uniform(0.03, 0.1), rng.uniform(0.9, 0.97), rng.uniform(0.1, 0.9)]))
                style = "floor" if cat == "potted plant" else None
                size = default_size(cat, style)
                s = rng.uniform(0.85, 1.2)
                if lay.against_wall(cat, wall, at, color=_color(rng, cat), style=style,
                                    size=(size[0] * s, size[1] * s, size[2] * s)) is not None:
                    break


def _first(tries: int, make: Callable[[], dict | None]) -> dict | None:
    """The first placement that fits in ``tries`` random draws, or None."""
    for _ in range(tries):
        obj = make()
        if obj is not None:
            return obj
    return None


def _near_corner(lay: Layout, wall: int) -> float:
    """Where a door goes on a wall, as a fraction of its length: 0.75-1.3 m from either corner."""
    length = lay.wall_frame(wall)[3]
    s = lay.rng.uniform(0.75, 1.3)
    return float(s / length if lay.rng.random() < 0.5 else 1.0 - s / length)


def _halves(k: int) -> tuple[int, int]:
    """Chairs per long side for k chairs at a table."""
    return (k - k // 2, k // 2)


def _table(lay: Layout, xy, yaw: float, size, color: str, style: str = "rect") -> dict | None:
    return lay.add("table", (float(xy[0]), float(xy[1])), yaw, size=size, color=color, style=style)


# ---- meeting room I: ~50 m², one long table, a lounge corner --------------------------------

def meeting_room_1(rng: np.random.Generator) -> Layout | None:
    w, d = _dims(rng, 50, (1.2, 1.55))
    lay = Layout(w, d, rng, height=round(rng.uniform(2.7, 3.0), 2),
                 floor=str(rng.choice(["carpet", "wood"])), wall_color=str(rng.choice(["cream", "white", "light gray"])))
    split = rng.uniform(0.56, 0.64) * w                 # meeting zone x < split, lounge beyond
    chair_style = str(rng.choice(["office", "four-leg"]))
    color = chair_colors(rng, n_main=1, odd=0.25)
    # Wall objects first: the furniture keeps clear of them.
    if lay.add_on_wall("door", 0, rng.uniform(0.75, 0.9), color=_color(rng, "door")) is None:
        return None
    lay.add_on_wall("whiteboard", 3, rng.uniform(0.35, 0.65), color="white", style="wall",
                    size=(0.05, rng.uniform(1.6, min(2.4, d - 1.0)), rng.uniform(1.0, 1.25)),
                    writing=bool(rng.random() < 0.6))
    lay.add_on_wall("window", 2, rng.uniform(0.35, 0.8), color=_color(rng, "window"),
                    size=(0.1, rng.uniform(1.6, 3.0), rng.uniform(1.3, 1.6)), elevation=round(rng.uniform(0.8, 1.0), 2))

    # The meeting table, along the room or across it.
    length, width = rng.uniform(2.4, 3.2), rng.uniform(1.0, 1.25)
    across = d > length + 2.6 and rng.random() < 0.3
    if across:
        xy, yaw = (split / 2.0 + rng.uniform(-0.2, 0.2), d / 2.0 + rng.uniform(-0.2, 0.2)), math.pi / 2
    else:
        x = 0.1 + 0.3 + 0.6 + length / 2.0 + rng.uniform(0.3, 0.8)
        xy, yaw = (min(x, split - length / 2.0 - 0.7), d / 2.0 + rng.uniform(-0.3, 0.3)), 0.0
    table = _table(lay, xy, yaw + rng.normal(0, 0.02), (length, width, 0.75), _color(rng, "table"))
    if table is None:
        return None
    per_side = 4 if length >= 2.7 else 3
    for spot in rect_spots(table, (per_side, per_side), heads=(bool(rng.random() < 0.5), True)):
        chair = seat(lay, table, spot, color=color(), style=chair_style, mess=0.3)
        if chair is not None and rng.random() < 0.4:
            _workplace(lay, table, chair, p_screen=0.6, screens=("laptop",))
    _things_on(lay, table, int(rng.integers(2, 5)), ("cup", "mug", "bottle", "book"))

    # The lounge: a sofa set around a coffee table.
    ct_size = (rng.uniform(0.55, 0.7), rng.uniform(1.0, 1.3), 0.45)
    sofa_color = _color(rng, "sofa")
    for _ in range(40):
        sofa_wall = int(rng.choice([1, 2, 0]))
        at = rng.uniform(0.25, 0.75) if sofa_wall == 1 else rng.uniform((split + 1.1) / w, 0.88)
        sofa = lay.against_wall("sofa", sofa_wall, at, color=sofa_color, style="three-seat",
                                size=(0.9, rng.uniform(1.8, 2.2), 0.85))
        if sofa is None:
            continue
        u = np.array([math.cos(sofa["yaw"]), math.sin(sofa["yaw"])])
        ct_xy = np.array(sofa["position"]) + u * (sofa["size"][0] / 2 + rng.uniform(0.35, 0.5) + ct_size[0] / 2)
        coffee = lay.add("coffee table", tuple(ct_xy), sofa["yaw"], size=ct_size, color=_color(rng, "coffee table"))
        if coffee is not None:
            break
        lay.remove(sofa)
    else:
        return None
    _things_on(lay, coffee, int(rng.integers(1, 4)), ("cup", "book", "potted plant", "mug"))
    side = np.array([-u[1], u[0]])
    if rng.random() < 0.6:   # an armchair at one end of the coffee table, turned to it
        sgn = float(rng.choice([-1, 1]))
        a_xy = ct_xy + side * sgn * (ct_size[1] / 2 + 0.65)
        lay.add("sofa", tuple(a_xy), facing(tuple(a_xy), tuple(ct_xy)), style="armchair",
                color=sofa["color"] if rng.random() < 0.6 else _color(rng, "sofa"))
    for k in range(int(rng.integers(1, 3))):  # lounge chairs across the coffee table
        c_xy = ct_xy + u * (ct_size[0] / 2 + 0.55) + side * (k - 0.5) * 0.7
        lay.add("chair", tuple(c_xy), sofa["yaw"] + math.pi + rng.normal(0, 0.15), color=color(),
                style=chair_style, facing=coffee["id"])

    # Storage and the rest.
    for _ in range(30):
        wall = int(rng.choice([0, 2, 3]))
        cab = lay.against_wall("cabinet", wall, rng.uniform(0.1, 0.9), color=_color(rng, "cabinet"),
                               size=(0.45, rng.uniform(0.8, 1.2), float(rng.choice([0.8, 1.0, 1.9]))))
        if cab is not None:
            if cab["size"][2] < 1.2:
                _things_on(lay, cab, int(rng.integers(0, 3)), ("book", "potted plant", "bottle"))
            break
    for _ in range(40):   # an umbrella leaning near the door or in a corner
        at = float(rng.choice([rng.uniform(0.92, 0.97), rng.uniform(0.6, 0.7), rng.uniform(0.03, 0.08)]))
        if lay.against_wall("umbrella", int(rng.choice([0, 1])), at, color=_color(rng, "umbrella")) is not None:
            break
    _corners_decor(lay, int(rng.integers(0, 3)), int(rng.random() < 0.6))
    missing = 11 - lay.count("chair")
    if missing < 0 or _wall_chairs(lay, missing, chair_style, color, walls=(0, 2)) < missing:
        return None
    return lay


# ---- office: ~150 m², four tables, windows in a row --------------------------------------------

def office(rng: np.random.Generator) -> Layout | None:
    w, d = _dims(rng, 150, (1.3, 1.7))
    lay = Layout(w, d, rng, height=round(rng.uniform(2.7, 3.1), 2), floor=str(rng.choice(["carpet", "wood", "tile"])),
                 wall_color=str(rng.choice(["white", "cream", "light gray"])))
    color = chair_colors(rng, n_main=int(rng.integers(1, 3)), odd=0.2)
    chair_style = "office"
    # Windows: five along the south wall, or three there and two on the east wall.
    split = bool(rng.random() < 0.4)
    spots = [(0, (i + 0.5) / 3) for i in range(3)] + [(1, (i + 0.5) / 2) for i in range(2)] if split \
        else [(0, (i + 0.5) / 5) for i in range(5)]
    win = (0.1, rng.uniform(1.3, 1.8), rng.uniform(1.3, 1.6))
    sill = round(rng.uniform(0.8, 1.0), 2)
    for wall, at in spots:
        if lay.add_on_wall("window", wall, at + rng.normal(0, 0.01), color=_color(rng, "window"),
                           size=win, elevation=sill) is None:
            return None
    door_wall = int(rng.choice([2, 3]))
    if lay.add_on_wall("door", door_wall, _near_corner(lay, door_wall), color=_color(rng, "door")) is None:
        return None
    boards = 0
    for _ in range(60):
        if boards == 4:
            break
        wall = int(rng.choice([2, 2, 3] if split else [1, 2, 2, 3]))
        if lay.add_on_wall("whiteboard", wall, rng.uniform(0.1, 0.9), color="white", style="wall",
                           size=(0.05, rng.uniform(1.2, 2.4), rng.uniform(0.9, 1.2)),
                           writing=bool(rng.random() < 0.5)) is not None:
            boards += 1
    if boards < 4:
        return None

    # Four tables with twelve chairs: desks in a grid, a meeting table and desks, or two pods.
    variant = str(rng.choice(["grid", "meeting", "pods"]))
    tables: list[tuple[dict, list]] = []
    base_yaw = float(rng.choice([0.0, math.pi / 2]))
    t_color = _color(rng, "table")
    if variant == "grid":
        for gx in (0.3, 0.68):
            for gy in (0.32, 0.68):
                xy = (w * gx + rng.normal(0, 0.3), d * gy + rng.normal(0, 0.25))
                size = (rng.uniform(1.5, 1.9), rng.uniform(0.75, 0.9), 0.75)
                t = _table(lay, xy, base_yaw + rng.normal(0, 0.03), size, t_color)
                if t is None:
                    return None
                heads = (False, True) if rng.random() < 0.5 else (False, False)
                per = (2, 0) if heads[1] else (3, 0)
                if rng.random() < 0.5:
                    per = per[::-1]
                tables.append((t, rect_spots(t, per, heads)))
    elif variant == "meeting":
        xy = (w * rng.uniform(0.6, 0.7), d * rng.uniform(0.45, 0.55))
        t = _table(lay, xy, base_yaw, (rng.uniform(2.4, 3.0), rng.uniform(1.0, 1.2), 0.75), _color(rng, "table"))
        if t is None:
            return None
        tables.append((t, rect_spots(t, (3, 3))))
        for k in range(3):
            xy = (w * rng.uniform(0.2, 0.3), d * (0.22 + 0.28 * k) + rng.normal(0, 0.15))
            t = _table(lay, xy, rng.normal(0, 0.03), (rng.uniform(1.4, 1.7), rng.uniform(0.7, 0.8), 0.75), t_color)
            if t is None:
                return None
            tables.append((t, rect_spots(t, (2, 0) if rng.random() < 0.5 else (0, 2))))
    else:
        for gx in (0.33, 0.68):
            size = (rng.uniform(1.4, 1.8), rng.uniform(0.75, 0.85), 0.75)
            half = size[1] / 2 + 0.015
            c, s = math.cos(base_yaw), math.sin(base_yaw)
            for _ in range(20):
                x, y = w * gx + rng.normal(0, 0.4), d * 0.5 + rng.normal(0, 0.6)
                pod = [_table(lay, (x - s * sgn * half, y + c * sgn * half), base_yaw, size, t_color)
                       for sgn in (-1, 1)]
                if None not in pod:
                    break
                for t in pod:
                    if t is not None:
                        lay.remove(t)
            else:
                return None
            for t, sgn in zip(pod, (-1, 1), strict=True):
                per = (0, 2) if sgn > 0 else (2, 0)
                tables.append((t, rect_spots(t, per, heads=(sgn < 0, sgn > 0))))
    for t, spots in tables:
        for spot in spots:
            chair = seat(lay, t, spot, color=color(), style=chair_style, mess=0.3)
            if chair is not None:
                _workplace(lay, t, chair)
        _things_on(lay, t, int(rng.integers(0, 3)), ("book", "potted plant", "bottle", "cup", "lamp"))
    _fill_seats(lay, [t for t, _ in tables], 12, chair_style, color)
    if lay.count("chair") != 12:
        return None

    for _ in range(30):
        cab = lay.against_wall("cabinet", int(rng.integers(4)), rng.uniform(0.1, 0.9), color=_color(rng, "cabinet"),
                               size=(0.45, rng.uniform(0.8, 1.6), float(rng.choice([0.8, 1.0, 1.2]))))
        if cab is not None:
            _things_on(lay, cab, int(rng.integers(0, 3)), ("book", "potted plant", "bottle"))
            break
    if rng.random() < 0.6:
        for _ in range(20):
            if lay.against_wall("shelf", int(rng.integers(4)), rng.uniform(0.1, 0.9), color=_color(rng, "shelf")):
                break
    _corners_decor(lay, int(rng.integers(2, 5)), int(rng.integers(1, 4)))
    chairs = [o for o in lay.objects if o["category"] == "chair"]
    for ch in rng.permutation(len(chairs))[: int(rng.integers(0, 3))]:
        _backpack_by(lay, chairs[ch])
    return lay


# ---- meeting room II: ~20 m², two tables and a high table, three points --------------------

def meeting_room_2(rng: np.random.Generator) -> Layout | None:
    w, d = _dims(rng, 20, (1.15, 1.4))
    lay = Layout(w, d, rng, height=round(rng.uniform(2.6, 2.9), 2), floor=str(rng.choice(["carpet", "wood", "tile"])),
                 wall_color=str(rng.choice(["cream", "white", "beige"])))
    color = chair_colors(rng, n_main=1, odd=0.3)
    style = str(rng.choice(["four-leg", "office"]))
    if lay.add_on_wall("door", 0, _near_corner(lay, 0), color=_color(rng, "door")) is None:
        return None
    if rng.random() < 0.7:
        lay.add_on_wall("window", int(rng.choice([1, 3])), rng.uniform(0.35, 0.65), color=_color(rng, "window"),
                        size=(0.1, rng.uniform(1.0, 1.6), rng.uniform(1.2, 1.5)), elevation=round(rng.uniform(0.9, 1.1), 2))
    if rng.random() < 0.5:
        lay.add_on_wall("tv", int(rng.choice([1, 3])), rng.uniform(0.3, 0.7), color="black", style="wall",
                        size=(0.08, rng.uniform(1.0, 1.4), 0.7), elevation=1.3)
    elif rng.random() < 0.6:
        lay.add_on_wall("whiteboard", int(rng.choice([1, 3])), rng.uniform(0.3, 0.7), color="white", style="wall",
                        size=(0.05, rng.uniform(1.2, 1.8), 1.0), writing=bool(rng.random() < 0.6))

    if rng.random() < 0.3:
        groups, lows = _u_and_counter(lay, color, style)
        if groups is None:
            return None
        return _seat_and_finish(lay, groups, lows, color, style)

    # The high table along the north wall, with bar chairs facing it.
    n_high = int(rng.integers(3, 5))
    hl = 0.55 * n_high + rng.uniform(0.1, 0.4)
    hd = rng.uniform(0.45, 0.55)
    at = rng.uniform(0.3, 0.7)
    hxy = (at * w, d - 0.1 - 0.01 - hd / 2)
    high = _table(lay, hxy, 0.0, (hl, hd, round(rng.uniform(1.0, 1.05), 2)), _color(rng, "table"))
    if high is None:
        return None
    high_color = chair_colors(rng, n_main=1, odd=0.15)
    for spot in rect_spots(high, (n_high, 0), chair_depth=0.45, spread=0.95):
        seat(lay, high, spot, color=high_color(), style="high", mess=0.4)
    _things_on(lay, high, int(rng.integers(0, 3)), ("cup", "bottle", "mug", "laptop"))

    # Two tables for the others: joined into one long table, in an L, or apart.
    n_low = 10 - lay.count("chair")
    variant = str(rng.choice(["joined", "apart", "l-shape"]))
    tl, tw = rng.uniform(1.1, 1.3), rng.uniform(0.65, 0.75)
    # South of the high table and its chairs, leaving a walkway between the two groups where
    # the robot can stand.
    cy = 0.1 + 0.62 + tw / 2 + rng.uniform(0.0, 0.15)
    lows = []
    if variant == "joined":
        color_t = _color(rng, "table")
        for _ in range(20):
            cx, y = w / 2 + rng.uniform(-0.5, 0.5), cy + rng.uniform(0.0, 0.15)
            pair = [_table(lay, (cx + sgn * (tl / 2 + 0.015), y), 0.0, (tl, tw, 0.75), color_t) for sgn in (-1, 1)]
            if None not in pair:
                break
            for t in pair:
                if t is not None:
                    lay.remove(t)
        else:
            return None
        lows = pair
        groups = [(lows[0], rect_spots(lows[0], (2, 1), heads=(n_low >= 7, False))),
                  (lows[1], rect_spots(lows[1], (1, 2)))]
    elif variant == "l-shape":
        color_t = _color(rng, "table")
        for _ in range(20):
            cx, y = w / 2 + rng.uniform(-0.8, 0.3), cy + rng.uniform(0.0, 0.15)
            bx, by = cx + tl / 2 + 0.031 + tw / 2, y - tw / 2 + tl / 2
            pair = [_table(lay, (cx, y), 0.0, (tl, tw, 0.75), color_t),
                    _table(lay, (bx, by), math.pi / 2, (tl, tw, 0.75), color_t)]
            if None not in pair:
                break
            for t in pair:
                if t is not None:
                    lay.remove(t)
        else:
            return None
        lows = pair
        groups = [(lows[0], rect_spots(lows[0], (2, 2), heads=(True, False))),
                  (lows[1], rect_spots(lows[1], (1, 1), heads=(False, n_low >= 8)))]
    else:
        for k in range(2):
            size = (rng.uniform(0.9, 1.1), rng.uniform(0.65, 0.75), 0.75)
            t = _first(20, lambda k=k, size=size: _table(
                lay, (w * (0.27 + 0.46 * k) + rng.normal(0, 0.25), cy + 0.1 + rng.uniform(0.0, 0.2)),
                float(rng.choice([0.0, math.pi / 2])) + rng.normal(0, 0.05), size, _color(rng, "table")))
            if t is None:
                return None
            lows.append(t)
        groups = [(t, rect_spots(t, _halves(k), spread=0.9))
                  for t, k in zip(lows, (n_low - n_low // 2, n_low // 2), strict=True)]
    return _seat_and_finish(lay, groups, lows, color, style)


def _u_and_counter(lay: Layout, color: Callable[[], str], style: str) -> tuple[list | None, list]:
    """Meeting room II as a U of three tables, with bar stools at a coffee counter by a wall.

    Returns the (table, spots) groups still to seat and the tables, or (None, []) when it does
    not fit.
    """
    rng, w, d = lay.rng, lay.width, lay.depth
    # The counter and its high chairs on the east or west wall, stools facing it.
    wall = int(rng.choice([1, 3]))
    n_high = int(rng.integers(2, 4))
    c_len = 0.55 * n_high + rng.uniform(0.2, 0.5)
    counter = lay.against_wall("counter", wall, rng.uniform(0.35, 0.65), color=_color(rng, "counter"),
                               size=(0.55, c_len, 1.0))
    if counter is None:
        return None, []
    stools = chair_colors(rng, n_main=1, odd=0.15)
    off = 0.55 / 2 + GAP + 0.45 / 2
    for k in range(n_high):
        y = (k + 0.5) / n_high * c_len * 0.9 - c_len * 0.45
        seat(lay, counter, Spot(off, float(y), math.pi), color=stools(), style="high", mess=0.4)
    _things_on(lay, counter, int(rng.integers(1, 4)), ("cup", "mug", "bottle", "cup"))
    # The U opens away from the counter: a head table and two arms.
    hl, al, tw = rng.uniform(1.4, 1.8), rng.uniform(1.1, 1.4), rng.uniform(0.6, 0.7)
    color_t = _color(rng, "table")
    for _ in range(25):
        cx = w / 2 + rng.uniform(-0.4, 0.4) + (0.3 if wall == 3 else -0.3)
        hy = d - 0.1 - 0.62 - tw / 2 - rng.uniform(0.0, 0.2)
        ax = hl / 2 - tw / 2
        u = [_table(lay, (cx, hy), 0.0, (hl, tw, 0.75), color_t),
             _table(lay, (cx - ax - tw - 0.031, hy + tw / 2 - al / 2), math.pi / 2, (al, tw, 0.75), color_t),
             _table(lay, (cx + ax + tw + 0.031, hy + tw / 2 - al / 2), math.pi / 2, (al, tw, 0.75), color_t)]
        if None not in u:
            break
        for t in u:
            if t is not None:
                lay.remove(t)
    else:
        return None, []
    n_head = 10 - lay.count("chair") - 4
    # Seats on the outside of the U, facing in: the head's far side, the arms' outer sides.
    groups = [(u[0], rect_spots(u[0], (0, max(n_head, 1)))),
              (u[1], rect_spots(u[1], (2, 0))), (u[2], rect_spots(u[2], (0, 2)))]
    return groups, u


def _seat_and_finish(lay: Layout, groups: list, lows: list[dict], color: Callable[[], str],
                     style: str) -> Layout | None:
    """Seat meeting room II's tables, top up to ten chairs, and add the everyday things."""
    rng = lay.rng
    for t, spots in groups:
        for spot in spots:
            seat(lay, t, spot, color=color(), style=style, mess=0.35)
    for t in lows:
        _things_on(lay, t, int(rng.integers(1, 4)), ("cup", "mug", "bottle", "laptop", "book", "cup"))
    _fill_seats(lay, lows, 10, style, color)
    missing = 10 - lay.count("chair")
    if missing < 0 or _wall_chairs(lay, missing, style, color) < missing:
        return None
    for cat in ("backpack", "umbrella", "trash can", "potted plant"):
        if rng.random() < 0.5:
            for _ in range(20):
                st = "floor" if cat == "potted plant" else None
                if lay.against_wall(cat, int(rng.integers(4)), rng.uniform(0.05, 0.95), color=_color(rng, cat),
                                    style=st) is not None:
                    break
    return lay


# ---- classroom: ~90 m², rows of single tables facing two whiteboards ------------------------

def classroom(rng: np.random.Generator) -> Layout | None:
    w, d = _dims(rng, 90, (0.8, 0.95))                  # deeper than wide: rows from the boards back
    lay = Layout(w, d, rng, height=round(rng.uniform(2.8, 3.2), 2), floor=str(rng.choice(["tile", "wood"])),
                 wall_color=str(rng.choice(["cream", "white", "light gray", "beige"])))
    front_depth = rng.uniform(2.6, 3.0)                  # teacher's area in front of the rows
    bw = rng.uniform(2.4, min(3.2, w * 0.4))
    for at in (0.28, 0.72):
        if lay.add_on_wall("whiteboard", 2, at + rng.normal(0, 0.02), color="white", style="wall",
                           size=(0.05, bw, rng.uniform(1.1, 1.3)), elevation=0.9, writing=bool(rng.random() < 0.7)) is None:
            return None
    n_win = int(rng.integers(3, 5))
    for i in range(n_win):
        lay.add_on_wall("window", 1, (i + 0.5) / n_win, color=_color(rng, "window"),
                        size=(0.1, rng.uniform(1.3, 1.7), 1.4), elevation=0.9)
    if lay.add_on_wall("door", 3, _near_corner(lay, 3), color=_color(rng, "door")) is None:
        return None

    # Teacher's desk and chair, between the boards and the rows.
    dx = w / 2 + rng.uniform(-1.2, 1.2)
    desk = lay.add("desk", (dx, d - 0.1 - 0.6 - 0.35), math.pi / 2 + rng.normal(0, 0.03), color=_color(rng, "desk"))
    if desk is None:
        return None
    seat(lay, desk, rect_spots(desk, (0, 0), heads=(False, True))[0], color="black", style="office", mess=0.3)
    _things_on(lay, desk, int(rng.integers(1, 4)), ("laptop", "book", "mug", "bottle"))

    # Rows of single tables, each with a chair behind it, in groups separated by aisles.
    tw, td = rng.uniform(0.55, 0.7), rng.uniform(0.45, 0.5)
    pitch_y = td + 0.5 + rng.uniform(0.2, 0.3)
    y_top = d - front_depth
    rows = int(min(6, (y_top - 0.15) // pitch_y))
    target = int(rng.integers(39, 44))
    group = int(rng.choice([2, 2, 3]))
    for cols in range(int(math.ceil(target / rows)), 3, -1):
        n_groups = int(math.ceil(cols / group))
        aisle = (w - 1.0 - cols * (tw + 0.08)) / max(n_groups - 1, 1)
        if aisle >= 0.7:
            break
    else:
        return None
    aisle = min(aisle, 1.3)
    row_w = cols * (tw + 0.08) + (n_groups - 1) * aisle
    x0 = (w - row_w) / 2 + tw / 2
    slots = []
    for r in range(rows):
        for c in range(cols):
            x = x0 + c * (tw + 0.08) + (c // group) * aisle + rng.normal(0, 0.015)
            y = y_top - td / 2 - r * pitch_y + rng.normal(0, 0.03)
            slots.append((r, c, x, y))
    # Fewer tables than slots: leave the back corners empty, as classrooms do.
    slots.sort(key=lambda s: (s[0], abs(s[1] - (cols - 1) / 2) + rng.uniform(0, 0.1)))
    slots = slots[:target]
    t_color, seat_color = _color(rng, "table"), chair_colors(rng, n_main=1, odd=0.12)
    chair_style = str(rng.choice(["four-leg", "four-leg", "office"]))
    # All tables first, so that a chair pushed back never takes the place of the next row's table.
    tables = [_table(lay, (x, y), rng.normal(0, 0.03), (tw, td, 0.72), t_color) for _, _, x, y in slots]
    chairs = []
    for t in tables:
        if t is None:
            continue
        if rng.random() < 0.98:
            chairs.append(seat(lay, t, rect_spots(t, (1, 0))[0], color=seat_color(), style=chair_style, mess=0.25))
        if rng.random() < 0.4:
            _things_on(lay, t, int(rng.integers(1, 3)), ("book", "book", "bottle", "laptop", "cup"))
    for chair in chairs:   # bags last: a bag on the floor must not take a neighbour's seat
        if chair is not None and rng.random() < 0.12:
            _backpack_by(lay, chair)
    for _ in range(20):
        if lay.against_wall("cabinet", 0, rng.uniform(0.1, 0.9), color=_color(rng, "cabinet"),
                            size=(0.45, rng.uniform(0.9, 1.6), 1.0)) is not None:
            break
    _corners_decor(lay, int(rng.integers(0, 3)), 1)
    return lay


# ---- cafeteria: ~350 m², clusters of tables, a serving counter, four points -----------------

_TABLE_KINDS = {
    # kind: (table size, seats, pitch along x, pitch along y)
    "square": ((0.8, 0.8, 0.75), 4, 2.15, 2.15),
    "round": ((1.1, 1.1, 0.75), 5, 2.35, 2.35),
    "long": ((2.2, 0.8, 0.75), 6, 2.7, 2.3),
}


def _table_kind(rng: np.random.Generator) -> str:
    return str(rng.choice(["square", "round", "long"], p=[0.3, 0.4, 0.3]))


def cafeteria(rng: np.random.Generator) -> Layout | None:
    w, d = _dims(rng, 350, (1.2, 1.5))
    lay = Layout(w, d, rng, height=round(rng.uniform(3.0, 3.4), 2), floor=str(rng.choice(["tile", "wood"])),
                 wall_color=str(rng.choice(["cream", "white", "beige"])))
    n_win = int(w // 3.6)
    for i in range(n_win):
        lay.add_on_wall("window", 0, (i + 0.5) / n_win, color=_color(rng, "window"),
                        size=(0.1, rng.uniform(1.8, 2.4), rng.uniform(1.4, 1.8)), elevation=0.85)
    for wall, at in ((3, rng.uniform(0.2, 0.4)), (1, rng.uniform(0.3, 0.7))):
        if rng.random() < 0.7 or wall == 3:
            if lay.add_on_wall("door", wall, at, color=_color(rng, "door"), size=(0.05, 1.4, 2.1)) is None:
                return None
    if rng.random() < 0.6:
        lay.add_on_wall("tv", 2, float(rng.choice([0.12, 0.88])), color="black", style="wall", elevation=1.6)

    # The serving counter along the north wall, cups and bottles on it.
    n_counter = int(rng.integers(2, 5))
    c_len = rng.uniform(2.2, 3.0)
    start = rng.uniform(0.2, 0.8) * (w - n_counter * (c_len + 0.05) - 1.0) + 0.5
    c_color = _color(rng, "counter")
    for k in range(n_counter):
        at = (start + k * (c_len + 0.05) + c_len / 2) / w
        counter = lay.against_wall("counter", 2, at, color=c_color, size=(0.7, c_len, 0.95))
        if counter is None:
            return None
        _things_on(lay, counter, int(rng.integers(2, 6)), ("cup", "cup", "mug", "bottle", "bottle"))

    # Dining area: two sections either side of a main aisle, each filled with bands of one kind
    # of table (a band often repeats the one before it: clusters), with a cross aisle somewhere.
    top = d - 0.1 - 0.7 - rng.uniform(1.6, 2.0)          # keep a queue in front of the counter
    x_aisle, aisle = rng.uniform(0.38, 0.62) * w, rng.uniform(1.4, 1.8)
    blocks = []                                          # one list of table slots per band
    for x0, x1 in ((0.45, x_aisle - aisle / 2), (x_aisle + aisle / 2, w - 0.45)):
        y, kind, cross = top, _table_kind(rng), int(rng.integers(1, 4))
        band = 0
        while True:
            if band > 0 and rng.random() > 0.6:
                kind = _table_kind(rng)
            size, seats, px, py = _TABLE_KINDS[kind]
            if y - py < 0.4:
                break
            n = int((x1 - x0) // px)
            if n > 0:
                pitch = (x1 - x0) / n
                turn = kind == "square" and rng.random() < 0.35   # diamonds
                blocks.append([(kind, x0 + (i + 0.5) * pitch, y - py / 2, turn) for i in range(n)])
            y -= py
            band += 1
            if band == cross:
                y -= rng.uniform(1.0, 1.5)
    n_tables = int(rng.integers(32, 39))
    chair_color = chair_colors(rng, n_main=int(rng.integers(1, 3)), odd=0.12)
    chair_style = str(rng.choice(["four-leg", "four-leg", "office"]))
    colors = {k: _color(rng, "table") for k in _TABLE_KINDS}
    sizes = {k: (v[0][0] * rng.uniform(0.95, 1.08), v[0][1] * rng.uniform(0.95, 1.08), 0.75)
             for k, v in _TABLE_KINDS.items()}
    placed_tables = []
    for bi in rng.permutation(len(blocks)):
        for kind, x, y, turn in blocks[bi]:
            if len(placed_tables) >= n_tables:
                break
            yaw = (math.pi / 4 if turn else 0.0) + rng.normal(0, 0.06)
            t = _table(lay, (x + rng.normal(0, 0.06), y + rng.normal(0, 0.06)), yaw, sizes[kind], colors[kind],
                       "round" if kind == "round" else "rect")
            if t is not None:
                placed_tables.append((t, kind))
    # Where the bands left room, squeeze in small tables with space for their chairs.
    for _ in range(400):
        if len(placed_tables) >= n_tables:
            break
        kind = str(rng.choice(["square", "round"]))
        xy = (rng.uniform(1.2, w - 1.2), rng.uniform(1.2, top - 0.9))
        yaw = float(rng.uniform(0, math.pi / 2))
        reach = sizes[kind][0] + 1.1
        if lay.fits(rect_corners(xy[0], xy[1], yaw, reach, reach), gap=0.1):
            t = _table(lay, xy, yaw, sizes[kind], colors[kind], "round" if kind == "round" else "rect")
            placed_tables.append((t, kind))
    for t, kind in placed_tables:
        if kind == "long":
            k = int(rng.choice([3, 3, 4]))
            spots = rect_spots(t, (k, k), spread=0.9)
        else:
            n = _TABLE_KINDS[kind][1] if rng.random() < 0.75 else int(rng.choice([2, 3, 4]))
            spots = round_spots(t, n, phase=0.0 if kind == "square" else float(rng.uniform(0, 1)))
        for spot in spots:
            if rng.random() < 0.99:   # a chair taken elsewhere
                seat(lay, t, spot, color=chair_color(), style=chair_style, mess=0.3)
        if rng.random() < 0.45:
            _things_on(lay, t, int(rng.integers(1, 4)), ("cup", "cup", "mug", "bottle"))
    placed = len(placed_tables)
    # About 150 chairs: a few carried off to other tables.
    chairs = [o for o in lay.objects if o["category"] == "chair"]
    excess = len(chairs) - int(rng.integers(140, 161))
    for k in rng.permutation(len(chairs))[: max(excess, 0)]:
        lay.remove(chairs[k])
    if placed < 30:
        return None
    _corners_decor(lay, int(rng.integers(3, 6)), int(rng.integers(2, 4)))
    chairs = [o for o in lay.objects if o["category"] == "chair"]
    for ch in rng.permutation(len(chairs))[: int(rng.integers(1, 5))]:
        _backpack_by(lay, chairs[ch])
    return lay


SPACES: dict[str, Space] = {
    s.name: s for s in (
        Space("meeting-room-1", 50, 1, meeting_room_1,
              {"chair": (11, 11), "table": (1, 1), "sofa": (1, 2), "coffee table": (1, 1), "umbrella": (1, 1),
               "window": (1, 1), "cabinet": (1, 1), "whiteboard": (1, 1)}),
        Space("office", 150, 1, office,
              {"chair": (12, 12), "table": (4, 4), "window": (5, 5), "cabinet": (1, 1), "whiteboard": (4, 4)}),
        Space("meeting-room-2", 20, 3, meeting_room_2,
              {"chair": (10, 10), "table": (3, 3), "door": (1, 1)}, clearance=0.4, min_sep=1.3),
        Space("classroom", 90, 1, classroom,
              {"chair": (34, 46), "table": (34, 46), "whiteboard": (2, 2)}),
        Space("cafeteria", 350, 4, cafeteria,
              {"chair": (130, 170), "table": (30, 40), "counter": (2, 6), "cup": (5, 200)},
              clearance=0.5, min_sep=5.0),
    )
}
