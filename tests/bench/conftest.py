"""A small hand-made meeting room (scene spec dict) for the generator and runner tests."""

import math

import pytest


def meeting_room() -> dict:
    """8 x 6 m: a long table with 8 chairs (two high ones, colours varied), landmarks around."""
    objs = [{"id": "table-1", "category": "table", "position": [4.0, 3.0], "yaw": 0.0,
             "size": [2.4, 1.0, 0.75], "color": "wood"}]
    colors = ["black", "black", "red", "black", "blue", "black", "black", "green"]
    for i in range(4):
        x = 3.1 + 0.6 * i * 1.0 + 0.0
        for side, yaw in ((-1, math.pi / 2), (1, -math.pi / 2)):
            k = len(objs) - 1
            style = "high" if k in (2, 5) else "office"
            objs.append({"id": f"chair-{k + 1}", "category": "chair", "style": style,
                         "position": [x, 3.0 + side * 0.85], "yaw": yaw, "color": colors[k]})
    objs += [
        {"id": "whiteboard-1", "category": "whiteboard", "position": [0.05, 3.0], "yaw": 0.0},
        {"id": "door-1", "category": "door", "position": [7.3, 5.97], "yaw": -math.pi / 2},
        {"id": "cabinet-1", "category": "cabinet", "position": [7.7, 1.0], "yaw": math.pi, "color": "gray"},
        {"id": "sofa-1", "category": "sofa", "position": [1.0, 0.6], "yaw": math.pi / 2, "color": "blue"},
        {"id": "plant-1", "category": "potted plant", "position": [0.5, 5.5], "yaw": 0.0},
        {"id": "cup-1", "category": "cup", "position": [3.2, 3.1], "on": "table-1", "color": "red"},
        {"id": "cup-2", "category": "cup", "position": [4.9, 2.9], "on": "table-1", "color": "white"},
        {"id": "window-1", "category": "window", "position": [4.0, 0.02], "yaw": math.pi / 2},
    ]
    return {"name": "meeting-room-1", "seed": 0,
            "room": {"polygon": [[0, 0], [8, 0], [8, 6], [0, 6]], "height": 2.8},
            "objects": objs,
            "snapshot_points": [{"id": "p1", "pose": [6.0, 1.5, 2.6]},
                                {"id": "p2", "pose": [2.0, 5.0, -0.5]}]}


@pytest.fixture(scope="session")
def room_spec() -> dict:
    return meeting_room()


def room_factory(space: str, seed: int) -> dict:
    """The hand-made room under another space name; seeds move the viewpoints a little."""
    spec = meeting_room()
    spec["name"], spec["seed"] = space, seed
    for p in spec["snapshot_points"]:
        p["pose"][0] += 0.2 * seed
    return spec


SMALL_PLAN = [("meeting-room-1", "A", 4), ("meeting-room-2", "B", 4)]


@pytest.fixture(scope="session")
def small_dataset(tmp_path_factory):
    """A rendered two-space dataset at 160x120 (real MuJoCo renders), shared by the tests."""
    from ambinav.bench.generate import generate_dataset

    out = tmp_path_factory.mktemp("visdia")
    generate_dataset(out, 1, width=160, height=120, plan=SMALL_PLAN, scene_factory=room_factory)
    return out


@pytest.fixture(scope="session")
def scene_factory():
    return room_factory
