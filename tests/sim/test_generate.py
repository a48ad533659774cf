"""The scene generator: the paper's counts and areas, determinism, and physically sound rooms."""

from __future__ import annotations

import copy
import json
import math
from functools import cache

import numpy as np
import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.sim.generate import SPACES, generate_scene, space_counts, write_scene
from ambinav.sim.scene import CATEGORIES, ROBOT_RADIUS, SceneSpec, base_height, load_scene

SEEDS = (0, 1, 2)
CASES = [(space, seed) for space in SPACES for seed in SEEDS]
SMALL = {"cup", "mug", "bottle", "laptop", "monitor", "book", "keyboard", "lamp"}
SUPPORTS = {"table", "desk", "counter", "cabinet", "coffee table", "shelf"}
ON_WALL = {"window", "door", "whiteboard", "tv"}

# The paper's list (Sec. 4-A): area in m² and (min, max) per category; "~" counts get ±15 %.
PAPER = {
    "meeting-room-1": (50, 1, {"chair": (11, 11), "table": (1, 1), "coffee table": (1, 1), "umbrella": (1, 1),
                               "window": (1, 1), "cabinet": (1, 1), "whiteboard": (1, 1)}),
    "office": (150, 1, {"chair": (12, 12), "table": (4, 4), "window": (5, 5), "cabinet": (1, 1),
                        "whiteboard": (4, 4)}),
    "meeting-room-2": (20, 3, {"chair": (10, 10), "table": (3, 3), "door": (1, 1)}),
    "classroom": (90, 1, {"chair": (34, 46), "table": (34, 46), "whiteboard": (2, 2)}),
    "cafeteria": (350, 4, {"chair": (128, 172), "table": (30, 40), "counter": (1, 10), "cup": (1, 500)}),
}


@cache
def _scene(space: str, seed: int) -> str:
    return json.dumps(generate_scene(space, seed))


def scene(space: str, seed: int) -> dict:
    return json.loads(_scene(space, seed))


def corners(o: dict) -> np.ndarray:
    """Footprint corners (4, 2), computed here independently of the generator."""
    sx, sy = o["size"][0] / 2, o["size"][1] / 2
    c, s = math.cos(o["yaw"]), math.sin(o["yaw"])
    local = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]])
    return np.stack([c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1]], 1) + o["position"]


def inside(o: dict, pts: np.ndarray, shrink: float = 0.0) -> np.ndarray:
    """(m,) bool: points strictly inside the object's footprint shrunk by ``shrink``."""
    d = np.asarray(pts, float) - o["position"]
    c, s = math.cos(o["yaw"]), math.sin(o["yaw"])
    lx, ly = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
    return (np.abs(lx) < o["size"][0] / 2 - shrink) & (np.abs(ly) < o["size"][1] / 2 - shrink)


def samples(o: dict, n: int = 9) -> np.ndarray:
    """A grid of n x n points over the footprint, edges included."""
    u = np.linspace(-0.5, 0.5, n)
    gx, gy = np.meshgrid(u * o["size"][0], u * o["size"][1])
    c, s = math.cos(o["yaw"]), math.sin(o["yaw"])
    return np.stack([c * gx.ravel() - s * gy.ravel(), s * gx.ravel() + c * gy.ravel()], 1) + o["position"]


def room_wh(sc: dict) -> tuple[float, float]:
    poly = np.asarray(sc["room"]["polygon"], float)
    return float(poly[:, 0].max() - poly[:, 0].min()), float(poly[:, 1].max() - poly[:, 1].min())


@pytest.mark.parametrize("space,seed", CASES)
def test_counts_and_area_match_the_paper(space, seed):
    sc = scene(space, seed)
    area, points, counts = PAPER[space]
    w, d = room_wh(sc)
    assert abs(w * d - area) <= 0.08 * area
    assert len(sc["snapshot_points"]) == points
    have = space_counts(sc)
    for cat, (lo, hi) in counts.items():
        assert lo <= have.get(cat, 0) <= hi, (cat, have.get(cat, 0))
    if space == "meeting-room-1":
        assert sum(o["category"] == "sofa" and o["style"] == "three-seat" for o in sc["objects"]) == 1
    if space == "meeting-room-2":
        assert sum(o["category"] == "chair" and o["style"] == "high" for o in sc["objects"]) >= 2
    if space == "office":
        assert sum(o["category"] in ("monitor", "laptop", "keyboard") for o in sc["objects"]) >= 4


