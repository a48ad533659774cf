"""The dialogue generator on a hand-made room: every turn's candidate set follows from the geometry."""

import math

import pytest

from ambinav.bench.generate import generate_items
from ambinav.bench.relations import Constraint, SceneGeometry
from ambinav.errors import InputError


def _room(objects, pose=(0.0, 0.0, 0.0)):
    return {"name": "t", "room": {"polygon": [[-5, -5], [5, -5], [5, 5], [-5, 5]]},
            "objects": objects, "snapshot_points": [{"id": "p1", "pose": list(pose)}]}


def _chair(i, x, y, **kw):
    return {"id": f"chair-{i}", "category": "chair", "position": [x, y], **kw}


def test_left_right_are_seen_from_the_viewpoint():
    # viewer at the origin looking +x; the door straight ahead at x = 4
    objs = [{"id": "cabinet-1", "category": "cabinet", "position": [4.0, 0.0]},
            _chair(1, 3.0, 1.5), _chair(2, 3.0, -1.5), _chair(3, 2.0, 0.05)]
    g = SceneGeometry.from_scene(_room(objs), viewpoint=(0, 0, 0))
    assert g.filter_set(Constraint("left_of", anchor="cabinet-1"), ["chair-1", "chair-2"]) == ["chair-1"]
    assert g.filter_set(Constraint("right_of", anchor="cabinet-1"), ["chair-1", "chair-2"]) == ["chair-2"]
    # chair-3 is almost on the line of sight: "left of the cabinet" is not clear, so it is not said
    assert g.filter_set(Constraint("left_of", anchor="cabinet-1"), ["chair-1", "chair-3"]) is None
    # turning the viewer around swaps the sides
    g2 = g.with_viewpoint((8.0, 0.0, math.pi))
    assert g2.filter_set(Constraint("left_of", anchor="cabinet-1"), ["chair-1", "chair-2"]) == ["chair-2"]


def test_superlatives_need_a_margin():
    objs = [{"id": "cabinet-1", "category": "cabinet", "position": [4.0, 0.0]},
            _chair(1, 2.5, 0.0), _chair(2, 1.0, 0.0), _chair(3, 2.4, 1.2)]
    g = SceneGeometry.from_scene(_room(objs), viewpoint=(-2, 0, 0))
    closest = Constraint("closest", anchor="cabinet-1")
    assert g.pick(closest, ["chair-1", "chair-2"]) == "chair-1"
    assert g.pick(Constraint("farthest", anchor="cabinet-1"), ["chair-1", "chair-2"]) == "chair-2"
    # chair-3 is nearly as close as chair-1: no clear winner
    assert g.pick(closest, ["chair-1", "chair-3"]) is None


def test_near_colour_height_and_order():
    objs = [{"id": "table-1", "category": "table", "position": [3.0, 0.0], "size": [1.2, 0.8, 0.75]},
            _chair(1, 3.0, 0.75, yaw=-math.pi / 2, color="red"), _chair(2, 3.0, -2.5, color="black"),
            _chair(3, 3.0, -3.5, style="high", color="black"), _chair(4, 3.0, 2.5, color="gray")]
    g = SceneGeometry.from_scene(_room(objs), viewpoint=(0, 0, 0))
    ids = ["chair-1", "chair-2", "chair-3", "chair-4"]
    assert g.filter_set(Constraint("near", anchor="table-1"), ids) == ["chair-1"]
    assert g.filter_set(Constraint("color", value="black"), ids) == ["chair-2", "chair-3"]
    assert g.filter_set(Constraint("tall"), ids) == ["chair-3"]
    # from the viewer, left to right: chair-4 (y 2.5), chair-1, chair-2, chair-3
    assert g.pick(Constraint("nth_left", value=1), ids) == "chair-4"
    assert g.pick(Constraint("nth_right", value=2), ids) == "chair-2"


