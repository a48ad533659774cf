"""The general causes behind the held-out corpora's misses, one small room each (issue 4, round 3).

    .venv/bin/pytest -q tests/grounding/test_causes.py

Each room is laid out here with the robot's pose; the sentences are this file's own.
"""

from __future__ import annotations

import math

import pytest

from ambinav.dialogue.base import MissionSpec
from ambinav.dialogue.session import DialogueSession, mission_sentence
from ambinav.mapping.objectmap import ObjectMap

NORTH = math.pi / 2


def room(*objs, pose=(0.0, 0.0, NORTH)) -> ObjectMap:
    """A map of ``(id, category, centre, size, extra)`` tuples, seen from ``pose`` (x, y, yaw)."""
    out = []
    for oid, cat, center, size, *extra in objs:
        o = {"id": oid, "category": cat, "center": list(center), "size": list(size)}
        o.update(extra[0] if extra else {})
        out.append(o)
    return ObjectMap.from_dict({"objects": out, "snapshot_points": [{"id": "p1", "pose": list(pose)}]})


def play(omap: ObjectMap, *turns: str) -> list[str]:
    s = DialogueSession(omap)
    for t in turns:
        res = s.turn(t)
    return sorted(res.candidates)


CHAIR = (0.5, 0.5, 0.9)


@pytest.fixture(scope="module")
def lounge():
    return room(("door1", "door", (0, 5, 1), (1, 0.06, 2)),
                ("a", "chair", (0.9, 4.5, 0.45), CHAIR, {"color": "black"}),
                ("b", "chair", (-0.9, 4.5, 0.45), CHAIR, {"color": "orange"}),
                ("c", "chair", (4, 1, 0.45), CHAIR, {"color": "orange"}),
                ("d", "chair", (3, 1.5, 0.45), CHAIR, {"color": "red"}),
                ("e", "chair", (5, 6, 0.45), CHAIR, {"color": "red"}))


def test_a_correction_after_one_target_reopens_the_kind(lounge):
    assert play(lounge, "the black chair") == ["a"]
    assert play(lounge, "the black chair", "sorry, I meant the orange one") == ["b", "c"]
    assert play(lounge, "the black chair", "oops, an orange chair") == ["b", "c"]
    # the rest of the earlier description still holds: the orange chair by the door
    assert play(lounge, "the black chair by the door", "my bad, the orange one") == ["b"]
    # a selection replaces the earlier selection
    assert play(lounge, "the black chair", "actually the red one nearest you") == ["d"]


@pytest.fixture(scope="module")
def cups():
    return room(("t1", "table", (0, 3, 0.375), (2.0, 0.8, 0.75)),
                ("t2", "table", (3, 3, 0.375), (0.8, 0.8, 0.75)),
                ("u1", "cup", (0.2, 3, 0.8), (0.08, 0.08, 0.1)),
                ("u2", "cup", (3, 3, 0.8), (0.08, 0.08, 0.1)),
                ("u3", "cup", (1.5, 1.5, 0.05), (0.08, 0.08, 0.1)),
                ("door1", "door", (4.5, 1.5, 1), (0.06, 1, 2)),
                pose=(1.5, 0, NORTH))


@pytest.mark.parametrize("reply, want", [
    ("on the small table", ["u2"]), ("um, on the long table", ["u1"]), ("nearer the door", ["u2"]),
    ("whichever is closest the door", ["u2"]), ("the one on the left table", ["u1"]),
    ("the one nearest the right table", ["u2"]),
])
def test_a_reply_opening_with_a_preposition_describes_the_candidates(cups, reply, want):
    assert play(cups, "a cup", reply) == want


def test_a_landmark_named_as_the_head_is_still_the_target(cups):
    assert play(cups, "a cup", "the small table") == ["t2"]


@pytest.fixture(scope="module")
def bins():
    return room(*[(f"bin{k}", "trash can", (k, 3, 0.25), (0.3, 0.3, 0.5)) for k in range(4)], pose=(1.5, 0, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the bin furthest to the left", ["bin0"]), ("the trash can farthest on the right", ["bin3"]),
    ("the last bin on the right", ["bin3"]), ("the last one on the left", ["bin0"]),
    ("the second bin from the left", ["bin1"]),
])
def test_extremes_of_a_row(bins, text, want):
    assert play(bins, text) == want


def test_left_and_right_do_not_wrap_behind_the_viewer():
    # one door straight behind the robot (a hair to its right), one 40 degrees to its right ahead
    omap = room(("d1", "door", (0.1, -3, 1), (1, 0.06, 2)), ("d2", "door", (2.0, 2.4, 1), (1, 0.06, 2)))
    assert play(omap, "a door", "the one on your right") == ["d2"]
    assert play(omap, "a door", "the one on the left") == ["d1"]


@pytest.fixture(scope="module")
def bag():
    return room(("bag1", "backpack", (0, 0, 0.2), (0.3, 0.3, 0.4)),
                ("c1", "chair", (0.5, 0, 0.45), CHAIR), ("c2", "chair", (0, 1.15, 0.45), CHAIR),
                ("t1", "table", (5, 5, 0.375), (1, 1, 0.75)),
                ("c3", "chair", (5, 5.85, 0.45), CHAIR), ("c4", "chair", (5.55, 4.2, 0.45), CHAIR),
                pose=(2, -3, NORTH))


def test_the_one_next_to_is_the_clearly_closest(bag):
    assert play(bag, "the chair next to the backpack") == ["c1"]
    assert play(bag, "go to the chair by the bag") == ["c1"]
    assert play(bag, "a chair near the backpack") == ["c1", "c2"]  # any of them


def test_chairs_round_a_table_all_stand_by_it(bag):
    assert play(bag, "the chair next to the table") == ["c3", "c4"]


@pytest.fixture(scope="module")
def kitchen():
    return room(("counter1", "counter", (0, 0, 0.45), (3, 0.6, 0.9)),
                ("shelf1", "shelf", (0, 0.1, 1.6), (2, 0.3, 0.04)),
                ("cup1", "cup", (0.5, 0.1, 1.67), (0.08, 0.08, 0.1)),
                ("cup2", "cup", (-0.5, 0.1, 0.95), (0.08, 0.08, 0.1)),
                ("table1", "table", (3, 0, 0.375), (1, 1, 0.75)),
                ("bowl1", "bowl", (3, 0, 0.035), (0.15, 0.15, 0.07)),
                ("bowl2", "bowl", (3.2, 0, 0.785), (0.15, 0.15, 0.07)),
                pose=(1.5, -3, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the cup on the shelf", ["cup1"]), ("the cup on the counter", ["cup2"]),
    ("the bowl on the table", ["bowl2"]), ("fetch the bowl from the table", ["bowl2"]),
    ("the bowl under the table", ["bowl1"]),
])
def test_on_means_resting_on_its_top(kitchen, text, want):
    assert play(kitchen, text) == want


@pytest.fixture(scope="module")
def vases():
    return room(("v1", "vase", (0, 3, 0.2), (0.2, 0.2, 0.4), {"color": "red"}),
                ("v2", "vase", (1, 3, 0.2), (0.2, 0.2, 0.4), {"color": "blue"}),
                ("v3", "vase", (2, 3, 0.2), (0.2, 0.2, 0.4), {"color": "red"}), pose=(1, 0, NORTH))


@pytest.mark.parametrize("reply", ["the one between the two red ones", "the one between the other two",
                                   "the vase in between the red ones"])
def test_between_a_group_of_the_candidates(vases, reply):
    assert play(vases, "a vase", reply) == ["v2"]


@pytest.fixture(scope="module")
def desk():
    return room(("t1", "table", (0, 3, 0.375), (1.6, 0.8, 0.75)),
                ("near", "chair", (0, 2.3, 0.45), CHAIR), ("far", "chair", (0, 3.7, 0.45), CHAIR))


@pytest.mark.parametrize("text, want", [
    ("the chair on the far side of the table", ["far"]), ("the chair on the other side of the table", ["far"]),
    ("the chair on this side of the table", ["near"]), ("the chair on the near side of the table", ["near"]),
])
def test_far_and_this_side(desk, text, want):
    assert play(desk, text) == want


@pytest.fixture(scope="module")
def facing_room():
    return room(("sofa1", "sofa", (5, 0, 0.425), (0.9, 2.0, 0.85)),
                ("f1", "chair", (0, 0, 0.45), CHAIR, {"front": 0.0}),
                ("f2", "chair", (0, 4, 0.45), CHAIR, {"front": 0.0}),  # the sofa 39 degrees off its front
                ("t1", "table", (0, 6, 0.375), (3, 0.8, 0.75)),
                ("f3", "chair", (1.3, 5.3, 0.45), CHAIR, {"front": NORTH}),  # at the table's long side
                ("f4", "chair", (0, -5, 0.45), CHAIR, {"front": 0.0}),
                ("cab1", "cabinet", (2.5, -5, 0.9), (0.6, 0.6, 1.8)),
                ("bin1", "trash can", (5, -5, 0.25), (0.3, 0.3, 0.5)),
                pose=(2, -8, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the chair facing the sofa", ["f1"]),
    ("the chair that faces the table", ["f3"]),  # the first thing its front runs into
    ("the chair facing the cabinet", ["f4"]),
])
def test_facing_within_a_tight_angle(facing_room, text, want):
    assert play(facing_room, text) == want


def test_facing_something_hidden_behind_taller_furniture(facing_room):
    s = DialogueSession(facing_room)
    res = s.turn("the chair facing the trash can")
    assert len(res.candidates) == 4 and "found nothing" in res.reply


