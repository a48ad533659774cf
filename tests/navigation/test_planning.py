"""Costmap, goal poses and A* on a hand-built meeting room."""

import math

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.occupancy import OCCUPIED, UNKNOWN
from ambinav.navigation.costmap import build_costmap, object_polygon
from ambinav.navigation.goal import choose_goal, goal_pose
from ambinav.navigation.planner import PLANNERS, path_cost, path_length, plan, segment_clear


def _dist_to_rect(p, obj):
    poly = object_polygon(obj)
    c = obj.xy
    yaw = obj.yaw or 0.0
    local = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]]) @ (np.asarray(p) - c)
    half = obj.size[:2] / 2
    d = np.maximum(np.abs(local) - half, 0)
    assert len(poly) == 4
    return float(np.hypot(*d))


def test_costmap_marks_footprints_and_inflates(meeting_room):
    omap, grid = meeting_room
    cmap = build_costmap(grid, omap, robot_radius=0.25)
    table_cell = cmap.to_cells([[4.0, 3.1]])[0]
    assert cmap.obstacle[tuple(table_cell)]
    # 0.2 m from the table's long side: lethal; 0.4 m away: free but costlier than open floor
    near = cmap.to_cells([[4.0, 3.1 + 0.55 + 0.2]])[0]
    mid = cmap.to_cells([[4.0, 3.1 + 0.55 + 0.4]])[0]
    far = cmap.to_cells([[6.5, 5.5]])[0]
    assert not np.isfinite(cmap.weights[tuple(near)])
    assert 1.0 < cmap.weights[tuple(mid)] < np.inf
    assert cmap.weights[tuple(far)] == 1.0
    # the wall TV hangs above the robot and does not block the floor in front of the wall
    tv_floor = cmap.to_cells([[7.7, 3.0]])[0]
    assert not cmap.obstacle[tuple(tv_floor)]
    assert cmap.clearance[tuple(far)] == pytest.approx(min(8 - 0.1 - 6.5, 6.5 - 0.1 - 5.5, 7.9 - 6.5), abs=0.06)


def test_goal_in_front_of_the_chair_facing_it(meeting_room):
    omap, grid = meeting_room
    # chair9's front points along +x, into the room
    g = choose_goal(omap, "chair9", grid)
    assert g.side == "front" and g.note is None
    obj = omap.get("chair9")
    assert g.pose.x > obj.xy[0] + 0.27 and abs(g.pose.y - obj.xy[1]) < 0.1
    assert _dist_to_rect([g.pose.x, g.pose.y], obj) == pytest.approx(0.25 + 0.15, abs=0.06)
    facing = math.atan2(obj.xy[1] - g.pose.y, obj.xy[0] - g.pose.x)
    assert abs(math.remainder(g.pose.yaw - facing, 2 * math.pi)) < 1e-6


def test_blocked_front_falls_back_to_another_side(meeting_room):
    omap, grid = meeting_room
    # chair7 faces the table (south); the gap between them is too narrow for the robot
    g = choose_goal(omap, "chair7", grid)
    assert g.side == "fallback" and "front side of chair7 is blocked" in g.note
    cmap = build_costmap(grid, omap)
    assert np.isfinite(cmap.weights[tuple(cmap.to_cells([[g.pose.x, g.pose.y]])[0])])
    assert _dist_to_rect([g.pose.x, g.pose.y], omap.get("table1")) > 0.25


def test_requested_side_and_nearest_side(meeting_room):
    omap, grid = meeting_room
    west = goal_pose(omap, "table1", grid, side=math.pi)
    assert west.x < 4.0 - 1.4 and abs(west.yaw) < 0.2  # west of the table, facing east
    near = choose_goal(omap, "table1", grid, start=Pose2D(4.0, 0.8))
    assert near.side == "nearest" and near.pose.y < 3.1


def test_goal_errors(meeting_room):
    omap, grid = meeting_room
    with pytest.raises(NotFoundError, match="no object 'chair99'"):
        goal_pose(omap, "chair99", grid)
    boxed = grid.data.copy()
    g2 = type(grid)(boxed, grid.resolution, grid.origin)
    rc = g2.world_to_cell([[1.0, 5.8]])[0]
    boxed[rc[0] - 30:rc[0] + 30, rc[1] - 30:rc[1] + 30] = OCCUPIED
    with pytest.raises(InputError, match="no free, reachable pose"):
        goal_pose(omap, "chair9", g2, max_extra=0.5)


@pytest.mark.parametrize("planner", sorted(PLANNERS))
def test_plan_is_collision_free_and_short(meeting_room, planner):
    omap, grid = meeting_room
    cmap = build_costmap(grid, omap)
    start, goal = Pose2D(1.5, 1.5), goal_pose(omap, "chair7", cmap)
    path = plan(cmap, start, goal, planner=planner)
    assert np.allclose(path[0], [1.5, 1.5]) and np.allclose(path[-1], [goal.x, goal.y])
    for a, b in zip(path[:-1], path[1:], strict=True):
        assert segment_clear(cmap, a, b, 0.25)
    straight = math.hypot(goal.x - 1.5, goal.y - 1.5)
    assert straight <= path_length(path) < 1.6 * straight
    assert len(path) <= 6


