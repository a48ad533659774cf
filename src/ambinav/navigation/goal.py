"""Goal poses: where the robot should stop to be "at" an object.

    pose = goal_pose(omap, "chair7", OccupancyGrid.load("out/render/map.yaml"))

The goal is a free cell whose centre lies ``robot_radius + margin`` from the object's
footprint (the stand-off), reachable from the robot (or from the map's first snapshot point),
with the robot facing the object's centre. When the side the user means is known (an
explicit ``side`` yaw, else the object's ``front``: a chair's seat opening), the goal lies on
that side; when that side is blocked the fallbacks are, in order: within 90 degrees of it,
any side, then a wider stand-off (up to ``max_extra`` more). Without a known side the robot
takes the side nearest to where it comes from.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D, wrap_angle
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.occupancy import OccupancyGrid
from ambinav.navigation.costmap import ROBOT_RADIUS, Costmap, build_costmap, footprint_mask

MARGIN = 0.15  # m between the robot's body and the object's footprint
UNSEEN_PENALTY = 0.5  # score (rad-equivalent) added to a goal cell the map has no reading for
SIDE_TOLERANCES = (math.radians(30), math.radians(90), math.pi)  # preferred side, then fallbacks


@dataclass
class GoalChoice:
    """A goal pose and how it was chosen: ``side`` is "front", "requested", "nearest" or
    "fallback"; ``standoff`` the distance (m) from the footprint; ``note`` says why a fallback."""

    pose: Pose2D
    side: str
    standoff: float
    note: str | None = None


def goal_pose(omap: ObjectMap, obj_id: str, grid: OccupancyGrid | Costmap, **kwargs) -> Pose2D:
    """The goal pose for object ``obj_id``; see ``choose_goal`` for the keyword arguments."""
    return choose_goal(omap, obj_id, grid, **kwargs).pose


def choose_goal(omap: ObjectMap, obj_id: str, grid: OccupancyGrid | Costmap, *,
                start: Pose2D | None = None, side: float | None = None,
                robot_radius: float = ROBOT_RADIUS, margin: float = MARGIN,
                max_extra: float = 1.5) -> GoalChoice:
    """Pick the goal pose (see the module docstring). ``grid`` may be a ready costmap.

    NotFoundError for an unknown id; InputError when the object is off the map or no free,
    reachable pose exists within ``max_extra`` of the stand-off.
    """
    obj = omap.get(obj_id)
    cmap = grid if isinstance(grid, Costmap) else build_costmap(grid, omap, robot_radius=robot_radius)
    g = cmap.grid
    center = obj.xy.astype(float)
    if not cmap.inside(cmap.to_cells(center[None]))[0]:
        raise InputError(f"object {obj_id!r} at ({center[0]:.2f}, {center[1]:.2f}) lies off the map.")
    mask = footprint_mask(g, [obj]) if obj.size is not None or obj.footprint is not None else None
    if mask is None or not mask.any():  # no extent known, or smaller than a cell
        mask = np.zeros(g.shape, bool)
        rc = cmap.to_cells(center[None])[0]
        mask[rc[0], rc[1]] = True
    dist = ndimage.distance_transform_edt(~mask) * g.resolution  # centre of cell to footprint cells

    free = np.isfinite(cmap.weights)
    reach = _reachable(cmap, free, start or omap.viewpoint())
    origin = start or omap.viewpoint()
    if side is not None:
        want, label = float(side), "requested"
    elif obj.front is not None:
        want, label = float(obj.front), "front"
    elif origin is not None:
        want, label = math.atan2(origin.y - center[1], origin.x - center[0]), "nearest"
    else:
        want, label = None, "nearest"

    d0 = robot_radius + margin
    band = 0.75 * g.resolution
    extra = 0.0
    while extra <= max_extra + 1e-9:
        ring = reach & (np.abs(dist - (d0 + extra)) <= band)
        rc = np.argwhere(ring)
        if len(rc):
            xy = cmap.to_world(rc)
            bearing = np.arctan2(xy[:, 1] - center[1], xy[:, 0] - center[0])
            off = np.zeros(len(rc)) if want is None else np.abs(wrap_angle(bearing - want))
            for k, tol in enumerate(SIDE_TOLERANCES):
                ok = off <= tol + 1e-9
                if not ok.any():
                    continue
                # among the acceptable cells: closest to the wanted bearing, then most clearance
                clear = cmap.clearance[rc[ok, 0], rc[ok, 1]]
                # a cell the map saw free beats an unknown one (a LiDAR shadow may hide anything)
                unseen = cmap.unknown[rc[ok, 0], rc[ok, 1]]
                score = off[ok] - 0.2 * np.minimum(clear, 1.0) + UNSEEN_PENALTY * unseen
                if origin is not None and label == "nearest":
                    score = score + 0.1 * np.hypot(xy[ok, 0] - origin.x, xy[ok, 1] - origin.y)
                best = np.flatnonzero(ok)[int(np.argmin(score))]
                p = xy[best]
                yaw = math.atan2(center[1] - p[1], center[0] - p[0])
                fell = k > 0 and want is not None and label != "nearest"
                note = None
                if fell:
                    note = f"the {label} side of {obj_id} is blocked; the goal is {math.degrees(off[best]):.0f} deg off it"
                if extra > 0:
                    note = (note + "; " if note else "") + f"stand-off widened by {extra:.2f} m"
                return GoalChoice(Pose2D(float(p[0]), float(p[1]), yaw),
                                  "fallback" if fell or extra > 0 else label, d0 + extra, note)
        extra += g.resolution
    raise InputError(f"no free, reachable pose within {d0 + max_extra:.2f} m of {obj_id!r}: "
                     "it is boxed in or outside the mapped free space.")


def _reachable(cmap: Costmap, free: np.ndarray, origin: Pose2D | None) -> np.ndarray:
    """Free cells connected (8-neighbourhood) to the origin; all free cells when it is unknown."""
    if origin is None:
        return free
    labels, _ = ndimage.label(free, structure=np.ones((3, 3), bool))
    rc = cmap.to_cells(np.array([[origin.x, origin.y]]))[0]
    if not cmap.inside(rc[None])[0]:
        return free
    r = int(math.ceil(cmap.robot_radius / cmap.resolution)) + 1
    win = labels[max(0, rc[0] - r):rc[0] + r + 1, max(0, rc[1] - r):rc[1] + r + 1]
    ids = np.unique(win[win > 0])  # a start inside the soft zone still reaches its neighbourhood
    return np.isin(labels, ids) if len(ids) else free
