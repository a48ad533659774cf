"""The object map as arrays, once per map, so every relation is a numpy expression over all objects.

    ix = MapIndex.build(omap, viewpoint)
    ix.center[ix.where(["chair"])]        # (k, 3) centres of the chairs, map frame
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ambinav.geometry.camera import Pose2D
from ambinav.language import lexicon as lx
from ambinav.mapping.objectmap import MapObject, ObjectMap

GAP_CACHE_MAX = 2000  # objects: above this the (n, n) gap matrix (32 MB) is computed per query instead

@dataclass
class MapIndex:
    """Per-object arrays, object count first. Frames: map (x east, y north, z up), metres, radians."""

    ids: list[str]
    cat: np.ndarray  # (n,) category strings
    center: np.ndarray  # (n, 3)
    size: np.ndarray  # (n, 3) extents along the object's axes; 0 where unknown
    has_size: np.ndarray  # (n,) bool
    yaw: np.ndarray  # (n,) box yaw, 0 where unknown
    front: np.ndarray  # (n,) facing yaw, NaN where unknown
    color: np.ndarray  # (n,) canonical colour family, "" where unknown
    color_name: np.ndarray  # (n,) the shade as stored ("navy", "light blue", "dark wood"), "" where unknown
    styles: list[set[str]]
    viewpoint: Pose2D | None
    objects: list[MapObject]
    omap: ObjectMap | None = None  # the source map: its outline (room polygon, occupancy map) for "corner"

    @classmethod
    def build(cls, omap: ObjectMap, viewpoint: Pose2D | None) -> MapIndex:
        objs = omap.objects
        n = len(objs)
        size = np.zeros((n, 3))
        has = np.zeros(n, bool)
        for i, o in enumerate(objs):
            if o.size is not None:
                size[i], has[i] = np.abs(o.size), True
        colors, names = [], []
        styles = []
        for o in objs:
            c = o.color or o.attributes.get("color") or o.attributes.get("colour") or o.extra.get("color")
            colors.append(color_family(c) if isinstance(c, str) and c.strip() else "")
            names.append(color_shade(c) if isinstance(c, str) and c.strip() else "")
            st = set(o.category.split()[:-1])
            for k, v in o.attributes.items():
                for val in v if isinstance(v, list) else [v]:
                    if isinstance(val, str) and k not in ("color", "colour"):
                        st.add(val.lower())
                    elif val is True:
                        st.add(k.lower())
            if isinstance(o.extra.get("style"), str):
                st.add(o.extra["style"].lower())
            styles.append(st)
        return cls(
            ids=[o.id for o in objs], cat=np.array([o.category for o in objs], dtype=object),
            center=np.array([o.center for o in objs], float).reshape(n, 3), size=size, has_size=has,
            yaw=np.array([o.yaw if o.yaw is not None else 0.0 for o in objs], float),
            front=np.array([o.front if o.front is not None else math.nan for o in objs], float),
            color=np.array(colors, dtype=object), color_name=np.array(names, dtype=object), styles=styles, viewpoint=viewpoint, objects=list(objs),
            omap=omap)

    def __post_init__(self):
        self.pos = {oid: i for i, oid in enumerate(self.ids)}
        self.n = len(self.ids)
        self.xy = self.center[:, :2]
        # objects of unknown size count as half a metre across (indoor things have some size)
        self.half = np.where(self.has_size[:, None], self.size[:, :2] / 2.0, 0.25)  # (n, 2)
        self.radius = self.half.min(axis=1)
        self.top = np.where(self.has_size, self.center[:, 2] + self.size[:, 2] / 2, self.center[:, 2])
        self.bottom = np.where(self.has_size, self.center[:, 2] - self.size[:, 2] / 2, self.center[:, 2])
        area = self.size[:, 0] * self.size[:, 1]
        self.volume = np.where(self.size[:, 2] > 0, area * self.size[:, 2], area)
        self.length = self.size[:, :2].max(axis=1)
        # a slab on a wall (whiteboard, window, screen) is as wide as it is long: its thickness is not its width
        thin = self.size[:, :2].min(axis=1)
        self.width = np.where(self.has_size & (thin < 0.15), self.length, thin)
        self.flat = bool(np.all(self.center[:, 2] == 0) and not self.has_size.any())
        cats = self.cat.astype(str) if self.n else np.zeros(0, str)
        names, inverse = np.unique(cats, return_inverse=True)
        # category -> ascending object indices; every category lookup of a turn is a dict hit
        order = np.argsort(inverse, kind="stable")
        bounds = np.searchsorted(inverse[order], np.arange(len(names) + 1))
        self.by_cat = {str(c): order[bounds[k]:bounds[k + 1]] for k, c in enumerate(names)}
        self.memo: dict = {}  # per-map derived values (category statistics, size classes)
        self._gap_all: np.ndarray | None = None

    def where(self, categories) -> np.ndarray:
        """Indices of the objects whose category is one of ``categories`` (ascending)."""
        if isinstance(categories, str):
            categories = [categories]
        parts = [self.by_cat[c] for c in dict.fromkeys(categories) if c in self.by_cat]
        if not parts:
            return np.zeros(0, int)
        return parts[0] if len(parts) == 1 else np.sort(np.concatenate(parts))

    def mask(self, categories) -> np.ndarray:
        """``(n,)`` bool: the object's category is one of ``categories``."""
        key = ("mask", tuple(categories))
        if key not in self.memo:
            m = np.zeros(self.n, bool)
            m[self.where(categories)] = True
            self.memo[key] = m
        return self.memo[key]

    def counts(self) -> dict[str, int]:
        return {c: len(v) for c, v in self.by_cat.items()}

    def category_volume(self, cat: str) -> float:
        """Mean box volume of a category (m^3; footprint area when heights are unknown)."""
        key = ("volume", cat)
        if key not in self.memo:
            members = self.by_cat.get(cat)
            self.memo[key] = float(self.volume[members].mean()) if members is not None and len(members) else 0.0
        return self.memo[key]

    def room_corners(self) -> np.ndarray:
        """``(k, 2)`` corners of the room (see ``ambinav.grounding.room``), computed once per map."""
        if "corners" not in self.memo:
            from ambinav.grounding.room import room_corners

            omap = self.omap if self.omap is not None else ObjectMap(self.objects)
            self.memo["corners"], self.memo["corners_from"] = room_corners(omap)
        return self.memo["corners"]

    def warm(self, max_objects: int = GAP_CACHE_MAX) -> MapIndex:
        """Compute the pairwise footprint gaps once (``(n, n)``, when n <= max_objects) for fast turns."""
        if self._gap_all is None and 0 < self.n <= max_objects:
            every = np.arange(self.n)
            # in row blocks: the (k, n, 2) temporaries stay small
            self._gap_all = np.concatenate([self._gap(every[i:i + 256], every)
                                            for i in range(0, self.n, 256)])
        return self

    # -- geometry --------------------------------------------------------------------------
    def to_local(self, P: np.ndarray, anchors: np.ndarray, use_front: bool = False) -> np.ndarray:
        """Points ``P (k, 2)`` in each anchor's frame: ``(k, m, 2)``; x along the anchor's yaw (or front)."""
        ang = np.where(np.isnan(self.front[anchors]), self.yaw[anchors], self.front[anchors]) \
            if use_front else self.yaw[anchors]
        c, s = np.cos(ang), np.sin(ang)
        d = P[:, None, :] - self.xy[anchors][None, :, :]
        return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)

    def gap(self, P: np.ndarray, A: np.ndarray) -> np.ndarray:
        """Approximate free distance between footprints, ``(len(P), len(A))`` metres; inf for i == a."""
        if len(P) == 0 or len(A) == 0:
            return np.zeros((len(P), len(A)))
        if self._gap_all is not None:
            return self._gap_all[np.asarray(P)[:, None], np.asarray(A)[None, :]]
        return self._gap(P, A)

    def _gap(self, P: np.ndarray, A: np.ndarray) -> np.ndarray:
        d_pa = _rect_dist(self.to_local(self.xy[P], A), self.half[A][None]) - self.radius[P][:, None]
        d_ap = (_rect_dist(self.to_local(self.xy[A], P), self.half[P][None]) - self.radius[A][:, None]).T
        g = np.maximum(np.minimum(d_pa, d_ap), 0.0)
        g[P[:, None] == A[None, :]] = np.inf
        return g

    def viewer_frame(self, P: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """(forward, left) coordinates of objects ``P`` in the viewer's frame, or None with no viewer."""
        vp = self.viewpoint
        if vp is None:
            return None
        d = self.xy[P] - (vp.x, vp.y)
        c, s = math.cos(vp.yaw), math.sin(vp.yaw)
        return c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]

    def bearing(self, P: np.ndarray) -> np.ndarray | None:
        """Angle of each object left of the viewer's heading (rad, CCW positive), or None."""
        f = self.viewer_frame(P)
        return None if f is None else np.arctan2(f[1], f[0])

    def side_bearing(self, P: np.ndarray) -> np.ndarray | None:
        """How far left of the viewer's heading each of P is (rad, in [-pi/2, pi/2]), or None.

        Things behind the viewer count by their side, not by the bearing's wrap at +-180 degrees:
        a door straight behind is in the middle, not the rightmost (``atan2(left, |forward|)``).
        """
        f = self.viewer_frame(P)
        return None if f is None else np.arctan2(f[1], np.abs(f[0]))

    def viewer_dist(self, P: np.ndarray) -> np.ndarray | None:
        vp = self.viewpoint
        if vp is None:
            return None
        return np.maximum(np.hypot(self.xy[P, 0] - vp.x, self.xy[P, 1] - vp.y) - self.radius[P], 0)


def color_shade(name: str) -> str:
    """A colour name as said and stored, spelled one way: 'Light-Grey' -> 'light gray'."""
    words = name.strip().lower().replace("-", " ").split()
    return " ".join("gray" if w == "grey" else w for w in words)


def color_family(name: str) -> str:
    """The canonical colour of a stored name: 'grey' -> 'gray', 'light gray' and 'navy blue' -> their last word's."""
    low = name.strip().lower().replace("-", " ")
    if low in lx.COLORS and low not in ("dark", "light", "dark colored", "light colored"):
        return lx.COLORS[low]
    last = low.split()[-1]
    return lx.COLORS.get(last, low) if last not in ("dark", "light") else low


def _rect_dist(local: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance from local points ``(k, m, 2)`` to centred rectangles with half extents ``(1|k, m, 2)``."""
    q = np.maximum(np.abs(local) - half, 0.0)
    return np.hypot(q[..., 0], q[..., 1])
