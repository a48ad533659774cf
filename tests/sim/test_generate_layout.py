"""The furnishing toolkit under the generator: overlap tests, distances, wall mounting, seating."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ambinav.sim.spaces_layout import (
    WALL_GAP,
    Layout,
    choose_points,
    front_hits,
    point_rect_distance,
    rect_corners,
    rect_spots,
    rects_overlap,
    round_spots,
    seat,
)


def _inside(pts, x, y, yaw, sx, sy):
    d = pts - np.array([x, y])
    c, s = math.cos(yaw), math.sin(yaw)
    return (np.abs(c * d[:, 0] + s * d[:, 1]) < sx / 2) & (np.abs(-s * d[:, 0] + c * d[:, 1]) < sy / 2)


def test_rects_overlap_agrees_with_dense_sampling():
    rng = np.random.default_rng(0)
    grid = np.stack(np.meshgrid(np.linspace(-3, 3, 301), np.linspace(-3, 3, 301)), -1).reshape(-1, 2)
    a = (0.0, 0.0, 0.3, 1.6, 0.8)
    others = [(*rng.uniform(-1.8, 1.8, 2), rng.uniform(-math.pi, math.pi), *rng.uniform(0.2, 1.5, 2))
              for _ in range(200)]
    got = rects_overlap(rect_corners(*a), np.stack([rect_corners(*b) for b in others]))
    want = [(_inside(grid, *a) & _inside(grid, *b)).any() for b in others]
    # Sampling at 2 cm can miss slivers thinner than a cell; those are the only disagreements allowed.
    disagree = [i for i in range(len(others)) if got[i] != want[i]]
    assert len(disagree) <= 3 and all(got[i] for i in disagree)
    assert got.dtype == bool and rects_overlap(rect_corners(*a), np.zeros((0, 4, 2))).shape == (0,)


def test_gap_keeps_rectangles_apart():
    a = rect_corners(0, 0, 0, 1, 1)
    b = rect_corners(1.05, 0, 0, 1, 1)          # 5 cm apart
    assert not rects_overlap(a, b[None])[0]
    assert not rects_overlap(a, b[None], gap=0.05)[0]
    assert rects_overlap(a, b[None], gap=0.06)[0]


def test_point_rect_distance_is_zero_inside_and_euclidean_outside():
    d = point_rect_distance(np.array([[0, 0], [2, 0], [2, 2], [0.2, 0.1]]), np.array([[0.0, 0.0]]),
                            np.array([0.0]), np.array([[1.0, 0.5]]))[:, 0]
    np.testing.assert_allclose(d, [0, 1, math.hypot(1, 1.5), 0])
    turned = point_rect_distance(np.array([[0.0, 2.0]]), np.array([[0.0, 0.0]]), np.array([math.pi / 2]),
                                 np.array([[1.0, 0.5]]))
    np.testing.assert_allclose(turned, [[1.0]])


def test_front_hits_needs_the_table_ahead_not_a_grazed_corner():
    table = {"position": [0.0, 0.0], "yaw": 0.0, "size": [1.6, 0.8, 0.75]}
    assert front_hits((0.0, -0.8), math.pi / 2, table)
    assert not front_hits((0.0, -0.8), -math.pi / 2, table)          # back to the table
    assert not front_hits((0.0, -3.6), math.pi / 2, table)           # too far
    assert not front_hits((0.9, -0.5), math.pi / 2, table)           # beside it
    assert not front_hits((0.4, -0.8), math.pi / 4, table)           # touches a corner only
    assert front_hits((1.2, -0.8), 3 * math.pi / 4, table)           # in across a corner


def test_wall_objects_sit_flush_and_never_share_a_stretch_of_wall():
    lay = Layout(6.0, 4.0, np.random.default_rng(0))
    board = lay.add_on_wall("whiteboard", 2, 0.5, color="white", size=(0.05, 2.0, 1.2))
    assert board is not None
    assert board["position"][1] == pytest.approx(4.0 - 0.025, abs=1e-3)
    assert board["yaw"] == pytest.approx(-math.pi / 2, abs=1e-3)      # facing into the room
    assert lay.add_on_wall("window", 2, 0.55, color="white") is None  # same stretch of wall
    assert lay.add_on_wall("window", 2, 0.98, color="white") is None  # past the corner
    # A tall cabinet may not stand in front of the board; a low table against another wall may.
    assert lay.against_wall("cabinet", 2, 0.5, color="white", size=(0.45, 0.9, 1.9)) is None
    cab = lay.against_wall("cabinet", 0, 0.5, color="white", size=(0.45, 0.9, 1.0))
    assert cab is not None and min(rect_corners(*cab["position"], cab["yaw"], 0.45, 0.9)[:, 1]) >= WALL_GAP


def test_nothing_may_stand_in_a_door_swing():
    lay = Layout(6.0, 4.0, np.random.default_rng(0))
    door = lay.add_on_wall("door", 0, 0.5, color="wood")
    assert door is not None
    assert lay.add("chair", (3.0, 0.6), 0.0, color="red") is None
    assert lay.add("chair", (3.0, 1.8), 0.0, color="red") is not None


def test_chairs_are_seated_facing_the_table_and_never_collide():
    lay = Layout(8.0, 6.0, np.random.default_rng(3))
    table = lay.add("table", (4.0, 3.0), 0.3, color="wood", size=(2.4, 1.0, 0.75))
    spots = rect_spots(table, (4, 4), heads=(True, True))
    assert len(spots) == 10
    chairs = [seat(lay, table, sp, color="black", style="office", mess=0.5) for sp in spots]
    chairs = [c for c in chairs if c is not None]
    assert len(chairs) >= 9
    for c in chairs:
        assert front_hits(tuple(c["position"]), c["yaw"], table)
        assert c["facing"] == table["id"]
    fps = np.stack([rect_corners(*o["position"], o["yaw"], o["size"][0], o["size"][1]) for o in lay.objects])
    for i in range(len(fps)):
        assert not rects_overlap(fps[i], np.delete(fps, i, axis=0)).any()


def test_round_spots_ring_the_table():
    table = {"position": [0.0, 0.0], "yaw": 0.0, "size": [1.0, 1.0, 0.75], "style": "round"}
    spots = round_spots(table, 5)
    r = [math.hypot(s.x, s.y) for s in spots]
    assert len(spots) == 5 and max(r) - min(r) < 1e-9
    for s in spots:   # each faces the centre
        assert math.cos(s.yaw - math.atan2(-s.y, -s.x)) == pytest.approx(1.0)


def test_on_top_keeps_things_on_the_support_and_apart():
    lay = Layout(4.0, 4.0, np.random.default_rng(1))
    table = lay.add("table", (2.0, 2.0), 0.7, color="wood", size=(1.2, 0.7, 0.75))
    cups = [lay.on_top(table, "cup", color="red") for _ in range(12)]
    cups = [c for c in cups if c is not None]
    assert len(cups) >= 6
    for c in cups:
        assert c["on"] == table["id"]
        corners = rect_corners(*c["position"], c["yaw"], c["size"][0], c["size"][1])
        assert _inside(corners, *table["position"], table["yaw"], 1.2 + 1e-6, 0.7 + 1e-6).all()
    fps = np.stack([rect_corners(*c["position"], c["yaw"], c["size"][0], c["size"][1]) for c in cups])
    for i in range(len(fps)):
        assert not rects_overlap(fps[i], np.delete(fps, i, axis=0)).any()


def test_choose_points_finds_free_spread_out_poses():
    lay = Layout(10.0, 8.0, np.random.default_rng(2))
    for x in (2.5, 7.5):
        for y in (2.0, 6.0):
            lay.add("table", (x, y), 0.0, color="wood", size=(1.6, 0.8, 0.75))
    pts = choose_points(lay, 3, clearance=0.5, min_sep=3.0)
    assert len(pts) == 3
    xy = np.array([p[:2] for p in pts])
    assert np.linalg.norm(xy[:, None] - xy[None], axis=-1)[np.triu_indices(3, 1)].min() >= 3.0 - 1e-9
    for p in pts:
        d = point_rect_distance(np.array([p[:2]]), np.array([o["position"] for o in lay.objects], float),
                                np.zeros(4), np.array([[0.8, 0.4]] * 4))
        assert d.min() >= 0.5
    full = Layout(2.0, 2.0, np.random.default_rng(0))
    full.add("table", (1.0, 1.0), 0.0, color="wood", size=(1.7, 1.7, 0.75))
    assert choose_points(full, 1) == []
