"""Navigator ``sim``: a differential-drive robot driven along the planned path by pure pursuit,
checked against the scene's true geometry at every step.

    nav = make_navigator("sim", scene="scenes/meeting-room-1.json", grid="out/render/map.yaml",
                         omap="out/map/objects.json")
    nav.navigate(goal_pose(omap, "chair7", grid))     # NavResult(status="succeeded", ...)

The planner sees what the robot knows (the LiDAR ``map.yaml`` and the object map); collisions
are judged on what is really there (the scene spec: room walls and every object standing on
the floor below the robot's height). The robot is a disc of ``robot_radius``; it "touches"
something when the disc and the object's footprint (or a wall) intersect.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D, wrap_angle
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.occupancy import FREE, OCCUPIED, OccupancyGrid
from ambinav.navigation.base import (
    CANCELLED,
    FAILED,
    SUCCEEDED,
    Feedback,
    NavResult,
    register_navigator,
)
from ambinav.navigation.costmap import (
    ROBOT_HEIGHT,
    ROBOT_RADIUS,
    UNKNOWN_COST,
    Costmap,
    build_costmap,
    costmap_from_obstacles,
)
from ambinav.navigation.planner import path_length, plan, segment_clear

# --- the true geometry of a scene -------------------------------------------------------------

@dataclass
class SceneWorld:
    """Collision geometry: the room polygon (m, 2) and blocking object footprints as
    rectangles (centres (n, 2), yaws (n,), half sizes (n, 2)), with their ids."""

    polygon: np.ndarray
    ids: list[str]
    centers: np.ndarray
    yaws: np.ndarray
    half: np.ndarray

    @classmethod
    def from_scene(cls, scene, robot_height: float = ROBOT_HEIGHT) -> SceneWorld:
        from ambinav.sim.scene import as_scene, base_height, load_scene

        if isinstance(scene, str | Path):
            scene = load_scene(scene)
        scene = as_scene(scene)
        keep = [o for o in scene.objects
                if o.on is None and o.category not in ("window", "door")
                and base_height(scene, o) < robot_height and o.size[2] > 0.02]
        return cls(np.asarray(scene.room.polygon, float), [o.id for o in keep],
                   np.array([o.position for o in keep], float).reshape(-1, 2),
                   np.array([o.yaw for o in keep], float),
                   np.array([[o.size[0] / 2, o.size[1] / 2] for o in keep], float).reshape(-1, 2))

    def distances(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """For points (m, 2): distance (m,) to the room boundary (negative outside the room)
        and distances (m, n) to each object footprint (0 inside)."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        a, b = self.polygon, np.roll(self.polygon, -1, axis=0)
        ab = b - a
        t = np.clip(((xy[:, None] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
        dw = np.linalg.norm(xy[:, None] - (a + t[..., None] * ab), axis=-1).min(axis=1)
        dw = np.where(_in_polygon(xy, self.polygon), dw, -dw)
        if not self.ids:
            return dw, np.zeros((len(xy), 0))
        d = xy[:, None, :] - self.centers[None]
        c, s = np.cos(self.yaws), np.sin(self.yaws)
        local = np.stack([d[..., 0] * c + d[..., 1] * s, -d[..., 0] * s + d[..., 1] * c], axis=-1)
        out = np.maximum(np.abs(local) - self.half[None], 0.0)
        return dw, np.linalg.norm(out, axis=-1)

    def clearance(self, xy: np.ndarray) -> tuple[np.ndarray, list[str]]:
        """(m,) distance from each point to the nearest wall or object, and what that is."""
        dw, do = self.distances(xy)
        if do.shape[1] == 0:
            return dw, ["wall"] * len(dw)
        k = do.argmin(axis=1)
        dob = do[np.arange(len(k)), k]
        what = [self.ids[j] if dob[i] < dw[i] else "wall" for i, j in enumerate(k)]
        return np.minimum(dw, dob), what


def _in_polygon(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    x, y = pts[:, 0:1], pts[:, 1:2]
    x0, y0 = poly[:, 0][None], poly[:, 1][None]
    x1, y1 = np.roll(poly[:, 0], -1)[None], np.roll(poly[:, 1], -1)[None]
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return ((crosses & (x < xc)).sum(axis=1) % 2) == 1


def scene_grid(scene, resolution: float = 0.05, pad: float = 0.5,
               robot_height: float = ROBOT_HEIGHT) -> OccupancyGrid:
    """Ground-truth occupancy of a scene: free inside the room, occupied outside it and under
    every object that blocks the robot."""
    world = scene if isinstance(scene, SceneWorld) else SceneWorld.from_scene(scene, robot_height)
    lo, hi = world.polygon.min(axis=0) - pad, world.polygon.max(axis=0) + pad
    cols, rows = (np.ceil((hi - lo) / resolution)).astype(int)
    grid = OccupancyGrid(np.zeros((rows, cols), np.int8), resolution, (float(lo[0]), float(lo[1]), 0.0))
    grid.data = np.where(world_mask(world, grid), OCCUPIED, FREE).astype(np.int8)
    return grid


def world_mask(world: SceneWorld, grid: OccupancyGrid) -> np.ndarray:
    """(rows, cols) bool on ``grid``'s cells: outside the room or under a blocking object."""
    lo = np.asarray(grid.origin[:2], float)
    res = grid.resolution
    mask = np.zeros(grid.shape, np.uint8)
    to_px = lambda p: np.round(((np.asarray(p) - lo) / res - 0.5) * 8).astype(np.int32)  # noqa: E731
    cv2.fillPoly(mask, [to_px(world.polygon)], 1, shift=3)
    rects = []
    for c, yaw, h in zip(world.centers, world.yaws, world.half, strict=True):
        R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
        rects.append(to_px((np.array([[h[0], h[1]], [-h[0], h[1]], [-h[0], -h[1]], [h[0], -h[1]]]) @ R.T) + c))
    if rects:
        cv2.fillPoly(mask, rects, 0, shift=3)
    return mask == 0


# --- the robot and its controller --------------------------------------------------------------

@dataclass
class DriveLimits:
    max_speed: float = 0.5  # m/s
    max_turn: float = 1.5  # rad/s
    lookahead: float = 0.35  # m
    xy_tolerance: float = 0.08  # m: "arrived" when this close to the goal position...
    yaw_tolerance: float = 0.1  # rad: ...and facing the goal yaw this closely
    dt: float = 0.05  # s of simulated time per step
    sensor_range: float = 1.5  # m: the obstacle-avoidance depth camera (0 = none)
    sensor_fov: float = math.radians(90)  # rad, centred on the heading
    sense_period: float = 0.25  # s between obstacle updates


def pursuit_target(path: np.ndarray, xy: np.ndarray, seg: int, lookahead: float) -> tuple[np.ndarray, int]:
    """The point ``lookahead`` metres ahead of the robot's projection on the path (n, 2),
    searching from segment ``seg`` on; returns it and the segment the robot is on."""
    a, b = path[seg:-1], path[seg + 1:]
    ab = b - a
    L2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
    t = np.clip(((xy - a) * ab).sum(axis=1) / L2, 0.0, 1.0)
    proj = a + t[:, None] * ab
    k = int(np.argmin(np.linalg.norm(proj - xy, axis=1)))
    seg = seg + k
    p = proj[k]
    left = lookahead
    i = seg
    while i < len(path) - 1:
        step = float(np.linalg.norm(path[i + 1] - p))
        if step >= left:
            return p + (path[i + 1] - p) * (left / step), seg
        left -= step
        p = path[i + 1]
        i += 1
    return path[-1].copy(), seg


def pure_pursuit(pose: Pose2D, target: np.ndarray, goal_dist: float, lim: DriveLimits) -> tuple[float, float]:
    """(v, w): turn in place towards a target far off the heading, else follow the arc through it."""
    dx, dy = target[0] - pose.x, target[1] - pose.y
    alpha = float(wrap_angle(math.atan2(dy, dx) - pose.yaw))
    if abs(alpha) > 0.9:
        return 0.0, math.copysign(lim.max_turn, alpha)
    ld = max(math.hypot(dx, dy), 1e-6)
    v = min(lim.max_speed * (1.0 - 0.5 * abs(alpha)), 1.2 * goal_dist + 0.03)
    w = 2.0 * math.sin(alpha) / ld * v
    if abs(w) > lim.max_turn:
        v *= lim.max_turn / abs(w)
        w = math.copysign(lim.max_turn, w)
    return v, w


def step_pose(pose: Pose2D, v: float, w: float, dt: float) -> Pose2D:
    """Exact integration of a differential-drive motion (v m/s, w rad/s) over dt."""
    if abs(w) < 1e-9:
        return Pose2D(pose.x + v * dt * math.cos(pose.yaw), pose.y + v * dt * math.sin(pose.yaw), pose.yaw)
    yaw = pose.yaw + w * dt
    r = v / w
    return Pose2D(pose.x + r * (math.sin(yaw) - math.sin(pose.yaw)),
                  pose.y - r * (math.cos(yaw) - math.cos(pose.yaw)), float(wrap_angle(yaw)))


# --- the navigator -------------------------------------------------------------------------------

class SimNavigator:
    """Plans on the costmap, drives with pure pursuit, senses nearby obstacles the map missed
    (as the robot's obstacle-avoidance camera would) and replans; judges collisions on the scene."""

    name = "sim"

    def __init__(self, scene=None, grid=None, omap=None, start: Pose2D | None = None, *,
                 robot_radius: float = ROBOT_RADIUS, limits: DriveLimits | None = None,
                 realtime: float = 0.0, world: SceneWorld | None = None, costmap: Costmap | None = None):
        if world is None and scene is None:
            raise InputError("the sim navigator needs a scene (scene.json) to check collisions against.")
        self.world = world or SceneWorld.from_scene(scene)
        if isinstance(grid, str | Path):
            grid = OccupancyGrid.load(grid)
        if isinstance(omap, str | Path):
            omap = ObjectMap.load(omap)
        self.omap = omap
        self.grid = grid if grid is not None else (costmap.grid if costmap else scene_grid(self.world))
        self.robot_radius = robot_radius
        self.costmap = costmap or build_costmap(self.grid, omap, robot_radius=robot_radius)
        self._truth = world_mask(self.world, self.grid)  # what the camera would see, on the map's cells
        self._cells_xy = None
        self.limits = limits or DriveLimits()
        self.realtime = realtime  # 0 = as fast as possible, 1 = wall-clock speed
        if start is None and scene is not None:
            start = _first_point(scene)
        if start is None:
            raise InputError("the sim navigator needs a start pose (the scene has no snapshot point).")
        self.pose = start
        self.trajectory: list[Pose2D] = [start]

    def current_pose(self) -> Pose2D:
        return self.pose

    def close(self) -> None:
        pass

    def sense(self) -> bool:
        """Add true obstacles inside the sensor cone to the costmap; True when something new."""
        lim = self.limits
        if lim.sensor_range <= 0:
            return False
        res, (rows, cols) = self.grid.resolution, self.grid.shape
        r = int(math.ceil(lim.sensor_range / res))
        c0 = self.costmap.to_cells([[self.pose.x, self.pose.y]])[0]
        r0, r1 = max(0, c0[0] - r), min(rows, c0[0] + r + 1)
        k0, k1 = max(0, c0[1] - r), min(cols, c0[1] + r + 1)
        if r0 >= r1 or k0 >= k1:
            return False
        new = self._truth[r0:r1, k0:k1] & ~self.costmap.obstacle[r0:r1, k0:k1]
        if not new.any():
            return False
        rr, kk = np.nonzero(new)
        xy = self.costmap.to_world(np.stack([rr + r0, kk + k0], axis=1))
        d = xy - (self.pose.x, self.pose.y)
        seen = (np.hypot(d[:, 0], d[:, 1]) <= lim.sensor_range) & (
            np.abs(wrap_angle(np.arctan2(d[:, 1], d[:, 0]) - self.pose.yaw)) <= lim.sensor_fov / 2)
        if not seen.any():
            return False
        obstacle = self.costmap.obstacle.copy()
        obstacle[rr[seen] + r0, kk[seen] + k0] = True
        fresh = costmap_from_obstacles(self.grid, obstacle, robot_radius=self.robot_radius)
        fresh.weights[fresh.unknown & np.isfinite(fresh.weights)] += UNKNOWN_COST
        self.costmap = fresh
        return True

    def navigate(self, goal: Pose2D, *, cancel: threading.Event | None = None,
                 feedback: Feedback | None = None) -> NavResult:
        lim = self.limits
        self.sense()
        try:
            path = plan(self.costmap, self.pose, goal)
        except InputError as e:
            return NavResult(FAILED, f"no plan: {e}", self.pose)
        first_length = path_length(path)
        budget = 3.0 * first_length / lim.max_speed + 4.0 * math.pi / lim.max_turn + 20.0
        t, seg, driven, replans = 0.0, 0, 0.0, 0
        min_clear, min_what = math.inf, ""
        gxy = np.array([goal.x, goal.y])
        last_fb = last_sense = 0.0
        phase = "drive"
        stats = lambda: {"replans": replans, "plan_length": round(first_length, 3)}  # noqa: E731
        while True:
            if cancel is not None and cancel.is_set():
                return self._result(CANCELLED, "cancelled while driving", driven, t, min_clear, min_what, stats())
            dist = float(np.hypot(*(gxy - (self.pose.x, self.pose.y))))
            yaw_err = float(wrap_angle(goal.yaw - self.pose.yaw))
            if phase == "drive" and dist <= lim.xy_tolerance * 0.5:
                phase = "turn"
            if phase == "turn" and abs(yaw_err) <= lim.yaw_tolerance * 0.5:
                break
            if t > budget:
                return self._result(FAILED, f"did not arrive within {budget:.0f} s; stopped {dist:.2f} m "
                                    "from the goal", driven, t, min_clear, min_what, stats())
            if phase == "drive" and t - last_sense >= lim.sense_period:
                last_sense = t
                if self.sense() and not _path_clear(self.costmap, self.pose, path[seg + 1:]):
                    replans += 1
                    try:
                        path, seg = plan(self.costmap, self.pose, goal), 0
                    except InputError as e:
                        return self._result(FAILED, f"an obstacle the map did not show blocks the way: {e}",
                                            driven, t, min_clear, min_what, stats())
            if phase == "drive":
                target, seg = pursuit_target(path, np.array([self.pose.x, self.pose.y]), seg, lim.lookahead)
                v, w = pure_pursuit(self.pose, target, dist, lim)
            else:
                v, w = 0.0, float(np.clip(2.0 * yaw_err, -lim.max_turn, lim.max_turn))
                if abs(w) < 0.1:
                    w = math.copysign(0.1, yaw_err)
            nxt = step_pose(self.pose, v, w, lim.dt)
            (clear,), (what,) = self.world.clearance(np.array([[nxt.x, nxt.y]]))
            clear -= self.robot_radius
            if clear <= 0.0:
                return self._result(FAILED, f"stopped before hitting {_name(what)} at ({nxt.x:.2f}, "
                                    f"{nxt.y:.2f})", driven, t, min_clear, min_what, stats())
            if clear < min_clear:
                min_clear, min_what = float(clear), what
            driven += math.hypot(nxt.x - self.pose.x, nxt.y - self.pose.y)
            self.pose = nxt
            self.trajectory.append(nxt)
            t += lim.dt
            if self.realtime > 0:
                time.sleep(lim.dt / self.realtime)
            if feedback is not None and t - last_fb >= 0.5:
                last_fb = t
                feedback({"pose": self.pose.as_list(), "distance_remaining": dist, "time": round(t, 2)})
        dist = float(np.hypot(goal.x - self.pose.x, goal.y - self.pose.y))
        yaw_err = abs(float(wrap_angle(goal.yaw - self.pose.yaw)))
        return self._result(SUCCEEDED, f"arrived {dist:.2f} m and {math.degrees(yaw_err):.0f} deg from the goal",
                            driven, t, min_clear, min_what, stats())

    def _result(self, status, reason, driven, t, min_clear, min_what, stats) -> NavResult:
        return NavResult(status, reason, self.pose, None, round(driven, 3), round(t, 2),
                         {"min_clearance": round(min_clear, 3), "closest": min_what, **stats})


def _path_clear(cmap: Costmap, pose: Pose2D, rest: np.ndarray) -> bool:
    pts = np.vstack([[pose.x, pose.y], rest]) if len(rest) else np.array([[pose.x, pose.y]])
    return all(segment_clear(cmap, a, b, cmap.robot_radius) for a, b in zip(pts[:-1], pts[1:], strict=True))


def _name(what: str) -> str:
    return "a wall" if what == "wall" else f"object {what!r}"


def _first_point(scene) -> Pose2D | None:
    from ambinav.sim.scene import as_scene, load_scene

    spec = load_scene(scene) if isinstance(scene, str | Path) else as_scene(scene)
    return Pose2D(*spec.snapshot_points[0].pose) if spec.snapshot_points else None


@register_navigator("sim")
def _make_sim(**kwargs) -> SimNavigator:
    return SimNavigator(**kwargs)
