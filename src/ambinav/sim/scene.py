"""Scene specs (``scene.json``, the simulator's input) and the category table.

    scene = load_scene("scenes/meeting-room-1.json")
    scene.object("chair-3").size          # [sx, sy, sz] metres, defaults filled in
    object_box(scene, "chair-3")          # (center (3,), size (3,), yaw) in the map frame

Conventions (map frame, metres, radians):

- ``position`` is the footprint centre on the floor, or on the object named by ``on``.
- ``size`` is the extent along the object's own x, y, z axes; its own x axis points at
  ``yaw`` and is the object's front (a chair's seat opening, a whiteboard's writing side,
  a monitor's screen). So a sofa is ``[depth, width, height]`` and a whiteboard
  ``[thickness, width, height]``.
- ``elevation`` lifts the object's bottom above its floor or support (a window's sill, a
  wall-mounted whiteboard); it defaults per category.
- Windows and doors sit in a wall: their ``position`` is a point on the room's boundary
  (within 0.2 m); validation moves it onto the wall and sets ``yaw`` to face into the room,
  and the box ``size[0]`` deep is centred on the wall's inner surface.

Validation raises ``InputError`` with one sentence naming the object and field at fault.
"""

from __future__ import annotations

import json
import math
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationError, field_validator, model_validator

from ambinav.errors import InputError, NotFoundError

ROBOT_RADIUS = 0.25  # m; a snapshot point needs this much free space around it
ROBOT_HEIGHT = 1.3  # m; objects whose bottom is higher do not block the robot
WALL_TOLERANCE = 0.2  # m; how far a window or door may sit from the boundary
OVERLAP_TOLERANCE = 0.005  # m; touching is allowed, interpenetration is not
IN_WALL = ("window", "door")  # openings in a wall; snapped onto it, facing into the room

# Named colours (linear-ish RGB in [0, 1]); dialogues use these words ("the red chair").
COLORS: dict[str, tuple[float, float, float]] = {
    "black": (0.06, 0.06, 0.07), "white": (0.90, 0.90, 0.88), "gray": (0.50, 0.50, 0.52),
    "light gray": (0.74, 0.74, 0.75), "dark gray": (0.25, 0.25, 0.27), "silver": (0.72, 0.74, 0.76),
    "red": (0.75, 0.10, 0.10), "orange": (0.92, 0.45, 0.08), "yellow": (0.95, 0.80, 0.15),
    "green": (0.15, 0.55, 0.20), "dark green": (0.08, 0.30, 0.12), "blue": (0.12, 0.30, 0.75),
    "light blue": (0.50, 0.72, 0.92), "navy": (0.08, 0.12, 0.35), "teal": (0.05, 0.50, 0.50),
    "purple": (0.45, 0.18, 0.60), "pink": (0.93, 0.55, 0.70), "brown": (0.40, 0.24, 0.12),
    "beige": (0.85, 0.76, 0.60), "wood": (0.66, 0.48, 0.30), "dark wood": (0.36, 0.22, 0.12),
    "cream": (0.93, 0.90, 0.80),
}
COLORS["grey"] = COLORS["gray"]
COLORS["light grey"] = COLORS["light gray"]
COLORS["dark grey"] = COLORS["dark gray"]


@dataclass(frozen=True)
class Category:
    """Defaults of one object category.

    size: (sx, sy, sz) along the object's own axes (x = front); colors: palette, first is the
    usual one; styles: first is the default; surface: fraction of the height where things can
    stand (None = nothing stands on it); wall: sits in or on a wall; elevation: default bottom
    height above the floor or support.
    """

    size: tuple[float, float, float]
    colors: tuple[str, ...]
    styles: tuple[str, ...] = ("default",)
    surface: float | None = None
    wall: bool = False
    elevation: float = 0.0
    style_sizes: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    style_surface: dict[str, float] = field(default_factory=dict)


