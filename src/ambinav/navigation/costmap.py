"""Costmaps: the occupancy map plus the object footprints, inflated by the robot radius.

    grid = OccupancyGrid.load("out/render/map.yaml")
    cmap = build_costmap(grid, ObjectMap.load("out/map/objects.json"), robot_radius=0.25)
    cmap.lethal           # (rows, cols) bool: the robot's centre may not be there
    cmap.clearance        # (rows, cols) float32 metres from each cell centre to the nearest obstacle

Cells follow ``OccupancyGrid``: row 0 at the bottom (the ``origin`` cell), (row, col) indexing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from ambinav.errors import InputError
from ambinav.mapping.objectmap import MapObject, ObjectMap
from ambinav.mapping.occupancy import FREE, OCCUPIED, UNKNOWN, OccupancyGrid

ROBOT_RADIUS = 0.25  # m, the simulated robot's (sim/scene.py uses the same)
ROBOT_HEIGHT = 1.3  # m; an object whose bottom is higher (a wall TV) does not block the robot
INFLATION = 0.35  # m beyond the radius where paths pay extra to keep away from obstacles
INFLATION_COST = 8.0  # extra cost per cell right at the lethal border, falling to 0 at INFLATION
UNKNOWN_COST = 10.0  # extra cost of an unknown cell when unknown space is passable


@dataclass
class Costmap:
    """An occupancy grid's geometry with the obstacles, their clearance and A* weights.

    ``obstacle``: (rows, cols) bool, occupied map cells and object footprints (and unknown
    cells when the costmap treats them as blocked). ``clearance``: (rows, cols) float32 metres
    from each cell centre to the nearest obstacle cell's boundary. ``weights``: (rows, cols)
    float32 A* cost of entering a cell, >= 1, ``inf`` where ``lethal``.
    """

    grid: OccupancyGrid
    obstacle: np.ndarray
    clearance: np.ndarray
    weights: np.ndarray
    robot_radius: float

    @property
    def resolution(self) -> float:
        return self.grid.resolution

    @property
    def shape(self) -> tuple[int, int]:
        return self.obstacle.shape

    @property
    def lethal(self) -> np.ndarray:
        return ~np.isfinite(self.weights)

    def to_cells(self, xy) -> np.ndarray:
        """(n, 2) map-frame points -> (n, 2) (row, col)."""
        return self.grid.world_to_cell(xy)

    def to_world(self, rc) -> np.ndarray:
        """(n, 2) (row, col) -> (n, 2) map-frame cell centres."""
        return self.grid.cell_to_world(rc)

    def inside(self, rc) -> np.ndarray:
        return self.grid.inside(rc)

    @property
    def unknown(self) -> np.ndarray:
        """(rows, cols) bool: cells the map has no reading for (and that are not obstacles)."""
        return (np.asarray(self.grid.data) == UNKNOWN) & ~self.obstacle

    def clearance_at(self, xy) -> np.ndarray:
        """(n,) clearance (m) at map-frame points; -inf off the map."""
        rc = self.to_cells(xy)
        ok = self.inside(rc)
        out = np.full(len(rc), -np.inf, np.float32)
        out[ok] = self.clearance[rc[ok, 0], rc[ok, 1]]
        return out


def build_costmap(grid: OccupancyGrid, omap: ObjectMap | None = None, *,
                  robot_radius: float = ROBOT_RADIUS, inflation: float = INFLATION,
                  unknown_is_obstacle: bool = False, exclude: tuple[str, ...] = ()) -> Costmap:
    """Obstacles = occupied cells + object footprints (except ``exclude`` ids), lethal where the
    clearance is below ``robot_radius``, a soft cost up to ``inflation`` beyond.

    Unknown cells (LiDAR shadows behind furniture, seen by the camera but not the scanner) are
    passable at ``UNKNOWN_COST`` extra, like Nav2's ``allow_unknown``; with
    ``unknown_is_obstacle`` they are obstacles instead. Unknown space outside the convex hull
    of the free cells is the never-seen world beyond the mapped rooms: lethal whenever the map
    has seen any free space, so no goal or path lies behind a gap a sparse scan left in a wall
    (shadows inside the room stay passable: the scan saw free floor on both sides of them)."""
    if not math.isfinite(robot_radius) or robot_radius <= 0:
        raise InputError(f"robot radius must be a positive number of metres, got {robot_radius!r}.")
    data = np.asarray(grid.data)
    obstacle = data == OCCUPIED
    if unknown_is_obstacle:
        obstacle |= data == UNKNOWN
    if omap is not None:
        obstacle |= footprint_mask(grid, [o for o in omap.objects if o.id not in exclude])
    cmap = costmap_from_obstacles(grid, obstacle, robot_radius=robot_radius, inflation=inflation)
    if not unknown_is_obstacle:
        cmap.weights[(data == UNKNOWN) & np.isfinite(cmap.weights)] += UNKNOWN_COST
        cmap.weights[(data == UNKNOWN) & ~free_hull(data == FREE)] = np.inf
    return cmap


def free_hull(free: np.ndarray) -> np.ndarray:
    """(rows, cols) bool: the cells inside the convex hull of the ``free`` cells (everything
    when no cell is free: with nothing scanned yet, unknown space stays passable)."""
    if not free.any():
        return np.ones(free.shape, bool)
    rc = np.argwhere(free)
    hull = cv2.convexHull(rc[:, ::-1].astype(np.int32))  # (col, row) points
    mask = np.zeros(free.shape, np.uint8)
    cv2.fillConvexPoly(mask, hull, 1)
    return mask.astype(bool)


def costmap_from_obstacles(grid: OccupancyGrid, obstacle: np.ndarray, *, robot_radius: float = ROBOT_RADIUS,
                           inflation: float = INFLATION) -> Costmap:
    """The clearance (scipy's exact Euclidean distance transform) and weights of an obstacle mask."""
    res = grid.resolution
    if obstacle.any():
        # EDT gives centre-to-centre distances; an obstacle cell reaches half a cell towards us.
        clearance = (ndimage.distance_transform_edt(~obstacle) * res - res / 2.0).astype(np.float32)
    else:
        clearance = np.full(obstacle.shape, np.inf, np.float32)
    clearance[obstacle] = 0.0
    near = np.clip(1.0 - (clearance - robot_radius) / max(inflation, 1e-6), 0.0, 1.0)
    weights = (1.0 + INFLATION_COST * near ** 2).astype(np.float32)
    weights[clearance < robot_radius] = np.inf
    return Costmap(grid, obstacle, clearance, weights, robot_radius)


def object_polygon(obj: MapObject) -> np.ndarray | None:
    """(m, 2) footprint polygon of a map object in the map frame, None when its extent is unknown."""
    if obj.footprint is not None and len(obj.footprint) >= 3:
        return np.asarray(obj.footprint, float)
    if obj.size is None:
        return None
    sx, sy = float(obj.size[0]) / 2.0, float(obj.size[1]) / 2.0
    yaw = float(obj.yaw or 0.0)
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]])
    return local @ np.array([[c, s], [-s, c]]) + obj.xy


def blocks_robot(obj: MapObject, robot_height: float = ROBOT_HEIGHT) -> bool:
    """Whether the object stands where the robot drives (not a wall TV or a window above it)."""
    if obj.size is None:
        return True
    bottom = float(obj.center[2] - obj.size[2] / 2.0)
    return bottom < robot_height and float(obj.size[2]) > 0.02


def footprint_mask(grid: OccupancyGrid, objects: list[MapObject]) -> np.ndarray:
    """(rows, cols) bool: cells covered by the footprints of the objects that block the robot."""
    mask = np.zeros(grid.shape, np.uint8)
    polys = []
    for o in objects:
        poly = object_polygon(o)
        if poly is None or not blocks_robot(o):
            continue
        # cell coordinates as (col, row) floats; fillPoly wants integer points, so use 8x subpixels
        cr = (poly - np.asarray(grid.origin[:2])) / grid.resolution - 0.5
        polys.append(np.round(cr * 8).astype(np.int32))
    if polys:
        cv2.fillPoly(mask, polys, 1, lineType=cv2.LINE_8, shift=3)
    return mask.astype(bool)
