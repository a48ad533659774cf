"""The paper's sentence format, JSON answers, and everything a model can get wrong."""

import pytest

from ambinav.vlm.parse import AnswerError, parse_answer

SHOWN = [{"chair1", "chair2", "table1"}, {"chair1"}, {"chair3"}, set(), {"door1"}, {"chair4"}]
KNOWN = {"chair1", "chair2", "chair3", "chair4", "table1", "door1"}


def parse(text, **kw):
    return parse_answer(text, SHOWN, KNOWN, **kw)


@pytest.mark.parametrize("text, ids", [
    ("The chair is labeled as chair3 in the third image.", ["chair3"]),
    ("The chair is labeled as chair1 in the first image. The chair is labeled as chair4 in the sixth image.",
     ["chair1", "chair4"]),
    ("The black chair is labelled as 'chair1' in the 2nd image.", ["chair1"]),
    ("Sure! The chair is labeled as **chair2** in the first image.", ["chair2"]),
    ("the chair is labeled as CHAIR4 in the 6th image", ["chair4"]),
    ("The chair is labeled as chair4 in the last image.", ["chair4"]),
    ("The chair is labeled as chair1 in the first image. The chair is labeled as chair1 in the second image.",
     ["chair1"]),
    ('{"objects": [{"object": "chair", "id": "chair3", "image": 3}]}', ["chair3"]),
    ('```json\n[{"id": "chair1", "image": 1}, {"id": "chair4", "image": "sixth"}]\n```', ["chair1", "chair4"]),
    ('{"id": "door1", "image": 5}', ["door1"]),
    ('{"candidates": ["chair2", "chair3"]}', ["chair2", "chair3"]),
])
def test_good_answers(text, ids):
    assert parse(text).ids == ids


def test_picks_keep_object_and_image():
    a = parse("The chair is labeled as chair4 in the sixth image.")
    assert a.picks == [("chair", "chair4", 6)]


BAD = [
    ("", "empty"),
    ("   ", "empty"),
    ("I think it is the one on the left.", "no sentence"),
    ("The chair is labeled as chair9 in the first image.", "no object 'chair9'"),
    ("The chair is labeled as chair3 in the first image.", "not marked in the first image"),
    ("The chair is labeled as chair1 in the ninth image.", "no ninth image"),
    ("The chair is labeled as chair1 or chair2 in the first image.", "several IDs"),
    ("The chair is labeled as chair1, chair2 in the first image.", "several IDs"),
    ("The chair is labeled as chair1 in the somewhere image.", "which image"),
    ('{"objects": [{"id": "chair1", "image": 1}', "invalid or cut off"),
    ('{"objects": [{"image": 1}]}', "needs an \"id\""),
    ('{"objects": [{"id": ["chair1", "chair2"], "image": 1}]}', "several IDs"),
    ('{"id": "chair77", "image": 1}', "no object 'chair77'"),
    ('{"id": "chair3", "image": 1}', "not marked in the first image"),
    ("I'm sorry, but I can't help with identifying objects in these images.", "declined"),
    ("The chair is labeled as <object's ID> in the first image.", "not an ID"),
    ("The chair is labeled as chair4 in the 0th image.", "no 0th image"),
    ('"just a string"', "no sentence"),
]


@pytest.mark.parametrize("text, why", BAD)
def test_bad_answers_say_why(text, why):
    with pytest.raises(AnswerError, match=why):
        parse(text)


def test_refusal_field_truncation_and_allowed_set():
    with pytest.raises(AnswerError, match="declined"):
        parse(None, refusal="I can't assist with that.")
    with pytest.raises(AnswerError, match="cut off"):
        parse("The chair is labeled as chair1 in the fir", truncated=True)
    with pytest.raises(AnswerError, match="not one of the objects still in question"):
        parse("The chair is labeled as chair2 in the first image.", allowed={"chair1", "chair4"})
    with pytest.raises(AnswerError, match="exactly one"):
        parse("The chair is labeled as chair1 in the first image. The chair is labeled as chair2 in the "
              "first image.", expect_one=True)