CATEGORIES: dict[str, Category] = {
    "chair": Category((0.55, 0.55, 0.90), ("black", "blue", "red", "gray", "green", "orange", "wood"),
                      ("office", "four-leg", "high"), surface=0.53,
                      style_sizes={"four-leg": (0.50, 0.46, 0.85), "high": (0.45, 0.45, 1.05)},
                      style_surface={"four-leg": 0.55, "high": 0.755}),
    "table": Category((1.60, 0.80, 0.75), ("wood", "white", "dark wood", "gray"), ("rect", "round"),
                      surface=1.0, style_sizes={"round": (0.90, 0.90, 0.75)}),
    "desk": Category((0.70, 1.40, 0.75), ("white", "wood", "gray", "dark wood"), surface=1.0),
    "sofa": Category((0.90, 2.00, 0.85), ("gray", "blue", "beige", "brown", "green", "red"),
                     ("three-seat", "armchair"), surface=0.51,
                     style_sizes={"armchair": (0.85, 0.90, 0.85)}),
    "coffee table": Category((0.60, 1.10, 0.45), ("wood", "dark wood", "white", "black"), surface=1.0),
    "cabinet": Category((0.45, 0.90, 1.00), ("white", "gray", "wood", "light gray"), surface=1.0),
    "shelf": Category((0.35, 0.90, 1.80), ("wood", "white", "dark wood"), surface=1.0),
    "counter": Category((0.70, 2.40, 0.95), ("white", "gray", "wood", "dark wood"), surface=1.0),
    "whiteboard": Category((0.06, 1.80, 1.20), ("white",), ("wall", "stand"), wall=True,
                           elevation=0.85, style_sizes={"stand": (0.55, 1.60, 1.90)}),
    "window": Category((0.12, 1.40, 1.40), ("white", "gray", "black"), wall=True, elevation=0.90),
    "door": Category((0.08, 1.00, 2.15), ("wood", "white", "gray", "dark wood"), wall=True),
    "tv": Category((0.08, 1.20, 0.70), ("black",), ("wall", "stand"), wall=True, elevation=1.20,
                   style_sizes={"stand": (0.45, 1.20, 1.45)}),
    "umbrella": Category((0.30, 0.30, 0.95), ("black", "blue", "red", "navy", "green", "yellow")),
    "cup": Category((0.08, 0.08, 0.10), ("white", "red", "blue", "yellow", "green", "black")),
    "mug": Category((0.10, 0.08, 0.10), ("white", "red", "blue", "yellow", "black", "green")),
    "bottle": Category((0.07, 0.07, 0.24), ("blue", "green", "light blue", "red", "white")),
    "laptop": Category((0.25, 0.34, 0.22), ("silver", "black", "gray")),
    "monitor": Category((0.20, 0.56, 0.45), ("black", "silver")),
    "book": Category((0.22, 0.16, 0.04), ("red", "blue", "green", "yellow", "orange", "purple")),
    "backpack": Category((0.22, 0.32, 0.45), ("black", "blue", "red", "gray", "green", "orange")),
    "potted plant": Category((0.40, 0.40, 0.90), ("green",), ("floor", "small"),
                             style_sizes={"small": (0.18, 0.18, 0.30)}),
    "trash can": Category((0.32, 0.32, 0.50), ("gray", "black", "blue", "green")),
    "keyboard": Category((0.15, 0.44, 0.03), ("black", "white")),
    "lamp": Category((0.25, 0.25, 0.45), ("white", "black", "silver")),
}


class _Model(BaseModel):
    # Unknown fields are ignored on read and preserved on write (DESIGN.md).
    model_config = ConfigDict(extra="allow")


class Room(_Model):
    polygon: list[tuple[float, float]]
    height: float = 2.8
    floor: str = "wood"  # wood, carpet, tile
    wall_color: str = "cream"

    @field_validator("polygon")
    @classmethod
    def _polygon(cls, v):
        if len(v) < 3:
            raise ValueError("needs at least 3 corners")
        if not all(math.isfinite(c) for p in v for c in p):
            raise ValueError("corners must be finite numbers")
        if abs(_signed_area(np.asarray(v, float))) < 1e-6:
            raise ValueError("has zero area")
        return v

    @field_validator("height")
    @classmethod
    def _height(cls, v):
        if not (math.isfinite(v) and 1.5 <= v <= 20):
            raise ValueError("must be between 1.5 and 20 m")
        return v

    @field_validator("floor")
    @classmethod
    def _floor(cls, v):
        if v not in ("wood", "carpet", "tile"):
            raise ValueError("must be wood, carpet or tile")
        return v

    @field_validator("wall_color")
    @classmethod
    def _wall_color(cls, v):
        return _check_color(v)


