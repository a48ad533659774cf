"""The robot as the console and the demo drive it: a navigator plus what an operator watches
(pose, goal, planned and driven path), and a second look at the goal when the way there
showed obstacles the map did not have.

    robot = Robot(make_navigator("sim", scene=..., grid=..., omap=...), costmap=lambda: cmap)
    sched.run(mission_executor(robot, MapCache(omap, grid)))

The goal pose is chosen on the map's costmap. A simulated (or any) robot that senses what the
map missed may find that goal too close to something; it then stops with a failure. When its
navigator keeps the costmap it built while driving (``navigator.costmap``), the goal is chosen
again on that costmap, from where the robot stands, up to ``retries`` times.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import numpy as np

from ambinav.errors import AmbinavError, InputError
from ambinav.geometry.camera import Pose2D

MAX_DRIVEN = 4000  # poses kept of the live driven path


class Robot:
    """A Navigator (same protocol) that records what the page shows live."""

    def __init__(self, navigator, *, costmap: Callable[[], object] | None = None,
                 on_stop: Callable[[Pose2D], None] | None = None, retries: int = 2):
        self.inner = navigator
        self.name = navigator.name
        self.costmap = costmap or (lambda: None)
        self.on_stop = on_stop
        self.retries = retries
        self.goal: Pose2D | None = None
        self.planned: np.ndarray | None = None
        self.driven: list[list[float]] = []
        self.remaining: float | None = None
        self.moving = False
        self.mission: str | None = None
        self.target: tuple[object, str] | None = None  # (ObjectMap, object id) of the mission
        self.notes: list[str] = []
        self._pose: Pose2D | None = None

    def current_pose(self) -> Pose2D | None:
        return self.inner.current_pose() or self._pose

    def close(self) -> None:
        self.inner.close()

    def navigate(self, goal: Pose2D, *, cancel: threading.Event | None = None, feedback=None):
        from ambinav.navigation.goal import choose_goal

        self.driven, self.notes = [], []
        self.moving = True
        try:
            result = self._drive(goal, cancel, feedback, fresh=True)
            for _ in range(self.retries):
                sensed = getattr(self.inner, "costmap", None)
                if result.ok or self.target is None or sensed is None or (cancel is not None and cancel.is_set()):
                    break
                omap, oid = self.target
                try:
                    choice = choose_goal(omap, oid, sensed, start=self.current_pose())
                except AmbinavError:
                    break
                self.notes.append(f"first try: {result.reason}; goal chosen again with what the robot saw")
                result = self._drive(choice.pose, cancel, feedback, fresh=False)
            if self.notes:
                result.details["retried"] = list(self.notes)
            return result
        finally:
            self.moving = False
            pose = self.current_pose()
            if pose is not None and self.on_stop is not None:
                self.on_stop(pose)

    def _drive(self, goal: Pose2D, cancel, feedback, fresh: bool):
        from ambinav.navigation.planner import plan

        start = self.current_pose()
        self.goal, self.remaining, self.planned = goal, None, None
        cmap = getattr(self.inner, "costmap", None) if not fresh else None
        cmap = cmap or self.costmap()
        if start is not None and cmap is not None:
            try:
                self.planned = plan(cmap, start, goal)
            except InputError:
                self.planned = None
        traj = getattr(self.inner, "trajectory", None)
        mark = len(traj) if traj is not None else 0
        before = list(self.driven)

        def on_feedback(info: dict) -> None:
            if info.get("pose") is not None:
                self._pose = Pose2D(*info["pose"][:3])
                if traj is None and len(self.driven) < MAX_DRIVEN:
                    self.driven.append([round(v, 3) for v in info["pose"][:2]])
            if info.get("distance_remaining") is not None:
                self.remaining = float(info["distance_remaining"])
            if feedback is not None:
                feedback(info)

        def trail():
            pts = [[round(p.x, 3), round(p.y, 3)] for p in traj[mark::2]]
            if len(traj) > mark:
                pts.append([round(traj[-1].x, 3), round(traj[-1].y, 3)])
            return (before + pts)[-MAX_DRIVEN:]

        stop = threading.Event()
        follower = None
        if traj is not None:  # the simulator records every step: show it while it drives
            def follow():
                while not stop.wait(0.1):
                    self.driven = trail()
            follower = threading.Thread(target=follow, daemon=True)
            follower.start()
        try:
            return self.inner.navigate(goal, cancel=cancel, feedback=on_feedback)
        finally:
            if follower is not None:
                stop.set()
                follower.join()
                self.driven = trail()

    def to_dict(self) -> dict:
        pose = self.current_pose()
        return {"backend": self.name, "pose": None if pose is None else [round(v, 3) for v in pose.as_list()],
                "moving": self.moving, "mission": self.mission,
                "goal": None if self.goal is None else [round(v, 3) for v in self.goal.as_list()],
                "planned": None if self.planned is None else np.round(self.planned, 3).tolist(),
                "driven": self.driven, "remaining": None if self.remaining is None else round(self.remaining, 2)}


def mission_executor(robot: Robot, cache):
    """``executor(mission, cancel) -> Outcome`` for ``Scheduler.run``: the goal on the mission's
    map (``ambinav.mission.execute``), driven by ``robot``."""
    from ambinav.mission.execute import NavigationExecutor

    inner = NavigationExecutor(robot, cache=cache)

    def run(mission, cancel):
        robot.mission = mission.id
        robot.target = (cache.omap(mission), mission.target)
        out = inner(mission, cancel)
        if robot.notes and robot.goal is not None:  # the goal was chosen again: record the one driven to
            out.goal = robot.goal
            out.extra = {**(out.extra or {}), "goal_retried": list(robot.notes)}
        return out

    return run
