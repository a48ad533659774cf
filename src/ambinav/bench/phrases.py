"""The dataset generator's own phrase bank: how a person says each constraint, turn by turn.

    rng = random.Random(3)
    first_turn(rng, noun_phrase(rng, Constraint("closest", anchor="door-1"), "chair", "the door"))
    # -> "Help me find the chair nearest to the door."

Written for the benchmark alone (the resolver's tests use their own hand-written corpus), so
neither side is tuned to the other. ``{cat}`` is the category word, ``{anchor}`` the anchor's
noun phrase, ``{color}`` a colour word, ``{nth}`` an ordinal.
"""

from __future__ import annotations

import random
import re

from ambinav.bench.relations import Constraint

ORDINALS = ["first", "second", "third", "fourth", "fifth", "sixth"]

# Noun phrases naming the target: "the chair closest to the whiteboard".
NOUN_PHRASES: dict[str, list[str]] = {
    "category": ["the {cat}", "a {cat}"],
    "color": ["the {color} {cat}"],
    "tall": ["a high {cat}", "a tall {cat}"],
    "big": ["a big {cat}", "a large {cat}"],
    "small": ["a small {cat}", "a little {cat}"],
    "shape": ["the {shape} {cat}"],
    "near_any": ["the {cat} next to a {group}", "the {cat} by a {group}", "the {cat} beside a {group}"],
    "closest_any": ["the {cat} closest to a {group}", "the {cat} nearest to a {group}"],
    "near": ["the {cat} next to {anchor}", "the {cat} beside {anchor}", "the {cat} by {anchor}"],
    "left_of": ["the {cat} to the left of {anchor}", "the {cat} left of {anchor}",
                "the {cat} on the left of {anchor}"],
    "right_of": ["the {cat} to the right of {anchor}", "the {cat} right of {anchor}",
                 "the {cat} on the right side of {anchor}"],
    "on": ["the {cat} on {anchor}", "the {cat} on top of {anchor}"],
    "closest": ["the {cat} closest to {anchor}", "the {cat} nearest to {anchor}",
                "the {cat} nearest {anchor}"],
    "farthest": ["the {cat} farthest from {anchor}", "the {cat} furthest from {anchor}",
                 "the {cat} farthest away from {anchor}"],
    "nth_left_1": ["the leftmost {cat}", "the {cat} furthest to the left", "the first {cat} from the left"],
    "nth_right_1": ["the rightmost {cat}", "the {cat} furthest to the right", "the first {cat} from the right"],
    "nth_left": ["the {nth} {cat} from the left", "the {nth} {cat} counting from the left"],
    "nth_right": ["the {nth} {cat} from the right", "the {nth} {cat} counting from the right"],
}

# Predicates said of the target: "It is also ___."
PREDICATES: dict[str, list[str]] = {
    "color": ["{color}", "a {color} one"],
    "tall": ["a high one", "one of the tall ones", "taller than the others"],
    "big": ["a big one", "one of the larger ones"],
    "small": ["a small one", "one of the smaller ones"],
    "shape": ["a {shape} one", "{shape}"],
    "near_any": ["next to a {group}", "beside a {group}", "standing by a {group}"],
    "closest_any": ["the closest to a {group}", "the one nearest to a {group}"],
    "near": ["next to {anchor}", "beside {anchor}", "standing by {anchor}"],
    "left_of": ["to the left of {anchor}", "left of {anchor}", "on the left side of {anchor}"],
    "right_of": ["to the right of {anchor}", "right of {anchor}", "on the right side of {anchor}"],
    "on": ["on {anchor}", "on top of {anchor}"],
    "closest": ["the closest to {anchor}", "the one nearest to {anchor}", "the closest one to {anchor}"],
    "farthest": ["the farthest from {anchor}", "the one furthest from {anchor}"],
    "nth_left_1": ["the leftmost one", "the one furthest to the left"],
    "nth_right_1": ["the rightmost one", "the one furthest to the right"],
    "nth_left": ["the {nth} one from the left"],
    "nth_right": ["the {nth} one from the right"],
}

FIRST_TURNS = ["Please go to {np}.", "Go to {np}.", "Help me find {np}.", "Can you go to {np}?",
               "Take me to {np}.", "Navigate to {np}.", "Could you move to {np}, please?",
               "I'd like you to go to {np}.", "Head over to {np}."]