class SceneObject(_Model):
    id: str
    category: str
    position: tuple[float, float]
    yaw: float = 0.0
    size: tuple[float, float, float] | None = None
    color: str | None = None
    style: str | None = None
    on: str | None = None
    elevation: float | None = None

    @field_validator("position")
    @classmethod
    def _finite_pos(cls, v):
        if not all(math.isfinite(c) for c in v):
            raise ValueError("must be finite numbers")
        return v

    @field_validator("yaw")
    @classmethod
    def _finite_yaw(cls, v):
        if not math.isfinite(v):
            raise ValueError("must be a finite number")
        return v

    @field_validator("size")
    @classmethod
    def _positive_size(cls, v):
        if v is not None and not all(math.isfinite(c) and 0.005 <= c <= 30 for c in v):
            raise ValueError("must be three positive extents in metres")
        return v

    @field_validator("color")
    @classmethod
    def _color(cls, v):
        return None if v is None else _check_color(v)

    @property
    def info(self) -> Category:
        return CATEGORIES[self.category]


class SnapshotPoint(_Model):
    id: str
    pose: tuple[float, float, float]

    @field_validator("pose", mode="before")
    @classmethod
    def _pose(cls, v):
        if isinstance(v, list | tuple) and len(v) == 2:
            v = [*v, 0.0]
        return v

    @field_validator("pose")
    @classmethod
    def _finite(cls, v):
        if not all(math.isfinite(c) for c in v):
            raise ValueError("must be finite numbers")
        return v


class SceneSpec(_Model):
    """A room, the objects in it and the robot's snapshot points (DESIGN.md ``scene.json``).

    After validation every object has its size, colour, style and elevation filled in.
    """

    name: str = "scene"
    seed: int | None = None
    room: Room
    objects: list[SceneObject] = []
    snapshot_points: list[SnapshotPoint] = []

    @classmethod
    def model_validate(cls, obj: Any, **kwargs) -> SceneSpec:
        """Like pydantic's, but every problem is one ``InputError`` naming the object and field."""
        try:
            return super().model_validate(obj, **kwargs)
        except ValidationError as e:
            raise InputError(_describe(e, obj)) from None

    @model_validator(mode="after")
    def _check(self) -> SceneSpec:
        _fill_defaults(self)
        _check_scene(self)
        return self

    @property
    def by_id(self) -> dict[str, SceneObject]:
        return {o.id: o for o in self.objects}

    def object(self, oid: str) -> SceneObject:
        for o in self.objects:
            if o.id == oid:
                return o
        raise NotFoundError(f"scene {self.name!r} has no object {oid!r}.")

    def point(self, pid: str) -> SnapshotPoint:
        for p in self.snapshot_points:
            if p.id == pid:
                return p
        raise NotFoundError(f"scene {self.name!r} has no snapshot point {pid!r}.")

    def to_dict(self) -> dict:
        return self.model_dump(mode="json")


def load_scene(path: str | Path) -> SceneSpec:
    """Read and validate a ``scene.json``."""
    path = Path(path)
    if not path.is_file():
        raise NotFoundError(f"{path}: no such scene file.")
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg}).") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text.") from None
    if not isinstance(raw, dict):
        raise InputError(f"{path}: expected a JSON object with room, objects and snapshot_points.")
    try:
        return SceneSpec.model_validate(raw)
    except InputError as e:
        raise InputError(f"{path}: {e}") from None


def save_scene(scene: SceneSpec | dict, path: str | Path) -> Path:
    """Write a scene spec (validated first when given as a dict)."""
    if isinstance(scene, dict):
        scene = SceneSpec.model_validate(scene)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(scene.to_dict(), indent=1), encoding="utf-8")
    return path


# --- geometry of a scene -------------------------------------------------------------------

def footprint(obj: SceneObject) -> np.ndarray:
    """(4, 2) corners of the object's footprint in the map frame, counter-clockwise."""
    sx, sy = obj.size[0] / 2.0, obj.size[1] / 2.0
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]])
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(obj.position)


def base_height(scene: SceneSpec, obj: SceneObject) -> float:
    """Height of the object's bottom above the floor (support surface plus elevation)."""
    z, seen, cur = 0.0, set(), obj
    while cur.on is not None:
        if cur.id in seen:
            raise InputError(f"object {obj.id!r}: field 'on' forms a cycle.")
        seen.add(cur.id)
        sup = scene.by_id[cur.on]
        z += cur.elevation or 0.0
        z += sup.size[2] * surface_fraction(sup)
        cur = sup
    return z + (cur.elevation or 0.0)


