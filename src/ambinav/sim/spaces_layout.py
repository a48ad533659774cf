"""Placing furniture in a rectangular room without collisions: the toolkit of the space builders.

    lay = Layout(8.0, 6.2, np.random.default_rng(0))
    table = lay.add("table", (4.0, 3.1), 0.0, size=(2.8, 1.1, 0.75))
    lay.chairs_along(table, side=+1, n=4)      # chairs facing the table's +y long side
    lay.on_top(table, "laptop")                # a laptop standing on the table
    lay.add_on_wall("window", wall=0, at=0.5)  # a window half way along the south wall

Frames: the room spans ``[0, W] x [0, D]`` of the ``map`` frame (x east, y north). An object's
``size`` is ``(sx, sy, sz)``: extents along its own x and y axes after rotating by ``yaw`` and
its height. Its front (a chair's seat opening, a whiteboard's writing face) is its local +x.
Wall objects (windows, whiteboards, doors) are thin boxes flush with a wall, their front facing
into the room. Objects standing on another (``on``) are checked only against their neighbours
on the same support.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ambinav.sim.scene import CATEGORIES

# Floor objects keep this much space from the walls (skirting boards, the wall objects' depth).
WALL_GAP = 0.10
# Distance between objects that must not touch (two chairs, a chair and a table).
GAP = 0.03
# Objects in or on a wall.
WALL_CATEGORIES = ("window", "door", "whiteboard", "tv")


def default_size(category: str, style: str | None = None) -> tuple[float, float, float]:
    """The category's default (sx, sy, sz) for a style (scene.CATEGORIES)."""
    info = CATEGORIES[category]
    return info.style_sizes.get(style, info.size) if style else info.size


def rect_corners(x: float, y: float, yaw: float, sx: float, sy: float) -> np.ndarray:
    """Corners (4, 2) of a ``sx`` x ``sy`` rectangle centred at (x, y), rotated by yaw, counter-clockwise."""
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) / 2.0
    return local @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def rects_overlap(a: np.ndarray, others: np.ndarray, gap: float = 0.0) -> np.ndarray:
    """Whether rectangle ``a`` (4, 2) comes closer than ``gap`` to each of ``others`` (n, 4, 2).

    Separating-axis test over the four edge normals of each pair; returns (n,) bool.
    """
    if len(others) == 0:
        return np.zeros(0, bool)
    others = np.asarray(others, float)
    n = len(others)
    axes_a = np.broadcast_to(_normals(a[None])[0], (n, 2, 2))
    axes = np.concatenate([axes_a, _normals(others)], axis=1)            # (n, 4, 2)
    pa = np.einsum("cj,naj->nac", a, axes)                               # (n, 4 axes, 4 corners)
    pb = np.einsum("ncj,naj->nac", others, axes)
    separated = (pa.max(-1) + gap <= pb.min(-1)) | (pb.max(-1) + gap <= pa.min(-1))
    return ~separated.any(axis=1)


def _normals(rects: np.ndarray) -> np.ndarray:
    """Unit normals (n, 2, 2) of the first two edges of each rectangle (n, 4, 2)."""
    e = rects[:, 1:3] - rects[:, 0:2]
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    return np.stack([-e[..., 1], e[..., 0]], axis=-1)


def point_rect_distance(p: np.ndarray, centers: np.ndarray, yaws: np.ndarray,
                        half: np.ndarray) -> np.ndarray:
    """Distance (m, n) from points ``p`` (m, 2) to rectangles (centres (n, 2), yaws (n,), half sizes (n, 2)).

    Zero inside a rectangle.
    """
    d = p[:, None, :] - centers[None]
    c, s = np.cos(yaws)[None], np.sin(yaws)[None]
    lx = np.abs(c * d[..., 0] + s * d[..., 1]) - half[None, :, 0]
    ly = np.abs(-s * d[..., 0] + c * d[..., 1]) - half[None, :, 1]
    return np.hypot(np.maximum(lx, 0.0), np.maximum(ly, 0.0))


def facing(src: tuple[float, float], dst: tuple[float, float]) -> float:
    """Yaw (rad) of the direction from ``src`` to ``dst``."""
    return math.atan2(dst[1] - src[1], dst[0] - src[0])


