"""The sim navigator: pure pursuit on a real rendered room, collisions judged on the scene."""

import math
import threading

import numpy as np
import pytest

from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.occupancy import OccupancyGrid
from ambinav.mission.execute import MapCache, NavigationExecutor, check_mission
from ambinav.mission.model import Mission, Status
from ambinav.mission.scheduler import Scheduler
from ambinav.navigation.base import make_navigator
from ambinav.navigation.sim import DriveLimits, SceneWorld, scene_grid, step_pose
from ambinav.sim.scene import load_scene

ROOM = {"name": "box", "room": {"polygon": [[0, 0], [6, 0], [6, 4], [0, 4]]},
        "objects": [{"id": "cabinet-1", "category": "cabinet", "position": [3.0, 2.0], "yaw": 0.0,
                     "size": [0.6, 1.0, 1.0]}],
        "snapshot_points": [{"id": "p1", "pose": [1.0, 2.0, 0.0]}]}


def test_diff_drive_integration_is_exact_on_a_circle():
    p = Pose2D(0.0, 0.0, 0.0)
    for _ in range(50):
        p = step_pose(p, v=math.pi / 2, w=math.pi / 2, dt=0.04)  # radius 1 m, half a circle in 2 s
    assert (p.x, p.y) == pytest.approx((0.0, 2.0), abs=1e-9)
    assert abs(abs(p.yaw) - math.pi) < 1e-9


def test_mission_to_chair7_in_the_demo_room(demo_room, tmp_path):
    omap_path, grid_path = demo_room / "objects.json", demo_room / "map.yaml"
    assert "chair7" in ObjectMap.load(omap_path).by_id
    nav = make_navigator("sim", scene=demo_room / "scene.json", grid=grid_path, omap=omap_path)
    cache = MapCache(omap_path, grid_path)
    sched = Scheduler(tmp_path / "missions.db")
    m = sched.add(Mission(target="chair7", map=str(omap_path), grid=str(grid_path)),
                  validate=check_mission(cache))
    assert m.status is Status.SCHEDULED and m.goal is not None
    sched.run(NavigationExecutor(nav, cache=cache), poll=0.02, until_idle=True)
    done = sched.get(m.id)
    assert done.status is Status.SUCCEEDED, done.reason
    stop = nav.current_pose()
    assert math.hypot(stop.x - done.goal.x, stop.y - done.goal.y) <= 0.3
    assert abs(math.remainder(stop.yaw - done.goal.yaw, 2 * math.pi)) < 0.2
    # judged on the true scene: the robot's disc never touched a wall or an object
    world = SceneWorld.from_scene(load_scene(demo_room / "scene.json"))
    clear, what = world.clearance(np.array([[p.x, p.y] for p in nav.trajectory]))
    assert clear.min() > nav.robot_radius, what[int(np.argmin(clear))]
    # and it stopped beside the chair the map calls chair7 (its true footprint, for evaluation)
    truth = ObjectMap.load(omap_path).get("chair7").extra["scene_id"]
    k = world.ids.index(truth)
    _, d = world.distances(np.array([[stop.x, stop.y]]))
    assert 0.25 < d[0, k] < 0.7
    assert done.extra["navigation"]["status"] == "succeeded"


def test_unmapped_obstacle_is_sensed_and_avoided_or_stops_the_blind_robot(tmp_path):
    empty = dict(ROOM, objects=[])
    grid = scene_grid(SceneWorld.from_scene(empty))  # the robot's map does not know the cabinet
    blind = make_navigator("sim", scene=ROOM, grid=grid, limits=DriveLimits(sensor_range=0.0))
    r = blind.navigate(Pose2D(5.0, 2.0, 0.0))
    assert r.status == "failed" and r.reason.startswith("stopped before hitting object 'cabinet-1'")
    assert r.details["min_clearance"] >= 0 and r.pose.x < 3.0 - 0.25
    seeing = make_navigator("sim", scene=ROOM, grid=grid)
    r = seeing.navigate(Pose2D(5.0, 2.0, 0.0))
    assert r.status == "succeeded", r.reason
    assert r.details["replans"] >= 1 and r.details["min_clearance"] > 0


def test_no_plan_and_cancel(tmp_path):
    nav = make_navigator("sim", scene=ROOM)
    r = nav.navigate(Pose2D(3.0, 2.0, 0.0))
    assert r.status == "failed" and "inside an obstacle" in r.reason
    cancel = threading.Event()
    cancel.set()
    r = nav.navigate(Pose2D(5.0, 0.8, 0.0), cancel=cancel)
    assert r.status == "cancelled"


def test_missions_with_bad_targets_fail_and_the_queue_goes_on(tmp_path):
    grid = scene_grid(SceneWorld.from_scene(ROOM))
    grid_path = grid.save(tmp_path / "map.yaml")
    omap = ObjectMap.from_dict({"objects": [{"id": "cabinet1", "category": "cabinet", "center": [3.0, 2.0, 0.5],
                                             "size": [0.6, 1.0, 1.0], "yaw": 0.0}],
                                "snapshot_points": [{"id": "p1", "pose": [1.0, 2.0, 0.0]}]})
    omap_path = omap.save(tmp_path / "objects.json")
    sched = Scheduler(tmp_path / "m.db")
    ghost = sched.add(Mission(target="chair99", map=str(omap_path), grid=str(grid_path)))  # unchecked
    good = sched.add(Mission(target="cabinet1", map=str(omap_path), grid=str(grid_path)))
    (tmp_path / "bad.yaml").write_text("image: map.pgm\nresolution: [oops\n")
    broken = sched.add(Mission(target="cabinet1", map=str(omap_path), grid=str(tmp_path / "bad.yaml")))
    nav = make_navigator("sim", scene=ROOM, grid=grid)
    sched.run(NavigationExecutor(nav), poll=0.02, until_idle=True)
    assert sched.get(ghost.id).status is Status.FAILED
    assert sched.get(ghost.id).reason == "there is no object 'chair99' in the map."
    assert sched.get(broken.id).status is Status.FAILED and "bad.yaml: not valid YAML" in sched.get(broken.id).reason
    assert sched.get(good.id).status is Status.SUCCEEDED, sched.get(good.id).reason
    assert OccupancyGrid.load(grid_path).shape == grid.shape
