"""Scene specs of the paper's five spaces, deterministic by seed.

    ambinav sim generate --space classroom --seed 3 --out scenes/
    spec = generate_scene("meeting-room-2", seed=7)   # a scene.json dict (DESIGN.md)

Each seed draws a different room: its size (about the paper's area), the arrangement of the
tables (a long table, tables joined, in an L or a U, desk grids or pods, rows, clusters of square,
round and long tables), chairs pushed back and turned, colours, what stands on the tables,
and the room's turn and mirror image. Every object comes with explicit position, yaw, size,
colour and style; small things stand ``on`` a table; chairs name the table they face in
``facing``. The result passes ``SceneSpec`` validation: nothing overlaps, nothing leaves the
room, and every snapshot point stands in free space with many objects in sight.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ambinav.errors import InputError, NotFoundError
from ambinav.sim.scene import CATEGORIES, SceneSpec
from ambinav.sim.spaces import SPACES, Space
from ambinav.sim.spaces_layout import Layout, choose_points

__all__ = ["SPACES", "generate_scene", "write_scene", "space_counts"]

# Draws per seed before giving up; a recipe fails only when a random draw does not fit.
MAX_DRAWS = 60


def generate_scene(space: str, seed: int = 0) -> dict:
    """A scene spec dict (DESIGN.md ``scene.json``) of one of the paper's spaces.

    ``space`` is a key of ``SPACES``; the same (space, seed) always gives the same scene, and
    different seeds give different valid layouts.
    """
    if space not in SPACES:
        raise NotFoundError(f"unknown space {space!r} (known: {', '.join(SPACES)}).")
    if not isinstance(seed, int | np.integer) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}.")
    spec = SPACES[space]
    space_key = list(SPACES).index(space)
    for draw in range(MAX_DRAWS):
        rng = np.random.default_rng([int(seed), space_key, draw])
        lay = spec.build(rng)
        if lay is None or not _counts_ok(lay, spec):
            continue
        _odd_chairs(lay)
        lay = _turn(lay, int(rng.integers(8)))
        points = choose_points(lay, spec.points, clearance=spec.clearance, min_sep=spec.min_sep)
        if len(points) < spec.points:
            continue
        scene = _to_spec(lay, space, int(seed), points)
        SceneSpec.model_validate(scene)  # a bug, not a user error, if this ever fails
        return scene
    raise RuntimeError(f"no valid {space} layout in {MAX_DRAWS} draws for seed {seed}")


def write_scene(space: str, seed: int, out: str | Path) -> Path:
    """Generate a scene and write it as JSON; ``out`` is a ``.json`` file or a directory (then
    ``<out>/scene.json``, as ``ambinav sim generate`` does). Returns the file written."""
    out = Path(out)
    path = out if out.suffix == ".json" else out / "scene.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(generate_scene(space, seed), indent=1) + "\n", encoding="utf-8")
    return path


def space_counts(scene: dict) -> dict[str, int]:
    """Objects per category in a scene spec dict."""
    counts: dict[str, int] = {}
    for o in scene["objects"]:
        counts[o["category"]] = counts.get(o["category"], 0) + 1
    return counts


def _counts_ok(lay: Layout, spec: Space) -> bool:
    return all(lo <= lay.count(cat) <= hi for cat, (lo, hi) in spec.counts.items())


def _odd_chairs(lay: Layout) -> None:
    """When all chairs came out one colour, give one or two another, so that "the red chair"
    picks something out."""
    chairs = [o for o in lay.objects if o["category"] == "chair"]
    colors = {c["color"] for c in chairs}
    if len(colors) != 1:
        return
    others = [c for c in CATEGORIES["chair"].colors if c not in colors]
    for k in lay.rng.choice(len(chairs), size=min(len(chairs), int(lay.rng.integers(1, 3))), replace=False):
        chairs[k]["color"] = others[int(lay.rng.integers(len(others)))]


def _turn(lay: Layout, k: int) -> Layout:
    """The layout under symmetry k (0..7) of its rectangle: bit 0 mirrors x, bit 1 mirrors y,
    bit 2 swaps x and y. Yaws follow; a rectangle's symmetric footprints stay valid."""
    w, d = lay.width, lay.depth
    for o in lay.objects:
        x, y = o["position"]
        yaw = o["yaw"]
        if k & 1:
            x, yaw = w - x, math.pi - yaw
        if k & 2:
            y, yaw = d - y, -yaw
        if k & 4:
            x, y, yaw = y, x, math.pi / 2 - yaw
        o["position"] = [round(x, 4), round(y, 4)]
        o["yaw"] = round(math.atan2(math.sin(yaw), math.cos(yaw)), 4)
    if k & 4:
        lay.width, lay.depth = d, w
    lay._floor.clear()  # footprints are stale now; nothing is placed after the turn
    lay._swings = [_turn_rect(r, k, w, d) for r in lay._swings]
    return lay


def _turn_rect(rect: np.ndarray, k: int, w: float, d: float) -> np.ndarray:
    r = rect.copy()
    if k & 1:
        r[:, 0] = w - r[:, 0]
    if k & 2:
        r[:, 1] = d - r[:, 1]
    if k & 4:
        r = r[:, ::-1].copy()
    return r


def _to_spec(lay: Layout, space: str, seed: int, points: list[tuple[float, float, float]]) -> dict:
    """The DESIGN.md scene dict, ids renumbered per category in placement order (chair-1, ...)."""
    new_id: dict[str, str] = {}
    counts: dict[str, int] = {}
    for o in lay.objects:
        counts[o["category"]] = counts.get(o["category"], 0) + 1
        new_id[o["id"]] = f"{o['category'].replace(' ', '-')}-{counts[o['category']]}"
    objects = []
    for o in lay.objects:
        obj = dict(o)
        obj["id"] = new_id[o["id"]]
        if obj.get("on") is not None:
            obj["on"] = new_id[obj["on"]]
        if obj.get("facing") is not None:
            obj["facing"] = new_id[obj["facing"]]
        if obj.get("style") is None:
            obj["style"] = CATEGORIES[obj["category"]].styles[0]
        objects.append(obj)
    return {"name": space, "space": space, "seed": seed,
            "room": {"polygon": lay.polygon, "height": lay.height, "floor": lay.floor,
                     "wall_color": lay.wall_color},
            "objects": objects,
            "snapshot_points": [{"id": f"p{i + 1}", "pose": list(p)} for i, p in enumerate(points)]}
