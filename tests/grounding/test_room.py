"""'In the corner' uses the room's outline when objects.json leads to one, else the objects' bounding box."""

import numpy as np
import pytest

from ambinav.dialogue.session import DialogueSession
from ambinav.grounding.room import occupancy_corners, room_corners
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.occupancy import FREE, OCCUPIED, OccupancyGrid

# A 10 x 6 m room; the things stand in its west half, low: the bounding box's north-east corner
# is plant p2 on the open floor, while only p1 stands in a corner of the room.
OBJECTS = [{"id": "p1", "category": "plant", "center": [0.5, 0.5, 0.5], "size": [0.4, 0.4, 1.0]},
           {"id": "p2", "category": "plant", "center": [7.0, 3.0, 0.5], "size": [0.4, 0.4, 1.0]},
           {"id": "c1", "category": "chair", "center": [3.0, 1.5, 0.45], "size": [0.5, 0.5, 0.9]},
           {"id": "c2", "category": "chair", "center": [5.0, 2.0, 0.45], "size": [0.5, 0.5, 0.9]}]
POINTS = [{"id": "p1", "pose": [4.0, 1.0, 1.57]}]


def room_grid(width=10.0, depth=6.0, res=0.05) -> OccupancyGrid:
    rows, cols = int(depth / res) + 2, int(width / res) + 2
    data = np.full((rows, cols), FREE, np.int8)
    data[[0, -1], :] = OCCUPIED
    data[:, [0, -1]] = OCCUPIED
    data[: rows // 3, -1] = -1  # a stretch of wall the LiDAR never saw
    return OccupancyGrid(data, res, (-res, -res, 0.0))


@pytest.fixture
def mapped_room(tmp_path):
    room_grid().save(tmp_path / "render" / "map.yaml")
    d = {"objects": OBJECTS, "snapshot_points": POINTS, "sweeps": [str(tmp_path / "render" / "p1")]}
    return ObjectMap.from_dict(d)


def test_occupancy_corners_are_the_walls_corners(tmp_path):
    room_grid().save(tmp_path / "map.yaml")
    c = occupancy_corners(tmp_path / "map.yaml")
    want = np.array([[0, 0], [10, 0], [10, 6], [0, 6]])
    assert len(c) == 4
    assert np.abs(c[:, None] - want[None]).sum(-1).min(axis=0).max() < 0.3


def test_corner_from_the_occupancy_map(mapped_room):
    assert room_corners(mapped_room)[1] == "occupancy"
    assert DialogueSession(mapped_room).turn("Go to the plant in the corner").candidates == ["p1"]
    assert DialogueSession(mapped_room).turn("the plant in the corner of the room").candidates == ["p1"]


def test_corner_from_a_room_polygon():
    omap = ObjectMap.from_dict({"objects": OBJECTS, "snapshot_points": POINTS,
                                "room": {"polygon": [[0, 0], [10, 0], [10, 6], [0, 6]]}})
    assert room_corners(omap)[1] == "room polygon"
    assert DialogueSession(omap).turn("Go to the plant in the corner").candidates == ["p1"]


def test_without_an_outline_the_bounding_box_guesses():
    omap = ObjectMap.from_dict({"objects": OBJECTS, "snapshot_points": POINTS})
    corners, source = room_corners(omap)
    assert source == "bounding box" and corners.min(axis=0).tolist() == [0.5, 0.5]
    assert DialogueSession(omap).turn("Go to the plant in the corner").candidates == ["p1", "p2"]


def test_a_broken_occupancy_map_falls_back(tmp_path):
    (tmp_path / "map.yaml").write_text("image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    omap = ObjectMap.from_dict({"objects": OBJECTS, "sweeps": [str(tmp_path / "p1")]})
    assert room_corners(omap)[1] == "bounding box"


def test_an_unseen_corner_comes_back(tmp_path):
    g = room_grid()
    g.data[:30, -30:] = -1  # the south-east corner, 1.5 m each way, never seen
    g.save(tmp_path / "map.yaml")
    c = occupancy_corners(tmp_path / "map.yaml")
    assert len(c) == 4 and np.abs(c - [10, 0]).sum(axis=1).min() < 0.3