def surface_fraction(obj: SceneObject) -> float:
    """Where things stand on the object, as a fraction of its height (a chair's seat, a table's top)."""
    info = obj.info
    return info.style_surface.get(obj.style or "", info.surface or 1.0)


def object_box(scene: SceneSpec, oid: str) -> tuple[np.ndarray, np.ndarray, float]:
    """Ground-truth 3D box of an object: center (3,) in the map frame, size (3,), yaw."""
    o = scene.object(oid)
    z0 = base_height(scene, o)
    return np.array([o.position[0], o.position[1], z0 + o.size[2] / 2.0]), np.asarray(o.size, float), o.yaw


def as_scene(spec: dict | SceneSpec) -> SceneSpec:
    """A validated SceneSpec from a dict or a SceneSpec."""
    return spec if isinstance(spec, SceneSpec) else SceneSpec.model_validate(spec)


# --- validation ----------------------------------------------------------------------------

def _check_color(v: str) -> str:
    if v in COLORS or (isinstance(v, str) and len(v) == 7 and v.startswith("#")
                       and all(ch in "0123456789abcdefABCDEF" for ch in v[1:])):
        return v
    raise ValueError(f"unknown colour {v!r} (use a name such as red, blue, gray, wood, or #rrggbb)")


def color_rgb(name: str) -> tuple[float, float, float]:
    """RGB in [0, 1] of a colour name or ``#rrggbb``."""
    if name in COLORS:
        return COLORS[name]
    return tuple(int(name[i:i + 2], 16) / 255.0 for i in (1, 3, 5))  # type: ignore[return-value]


def _fill_defaults(scene: SceneSpec) -> None:
    ids: set[str] = set()
    for o in scene.objects:
        if o.id in ids:
            raise InputError(f"object {o.id!r}: field 'id' is used twice.")
        ids.add(o.id)
        if o.category not in CATEGORIES:
            raise InputError(f"object {o.id!r}: unknown category {o.category!r} "
                             f"(known: {', '.join(sorted(CATEGORIES))}).")
        info = o.info
        if o.style is None:
            o.style = info.styles[0]
        elif o.style not in info.styles:
            raise InputError(f"object {o.id!r}: unknown style {o.style!r} for a {o.category} "
                             f"(known: {', '.join(info.styles)}).")
        if o.size is None:
            o.size = info.style_sizes.get(o.style, info.size)
        if o.color is None:
            # Deterministic variety for hand-written scenes: the id picks from the palette.
            o.color = info.colors[zlib.crc32(o.id.encode()) % len(info.colors)]
        if o.elevation is None:
            o.elevation = info.elevation if (info.wall and o.style != "stand") else 0.0
    pids: set[str] = set()
    for p in scene.snapshot_points:
        if p.id in pids:
            raise InputError(f"snapshot point {p.id!r}: field 'id' is used twice.")
        pids.add(p.id)


