"""Shared simulator fixtures: one small furnished room, rendered once per session."""

from __future__ import annotations

import copy

import pytest

from ambinav.sim.render import render_scene
from ambinav.sim.scene import SceneSpec

ROOM = {
    "name": "test-room", "seed": 5,
    "room": {"polygon": [[0, 0], [7, 0], [7, 5], [0, 5]], "height": 2.8},
    "objects": [
        {"id": "table-1", "category": "table", "position": [3.5, 3.4], "size": [1.8, 0.9, 0.75], "color": "wood"},
        {"id": "chair-1", "category": "chair", "position": [3.0, 2.55], "yaw": 1.5708, "color": "red", "style": "office"},
        {"id": "chair-2", "category": "chair", "position": [4.0, 2.55], "yaw": 1.5708, "color": "blue", "style": "four-leg"},
        {"id": "chair-3", "category": "chair", "position": [5.3, 3.4], "yaw": 3.1416, "color": "green", "style": "high"},
        {"id": "cup-1", "category": "cup", "position": [3.3, 3.3], "on": "table-1", "color": "yellow"},
        {"id": "laptop-1", "category": "laptop", "position": [3.8, 3.5], "yaw": -1.5708, "on": "table-1"},
        {"id": "sofa-1", "category": "sofa", "position": [0.6, 1.4], "color": "gray"},
        {"id": "cabinet-1", "category": "cabinet", "position": [6.76, 1.2], "yaw": 3.1416, "color": "white"},
        {"id": "whiteboard-1", "category": "whiteboard", "position": [3.5, 4.97], "yaw": -1.5708},
        {"id": "window-1", "category": "window", "position": [3.5, 0.0], "size": [0.12, 1.6, 1.3]},
        {"id": "door-1", "category": "door", "position": [7.0, 4.1]},
        {"id": "plant-1", "category": "potted plant", "position": [0.4, 4.6]},
    ],
    "snapshot_points": [{"id": "p1", "pose": [3.5, 1.2, 1.5708]}, {"id": "p2", "pose": [1.8, 3.2, 0.0]}],
}

SIZE = (160, 120)


@pytest.fixture
def room_dict() -> dict:
    """A fresh copy of the test room's spec dict, for tests that break it."""
    return copy.deepcopy(ROOM)


@pytest.fixture(scope="session")
def room() -> SceneSpec:
    return SceneSpec.model_validate(copy.deepcopy(ROOM))


@pytest.fixture(scope="session")
def rendered(tmp_path_factory, room):
    """The test room rendered without noise at 160x120, 8 views per point."""
    out = tmp_path_factory.mktemp("render")
    paths = render_scene(room, out, noise=False, width=SIZE[0], height=SIZE[1])
    return out, paths