@pytest.mark.parametrize("space,seed", CASES)
def test_every_object_is_explicit_and_the_spec_validates(space, seed):
    sc = scene(space, seed)
    assert sc["name"] == space and sc["seed"] == seed
    for o in sc["objects"]:
        assert o["category"] in CATEGORIES
        assert o["id"].startswith(o["category"].replace(" ", "-") + "-")
        assert len(o["position"]) == 2 and len(o["size"]) == 3 and math.isfinite(o["yaw"])
        assert o["color"] and o["style"] in CATEGORIES[o["category"]].styles
    SceneSpec.model_validate(copy.deepcopy(sc))


@pytest.mark.parametrize("space,seed", CASES)
def test_nothing_overlaps_and_nothing_leaves_the_room(space, seed):
    sc = scene(space, seed)
    spec = SceneSpec.model_validate(copy.deepcopy(sc))
    w, d = room_wh(sc)
    objs = [o for o in sc["objects"] if o["on"] is None and o["category"] != "window"]
    z0 = {o["id"]: base_height(spec, spec.object(o["id"])) for o in objs}
    for o in objs:
        c = corners(o)
        assert c[:, 0].min() >= -1e-3 and c[:, 1].min() >= -1e-3, o["id"]
        assert c[:, 0].max() <= w + 1e-3 and c[:, 1].max() <= d + 1e-3, o["id"]
    for i, a in enumerate(objs):
        pa = samples(a)
        for b in objs[i + 1:]:
            if np.linalg.norm(np.subtract(a["position"], b["position"])) > 5.0:
                continue
            if z0[a["id"]] >= z0[b["id"]] + b["size"][2] or z0[b["id"]] >= z0[a["id"]] + a["size"][2]:
                continue  # one above the other (a whiteboard over a cabinet's height)
            hit = inside(b, pa, 0.002).any() or inside(a, samples(b), 0.002).any()
            assert not hit, f"{a['id']} overlaps {b['id']}"


@pytest.mark.parametrize("space,seed", CASES)
def test_snapshot_points_stand_free_and_see_many_objects(space, seed):
    sc = scene(space, seed)
    w, d = room_wh(sc)
    floor = [o for o in sc["objects"] if o["on"] is None and (o.get("elevation") or 0.0) < 1.3]
    for p in sc["snapshot_points"]:
        x, y, yaw = p["pose"]
        assert min(x, y, w - x, d - y) >= 0.5
        ring = np.array([[x + r * math.cos(a), y + r * math.sin(a)]
                         for r in (0.0, ROBOT_RADIUS / 2, ROBOT_RADIUS + 0.1)
                         for a in np.linspace(0, 2 * math.pi, 16, endpoint=False)])
        for o in floor:
            assert not inside(o, ring).any(), f"{p['id']} touches {o['id']}"
        near = sum(1.0 <= math.dist((x, y), o["position"]) <= 8.0 for o in floor)
        assert near >= 8, (p["id"], near)
    pts = np.array([p["pose"][:2] for p in sc["snapshot_points"]])
    if len(pts) > 1:
        gaps = np.linalg.norm(pts[:, None] - pts[None], axis=-1)[np.triu_indices(len(pts), 1)]
        assert gaps.min() >= 1.0


@pytest.mark.parametrize("space,seed", CASES)
def test_small_objects_stand_on_tables(space, seed):
    sc = scene(space, seed)
    by_id = {o["id"]: o for o in sc["objects"]}
    small = [o for o in sc["objects"] if o["category"] in SMALL]
    assert len(small) >= 3
    on_tables = 0
    for o in small:
        assert o["on"] in by_id, o["id"]
        sup = by_id[o["on"]]
        assert sup["category"] in SUPPORTS, (o["id"], sup["category"])
        assert inside(sup, corners(o), -0.001).all(), f"{o['id']} hangs off {sup['id']}"
        on_tables += sup["category"] in ("table", "desk")
    assert on_tables >= 2
    tables = [o for o in sc["objects"] if o["category"] == "table"]
    assert any(o["on"] == t["id"] for o in small for t in tables)


