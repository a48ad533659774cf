"""Running a mission: compute its goal pose on its map, then hand it to a navigator.

    nav = make_navigator("sim", scene="out/render/scene.json", grid="out/render/map.yaml",
                         omap="out/map/objects.json")
    sched.run(NavigationExecutor(nav, omap="out/map/objects.json", grid="out/render/map.yaml"))

The goal is computed when the mission starts, from where the robot is then (so it is
reachable from there); ``check_mission`` computes it once when the mission is added, to
refuse an unknown target or an unreachable object early.
"""

from __future__ import annotations

import threading
from pathlib import Path

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.occupancy import OccupancyGrid
from ambinav.mission.model import Mission, Status
from ambinav.mission.scheduler import Outcome
from ambinav.navigation.base import CANCELLED, SUCCEEDED, Navigator
from ambinav.navigation.costmap import ROBOT_RADIUS, Costmap, build_costmap
from ambinav.navigation.goal import GoalChoice, choose_goal


class MapCache:
    """Object maps and costmaps by file, loaded once (a robot keeps its map)."""

    def __init__(self, omap: ObjectMap | str | Path | None = None, grid: OccupancyGrid | str | Path | None = None,
                 robot_radius: float = ROBOT_RADIUS):
        self.default_map, self.default_grid = omap, grid
        self.robot_radius = robot_radius
        self._maps: dict[str, ObjectMap] = {}
        self._costmaps: dict[tuple[str, str], Costmap] = {}

    def omap(self, mission: Mission) -> ObjectMap:
        src = mission.map or self.default_map
        if src is None:
            raise InputError(f"mission {mission.id} names no object map (objects.json).")
        if isinstance(src, ObjectMap):
            return src
        key = str(src)
        if key not in self._maps:
            self._maps[key] = ObjectMap.load(key)
        return self._maps[key]

    def costmap(self, mission: Mission) -> Costmap:
        src = mission.grid or self.default_grid
        if src is None:
            raise InputError(f"mission {mission.id} names no occupancy map (map.yaml).")
        omap = self.omap(mission)
        key = (str(id(src)) if isinstance(src, OccupancyGrid) else str(src), str(id(omap)))
        if key not in self._costmaps:
            grid = src if isinstance(src, OccupancyGrid) else OccupancyGrid.load(src)
            self._costmaps[key] = build_costmap(grid, omap, robot_radius=self.robot_radius)
        return self._costmaps[key]

    def goal(self, mission: Mission, start: Pose2D | None) -> GoalChoice:
        side = mission.extra.get("side")
        if side is not None:
            try:
                side = float(side)
            except (TypeError, ValueError):
                raise InputError(f"mission {mission.id}: side must be a yaw in radians, got {side!r}.") from None
        return choose_goal(self.omap(mission), mission.target, self.costmap(mission), start=start, side=side,
                           robot_radius=self.robot_radius)


def check_mission(cache: MapCache):
    """A ``validate`` hook for ``Scheduler.add``: the target must be in the map and have a
    free, reachable goal pose; stores that pose in the mission."""
    def validate(mission: Mission) -> Mission:
        choice = cache.goal(mission, None)
        mission.goal = choice.pose
        if choice.note:
            mission.extra["goal_note"] = choice.note
        return mission
    return validate


class NavigationExecutor:
    """``executor(mission, cancel) -> Outcome`` for ``Scheduler.run``."""

    def __init__(self, navigator: Navigator, omap=None, grid=None, *, cache: MapCache | None = None,
                 on_feedback=None):
        self.navigator = navigator
        self.cache = cache or MapCache(omap, grid)
        self.on_feedback = on_feedback

    def __call__(self, mission: Mission, cancel: threading.Event) -> Outcome:
        choice = self.cache.goal(mission, self.navigator.current_pose())
        fb = None if self.on_feedback is None else (lambda info: self.on_feedback(mission, info))
        result = self.navigator.navigate(choice.pose, cancel=cancel, feedback=fb)
        extra = {"navigation": result.to_dict(), "goal_side": choice.side}
        if choice.note:
            extra["goal_note"] = choice.note
        if result.status == SUCCEEDED:
            reason = result.reason
            if mission.action not in ("go_to", "find", "look_at"):
                reason += f" The action {mission.action!r} needs a manipulator and was not carried out."
            return Outcome(Status.SUCCEEDED, reason, choice.pose, extra)
        status = Status.CANCELLED if result.status == CANCELLED else Status.FAILED
        return Outcome(status, result.reason, choice.pose, extra)