def _recompute(room_spec, item):
    """Replay the recorded relations with the geometry, independently of the generator's loop."""
    g = SceneGeometry.from_scene(room_spec, viewpoint=item.extra["viewpoint"])
    members = sorted(i for i in g.ids if g.category[g.index[i]] == g.category[g.index[item.target]])
    current = members
    sets = []
    for t in item.turns:
        scope = current if item.type == "B" else members
        for r in t.relation:  # constraints said in one turn apply in order
            c = Constraint(r["kind"], r.get("anchor"), r.get("value"))
            scope = [g.pick(c, scope)] if c.superlative else g.filter_set(c, scope)
        if item.type == "B":
            current = scope
        else:  # type A: D1 alone names the target; each later fact is true of it among all members
            assert scope == [item.target] if t is item.turns[0] else item.target in scope
            current = [item.target]
        sets.append(sorted(current))
    return sets


@pytest.mark.parametrize("kind", ["A", "B"])
def test_items_follow_from_the_geometry(room_spec, kind):
    items = generate_items(room_spec, kind, 10, seed=3)
    assert len(items) == 10 and len({it.id for it in items}) == 10
    assert {it.snapshot_point for it in items} == {"p1", "p2"}  # points taken in turn
    for it in items:
        assert it.truth == _recompute(room_spec, it), it.id
        sizes = [len(t.candidates) for t in it.turns]
        assert len(it.turns) >= 2 and sizes[-1] == 1 and it.truth[-1] == [it.target]
        if kind == "A":
            assert all(t.candidates == [it.target] for t in it.turns)
        else:
            assert sizes[0] > 1 and all(a > b for a, b in zip(sizes[:-1], sizes[1:], strict=True))
        assert all(t.text[0].isupper() and t.text[-1] in ".?" for t in it.turns)


def test_generation_is_deterministic_and_varied(room_spec):
    a = generate_items(room_spec, "B", 8, seed=1)
    b = generate_items(room_spec, "B", 8, seed=1)
    c = generate_items(room_spec, "B", 8, seed=2)
    assert [it.to_dict() for it in a] == [it.to_dict() for it in b]
    assert [it.texts for it in a] != [it.texts for it in c]
    first_words = {t.text.split()[0] for it in a + c for t in it.turns}
    assert len(first_words) >= 4


def test_unseen_objects_are_never_candidates(room_spec):
    hidden = {"chair-1", "chair-2", "whiteboard-1"}
    seen = {o["id"] for o in room_spec["objects"]} - hidden
    for kind in "AB":
        for it in generate_items(room_spec, kind, 6, observable=seen):
            assert not hidden & {c for t in it.turns for c in t.candidates}
            assert all(r.get("anchor") not in hidden for t in it.turns for r in t.relation)
            assert "whiteboard" not in " ".join(it.texts)


def test_a_scene_without_similar_objects_is_refused():
    spec = _room([_chair(1, 1.0, 1.0), {"id": "table-1", "category": "table", "position": [3.0, 3.0]}])
    with pytest.raises(InputError, match="distinct type-B items"):
        generate_items(spec, "B", 2)


def test_shapes_as_a_person_names_them():
    objs = [{"id": "table-1", "category": "table", "style": "round", "position": [3.0, 2.0], "size": [1.0, 1.0, 0.75]},
            {"id": "table-2", "category": "table", "style": "rect", "position": [3.0, 0.0], "size": [0.8, 0.82, 0.75]},
            {"id": "table-3", "category": "table", "style": "rect", "position": [3.0, -2.0], "size": [1.8, 0.8, 0.75]},
            {"id": "table-4", "category": "table", "style": "rect", "position": [3.0, -4.0], "size": [1.2, 0.95, 0.75]}]
    g = SceneGeometry.from_scene(_room(objs), viewpoint=(0, 0, 0))
    three = ["table-1", "table-2", "table-3"]
    # a square top is not "rectangular"
    assert g.filter_set(Constraint("shape", value="rect"), three) == ["table-3"]
    assert g.filter_set(Constraint("shape", value="square"), three) == ["table-2"]
    assert g.filter_set(Constraint("shape", value="round"), three) == ["table-1"]
    # a 1.26:1 top is neither clearly square nor clearly oblong: no shape is said of a set holding it
    assert g.filter_set(Constraint("shape", value="round"), three + ["table-4"]) is None


def test_windows_are_not_named_by_colour():
    objs = [{"id": f"window-{i}", "category": "window", "position": [4.9, y], "color": c}
            for i, (y, c) in enumerate([(-2.0, "black"), (0.0, "white"), (2.0, "white")], start=1)]
    g = SceneGeometry.from_scene(_room(objs), viewpoint=(0, 0, 0))
    # the glass shows the outdoors: "the black window" (its frame) is not said
    assert g.filter_set(Constraint("color", value="black"), ["window-1", "window-2", "window-3"]) is None


