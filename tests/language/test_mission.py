"""Mission parsing: the four components of the first turn."""

import datetime as dt

import pytest

from ambinav.language.lexicon import plural, singular
from ambinav.language.mission import parse_mission, time_spans

NOW = dt.datetime(2026, 12, 12, 10, 0)


@pytest.mark.parametrize("text, action, category, time, destination", [
    ("At 3 pm, take the cup on the table to the kitchen", "take", "cup", "2026-12-12T15:00", "kitchen"),
    ("Please go to the chair", "go_to", "chair", None, None),
    ("I want to drink coffee, please get me a cup", "bring", "cup", None, "me"),
    ("Go to the shade to close them", "close", "blind", None, None),
    ("in ten minutes go to the sofa", "go_to", "sofa", "2026-12-12T10:10", None),
    ("tomorrow morning, clean the table", "clean", "table", "2026-12-13T09:00", None),
    ("Find the seat by the window", "find", "chair", None, None),
    ("Switch off the screen at noon", "turn_off", "tv", "2026-12-12T12:00", None),
    ("turn the lamp on", "turn_on", "lamp", None, None),
    ("check the bin in half an hour", "check", "trash can", "2026-12-12T10:30", None),
    ("open the window", "open", "window", None, None),
    ("Take me to the couch", "go_to", "sofa", None, None),
])
def test_parse_mission(text, action, category, time, destination):
    m = parse_mission(text, now=NOW)
    assert (m.action, m.category, m.time, m.destination) == (action, category, time, destination)


def test_quantity_and_position():
    m = parse_mission("bring me two cups from the table", now=NOW)
    assert m.quantity == 2 and m.category == "cup"
    assert parse_mission("take the cup on the table to the kitchen").position == "on the table"


def test_no_time_is_now():
    assert parse_mission("go to the door at the end of the corridor").time is None


@pytest.mark.parametrize("word, sg", [("chairs", "chair"), ("shelves", "shelf"), ("benches", "bench"),
                                      ("glass", "glass"), ("boxes", "box"), ("sofas", "sofa")])
def test_singular(word, sg):
    assert singular(word) == sg


def test_plural():
    assert plural("trash can") == "trash cans" and plural("bench") == "benches"


@pytest.mark.parametrize("text, spans", [
    ("At 3 pm, take the cup on the table to the kitchen", ["At 3 pm"]),
    ("bring me two cups tomorrow at 9", ["tomorrow at 9"]),
    ("go to the second chair from the left", ["second"]),  # a cue word, but no time: parsed to nothing
    ("go to the door at the end of the corridor", []),
])
def test_time_spans_are_what_the_date_parser_reads(text, spans):
    assert time_spans(text) == spans


def test_second_is_not_a_time():
    assert parse_mission("go to the second chair from the left", now=NOW).time is None
    assert parse_mission("on Monday at 10 am check the tv", now=NOW).time == "2026-12-14T10:00"


def test_the_request_clause_names_the_object():
    m = parse_mission("I'm thirsty for some water, please bring me the bottle", now=NOW)
    assert (m.action, m.category) == ("bring", "bottle")
    assert parse_mission("Go to the chair, the one by the window", now=NOW).category == "chair"


@pytest.mark.parametrize("text, time", [
    ("go to chair 5 at 3 pm", "2026-12-12T15:00"),  # the 5 is a label, not May
    ("tomorrow at 99 go to the chair", None), ("in 99999999999 hours go to the sofa", None),
    ("at 25 pm go to the chair", None), ("on monday tuesday at 5 pm clean the table", "2026-12-15T17:00"),
])
def test_odd_times_never_crash(text, time):
    assert parse_mission(text, now=NOW).time == time


@pytest.mark.parametrize("text, action, category, destination", [
    ("Take the red cup to the teacher's desk.", "take", "cup", "teacher's desk"),
    ("bring the laptop over to the sofa please", "bring", "laptop", "sofa"),
    ("put the mug on the shelf", "take", "cup", "shelf"),
    ("move the chair next to the window", "take", "chair", "window"),
    ("put the cup that is on the desk in the kitchen", "take", "cup", "kitchen"),
    ("take the cup closest to the door", "take", "cup", None),  # 'to' of a relation
    ("take the chair to the left of the sofa", "take", "chair", None),
    ("carry the bin into the kitchen and come back", "take", "trash can", "kitchen"),
])
def test_where_a_carried_thing_goes(text, action, category, destination):
    m = parse_mission(text, now=NOW)
    assert (m.action, m.category, m.destination) == (action, category, destination)
