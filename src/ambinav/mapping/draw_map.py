"""The occupancy map with the objects drawn on it (the paper's Fig. 2): ``map_objects.png``.

    img = draw_object_map(omap, OccupancyGrid.load("out/render/map.yaml"))

Free cells are white, occupied dark, unknown grey; north (+y) is up. Each object is its
footprint in its id colour (the same as its marks) with its id, and an arrow out of its front
side where it has a front; each snapshot point a circle with the robot's heading.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ambinav.mapping.fusion import footprint
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.occupancy import FREE, OCCUPIED, OccupancyGrid
from ambinav.marks.draw import FONT, id_color, text_color


def draw_object_map(omap: ObjectMap, grid: OccupancyGrid | None = None, px_per_m: float = 80.0,
                    max_side: int = 2400) -> np.ndarray:
    """RGB image (H, W, 3) uint8 of the map with objects and snapshot points."""
    if grid is not None:
        res = grid.resolution / max(1, round(px_per_m * grid.resolution))
        ox, oy = grid.origin[:2]
        w_m, h_m = grid.shape[1] * grid.resolution, grid.shape[0] * grid.resolution
    else:
        pts = [np.asarray(_footprint(o)) for o in omap.objects]
        pts += [np.array([[s.pose.x, s.pose.y]]) for s in omap.snapshot_points]
        allp = np.concatenate(pts) if pts else np.zeros((1, 2))
        lo, hi = allp.min(axis=0) - 1.0, allp.max(axis=0) + 1.0
        ox, oy = lo
        w_m, h_m = hi - lo
        res = 1.0 / px_per_m
    res = max(res, max(w_m, h_m) / max_side)
    W, H = max(1, round(w_m / res)), max(1, round(h_m / res))
    img = np.full((H, W, 3), 255, np.uint8)
    if grid is not None:
        colors = np.full(grid.shape + (3,), 205, np.uint8)
        colors[grid.data == FREE] = 255
        colors[grid.data == OCCUPIED] = 40
        img = cv2.resize(colors[::-1], (W, H), interpolation=cv2.INTER_NEAREST)

    def to_px(xy):
        xy = np.asarray(xy, float).reshape(-1, 2)
        return np.stack([(xy[:, 0] - ox) / res, H - (xy[:, 1] - oy) / res], 1)

    layer = img.copy()
    for o in omap.objects:
        cv2.fillPoly(layer, [to_px(_footprint(o)).round().astype(np.int32)], id_color(o.id), cv2.LINE_AA)
    img = cv2.addWeighted(layer, 0.55, img, 0.45, 0)
    scale = max(0.35, min(0.6, 0.25 / (res * 20)))
    for o in omap.objects:
        poly = to_px(_footprint(o)).round().astype(np.int32)
        color = id_color(o.id)
        cv2.polylines(img, [poly], True, color, 2, cv2.LINE_AA)
        if o.front is not None:  # from the front side outwards, clear of the id tag
            ahead = np.array([math.cos(o.front), math.sin(o.front)])
            edge = o.xy + (o.size[0] / 2 if o.size is not None else 0.15) * ahead
            ends = to_px([edge, edge + 0.3 * ahead]).round().astype(int)
            cv2.arrowedLine(img, tuple(ends[0]), tuple(ends[1]), color, 2, cv2.LINE_AA, tipLength=0.4)
        (tw, th), base = cv2.getTextSize(o.id, FONT, scale, 1)
        cx, cy = to_px(o.xy)[0].round().astype(int)
        x1, y1 = int(np.clip(cx - tw // 2 - 2, 0, W - tw - 4)), int(np.clip(cy - th // 2 - 2, 0, H - th - 4))
        cv2.rectangle(img, (x1, y1), (x1 + tw + 4, y1 + th + base + 2), color, -1)
        cv2.putText(img, o.id, (x1 + 2, y1 + th + 1), FONT, scale, text_color(color), 1, cv2.LINE_AA)
    for s in omap.snapshot_points:
        c = to_px([s.pose.x, s.pose.y])[0]
        r = max(4, round(0.2 / res))
        tip = c + r * 2 * np.array([math.cos(s.pose.yaw), -math.sin(s.pose.yaw)])
        cv2.circle(img, tuple(c.round().astype(int)), r, (220, 30, 30), -1, cv2.LINE_AA)
        cv2.arrowedLine(img, tuple(c.round().astype(int)), tuple(tip.round().astype(int)), (220, 30, 30), 2,
                        cv2.LINE_AA, tipLength=0.3)
        cv2.putText(img, s.id, (int(c[0]) + r + 2, int(c[1]) + r + 10), FONT, scale, (220, 30, 30), 1, cv2.LINE_AA)
    return img


def _footprint(o) -> np.ndarray:
    """(m, 2) footprint polygon of a map object: its own, or its box's, or a 0.3 m square."""
    if o.footprint is not None and len(o.footprint) >= 3:
        return np.asarray(o.footprint, float)
    size = o.size if o.size is not None else np.array([0.3, 0.3, 0.0])
    return footprint(o.center, size, o.yaw or 0.0)