def _sweep_dir(path, inst, depth):
    import json

    import cv2
    import numpy as np

    path.mkdir()
    cv2.imwrite(str(path / "instances_0.png"), inst.astype(np.uint16))
    np.save(path / "depth_0.npy", depth.astype(np.float32))
    (path / "instances.json").write_text(json.dumps({"1": "door-1", "2": "cup-1", "3": "chair-1"}))
    return path


def test_visibility_counts_only_pixels_with_a_depth_reading(tmp_path):
    import numpy as np

    from ambinav.bench.generate import visible_ids, visible_pixels

    inst = np.zeros((480, 640), np.uint16)
    depth = np.full((480, 640), 2.0)
    inst[0:100, 0:100] = 1  # a door beyond the depth range: seen in colour, never measured
    depth[0:100, 0:100] = 0.0
    inst[200:205, 200:206] = 2  # a cup of 30 pixels, all measured
    inst[300:340, 300:340] = 3  # a chair of 1600 pixels, a quarter measured
    depth[300:340, 300:330] = 0.0
    d = _sweep_dir(tmp_path / "p1", inst, depth)
    shares = {k: round(v * inst.size) for k, v in visible_pixels([d]).items()}
    assert shares == {"door-1": 0, "cup-1": 30, "chair-1": 400}
    assert visible_ids([d]) == {"cup-1", "chair-1"}


def test_an_before_a_vowel():
    import random

    from ambinav.bench import phrases

    rng = random.Random(0)
    np_text = phrases.noun_phrase(rng, Constraint("color", value="orange"), "chair", many=True)
    assert np_text == "a orange chair"  # the bank's raw template; the turn fixes the article
    assert "an orange chair" in phrases.first_turn(rng, np_text)
    said = {phrases.later_turn_b(random.Random(s), Constraint("color", value="orange"), "chair", None, many=True)
            for s in range(12)}
    assert all(" a orange" not in t and not t.startswith("A orange") for t in said), said


def test_a_round_top_is_as_big_as_it_looks():
    # a 1.1 m round top covers 0.95 m², a 0.83 m square one 0.69 m²: not "the big table"
    objs = [{"id": f"table-{i}", "category": "table", "style": st, "position": [3.0, 1.5 * i - 4.5], "size": sz}
            for i, (st, sz) in enumerate([("round", [1.1, 1.1, 0.75]), ("round", [1.1, 1.1, 0.75]),
                                           ("rect", [0.83, 0.83, 0.75]), ("rect", [0.83, 0.83, 0.75]),
                                           ("rect", [0.83, 0.83, 0.75])], start=1)]
    g = SceneGeometry.from_scene(_room(objs), viewpoint=(0, 0, 0))
    ids = [f"table-{i}" for i in range(1, 6)]
    assert g.filter_set(Constraint("big"), ids) is None
    assert g.area[0] == pytest.approx(math.pi / 4 * 1.21)


def test_left_right_of_an_anchor_to_the_side_only_where_both_readings_agree():
    # the door is off to the speaker's left (60 degrees): turned towards it, a table behind the
    # speaker's left shoulder (135 degrees) is left of it; by the speaker's own sides (folded:
    # 45 degrees from straight back) it is right of it, so neither is said
    objs = [{"id": "door-1", "category": "door", "position": [2.85, 4.95], "yaw": -math.pi / 2},
            {"id": "table-1", "category": "table", "position": [-1.5, 1.5], "size": [0.8, 0.8, 0.75]},
            {"id": "table-2", "category": "table", "position": [4.0, 1.0], "size": [0.8, 0.8, 0.75]},
            {"id": "table-3", "category": "table", "position": [0.5, 4.0], "size": [0.8, 0.8, 0.75]}]
    g = SceneGeometry.from_scene(_room(objs), viewpoint=(0, 0, 0))
    left = Constraint("left_of", anchor="door-1")
    assert g.filter_set(left, ["table-1", "table-2"]) is None
    # ahead of the speaker, both readings agree
    assert g.filter_set(left, ["table-2", "table-3"]) == ["table-3"]