def test_slips_and_short_selections():
    omap = room(("c1", "chair", (0, 2, 0.45), CHAIR, {"color": "blue"}),
                ("c2", "chair", (1, 5, 0.45), CHAIR, {"color": "red"}),
                ("x1", "fire extinguisher", (-1, 1, 0.3), (0.2, 0.2, 0.6)),
                ("x2", "fire extinguisher", (2, 6, 0.3), (0.2, 0.2, 0.6)),
                ("w1", "whiteboard", (0, 8, 1.4), (2.0, 0.05, 1.2)),
                ("w2", "whiteboard", (3, 8, 1.4), (1.2, 0.05, 1.0)),
                ("tv1", "tv", (-3, 8, 1.4), (1.2, 0.08, 0.7)),
                ("m1", "monitor", (-3, 4, 1.0), (0.5, 0.15, 0.4)),
                ("k1", "counter", (-3, 4, 0.45), (1.6, 0.6, 0.9)))
    assert play(omap, "the blu chair") == ["c1"]
    assert play(omap, "a fire extinguisher", "the far one") == ["x2"]
    assert play(omap, "a whiteboard", "the narrowest one") == ["w2"]
    assert play(omap, "the whiteboard", "the wider one") == ["w1"]
    assert play(omap, "a chair", "the closer of the two") == ["c1"]
    assert play(omap, "the computer screen on the counter") == ["m1"]


def test_is_before_a_longer_relation_is_a_filler():
    # the robot looks north; the table at (-1, 8) is just past its left, the lamp just before
    omap = room(("t1", "table", (-2, 6, 0.375), (1, 1, 0.75)), ("t2", "table", (1.5, 6, 0.375), (1, 1, 0.75)),
                ("lamp1", "lamp", (-0.5, 8, 0.8), (0.3, 0.3, 1.6)), pose=(0, 0, NORTH))
    assert play(omap, "a table", "the table I need is on the left side of the lamp") == ["t1"]
    assert play(omap, "a table", "it is to the right of the lamp") == ["t2"]


def test_the_closest_one_to_a_coloured_landmark(lounge):
    omap = room(("k1", "chair", (0, 2, 0.45), CHAIR, {"color": "gray"}),
                ("k2", "chair", (4, 2, 0.45), CHAIR, {"color": "gray"}),
                ("bin1", "trash can", (0.8, 2.5, 0.25), (0.3, 0.3, 0.5), {"color": "green"}),
                ("bin2", "trash can", (4.8, 6, 0.25), (0.3, 0.3, 0.5), {"color": "yellow"}))
    assert play(omap, "a grey chair", "it must be the nearest one to the green bin") == ["k1"]


def test_rectangular_and_square_by_footprint():
    omap = room(*[(f"t{k}", "table", (3 * k, 4, 0.375), s + (0.75,)) for k, s in
                  enumerate([(2.0, 0.8), (0.9, 0.9), (1.8, 0.9), (1.0, 1.0)])])
    assert play(omap, "an oblong table") == ["t0", "t2"]
    assert play(omap, "a square table") == ["t1", "t3"]


def test_what_was_turned_down_stays_turned_down():
    omap = room(*[(f"s{k}", "stool", (k - 2.0, 3, 0.35), (0.4, 0.4, 0.7), {"color": "brown"}) for k in range(4)])
    s = DialogueSession(omap)
    s.turn("a stool")
    named = [s.turn("the one on the right").candidates]
    for _ in range(3):
        named.append(s.turn("no, not that one, a brown stool on the right").candidates)
    assert all(len(n) == 1 for n in named) and len({n[0] for n in named}) == 4


def test_two_tight_groups_of_heights_split():
    stools = [(f"b{k}", "chair", (k, 1, 0.52), (0.45, 0.45, 1.05)) for k in range(3)]
    chairs = [(f"c{k}", "chair", (k, -1, 0.45 + 0.005 * (k % 3)), (0.55, 0.55, 0.9 + 0.01 * (k % 3)))
              for k in range(6)]
    omap = room(*stools, *chairs, pose=(-3, 0, 0.0))
    assert play(omap, "a chair", "hmm, a high chair") == ["b0", "b1", "b2"]
    assert play(omap, "a low chair") == [f"c{k}" for k in range(6)]


def test_than_the_others_is_the_comparison_not_a_correction():
    # VisDia meeting-room-2: "It should be taller than the others." kept all ten chairs
    stools = [(f"b{k}", "chair", (k, 1, 0.52), (0.45, 0.45, 1.05)) for k in range(3)]
    chairs = [(f"c{k}", "chair", (k, -1, 0.45), (0.55, 0.55, 0.9 + 0.01 * (k % 3))) for k in range(6)]
    omap = room(*stools, *chairs, pose=(-3, 0, 0.0))
    assert play(omap, "a chair", "It should be taller than the others.") == ["b0", "b1", "b2"]
    assert play(omap, "a chair", "The chair I want is taller than the other ones.") == ["b0", "b1", "b2"]
    # "the other one" alone is still a correction: the robot named a stool, the user wants another
    s = DialogueSession(omap)
    first = s.turn("the leftmost high chair").candidates
    again = s.turn("no, the other one").candidates
    assert len(first) == 1 and again and first[0] not in again


# -- round 4: the causes behind held-out corpus 3's misses, with sentences of this file's own --------

def session_of(omap: ObjectMap, *turns: str) -> DialogueSession:
    s = DialogueSession(omap)
    for t in turns:
        s.turn(t)
    return s


@pytest.fixture(scope="module")
def school():
    """One teacher's desk at the front, two pupils' tables, two boards, cups, a laptop on the desk."""
    return room(("desk1", "desk", (3, 7, 0.375), (1.4, 0.7, 0.75)),
                ("tab1", "table", (-2, 4, 0.36), (0.64, 0.46, 0.72)),
                ("tab2", "table", (0, 3, 0.36), (0.64, 0.46, 0.72)),
                ("wb1", "whiteboard", (-2, 8.5, 1.4), (2.5, 0.05, 1.2)),
                ("wb2", "whiteboard", (2.5, 8.5, 1.4), (2.5, 0.05, 1.2)),
                ("lap1", "laptop", (3.3, 7, 0.76), (0.34, 0.25, 0.03)),
                ("cupA", "cup", (2.8, 7, 0.8), (0.08, 0.08, 0.1), {"color": "red"}),
                ("cupB", "cup", (-2, 4, 0.77), (0.08, 0.08, 0.1), {"color": "green"}),
                ("cupC", "cup", (0, 3, 0.77), (0.08, 0.08, 0.1), {"color": "blue"}),
                pose=(0, 0, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the whiteboard closest to the teacher's desk", ["wb2"]),
    ("go to Mrs. Smith's desk", ["desk1"]),
    ("the cup on Tom\u2019s desk", ["cupA"]),
    ("the whiteboard nearest the kids' tables", ["wb1"]),
])
def test_an_owner_is_read_as_the(school, text, want):
    s = session_of(school, text)
    assert sorted(s.candidates) == want
    assert not s.ctx.resolutions[-1].not_understood


@pytest.mark.parametrize("text, target, dest", [
    ("Take the red cup to the teacher's desk.", ["cupA"], "teacher's desk"),
    ("bring the laptop over to tab2", ["lap1"], "tab2"),
    ("please carry the blue cup back to the desk", ["cupC"], "desk"),
    ("put the green cup on the desk", ["cupB"], "desk"),
    ("move the red cup next to the laptop", ["cupA"], "laptop"),
    ("take the cup closest to the laptop to the kitchen", ["cupA"], "kitchen"),
])
def test_where_a_thing_is_taken_is_not_the_target(school, text, target, dest):
    s = session_of(school, text)
    assert sorted(s.candidates) == target
    assert s.mission.destination == dest


def test_a_relation_with_to_is_not_a_destination(school):
    s = session_of(school, "take the cup closest to the laptop")
    assert s.candidates == ["cupA"] and s.mission.destination is None
    s = session_of(school, "take the cup to the left of the blue one")
    assert s.candidates == ["cupB"] and s.mission.destination is None


@pytest.mark.parametrize("turns, want", [
    (("a cup", "the one by the laptop... no, I mean the green one"), ["cupB"]),
    (("a cup", "the blue one, sorry, the green one"), ["cupB"]),
    (("the cup on the desk - no wait, on tab2",), ["cupC"]),
    (("go to the red cup, or rather the blue one",), ["cupC"]),
])
def test_a_turn_that_takes_back_its_first_words(school, turns, want):
    s = session_of(school, *turns)
    assert sorted(s.candidates) == want
    assert "took back" in s.ctx.resolutions[-1].reply


def test_i_mean_after_nothing_is_not_a_correction(school):
    assert play(school, "a cup", "I mean the green one") == ["cupB"]
    assert play(school, "go to the cup, I mean the one on the desk") == ["cupA"]


@pytest.fixture(scope="module")
def lounge4():
    """Four armchairs in a row across the robot's view, two left and two right of it."""
    return room(*[(f"arm{k}", "armchair", (x, y, 0.45), (0.8, 0.8, 0.9))
                  for k, (x, y) in enumerate([(-3, 6), (-2, 3), (2, 3), (3, 6)], start=1)],
                ("door1", "door", (0, -0.5, 1), (1.8, 0.08, 2.2)),
                ("plant1", "potted plant", (1.4, -0.3, 0.6), (0.5, 0.5, 1.2)),
                ("plant2", "potted plant", (9, 9, 0.6), (0.5, 0.5, 1.2)), pose=(0, 0.5, NORTH))


