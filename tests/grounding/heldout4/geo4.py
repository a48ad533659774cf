"""Expected candidate sets by geometry over an object map, for the held-out corpus (never by a resolver).

    room = Geo(ObjectMap.load("maps/library.json"))
    room.closest(room.cat("chair"), "window1")      # {"armchair..."}: raises Unclear when the margin is thin

Every helper takes a set of ids and returns the subset a person looking at the room from the robot's
viewpoint would pick. Each one checks that its answer is clear (a margin in metres or degrees between
what is picked and what is not) and raises ``Unclear`` otherwise, so that an utterance whose meaning
depends on a hair's breadth never enters the corpus.
"""

from __future__ import annotations

import math

import numpy as np

from ambinav.mapping.objectmap import MapObject, ObjectMap


class Unclear(ValueError):
    """The geometry does not single out an answer a person would agree on."""


def _rect(o: MapObject) -> np.ndarray:
    """(4, 2) footprint corners in the map frame (a 0.1 m square when the size is unknown)."""
    sx, sy = (0.1, 0.1) if o.size is None else (max(o.size[0], 0.02), max(o.size[1], 0.02))
    c, s = math.cos(o.yaw or 0.0), math.sin(o.yaw or 0.0)
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) / 2.0
    return o.xy + local @ np.array([[c, s], [-s, c]])


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-12), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def _inside(p: np.ndarray, rect: np.ndarray, tol: float = 0.0) -> bool:
    """Point p (2,) inside the rectangle (4, 2), grown by tol metres."""
    c = rect.mean(axis=0)
    u, v = rect[0] - rect[1], rect[0] - rect[3]  # the two side vectors
    d = p - c
    return (abs(np.dot(d, u)) / np.linalg.norm(u) <= np.linalg.norm(u) / 2 + tol
            and abs(np.dot(d, v)) / np.linalg.norm(v) <= np.linalg.norm(v) / 2 + tol)


def box_dist(a: MapObject, b: MapObject) -> float:
    """2D gap between two footprints (0 when they touch or overlap), metres."""
    ra, rb = _rect(a), _rect(b)
    if any(_inside(p, rb) for p in ra) or any(_inside(p, ra) for p in rb):
        return 0.0
    return min(min(_seg_dist(p, rb[i], rb[(i + 1) % 4]) for p in ra for i in range(4)),
               min(_seg_dist(p, ra[i], ra[(i + 1) % 4]) for p in rb for i in range(4)))


