"""Maps and geometry for the third held-out corpus: the expected sets come from here, never from a resolver.

    .venv/bin/python tests/grounding/heldout3/build.py      # writes maps/*.json and corpus.jsonl

Scene specs of the generator become object maps (ids like ``chair7``, centres with the height
of what they stand on, chairs' ``front`` = their yaw, viewpoint = the first snapshot point);
``Geo`` answers the questions a person answers by looking at the room: which chair is nearest
the door, which is leftmost as the robot sees it, what stands on which table. Each superlative
checks a margin, so an expected set is only written when a person could not hesitate.
"""

from __future__ import annotations

import math

import numpy as np


def map_id(scene_id: str) -> str:
    """'trash-can-1' -> 'trashcan1', 'chair-7' -> 'chair7'."""
    return scene_id.replace("-", "")


def scene_to_map(scene: dict) -> dict:
    """A generator scene spec (DESIGN.md) as an objects.json dict."""
    by_id = {o["id"]: o for o in scene["objects"]}

    def base_z(o: dict) -> float:
        if o.get("on"):
            sup = by_id[o["on"]]
            return base_z(sup) + sup["size"][2]
        return float(o.get("elevation") or 0.0)

    objs = []
    for o in scene["objects"]:
        z = base_z(o) + o["size"][2] / 2.0
        d = {"id": map_id(o["id"]), "category": o["category"],
             "center": [round(o["position"][0], 4), round(o["position"][1], 4), round(z, 4)],
             "size": [round(v, 4) for v in o["size"]], "yaw": round(o["yaw"], 4),
             "front": round(o["yaw"], 4) if o["category"] == "chair" else None,
             "color": o.get("color"), "attributes": {}}
        if o.get("style") and o["style"] != "default":
            d["attributes"]["style"] = o["style"]
        objs.append(d)
    return {"frame": "map", "snapshot_points": scene["snapshot_points"][:1], "objects": objs}


def room(viewpoint: tuple[float, float, float], rows: list[tuple]) -> dict:
    """A hand-made map: rows of (id, category, x, y, z_base, sx, sy, sz, yaw_deg, color, front_deg or None)."""
    objs = []
    for oid, cat, x, y, zb, sx, sy, sz, yaw, color, front in rows:
        objs.append({"id": oid, "category": cat, "center": [x, y, round(zb + sz / 2.0, 4)],
                     "size": [sx, sy, sz], "yaw": round(math.radians(yaw), 4),
                     "front": None if front is None else round(math.radians(front), 4),
                     "color": color, "attributes": {}})
    return {"frame": "map", "snapshot_points": [{"id": "p1", "pose": list(viewpoint)}], "objects": objs}