@pytest.mark.parametrize("reply, want", [
    ("one of the ones on the left", ["arm1", "arm2"]), ("one of those on the right", ["arm3", "arm4"]),
    ("one of the two on the right", ["arm3", "arm4"]), ("the ones on the left", ["arm1", "arm2"]),
])
def test_one_of_a_group_keeps_the_group(lounge4, reply, want):
    assert play(lounge4, "an armchair", reply) == want


@pytest.mark.parametrize("text, want", [
    ("the armchair on the right that is farther from you", ["arm4"]),
    ("the armchair on the left closest to you", ["arm2"]),
    ("the armchair on the right", ["arm3"]),  # alone a side still picks the one farthest right
])
def test_a_side_before_another_selection_is_the_group_on_that_side(lounge4, text, want):
    assert play(lounge4, text) == want


def test_the_one_beside_an_anchor_not_another_across_the_room(lounge4):
    assert play(lounge4, "the potted plant right of the door") == ["plant1"]
    assert play(lounge4, "the plants right of the door") == ["plant1", "plant2"]


@pytest.fixture(scope="module")
def dining():
    """A long table with two chairs on each side, and a chair far off to its left by the wall."""
    return room(("t1", "table", (0, 5, 0.375), (1.0, 2.4, 0.75)),
                ("l1", "chair", (-0.8, 4.4, 0.45), CHAIR, {"front": 0.0}),
                ("l2", "chair", (-0.8, 5.6, 0.45), CHAIR, {"front": 0.0}),
                ("r1", "chair", (0.8, 4.4, 0.45), CHAIR, {"front": math.pi}),
                ("r2", "chair", (0.8, 5.6, 0.45), CHAIR, {"front": math.pi}),
                ("w1", "chair", (-4.5, 5, 0.45), CHAIR, {"front": 0.0}),
                ("bin1", "trash can", (4.6, 1, 0.3), (0.35, 0.35, 0.6)),
                ("bin2", "trash can", (2, 7, 0.3), (0.35, 0.35, 0.6)),
                pose=(0, 0, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the chair on the left side of the table", ["l1", "l2"]),
    ("the chair on the left-hand side of the table", ["l1", "l2"]),
    ("the chair on the right hand side of the table", ["r1", "r2"]),
    ("the chair left of the table", ["l1", "l2", "w1"]),  # anywhere left of it
])
def test_the_left_side_of_x_is_by_x(dining, text, want):
    assert play(dining, text) == want


@pytest.mark.parametrize("text, want", [
    ("the chairs by the wall", ["w1"]), ("the trash can against the wall", ["bin1"]),
    ("the trash can that is not by the wall", ["bin2"]),
])
def test_by_the_wall_is_by_the_room_outline(dining, text, want):
    omap = ObjectMap.from_dict({**dining.to_dict(), "room": {"polygon": [[-5, -1], [5, -1], [5, 10], [-5, 10]]}})
    assert play(omap, text) == want


@pytest.fixture(scope="module")
def workshop4():
    """Benches across the robot's view; stools in front and behind; boxes on benches and the floor."""
    return room(("bench1", "workbench", (0, 3, 0.45), (2.0, 0.8, 0.9), {"color": "gray"}),
                ("bench2", "workbench", (0, 6.5, 0.45), (3.2, 0.9, 0.9), {"color": "blue"}),
                ("bench3", "workbench", (4, 3, 0.45), (2.0, 0.8, 0.9), {"color": "brown"}),
                ("s1", "stool", (0, 2.2, 0.325), (0.35, 0.35, 0.65), {"color": "red"}),
                ("s2", "stool", (0, 7.3, 0.325), (0.35, 0.35, 0.65), {"color": "red"}),
                ("s3", "stool", (3.5, 2.2, 0.325), (0.35, 0.35, 0.65), {"color": "red",
                                                                         "attributes": {"style": "three-leg"}}),
                ("s4", "stool", (4.5, 2.2, 0.325), (0.35, 0.35, 0.65), {"color": "black",
                                                                         "attributes": {"style": "four-leg"}}),
                ("box1", "toolbox", (-0.4, 3, 1.025), (0.5, 0.25, 0.25), {"color": "red"}),
                ("box2", "toolbox", (4, 3.8, 0.125), (0.5, 0.25, 0.25), {"color": "red"}),
                ("box3", "toolbox", (2, 6.5, 0.15), (0.6, 0.3, 0.3), {"color": "blue"}),
                ("shelf1", "shelf", (-3, 5, 1.0), (0.4, 2.0, 2.0)),
                ("plant1", "potted plant", (-3, 5, 2.2), (0.3, 0.3, 0.4)),
                ("shelf2", "shelf", (5.5, 6, 1.0), (0.4, 2.0, 2.0)), pose=(0, 0, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the stool behind the blue workbench", ["s2"]), ("the stool round the back of the blue bench", ["s2"]),
    ("the stool in front of the gray workbench", ["s1"]), ("the workbench behind the gray one", ["bench2"]),
    ("the red stool that is not behind the blue workbench", ["s1", "s3"]),
])
def test_behind_an_anchor_with_no_front_is_as_the_viewer_sees_it(workshop4, text, want):
    assert play(workshop4, text) == want


@pytest.mark.parametrize("text, want", [
    ("the toolbox on the floor", ["box2", "box3"]), ("the toolboxes on the ground", ["box2", "box3"]),
    ("the toolbox that is not on the floor", ["box1"]), ("the red toolbox on the floor", ["box2"]),
    ("the workbench with the red toolbox on top", ["bench1"]), ("the shelf with a plant on top", ["shelf1"]),
    ("the workbench that has a toolbox on top of it", ["bench1"]),
])
def test_the_floor_and_on_top(workshop4, text, want):
    assert play(workshop4, text) == want


@pytest.mark.parametrize("text, want", [
    ("the four-legged stool", ["s4"]), ("the stool with four legs", ["s4"]), ("the three legged stool", ["s3"]),
    ("the stool next to the brown workbench that isn't red", ["s4"]),
    ("the stool by bench3 which is not black", ["s3"]),
    ("a stool next to bench3, not the red one", ["s4"]),
])
def test_styles_as_said_and_clauses_after_an_anchor(workshop4, text, want):
    assert play(workshop4, text) == want


@pytest.fixture(scope="module")
def classroom4():
    """Tables in a grid with a chair at each, chairs facing north into their own table."""
    objs = [("cab1", "cabinet", (3.4, 0.34, 0.5), (0.45, 1.05, 1.0), {"yaw": NORTH})]
    for k, (x, y) in enumerate([(3.2, 1.6), (2.45, 1.6), (4.7, 1.6), (3.2, 4.2), (2.45, 4.2)], start=1):
        objs.append((f"t{k}", "table", (x, y, 0.36), (0.64, 0.46, 0.72), {"yaw": math.pi}))
        objs.append((f"c{k}", "chair", (x, y - 0.55, 0.42), (0.5, 0.46, 0.85), {"front": NORTH, "yaw": NORTH}))
    # off the cabinet's end, its footprint about as near the cabinet as c1's, its middle well farther
    objs.append(("c9", "chair", (2.3, 0.5, 0.42), (0.5, 0.46, 0.85), {"front": 3.0, "yaw": 3.0}))
    return room(*objs, pose=(3, 6, -NORTH))


@pytest.mark.parametrize("text, want", [
    ("the chair closest to the cabinet", ["c1"]), ("the closest one to the cabinet", ["c1"]),
    ("the chair nearest the cabinet", ["c1"]), ("the table right next to the cabinet", ["t1"]),
    ("the chair at t4", ["c4"]), ("the chair at table t2", ["c2"]),
])
def test_closest_and_at_in_a_tight_grid(classroom4, text, want):
    assert play(classroom4, text) == want


@pytest.mark.parametrize("turns, want", [
    (("a whiteboard", "the one closest to Mr Brown's desk"), ["wb2"]),  # a name, not a colour
    (("a cup", "not that one, the green one"), ["cupB"]),  # nothing was singled out to turn down
    (("the cup, no, the laptop",), ["lap1"]),
])
def test_names_and_corrections_over_several(school, turns, want):
    assert play(school, *turns) == want


def test_one_of_the_left_ones(lounge4):
    assert play(lounge4, "an armchair", "one of the left ones") == ["arm1", "arm2"]
    assert play(lounge4, "an armchair", "one of the ones on the right", "the far one") == ["arm4"]


@pytest.mark.parametrize("text", ["the chair on the table's left side", "the chairs to the left-hand side of the table",
                                  "the chair at the left side of the table"])
def test_a_side_said_as_the_anchors_own(dining, text):
    s = session_of(dining, text)
    assert sorted(s.candidates) == ["l1", "l2"] and s.mission.destination is None  # 'hand' is no verb here


def test_putting_verbs_name_where_it_goes(workshop4):
    s = session_of(workshop4, "move the black stool behind the gray bench")
    assert s.candidates == ["s4"] and s.mission.action == "take" and s.mission.destination == "gray bench"
    s = session_of(workshop4, "put the blue toolbox on the shelf")
    assert s.candidates == ["box3"] and s.mission.destination == "shelf"
    # a label is said without 'the'
    assert mission_sentence(MissionSpec(action="take", destination="workbench2"), "box3") == \
        "Mission: take box3 to workbench2 now."


def test_a_bad_first_turn_loses_nothing(school):
    s = session_of(school, "", "\U0001F642", "At 3 pm, take the red cup to the teacher's desk")
    assert s.candidates == ["cupA"]
    assert s.mission.action == "take" and s.mission.time_text == "at 3 pm" and s.mission.destination == "teacher's desk"