def wrap(a: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


@dataclass
class Layout:
    """A room being furnished: the objects placed so far (spec dicts) and their footprints."""

    width: float
    depth: float
    rng: np.random.Generator
    height: float = 2.8
    floor: str = "wood"
    wall_color: str = "cream"
    objects: list[dict] = field(default_factory=list)
    _floor: list[np.ndarray] = field(default_factory=list)     # (4, 2) per floor object / keep-out
    _floor_ids: list[str | None] = field(default_factory=list)
    _wall: list[tuple[int, float, float, float]] = field(default_factory=list)  # wall, from, to, bottom
    _tops: dict[str, list[np.ndarray]] = field(default_factory=dict)
    _swings: list[np.ndarray] = field(default_factory=list)    # (4, 2) per door
    _counts: dict[str, int] = field(default_factory=dict)
    by_id: dict[str, dict] = field(default_factory=dict)

    # ---- queries -------------------------------------------------------------------------

    @property
    def area(self) -> float:
        return self.width * self.depth

    @property
    def polygon(self) -> list[list[float]]:
        w, d = round(self.width, 3), round(self.depth, 3)
        return [[0.0, 0.0], [w, 0.0], [w, d], [0.0, d]]

    def count(self, category: str) -> int:
        return sum(o["category"] == category for o in self.objects)

    def fits(self, corners: np.ndarray, gap: float = GAP) -> bool:
        """Whether a floor footprint (4, 2) lies inside the room and clear of every floor object."""
        lo, hi = corners.min(0), corners.max(0)
        if lo[0] < WALL_GAP or lo[1] < WALL_GAP or hi[0] > self.width - WALL_GAP or hi[1] > self.depth - WALL_GAP:
            return False
        return not rects_overlap(corners, np.array(self._floor), gap).any() if self._floor else True

    # ---- placing ---------------------------------------------------------------------------

    def add(self, category: str, xy: tuple[float, float], yaw: float, *, color: str, size=None,
            style: str | None = None, gap: float = GAP, **extra) -> dict | None:
        """Place a floor object if it fits; returns its spec dict, or None when it would collide."""
        size = size or default_size(category, style)
        corners = rect_corners(xy[0], xy[1], yaw, size[0], size[1])
        if not self.fits(corners, gap):
            return None
        obj = self._record(category, xy, yaw, size, color, style, None, extra)
        self._floor.append(corners)
        self._floor_ids.append(obj["id"])
        return obj

    def keep_out(self, xy: tuple[float, float], yaw: float, sx: float, sy: float) -> None:
        """Reserve floor space no object may take (a door's swing, a walkway)."""
        self._floor.append(rect_corners(xy[0], xy[1], yaw, sx, sy))
        self._floor_ids.append(None)

    def wall_frame(self, wall: int) -> tuple[np.ndarray, np.ndarray, float, float]:
        """Start point, unit direction along the wall, inward yaw and length of wall 0..3 (S, E, N, W)."""
        w, d = self.width, self.depth
        starts = [(0, 0), (w, 0), (w, d), (0, d)]
        dirs = [(1, 0), (0, 1), (-1, 0), (0, -1)]
        inward = [math.pi / 2, math.pi, -math.pi / 2, 0.0]
        length = [w, d, w, d][wall]
        return np.array(starts[wall], float), np.array(dirs[wall], float), inward[wall], length

    def add_on_wall(self, category: str, wall: int, at: float, *, color: str, size=None,
                    style: str | None = None, margin: float = 0.15, **extra) -> dict | None:
        """Mount a thin object on a wall, centred at fraction ``at`` of its length.

        ``size`` is (thickness, width along the wall, height). Returns None when it would run
        past a corner or overlap another wall object.
        """
        size = size or default_size(category, style)
        start, along, yaw, length = self.wall_frame(wall)
        s0, s1 = at * length - size[1] / 2.0, at * length + size[1] / 2.0
        if s0 < margin or s1 > length - margin:
            return None
        if any(w == wall and s0 < b + margin and a - margin < s1 for w, a, b, _ in self._wall):
            return None
        # Nothing may stand in a door's swing. (Builders mount wall objects before the furniture,
        # which then keeps clear of them: see against_wall.)
        if category == "door" and not self.fits(self._wall_rect(wall, at * length, size[1] + 0.2, 1.1), 0.0):
            return None
        normal = np.array([math.cos(yaw), math.sin(yaw)])
        xy = start + along * (at * length) + normal * (size[0] / 2.0)
        obj = self._record(category, (float(xy[0]), float(xy[1])), yaw, size, color, style, None, extra)
        bottom = 0.0 if category == "door" else float(extra.get("elevation") or CATEGORIES[category].elevation)
        self._wall.append((wall, s0, s1, bottom))
        if category == "door":
            self._swings.append(self._wall_rect(wall, at * length, size[1] + 0.2, 1.1))
            self._floor.append(self._swings[-1])
            self._floor_ids.append(None)
        return obj

    def _wall_rect(self, wall: int, s: float, width: float, depth: float) -> np.ndarray:
        """Corners (4, 2) of a floor strip ``width`` along the wall at arc length s, ``depth`` into the room."""
        start, along, yaw, _ = self.wall_frame(wall)
        normal = np.array([math.cos(yaw), math.sin(yaw)])
        c = start + along * s + normal * (WALL_GAP + 0.001 + depth / 2.0)
        return rect_corners(float(c[0]), float(c[1]), yaw, depth, width)

    def _blocked_span(self, wall: int, s0: float, s1: float, top: float) -> bool:
        """Whether a wall object or a floor object up to ``top`` high at [s0, s1] hides another's span."""
        return any(w == wall and s0 < b and a < s1 and top > bottom for w, a, b, bottom in self._wall)

    def against_wall(self, category: str, wall: int, at: float, *, color: str, size=None,
                     style: str | None = None, turn: float = 0.0, **extra) -> dict | None:
        """A floor object with its back to a wall (cabinet, sofa, counter), facing into the room."""
        size = size or default_size(category, style)
        start, along, yaw, length = self.wall_frame(wall)
        # Keep doors usable and whiteboards, screens and window sills visible.
        if self._blocked_span(wall, at * length - size[1] / 2.0, at * length + size[1] / 2.0, size[2]):
            return None
        normal = np.array([math.cos(yaw), math.sin(yaw)])
        xy = start + along * (at * length) + normal * (WALL_GAP + 0.01 + size[0] / 2.0)
        return self.add(category, (float(xy[0]), float(xy[1])), yaw + turn, size=size, color=color,
                        style=style, **extra)

    def on_top(self, support: dict, category: str, *, color: str, size=None, style: str | None = None,
               tries: int = 30, near: tuple[float, float] | None = None, yaw: float | None = None,
               **extra) -> dict | None:
        """Stand a small object on ``support`` (a table, cabinet, counter) where there is room.

        ``near`` is a preferred spot (map frame) and ``yaw`` a fixed heading (a monitor facing
        its seat); otherwise a random spot and heading. Returns None when the top is full.
        """
        size = size or default_size(category, style)
        sx, sy = support["size"][0], support["size"][1]
        cx, cy = support["position"]
        syaw = support["yaw"]
        c, s = math.cos(syaw), math.sin(syaw)
        mine = self._tops.setdefault(support["id"], [])
        r = math.hypot(size[0], size[1]) / 2.0
        free_x, free_y = sx / 2.0 - r - 0.02, sy / 2.0 - r - 0.02
        if free_x <= 0 or free_y <= 0:
            return None
        for k in range(tries):
            heading = float(self.rng.uniform(-math.pi, math.pi)) if yaw is None else yaw
            if near is not None and k < tries // 2:
                d = np.array(near, float) - (cx, cy)
                lx = np.clip(c * d[0] + s * d[1] + self.rng.normal(0, 0.04) * k, -free_x, free_x)
                ly = np.clip(-s * d[0] + c * d[1] + self.rng.normal(0, 0.04) * k, -free_y, free_y)
            else:
                lx, ly = self.rng.uniform(-free_x, free_x), self.rng.uniform(-free_y, free_y)
            xy = (cx + c * lx - s * ly, cy + s * lx + c * ly)
            corners = rect_corners(xy[0], xy[1], heading, size[0], size[1])
            if mine and rects_overlap(corners, np.array(mine), 0.03).any():
                continue
            mine.append(corners)
            return self._record(category, xy, heading, size, color, style, support["id"], extra)
        return None

    def _record(self, category, xy, yaw, size, color, style, on, extra) -> dict:
        n = self._counts.get(category, 0) + 1
        self._counts[category] = n
        obj = {"id": f"{category.replace('_', '-').replace(' ', '-')}-{n}", "category": category,
               "position": [round(float(xy[0]), 4), round(float(xy[1]), 4)],
               "yaw": round(wrap(float(yaw)), 4), "size": [round(float(v), 3) for v in size],
               "color": color, "style": style, "on": on}
        obj.update(extra)
        self.objects.append(obj)
        self.by_id[obj["id"]] = obj
        return obj

    def remove(self, obj: dict) -> None:
        """Take an object out again, with everything standing on it."""
        for other in [o for o in self.objects if o.get("on") == obj["id"]]:
            self.remove(other)
        if obj["id"] in self._floor_ids:
            k = self._floor_ids.index(obj["id"])
            del self._floor[k], self._floor_ids[k]
        self._tops.pop(obj["id"], None)
        self.objects.remove(obj)
        del self.by_id[obj["id"]]


# ---- seating ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Spot:
    """Where a chair goes at a table, in the table's frame: tucked-in position and the yaw facing it."""

    x: float
    y: float
    yaw: float


def rect_spots(table: dict, per_side: tuple[int, int], heads: tuple[bool, bool] = (False, False),
               chair_depth: float = 0.55, spread: float = 0.85, chair_width: float = 0.55) -> list[Spot]:
    """Chair spots around a rectangular table: ``per_side`` on its -y and +y long sides, ``heads``
    at its -x and +x ends; chairs are spread over ``spread`` of the long side, or more when
    chairs ``chair_width`` wide need it."""
    sx, sy = table["size"][0], table["size"][1]
    off_y, off_x = sy / 2.0 + GAP + chair_depth / 2.0, sx / 2.0 + GAP + chair_depth / 2.0
    spots = []
    for side, n in zip((-1, 1), per_side, strict=True):
        if n <= 0:
            continue
        use = min(max(spread, n * (chair_width + 0.06) / sx), 1.0)
        xs = (np.arange(n) + 0.5) / n * sx * use - sx * use / 2.0
        spots += [Spot(float(x), side * off_y, -side * math.pi / 2) for x in xs]
    for side, on in zip((-1, 1), heads, strict=True):
        if on:
            spots.append(Spot(side * off_x, 0.0, math.pi if side > 0 else 0.0))
    return spots


def round_spots(table: dict, n: int, chair_depth: float = 0.55, phase: float = 0.0) -> list[Spot]:
    """``n`` chair spots evenly around a round (or square) table, facing its centre."""
    r = max(table["size"][0], table["size"][1]) / 2.0 + GAP + chair_depth / 2.0
    angles = phase + 2.0 * math.pi * np.arange(n) / n
    return [Spot(float(r * math.cos(a)), float(r * math.sin(a)), float(a + math.pi)) for a in angles]


def seat(lay: Layout, table: dict, spot: Spot, *, color: str, style: str, size=None,
         mess: float = 0.3, tries: int = 12) -> dict | None:
    """Place a chair at ``spot`` facing ``table``; with probability ``mess`` it is pushed back
    and turned a little, as chairs are after a meeting. Returns None when nothing fits."""
    size = size or default_size("chair", style)
    tx, ty = table["position"]
    c, s = math.cos(table["yaw"]), math.sin(table["yaw"])
    # A chair's depth may differ from the depth the spots were laid out for: keep its front edge.
    out = np.array([math.cos(spot.yaw + math.pi), math.sin(spot.yaw + math.pi)])
    base = np.array([spot.x, spot.y]) + out * (size[0] - 0.55) / 2.0
    # A messy chair gets a few pushed-back, turned draws; then tidy ones, each a little further
    # out (a neighbour's chair or a round table's corner in the way).
    n_messy = tries // 2 if lay.rng.random() < mess else 0
    tidy = [(p, sl) for p in (0.0, 0.05, 0.1, 0.16, 0.24) for sl in (0.0, 0.1, -0.1)]
    for k in range(n_messy + len(tidy)):
        turn = lay.rng.normal(0.0, 0.05)
        if k < n_messy:
            f = 1.0 - 0.75 * k / n_messy       # less and less mess where a big one does not fit
            push = f * lay.rng.uniform(0.15, 0.6)
            turn += f * float(lay.rng.choice([-1, 1])) * lay.rng.uniform(0.2, 0.7)
            slide = f * lay.rng.uniform(-0.15, 0.15)
        else:
            push, slide = tidy[k - n_messy]
            push += lay.rng.uniform(0.0, 0.03)
        along = np.array([-out[1], out[0]])
        lxy = base + out * push + along * slide
        x, y = tx + c * lxy[0] - s * lxy[1], ty + s * lxy[0] + c * lxy[1]
        yaw = table["yaw"] + spot.yaw + turn
        if not front_hits((x, y), yaw, table):
            continue
        chair = lay.add("chair", (float(x), float(y)), yaw, size=size, color=color, style=style,
                        facing=table["id"])
        if chair is not None:
            return chair
    return None


def front_hits(xy: tuple[float, float], yaw: float, table: dict, reach: float = 2.5) -> bool:
    """Whether the ray from ``xy`` along ``yaw`` meets ``table``'s footprint within ``reach`` metres."""
    c, s = math.cos(table["yaw"]), math.sin(table["yaw"])
    d = np.array(xy, float) - np.array(table["position"], float)
    o = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])          # ray origin, table frame
    r = np.array([math.cos(yaw - table["yaw"]), math.sin(yaw - table["yaw"])])
    half = np.array(table["size"][:2], float) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (-half - o) / r, (half - o) / r
    t_in = np.nanmax(np.minimum(t1, t2))
    t_out = np.nanmin(np.maximum(t1, t2))
    # Grazing a corner does not count: the ray must cross 15 cm of the table.
    return bool(t_out - max(t_in, 0.0) >= 0.15 and t_in <= reach)


