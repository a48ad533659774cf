"""Paths and poses drawn on the map picture of ``ambinav.mapping.draw_map``.

    img = draw_object_map(omap, grid)
    img = draw_route(img, grid, planned=path, driven=trajectory, goal=goal, robot=pose)

The map picture shows the grid's whole extent with north (+y) up, so metres map to pixels
by the picture's size alone.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from ambinav.geometry.camera import Pose2D
from ambinav.mapping.occupancy import OccupancyGrid

PLANNED = (0, 110, 230)  # RGB
DRIVEN = (20, 160, 60)
GOAL = (230, 120, 0)
ROBOT = (220, 30, 30)


def to_pixels(img_shape, grid: OccupancyGrid, xy) -> np.ndarray:
    """(n, 2) map-frame points -> (n, 2) float pixel (u, v) on a map picture of ``img_shape``."""
    H, W = img_shape[:2]
    w_m, h_m = grid.shape[1] * grid.resolution, grid.shape[0] * grid.resolution
    xy = np.asarray(xy, float).reshape(-1, 2)
    return np.stack([(xy[:, 0] - grid.origin[0]) * W / w_m, H - (xy[:, 1] - grid.origin[1]) * H / h_m], 1)


def draw_route(img: np.ndarray, grid: OccupancyGrid, planned=None, driven=None, goal: Pose2D | None = None,
               robot: Pose2D | None = None) -> np.ndarray:
    """A copy of the map picture (H, W, 3) RGB with the planned path (n, 2) dashed, the driven
    path (m, 2) solid, the goal pose and the robot."""
    out = img.copy()
    scale = out.shape[1] / (grid.shape[1] * grid.resolution)  # px per m
    thick = max(2, round(0.04 * scale))
    if planned is not None and len(planned) >= 2:
        px = to_pixels(out.shape, grid, planned)
        for a, b in zip(px[:-1], px[1:], strict=True):
            n = max(1, int(np.linalg.norm(b - a) / (6 * thick)))
            for k in range(n):  # dashes
                p = a + (b - a) * k / n
                q = a + (b - a) * (k + 0.55) / n
                cv2.line(out, tuple(p.round().astype(int)), tuple(q.round().astype(int)), PLANNED, thick, cv2.LINE_AA)
    if driven is not None and len(driven) >= 2:
        px = to_pixels(out.shape, grid, driven).round().astype(np.int32)
        cv2.polylines(out, [px], False, DRIVEN, thick, cv2.LINE_AA)
    for pose, color in ((goal, GOAL), (robot, ROBOT)):
        if pose is None:
            continue
        c = to_pixels(out.shape, grid, [pose.x, pose.y])[0]
        r = max(5, round(0.25 * scale))
        tip = c + 1.8 * r * np.array([math.cos(pose.yaw), -math.sin(pose.yaw)])
        ci = tuple(c.round().astype(int))
        if color == GOAL:
            cv2.circle(out, ci, r, color, thick, cv2.LINE_AA)
        else:
            cv2.circle(out, ci, r, color, -1, cv2.LINE_AA)
        cv2.arrowedLine(out, ci, tuple(tip.round().astype(int)), color, thick, cv2.LINE_AA, tipLength=0.35)
    return out