@pytest.mark.parametrize("text, said", [("take the red cup to table9", "no object table9"),
                                        ("bring the blue cup over to the piano", "no piano")])
def test_a_destination_that_is_not_here_is_said_and_not_kept(school, text, said):
    s = session_of(school, text)
    res = s.ctx.resolutions[-1]
    assert len(s.candidates) == 1 and said in res.reply and s.mission.destination is None


@pytest.mark.parametrize("text, target, dest", [
    ("could you take this red cup to the kitchen please", ["cupA"], "kitchen"),
    ("take the blue cup to the kitchen and then come back", ["cupC"], "kitchen"),
    ("take the green cup to tab2 for me", ["cupB"], "tab2"),
    ("bring me the cup from tab2", ["cupC"], "me"),  # where it is taken from, not what is taken
])
def test_what_follows_the_destination_is_not_part_of_it(school, text, target, dest):
    s = session_of(school, text)
    assert s.candidates == target and s.mission.destination == dest


@pytest.mark.parametrize("reply, want", [
    ("either of the two on the right", ["arm3", "arm4"]), ("any of those on the left", ["arm1", "arm2"]),
])
def test_either_and_any_of_a_group(lounge4, reply, want):
    assert play(lounge4, "an armchair", reply) == want


@pytest.mark.parametrize("text, want", [
    ("the shelf that has something on top", ["shelf1"]), ("the shelf with anything on it", ["shelf1"]),
    ("the stool with 4 legs", ["s4"]), ("the stool with four legs next to the brown bench", ["s4"]),
])
def test_something_as_an_anchor_and_a_style_one_has(workshop4, text, want):
    s = session_of(workshop4, text)
    assert sorted(s.candidates) == want and "did not catch" not in s.ctx.resolutions[-1].reply


@pytest.mark.parametrize("text", ["closest door a behind it", "closest door a round the back of those any",
                                  "nearest chair by the window, no, on something two"])
def test_a_selection_never_anchors_its_own_phrase(school, text):
    res = DialogueSession(school).turn(text)  # a loop in the phrase once recursed without end
    assert res.reply


@pytest.mark.parametrize("reply, want", [
    ("those on the left", ["arm1", "arm2"]), ("the two on the left", ["arm1", "arm2"]),
    ("both on the left", ["arm1", "arm2"]), ("the left two", ["arm1", "arm2"]),
    ("it's one of the right ones", ["arm3", "arm4"]), ("the pair on the right", ["arm3", "arm4"]),
    ("the two in front", ["arm2", "arm3"]), ("it is the one on the left", ["arm2"]),
])
def test_a_number_or_a_plural_keeps_that_many(lounge4, reply, want):
    assert play(lounge4, "an armchair", reply) == want


def test_behind_a_fronted_thing_with_nothing_at_its_back_is_as_seen():
    # the chair faces east; the bag stands beyond it from the robot, nothing is at the chair's back
    omap = room(("ch1", "chair", (0, 3, 0.45), CHAIR, {"front": 0.0}),
                ("bag1", "backpack", (0, 4.2, 0.2), (0.3, 0.3, 0.4)), ("bag2", "backpack", (2, 1, 0.2), (0.3, 0.3, 0.4)))
    assert play(omap, "the backpack behind the chair") == ["bag1"]


def test_the_floor_one_is_a_style_where_the_map_has_one():
    omap = room(("l1", "floor lamp", (0, 3, 0.85), (0.4, 0.4, 1.7)), ("l2", "lamp", (2, 3, 0.9), (0.2, 0.2, 0.3)),
                ("d1", "desk", (2, 3, 0.375), (1.2, 0.6, 0.75)), ("b1", "bag", (1, 2, 0.2), (0.3, 0.3, 0.4)))
    assert play(omap, "a lamp", "the floor one") == ["l1"]
    assert play(omap, "the bag on the floor") == ["b1"]


@pytest.fixture(scope="module")
def lobby4():
    return room(("desk1", "reception desk", (0, 8, 0.55), (3.0, 0.8, 1.1)),
                ("lap1", "laptop", (-0.8, 8, 1.115), (0.34, 0.25, 0.03)),
                ("bell1", "bell", (0.8, 7.8, 1.14), (0.1, 0.1, 0.08)),
                ("sofa1", "sofa", (-4, 4, 0.4), (0.9, 2.0, 0.8)), ("sofa2", "sofa", (4, 4, 0.4), (0.9, 2.0, 0.8)),
                ("plant1", "potted plant", (-4, 9, 0.6), (0.5, 0.5, 1.2)),
                ("plant2", "potted plant", (4.5, 0.5, 0.6), (0.5, 0.5, 1.2)), pose=(0, 0, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the small thing on the reception desk", ["bell1"]), ("the big thing on the reception desk", ["lap1"]),
    ("the things on the reception desk", ["bell1", "lap1"]),
    ("go to the sofa on the right hand side of the room", ["sofa2"]),
    ("the plant at the back of the room", ["plant1"]), ("the plant at the far end of the room", ["plant1"]),
])
def test_things_of_any_kind_and_parts_of_the_room(lobby4, text, want):
    assert play(lobby4, text) == want


def test_after_a_turn_that_found_nothing_the_next_starts_afresh(lobby4):
    s = session_of(lobby4, "take the piano to the kitchen", "the sofa on the left")
    assert s.candidates == ["sofa1"] and s.mission.action == "take" and s.mission.destination == "kitchen"


@pytest.mark.parametrize("turns, want", [
    (("the green chair or the blue one",), ["cB", "cG"]),
    (("either the green chair or the blue one",), ["cB", "cG"]),
    (("a chair", "the green or the blue one"), ["cB", "cG"]),
    (("the chair by the door or the window",), ["cB", "cR"]),
    (("the chair by the red bin or the yellow bin",), ["cB", "cR"]),
    (("the red chair, or rather the green one",), ["cG"]),  # a correction, not a choice
])
def test_any_of_several_descriptions(turns, want):
    omap = room(("cR", "chair", (-3, 5, 0.45), CHAIR, {"color": "red"}),
                ("cG", "chair", (0, 5, 0.45), CHAIR, {"color": "green"}),
                ("cB", "chair", (3, 5, 0.45), CHAIR, {"color": "blue"}),
                ("door1", "door", (-3, 6, 1), (1, 0.06, 2)), ("win1", "window", (3, 6, 1.5), (1.2, 0.1, 1.2)),
                ("bin1", "trash can", (-3.6, 5, 0.3), (0.35, 0.35, 0.6), {"color": "red"}),
                ("bin2", "trash can", (3.6, 5, 0.3), (0.35, 0.35, 0.6), {"color": "yellow"}))
    assert play(omap, *turns) == want


def test_throwing_into_names_where_it_goes():
    omap = room(("cup1", "cup", (0, 2, 0.8), (0.08, 0.08, 0.1), {"color": "red"}),
                ("cup2", "cup", (1, 2, 0.8), (0.08, 0.08, 0.1), {"color": "blue"}),
                ("bin1", "trash can", (0.2, 2.3, 0.3), (0.35, 0.35, 0.6)))
    s = session_of(omap, "throw the red cup in the bin")
    assert s.candidates == ["cup1"] and s.mission.action == "take" and s.mission.destination == "bin"
    assert not s.ctx.resolutions[-1].not_understood


@pytest.mark.parametrize("text, want", [
    ("the table with no laptop", ["t3"]), ("the table without a laptop", ["t3"]),
    ("the table without a laptop on it", ["t3"]), ("the table that doesn't have a laptop on it", ["t3"]),
    ("the table that has no cup", ["t1", "t2"]), ("the table which does not have a cup", ["t1", "t2"]),
    ("the table with a laptop", ["t1", "t2"]), ("the table that has a cup on it", ["t3"]),
])
def test_having_none_is_the_negated_with(text, want):
    omap = room(*[(f"t{k}", "table", (3.0 * k, 4, 0.375), (1.2, 0.8, 0.75)) for k in (1, 2, 3)],
                ("lap1", "laptop", (3, 4, 0.765), (0.34, 0.25, 0.03)), ("lap2", "laptop", (6, 4, 0.765), (0.34, 0.25, 0.03)),
                ("cup1", "cup", (9, 4, 0.8), (0.08, 0.08, 0.1)), pose=(6, 0, NORTH))
    assert play(omap, text) == want


@pytest.mark.parametrize("text, want", [
    ("the stool behind the bench", ["far"]), ("the stool in front of the bench", ["near"]),
    ("the stool on the far side of the bench", ["far"]),
])
def test_behind_an_anchor_at_the_robots_back_is_as_seen_turned_to_it(text, want):
    omap = room(("bench1", "bench", (0, -3, 0.45), (2.0, 0.6, 0.9)),
                ("near", "stool", (0, -2, 0.33), (0.35, 0.35, 0.65)), ("far", "stool", (0, -4, 0.33), (0.35, 0.35, 0.65)))
    assert play(omap, text) == want


def test_the_one_left_of_it_is_the_one_beside_it(workshop4):
    # s4 is the black stool on the right; of the stools left of it s3 stands beside it, the rest far off
    assert play(workshop4, "a stool", "the black one", "no, the one left of it") == ["s3"]


@pytest.mark.parametrize("text, want", [
    ("the potted plant next to the door on its right", ["plant1"]),
    ("the armchair situated over there on the right", ["arm3"]),
    ("the armchair farthest away", ["arm1", "arm4"]), ("the armchair on the right farthest away", ["arm4"]),
    ("the armchair directly opposite the door", ["arm1", "arm2", "arm3", "arm4"]),  # nothing is: all kept
])
def test_more_ways_of_saying_it(lounge4, text, want):
    assert play(lounge4, text) == want


