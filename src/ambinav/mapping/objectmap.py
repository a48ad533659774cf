"""The object map (``objects.json``): the output of Level-1 and the input of every resolver.

Only ``id``, ``category`` and ``center`` are required per object; ``size``, ``yaw``, ``front``,
``color``, ``attributes``, ``score``, ``views`` and ``footprint`` are optional. Unknown fields
are kept in ``extra`` and written back. A top-level ``"sweeps"`` lists the sweep directories
the map was made from, relative to objects.json; ``load`` makes them usable from anywhere.

    omap = ObjectMap.load("out/objects.json")
    omap.by_id["chair7"].center      # array (3,), metres in the map frame
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ambinav.errors import InputError, NotFoundError
from ambinav.geometry.camera import Pose2D

_KNOWN = {"id", "category", "center", "size", "yaw", "front", "color", "attributes", "score",
          "views", "footprint"}


@dataclass
class ViewRef:
    """One appearance of an object: sweep (snapshot point) id, view index, box ``[x1, y1, x2, y2]``."""

    sweep: str
    view: int
    bbox: list[float]

    def to_dict(self) -> dict:
        return {"sweep": self.sweep, "view": self.view, "bbox": [round(float(v), 1) for v in self.bbox]}


@dataclass
class MapObject:
    """One physical object in the map frame.

    ``center`` is (3,) metres (z = 0 when the source gave only x, y); ``size`` is (3,) extents
    along the object's own axes after rotating by ``yaw``; ``front`` is the yaw (rad) of the
    direction the object faces (a chair's seat opening), when known.
    """

    id: str
    category: str
    center: np.ndarray
    size: np.ndarray | None = None
    yaw: float | None = None
    front: float | None = None
    color: str | None = None
    attributes: dict = field(default_factory=dict)
    score: float | None = None
    views: list[ViewRef] = field(default_factory=list)
    footprint: np.ndarray | None = None  # (m, 2) polygon in the map frame
    extra: dict = field(default_factory=dict)

    @property
    def xy(self) -> np.ndarray:
        return self.center[:2]

    @property
    def height(self) -> float | None:
        """Top of the object above the floor, when its size is known."""
        if self.size is None:
            return None
        return float(self.center[2] + self.size[2] / 2.0)

    def to_dict(self) -> dict:
        d = dict(self.extra)
        d.update({"id": self.id, "category": self.category,
                  "center": [round(float(v), 4) for v in self.center]})
        d["size"] = None if self.size is None else [round(float(v), 4) for v in self.size]
        d["yaw"] = None if self.yaw is None else round(float(self.yaw), 4)
        d["front"] = None if self.front is None else round(float(self.front), 4)
        d["color"] = self.color
        d["attributes"] = self.attributes
        d["score"] = None if self.score is None else round(float(self.score), 4)
        d["views"] = [v.to_dict() for v in self.views]
        if self.footprint is not None:
            d["footprint"] = [[round(float(x), 4), round(float(y), 4)] for x, y in self.footprint]
        return d

    @classmethod
    def from_dict(cls, d: dict, where: str) -> MapObject:
        if not isinstance(d, dict):
            raise InputError(f"{where}: expected an object, got {type(d).__name__}.")
        for key in ("id", "category", "center"):
            if key not in d or d[key] is None:
                raise InputError(f"{where}: missing required field {key!r}.")
        oid = str(d["id"]).strip()
        if not oid or not str(d["category"]).strip():
            raise InputError(f"{where}: 'id' and 'category' must not be empty.")
        where = f"{where} ({oid})"
        center = _vector(d["center"], (2, 3), f"{where}.center")
        if center.shape[0] == 2:
            center = np.array([center[0], center[1], 0.0])
        size = None if d.get("size") is None else _vector(d["size"], (2, 3), f"{where}.size")
        if size is not None and size.shape[0] == 2:
            size = np.array([size[0], size[1], 0.0])
        if size is not None and (size < 0).any():
            raise InputError(f"{where}.size: extents must not be negative, got {d['size']!r}.")
        views = []
        for j, v in enumerate(d.get("views") or []):
            try:
                ref = ViewRef(str(v["sweep"]), int(v["view"]), [float(x) for x in v["bbox"]])
            except (KeyError, TypeError, ValueError):
                ref = None
            if ref is None or len(ref.bbox) != 4 or not all(map(math.isfinite, ref.bbox)):
                raise InputError(f"{where}.views[{j}]: needs sweep, view and bbox [x1, y1, x2, y2].")
            views.append(ref)
        color, attributes = d.get("color"), d.get("attributes") or {}
        if color is not None and not isinstance(color, str):
            raise InputError(f"{where}.color: expected a colour name, got {color!r}.")
        if not isinstance(attributes, dict):
            raise InputError(f"{where}.attributes: expected an object of name: value, got {attributes!r}.")
        fp = None if d.get("footprint") is None else _polygon(d["footprint"], f"{where}.footprint")
        return cls(
            id=oid, category=str(d["category"]).strip().lower(), center=center, size=size,
            yaw=_opt_float(d.get("yaw"), f"{where}.yaw"), front=_opt_float(d.get("front"), f"{where}.front"),
            color=None if color is None else color.lower(),
            attributes=dict(attributes), score=_opt_float(d.get("score"), f"{where}.score"),
            views=views, footprint=fp, extra={k: v for k, v in d.items() if k not in _KNOWN},
        )


@dataclass
class SnapshotPoint:
    id: str
    pose: Pose2D

    def to_dict(self) -> dict:
        return {"id": self.id, "pose": [round(v, 4) for v in self.pose.as_list()]}


@dataclass
class ObjectMap:
    """All objects of a space, the snapshot points they were seen from, and warnings from mapping."""

    objects: list[MapObject] = field(default_factory=list)
    snapshot_points: list[SnapshotPoint] = field(default_factory=list)
    frame: str = "map"
    warnings: list[str] = field(default_factory=list)
    extra: dict = field(default_factory=dict)

    @property
    def by_id(self) -> dict[str, MapObject]:
        return {o.id: o for o in self.objects}

    def get(self, oid: str) -> MapObject:
        for o in self.objects:
            if o.id == oid:
                return o
        raise NotFoundError(f"there is no object {oid!r} in the map.")

    @property
    def categories(self) -> list[str]:
        return sorted({o.category for o in self.objects})

    def centers(self) -> np.ndarray:
        """(n, 3) object centres in the map frame."""
        return np.array([o.center for o in self.objects]).reshape(-1, 3)

    def viewpoint(self, sweep_id: str | None = None) -> Pose2D | None:
        """The pose of the named snapshot point, or of the first; None when the map has none."""
        for sp in self.snapshot_points:
            if sweep_id is None or sp.id == sweep_id:
                return sp.pose
        return None

    def to_dict(self) -> dict:
        d = dict(self.extra)
        d.update({"frame": self.frame, "snapshot_points": [s.to_dict() for s in self.snapshot_points],
                  "objects": [o.to_dict() for o in self.objects]})
        if self.warnings:
            d["warnings"] = list(self.warnings)
        return d

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(self.to_dict(), indent=1), encoding="utf-8")
        return path

    @classmethod
    def from_dict(cls, d: dict, where: str = "objects.json") -> ObjectMap:
        if not isinstance(d, dict) or not isinstance(d.get("objects"), list):
            raise InputError(f"{where}: expected an object with an 'objects' list.")
        objects = [MapObject.from_dict(o, f"{where}: objects[{i}]") for i, o in enumerate(d["objects"])]
        seen: set[str] = set()
        for o in objects:
            if o.id in seen:
                raise InputError(f"{where}: object id {o.id!r} appears twice.")
            seen.add(o.id)
        sps = []
        for i, s in enumerate(d.get("snapshot_points") or []):
            if not isinstance(s, dict) or "pose" not in s:
                raise InputError(f"{where}: snapshot_points[{i}] needs a pose [x, y, yaw].")
            sps.append(SnapshotPoint(str(s.get("id", f"p{i + 1}")),
                                     Pose2D.parse(s["pose"], f"{where}: snapshot_points[{i}].pose")))
        known = {"frame", "snapshot_points", "objects", "warnings"}
        return cls(objects, sps, str(d.get("frame", "map")), list(d.get("warnings") or []),
                   {k: v for k, v in d.items() if k not in known})

    @classmethod
    def load(cls, path: str | Path) -> ObjectMap:
        path = Path(path)
        if not path.is_file():
            raise NotFoundError(f"{path}: no such object map file.")
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except json.JSONDecodeError as e:
            raise InputError(f"{path}: not valid JSON ({e.msg} at line {e.lineno}).") from None
        except UnicodeDecodeError:
            raise InputError(f"{path}: not UTF-8 text.") from None
        omap = cls.from_dict(data, str(path))
        if "sweeps" in omap.extra:
            omap.extra["sweeps"] = _resolve_sweeps(omap.extra["sweeps"], path.parent)
        if "images" in omap.extra:  # an imported map's views (colour images only), beside it
            omap.extra["images"] = _resolve_sweeps(omap.extra["images"], path.parent, Path.is_file)
        return omap


def _resolve_sweeps(sweeps, base: Path, exists=Path.is_dir):
    """The map's ``"sweeps"`` (sweep directories, written relative to objects.json by ``ambinav
    map``) or ``"images"`` as paths usable from any working directory; entries not found there
    are kept as given."""
    if not isinstance(sweeps, list):
        return sweeps
    out = []
    for s in sweeps:
        p = Path(s) if isinstance(s, str) else None
        out.append(str(base / p) if p is not None and not p.is_absolute() and exists(base / p) else s)
    return out


def _vector(value, lengths: tuple[int, ...], where: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{where}: expected a list of numbers, got {value!r}.") from None
    if arr.shape[0] not in lengths or not np.all(np.isfinite(arr)):
        raise InputError(f"{where}: expected {' or '.join(map(str, lengths))} finite numbers, got {value!r}.")
    return arr


def _polygon(value, where: str) -> np.ndarray:
    """(n, 2) finite points, n >= 3."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = np.zeros((0,))
    if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) < 3 or not np.all(np.isfinite(arr)):
        raise InputError(f"{where}: expected a list of at least 3 [x, y] points, got {value!r}.")
    return arr


def _opt_float(value, where: str) -> float | None:
    if value is None:
        return None
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{where}: expected a number, got {value!r}.") from None
    if not math.isfinite(out):
        raise InputError(f"{where}: expected a finite number, got {value!r}.")
    return out
