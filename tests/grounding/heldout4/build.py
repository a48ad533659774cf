"""Writes the fourth held-out corpus: the five maps and every dialogue with its expected sets by geometry.

    .venv/bin/python tests/grounding/heldout4/build.py      # rewrite maps/*.json and corpus.jsonl

Each turn is written as people speak and paired with a geometric reading of it over the map (geo4.py),
never with a resolver's answer. A reading whose margin is thin raises, so the utterance is rephrased
or dropped. Turns are cumulative: each expression receives the set the previous turn left (``p``).
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from geo4 import Geo  # noqa: E402
from rooms4 import ROOMS  # noqa: E402

from ambinav.mapping.objectmap import ObjectMap  # noqa: E402

TABLES = ("table", "desk", "side table", "coffee table", "dining table", "kitchen island", "tv stand")
SEATS = ("chair", "armchair", "office chair", "sofa", "bar stool", "stool")


def _d(did, room, typ, tags, *turns):
    return {"id": did, "room": room, "type": typ, "tags": tags, "turns": turns}


# --- the library reading room: robot by the south wall looking north ------------------------------
LIBRARY = [
    _d("lib01", "library", "B", ["colour", "near", "polite"],
       ("Hello! Could you go over to the red chair, please?", lambda g, p: g.color(g.cat("chair"), "red")),
       ("The one at the right-hand table.", lambda g, p: g.near(p, "table2"))),
    _d("lib02", "library", "B", ["mission", "on", "side", "colour"],
       ("Can you bring me a book from the reading table on the left?",
        lambda g, p: g.on(g.cat("book"), "table1")),
       ("the blue one", lambda g, p: g.color(p, "blue"))),
    _d("lib03", "library", "B", ["colour", "near", "far side"],
       ("go to a green chair", lambda g, p: g.color(g.cat("chair"), "green")),
       ("one at the table on the right", lambda g, p: g.near(p, "table2")),
       ("the one on the far side of that table", lambda g, p: g.beyond(p, "table2"))),
    _d("lib04", "library", "B", ["multi-word", "closest"],
       ("Could you head over to the armchair?", lambda g, p: g.cat("armchair")),
       ("The one closest to the floor lamp.", lambda g, p: g.closest(p, "floorlamp1"))),
    _d("lib05", "library", "A", ["end of"],
       ("Please go to the chair at the head of the left table.", lambda g, p: g.at_end(g.cat("chair"), "table1"))),
    _d("lib06", "library", "B", ["category family", "colour"],
       ("Go to the lamp, please.", lambda g, p: g.cat("desk lamp", "floor lamp")),
       ("The brass one.", lambda g, p: g.color(p, "brass"))),
    _d("lib07", "library", "A", ["mission", "on", "multi-word"],
       ("Take the mug on the little side table back to the librarian's desk.",
        lambda g, p: g.on(g.cat("mug"), "sidetable1"))),
    _d("lib08", "library", "A", ["under", "indirect"],
       ("There's a backpack under one of the tables, could you go to it?",
        lambda g, p: g.under(g.cat("backpack"), "table1") | g.under(g.cat("backpack"), "table2"))),
    _d("lib09", "library", "B", ["ordinal", "viewer left"],
       ("Please go to the bookshelf.", lambda g, p: g.cat("bookshelf")),
       ("The second one from the left.", lambda g, p: g.from_left(p, 1))),
    _d("lib10", "library", "A", ["in front", "relative clause"],
       ("Go to the bookshelf that has the red stool in front of it.",
        lambda g, p: g.closest(g.cat("bookshelf"), "stool1"))),
    _d("lib11", "library", "B", ["height"],
       ("I'd like you to go to a bookshelf.", lambda g, p: g.cat("bookshelf")),
       ("Um, the short one.", lambda g, p: g.tallest(p, lowest=True))),
    _d("lib12", "library", "A", ["between", "synonym"],
       ("Go to the little table between the two armchairs.",
        lambda g, p: g.between(g.cat(*TABLES), "armchair1", "armchair2"))),
    _d("lib13", "library", "B", ["negation", "far side"],
       ("Go to one of the green chairs at the right-hand table.",
        lambda g, p: g.near(g.color(g.cat("chair"), "green"), "table2")),
       ("Not the one on the far side.", lambda g, p: p - g.beyond(p, "table2"))),
    _d("lib14", "library", "A", ["above"],
       ("Go and have a look at the painting above the sofa.", lambda g, p: g.above(g.cat("painting"), "sofa1"))),
    _d("lib15", "library", "B", ["id", "correction"],
       ("Go to chair10.", lambda g, p: {"chair10"}),
       ("Sorry, I meant chair 7.", lambda g, p: {"chair7"})),
    _d("lib16", "library", "A", ["self-correction", "colour", "near"],
       ("Go to the red chair at the left table, no wait, at the right table.",
        lambda g, p: g.near(g.color(g.cat("chair"), "red"), "table2"))),
    _d("lib17", "library", "B", ["plural", "far side", "middle"],
       ("Go to the chairs on the far side of the left table.",
        lambda g, p: g.beyond(g.near(g.cat("chair"), "table1") - g.at_end(g.cat("chair"), "table1"), "table1")),
       ("The one in the middle.", lambda g, p: g.middle(p))),
    _d("lib18", "library", "A", ["corner", "viewer right"],
       ("Could you go to the plant in the corner on the right?", lambda g, p: g.side(g.cat("potted plant"), False))),
    _d("lib19", "library", "B", ["height", "superlative", "polite"],
       ("Would you mind going to the potted plant?", lambda g, p: g.cat("potted plant")),
       ("the taller of the two", lambda g, p: g.tallest(p))),
    _d("lib20", "library", "B", ["colour", "terse"],
       ("backpack", lambda g, p: g.cat("backpack")),
       ("red", lambda g, p: g.color(p, "red"))),
    _d("lib21", "library", "B", ["plural", "next to"],
       ("Go to the chairs on the far side of the left table.",
        lambda g, p: g.beyond(g.near(g.cat("chair"), "table1") - g.at_end(g.cat("chair"), "table1"), "table1")),
       ("The one right next to the red chair.", lambda g, p: g.closest(p, "chair3"))),
    _d("lib22", "library", "A", ["mission", "time", "near"],
       ("At 5 pm, check the window by the armchairs.", lambda g, p: g.near(g.cat("window"), "armchair1"))),
    _d("lib23", "library", "A", ["synonym", "near"],
       ("Go to the bin next to the door.", lambda g, p: g.near(g.cat("trash can"), "door1", 1.0))),
    _d("lib24", "library", "B", ["ordinal", "from anchor"],
       ("Go to one of the chairs at the right-hand table.", lambda g, p: g.near(g.cat("chair"), "table2")),
       ("The third one from the door.", lambda g, p: g.closest(p, "door1", n=2))),
    _d("lib25", "library", "A", ["viewer left", "next to"],
       ("Go to the green chair just to the left of the red one at the far side of the left table.",
        lambda g, p: g.side_of(g.color(g.cat("chair"), "green"), "chair3", left=True, reach=1.0))),
    _d("lib26", "library", "A", ["facing", "multi-word"],
       ("Go to the chair that faces the monitor.", lambda g, p: g.facing(g.cat("chair", "office chair"), "monitor1"))),
    _d("lib27", "library", "B", ["ordinal", "last", "viewer right"],
       ("Go stand by a bookshelf.", lambda g, p: g.cat("bookshelf")),
       ("The last one on the right.", lambda g, p: g.from_left(p, right=True))),
    _d("lib29", "library", "A", ["in front", "synonym", "possessive"],
       ("Please go to the seat in front of the monitor on the librarian's desk.",
        lambda g, p: g.in_front(g.cat(*SEATS), "monitor1"))),
    _d("lib30", "library", "A", ["corner", "on", "indirect"],
       ("There's a book at the corner of the right-hand table, go to it.",
        lambda g, p: g.at_corner(g.on(g.cat("book"), "table2"), "table2"))),
    _d("lib31", "library", "A", ["near"],
       ("Go to the backpack near the armchairs.", lambda g, p: g.near(g.cat("backpack"), "armchair1"))),
    _d("lib32", "library", "B", ["ordinal", "first", "viewer left", "terse"],
       ("bookshelf please", lambda g, p: g.cat("bookshelf")),
       ("The first one on the left.", lambda g, p: g.from_left(p))),
    _d("lib28", "library", "A", ["above", "rambling"],
       ("So the clock is running slow again, the one above the door, can you go over there and check it?",
        lambda g, p: g.above(g.cat("clock"), "door1"))),
]

# --- a home: kitchen on the robot's left, living room on its right ---------------------------------
HOME = [
    _d("home01", "home", "B", ["near", "colour"],
       ("Please go to one of the chairs at the dining table.", lambda g, p: g.near(g.cat("chair"), "table1")),
       ("The white one.", lambda g, p: g.color(p, "white"))),
    _d("home02", "home", "A", ["end of", "multi-word"],
       ("Go to the chair at the head of the dining table.", lambda g, p: g.at_end(g.cat("chair"), "table1"))),
    _d("home03", "home", "A", ["height", "attribute"],
       ("Can you go to the tall chair with the high back?", lambda g, p: g.tallest(g.cat("chair")))),
    _d("home04", "home", "B", ["multi-word", "colour", "closest to you"],
       ("Go to the bar stool.", lambda g, p: g.cat("bar stool")),
       ("A black one.", lambda g, p: g.color(p, "black")),
       ("The one nearer to you.", lambda g, p: g.closest_to_robot(p))),
    _d("home05", "home", "B", ["mission", "on", "negation"],
       ("Bring me a mug from the dining table.", lambda g, p: g.on(g.cat("mug"), "table1")),
       ("The white one, not the red.", lambda g, p: g.color(p, "white"))),
    _d("home06", "home", "A", ["mission", "on", "multi-word"],
       ("Take the mug on the coffee table to the kitchen.", lambda g, p: g.on(g.cat("mug"), "coffeetable1"))),
    _d("home07", "home", "B", ["farthest from you"],
       ("Drive over to the armchair, would you?", lambda g, p: g.cat("armchair")),
       ("The one further from you.", lambda g, p: g.closest_to_robot(p, reverse=True))),
    _d("home08", "home", "B", ["mission", "on", "colour"],
       ("Could you fetch a cushion from the sofa?", lambda g, p: g.on(g.cat("cushion"), "sofa1")),
       ("The yellow one.", lambda g, p: g.color(p, "yellow"))),
    _d("home09", "home", "B", ["colour", "on"],
       ("Go to the yellow cushion.", lambda g, p: g.color(g.cat("cushion"), "yellow")),
       ("The one on the armchair.", lambda g, p: g.on(p, "armchair1") | g.on(p, "armchair2"))),
    _d("home10", "home", "A", ["next to", "multi-word"],
       ("Go to the floor lamp next to the sofa.", lambda g, p: g.near(g.cat("floor lamp"), "sofa1"))),
    _d("home11", "home", "A", ["closest"],
       ("Go to the plant closest to the door.", lambda g, p: g.closest(g.cat("potted plant"), "door1"))),
    _d("home12", "home", "A", ["between", "category family"],
       ("Go to the table between the sofa and the TV.", lambda g, p: g.between(g.cat(*TABLES), "sofa1", "tv1"))),
    _d("home13", "home", "A", ["mission", "time", "check"],
       ("In ten minutes, go check the stove.", lambda g, p: g.cat("stove"))),
    _d("home14", "home", "A", ["mission", "time", "clean", "multi-word"],
       ("Tomorrow morning please wipe the dining table.", lambda g, p: g.cat("dining table"))),
    _d("home15", "home", "B", ["mission", "turn off", "closest"],
       ("Please turn off the floor lamp.", lambda g, p: g.cat("floor lamp")),
       ("The one in the corner by the window.", lambda g, p: g.closest(p, "window1"))),
    _d("home16", "home", "B", ["mission", "close", "viewer right"],
       ("Close the window.", lambda g, p: g.cat("window")),
       ("The one on the right.", lambda g, p: g.from_left(p, right=True))),
    _d("home17", "home", "A", ["next to", "colour anchor"],
       ("Go to the chair right next to the white one.",
        lambda g, p: g.closest(g.not_color(g.cat("chair"), "white"), "chair3"))),
    _d("home18", "home", "A", ["under"],
       ("Go to the basket under the dining table.", lambda g, p: g.under(g.cat("basket"), "table1"))),
    _d("home19", "home", "B", ["mission", "on", "correction"],
       ("Bring the mug from the dining table.", lambda g, p: g.on(g.cat("mug"), "table1")),
       ("The red one.", lambda g, p: g.color(p, "red")),
       ("No sorry, the other one.", lambda g, p: g.on(g.cat("mug"), "table1") - p)),
    _d("home20", "home", "B", ["height", "superlative"],
       ("Go over to the plant.", lambda g, p: g.cat("potted plant")),
       ("The small one.", lambda g, p: g.tallest(p, lowest=True))),
    _d("home21", "home", "A", ["synonym"],
       ("Go to the shelf.", lambda g, p: g.cat("bookshelf"))),
    _d("home22", "home", "A", ["facing", "colour anchor"],
       ("Go to the armchair facing the blue one.", lambda g, p: g.facing(g.cat("armchair"), "armchair2", reach=5.0))),
    _d("home23", "home", "A", ["id"],
       ("go to stool3", lambda g, p: {"stool3"})),
    _d("home24", "home", "A", ["behind", "synonym"],
       ("Go to the painting behind the couch.", lambda g, p: g.in_front(g.cat("painting"), "sofa1", behind=True))),
    _d("home25", "home", "A", ["mission", "on", "indirect"],
       ("Hey, can you get me the remote? It's on the coffee table.",
        lambda g, p: g.on(g.cat("remote"), "coffeetable1"))),
    _d("home26", "home", "B", ["mission", "on", "correction"],
       ("Fetch a mug from the dining table.", lambda g, p: g.on(g.cat("mug"), "table1")),
       ("the white one", lambda g, p: g.color(p, "white")),
       ("Not that one, the red one.", lambda g, p: g.color(g.on(g.cat("mug"), "table1"), "red"))),
    _d("home27", "home", "B", ["ordinal", "from anchor", "multi-word", "spelling"],
       ("Go to a barstool.", lambda g, p: g.cat("bar stool")),
       ("The third one from the fridge.", lambda g, p: g.closest(p, "fridge1", n=2))),
    _d("home28", "home", "A", ["right of"],
       ("Go to the plant to the right of the door.",
        lambda g, p: g.side_of(g.cat("potted plant"), "door1", left=False))),
    _d("home29", "home", "A", ["in front", "category family"],
       ("Go to the table in front of the sofa.", lambda g, p: g.in_front(g.cat(*TABLES), "sofa1"))),
    _d("home30", "home", "A", ["below", "multi-word"],
       ("Go to the TV stand below the TV.", lambda g, p: g.below(g.cat("tv stand"), "tv1"))),
    _d("home31", "home", "A", ["supporting", "relative clause"],
       ("Go to the table the blue vase is standing on.", lambda g, p: g.supporting(g.cat(*TABLES), "vase1"))),
    _d("home33", "home", "A", ["multi-word", "corner", "indirect"],
       ("Could you check on the dog bed in the corner?", lambda g, p: g.cat("dog bed"))),
    _d("home34", "home", "B", ["category family", "colour", "mission", "turn off"],
       ("Switch off the lamp, please.", lambda g, p: g.cat("floor lamp")),
       ("The white one.", lambda g, p: g.color(p, "white"))),
    _d("home35", "home", "A", ["rambling", "mission", "on"],
       ("I'm so thirsty... could you grab me the red kettle from the counter?",
        lambda g, p: g.on(g.color(g.cat("kettle"), "red"), "counter1"))),
    _d("home36", "home", "A", ["closest to me"],
       ("I'm standing right next to you. Go to the armchair nearest to me.",
        lambda g, p: g.closest_to_robot(g.cat("armchair")))),
    _d("home37", "home", "B", ["facing", "colour anchor", "terse"],
       ("Armchair, please.", lambda g, p: g.cat("armchair")),
       ("The one that's turned towards the red one.", lambda g, p: g.facing(p, "armchair1", reach=5.0))),
    _d("home32", "home", "A", ["mission", "time"],
       ("At half past four, bring the kettle to the dining table.", lambda g, p: g.cat("kettle"))),
]

# --- office seed 21: a desk pod on the robot's right, another on its left ----------------------------
OFFICE = [
    _d("off01", "office21", "B", ["colour", "viewer left", "terse"],
       ("Navy chair, please.", lambda g, p: g.color(g.cat("chair"), "navy")),
       ("The one on your left.", lambda g, p: g.side(p, True))),
    _d("off02", "office21", "B", ["colour", "viewer right", "spelling"],
       ("Go to the grey chair please.", lambda g, p: g.color(g.cat("chair"), "gray")),
       ("It's the one on the right.", lambda g, p: g.side(p, False))),
    _d("off03", "office21", "B", ["colour", "closest"],
       ("I'd like you to go to one of the white chairs.", lambda g, p: g.color(g.cat("chair"), "white")),
       ("The one by the green backpack.", lambda g, p: g.closest(p, "backpack1"))),
    _d("off04", "office21", "A", ["viewer left", "colour"],
       ("Go to a chair at the desks on your left.", lambda g, p: g.side(g.cat("chair"), True)),
       ("The purple one.", lambda g, p: g.color(p, "purple"))),
    _d("off05", "office21", "B", ["colour", "on", "viewer right"],
       ("Find the laptop for me.", lambda g, p: g.cat("laptop")),
       ("The gray one.", lambda g, p: g.color(p, "gray")),
       ("On the desk to your right.", lambda g, p: g.side(p, False))),
    _d("off06", "office21", "A", ["mission", "colour", "polite"],
       ("When you get a chance, could you take the yellow mug to the kitchen? Thanks.", lambda g, p: g.color(g.cat("mug"), "yellow"))),
    _d("off07", "office21", "B", ["mission", "indirect", "on", "relative clause"],
       ("I'd like a white cup, could you bring one?", lambda g, p: g.color(g.cat("cup"), "white")),
       ("The one closest to you.", lambda g, p: g.closest_to_robot(p))),
    _d("off08", "office21", "B", ["straight ahead", "correction", "left of", "terse"],
       ("Whiteboard.", lambda g, p: g.cat("whiteboard")),
       ("The one straight ahead.", lambda g, p: g.ahead(p)),
       ("No, the one to its left.", lambda g, p: g.side_of(g.cat("whiteboard"), "whiteboard2", left=True))),
    _d("off09", "office21", "B", ["colour", "closest"],
       ("Go over to the window.", lambda g, p: g.cat("window")),
       ("A black one.", lambda g, p: g.color(p, "black")),
       ("The one closer to the door.", lambda g, p: g.closest(p, "door1"))),
    _d("off10", "office21", "B", ["on", "viewer right"],
       ("Go to the plant on the desk.",
        lambda g, p: set().union(*(g.on(g.cat("potted plant"), t) for t in g.cat("table")))),
       ("The one on your right.", lambda g, p: g.side(p, False))),
    _d("off11", "office21", "A", ["corner", "closest"],
       ("Go to the big plant in the corner by the whiteboard.",
        lambda g, p: g.closest(g.cat("potted plant") - set().union(*(g.on(g.cat("potted plant"), t)
                                                                     for t in g.cat("table"))), "whiteboard3"))),
    _d("off12", "office21", "A", ["synonym"],
       ("Please go to the bin.", lambda g, p: g.cat("trash can"))),
    _d("off13", "office21", "B", ["on top of"],
       ("Find the book.", lambda g, p: g.cat("book")),
       ("The one on top of the cabinet.", lambda g, p: g.on(p, "cabinet1"))),
    _d("off14", "office21", "B", ["id", "correction"],
       ("Go to chair11.", lambda g, p: {"chair11"}),
       ("No, chair 12 actually.", lambda g, p: {"chair12"})),
    _d("off15", "office21", "B", ["negation", "viewer left", "colour", "mission"],
       ("Fetch me the mug.", lambda g, p: g.cat("mug")),
       ("Not one of the ones on the desks to your left.", lambda g, p: p - g.side(p, True)),
       ("The blue one.", lambda g, p: g.color(p, "blue"))),
    _d("off16", "office21", "A", ["colour"],
       ("Go to the white keyboard.", lambda g, p: g.color(g.cat("keyboard"), "white"))),
    _d("off17", "office21", "B", ["viewer right", "synonym"],
       ("Go to the screen.", lambda g, p: g.cat("monitor")),
       ("The one on the right.", lambda g, p: g.side(p, False))),
    _d("off18", "office21", "A", ["supporting", "relative clause"],
       ("Go to the desk with the red book on it.",
        lambda g, p: g.supporting(g.cat("table"), *g.color(g.cat("book"), "red")))),
    _d("off19", "office21", "A", ["closest to you"],
       ("Go to the backpack nearest to you.", lambda g, p: g.closest_to_robot(g.cat("backpack")))),
    _d("off20", "office21", "B", ["size", "on", "straight ahead"],
       ("Go to the plant.", lambda g, p: g.cat("potted plant")),
       ("One of the big ones on the floor.",
        lambda g, p: p - set().union(*(g.on(p, t) for t in g.cat("table", "cabinet")))),
       ("The one in front of you, not the one behind.", lambda g, p: g.ahead(p))),
    _d("off23", "office21", "B", ["viewer right", "colour", "closest to you"],
       ("Go to one of the chairs on your right.", lambda g, p: g.side(g.cat("chair"), False)),
       ("the navy one", lambda g, p: g.color(p, "navy")),
       ("the one closer to you", lambda g, p: g.closest_to_robot(p))),
    _d("off21", "office21", "A", ["typo", "colour"],
       ("go to teh purpel chiar pls", lambda g, p: g.color(g.cat("chair"), "purple"))),
    _d("off24", "office21", "A", ["right of", "straight ahead"],
       ("Go to the whiteboard to the right of the one straight ahead of you.",
        lambda g, p: g.side_of(g.cat("whiteboard"), *g.ahead(g.cat("whiteboard")), left=False, reach=3.0))),
    _d("off22", "office21", "B", ["plural", "middle"],
       ("Go to one of the whiteboards on the wall in front of you.",
        lambda g, p: {i for i in g.cat("whiteboard") if abs(g.bearing(i)) < 45}),
       ("The middle one.", lambda g, p: g.middle(p))),
]

# --- meeting room seed 13: the long table ahead, a sofa corner on the left ---------------------------
MEETING = [
    _d("mtg01", "meeting13", "A", ["end of"],
       ("Go to the chair at the head of the table.", lambda g, p: g.at_end(g.cat("chair"), "table1"))),
    _d("mtg02", "meeting13", "B", ["right side of", "colour"],
       ("Go to a chair on the right side of the table.",
        lambda g, p: g.side_of(g.near(g.cat("chair"), "table1") - g.at_end(g.cat("chair"), "table1"),
                               "table1", left=False)),
       ("The teal one.", lambda g, p: g.color(p, "teal"))),
    _d("mtg03", "meeting13", "A", ["between", "id"],
       ("Go to the chair between chair1 and chair3.", lambda g, p: g.between(g.cat("chair"), "chair1", "chair3"))),
    _d("mtg04", "meeting13", "A", ["closest"],
       ("Go to the chair closest to the window.", lambda g, p: g.closest(g.cat("chair"), "window1"))),
    _d("mtg05", "meeting13", "B", ["on", "colour", "multi-word"],
       ("Could you go to the mug?", lambda g, p: g.cat("mug")),
       ("It's on the coffee table.", lambda g, p: g.on(p, "coffeetable1")),
       ("The green one.", lambda g, p: g.color(p, "green"))),
    _d("mtg06", "meeting13", "A", ["on", "colour", "size"],
       ("Could you go to the yellow mug on the big table?",
        lambda g, p: g.on(g.color(g.cat("mug"), "yellow"), "table1"))),
    _d("mtg07", "meeting13", "B", ["height", "superlative"],
       ("Head to the plant, please.", lambda g, p: g.cat("potted plant")),
       ("The taller one.", lambda g, p: g.tallest(p))),
    _d("mtg08", "meeting13", "A", ["synonym"],
       ("Go to the garbage can.", lambda g, p: g.cat("trash can"))),
    _d("mtg09", "meeting13", "A", ["closest to you"],
       ("Go to the chair closest to us.", lambda g, p: g.closest_to_robot(g.cat("chair")))),
    _d("mtg10", "meeting13", "A", ["farthest from you"],
       ("Go to the chair that is farthest away from you.",
        lambda g, p: g.closest_to_robot(g.cat("chair"), reverse=True))),
    _d("mtg11", "meeting13", "A", ["mission", "rambling"],
       ("Right, so the meeting's over, take the laptop over to the sofa, will you.", lambda g, p: g.cat("laptop"))),
    _d("mtg12", "meeting13", "A", ["colour"],
       ("Move to the white chair.", lambda g, p: g.color(g.cat("chair"), "white"))),
    _d("mtg13", "meeting13", "B", ["self-correction", "colour"],
       ("Go to the purple chair... no wait, the orange one.", lambda g, p: g.color(g.cat("chair"), "orange"))),
    _d("mtg14", "meeting13", "A", ["next to", "closest"],
       ("Go to the plant next to the cabinet.", lambda g, p: g.closest(g.cat("potted plant"), "cabinet1"))),
    _d("mtg15", "meeting13", "A", ["superlative", "size"],
       ("Go to the biggest table in the room.", lambda g, p: g.biggest(g.cat(*TABLES)))),
    _d("mtg16", "meeting13", "A", ["height", "near"],
       ("Go to the low table by the sofa.", lambda g, p: g.near(g.cat(*TABLES), "sofa1"))),
    _d("mtg17", "meeting13", "A", ["mission", "colour"],
       ("Take the red umbrella to the door, please.", lambda g, p: g.color(g.cat("umbrella"), "red"))),
    _d("mtg18", "meeting13", "B", ["colour", "on", "terse"],
       ("mug", lambda g, p: g.cat("mug")),
       ("the black one on the big table", lambda g, p: g.on(g.color(p, "black"), "table1"))),
    _d("mtg21", "meeting13", "A", ["facing"],
       ("Go to the chair that's facing the sofa.", lambda g, p: g.facing(g.cat("chair"), "sofa1"))),
    _d("mtg22", "meeting13", "A", ["end of"],
       ("Go to the chair at the end of the table.", lambda g, p: g.at_end(g.cat("chair"), "table1"))),
    _d("mtg19", "meeting13", "B", ["left side of", "colour", "plural"],
       ("Go to one of the chairs along the left side of the table.",
        lambda g, p: g.side_of(g.near(g.cat("chair"), "table1") - g.at_end(g.cat("chair"), "table1"),
                               "table1", left=True)),
       ("The orange one.", lambda g, p: g.color(p, "orange"))),
]

# --- classroom seed 17: rows of desks ahead, windows behind on the left ------------------------------
CLASSROOM = [
    _d("cls01", "classroom17", "B", ["colour", "farthest from you", "synonym"],
       ("Go to the blue seat.", lambda g, p: g.color(g.cat("chair"), "blue")),
       ("The one further away.", lambda g, p: g.closest_to_robot(p, reverse=True))),
    _d("cls02", "classroom17", "A", ["colour", "spelling"],
       ("Please go to the grey chair.", lambda g, p: g.color(g.cat("chair"), "gray"))),
    _d("cls03", "classroom17", "A", ["behind", "possessive"],
       ("Go to the chair behind the teacher's desk.", lambda g, p: g.beyond(g.near(g.cat("chair"), "desk1"), "desk1"))),
    _d("cls04", "classroom17", "A", ["mission", "on", "colour", "possessive"],
       ("Take the light blue bottle on the teacher's desk to the cabinet.",
        lambda g, p: g.on(g.color(g.cat("bottle"), "light blue"), "desk1"))),
    _d("cls05", "classroom17", "B", ["colour", "closest to you"],
       ("Go over to the backpack, please.", lambda g, p: g.cat("backpack")),
       ("The orange one.", lambda g, p: g.color(p, "orange")),
       ("The one nearest you.", lambda g, p: g.closest_to_robot(p))),
    _d("cls06", "classroom17", "B", ["colour", "farthest"],
       ("Go to a gray backpack.", lambda g, p: g.color(g.cat("backpack"), "gray")),
       ("The one farthest from the door.", lambda g, p: g.farthest(p, "door1"))),
    _d("cls07", "classroom17", "B", ["closest", "plural anchor", "mission", "close"],
       ("Can you close the window?", lambda g, p: g.cat("window")),
       ("The one nearest the whiteboards.", lambda g, p: g.closest(p, "whiteboard1") & g.closest(p, "whiteboard2"))),
    _d("cls08", "classroom17", "B", ["colour", "closest to you", "mission"],
       ("Get me the book.", lambda g, p: g.cat("book")),
       ("A red one.", lambda g, p: g.color(p, "red")),
       ("The closest one to you.", lambda g, p: g.closest_to_robot(p))),
    _d("cls09", "classroom17", "B", ["colour", "mission", "indirect"],
       ("I want to drink some water, please get me a cup.", lambda g, p: g.cat("cup")),
       ("The black one.", lambda g, p: g.color(p, "black"))),
    _d("cls10", "classroom17", "B", ["viewer left", "mission", "clean"],
       ("Please clean the whiteboard.", lambda g, p: g.cat("whiteboard")),
       ("The one on the left.", lambda g, p: g.from_left(p))),
    _d("cls11", "classroom17", "A", ["relative clause", "next to"],
       ("Go to the chair with the red backpack next to it.",
        lambda g, p: g.closest(g.cat("chair"), *g.color(g.cat("backpack"), "red")))),
    _d("cls12", "classroom17", "A", ["next to"],
       ("Go to the chair beside the green backpack.",
        lambda g, p: g.closest(g.cat("chair"), *g.color(g.cat("backpack"), "green")))),
    _d("cls13", "classroom17", "B", ["between", "id", "colour"],
       ("Go to the backpack between chair33 and chair34.",
        lambda g, p: g.between(g.cat("backpack"), "chair33", "chair34", lateral=0.4, clear=0.8)),
       ("The red one.", lambda g, p: g.color(p, "red"))),
    _d("cls14", "classroom17", "B", ["colour", "mission"],
       ("Bring me the bottle.", lambda g, p: g.cat("bottle")),
       ("The red one.", lambda g, p: g.color(p, "red"))),
    _d("cls15", "classroom17", "A", ["corner", "multi-word"],
       ("Go to the trash can in the corner.", lambda g, p: g.cat("trash can"))),
    _d("cls16", "classroom17", "A", ["mission", "open"],
       ("Robot, please go and open the cabinet.", lambda g, p: g.cat("cabinet"))),
    _d("cls17", "classroom17", "A", ["colour"],
       ("Drive to the black chair.", lambda g, p: g.color(g.cat("chair"), "black"))),
    _d("cls18", "classroom17", "A", ["rambling", "colour", "filler"],
       ("okay so um, there's this cup, the blue one, on one of the tables... can you go there?",
        lambda g, p: g.color(g.cat("cup"), "blue"))),
    _d("cls20", "classroom17", "B", ["negation", "colour", "near"],
       ("Go to a chair that isn't white.", lambda g, p: g.not_color(g.cat("chair"), "white")),
       ("Not the blue ones either.", lambda g, p: g.not_color(p, "blue")),
       ("The one by the teacher's desk.", lambda g, p: g.near(p, "desk1"))),
    _d("cls19", "classroom17", "A", ["supporting", "relative clause"],
       ("Go to the table with the black cup on it.",
        lambda g, p: g.supporting(g.cat("table"), *g.color(g.cat("cup"), "black")))),
]

DIALOGUES = LIBRARY + HOME + OFFICE + MEETING + CLASSROOM


def natural_key(s: str):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", s)]


def write_maps() -> None:
    for name, make in ROOMS.items():
        ObjectMap.from_dict(make(), name).save(HERE / "maps" / f"{name}.json")


def build() -> list[dict]:
    """Every dialogue with its expected set per turn, read from the maps on disk."""
    geos = {name: Geo(ObjectMap.load(HERE / "maps" / f"{name}.json")) for name in ROOMS}
    items = []
    for d in DIALOGUES:
        g = geos[d["room"]]
        p: set[str] | None = None
        turns = []
        for text, expr in d["turns"]:
            try:
                cur = set(expr(g, p))
            except Exception as e:
                raise RuntimeError(f"{d['id']} {text!r}: {e}") from e
            if not cur:
                raise RuntimeError(f"{d['id']} {text!r}: nothing left")
            turns.append({"text": text, "candidates": sorted(cur, key=natural_key)})
            p = cur
        if len(p) != 1:
            raise RuntimeError(f"{d['id']}: the last turn leaves {sorted(p)}")
        items.append({"id": d["id"], "map": f"maps/{d['room']}.json", "type": d["type"], "tags": d["tags"],
                      "viewpoint": g.vp.as_list(), "turns": turns, "target": next(iter(p))})
    return items


def main() -> int:
    write_maps()
    items = build()
    lines = [json.dumps(it, ensure_ascii=False) for it in items]
    (HERE / "corpus.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"{len(items)} dialogues, {sum(len(it['turns']) for it in items)} turns")
    return 0


if __name__ == "__main__":
    sys.exit(main())