def test_a_cart_with_a_suitcase_next_to_it():
    omap = room(("cart1", "luggage cart", (0, 3, 0.9), (1.0, 0.6, 1.8)), ("cart2", "luggage cart", (4, 3, 0.9), (1.0, 0.6, 1.8)),
                ("case1", "suitcase", (4, 3.7, 0.35), (0.45, 0.25, 0.7)))
    assert play(omap, "the luggage cart with a suitcase next to it") == ["cart2"]
    assert play(omap, "the luggage cart without a suitcase next to it") == ["cart1"]


@pytest.mark.parametrize("turns, want", [
    (("an armchair", "no the red one"), ["arm1", "arm2"]),  # a transcript: no comma after 'no'
    (("an armchair", "the one on the right", "never mind, the one on the left"), ["arm2"]),
    (("an armchair", "never mind the one on the left"), ["arm2"]),
    (("an armchair", "forget it, the two on the right"), ["arm3", "arm4"]),
    (("the armchair on the right no the one on the left",), ["arm2"]),
    (("an armchair", "the one on the right scratch that the one on the left"), ["arm2"]),
])
def test_turning_an_answer_down_without_punctuation(turns, want):
    omap = room(*[(f"arm{k}", "armchair", (x, y, 0.45), (0.8, 0.8, 0.9), {"color": c})
                  for k, (x, y, c) in enumerate([(-3, 6, "red"), (-2, 3, "red"), (2, 3, "green"), (3, 6, "beige")],
                                                start=1)], pose=(0, 0.5, NORTH))
    assert play(omap, *turns) == want


def test_an_owner_without_its_apostrophe(school):
    # speech transcripts drop the apostrophe: "the teachers desk"
    assert play(school, "the whiteboard closest to the teachers desk") == ["wb2"]
    assert play(school, "the cup on the teachers desk") == ["cupA"]


@pytest.mark.parametrize("turns, want", [
    (("the red armchair, I mean the one closer to you",), ["arm2"]),  # explains: both hold
    (("an armchair", "the red one, I mean the one closer to you"), ["arm2"]),
    (("the armchair on the left, I mean the green one",), ["arm3"]),  # both name nothing: taken back
    (("the red armchair... no, I mean the one closer to you",), ["arm2", "arm3"]),  # 'no': taken back
])
def test_a_bare_i_mean_explains_unless_both_name_nothing(turns, want):
    omap = room(*[(f"arm{k}", "armchair", (x, y, 0.45), (0.8, 0.8, 0.9), {"color": c})
                  for k, (x, y, c) in enumerate([(-3, 6, "red"), (-2, 3, "red"), (2, 3, "green"), (3, 6, "beige")],
                                                start=1)], pose=(0, 0.5, NORTH))
    assert play(omap, *turns) == want


def test_a_size_word_is_a_filter_before_the_side_picks():
    # VisDia meeting-room-2, interactive: "the brown high one on the right" kept all ten chairs once
    # the size word was judged after the side had picked one
    omap = room(*[(f"c{k}", "chair", (x, 4, h / 2), (0.5, 0.5, h), {"color": col})
                  for k, (x, h, col) in enumerate([(-3, 1.2, "brown"), (-1, 1.2, "brown"), (1, 0.9, "brown"),
                                                   (3, 1.2, "black")])])
    assert play(omap, "a chair", "the brown high one on the right") == ["c1"]


# -- round 5: causes found by probing a lab and a kitchen-living room (this file's own rooms) ----------

@pytest.fixture(scope="module")
def lab5():
    stool = (0.4, 0.4, 0.7)
    return room(("bench1", "workbench", (-2, 3, 0.45), (2, 0.8, 0.9), {"color": "grey"}),
                ("bench2", "workbench", (2, 3, 0.45), (2, 0.8, 0.9), {"color": "white"}),
                ("s1", "stool", (-2.6, 2.2, 0.35), stool, {"color": "red"}),
                ("s2", "stool", (-1.4, 2.2, 0.35), stool, {"color": "blue"}),
                ("s3", "stool", (1.8, 2.2, 0.35), stool, {"color": "blue"}),
                ("s4", "stool", (2.7, 2.2, 0.45), (0.4, 0.4, 0.95), {"color": "black"}),
                ("hood1", "fume hood", (-3, 6.5, 1.15), (1.5, 0.8, 2.3), {"front": -NORTH}),
                ("hood2", "fume hood", (3, 6.5, 1.15), (1.5, 0.8, 2.3), {"front": -NORTH}),
                ("fridge1", "refrigerator", (-4.4, 6.5, 0.9), (0.7, 0.7, 1.8)),
                ("mic1", "microscope", (-2.4, 3, 1.1), (0.3, 0.3, 0.4)),
                ("laptop1", "laptop", (2.3, 3, 0.92), (0.35, 0.25, 0.03)),
                ("oven1", "oven", (4.5, 5, 0.45), (0.6, 0.6, 0.9)),
                ("counter1", "counter", (4.5, 3.5, 0.45), (0.6, 2, 0.9)),
                ("mug1", "cup", (4.5, 3.5, 0.95), (0.08, 0.08, 0.1)),
                ("mug2", "cup", (2.0, 3.1, 0.95), (0.08, 0.08, 0.1)))


@pytest.mark.parametrize("turns, want", [
    (("go to the stool", "the blue one on the right", "no sorry, the left one"), ["s2"]),
    (("go to the stool", "the blue one on the right", "actually the left one"), ["s2"]),
    (("go to the stool", "the blue one on the right", "sorry, the one on the left"), ["s2"]),
    (("the red stool", "not that one, the black one"), ["s4"]),  # a new filter still opens the kind
])
def test_a_corrected_pick_picks_again_among_what_the_last_pick_chose_from(lab5, turns, want):
    assert play(lab5, *turns) == want


@pytest.mark.parametrize("text, want", [
    ("the stool nearest the fridge but not the red one", ["s2"]),
    ("the stool closest to the fridge, but not the red one", ["s2"]),
])
def test_but_not_goes_back_to_the_target(lab5, text, want):
    assert play(lab5, text) == want


@pytest.mark.parametrize("turns, want", [
    (("the blue stool on the left", "no the other blue one"), ["s3"]),  # no comma after 'no'
    (("go to the fume hood", "the other one, not by the fridge"), ["hood2"]),
    (("go to the fume hood", "the other one not next to the fridge"), ["hood2"]),
])
def test_the_other_one_with_what_it_is_or_is_not(lab5, turns, want):
    assert play(lab5, *turns) == want


@pytest.mark.parametrize("text, want", [
    ("go to stool number 3", ["s3"]), ("stool no 2 please", ["s2"]), ("the stool #4", ["s4"]),
])
def test_a_number_after_the_kind_is_its_label(lab5, text, want):
    assert play(lab5, text) == want


@pytest.mark.parametrize("text, want", [
    ("what's on the grey workbench", ["mic1"]), ("whatever is on the white bench", ["laptop1", "mug2"]),
    ("go to what is on top of the grey bench", ["mic1"]),
])
def test_whats_on_it_is_the_thing_there(lab5, text, want):
    assert play(lab5, text) == want


@pytest.mark.parametrize("text, want", [
    ("the cooker", ["oven1"]), ("the stove", ["oven1"]), ("the cup on the kitchen counter", ["mug1"]),
    ("the mug on the worktop", ["mug1"]), ("the cup on the kitchen worktop", ["mug1"]),
])
def test_kitchen_words(lab5, text, want):
    # British/US names of the oven and counter; 'kitchen' before a kind says which, not where
    assert play(lab5, text) == want


@pytest.mark.parametrize("text, want", [
    ("the bench under the laptop", ["bench2"]), ("what's under the microscope", ["bench1"]),
    ("the workbench beneath the microscope", ["bench1"]),
])
def test_what_a_thing_rests_on_is_under_it(lab5, text, want):
    assert play(lab5, text) == want


@pytest.mark.parametrize("text, want", [
    ("the stool nearest the fridge that isn't red", ["s2"]),  # fridges have no colour here: the stool's
    ("the stool closest to the fridge which is blue", ["s2"]),
])
def test_a_clause_after_a_selections_anchor_may_describe_the_target(lab5, text, want):
    assert play(lab5, text) == want


@pytest.mark.parametrize("turns, want", [
    (("go to the stool", "the one you're closest to"), ["s2"]),
    (("the stool I'm nearest",), ["s2"]),
    (("go to the stool", "the one you are nearest to, please"), ["s2"]),
])
def test_the_one_you_are_closest_to(lab5, turns, want):
    assert play(lab5, *turns) == want


@pytest.fixture(scope="module")
def four_corners():
    plants = [(f"p{k}", "plant", (x, y, 0.5), (0.5, 0.5, 1.0))
              for k, (x, y) in enumerate([(-4.5, 7.5), (4.5, 7.5), (-4.5, 0.5), (4.5, 0.5)], start=1)]
    return room(*plants, ("p5", "plant", (0, 4, 0.5), (0.5, 0.5, 1.0)), ("t", "table", (0, 6, 0.4), (2, 1, 0.8)),
                pose=(0, 1.5, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the plant in the top left corner", ["p1"]), ("the plant in the back right corner", ["p2"]),
    ("the plant in the front left corner", ["p3"]), ("um the plant in the near right-hand corner", ["p4"]),
    ("the plant in the far left corner", ["p1"]), ("the plant at the bottom right hand corner", ["p4"]),
    ("the plant in the left corner at the back", ["p1"]),
])
def test_which_corner_of_the_room(four_corners, text, want):
    # 'top' of a room seen from its door is its far end, 'bottom' the near end
    assert play(four_corners, text) == want