def _check_scene(scene: SceneSpec) -> None:
    poly = np.asarray(scene.room.polygon, float)
    by_id = scene.by_id
    for o in scene.objects:
        if o.on is not None:
            if o.on not in by_id:
                raise InputError(f"object {o.id!r}: field 'on' names {o.on!r}, which is not in the scene.")
            sup = by_id[o.on]
            if sup.id == o.id or sup.info.surface is None:
                raise InputError(f"object {o.id!r}: field 'on' names {sup.id!r}, a {sup.category} "
                                 "that nothing can stand on.")
    for o in scene.objects:
        base_height(scene, o)  # cycles
    ccw = poly if _signed_area(poly) > 0 else poly[::-1]
    for o in scene.objects:
        if o.category in IN_WALL:
            d = _dist_to_boundary(np.asarray(o.position)[None], poly)[0]
            if d > WALL_TOLERANCE or not _points_in_polygon(np.asarray(o.position)[None], poly, 0.25)[0]:
                raise InputError(f"object {o.id!r}: a {o.category} must stand on a wall, but its "
                                 f"position {list(o.position)} is {d:.2f} m from the nearest wall.")
            # Snap onto the wall and face into the room, so its box is where it is drawn.
            edge, t = snap_to_wall(ccw, o.position)
            a, b = ccw[edge], ccw[(edge + 1) % len(ccw)]
            u = (b - a) / np.linalg.norm(b - a)
            p = a + u * t
            o.position = (round(float(p[0]), 6), round(float(p[1]), 6))
            o.yaw = round(math.atan2(u[0], -u[1]), 6)
    n = len(scene.objects)
    if n == 0:
        _check_points(scene, poly, np.zeros((0, 4, 2)), [])
        return
    fps = np.stack([footprint(o) for o in scene.objects])  # (n, 4, 2)
    z0 = np.array([base_height(scene, o) for o in scene.objects])
    z1 = z0 + np.array([o.size[2] for o in scene.objects])
    in_wall = np.array([o.category in IN_WALL for o in scene.objects])

    for i, o in enumerate(scene.objects):
        if in_wall[i]:
            continue
        if o.on is not None:
            sup = by_id[o.on]
            if not _points_in_rect(fps[i], footprint(sup), 0.02).all():
                raise InputError(f"object {o.id!r}: its footprint hangs off {sup.id!r}, the "
                                 f"{sup.category} it is on (field 'position').")
            continue
        inside = _points_in_polygon(fps[i], poly, OVERLAP_TOLERANCE)
        if not inside.all() or _points_in_rect(poly, fps[i], -OVERLAP_TOLERANCE).any():
            raise InputError(f"object {o.id!r}: its footprint at {list(o.position)} reaches outside "
                             "the room polygon (field 'position').")
    if z1.max() > scene.room.height + 1e-6:
        k = int(np.flatnonzero(z1 > scene.room.height + 1e-6)[0])
        raise InputError(f"object {scene.objects[k].id!r}: its top at {z1[k]:.2f} m is above the "
                         f"ceiling at {scene.room.height} m (field 'size').")

    # Pairwise overlap: footprints intersect AND the vertical ranges intersect. Objects `on`
    # another start at its surface, so a cup on a table only touches it.
    lo, hi = fps.min(axis=1), fps.max(axis=1)
    cand = np.argwhere(np.triu(
        (lo[:, None, 0] < hi[None, :, 0] - OVERLAP_TOLERANCE) & (lo[None, :, 0] < hi[:, None, 0] - OVERLAP_TOLERANCE)
        & (lo[:, None, 1] < hi[None, :, 1] - OVERLAP_TOLERANCE) & (lo[None, :, 1] < hi[:, None, 1] - OVERLAP_TOLERANCE)
        & (z0[:, None] < z1[None, :] - OVERLAP_TOLERANCE) & (z0[None, :] < z1[:, None] - OVERLAP_TOLERANCE), 1))
    is_window = np.array([o.category == "window" for o in scene.objects])
    def supports(o: SceneObject) -> set[str]:
        out, cur = set(), o
        while cur.on is not None:
            out.add(cur.on)
            cur = by_id[cur.on]
        return out

    for i, j in cand:
        if is_window[i] or is_window[j]:
            continue  # a window is an opening in the wall: furniture may stand below or before it
        a, b = scene.objects[i], scene.objects[j]
        if a.id in supports(b) or b.id in supports(a):
            continue  # a backpack on a chair's seat is inside the chair's box, not in the chair
        if _rects_overlap(fps[i], fps[j], OVERLAP_TOLERANCE):
            raise InputError(f"object {a.id!r} overlaps object {b.id!r} (field 'position').")
    _check_points(scene, poly, fps, [z0[i] < ROBOT_HEIGHT for i in range(n)])


def _check_points(scene: SceneSpec, poly: np.ndarray, fps: np.ndarray, blocks: list[bool]) -> None:
    for p in scene.snapshot_points:
        xy = np.asarray(p.pose[:2], float)
        if not _points_in_polygon(xy[None], poly, 0.0)[0]:
            raise InputError(f"snapshot point {p.id!r}: pose {list(p.pose)} is outside the room polygon.")
        dw = _dist_to_boundary(xy[None], poly)[0]
        if dw < ROBOT_RADIUS:
            raise InputError(f"snapshot point {p.id!r}: pose {list(p.pose)} is {dw:.2f} m from a wall, "
                             f"closer than the robot's radius {ROBOT_RADIUS} m.")
        for o, fp, blocking in zip(scene.objects, fps, blocks, strict=True):
            if not blocking or o.on is not None:
                continue
            d = _dist_point_rect(xy, fp)
            if d < ROBOT_RADIUS:
                where = "inside" if d <= 0 else f"{d:.2f} m from"
                raise InputError(f"snapshot point {p.id!r}: pose {list(p.pose)} is {where} object "
                                 f"{o.id!r} ({o.category}); the robot needs {ROBOT_RADIUS} m of free space.")


