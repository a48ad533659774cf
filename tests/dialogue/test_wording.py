"""Counts said in the right number ('There is 1 more.', '1 candidate') and ids in natural order."""

import re

import numpy as np
import pytest
from typer.testing import CliRunner

from ambinav.cli import app
from ambinav.dialogue.base import Resolution
from ambinav.dialogue.session import DialogueSession
from ambinav.geometry.camera import Pose2D
from ambinav.language.lexicon import count, natural_sorted
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint

TEN = [f"chair{k}" for k in range(1, 11)]


@pytest.fixture(scope="module")
def ten_chairs():
    """chair1..chair10 in a row (chair5 red, the others black) and one table, seen from the south."""
    objs = [MapObject(f"chair{k}", "chair", np.array([0.8 * k, 2.0, 0.45]), np.array([0.5, 0.5, 0.9]),
                      color="red" if k == 5 else "black") for k in range(1, 11)]
    objs.append(MapObject("table1", "table", np.array([4.0, 4.0, 0.4]), np.array([1.2, 0.8, 0.75]), color="brown"))
    return ObjectMap(objs, [SnapshotPoint("p1", Pose2D(4.0, -2.0, np.pi / 2))])


def test_natural_order_and_counts():
    assert natural_sorted(["chair10", "chair2", "c10", "chair1", "c9", "table1"]) == \
        ["c9", "c10", "chair1", "chair2", "chair10", "table1"]
    assert Resolution(["chair10", "chair2", "chair1"], "x").candidates == ["chair1", "chair2", "chair10"]
    assert (count(1, "candidate"), count(0, "candidate"), count(2, "dialogue")) == \
        ("1 candidate", "0 candidates", "2 dialogues")


def test_replies_list_ids_in_natural_order(ten_chairs):
    r = DialogueSession(ten_chairs).turn("Please go to the chair.")
    assert r.candidates == TEN
    labelled = re.findall(r"labeled as (\w+)", r.reply)
    assert labelled == TEN[:8] and "There are 2 more." in r.reply
    assert r.choices[0]["ids"] == [c for c in TEN if c != "chair5"]


def test_one_more_is_singular(ten_chairs):
    r = DialogueSession(ten_chairs).turn("Go to the black chair.")
    assert r.candidates == [c for c in TEN if c != "chair5"]
    assert "There is 1 more." in r.reply and "are 1" not in r.reply


def test_one_turn_left_is_singular(ten_chairs):
    s = DialogueSession(ten_chairs, max_turns=1)
    s.turn("Go to the chair.")
    r = s.turn("the red one")
    assert r.failed and r.reply == "We have used the one turn; please start a new request."
    assert r.error == "more than 1 turn"


def test_chat_and_ground_counts(ten_chairs, tmp_path):
    path = tmp_path / "objects.json"
    ten_chairs.save(path)
    r = CliRunner().invoke(app, ["chat", "--map", str(path)], input="Go to the table.\nquit\n")
    assert r.exit_code == 0, r.output
    assert "11 objects in" in r.output and "1 candidate: table1" in r.output
    q = tmp_path / "q.jsonl"
    q.write_text('{"id": "a", "turns": ["Go to the table."]}\n')
    r = CliRunner().invoke(app, ["ground", "--map", str(path), "--queries", str(q), "--out", str(tmp_path / "r")])
    assert r.exit_code == 0, r.output
    assert "1 dialogue, 1 resolved to one object" in r.output