@pytest.mark.parametrize("text, want", [
    ("the plant on the left at the back", ["p1"]), ("the plant at the back on the right", ["p2"]),
    ("the plant on the left in the back", ["p1"]), ("the one on the right, at the back", ["p2"]),
])
def test_two_sides_of_two_axes_are_both_kept(four_corners, text, want):
    assert play(four_corners, text) == want


@pytest.fixture(scope="module")
def boardroom():
    chair = (0.5, 0.5, 0.9)
    seats = [("c1", (-1.5, 3.1), "black", NORTH), ("c2", (0, 3.1), "black", NORTH), ("c3", (1.5, 3.1), "red", NORTH),
             ("c4", (-1.5, 4.9), "blue", -NORTH), ("c5", (0, 4.9), "black", -NORTH),
             ("c6", (1.5, 4.9), "blue", -NORTH), ("c7", (-2.6, 4), "grey", 0.0), ("c8", (2.6, 4), "grey", math.pi)]
    return room(("table1", "table", (0, 4, 0.375), (4, 1.2, 0.75)),
                *[(oid, "chair", (x, y, 0.45), chair, {"color": col, "front": f}) for oid, (x, y), col, f in seats],
                ("tv1", "tv", (3.95, 4, 1.2), (0.1, 1.2, 0.7), {"front": math.pi}),
                ("w1", "window", (-4.95, 2, 1.5), (0.06, 1.2, 1.2)), ("w2", "window", (-4.95, 5, 1.5), (0.06, 1.2, 1.2)),
                ("bin1", "trash can", (4.5, 0.3, 0.35), (0.4, 0.4, 0.7)), pose=(0, 0.5, NORTH))


@pytest.mark.parametrize("turns, want", [
    (("the chair at the end of the table near the tv",), ["c8"]),
    (("the chair at the end of the table by the tv",), ["c8"]),
    (("the chair at the end of the table beside the tv",), ["c8"]),
])
def test_a_relation_no_anchor_meets_describes_the_target(boardroom, turns, want):
    # no table is near the tv: 'near the tv' is said of the chair
    assert play(boardroom, *turns) == want


@pytest.mark.parametrize("turns, want", [
    (("go to the chair", "number 5"), ["c5"]), (("go to the chair", "#5"), ["c5"]),
    (("go to the chair", "the one labelled 7"), ["c7"]),
])
def test_a_bare_number_is_the_one_label_ending_so(boardroom, turns, want):
    assert play(boardroom, *turns) == want


@pytest.mark.parametrize("turns, want", [
    (("the fume hood, the fridge or the oven",), ["fridge1", "hood1", "hood2", "oven1"]),
    (("go to the stool", "the red one, the black one, or the one on the left"), ["s1", "s4"]),
    (("go to the stool", "the red, the black or the second one from the left"), ["s1", "s2", "s4"]),
    (("the fridge or the oven or the microscope or the laptop or the counter",),
     ["counter1", "fridge1", "laptop1", "mic1", "oven1"]),
])
def test_a_list_of_alternatives(lab5, turns, want):
    # 'A, B or C' is three alternatives; five joined by 'or' are five
    assert play(lab5, *turns) == want


@pytest.mark.parametrize("reply, want", [
    ("the second one along", ["s2"]), ("third one along from the left", ["s3"]),
    ("the second one along from the right", ["s3"]),
])
def test_counting_along_a_row(lab5, reply, want):
    s = DialogueSession(lab5)
    s.turn("go to the stool")
    res = s.turn(reply)
    assert sorted(res.candidates) == want
    assert "along" not in res.reply  # nothing left unexplained


@pytest.mark.parametrize("text, action, when", [
    ("at half past three bring me a cup", "bring", "2026-12-12T15:30"),
    ("Take the bottle to the bin at quarter to five", "take", "2026-12-12T16:45"),
    ("at a quarter past 10 check the window", "check", "2026-12-12T10:15"),
    ("shut the window at 7:30pm", "close", "2026-12-12T19:30"),
    ("at 7:30 open the door", "open", "2026-12-12T19:30"),  # 07:30 has passed: the next 7:30
    ("would you mind checking the fridge", "check", None),
])
def test_clock_times_in_words_and_polite_ing_forms(text, action, when):
    import datetime as dt

    from ambinav.language.mission import parse_mission
    m = parse_mission(text, now=dt.datetime(2026, 12, 12, 9, 0))
    assert (m.action, m.time) == (action, when)
    assert m.quantity == 1  # 'half past three' is no three of them


@pytest.mark.parametrize("turns, want", [
    (("go to the stool", "blue", "left"), ["s2"]), (("go to the stool", "right"), ["s4"]),
    (("go to the stool", "the blue ones", "right"), ["s3"]),
])
def test_a_one_word_side_reply(lab5, turns, want):
    assert play(lab5, *turns) == want


@pytest.mark.parametrize("turns, want", [
    (("go to the workbench", "the one on this side"), ["bench1", "bench2"]),  # both as near: a tie
    (("go to the stool", "the one on the far side of the grey bench"), ["s1", "s2", "s3", "s4"]),  # none is
    (("go to the fume hood", "on this side"), ["hood1", "hood2"]),
    (("a cup", "the one on the near side"), ["mug2"]),
    (("a cup", "the one on the far side"), ["mug1"]),
])
def test_this_side_and_the_far_side(lab5, turns, want):
    assert play(lab5, *turns) == want


@pytest.mark.parametrize("turns, want", [
    (("a cup", "none of the ones on the counter"), ["mug2"]), (("a stool", "neither of the blue ones"), ["s1", "s4"]),
])
def test_none_of_them(lab5, turns, want):
    assert play(lab5, *turns) == want


@pytest.mark.parametrize("text, want", [
    ("the second closest stool", ["s3"]), ("the second nearest stool to me", ["s3"]),
    ("the second farthest stool", ["s1"]), ("the stool third closest to you", ["s1"]),
])
def test_the_second_closest_counts_from_the_closest(lab5, text, want):
    # from (0, 0): s2 2.61 m, s3 2.84, s1 3.41, s4 3.48
    assert play(lab5, text) == want


@pytest.mark.parametrize("text, want", [
    ("the chair to the left of the red chair", ["c2"]), ("the chair right of c1", ["c2"]),
    ("the chair just right of the red one", ["c8"]), ("the chair left of c6", ["c5"]),
])
def test_left_of_it_is_along_its_row_not_in_the_row_behind(boardroom, text, want):
    # from the robot, c6 (behind c3) bears a little left of c3 too; c2 is beside it
    assert play(boardroom, text) == want


@pytest.mark.parametrize("text, want", [
    ("the stools in front of the grey bench", ["s1", "s2"]),  # s1 at the bench's far end, seen at an angle
    ("the stools in front of the white bench", ["s3", "s4"]),
    ("the fume hood behind the grey bench", ["hood1"]),
])
def test_in_front_of_a_long_thing_seen_at_an_angle(lab5, text, want):
    assert play(lab5, text) == want


@pytest.mark.parametrize("text, want", [
    ("the workbench on which the laptop sits", ["bench2"]), ("the bench on which the microscope is standing", ["bench1"]),
    ("the bench upon which the laptop rests", ["bench2"]), ("the counter on which the cup is", ["counter1"]),
])
def test_a_clause_fronted_by_its_preposition(lab5, text, want):
    assert play(lab5, text) == want


@pytest.fixture(scope="module")
def bedroom5():
    return room(("bed1", "bed", (0, 4, 0.3), (1.6, 2.0, 0.6), {"front": -NORTH}),
                ("ns1", "nightstand", (-1.2, 4.7, 0.3), (0.5, 0.4, 0.6)),
                ("ns2", "nightstand", (1.2, 4.7, 0.3), (0.5, 0.4, 0.6)),
                ("ward1", "wardrobe", (3.5, 4.5, 1.0), (1.0, 0.6, 2.0)),
                ("dress1", "dresser", (-3.5, 2.5, 0.5), (0.5, 1.2, 1.0)),
                ("rug1", "rug", (0, 2.2, 0.01), (2, 1.2, 0.02), {"color": "red"}),
                ("bag1", "backpack", (1.0, 2.0, 0.2), (0.3, 0.2, 0.4)),
                ("shoe1", "shoe", (-0.9, 2.6, 0.05), (0.3, 0.1, 0.1)),
                ("box1", "box", (3, 1, 0.2), (0.4, 0.4, 0.4)), pose=(0, -0.2, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the bedside table on the left", ["ns1"]), ("the night stand on the right", ["ns2"]),
    ("the bedside cabinet on the right", ["ns2"]), ("the closet", ["ward1"]), ("the chest of drawers", ["dress1"]),
    ("the mat", ["rug1"]), ("the carpet", ["rug1"]),
])
def test_bedroom_words(bedroom5, text, want):
    # 'bedside' is no slip for 'beside'
    assert play(bedroom5, text) == want


@pytest.mark.parametrize("text, want", [
    ("the thing on the rug", ["bag1", "shoe1"]), ("the backpack on the rug", ["bag1"]),
    ("what's on the red rug", ["bag1", "shoe1"]), ("the box not on the rug", ["box1"]),
])
def test_on_a_rug_from_the_floor_up(bedroom5, text, want):
    assert play(bedroom5, text) == want


