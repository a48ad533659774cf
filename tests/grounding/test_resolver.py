"""The map resolver on a hand-laid meeting room: bad input, questions that parse back, ids."""

import json
from pathlib import Path

import numpy as np
import pytest

from ambinav.dialogue.session import DialogueSession
from ambinav.grounding.evaluate import Evaluator
from ambinav.grounding.index import MapIndex
from ambinav.grounding.refgen import clarifying_question
from ambinav.language.refexp import parse
from ambinav.language.vocab import Vocabulary
from ambinav.mapping.objectmap import ObjectMap

CORPUS = Path(__file__).parent / "corpus"


@pytest.fixture(scope="module")
def room():
    return ObjectMap.load(CORPUS / "meeting-room-1.json")


@pytest.mark.parametrize("text, says", [
    ("", "did not hear"), ("   \t ", "did not hear"), ("x" * 10_000, "too long"),
    ("Пожалуйста, иди к стулу", "only understand English"), ("😀🙂🚀", "emoji"),
    ("Go to the piano", "There is no piano here; I can see chairs"),
    ("the chair next to the piano", "no piano"), ("Go to chair77", "no object chair77"),
    ("blorp frobnicate", "did not understand"),
])
def test_bad_turns_keep_the_dialogue(room, text, says):
    s = DialogueSession(room)
    s.turn("Go to the red chair.")
    before = s.candidates
    res = s.turn(text)
    assert says in res.reply
    assert s.candidates == before
    assert s.turn("the one closest to you").candidates == ["c5"]  # nothing else lost


def test_turn_that_leaves_nothing_keeps_the_set_and_says_so(room):
    s = DialogueSession(room)
    s.turn("Go to the high chair")
    res = s.turn("the blue one")
    assert res.candidates == ["c8", "c9"] and "kept" in res.reply


def test_map_with_no_objects():
    res = DialogueSession(ObjectMap()).turn("Go to the chair")
    assert res.candidates == [] and "no objects" in res.reply


def test_reply_in_the_papers_format_with_views(room):
    d = room.to_dict()
    d["objects"][0]["views"] = [{"sweep": "p1", "view": 2, "bbox": [0, 0, 10, 10]},
                                {"sweep": "p1", "view": 3, "bbox": [5, 0, 15, 10]}]
    omap = ObjectMap.from_dict(json.loads(json.dumps(d)))
    res = DialogueSession(omap).turn("Go to the table with the laptop on it")
    assert res.candidates == ["table1"]
    assert "The table is labeled as table1 in the third and fourth images." in res.reply


def test_every_offered_choice_parses_back_to_its_candidates(room):
    ix, voc = MapIndex.build(room, room.viewpoint()), Vocabulary.from_map(room)
    for cats in (["chair"], ["chair", "laptop"], ["table", "coffee table"]):
        S = ix.where(cats)
        question, choices = clarifying_question(Evaluator(ix), S, voc)
        assert question.startswith(("Do you mean", "There are"))
        for ch in choices:
            got = Evaluator(ix).select(parse(ch["label"], voc).np, S)
            assert sorted(ix.ids[i] for i in got) == sorted(ch.get("ids") or [ch["id"]])


def test_few_candidates_get_one_description_each(room):
    s = DialogueSession(room)
    res = s.turn("Go to the chair in front of the whiteboard")
    assert res.question.startswith("Do you mean") and res.question.count(",") >= 1
    assert {c["id"] for c in res.choices} == {"c1", "c2", "c3"}


def test_vectorised_over_500_objects():
    rng = np.random.default_rng(0)
    objs = [{"id": f"o{i}", "category": ["chair", "table", "cup"][i % 3],
             "center": [float(rng.uniform(0, 40)), float(rng.uniform(0, 30)), 0.4],
             "size": [0.5, 0.5, 0.8]} for i in range(500)]
    omap = ObjectMap.from_dict({"objects": objs, "snapshot_points": [{"id": "p", "pose": [20, 0, 1.57]}]})
    s = DialogueSession(omap)
    assert len(s.turn("Go to the chair").candidates) == 167
    res = s.turn("the one closest to the table nearest to you")
    assert len(res.candidates) >= 1


def test_cached_gaps_match_the_direct_computation(room):
    ix = MapIndex.build(room, room.viewpoint())
    P, A = np.arange(ix.n), np.arange(0, ix.n, 2)
    direct = ix.gap(P, A)
    assert np.array_equal(ix.warm().gap(P, A), direct) and ix._gap_all is not None
    chairs = ix.where(["chair"])
    assert list(chairs) == [i for i, c in enumerate(ix.cat) if c == "chair"]
    assert ix.where(["chair", "piano"]).tolist() == chairs.tolist() and len(ix.where(["piano"])) == 0


@pytest.mark.parametrize("text, want", [("go to the chiar by the windw", "'chiar' as 'chair'"),
                                        ("teh red chair on the rigth pls", "'rigth' as 'right'")])
def test_slips_are_read_as_the_word_meant_and_said(room, text, want):
    res = DialogueSession(room).turn(text)
    assert want in res.reply and res.candidates and not res.not_understood
    assert set(res.candidates) <= {o.id for o in room.objects if o.category == "chair"}


def test_unknown_words_are_not_forced_into_known_ones(room):
    res = DialogueSession(room).turn("go to the red chair and frobnicate")
    assert res.not_understood == ["frobnicate"]


def test_by_is_relative_when_nothing_is_right_by_it():
    omap = ObjectMap.from_dict({"objects": [
        {"id": "w1", "category": "window", "center": [0.0, 3.0, 1.2], "size": [0.1, 1.2, 1.2]},
        {"id": "w2", "category": "window", "center": [6.0, 3.0, 1.2], "size": [0.1, 1.2, 1.2]},
        {"id": "s1", "category": "sofa", "center": [4.4, 3.0, 0.4], "size": [0.9, 2.0, 0.8]}]})
    s = DialogueSession(omap)
    assert s.turn("Go to the window").candidates == ["w1", "w2"]
    assert s.turn("the one by the sofa").candidates == ["w2"]  # 1.1 m away, the other 4 m
    s = DialogueSession(omap)
    s.turn("Go to the window")
    assert s.turn("not the one by the sofa").candidates == ["w1"]


def test_an_unreadable_time_is_said_and_a_spoken_label_is_an_id(room):
    res = DialogueSession(room).turn("at 25 pm go to the red chair")
    assert "could not read the time 'at 25 pm'" in res.reply and res.mission.time is None
    assert DialogueSession(room).turn("go to chair 5 at 3 pm").candidates == ["c5"]  # c5 is the only chair ...5


def test_rows_without_a_front_count_from_the_viewer():
    tables = [{"id": f"t{r}{c}", "category": "table", "center": [2.0 * c, 2.0 + 2.0 * r, 0.375],
               "size": [1.0, 1.0, 0.75]} for r in range(3) for c in range(3)]
    omap = ObjectMap.from_dict({"objects": tables, "snapshot_points": [{"id": "p1", "pose": [2.0, 0.0, 1.5708]}]})
    assert DialogueSession(omap).turn("the table in the back row on the left").candidates == ["t20"]
    assert DialogueSession(omap).turn("the middle table in the front row").candidates == ["t01"]
    flat = ObjectMap.from_dict({"objects": tables[:3]})
    res = DialogueSession(flat).turn("the table in the front row")
    assert len(res.candidates) == 3 and "viewpoint" in res.reply