# Type A: the target is fixed; each turn adds a fact about it.
LATER_TURNS_A = ["It also needs to be {pred}.", "It is also {pred}.", "That {cat} is also {pred}.",
                 "Also, it's {pred}.", "And it is {pred}.", "The {cat} I mean is {pred} as well."]
LAST_TURN_A = ["Finally, the {cat} should be {pred}.", "Last hint: it is {pred}."]
# Type B: the speaker narrows a set down.
LATER_TURNS_B_NP = ["Hmm, I mean {np}.", "I mean {np}.", "Sorry, {np}.", "Actually, {np}.",
                    "No, {np}."]
LATER_TURNS_B_PRED = ["I think the {cat} I need is {pred}.",
                      "It should be {pred}.", "The {cat} I want is {pred}."]


def category_word(category: str) -> str:
    return "TV" if category == "tv" else category


def _fill(template: str, c: Constraint | None, word: str, anchor: str | None) -> str:
    nth = ORDINALS[int(c.value) - 1] if c is not None and c.kind.startswith("nth") else ""
    color = str(c.value) if c is not None and c.kind == "color" else ""
    shape = SHAPES.get(str(c.value), "") if c is not None and c.kind == "shape" else ""
    group = category_word(str(c.value)) if c is not None and c.kind.endswith("_any") else ""
    return template.format(cat=word, anchor=anchor or "", color=color, nth=nth, shape=shape, group=group)


def _key(c: Constraint | None) -> str:
    if c is None:
        return "category"
    if c.kind.startswith("nth") and int(c.value) == 1:
        return f"{c.kind}_1"
    return c.kind


ADJECTIVES = {"tall": ["high", "tall"], "big": ["big", "large"], "small": ["small"]}
SHAPES = {"round": "round", "square": "square", "rect": "rectangular"}


def noun_phrase(rng: random.Random, c: Constraint | None, cat: str, anchor: str | None = None,
                adjective: Constraint | None = None, many: bool = False) -> str:
    """"the chair closest to the whiteboard"; ``c`` None names the bare category.

    ``adjective`` (a colour or size constraint) goes before the noun: "the red chair closest to ...".
    ``many``: the phrase covers several objects, so a filter is said with "a" ("a red chair"),
    else with "the".
    """
    word = category_word(cat)
    if adjective is not None:
        if adjective.kind == "color":
            adj = str(adjective.value)
        elif adjective.kind == "shape":
            adj = SHAPES[str(adjective.value)]
        else:
            adj = rng.choice(ADJECTIVES[adjective.kind])
        word = f"{adj} {word}"
    text = _fill(rng.choice(NOUN_PHRASES[_key(c)]), c, word, anchor)
    if c is not None and not c.superlative:
        if many and text.startswith("the "):
            text = "a " + text[4:]
        elif not many and text.startswith("a "):
            text = "the " + text[2:]
    return text


def predicate(rng: random.Random, c: Constraint, cat: str, anchor: str | None = None) -> str:
    """"to the left of the door"."""
    return _fill(rng.choice(PREDICATES[_key(c)]), c, category_word(cat), anchor)


def first_turn(rng: random.Random, np_text: str) -> str:
    return _articles(rng.choice(FIRST_TURNS).format(np=np_text))


def _articles(s: str) -> str:
    """'a orange chair' -> 'an orange chair' (by the next word's first letter; the bank has no
    'a university' or 'an hour')."""
    return re.sub(r"\b([Aa]) (?=[aeiouAEIOU])", r"\1n ", s)


def later_turn_a(rng: random.Random, pred: str, cat: str, last: bool = False) -> str:
    bank = LATER_TURNS_A + (LAST_TURN_A if last else [])
    return _cap(_articles(rng.choice(bank).format(pred=pred, cat=category_word(cat))))


def later_turn_b(rng: random.Random, c: Constraint, cat: str, anchor: str | None, many: bool = False) -> str:
    if rng.random() < 0.5:
        return _cap(_articles(rng.choice(LATER_TURNS_B_NP).format(np=noun_phrase(rng, c, cat, anchor, many=many))))
    return _cap(_articles(rng.choice(LATER_TURNS_B_PRED).format(pred=predicate(rng, c, cat, anchor),
                                                                cat=category_word(cat))))


def _cap(s: str) -> str:
    return s[:1].upper() + s[1:]