class Geo:
    """Geometry over one map, seen from its first snapshot point."""

    def __init__(self, omap: ObjectMap):
        self.omap = omap
        self.o = omap.by_id
        self.vp = omap.viewpoint()

    # --- basics --------------------------------------------------------------------------
    def cat(self, *cats: str) -> set[str]:
        return {o.id for o in self.omap.objects if o.category in cats}

    def color(self, ids, *colors: str) -> set[str]:
        return {i for i in ids if self.o[i].color in colors}

    def not_color(self, ids, *colors: str) -> set[str]:
        return {i for i in ids if self.o[i].color not in colors}

    def robot_xy(self, oid: str) -> np.ndarray:
        """(forward, left) metres of the object's centre in the robot's frame."""
        x, y, yaw = self.vp.x, self.vp.y, self.vp.yaw
        d = self.o[oid].xy - np.array([x, y])
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    def bearing(self, oid: str) -> float:
        """Degrees from the robot's heading, positive to its left."""
        f, l_ = self.robot_xy(oid)
        return math.degrees(math.atan2(l_, f))

    def range(self, oid: str) -> float:
        return float(np.linalg.norm(self.robot_xy(oid)))

    def dist(self, a: str, b: str) -> tuple[float, float]:
        """(centre distance, footprint gap) between two objects, metres."""
        return float(np.linalg.norm(self.o[a].xy - self.o[b].xy)), box_dist(self.o[a], self.o[b])

    @staticmethod
    def _one(ids) -> str:
        ids = list(ids)
        if len(ids) != 1:
            raise Unclear(f"expected one object, got {sorted(ids)}")
        return ids[0]

    # --- closest, farthest, ordinals by distance -----------------------------------------
    def _rank(self, ids, key, margin: float, n: int = 0, reverse: bool = False) -> set[str]:
        ranked = sorted(ids, key=key, reverse=reverse)
        if n >= len(ranked):
            raise Unclear(f"no rank {n + 1} among {sorted(ids)}")
        vals = [key(i) for i in ranked]
        gaps = [abs(vals[n] - vals[j]) for j in (n - 1, n + 1) if 0 <= j < len(vals)]
        if gaps and min(gaps) < margin:
            raise Unclear(f"rank {n + 1} of {ranked} by a margin of {min(gaps):.2f}")
        return {ranked[n]}

    def closest(self, ids, anchor: str, n: int = 0, margin: float = 0.3, reverse: bool = False) -> set[str]:
        """The n-th closest to the anchor; centre distance and footprint gap must agree."""
        ids = set(ids) - {anchor}
        a = self._rank(ids, lambda i: self.dist(i, anchor)[0], margin, n, reverse)
        b = self._rank(ids, lambda i: self.dist(i, anchor)[1], margin * 0.5, n, reverse)
        if a != b:
            raise Unclear(f"centre and edge distance to {anchor} disagree: {a} vs {b}")
        return a

    def farthest(self, ids, anchor: str, margin: float = 0.4) -> set[str]:
        return self.closest(ids, anchor, margin=margin, reverse=True)

    def closest_to_robot(self, ids, n: int = 0, margin: float = 0.4, reverse: bool = False) -> set[str]:
        return self._rank(ids, self.range, margin, n, reverse)

    # --- viewer's left and right ---------------------------------------------------------
    def _in_view(self, ids, limit: float = 75.0) -> None:
        for i in ids:
            if abs(self.bearing(i)) > limit:
                raise Unclear(f"{i} at {self.bearing(i):.0f} deg is not in front of the robot")

    def from_left(self, ids, n: int = 0, margin: float = 6.0, right: bool = False) -> set[str]:
        """The n-th from the left (or right) in the robot's view, by bearing."""
        self._in_view(ids)
        return self._rank(ids, lambda i: -self.bearing(i) if not right else self.bearing(i), margin, n)

    def middle(self, ids, margin: float = 6.0) -> set[str]:
        ids = list(ids)
        if len(ids) % 2 != 1:
            raise Unclear("no middle of an even count")
        return self.from_left(ids, len(ids) // 2, margin)

    def side(self, ids, left: bool, margin: float = 15.0) -> set[str]:
        """The robot's left (or right) half: bearing beyond +-margin degrees, none in between."""
        out = set()
        for i in ids:
            b = self.bearing(i)
            if abs(b) < margin or abs(b) > 180 - margin:
                raise Unclear(f"{i} at {b:.0f} deg is neither left nor right")
            if (b > 0) == left:
                out.add(i)
        return out

    def ahead(self, ids, margin: float = 10.0) -> set[str]:
        """The one straight ahead: the smallest |bearing|."""
        return self._rank(ids, lambda i: abs(self.bearing(i)), margin)

    def beyond(self, ids, anchor: str, margin: float = 0.3, nearer: bool = False) -> set[str]:
        """On the anchor's far side as the robot sees it (or its near side): the offset from the
        anchor along the robot's line of sight to it."""
        ray = self.robot_xy(anchor)
        ray = ray / np.linalg.norm(ray)
        out = set()
        for i in set(ids) - {anchor}:
            along = float(np.dot(self.robot_xy(i) - self.robot_xy(anchor), ray))
            if abs(along) < margin:
                raise Unclear(f"{i} is level with {anchor} ({along:+.2f} m along the line of sight)")
            if (along > 0) != nearer:
                out.add(i)
        return out

    def side_of(self, ids, anchor: str, left: bool, margin: float = 0.3, reach: float = 2.5) -> set[str]:
        """Objects within reach of the anchor on its left (right) as the robot sees it: the sign
        of their offset across the robot's line of sight to the anchor."""
        ids = {i for i in set(ids) - {anchor} if self.dist(i, anchor)[0] <= reach}
        self._in_view(list(ids) + [anchor], 85.0)
        ray = self.robot_xy(anchor)
        ray = ray / np.linalg.norm(ray)
        out = set()
        for i in ids:
            d = self.robot_xy(i) - self.robot_xy(anchor)
            off = ray[0] * d[1] - ray[1] * d[0]  # positive = left of the sight line
            if abs(off) < margin:
                raise Unclear(f"{i} is {off:.2f} m across the line to {anchor}")
            if (off > 0) == left:
                out.add(i)
        return out

    # --- near, between, on, under, above -------------------------------------------------
    def near(self, ids, anchor: str, inside: float = 0.8, outside: float = 1.6) -> set[str]:
        """Within `inside` metres (footprint gap) of the anchor; nothing may lie in the band up to
        `outside`."""
        out = set()
        for i in set(ids) - {anchor}:
            g = self.dist(i, anchor)[1]
            if g <= inside:
                out.add(i)
            elif g < outside:
                raise Unclear(f"{i} is {g:.2f} m from {anchor}: neither near nor far")
        return out

    def between(self, ids, a: str, b: str, lateral: float = 0.7, clear: float = 1.4) -> set[str]:
        pa, pb = self.o[a].xy, self.o[b].xy
        ab = pb - pa
        L = float(np.linalg.norm(ab))
        out = set()
        for i in set(ids) - {a, b}:
            d = self.o[i].xy - pa
            t = float(np.dot(d, ab)) / L**2
            off = abs(ab[0] * d[1] - ab[1] * d[0]) / L
            if 0.1 < t < 0.9 and off <= lateral:
                out.add(i)
            elif 0.2 < t < 0.8 and off < clear:
                raise Unclear(f"{i} is {off:.2f} m off the line {a}-{b}")
        return out

    def on(self, ids, support: str) -> set[str]:
        s = self.o[support]
        top = s.height
        return {i for i in set(ids) - {support}
                if _inside(self.o[i].xy, _rect(s), 0.02) and self.o[i].center[2] > top - 0.02
                and self.o[i].center[2] - self.o[i].size[2] / 2 < top + 0.05}

    def supporting(self, ids, thing: str) -> set[str]:
        return {i for i in ids if thing in self.on({thing}, i)}

    def under(self, ids, cover: str) -> set[str]:
        c = self.o[cover]
        return {i for i in set(ids) - {cover}
                if _inside(self.o[i].xy, _rect(c), 0.0) and self.o[i].height < c.height - 0.1}

    def above(self, ids, below: str) -> set[str]:
        b = self.o[below]
        return {i for i in set(ids) - {below}
                if _inside(self.o[i].xy, _rect(b), 0.3)
                and self.o[i].center[2] - self.o[i].size[2] / 2 > b.height + 0.05}

    def below(self, ids, upper: str) -> set[str]:
        """Objects the `upper` one hangs or stands above (the tv stand below the tv)."""
        return {i for i in set(ids) - {upper} if upper in self.above({upper}, i)}

    # --- front, behind, facing, ends ----------------------------------------------------
    def _local(self, oid: str, anchor: str) -> np.ndarray:
        """(ahead, left) of oid in the anchor's front frame."""
        a = self.o[anchor]
        d = self.o[oid].xy - a.xy
        c, s = math.cos(a.front), math.sin(a.front)
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    def in_front(self, ids, anchor: str, reach: float = 3.0, behind: bool = False) -> set[str]:
        """In the anchor's front cone (its own front): ahead, within 35 degrees of its axis."""
        if self.o[anchor].front is None:
            raise Unclear(f"{anchor} has no front")
        out = set()
        for i in set(ids) - {anchor}:
            f, l_ = self._local(i, anchor)
            f = -f if behind else f
            ang = math.degrees(math.atan2(abs(l_), f))
            if f > 0 and ang < 35 and math.hypot(f, l_) <= reach:
                out.add(i)
            elif f > 0 and ang < 60 and math.hypot(f, l_) <= reach:
                raise Unclear(f"{i} is {ang:.0f} deg off {anchor}'s axis")
        return out

    def facing(self, ids, anchor: str, yes: float = 30.0, no: float = 45.0, reach: float = 2.5) -> set[str]:
        """Objects within reach whose front points at the anchor (its centre) within `yes` degrees."""
        out = set()
        for i in set(ids) - {anchor}:
            o = self.o[i]
            if self.dist(i, anchor)[0] > reach:
                continue
            d = self.o[anchor].xy - o.xy
            diff = abs((math.degrees(math.atan2(d[1], d[0])) - math.degrees(o.front) + 180) % 360 - 180)
            if diff <= yes:
                out.add(i)
            elif diff < no:
                raise Unclear(f"{i} points {diff:.0f} deg off {anchor}")
        return out

    def at_end(self, ids, table: str, pad: float = 0.15) -> set[str]:
        """Objects beyond the table's short ends, within its width: at its head or foot."""
        t = self.o[table]
        long_x = t.size[0] >= t.size[1]
        half_l, half_w = (t.size[0], t.size[1]) if long_x else (t.size[1], t.size[0])
        c, s = math.cos(t.yaw or 0.0), math.sin(t.yaw or 0.0)
        out = set()
        for i in set(ids) - {table}:
            d = self.o[i].xy - t.xy
            u, v = c * d[0] + s * d[1], -s * d[0] + c * d[1]
            along, across = (u, v) if long_x else (v, u)
            if abs(along) > half_l / 2 - pad and abs(across) < half_w / 2 and abs(along) < half_l / 2 + 1.0:
                out.add(i)
        return out

    def at_corner(self, ids, table: str, within: float = 0.35, clear: float = 0.6) -> set[str]:
        """Objects within `within` metres of one of the table's corners; the rest beyond `clear`."""
        corners = _rect(self.o[table])
        out = set()
        for i in set(ids) - {table}:
            d = float(np.min(np.linalg.norm(corners - self.o[i].xy, axis=1)))
            if d <= within:
                out.add(i)
            elif d < clear:
                raise Unclear(f"{i} is {d:.2f} m from a corner of {table}")
        return out

    # --- sizes ---------------------------------------------------------------------------
    def tallest(self, ids, margin: float = 0.1, lowest: bool = False) -> set[str]:
        key = (lambda i: self.o[i].height) if lowest else (lambda i: -self.o[i].height)
        return self._rank(ids, key, margin)

    def biggest(self, ids, margin: float = 0.1, smallest: bool = False) -> set[str]:
        def area(i):
            return float(self.o[i].size[0] * self.o[i].size[1])
        key = area if smallest else (lambda i: -area(i))
        return self._rank(ids, key, margin)
