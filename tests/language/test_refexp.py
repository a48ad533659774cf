"""Referring-expression parsing: structure of the tree, synonyms, multi-word categories."""

from ambinav.language.refexp import parse
from ambinav.language.vocab import Vocabulary

VOC = Vocabulary(categories=["chair", "office chair", "table", "laptop", "trash can", "door", "window",
                             "tv", "monitor", "sofa"], ids={"chair7": "chair7"})


def test_recursive_relation():
    np_ = parse("the chair next to the table with the laptop on it", VOC).np
    rel = np_.constraints[0]
    assert rel.value == "near" and rel.anchors[0].categories == ["table"]
    inner = rel.anchors[0].constraints[0]
    assert inner.value == "supports" and inner.anchors[0].categories == ["laptop"]


def test_between_and_synonyms():
    np_ = parse("the seat between the bin and the door", VOC).np
    assert np_.categories == ["chair", "office chair"]
    c = np_.constraints[0]
    assert c.value == "between" and [a.categories for a in c.anchors] == [["trash can"], ["door"]]
    assert parse("the screen", VOC).np.categories == ["tv", "monitor"]
    assert parse("the desk", VOC).np.categories == ["table"]
    assert parse("the desk", Vocabulary(categories=["table"], desk_is_table=False)).np.missing == "desk"


def test_ordinals_and_positions():
    c = parse("the second from the left", VOC).np.constraints[0]
    assert (c.kind, c.value, c.order) == ("ord", 2, "left")
    c = parse("the third chair from the door", VOC).np.constraints[0]
    assert c.value == 3 and c.anchors[0].categories == ["door"]
    c = parse("the last one", VOC).np.constraints[0]
    assert (c.value, c.order) == (-1, "listing")
    assert parse("the one in the middle", VOC).np.constraints[0].value == "middle"


def test_negation_corrections_and_ids():
    c = parse("not the one by the window", VOC).np.constraints[0]
    assert c.negated and c.value == "near"
    assert parse("no, the other one", VOC).correction == "other"
    q = parse("not that one, the red one", VOC)
    assert q.correction == "not_that" and q.np.constraints[0].value == "red"
    assert parse("go to chair 7", VOC).np.ids == ["chair7"]
    assert parse("go to chair 9", VOC).np.bad_ids == ["chair9"]


def test_unknown_words_lower_confidence_but_parse():
    q = parse("the flurbish chair by the zorp window", VOC)
    assert q.np.categories and q.unknown == ["flurbish", "zorp"] and q.confidence < 1


def test_can_you_is_a_request_not_a_trash_can():
    np_ = parse("can you go to one of the chairs", VOC).np
    assert np_.categories == ["chair", "office chair"]


def test_an_anchor_one_is_of_the_targets_kind():
    c = parse("the chair between the red one and the blue one", VOC).np.constraints[0]
    assert [a.categories for a in c.anchors] == [["chair", "office chair"]] * 2


def test_just_left_of_adds_the_nearest():
    kinds = [(c.kind, c.value) for c in parse("the sofa just to the left of the tv", VOC).np.constraints]
    assert kinds == [("rel", "left_of"), ("super", ("distance", -1))]


def test_comparatives_and_far_left():
    c = parse("the one nearer the window", VOC).np.constraints[0]
    assert c.value == ("distance", -1) and c.anchors[0].categories == ["window"]
    assert parse("the chair on the far left", VOC).np.constraints[0].value == "left"


def test_shades_are_one_colour_word():
    toks = [(t.kind, t.text, t.value) for t in VOC.tokenize("the light blue chair")]
    assert toks[1] == ("color", "light blue", "blue")


def test_reduced_relative_clause_turns_the_relation_round():
    np_ = parse("the table the red laptop is on", VOC).np
    c = np_.constraints[0]
    assert np_.categories == ["table"] and not [k for k in np_.constraints if k.kind == "color"]
    assert c.value == "supports" and c.anchors[0].categories == ["laptop"]
    assert c.anchors[0].constraints[0].value == "red"