@pytest.mark.parametrize("space,seed", CASES)
def test_chairs_face_their_tables_and_vary(space, seed):
    sc = scene(space, seed)
    by_id = {o["id"]: o for o in sc["objects"]}
    chairs = [o for o in sc["objects"] if o["category"] == "chair"]
    seated = [c for c in chairs if c.get("facing")]
    assert len(seated) >= 0.6 * len(chairs)
    off = []
    for c in seated:
        t = by_id[c["facing"]]
        u = np.array([math.cos(c["yaw"]), math.sin(c["yaw"])])
        ray = np.asarray(c["position"]) + np.linspace(0, 2.5, 120)[:, None] * u
        assert inside(t, ray).any(), f"{c['id']} does not face {t['id']}"
        to_table = math.atan2(t["position"][1] - c["position"][1], t["position"][0] - c["position"][0])
        off.append(abs(math.remainder(c["yaw"] - to_table, 2 * math.pi)))
    # Not a perfect lattice: some chairs are turned or pushed back.
    assert max(off) > 0.15
    assert len({c["color"] for c in chairs}) >= 2


@pytest.mark.parametrize("space,seed", CASES)
def test_wall_objects_sit_on_walls_facing_in(space, seed):
    sc = scene(space, seed)
    w, d = room_wh(sc)
    for o in sc["objects"]:
        if o["category"] not in ON_WALL or o.get("style") == "stand":
            continue
        x, y = o["position"]
        assert min(x, y, w - x, d - y) <= 0.2, o["id"]
        u = np.array([math.cos(o["yaw"]), math.sin(o["yaw"])])
        assert np.dot(u, np.array([w / 2 - x, d / 2 - y])) > 0, f"{o['id']} faces the wall"


def test_classroom_chairs_face_the_boards():
    sc = scene("classroom", 1)
    boards = [o for o in sc["objects"] if o["category"] == "whiteboard"]
    board_dir = np.mean([[math.cos(b["yaw"]), math.sin(b["yaw"])] for b in boards], 0)
    chairs = [o for o in sc["objects"] if o["category"] == "chair" and (o.get("facing") or "").startswith("table-")]
    assert len(chairs) >= 30
    toward = [np.dot([math.cos(c["yaw"]), math.sin(c["yaw"])], -board_dir) > math.cos(math.radians(50))
              for c in chairs]
    assert np.mean(toward) >= 0.8


def test_same_seed_same_scene_other_seed_other_layout():
    for space in SPACES:
        assert generate_scene(space, 1) == json.loads(_scene(space, 1))
        a, b = scene(space, 1), scene(space, 2)
        assert room_wh(a) != room_wh(b)
        pa = sorted(tuple(o["position"]) for o in a["objects"] if o["category"] == "chair")
        pb = sorted(tuple(o["position"]) for o in b["objects"] if o["category"] == "chair")
        assert pa != pb


@pytest.mark.parametrize("space", ["meeting-room-1", "office", "meeting-room-2", "classroom"])
def test_more_seeds_give_valid_layouts(space):
    # The benchmark scales the dataset with further seeds; each one must give a sound room.
    _, points, counts = PAPER[space]
    for seed in range(10, 16):
        sc = generate_scene(space, seed)
        have = space_counts(sc)
        assert all(lo <= have.get(cat, 0) <= hi for cat, (lo, hi) in counts.items())
        assert len(sc["snapshot_points"]) == points


def test_write_scene_round_trips(tmp_path):
    path = write_scene("meeting-room-2", 4, tmp_path)
    assert path == tmp_path / "scene.json"
    spec = load_scene(path)
    assert [o.id for o in spec.objects] == [o["id"] for o in generate_scene("meeting-room-2", 4)["objects"]]


def test_bad_space_or_seed_is_one_clear_error():
    with pytest.raises(NotFoundError, match="unknown space 'kitchen'.*meeting-room-1"):
        generate_scene("kitchen")
    with pytest.raises(InputError, match="seed"):
        generate_scene("office", -1)