@pytest.mark.parametrize("said, category", [
    ("knapsack", "backpack"), ("textbook", "book"), ("flask", "bottle"), ("teacup", "cup"), ("houseplant", "potted plant"),
    ("bookcase", "shelf"), ("loveseat", "sofa"), ("wastepaper basket", "trash can"), ("photocopier", "printer"),
    ("washbasin", "sink"), ("loo", "toilet"), ("painting", "picture"), ("coat stand", "coat rack"),
    ("telephone", "phone"), ("crate", "box"), ("cushion", "pillow"), ("floor lamp", "lamp"), ("macbook", "laptop"),
])
def test_everyday_names_of_things(said, category):
    cats = ["backpack", "book", "bottle", "cup", "potted plant", "shelf", "sofa", "trash can", "printer", "sink",
            "toilet", "picture", "coat rack", "phone", "box", "pillow", "lamp", "laptop"]
    omap = room(*[(f"o{k}", c, (k % 6, 1 + k // 6, 0.4), (0.5, 0.5, 0.8)) for k, c in enumerate(cats)], pose=(2.5, -1, NORTH))
    assert play(omap, f"go to the {said}") == [f"o{cats.index(category)}"]


@pytest.mark.parametrize("said, want", [
    ("scarlet", "c0"), ("navy", "c1"), ("charcoal", "c4"), ("ivory", "c3"), ("khaki", "c9"), ("lilac", "c10"),
    ("rose", "c11"), ("lime", "c6"), ("reddish", "c0"), ("bluish", "c1"), ("greyish", "c4"), ("mustard", "c7"),
])
def test_colour_names_beyond_the_basic_ones(said, want):
    cols = ["red", "blue", "black", "white", "gray", "brown", "green", "yellow", "orange", "beige", "purple", "pink"]
    omap = room(*[(f"c{k}", "chair", (k - 6, 3, 0.45), CHAIR, {"color": c}) for k, c in enumerate(cols)])
    assert play(omap, "go to the chair", f"the {said} one") == [want]


def test_a_circular_table_is_the_round_one():
    omap = room(("t1", "table", (0, 4, 0.375), (2.4, 0.8, 0.75)),
                ("t3", "table", (-4, 4, 0.3), (1.2, 1.2, 0.6), {"attributes": {"shape": "round"}}))
    assert play(omap, "the circular table") == ["t3"]
    assert play(omap, "go to the table", "the oval one") == ["t3"]


@pytest.mark.parametrize("reply, want", [
    ("option 2", ["s2"]), ("choice number three", ["s3"]), ("2", ["s2"]), ("the second option", ["s2"]),
    ("the latter", ["s4"]), ("the former", ["s1"]), ("the third choice", ["s3"]),
])
def test_an_answer_by_its_place_in_the_question(lab5, reply, want):
    # the robot asked "Do you mean the red one, the blue one on the left, the blue one on the right, or the black one?"
    s = DialogueSession(lab5)
    assert [c["id"] for c in s.turn("go to the stool").choices] == ["s1", "s2", "s3", "s4"]
    res = s.turn(reply)
    assert sorted(res.candidates) == want and not res.not_understood


@pytest.mark.parametrize("turns, want", [
    (("go to the stool", "the blue ones", "neither"), ["s1", "s4"]),
    (("go to the stool", "the blue ones", "none of them"), ["s1", "s4"]),
    (("go to the stool", "the blue ones", "neither of them, the red one"), ["s1"]),
])
def test_neither_turns_all_of_them_down(lab5, turns, want):
    assert play(lab5, *turns) == want


def test_neither_when_there_is_no_other():
    omap = room(("h1", "fume hood", (-2, 4, 1), (1.5, 0.8, 2)), ("h2", "fume hood", (2, 4, 1), (1.5, 0.8, 2)))
    s = DialogueSession(omap)
    s.turn("go to the fume hood")
    res = s.turn("neither")
    assert sorted(res.candidates) == ["h1", "h2"] and res.reply.startswith("There is no other one to choose. The")


@pytest.mark.parametrize("turns, want", [
    (("go to the stool", "not black or red"), ["s2", "s3"]), (("go to the stool", "not the black one or the red one"), ["s2", "s3"]),
    (("go to the stool", "neither black nor red"), ["s2", "s3"]), (("a stool, neither red nor blue",), ["s4"]),
    (("a non-blue stool",), ["s1", "s4"]),
])
def test_not_this_or_that_is_neither(lab5, turns, want):
    assert play(lab5, *turns) == want


@pytest.mark.parametrize("text, want, action", [
    ("I'd love a coffee \u2014 could you get the cup from the counter?", ["mug1"], "bring"),
    ("I'd love a coffee - could you get the cup off the counter", ["mug1"], "bring"),
    ("get the cup that's on the white bench", ["mug2"], "bring"),
    ("get to the fridge", ["fridge1"], "go_to"),
    ("the red stool -- no, the black one", ["s4"], "go_to"),
    ("the red stool \u2013 no the black one", ["s4"], "go_to"),
])
def test_a_dash_parts_clauses_and_get_the_thing_is_fetching_it(lab5, text, want, action):
    s = DialogueSession(lab5)
    res = s.turn(text)
    assert sorted(res.candidates) == want and s.mission.action == action


@pytest.mark.parametrize("reply, want", [
    ("the one next to the black one", ["s3"]), ("beside the black one", ["s3"]),  # not the black laptop
    ("the one right next to the red one", ["s2"]),
    ("the one in front of the grey one", ["s1", "s2"]),  # no stool is grey: the grey workbench
])
def test_an_anchor_one_in_a_reply_is_of_the_candidates_kind(lab5, reply, want):
    assert play(lab5, "go to the stool", reply) == want


@pytest.mark.parametrize("text, want", [
    ("the chair at the near end of the table", ["e1"]), ("the chair at this end of the table", ["e1"]),
    ("the chair at the other end of the table", ["e2"]), ("the chair at the far end of the table", ["e2"]),
])
def test_the_near_and_the_other_end(text, want):
    omap = room(("t1", "table", (0, 3, 0.375), (0.9, 1.8, 0.75)),
                ("e1", "chair", (0, 1.8, 0.45), CHAIR), ("e2", "chair", (0, 4.2, 0.45), CHAIR),
                ("s1", "chair", (0.8, 3, 0.45), CHAIR), ("s2", "chair", (-0.8, 3, 0.45), CHAIR))
    assert play(omap, text) == want


@pytest.mark.parametrize("said, want", [
    ("the arm chair", "a1"), ("the arm-chair", "a1"), ("the coffeetable", "ct"), ("the fumehood", "fh"),
    ("the book shelf", "bs"), ("the back pack", "bp"), ("the T.V.", "tv"), ("the floorlamp", "fl"),
])
def test_a_kind_spaced_or_run_together(said, want):
    cats = [("a1", "armchair"), ("ct", "coffee table"), ("fh", "fume hood"), ("bs", "bookshelf"), ("bp", "backpack"),
            ("tv", "tv"), ("fl", "floor lamp"), ("c1", "chair")]
    omap = room(*[(oid, c, (k, 3, 0.4), (0.5, 0.5, 0.8)) for k, (oid, c) in enumerate(cats)])
    assert play(omap, f"go to {said}") == [want]


@pytest.mark.parametrize("reply, want", [
    ("no, the next one", ["h3"]), ("the next one along", ["h3"]), ("one further right", ["h3"]),
    ("no, one to the right", ["h3"]), ("the one to its right", ["h3"]), ("the one after that", ["h3"]),
    ("the one before", ["h1"]), ("the previous one", ["h1"]),
])
def test_moving_along_the_row_from_the_one_found(reply, want):
    omap = room(*[(f"h{k}", "shelf", (x, 5, 0.9), (1.5, 0.5, 1.8)) for k, x in enumerate([-3, -1, 1, 3], start=1)])
    assert play(omap, "go to the shelf", "the second from the left", reply) == want


@pytest.mark.parametrize("text, want", [
    ("the stool between the red and the black one", ["s2", "s3"]),
    ("the stool in between the red and the black stool", ["s2", "s3"]),
])
def test_between_the_red_and_the_black_one(lab5, text, want):
    assert play(lab5, text) == want


@pytest.mark.parametrize("turns, want", [
    (("bring me two cups", "the ones on the white bench"), None),
    (("bring me 2 cups", "the one on the counter or the one on the bench"), ["mug1", "mug2"]),
])
def test_as_many_as_asked_for_need_no_question(lab5, turns, want):
    s = DialogueSession(lab5)
    for t in turns:
        res = s.turn(t)
    if want is None:  # one cup is on the white bench: the robot says which and keeps asking nothing odd
        assert res.candidates == ["mug2"]
    else:
        assert sorted(res.candidates) == want and res.question is None and "the 2 you asked for" in res.reply


@pytest.mark.parametrize("text, want", [
    ("the stool closet to the fridge", ["s1"]), ("the stool nex to the red one", ["s2"]),
    ("the stools infront of the white bench", ["s3", "s4"]), ("the fume hood behing the grey bench", ["hood1"]),
    ("the cup neer the oven", ["mug1"]), ("go to the closet to the left of the fridge", None),
])
def test_slips_in_relation_words(lab5, text, want):
    res = DialogueSession(lab5).turn(text)
    if want is None:  # 'the closet' is a thing, not a slip (there is none in this lab)
        assert "closet" in res.reply
    else:
        assert sorted(res.candidates) == want


def test_metal_finishes_and_tables_by_their_use():
    m = room(("l1", "lamp", (1, 3, 0.8), (0.3, 0.3, 1.6), {"color": "yellow"}),
             ("l2", "lamp", (-1, 3, 0.8), (0.3, 0.3, 1.6), {"color": "black"}),
             ("t1", "table", (0, 6, 0.4), (1.5, 0.8, 0.75)),
             ("s1", "sofa", (3, 6, 0.4), (2, 0.9, 0.8)))
    assert play(m, "the brass lamp") == ["l1"]
    assert play(m, "go to the reading table") == ["t1"]


@pytest.fixture(scope="module")
def boards():
    # four boards along the far wall; the robot at x=1 looks north, so b2 is straight ahead
    return room(*[(f"b{i}", "whiteboard", (x, 5, 1.2), (1.2, 0.05, 1)) for i, x in
                  ((1, -4.5), (2, 1.0), (3, 3.0), (4, -0.8))], pose=(1.0, 0.0, NORTH))


@pytest.mark.parametrize("text, want", [
    ("the whiteboard straight ahead", ["b2"]),
    ("go to the one dead ahead of you", ["b2"]),
    ("the board to the right of the one straight ahead of you", ["b3"]),
])
def test_straight_ahead_is_least_off_the_heading(boards, text, want):
    assert play(boards, text) == want


@pytest.mark.parametrize("reply", ["No, chair 12 actually.", "no, chair12", "sorry, I meant chair 12"])
def test_an_id_correction_names_the_one_meant(reply):
    m = room(*[(f"chair{i}", "chair", (i * 0.8, 3, 0.45), CHAIR) for i in range(1, 14)])
    assert play(m, "go to chair11", reply) == ["chair12"]


@pytest.fixture(scope="module")
def two_tables():
    # a table left and one right of the robot, a red chair at each, a green chair at the right one
    return room(("t1", "table", (-2, 4, 0.37), (1.6, 0.9, 0.75)),
                ("t2", "table", (2, 4, 0.37), (1.6, 0.9, 0.75)),
                ("c1", "chair", (-2, 3.2, 0.45), CHAIR, {"color": "red"}),
                ("c2", "chair", (2, 3.2, 0.45), CHAIR, {"color": "red"}),
                ("c3", "chair", (2, 4.8, 0.45), CHAIR, {"color": "green"}))


@pytest.mark.parametrize("reply", ["The one at the right-hand table.", "the one at the righthand table",
                                   "one by the right hand table please"])
def test_a_hand_side_names_the_anchor_not_the_target(two_tables, reply):
    assert play(two_tables, "go to the red chair", reply) == ["c2"]


def test_a_thing_lying_on_a_corner_of_the_top():
    m = room(("t1", "table", (0, 4, 0.37), (2.4, 1.0, 0.75)),
             ("k1", "book", (0.1, 3.9, 0.77), (0.22, 0.16, 0.04)),
             ("k2", "book", (1.0, 4.35, 0.77), (0.22, 0.16, 0.04)),
             ("k3", "book", (-0.6, 4.1, 0.77), (0.22, 0.16, 0.04)))
    assert play(m, "the book at the corner of the table") == ["k2"]


@pytest.mark.parametrize("text", ["I'm standing right next to you. Go to the armchair nearest to me.",
                                  "I am standing next to you. The armchair closest to me please."])
def test_the_speaker_saying_they_stand_by_the_robot_describes_no_object(text):
    # none is near the robot: read as "near you", the first sentence would leave no armchair
    m = room(("a1", "armchair", (-4, 4, 0.4), (0.8, 0.8, 0.9)), ("a2", "armchair", (3, 3, 0.4), (0.8, 0.8, 0.9)),
             ("a3", "armchair", (6, 8, 0.4), (0.8, 0.8, 0.9)))
    assert play(m, text) == ["a2"]


@pytest.fixture(scope="module")
def shelves():
    # three shelves against the north wall facing the robot (yaw -90 degrees: their fronts face south)
    return room(*[(f"s{i}", "bookshelf", (x, 6, 1), (1.0, 0.4, 2), {"yaw": -NORTH}) for i, x in ((1, -3), (2, 0), (3, 3))],
                ("st1", "stool", (0, 5.2, 0.3), (0.4, 0.4, 0.6), {"color": "red"}),
                ("st2", "stool", (3, 5.2, 0.3), (0.4, 0.4, 0.6), {"color": "blue"}))


@pytest.mark.parametrize("text, want", [
    ("go to the bookshelf that has the red stool in front of it", ["s2"]),
    ("the shelf which has a blue stool in front of it", ["s3"]),
    ("the bookshelf that has no stool in front of it", ["s1"]),
])
def test_a_thing_said_to_be_in_front_of_it(shelves, text, want):
    assert play(shelves, text) == want


@pytest.fixture(scope="module")
def sofa_room():
    # a sofa to the north; two chairs south of it turned north, one near, one far and a little off
    return room(("so1", "sofa", (0, 6, 0.4), (2.0, 0.9, 0.8)),
                ("c1", "chair", (0.1, 4.0, 0.45), CHAIR, {"front": NORTH}),
                ("c2", "chair", (1.0, 2.0, 0.45), CHAIR, {"front": NORTH}),
                ("c3", "chair", (-3, 2.0, 0.45), CHAIR, {"front": 0.0}))


@pytest.mark.parametrize("text, want", [
    ("go to the chair that faces the sofa", ["c1"]),
    ("the chair that's facing the sofa", ["c1"]),
    ("the chairs facing the sofa", ["c1", "c2"]),
])
def test_the_one_facing_it_is_also_near_it(sofa_room, text, want):
    assert play(sofa_room, text) == want


@pytest.mark.parametrize("text, want", [
    ("go to the red chair at the left table, no wait, at the right table", ["c2"]),
    ("the green chair by the left table, sorry, by the right table", ["c3"]),
    ("the red chair at the left table, no wait, the green one", ["c3"]),
])
def test_a_self_correction_of_the_place_keeps_the_colour(two_tables, text, want):
    assert play(two_tables, text) == want


def _long_table(pose):
    # a 2.4 m table along x; three side chairs on its north side, one on its south side, a head chair at each end
    return room(("t1", "table", (0, 4, 0.37), (2.4, 1.0, 0.75)),
                *[(f"n{i}", "chair", (x, 4.85, 0.45), CHAIR) for i, x in ((1, -0.8), (2, 0.0), (3, 0.8))],
                ("s1", "chair", (0, 3.15, 0.45), CHAIR),
                ("h1", "chair", (-1.6, 4, 0.45), CHAIR), ("h2", "chair", (1.6, 4, 0.45), CHAIR), pose=pose)


def test_side_chairs_not_the_head_chair():
    # seen across the table from its right end: the far side is the north side; h1 is farther but at the head
    assert play(_long_table((2.0, 0.0, NORTH)), "the chairs on the far side of the table") == ["n1", "n2", "n3"]
    # seen along the table from its west end: the left side is the north side; h1 is left of the centre, at the head
    assert play(_long_table((-5.0, 3.0, 0.0)), "one of the chairs along the left side of the table") == ["n1", "n2", "n3"]


@pytest.fixture(scope="module")
def desks_both_sides():
    # two desks on the robot's left (one behind-left), two on its right; a chair and a mug at each
    desks = {"d1": (-3, 2), "d2": (-3, -1.5), "d3": (3, 2), "d4": (3, 4.5)}
    objs = []
    for k, (x, y) in enumerate(desks.values(), 1):
        objs += [(f"d{k}", "desk", (x, y, 0.37), (1.4, 0.8, 0.75)),
                 (f"c{k}", "chair", (x + (0.7 if x < 0 else -0.7), y, 0.45), CHAIR),
                 (f"m{k}", "mug", (x, y, 0.8), (0.08, 0.08, 0.1))]
    return room(*objs)


def test_the_speakers_side_places_a_group_of_anchors(desks_both_sides):
    assert play(desks_both_sides, "go to a chair at the desks on your left") == ["c1", "c2"]
    assert play(desks_both_sides, "the desks on your left") == ["d1", "d2"]
    assert play(desks_both_sides, "fetch me the mug", "not one of the ones on the desks to your left") == ["m3", "m4"]


def test_by_a_small_thing_the_one_it_leans_on():
    # a backpack against one chair's back, another chair 0.4 m off: the backpack is that first chair's
    m = room(("bp1", "backpack", (0, 4.0, 0.22), (0.22, 0.32, 0.45), {"color": "green"}),
             ("c1", "chair", (0, 4.45, 0.45), CHAIR), ("c2", "chair", (0, 3.2, 0.45), CHAIR),
             ("c3", "chair", (3, 4, 0.45), CHAIR))
    assert play(m, "go to the chair beside the green backpack") == ["c1"]
    assert play(m, "the chairs near the backpack") == ["c1", "c2"]


@pytest.mark.parametrize("reply, want", [("No, the one to its left.", ["b4"]), ("no, the one on its right", ["b3"])])
def test_its_side_in_a_reply_is_the_one_found_before(boards, reply, want):
    assert play(boards, "whiteboard", "the one straight ahead", reply) == want


def test_in_front_of_you_is_ahead_of_the_heading():
    # one plant far ahead, one a little way behind the robot
    m = room(("p1", "potted plant", (2, 7, 0.5), (0.5, 0.5, 1.0)), ("p2", "potted plant", (-1, -2, 0.5), (0.5, 0.5, 1.0)))
    assert play(m, "the plant", "the one in front of you, not the one behind") == ["p1"]
    assert play(m, "the plant behind you") == ["p2"]
