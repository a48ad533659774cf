"""Ground truth for the held-out corpus, by geometry alone (never by the resolver).

    from geometry import Room
    r = Room.load("maps/kitchen.json")
    r.table()                                  # every object: bearing from the viewer, distance, top
    r.nearest(r.cat("chair"), "window1")       # {'chair3'}

Every relation refuses to answer when the map does not make it clear to a person (two
chairs almost equally close to the door, a "left one" a few degrees from the next): it
raises ``Unclear`` so that the utterance is rewritten rather than scored on a coin toss.
Frames: the map frame of DESIGN.md; bearings are degrees counter-clockwise (to the left)
from the viewer's heading.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np


class Unclear(ValueError):
    """The relation has no answer a person would agree on, on this map."""


class Room:
    def __init__(self, data: dict, name: str = "map"):
        self.name = name
        self.objs = {o["id"]: o for o in data["objects"]}
        pose = data["snapshot_points"][0]["pose"]
        self.view = np.array(pose[:2], float)
        self.heading = float(pose[2])

    @classmethod
    def load(cls, path: str | Path) -> Room:
        path = Path(path)
        return cls(json.loads(path.read_text(encoding="utf-8")), path.stem)

    # --- per-object geometry --------------------------------------------------------------
    def xy(self, oid: str) -> np.ndarray:
        return np.array(self.objs[oid]["center"][:2], float)

    def box(self, oid: str) -> tuple[np.ndarray, np.ndarray, float]:
        """(center (3,), size (3,), yaw) of an object."""
        o = self.objs[oid]
        return np.array(o["center"], float), np.array(o["size"], float), float(o.get("yaw") or 0.0)

    def corners(self, oid: str) -> np.ndarray:
        """(4, 2) footprint corners in the map frame."""
        c, s, yaw = self.box(oid)
        local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * s[:2] / 2
        R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
        return local @ R.T + c[:2]

    def top(self, oid: str) -> float:
        c, s, _ = self.box(oid)
        return float(c[2] + s[2] / 2)

    def bottom(self, oid: str) -> float:
        c, s, _ = self.box(oid)
        return float(c[2] - s[2] / 2)

    def inside_footprint(self, p: np.ndarray, oid: str, margin: float = 0.0) -> bool:
        c, s, yaw = self.box(oid)
        d = p - c[:2]
        local = np.array([d @ [math.cos(yaw), math.sin(yaw)], d @ [-math.sin(yaw), math.cos(yaw)]])
        return bool(np.all(np.abs(local) <= s[:2] / 2 + margin))

    def gap(self, a: str, b: str) -> float:
        """Smallest 2D distance between the two footprints (0 when they overlap)."""
        A, B = self.corners(a), self.corners(b)
        if any(self.inside_footprint(p, b) for p in A) or any(self.inside_footprint(p, a) for p in B):
            return 0.0
        return min(_seg_dist(p, B[i], B[(i + 1) % 4]) for p in A for i in range(4))

    def gap2(self, a: str, b: str) -> float:
        return min(self.gap(a, b), self.gap(b, a))

    def dist(self, a: str, b: str) -> float:
        return float(np.linalg.norm(self.xy(a) - self.xy(b)))

    def bearing(self, oid: str) -> float:
        """Degrees to the left of the viewer's heading, in (-180, 180]."""
        d = self.xy(oid) - self.view
        ang = math.degrees(math.atan2(d[1], d[0]) - self.heading)
        return (ang + 180.0) % 360.0 - 180.0

    def range(self, oid: str) -> float:
        return float(np.linalg.norm(self.xy(oid) - self.view))

    # --- sets -----------------------------------------------------------------------------
    def cat(self, *cats: str) -> set[str]:
        out = {k for k, o in self.objs.items() if o["category"] in cats}
        if not out:
            raise Unclear(f"{self.name}: no object of {cats}")
        return out

    def color(self, ids: set[str], *colors: str) -> set[str]:
        return {i for i in ids if self.objs[i].get("color") in colors}

    def not_color(self, ids: set[str], *colors: str) -> set[str]:
        return {i for i in ids if self.objs[i].get("color") not in colors}

    def style(self, ids: set[str], style: str) -> set[str]:
        return {i for i in ids if (self.objs[i].get("attributes") or {}).get("style") == style}

    def _one(self, ids: set[str], key, margin: float, what: str, best=min) -> set[str]:
        vals = sorted((key(i), i) for i in ids)
        if best is max:
            vals = vals[::-1]
        if len(vals) > 1 and abs(vals[0][0] - vals[1][0]) < margin:
            raise Unclear(f"{self.name}: {what}: {vals[0]} vs {vals[1]} closer than {margin}")
        return {vals[0][1]}

    def nearest(self, ids: set[str], anchor: str, margin: float = 0.3) -> set[str]:
        """The one of ``ids`` closest to the anchor (by footprint gap, then centre distance)."""
        return self._one(ids - {anchor}, lambda i: self.gap2(i, anchor) + 0.25 * self.dist(i, anchor),
                         margin, f"nearest to {anchor}")

    def farthest(self, ids: set[str], anchor: str, margin: float = 0.4) -> set[str]:
        return self._one(ids - {anchor}, lambda i: self.dist(i, anchor), margin,
                         f"farthest from {anchor}", best=max)

    def nearest_viewer(self, ids: set[str], margin: float = 0.3) -> set[str]:
        return self._one(ids, self.range, margin, "nearest to the viewer")

    def farthest_viewer(self, ids: set[str], margin: float = 0.4) -> set[str]:
        return self._one(ids, self.range, margin, "farthest from the viewer", best=max)

    def near(self, ids: set[str], anchor: str, within: float = 0.6, clear: float = 0.6) -> set[str]:
        """Those of ``ids`` with a footprint gap to the anchor under ``within``; the others must be
        at least ``clear`` farther than the farthest one in."""
        gaps = {i: self.gap2(i, anchor) for i in ids - {anchor}}
        inn = {i for i, g in gaps.items() if g <= within}
        if not inn:
            raise Unclear(f"{self.name}: nothing of {sorted(ids)} near {anchor}")
        edge = max(gaps[i] for i in inn)
        close_out = [(round(g, 2), i) for i, g in gaps.items() if i not in inn and g < edge + clear]
        if close_out:
            raise Unclear(f"{self.name}: near {anchor}: borderline {close_out}")
        return inn

    def _extreme_bearing(self, ids: set[str], sign: float, margin: float, n: int = 1) -> set[str]:
        for i in ids:
            if abs(self.bearing(i)) > 80:
                raise Unclear(f"{self.name}: {i} is not in front of the viewer ({self.bearing(i):.0f} deg)")
        vals = sorted(((sign * self.bearing(i), i) for i in ids), reverse=True)
        if len(vals) < n:
            raise Unclear(f"{self.name}: fewer than {n} candidates")
        for j in (n - 2, n):
            if 0 <= j < len(vals) and abs(vals[n - 1][0] - vals[j][0]) < margin:
                raise Unclear(f"{self.name}: ordinal {n} by bearing: {vals[n - 1]} vs {vals[j]}")
        return {vals[n - 1][1]}

    def leftmost(self, ids: set[str], n: int = 1, margin: float = 6.0) -> set[str]:
        """The n-th from the left as the viewer sees it."""
        return self._extreme_bearing(ids, 1.0, margin, n)

    def rightmost(self, ids: set[str], n: int = 1, margin: float = 6.0) -> set[str]:
        return self._extreme_bearing(ids, -1.0, margin, n)

    def middle(self, ids: set[str], margin: float = 6.0) -> set[str]:
        if len(ids) % 2 != 1:
            raise Unclear(f"{self.name}: no middle of {len(ids)}")
        return self.leftmost(ids, len(ids) // 2 + 1, margin)

    def left_of(self, ids: set[str], anchor: str) -> set[str]:
        """Those of ``ids`` left of the anchor as the viewer sees it (bearing larger by 3 deg)."""
        b = self.bearing(anchor)
        return {i for i in ids if self.bearing(i) > b + 3}

    def right_of(self, ids: set[str], anchor: str) -> set[str]:
        b = self.bearing(anchor)
        return {i for i in ids if self.bearing(i) < b - 3}

    def at_end(self, ids: set[str], table: str, within: float = 0.8) -> set[str]:
        """Beyond either short end of the table's long axis, within ``within`` m of it, and not
        off to the side of it."""
        c, size, yaw = self.box(table)
        axis = yaw if size[0] >= size[1] else yaw + math.pi / 2
        half_len, half_w = max(size[:2]) / 2, min(size[:2]) / 2
        u = np.array([math.cos(axis), math.sin(axis)])
        v = np.array([-u[1], u[0]])
        out = set()
        for i in ids - {table}:
            d = self.xy(i) - c[:2]
            if half_len < abs(d @ u) < half_len + within and abs(d @ v) < half_w:
                out.add(i)
        return out

    def on(self, ids: set[str], support: str) -> set[str]:
        """Standing on the support: centre over its footprint, bottom at its top (5 cm)."""
        t = self.top(support)
        return {i for i in ids if i != support and self.inside_footprint(self.xy(i), support, 0.05)
                and abs(self.bottom(i) - t) < 0.05}

    def supports(self, ids: set[str], thing: str) -> set[str]:
        return {i for i in ids if thing in self.on({thing}, i)}

    def under(self, ids: set[str], support: str) -> set[str]:
        b = self.top(support)
        return {i for i in ids if i != support and self.inside_footprint(self.xy(i), support)
                and self.top(i) < b - 0.05}

    def above(self, ids: set[str], thing: str) -> set[str]:
        """Those of ``ids`` that have ``thing`` under them."""
        return {i for i in ids if thing in self.under({thing}, i)}

    def between(self, ids: set[str], a: str, b: str, slack: float = 0.3) -> set[str]:
        """In the space between the two anchors' footprints: the centre's distances to both add up
        to at most their gap plus ``slack`` (so "between the benches" is the whole aisle)."""
        gap = self.gap2(a, b)
        out = set()
        for i in ids - {a, b}:
            p = self.xy(i)
            da, db = self.point_gap(p, a), self.point_gap(p, b)
            if da > 0 and db > 0 and da + db <= gap + slack:
                out.add(i)
        return out

    def point_gap(self, p: np.ndarray, oid: str) -> float:
        """2D distance from a point to an object's footprint (0 inside)."""
        if self.inside_footprint(p, oid):
            return 0.0
        C = self.corners(oid)
        return min(_seg_dist(p, C[k], C[(k + 1) % 4]) for k in range(4))

    def front_side(self, ids: set[str], anchor: str, sign: float = 1.0, within: float = 1.5) -> set[str]:
        """In front of (sign 1) or behind (sign -1) the anchor by its ``front``, within ``within`` m."""
        f = self.objs[anchor]["front"]
        d = np.array([math.cos(f), math.sin(f)])
        side = np.array([-d[1], d[0]])
        reach = max(self.box(anchor)[1][:2]) / 2 + 0.3  # not off to the side of it
        return {i for i in ids - {anchor} if sign * (self.xy(i) - self.xy(anchor)) @ d > 0.1
                and abs((self.xy(i) - self.xy(anchor)) @ side) < reach and self.gap2(i, anchor) < within}

    def facing(self, ids: set[str], anchor: str, tol: float = 35.0) -> set[str]:
        """Those whose front points at the anchor's centre within ``tol`` degrees."""
        out = set()
        for i in ids - {anchor}:
            f = self.objs[i].get("front")
            if f is None:
                continue
            d = self.xy(anchor) - self.xy(i)
            ang = math.degrees(math.atan2(d[1], d[0]) - f)
            if (abs((ang + 180) % 360 - 180) < tol and not self.blocked(i, anchor)) or \
                    self.first_hit(i, f) == anchor:
                out.add(i)
        return out

    def first_hit(self, oid: str, yaw: float, reach: float = 3.0, min_area: float = 0.3) -> str | None:
        """The first piece of furniture a ray from the object's centre along ``yaw`` runs into
        (a chair's front meets the long side of its table, not the table's centre)."""
        p0 = self.xy(oid)
        d = np.array([math.cos(yaw), math.sin(yaw)])
        big = [k for k in self.objs if k != oid and np.prod(self.box(k)[1][:2]) >= min_area]
        for t in np.arange(0.05, reach, 0.05):
            for k in big:
                if self.inside_footprint(p0 + t * d, k):
                    return k
        return None

    def blocked(self, a: str, b: str, min_area: float = 0.3) -> bool:
        """Whether a piece of furniture (footprint over ``min_area`` m^2) stands on the line from a to b."""
        pa, pb = self.xy(a), self.xy(b)
        pts = pa + np.linspace(0.05, 0.95, 30)[:, None] * (pb - pa)
        for k in self.objs:
            if k in (a, b) or np.prod(self.box(k)[1][:2]) < min_area:
                continue
            if any(self.inside_footprint(p, k) for p in pts):
                return True
        return False

    def taller_than(self, ids: set[str], z: float) -> set[str]:
        """Those whose top is above ``z`` m ("the high chairs" where heights fall in two groups)."""
        return {i for i in ids if self.top(i) > z}

    def shorter_than(self, ids: set[str], z: float) -> set[str]:
        return {i for i in ids if self.top(i) < z}

    def tallest(self, ids: set[str], margin: float = 0.1) -> set[str]:
        return self._one(ids, self.top, margin, "tallest", best=max)

    def lowest(self, ids: set[str], margin: float = 0.1) -> set[str]:
        return self._one(ids, self.top, margin, "lowest")

    def biggest(self, ids: set[str], margin: float = 0.2) -> set[str]:
        """By footprint area, relative margin."""
        area = {i: float(np.prod(self.box(i)[1][:2])) for i in ids}
        return self._one(ids, lambda i: area[i] / max(area.values()), margin, "biggest", best=max)

    def smallest(self, ids: set[str], margin: float = 0.2) -> set[str]:
        area = {i: float(np.prod(self.box(i)[1][:2])) for i in ids}
        return self._one(ids, lambda i: area[i] / min(area.values()), margin, "smallest")

    # --- looking at a map -----------------------------------------------------------------
    def table(self, ids=None) -> str:
        rows = []
        for i in sorted(ids or self.objs, key=lambda k: (self.objs[k]["category"], self.bearing(k))):
            o = self.objs[i]
            rows.append(f"{i:14s} {o['category']:14s} {str(o.get('color')):10s} "
                        f"xy=({o['center'][0]:5.2f},{o['center'][1]:5.2f}) top={self.top(i):4.2f} "
                        f"brg={self.bearing(i):6.1f} rng={self.range(i):5.2f} "
                        f"front={o.get('front')} on={o.get('on')}")
        return "\n".join(rows)


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0))
    return float(np.linalg.norm(a + t * ab - p))


if __name__ == "__main__":
    import sys

    for path in sys.argv[1:]:
        r = Room.load(path)
        print(f"== {r.name}: viewer {r.view} heading {math.degrees(r.heading):.0f} deg")
        print(r.table())
