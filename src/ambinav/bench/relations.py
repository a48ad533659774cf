"""Ground-truth spatial relations over a scene spec: the geometry behind every dialogue turn.

    g = SceneGeometry.from_scene(scene, viewpoint=(4.0, 3.2, 0.0))
    g.filter_set(Constraint("left_of", anchor="door-1"), ["chair-1", "chair-4", "chair-9"])
    # -> ["chair-4"] or None when some chair is too close to the line to say

Every relation is decided with a margin: when a candidate sits too close to the boundary
(a chair almost straight ahead of the door, two chairs almost as close to the whiteboard)
the relation is *unusable* for that candidate set and the generator does not say it. So the
candidate sets in a dataset hold under any sensible reading of the words and under the
small position errors of a real map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ambinav.sim.scene import COLORS, SceneSpec, as_scene, base_height, footprint

# Margins (metres, degrees) that make a relation clear enough to say.
NEAR_IN, NEAR_OUT = 0.6, 1.5  # gap to the anchor: "next to" <= NEAR_IN, clearly not >= NEAR_OUT
SUPERLATIVE_MARGIN = 0.35  # the winner is closer (or farther) than the runner-up by this much,
SUPERLATIVE_SHARE = 0.12  # ... and by this share of the larger distance (far off, 0.4 m is hard to see)
SIDE_MIN_DEG, SIDE_MAX_DEG = 8.0, 150.0  # "left of X": bearing this far from X, not behind
SIDE_MIN_LATERAL = 0.3  # ... and this far sideways from the line of sight to X
ORDER_MIN_DEG = 9.0  # neighbours in a left-to-right order differ by this much bearing
HEIGHT_GAP = 0.12  # "the high chair": its top is this much above every other's
AREA_RATIO = 1.6  # "the big table": footprint area this many times every other's
COLOR_DELTA_E = 40.0  # colours closer than this (CIELAB ΔE) could be mistaken for each other
SQUARE_MAX, OBLONG_MIN = 1.15, 1.4  # long side / short side of a "square" and of a "rectangular" top
# Things whose look is not their colour: a window shows the outdoors through its glass, so
# "the black window" (its frame) is not what a person looking at the room would say.
UNCOLORED = ("window",)

# Colour words people use; the scene's finer names ("dark wood", "cream") are not said.
SPOKEN_COLORS = ("black", "white", "gray", "red", "orange", "yellow", "green", "blue", "purple",
                 "pink", "brown")


@dataclass(frozen=True)
class Constraint:
    """One thing a speaker can say about the target.

    kind: ``color``, ``tall``, ``big``, ``small``, ``shape``, ``near``, ``left_of``, ``right_of``,
    ``on``, ``near_any`` (filters), ``closest``, ``farthest``, ``closest_any``, ``nth_left``,
    ``nth_right`` (superlatives over a set). The ``_any`` kinds take a category as ``value``
    and mean the nearest object of it ("the chair by a window").
    """

    kind: str
    anchor: str | None = None  # scene id of the anchor object
    value: str | int | None = None  # colour name, or n of "n-th from the left"

    @property
    def superlative(self) -> bool:
        return self.kind in SUPERLATIVES

    def to_dict(self) -> dict:
        d: dict = {"kind": self.kind}
        if self.anchor is not None:
            d["anchor"] = self.anchor
        if self.value is not None:
            d["value"] = self.value
        return d


FILTERS = ("color", "tall", "big", "small", "shape", "near", "left_of", "right_of", "on", "near_any")
SUPERLATIVES = ("closest", "farthest", "closest_any", "nth_left", "nth_right")


@dataclass
class SceneGeometry:
    """Arrays over the scene's objects (row i = ``ids[i]``) and the speaker's viewpoint."""

    ids: list[str]
    category: list[str]
    color: list[str | None]
    style: list[str | None]
    on: list[str | None]
    xy: np.ndarray  # (n, 2) footprint centres, map frame
    corners: np.ndarray  # (n, 4, 2) footprints
    top: np.ndarray  # (n,) height of the top above the floor
    area: np.ndarray  # (n,) footprint area
    viewpoint: np.ndarray | None = None  # (3,) x, y, yaw
    shape: list[str | None] = field(default_factory=list)  # "round", "square", "rect" or None (unclear)
    index: dict[str, int] = field(default_factory=dict)
    groups: dict[str, list[str]] = field(default_factory=dict)  # category -> ids a speaker can see
    _gaps: dict[str, np.ndarray] = field(default_factory=dict, repr=False)  # anchor -> (n,) gaps

    def set_observable(self, ids) -> None:
        """Restrict the ``_any`` anchors to objects the speaker can see."""
        self.groups = {}
        for oid in ids:
            self.groups.setdefault(self.category[self.index[oid]], []).append(oid)

    @classmethod
    def from_scene(cls, scene: SceneSpec | dict, viewpoint=None) -> SceneGeometry:
        sc = as_scene(scene)
        objs = sc.objects
        corners = np.array([footprint(o) for o in objs]).reshape(-1, 4, 2)
        top = np.array([base_height(sc, o) + o.size[2] for o in objs])
        g = cls([o.id for o in objs], [o.category for o in objs], [o.color for o in objs],
                [o.style for o in objs], [o.on for o in objs], np.array([o.position for o in objs], float).reshape(-1, 2),
                corners, top, np.array([_top_area(o.style, o.size) for o in objs]),
                None if viewpoint is None else np.asarray(viewpoint, float))
        g.index = {oid: i for i, oid in enumerate(g.ids)}
        g.shape = [_shape(o.style, o.size) for o in objs]
        g.set_observable(g.ids)
        return g

    def with_viewpoint(self, viewpoint) -> SceneGeometry:
        return SceneGeometry(self.ids, self.category, self.color, self.style, self.on, self.xy,
                             self.corners, self.top, self.area, np.asarray(viewpoint, float), self.shape,
                             self.index, self.groups, self._gaps)

    def rows(self, ids) -> np.ndarray:
        return np.array([self.index[i] for i in ids], int)

    # --- distances and bearings --------------------------------------------------------

    def gaps(self, ids, anchor: str) -> np.ndarray:
        """(m,) edge-to-edge distance on the floor between each object's footprint and the anchor's."""
        if anchor not in self._gaps:
            a = self.corners[self.index[anchor]]  # (4, 2)
            b = self.corners  # (n, 4, 2)
            # two disjoint rectangles are closest at a corner of one of them
            b_to_a = _points_to_rects(b.reshape(-1, 2), a[None]).reshape(-1, 4).min(axis=1)
            a_to_b = _points_to_rects(a, b).min(axis=0)
            self._gaps[anchor] = np.minimum(b_to_a, a_to_b)
        return self._gaps[anchor][self.rows(ids)]

    def centre_distances(self, ids, anchor: str) -> np.ndarray:
        return np.linalg.norm(self.xy[self.rows(ids)] - self.xy[self.index[anchor]], axis=1)

    def group_distances(self, ids, category: str) -> tuple[np.ndarray, np.ndarray]:
        """(gaps, centre distances), each (m,), to the nearest seen object of ``category``."""
        members = self.groups.get(category, [])
        gaps = np.min([self.gaps(ids, a) for a in members], axis=0)
        centres = np.min([self.centre_distances(ids, a) for a in members], axis=0)
        return gaps, centres

    def bearings(self, ids) -> np.ndarray:
        """(m,) direction (rad) of each object's centre as seen from the viewpoint."""
        d = self.xy[self.rows(ids)] - self.viewpoint[:2]
        return np.arctan2(d[:, 1], d[:, 0])

    # --- relations -------------------------------------------------------------------

    def filter_set(self, c: Constraint, ids: list[str]) -> list[str] | None:
        """The members of ``ids`` the constraint keeps, or None when it is unclear for some member."""
        ids = [i for i in ids if i != c.anchor]
        if c.kind.endswith("_any"):
            ids = [i for i in ids if i not in self.groups.get(str(c.value), [])]
            if not self.groups.get(str(c.value)):
                return None
        if not ids:
            return None
        r = self.rows(ids)
        if c.kind == "color":
            if c.value not in SPOKEN_COLORS or any(self.category[i] in UNCOLORED for i in r):
                return None
            same = np.array([self.color[i] == c.value for i in r])
            known = np.array([self.color[i] in COLORS for i in r])
            dist = np.full(len(r), np.inf)
            dist[known] = color_delta_e([self.color[i] for i in r[known]], c.value)
            if np.any(~same & (dist < COLOR_DELTA_E)):
                return None
            keep = same
        elif c.kind == "shape":
            shapes = [self.shape[i] for i in r]
            if None in shapes:  # a top that is neither clearly square nor clearly oblong
                return None
            keep = np.array([sh == c.value for sh in shapes])
        elif c.kind == "near_any":
            g, _ = self.group_distances(ids, str(c.value))
            if np.any((g > NEAR_IN) & (g < NEAR_OUT)):
                return None
            keep = g <= NEAR_IN
        elif c.kind in ("tall", "big", "small"):
            values = self.top[r] if c.kind == "tall" else self.area[r]
            keep = _split(values, c.kind)
            if keep is None:
                return None
        elif c.kind == "near":
            g = self.gaps(ids, c.anchor)
            if np.any((g > NEAR_IN) & (g < NEAR_OUT)):
                return None
            keep = g <= NEAR_IN
        elif c.kind in ("left_of", "right_of"):
            if self.viewpoint is None:
                return None
            side = self._sides(ids, c.anchor)
            if side is None:
                return None
            keep = side > 0 if c.kind == "left_of" else side < 0
        elif c.kind == "on":
            keep = np.array([self.on[i] == c.anchor for i in r])
        else:
            raise ValueError(f"{c.kind} is not a filter")
        return [oid for oid, k in zip(ids, keep, strict=True) if k]

    def pick(self, c: Constraint, ids: list[str]) -> str | None:
        """The single member of ``ids`` a superlative names, or None when it is not clear."""
        ids = [i for i in ids if i != c.anchor]
        if c.kind == "closest_any":
            ids = [i for i in ids if i not in self.groups.get(str(c.value), [])]
            if not self.groups.get(str(c.value)):
                return None
        if len(ids) < 2:
            return None
        if c.kind in ("closest", "farthest", "closest_any"):
            sign = -1.0 if c.kind == "farthest" else 1.0
            winners = set()
            dists = (self.group_distances(ids, str(c.value)) if c.kind == "closest_any"
                     else (self.centre_distances(ids, c.anchor), self.gaps(ids, c.anchor)))
            for d in dists:
                order = np.argsort(sign * d)
                a, b = d[order[0]], d[order[1]]
                if abs(b - a) < max(SUPERLATIVE_MARGIN, SUPERLATIVE_SHARE * max(a, b)):
                    return None
                winners.add(ids[order[0]])
            return winners.pop() if len(winners) == 1 else None
        if c.kind in ("nth_left", "nth_right"):
            if self.viewpoint is None:
                return None
            order = self._left_to_right(ids)
            if order is None:
                return None
            n = int(c.value)
            if not 1 <= n <= len(order):
                return None
            return order[n - 1] if c.kind == "nth_left" else order[-n]
        raise ValueError(f"{c.kind} is not a superlative")

    def holds(self, c: Constraint, target: str, ids: list[str]) -> list[str] | None:
        """The subset of ``ids`` left after saying ``c``, when that is clear and keeps ``target``."""
        if c.superlative:
            got = self.pick(c, ids)
            return [got] if got == target else None
        kept = self.filter_set(c, ids)
        return kept if kept is not None and target in kept else None

    def _sides(self, ids, anchor: str) -> np.ndarray | None:
        """+1 left of the anchor as seen from the viewpoint, -1 right; None if any is unclear."""
        v = self.viewpoint[:2]
        to_anchor = self.xy[self.index[anchor]] - v
        rng = np.linalg.norm(to_anchor)
        if rng < 0.5:
            return None
        d = self.xy[self.rows(ids)] - v
        delta = np.degrees(_wrap(np.arctan2(d[:, 1], d[:, 0]) - math.atan2(to_anchor[1], to_anchor[0])))
        lateral = (to_anchor[0] * d[:, 1] - to_anchor[1] * d[:, 0]) / rng  # signed offset from the sight line
        clear = (np.abs(delta) >= SIDE_MIN_DEG) & (np.abs(delta) <= SIDE_MAX_DEG) & (np.abs(lateral) >= SIDE_MIN_LATERAL)
        # The other reading: by the speaker's own left and right, without turning to the anchor
        # (an anchor off to the side or behind); the side is said only where both agree.
        own = np.degrees(self._side_bearings(ids) - self._side_bearings([anchor])[0])
        clear &= (np.sign(own) == np.sign(delta)) & (np.abs(own) >= SIDE_MIN_DEG)
        if not np.all(clear):
            return None
        return np.sign(delta)

    def _side_bearings(self, ids) -> np.ndarray:
        """(m,) how far left of the speaker's heading each object is, folded so that things behind
        count by their side: atan2(left, |forward|) in the viewpoint's frame, rad."""
        v = self.viewpoint
        d = self.xy[self.rows(ids)] - v[:2]
        c, s = math.cos(v[2]), math.sin(v[2])
        forward, left = d[:, 0] * c + d[:, 1] * s, -d[:, 0] * s + d[:, 1] * c
        return np.arctan2(left, np.abs(forward))

    def _left_to_right(self, ids) -> list[str] | None:
        """``ids`` ordered from the viewer's left to right, or None when the order is unclear."""
        b = self.bearings(ids)
        ref = math.atan2(*np.sin(b).sum(keepdims=True), *np.cos(b).sum(keepdims=True))
        rel = np.degrees(_wrap(b - ref))
        if np.ptp(rel) > 120.0:
            return None
        order = np.argsort(-rel)  # larger bearing = further left (counter-clockwise)
        if np.any(np.diff(-rel[order]) < ORDER_MIN_DEG):
            return None
        return [ids[i] for i in order]