def test_both_astar_backends_find_equally_cheap_paths(meeting_room):
    omap, grid = meeting_room
    cmap = build_costmap(grid, omap)
    s, g = (40, 40), tuple(cmap.to_cells([[6.5, 5.5]])[0])
    a = PLANNERS["pyastar2d"](cmap.weights, s, g)
    b = PLANNERS["python"](cmap.weights, s, g)
    assert path_cost(cmap.weights, a) == pytest.approx(path_cost(cmap.weights, b), rel=1e-5)


def test_plan_bad_input(meeting_room):
    omap, grid = meeting_room
    cmap = build_costmap(grid, omap)
    with pytest.raises(InputError, match="off the map"):
        plan(cmap, Pose2D(1.5, 1.5), Pose2D(20.0, 1.0))
    with pytest.raises(InputError, match="inside an obstacle"):
        plan(cmap, Pose2D(1.5, 1.5), Pose2D(4.0, 3.1))
    with pytest.raises(InputError, match="closer than the robot radius"):
        plan(cmap, Pose2D(1.5, 1.5), Pose2D(4.0, 3.1 + 0.55 + 0.15))
    walled = grid.data.copy()
    walled[:, grid.world_to_cell([[3.0, 0]])[0][1]] = OCCUPIED  # a wall across the room
    with pytest.raises(InputError, match="no path"):
        plan(build_costmap(type(grid)(walled, grid.resolution, grid.origin)), Pose2D(1.5, 1.5), Pose2D(6.5, 5.5))
    unknown = grid.data.copy()
    unknown[:] = UNKNOWN
    blind = type(grid)(unknown, grid.resolution, grid.origin)
    with pytest.raises(InputError, match="inside an obstacle"):
        plan(build_costmap(blind, unknown_is_obstacle=True), Pose2D(1.5, 1.5), Pose2D(6.5, 5.5))
    assert len(plan(build_costmap(blind), Pose2D(1.5, 1.5), Pose2D(6.5, 5.5))) == 2  # unknown: passable


def test_start_inside_the_soft_zone_can_leave_it(meeting_room):
    omap, grid = meeting_room
    cmap = build_costmap(grid, omap)
    start = Pose2D(0.3, 0.3)  # 0.2 m from two walls: closer than the robot radius
    path = plan(cmap, start, Pose2D(6.5, 5.5))
    assert np.allclose(path[0], [0.3, 0.3]) and np.allclose(path[-1], [6.5, 5.5])


def test_no_goal_or_path_through_a_gap_in_a_scanned_wall(meeting_room):
    """A LiDAR map: unknown beyond the walls, and a gap in the south wall where the scan was
    sparse. A sofa whose front (as Level-1 guessed it) faces that wall must get its goal inside,
    and no path may leave the room through the gap (it did: unknown was passable everywhere)."""
    from ambinav.mapping.objectmap import MapObject, ObjectMap

    omap, grid = meeting_room
    data = grid.data.copy()
    xy = grid.cell_to_world(np.argwhere(np.ones(data.shape, bool))).reshape(data.shape + (2,))
    # the scan saw the walls one cell thick (the south wall's outer half is unknown)
    outside = (xy[..., 0] < 0) | (xy[..., 0] > 8.0) | (xy[..., 1] < 0.05) | (xy[..., 1] > 6.5)
    data[outside] = UNKNOWN
    gap = (np.abs(xy[..., 0] - 4.5) < 0.5) & (xy[..., 1] < 0.1)  # 1 m of the south wall unseen
    data[gap] = UNKNOWN
    scanned = type(grid)(data, grid.resolution, grid.origin)
    sofa = MapObject("sofa1", "sofa", np.array([2.4, 0.58, 0.42]), np.array([2.0, 0.85, 0.84]), yaw=0.0,
                     front=-math.pi / 2)
    room = ObjectMap([sofa], omap.snapshot_points)
    cmap = build_costmap(scanned, room)
    g = choose_goal(room, "sofa1", cmap, start=Pose2D(1.5, 3.0))
    assert g.pose.y >= 0.1 + 0.25 and g.side == "fallback"
    path = plan(cmap, Pose2D(1.5, 3.0), Pose2D(6.0, 0.5))
    dense = np.concatenate([np.linspace(a, b, 20) for a, b in zip(path[:-1], path[1:], strict=True)])
    assert (dense[:, 1] > 0.1).all() and (dense[:, 0] > 0.1).all()
    # a LiDAR shadow running from the room through the unseen part of the east wall to the map's
    # edge stays passable inside the room: a robot standing in it still finds its goal
    shadow = (np.abs(xy[..., 1] - 4.0) < 0.4) & (xy[..., 0] > 6.0)
    data[shadow] = UNKNOWN
    shadowed = build_costmap(type(grid)(data, grid.resolution, grid.origin), room)
    assert choose_goal(room, "sofa1", shadowed, start=Pose2D(7.0, 4.0)).pose.y >= 0.35
    assert len(plan(shadowed, Pose2D(7.0, 4.0), Pose2D(1.5, 3.0))) >= 2
    # a map with no free cell at all (nothing scanned yet) stays passable, as before
    assert np.isfinite(build_costmap(type(grid)(np.full(data.shape, UNKNOWN, np.int8), grid.resolution,
                                                grid.origin)).weights).all()