def snap_to_wall(poly: np.ndarray, xy) -> tuple[int, float]:
    """Nearest edge of a polygon (m, 2) to a point: (edge index, distance along it from its start)."""
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    L2 = np.maximum((ab ** 2).sum(1), 1e-12)
    t = np.clip(((np.asarray(xy, float) - a) * ab).sum(1) / L2, 0, 1)
    d = np.linalg.norm(a + t[:, None] * ab - np.asarray(xy, float), axis=1)
    i = int(np.argmin(d))
    return i, float(t[i] * math.sqrt(L2[i]))


def _signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _points_in_polygon(pts: np.ndarray, poly: np.ndarray, tol: float) -> np.ndarray:
    """(m,) bool: points inside the polygon, or within ``tol`` of its boundary."""
    x, y = pts[:, 0:1], pts[:, 1:2]
    x1, y1 = poly[:, 0][None], poly[:, 1][None]
    x2, y2 = np.roll(poly[:, 0], -1)[None], np.roll(poly[:, 1], -1)[None]
    crosses = (y1 > y) != (y2 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xint = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
    inside = (np.count_nonzero(crosses & (x < xint), axis=1) % 2) == 1
    return inside | (_dist_to_boundary(pts, poly) <= tol)


def _dist_to_boundary(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """(m,) distance of each point to the nearest polygon edge."""
    a, b = poly[None], np.roll(poly, -1, axis=0)[None]
    ab = b - a
    t = np.clip(np.sum((pts[:, None] - a) * ab, axis=2) / np.maximum(np.sum(ab * ab, axis=2), 1e-12), 0, 1)
    closest = a + t[..., None] * ab
    return np.linalg.norm(pts[:, None] - closest, axis=2).min(axis=1)


def _rect_frame(rect: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Center (2,), unit axes (2, 2) and half extents (2,) of a rectangle given by 4 corners."""
    c = rect.mean(axis=0)
    e0, e1 = rect[0] - rect[1], rect[1] - rect[2]
    h = np.array([np.linalg.norm(e0), np.linalg.norm(e1)]) / 2.0
    axes = np.stack([e0 / max(2 * h[0], 1e-12), e1 / max(2 * h[1], 1e-12)])
    return c, axes, h


def _points_in_rect(pts: np.ndarray, rect: np.ndarray, tol: float) -> np.ndarray:
    """(m,) bool: points inside the rectangle grown by ``tol`` (shrunk when negative)."""
    c, axes, h = _rect_frame(rect)
    local = np.abs((np.asarray(pts, float) - c) @ axes.T)
    return np.all(local <= h + tol, axis=1)


def _dist_point_rect(pt: np.ndarray, rect: np.ndarray) -> float:
    """Distance from a point to a rectangle (<= 0 inside)."""
    c, axes, h = _rect_frame(rect)
    q = np.abs(axes @ (pt - c)) - h
    return float(np.linalg.norm(np.maximum(q, 0)) + min(q.max(), 0.0))


def _rects_overlap(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """Separating-axis test for two rectangles; overlaps deeper than ``tol`` count."""
    for rect in (a, b):
        for axis in _rect_frame(rect)[1]:
            pa, pb = a @ axis, b @ axis
            if pa.max() <= pb.min() + tol or pb.max() <= pa.min() + tol:
                return False
    return True


def _describe(e: ValidationError, raw: Any) -> str:
    """One sentence for the first pydantic error, naming the object (by id) and the field."""
    err = e.errors()[0]
    loc = list(err["loc"])
    where = ".".join(str(p) for p in loc) or "scene"
    if len(loc) >= 2 and loc[0] in ("objects", "snapshot_points") and isinstance(loc[1], int):
        kind = "object" if loc[0] == "objects" else "snapshot point"
        try:
            ident = raw[loc[0]][loc[1]].get("id")
        except (AttributeError, IndexError, KeyError, TypeError):
            ident = None
        name = f"{kind} {ident!r}" if ident is not None else f"{loc[0]}[{loc[1]}]"
        field_name = ".".join(str(p) for p in loc[2:]) or "entry"
        where = f"{name}: field {field_name!r}"
    else:
        where = f"field {where!r}"
    if err["type"] == "missing":
        return f"{where} is missing."
    msg = err["msg"].removeprefix("Value error, ")
    return f"{where}: {msg}."
