"""Colour, front and yaw as Level-1 writes them: used when present, nothing breaks when absent."""

import math

import pytest

from ambinav.dialogue.session import DialogueSession
from ambinav.dialogue.simuser import SimulatedUser
from ambinav.mapping.objectmap import ObjectMap


def _chair(oid, x, y, front=None, color="black", yaw=None):
    return {"id": oid, "category": "chair", "center": [x, y, 0.45], "size": [0.5, 0.5, 0.9],
            "front": front, "color": color, "yaw": yaw}


# A table along x with a chair at each end facing it, a window west and a door east; no viewer,
# so "left" and "right" mean nothing and only the fronts tell the two black chairs apart.
ROOM = {"objects": [
    {"id": "t1", "category": "table", "center": [3.0, 2.0, 0.375], "size": [1.6, 0.8, 0.75], "yaw": 0.0},
    _chair("a", 1.9, 2.0, front=math.pi), _chair("b", 4.1, 2.0, front=0.0),
    {"id": "w1", "category": "window", "center": [0.0, 2.0, 1.2], "size": [0.1, 1.5, 1.2]},
    {"id": "d1", "category": "door", "center": [6.0, 2.0, 1.0], "size": [0.1, 0.9, 2.0]}]}


def test_the_question_uses_which_way_they_face():
    omap = ObjectMap.from_dict(ROOM)
    s = DialogueSession(omap)
    res = s.turn("Go to the chair")
    assert res.candidates == ["a", "b"]
    assert "facing the window" in res.question and "facing the door" in res.question
    assert s.turn("the one facing the door").candidates == ["b"]


@pytest.mark.parametrize("target", ["a", "b"])
def test_the_simulated_user_answers_with_fronts(target):
    omap = ObjectMap.from_dict(ROOM)
    s = DialogueSession(omap, max_turns=3)
    res = s.turn("Go to the chair")
    res = s.turn(SimulatedUser(omap, target).answer(res))
    assert s.target == target


def test_facing_you_uses_the_fronts():
    d = {"objects": [_chair("a", 2.0, 3.0, front=-math.pi / 2), _chair("b", 3.0, 3.0, front=math.pi / 2)],
         "snapshot_points": [{"id": "p1", "pose": [2.5, 0.5, math.pi / 2]}]}
    omap = ObjectMap.from_dict(d)
    assert DialogueSession(omap).turn("the chair facing you").candidates == ["a"]
    assert DialogueSession(omap).turn("the chair facing away from you").candidates == ["b"]


def test_without_fronts_facing_is_reported_not_guessed():
    d = {"objects": [_chair("a", 2.0, 3.0), _chair("b", 3.0, 3.0)],
         "snapshot_points": [{"id": "p1", "pose": [2.5, 0.5, math.pi / 2]}]}
    res = DialogueSession(ObjectMap.from_dict(d)).turn("the chair facing you")
    assert res.candidates == ["a", "b"] and "which way" in res.reply


def test_a_colour_level1_never_says_takes_its_neighbours():
    d = {"objects": [_chair("a", 1, 1, color="black"), _chair("b", 2, 1, color="red"),
                     _chair("c", 3, 1, color=None), {"id": "s1", "category": "sofa", "center": [5, 5, 0.4],
                                                      "color": "blue"}]}
    res = DialogueSession(ObjectMap.from_dict(d)).turn("Go to the navy blue chair")
    assert res.candidates == ["a", "c"] and "nothing blue" in res.reply


def test_a_colour_the_map_knows_elsewhere_is_not_stretched():
    d = {"objects": [_chair("a", 1, 1, color="black"), _chair("b", 2, 1, color="red"),
                     _chair("c", 6, 6, color="blue"),
                     {"id": "t1", "category": "table", "center": [1.5, 1.7, 0.375], "size": [1.2, 0.6, 0.75]}]}
    s = DialogueSession(ObjectMap.from_dict(d))
    assert s.turn("Go to the chair by the table").candidates == ["a", "b"]
    res = s.turn("the blue one")  # there is a blue chair, just not at this table
    assert res.candidates == ["a", "b"] and "kept" in res.reply


@pytest.mark.parametrize("stored, said, want", [("Grey", "gray", ["a"]), ("light gray", "grey", ["a"]),
                                                ("navy blue", "blue", ["a"]), ("dark-green", "green", ["a"])])
def test_stored_colour_names_are_read_by_family(stored, said, want):
    d = {"objects": [_chair("a", 1, 1, color=stored), _chair("b", 2, 1, color="red")]}
    assert DialogueSession(ObjectMap.from_dict(d)).turn(f"the {said} chair").candidates == want


def test_box_yaw_turns_the_table_ends():
    # a table turned 90 degrees: its ends are north and south, not east and west
    d = {"objects": [{"id": "t1", "category": "table", "center": [3, 3, 0.375], "size": [2.0, 0.8, 0.75],
                      "yaw": math.pi / 2},
                     _chair("n", 3.0, 4.3), _chair("e", 3.7, 3.0)]}
    assert DialogueSession(ObjectMap.from_dict(d)).turn("the chair at the end of the table").candidates == ["n"]


def test_stored_shades_win_over_their_family():
    d = {"objects": [_chair("a", 1, 1, color="navy"), _chair("b", 2, 1, color="blue"),
                     _chair("c", 3, 1, color="silver"), _chair("e", 4, 1, color="gray")]}
    omap = ObjectMap.from_dict(d)
    assert DialogueSession(omap).turn("the navy chair").candidates == ["a"]
    assert DialogueSession(omap).turn("the gray chair").candidates == ["e"]
    assert DialogueSession(omap).turn("the grey or silver chair").candidates  # never empty-handed


def test_in_front_of_means_the_first_row():
    d = {"objects": [{"id": "m1", "category": "monitor", "center": [2, 0.3, 1.0], "size": [0.5, 0.1, 0.4],
                      "front": math.pi / 2, "yaw": 0.0},
                     _chair("near", 2.0, 1.0), _chair("far", 2.1, 2.6), _chair("side", 4.5, 1.0)]}
    assert DialogueSession(ObjectMap.from_dict(d)).turn("the chair in front of the monitor").candidates == ["near"]