def color_delta_e(names: list[str], ref: str) -> np.ndarray:
    """(m,) CIELAB ΔE between named colours and ``ref`` (RGB distance misjudges gray vs purple)."""
    import cv2

    rgb = np.array([COLORS[n] for n in names] + [COLORS[ref]], np.float32).reshape(1, -1, 3)
    lab = cv2.cvtColor(rgb, cv2.COLOR_RGB2Lab)[0]
    return np.linalg.norm(lab[:-1] - lab[-1], axis=1)


def _top_area(style: str | None, size) -> float:
    """Footprint area in m²: a round top (the simulator draws it with diameter = the shorter
    side) covers pi/4 of its bounding square, so "the big table" compares what is seen."""
    if style == "round":
        return math.pi / 4 * min(size[0], size[1]) ** 2
    return size[0] * size[1]


def _shape(style: str | None, size) -> str | None:
    """A table top's shape as a person names it: round, square, rect (oblong), None if unclear
    (a 1.3:1 top) or not a shaped thing. "Rectangular" is not said of a square top."""
    if style == "round":
        return "round"
    if style != "rect":
        return None
    ratio = max(size[0], size[1]) / max(min(size[0], size[1]), 1e-9)
    return "square" if ratio <= SQUARE_MAX else "rect" if ratio >= OBLONG_MIN else None