# ---- snapshot points ---------------------------------------------------------------------------

def visible(lay: Layout, pts: np.ndarray, reach: float = 8.0, camera_z: float = 1.1,
            cell: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """Which floor objects each point (m, 2) sees: centre within ``reach`` and at least 0.8 m
    away, line of sight not cut by a floor object taller than the camera.

    Returns the (m, n) bool mask and the (n, 2) object centres it refers to.
    """
    objs = [o for o in lay.objects if o.get("on") is None]
    if not objs:
        return np.zeros((len(pts), 0), bool), np.zeros((0, 2))
    centers = np.array([o["position"] for o in objs], float)
    # Raster of the tall objects (cabinets, shelves): those hide what is behind them.
    nx, ny = int(math.ceil(lay.width / cell)), int(math.ceil(lay.depth / cell))
    tall = np.zeros((ny, nx), bool)
    gx, gy = np.meshgrid((np.arange(nx) + 0.5) * cell, (np.arange(ny) + 0.5) * cell)
    grid = np.stack([gx.ravel(), gy.ravel()], 1)
    blockers = [o for o in objs if o["size"][2] + (o.get("elevation") or 0.0) > camera_z + 0.1
                and o["category"] not in ("window", "door", "whiteboard", "tv")]
    if blockers:
        d = point_rect_distance(grid, np.array([o["position"] for o in blockers], float),
                                np.array([o["yaw"] for o in blockers], float),
                                np.array([o["size"][:2] for o in blockers], float) / 2.0)
        tall = (d.min(1) <= 0.0).reshape(ny, nx)
    vec = centers[None] - pts[:, None]                                   # (m, n, 2)
    dist = np.linalg.norm(vec, axis=-1)
    t = np.linspace(0.05, 0.85, 17)                                      # stop short of the target
    samples = pts[:, None, None] + vec[:, :, None] * t[None, None, :, None]   # (m, n, k, 2)
    ix = np.clip((samples[..., 0] / cell).astype(int), 0, nx - 1)
    iy = np.clip((samples[..., 1] / cell).astype(int), 0, ny - 1)
    clear = ~tall[iy, ix].any(-1)
    return (dist <= reach) & (dist >= 0.8) & clear, centers


def choose_points(lay: Layout, n: int, *, clearance: float = 0.45, min_sep: float = 2.0,
                  step: float = 0.2) -> list[tuple[float, float, float]]:
    """``n`` robot poses (x, y, yaw) in free space that see many objects, spread over the room.

    A point keeps ``clearance`` from every object the robot could hit and 0.5 m from the walls;
    its heading faces the objects it sees (view 0 of its sweep looks there). Fewer than n are
    returned only when the room has no more free space.
    """
    xs = np.arange(0.5 + step / 2, lay.width - 0.5, step)
    ys = np.arange(0.5 + step / 2, lay.depth - 0.5, step)
    gx, gy = np.meshgrid(xs, ys)
    cand = np.stack([gx.ravel(), gy.ravel()], 1)
    floor = [o for o in lay.objects if o.get("on") is None and (o.get("elevation") or 0.0) < 1.3]
    room = np.minimum(np.minimum(cand[:, 0], lay.width - cand[:, 0]), np.minimum(cand[:, 1], lay.depth - cand[:, 1]))
    free = room.copy()
    if floor:
        free = np.minimum(free, point_rect_distance(
            cand, np.array([o["position"] for o in floor], float), np.array([o["yaw"] for o in floor], float),
            np.array([o["size"][:2] for o in floor], float) / 2.0).min(1))
    keep = free >= clearance
    cand, free = cand[keep], free[keep]
    for swing in lay._swings:  # the robot does not park in a doorway
        keep = ~_inside(cand, swing)
        cand, free = cand[keep], free[keep]
    if len(cand) == 0:
        return []
    if len(cand) > 600:
        pick = np.sort(lay.rng.choice(len(cand), 600, replace=False))
        cand, free = cand[pick], free[pick]
    mask, centers = visible(lay, cand)
    seen = mask.sum(1).astype(float)
    # Furniture all around, not a wall filling half the views: count the 45° sectors (the
    # views of a sweep) holding furniture 1-7 m off, and those where a wall is nearer than
    # 1.6 m; and keep some space, as a chair back at 0.5 m fills a whole view.
    objs = [o for o in lay.objects if o.get("on") is None]
    furniture = np.array([o["category"] not in WALL_CATEGORIES for o in objs], bool)
    rel = centers[None] - cand[:, None]
    dist = np.linalg.norm(rel, axis=-1)
    sector = ((np.arctan2(rel[..., 1], rel[..., 0]) + math.pi) // (math.pi / 4)).astype(int) % 8
    counted = mask & furniture[None] & (dist >= 1.0) & (dist <= 7.0)
    filled = np.zeros((len(cand), 8), bool)
    rows = np.broadcast_to(np.arange(len(cand))[:, None], sector.shape)
    filled[rows[counted], sector[counted]] = True
    near_wall = (_wall_distance(lay, cand, 8) < 1.6).mean(1)
    score = (seen / max(seen.max(), 1.0) + 0.8 * filled.mean(1) - 0.8 * near_wall
             + 0.3 * np.minimum(free, 1.5) / 1.5)
    chosen: list[np.ndarray] = []
    sep = min_sep
    while len(chosen) < n and sep > 0.3:
        ok = np.ones(len(cand), bool)
        for p in chosen:
            ok &= np.linalg.norm(cand - p, axis=1) >= sep
        if not ok.any():
            sep *= 0.8
            continue
        chosen.append(cand[int(np.argmax(np.where(ok, score, -np.inf)))])
    out = []
    centers = np.array([o["position"] for o in lay.objects if o.get("on") is None], float)
    for p in chosen:
        near = centers[np.linalg.norm(centers - p, axis=1) < 8.0] if len(centers) else np.zeros((0, 2))
        yaw = facing(tuple(p), tuple(near.mean(0))) if len(near) else 0.0
        out.append((round(float(p[0]), 3), round(float(p[1]), 3),
                    round(wrap(yaw + float(lay.rng.normal(0.0, 0.2))), 4)))
    return out


def _wall_distance(lay: Layout, pts: np.ndarray, n: int) -> np.ndarray:
    """(m, n) distance from each point to the walls along n directions (the middle of each sector)."""
    a = (np.arange(n) + 0.5) * 2 * math.pi / n - math.pi
    dx, dy = np.cos(a)[None], np.sin(a)[None]
    x, y = pts[:, :1], pts[:, 1:]
    with np.errstate(divide="ignore"):
        tx = np.where(dx > 0, (lay.width - x) / dx, np.where(dx < 0, -x / dx, np.inf))
        ty = np.where(dy > 0, (lay.depth - y) / dy, np.where(dy < 0, -y / dy, np.inf))
    return np.minimum(tx, ty)


def _inside(pts: np.ndarray, rect: np.ndarray) -> np.ndarray:
    """(m,) bool: points inside the rectangle given by corners (4, 2)."""
    c = rect.mean(0)
    e0, e1 = rect[0] - rect[1], rect[1] - rect[2]
    h = np.array([np.linalg.norm(e0), np.linalg.norm(e1)]) / 2.0
    axes = np.stack([e0, e1]) / (2.0 * h[:, None])
    return np.all(np.abs((pts - c) @ axes.T) <= h, axis=1)