class Geo:
    """Geometry over one objects.json dict; every answer is a sorted list of ids."""

    def __init__(self, m: dict):
        self.objs = {o["id"]: o for o in m["objects"]}
        x, y, yaw = m["snapshot_points"][0]["pose"]
        self.vp = np.array([x, y])
        self.fwd_dir = np.array([math.cos(yaw), math.sin(yaw)])
        self.left_dir = np.array([-math.sin(yaw), math.cos(yaw)])

    def xy(self, oid: str) -> np.ndarray:
        return np.array(self.objs[oid]["center"][:2], dtype=float)

    def cat(self, category: str, color: str | None = None) -> list[str]:
        return sorted(i for i, o in self.objs.items()
                      if o["category"] == category and (color is None or o["color"] == color))

    def dist(self, a: str, b: str) -> float:
        return float(np.linalg.norm(self.xy(a) - self.xy(b)))

    def lateral(self, oid: str) -> float:
        """Metres to the robot's left (negative: right)."""
        return float((self.xy(oid) - self.vp) @ self.left_dir)

    def ahead(self, oid: str) -> float:
        return float((self.xy(oid) - self.vp) @ self.fwd_dir)

    def range(self, oid: str) -> float:
        return float(np.linalg.norm(self.xy(oid) - self.vp))

    def _best(self, ids, key, margin: float, what: str) -> list[str]:
        ranked = sorted(ids, key=key)
        if len(ranked) > 1:
            gap = key(ranked[1]) - key(ranked[0])
            assert gap >= margin, f"{what}: {ranked[0]} vs {ranked[1]} only {gap:.2f} apart"
        return [ranked[0]]

    def nearest(self, ids, anchor: str, margin: float = 0.25) -> list[str]:
        return self._best(ids, lambda i: self.dist(i, anchor), margin, f"nearest to {anchor}")

    def farthest(self, ids, anchor: str, margin: float = 0.25) -> list[str]:
        return self._best(ids, lambda i: -self.dist(i, anchor), margin, f"farthest from {anchor}")

    def leftmost(self, ids, margin: float = 0.25) -> list[str]:
        return self._best(ids, lambda i: -self.lateral(i), margin, "leftmost")

    def rightmost(self, ids, margin: float = 0.25) -> list[str]:
        return self._best(ids, lambda i: self.lateral(i), margin, "rightmost")

    def closest_to_robot(self, ids, margin: float = 0.25) -> list[str]:
        return self._best(ids, self.range, margin, "closest to the robot")

    def farthest_from_robot(self, ids, margin: float = 0.25) -> list[str]:
        return self._best(ids, lambda i: -self.range(i), margin, "farthest from the robot")

    def left_to_right(self, ids, margin: float = 0.2) -> list[str]:
        ranked = sorted(ids, key=lambda i: -self.lateral(i))
        lat = [self.lateral(i) for i in ranked]
        assert all(a - b >= margin for a, b in zip(lat, lat[1:], strict=False)), f"left to right too close: {ranked}"
        return ranked

    def tallest(self, ids, margin: float = 0.1) -> list[str]:
        return self._best(ids, lambda i: -self.top(i), margin, "tallest")

    def biggest(self, ids, margin_ratio: float = 1.3) -> list[str]:
        ranked = sorted(ids, key=lambda i: -self.area(i))
        assert len(ranked) < 2 or self.area(ranked[0]) >= margin_ratio * self.area(ranked[1]), "biggest"
        return [ranked[0]]

    def smallest(self, ids, margin_ratio: float = 1.3) -> list[str]:
        ranked = sorted(ids, key=self.area)
        assert len(ranked) < 2 or self.area(ranked[1]) >= margin_ratio * self.area(ranked[0]), "smallest"
        return [ranked[0]]

    def area(self, oid: str) -> float:
        s = self.objs[oid]["size"]
        return float(s[0] * s[1])

    def top(self, oid: str) -> float:
        o = self.objs[oid]
        return float(o["center"][2] + o["size"][2] / 2.0)

    def within(self, ids, anchor: str, r: float) -> list[str]:
        return sorted(i for i in ids if i != anchor and self.dist(i, anchor) <= r)

    def on(self, ids, support: str) -> list[str]:
        """The ids whose centre lies over the support's footprint and above its top."""
        s = self.objs[support]
        c, yaw = np.array(s["center"][:2]), s["yaw"] or 0.0
        R = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]])
        out = []
        for i in ids:
            local = R @ (self.xy(i) - c)
            inside = abs(local[0]) <= s["size"][0] / 2 + 0.02 and abs(local[1]) <= s["size"][1] / 2 + 0.02
            if i != support and inside and self.objs[i]["center"][2] > self.top(support) - 0.02:
                out.append(i)
        return sorted(out)

    def supports(self, ids, thing: str) -> list[str]:
        return sorted(i for i in ids if thing in self.on([thing], i))

    def between(self, ids, a: str, b: str, width: float = 0.6) -> list[str]:
        """Ids within ``width`` of the segment a-b and strictly between its ends."""
        pa, pb = self.xy(a), self.xy(b)
        d = pb - pa
        L2 = float(d @ d)
        out = []
        for i in ids:
            t = float((self.xy(i) - pa) @ d) / L2
            perp = float(np.linalg.norm(pa + t * d - self.xy(i)))
            if 0.1 < t < 0.9 and perp <= width:
                out.append(i)
        return sorted(out)

    def describe(self, ids) -> str:
        rows = []
        for i in sorted(ids, key=lambda i: -self.lateral(i)):
            o = self.objs[i]
            rows.append(f"{i:14s} {o['category']:14s} {o['color'] or '-':10s} "
                        f"xy=({o['center'][0]:5.2f},{o['center'][1]:5.2f}) top={self.top(i):4.2f} "
                        f"left={self.lateral(i):5.2f} ahead={self.ahead(i):5.2f} r={self.range(i):4.2f}")
        return "\n".join(rows)

    def under(self, ids, support: str) -> list[str]:
        """The ids whose centre lies within the support's footprint and whose top is below its top."""
        s = self.objs[support]
        c, yaw = np.array(s["center"][:2]), s["yaw"] or 0.0
        R = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]])
        out = []
        for i in ids:
            local = R @ (self.xy(i) - c)
            inside = abs(local[0]) <= s["size"][0] / 2 and abs(local[1]) <= s["size"][1] / 2
            if i != support and inside and self.top(i) < self.top(support) - 0.05:
                out.append(i)
        return sorted(out)

    def facing(self, ids, anchor: str, tol_deg: float = 30.0) -> list[str]:
        """The ids whose ``front`` points at the anchor within ``tol_deg``."""
        out = []
        for i in ids:
            front = self.objs[i]["front"]
            if front is None:
                continue
            d = self.xy(anchor) - self.xy(i)
            diff = (math.atan2(d[1], d[0]) - front + math.pi) % (2 * math.pi) - math.pi
            if abs(math.degrees(diff)) <= tol_deg:
                out.append(i)
        return sorted(out)