def _split(values: np.ndarray, kind: str) -> np.ndarray | None:
    """Members that are clearly taller/bigger (or smaller) than all the others, or None."""
    order = np.sort(values)
    if len(values) < 2:
        return None
    # the widest gap in the sorted values splits the set in two
    if kind == "tall":
        gaps = np.diff(order)
        ok = gaps >= HEIGHT_GAP
    else:
        ratio = order[1:] / np.maximum(order[:-1], 1e-9)
        gaps, ok = ratio, ratio >= AREA_RATIO
    if not ok.any():
        return None
    k = int(np.argmax(np.where(ok, gaps, -np.inf)))
    threshold = (order[k] + order[k + 1]) / 2.0
    keep = values < threshold if kind == "small" else values > threshold
    # "a big table" singles out the few that stand out, not most of them
    return keep if keep.sum() <= len(values) / 2 else None


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _points_to_rects(points: np.ndarray, rects: np.ndarray) -> np.ndarray:
    """Distance (p, m) from points (p, 2) to rectangles (m, 4, 2) given by their corners; 0 inside."""
    c = rects.mean(axis=1)  # (m, 2)
    e = np.stack([rects[:, 0] - rects[:, 1], rects[:, 1] - rects[:, 2]], axis=1)  # (m, 2 axes, 2)
    length = np.linalg.norm(e, axis=2)  # (m, 2)
    axes = e / np.maximum(length, 1e-12)[..., None]
    local = np.einsum("pmj,maj->pma", points[:, None, :] - c[None], axes)
    q = np.abs(local) - length[None] / 2.0
    return np.linalg.norm(np.maximum(q, 0.0), axis=-1)
