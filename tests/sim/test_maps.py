"""LiDAR and ground-truth occupancy maps of the rendered test room."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import binary_dilation

from ambinav.mapping.occupancy import FREE, OCCUPIED, OccupancyGrid
from ambinav.sim.lidar import RESOLUTION, ground_truth_map, scan
from ambinav.sim.scene import (
    ROBOT_HEIGHT,
    _dist_to_boundary,
    _points_in_polygon,
    _points_in_rect,
    base_height,
    footprint,
)
from ambinav.sim.world import WALL_T, build_world


def test_maps_round_trip_exactly(rendered, tmp_path):
    out, _ = rendered
    for name in ("map", "map_gt"):
        grid = OccupancyGrid.load(out / f"{name}.yaml")
        grid.save(tmp_path / f"{name}.yaml")
        again = OccupancyGrid.load(tmp_path / f"{name}.yaml")
        assert np.array_equal(again.data, grid.data)
        assert again.origin == grid.origin and again.resolution == grid.resolution
        assert (tmp_path / f"{name}.pgm").read_bytes() == (out / f"{name}.pgm").read_bytes()


def test_ground_truth_occupied_cells_are_walls_and_footprints(room):
    gt = ground_truth_map(room)
    poly = np.asarray(room.room.polygon, float)
    blocking = [o for o in room.objects if o.category != "window" and base_height(room, o) < ROBOT_HEIGHT]
    rc = np.argwhere(gt.data == OCCUPIED)
    xy = gt.cell_to_world(rc)
    tol = RESOLUTION * 0.75
    inside = _points_in_polygon(xy, poly, 0.0)
    wall = (~inside & (_dist_to_boundary(xy, poly) <= WALL_T + tol)) | (inside & (_dist_to_boundary(xy, poly) <= tol))
    furniture = np.zeros(len(xy), bool)
    for o in blocking:
        furniture |= _points_in_rect(xy, footprint(o), tol)
    assert (wall | furniture).all()
    # and the other way round: every footprint and the wall band are occupied
    for o in blocking:
        cells = gt.world_to_cell(np.asarray(o.position)[None])
        assert gt.data[cells[0, 0], cells[0, 1]] == OCCUPIED, o.id
    mid = (poly + np.roll(poly, -1, axis=0)) / 2
    outward = mid + (mid - poly.mean(0)) / np.linalg.norm(mid - poly.mean(0), axis=1)[:, None] * WALL_T / 2
    for r, c in gt.world_to_cell(outward):
        assert gt.data[r, c] == OCCUPIED
    free_pt = gt.world_to_cell(np.array([room.snapshot_points[0].pose[:2]]))[0]
    assert gt.data[free_pt[0], free_pt[1]] == FREE


def test_lidar_map_agrees_with_ground_truth(rendered, room):
    out, _ = rendered
    lidar = OccupancyGrid.load(out / "map.yaml")
    gt = OccupancyGrid.load(out / "map_gt.yaml")
    assert lidar.shape == gt.shape and lidar.origin == gt.origin
    occ = lidar.data == OCCUPIED
    assert occ.sum() > 200
    near_gt = binary_dilation(gt.data == OCCUPIED, iterations=2)
    assert (occ & near_gt).sum() / occ.sum() > 0.97
    # free space is inside the room; the beam passes under tables and between chair legs,
    # so free LiDAR cells may lie in a footprint, but never in a wall
    free_xy = lidar.cell_to_world(np.argwhere(lidar.data == FREE))
    assert len(free_xy) > 5000
    assert _points_in_polygon(free_xy, np.asarray(room.room.polygon, float), RESOLUTION).all()
    for p in room.snapshot_points:
        r, c = lidar.world_to_cell(np.array([p.pose[:2]]))[0]
        assert lidar.data[r, c] == FREE


def test_lidar_scan_range_to_a_wall():
    from ambinav.sim.scene import SceneSpec

    empty = SceneSpec.model_validate({"room": {"polygon": [[0, 0], [6, 0], [6, 4], [0, 4]]},
                                      "snapshot_points": [{"id": "p", "pose": [2, 1, 0]}]})
    world = build_world(empty, 64, 48)
    r = scan(world, (2.0, 1.0), n_rays=4)  # beams at 0, 90, 180, 270 degrees
    assert np.allclose(r, [4.0, 3.0, 2.0, 1.0], atol=1e-6)
