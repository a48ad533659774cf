"""A small meeting room built by hand: walls in an occupancy grid, a table and chairs as objects."""

import math

import numpy as np
import pytest

from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint
from ambinav.mapping.occupancy import FREE, OCCUPIED, OccupancyGrid


def room_grid(w: float = 8.0, h: float = 6.5, res: float = 0.05, wall: float = 0.1) -> OccupancyGrid:
    """A w x h room (metres) with walls ``wall`` thick, origin at (-0.5, -0.5)."""
    cols, rows = int(round((w + 1.0) / res)), int(round((h + 1.0) / res))
    data = np.full((rows, cols), OCCUPIED, np.int8)
    x = -0.5 + (np.arange(cols) + 0.5) * res
    y = -0.5 + (np.arange(rows) + 0.5) * res
    inside = (x[None, :] > wall) & (x[None, :] < w - wall) & (y[:, None] > wall) & (y[:, None] < h - wall)
    data[inside] = FREE
    return OccupancyGrid(data, res, (-0.5, -0.5, 0.0))


def chair(oid: str, x: float, y: float, front: float) -> MapObject:
    return MapObject(oid, "chair", np.array([x, y, 0.45]), np.array([0.55, 0.55, 0.9]), yaw=front,
                     front=front)


@pytest.fixture
def meeting_room():
    grid = room_grid()
    table = MapObject("table1", "table", np.array([4.0, 3.1, 0.375]), np.array([2.8, 1.1, 0.75]), yaw=0.0)
    objects = [table,
               chair("chair7", 3.2, 4.1, -math.pi / 2),   # north of the table, seat facing it
               chair("chair8", 4.8, 2.1, math.pi / 2),    # south, facing the table
               chair("chair9", 1.0, 5.8, 0.0),            # in the corner, front towards +x
               MapObject("tv1", "tv", np.array([7.95, 3.0, 1.55]), np.array([0.08, 1.2, 0.7]), yaw=math.pi)]
    omap = ObjectMap(objects, [SnapshotPoint("p1", Pose2D(1.5, 1.5, 0.0))])
    return omap, grid


def _load_fake():
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("fake_rosbridge", Path(__file__).with_name("fake_rosbridge.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


FakeRosbridge = _load_fake().FakeRosbridge


@pytest.fixture
def fake_bridge():
    """A factory: ``with fake_bridge(nav2="abort") as b: ...``."""
    return FakeRosbridge


@pytest.fixture(scope="session")
def demo_room(tmp_path_factory):
    """simgen's meeting-room-1 rendered by the simulator (small images), and its Level-1 map."""
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.generate import generate_scene
    from ambinav.sim.render import render_scene

    out = tmp_path_factory.mktemp("demo_room")
    dirs = render_scene(generate_scene("meeting-room-1", 0), out, width=160, height=120, noise=False)
    omap = build_object_map([load_sweep(d) for d in dirs])
    omap.save(out / "objects.json")
    return out
