"""The held-out dialogues and the geometry that fixes each turn's expected candidates.

    .venv/bin/python tests/grounding/heldout/dialogues.py          # rewrites corpus.jsonl
    .venv/bin/python tests/grounding/heldout/dialogues.py --show   # every turn with its set

Each dialogue is (map, type, turns); each turn is (what the person says, how to compute the
set a person would understand from it). The set function gets the room ``r`` (geometry.Room)
and ``s``, the expected set after the previous turn (empty before the first); ``r.prev`` is
the set before that, for corrections ("no, the other one"). Sets are computed here by
distances, bearings and heights, never by the resolver; a relation the map does not make
clear raises ``Unclear`` and the dialogue must be rewritten.

Written as different people would speak to a robot: terse, polite, with fillers and
typos, British and American spelling, indirect requests.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from geometry import Room

HERE = Path(__file__).parent

MR1, MR2, OFFICE, CLASS, CAFE, KITCHEN, LAB = (
    "meeting-room-1", "meeting-room-2", "office", "classroom", "cafeteria", "kitchen", "lab")

D = [
    # ---------------------------------------------------------------- meeting room 1
    (MR1, "B", [
        ("Please go to the chair.", lambda r, s: r.cat("chair")),
        ("The red one.", lambda r, s: r.color(s, "red")),
    ]),
    (MR1, "B", [
        ("uh, can you go to one of the wooden chairs", lambda r, s: r.color(r.cat("chair"), "wood")),
        ("the one on the right", lambda r, s: r.rightmost(s)),
    ]),
    (MR1, "A", [
        ("Go to the chair at the end of the table.", lambda r, s: r.at_end(r.cat("chair"), "table1")),
        ("The one closer to you.", lambda r, s: r.nearest_viewer(s)),
    ]),
    (MR1, "A", [
        ("I'd like the chair that faces the coffee table", lambda r, s: r.facing(r.cat("chair"), "coffeetable1")),
    ]),
    (MR1, "B", [
        ("go to the purple chair", lambda r, s: r.color(r.cat("chair"), "purple")),
        ("no sorry, the navy one", lambda r, s: r.color(r.cat("chair"), "navy")),
    ]),
    (MR1, "B", [
        ("Could you bring me a cup?", lambda r, s: r.cat("cup")),
        ("one that isn't yellow", lambda r, s: r.not_color(s, "yellow")),
        ("the one nearer to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (MR1, "A", [
        ("get me the yelow cup pls", lambda r, s: r.color(r.cat("cup"), "yellow")),
    ]),
    (MR1, "A", [
        ("Take me to the chair between the grey one and the navy one.",
         lambda r, s: r.between(r.cat("chair"), "chair2", "chair4")),
    ]),
    (MR1, "B", [
        ("Go to the potted plant.", lambda r, s: r.cat("potted plant")),
        ("The taller one, please.", lambda r, s: r.tallest(s)),
    ]),
    (MR1, "A", [
        ("could you fetch the plant that's on the coffee table", lambda r, s: r.on(r.cat("potted plant"), "coffeetable1")),
    ]),
    (MR1, "A", [
        ("Head over to the couch.", lambda r, s: r.cat("sofa")),
    ]),
    (MR1, "A", [
        ("I need the bottle on top of the cabinet", lambda r, s: r.on(r.cat("bottle"), "cabinet1")),
    ]),
    (MR1, "B", [
        ("go to chair7", lambda r, s: {"chair7"}),
    ]),
    (MR1, "B", [
        ("Please go to the chair.", lambda r, s: r.cat("chair")),
        ("Hmm, the white one at the end of the table.", lambda r, s: r.at_end(r.color(s, "white"), "table1")),
    ]),
    (MR1, "A", [
        ("take the rubbish bin out", lambda r, s: r.cat("trash can")),
    ]),
    # ---------------------------------------------------------------- meeting room 2
    (MR2, "B", [
        ("Go to the chair.", lambda r, s: r.cat("chair")),
        ("I mean a high chair.", lambda r, s: r.taller_than(s, 1.0)),
        ("the one closest to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (MR2, "A", [
        ("Please go to the black chair.", lambda r, s: r.color(r.cat("chair"), "black")),
    ]),
    (MR2, "B", [
        ("go to the table", lambda r, s: r.cat("table")),
        ("the tall one", lambda r, s: r.tallest(s)),
    ]),
    (MR2, "A", [
        ("Go to the table with the laptop on it.", lambda r, s: r.supports(r.cat("table"), "laptop1")),
    ]),
    (MR2, "B", [
        ("can u grab me a book", lambda r, s: r.cat("book")),
        ("the one on the left", lambda r, s: r.leftmost(s)),
    ]),
    (MR2, "A", [
        ("Bring me the bottle on the table nearest the door.",
         lambda r, s: r.on(r.cat("bottle"), next(iter(r.nearest(r.cat("table"), "door1"))))),
    ]),
    (MR2, "B", [
        ("I'd like to sit down, take me to a chair", lambda r, s: r.cat("chair")),
        ("erm, the black one", lambda r, s: r.color(s, "black")),
    ]),
    (MR2, "A", [
        ("the yellow umbrella please", lambda r, s: r.cat("umbrella")),
    ]),
    (MR2, "B", [
        ("Go to the bottle.", lambda r, s: r.cat("bottle")),
        ("The green one.", lambda r, s: r.color(s, "green")),
    ]),
    (MR2, "A", [
        ("get the mug thats on the high table", lambda r, s: r.on(r.cat("mug"), "table1")),
    ]),
    # ---------------------------------------------------------------- office
    (OFFICE, "A", [
        ("Go to the grey chair.", lambda r, s: r.color(r.cat("chair"), "gray")),
    ]),
    (OFFICE, "B", [
        ("Go to a chair.", lambda r, s: r.cat("chair")),
        ("one of the beige ones", lambda r, s: r.color(s, "beige")),
        ("the one on the left", lambda r, s: r.leftmost(s)),
    ]),
    (OFFICE, "B", [
        ("go to the screen", lambda r, s: r.cat("monitor")),
        ("the black one", lambda r, s: r.color(s, "black")),
    ]),
    (OFFICE, "A", [
        # not "on the table with the black monitor": tables 3 and 4 stand pushed together
        ("Fetch the laptop next to the black monitor.", lambda r, s: r.nearest(r.cat("laptop"), "monitor3")),
    ]),
    (OFFICE, "A", [
        ("Bring me the red cup.", lambda r, s: r.color(r.cat("cup"), "red")),
    ]),
    (OFFICE, "B", [
        ("Go to the window.", lambda r, s: r.cat("window")),
        ("a black one", lambda r, s: r.color(s, "black")),
        ("the right one", lambda r, s: r.rightmost(s)),
    ]),
    (OFFICE, "A", [
        ("Please go to the whiteboard closest to the door.", lambda r, s: r.nearest(r.cat("whiteboard"), "door1")),
    ]),
    (OFFICE, "A", [
        ("empty the bin nearest the shelf", lambda r, s: r.nearest(r.cat("trash can"), "shelf1")),
    ]),
    (OFFICE, "B", [
        ("go to the green trash can", lambda r, s: r.color(r.cat("trash can"), "green")),
        ("no, the black one next to it", lambda r, s: r.nearest(r.color(r.cat("trash can"), "black"), "trashcan2")),
    ]),
    (OFFICE, "A", [
        ("Water the potted plant that's furthest away from you.", lambda r, s: r.farthest_viewer(r.cat("potted plant"))),
    ]),
    (OFFICE, "A", [
        ("could you bring me my backpack", lambda r, s: r.cat("backpack")),
    ]),
    (OFFICE, "B", [
        ("Go to the monitor.", lambda r, s: r.cat("monitor")),
        ("A silver one.", lambda r, s: r.color(s, "silver")),
        ("the one on the left", lambda r, s: r.leftmost(s)),
    ]),
    (OFFICE, "B", [
        ("Pick up a mug.", lambda r, s: r.cat("mug")),
        ("the white one", lambda r, s: r.color(s, "white")),
    ]),
    # ---------------------------------------------------------------- classroom
    (CLASS, "A", [
        ("Go to the red chair.", lambda r, s: r.color(r.cat("chair"), "red")),
    ]),
    (CLASS, "B", [
        ("go to a backpack", lambda r, s: r.cat("backpack")),
        ("an orange one", lambda r, s: r.color(s, "orange")),
        ("the one closest to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (CLASS, "B", [
        ("Go to the grey backpack", lambda r, s: r.color(r.cat("backpack"), "gray")),
        ("the one on the left", lambda r, s: r.leftmost(s)),
    ]),
    (CLASS, "A", [
        ("the black backpack farthest from you", lambda r, s: r.farthest_viewer(r.color(r.cat("backpack"), "black"))),
    ]),
    (CLASS, "A", [
        ("Bring me the light blue bottle closest to you.",
         lambda r, s: r.nearest_viewer(r.color(r.cat("bottle"), "light blue"))),
    ]),
    (CLASS, "A", [
        ("go to the whiteboard nearest to the desk", lambda r, s: r.nearest(r.cat("whiteboard"), "desk1")),
    ]),
    (CLASS, "A", [
        ("Please go to the cabinet.", lambda r, s: r.cat("cabinet")),
    ]),
    (CLASS, "B", [
        ("Go to the laptop.", lambda r, s: r.cat("laptop")),
        ("the gray one", lambda r, s: r.color(s, "gray")),
    ]),
    (CLASS, "A", [
        ("Close the black window.", lambda r, s: r.color(r.cat("window"), "black")),
    ]),
    # ---------------------------------------------------------------- cafeteria
    (CAFE, "B", [
        ("Go to the counter.", lambda r, s: r.cat("counter")),
        ("The one on the left.", lambda r, s: r.leftmost(s)),
    ]),
    (CAFE, "A", [
        ("go to the counter with the bottle on it", lambda r, s: r.supports(r.cat("counter"), "bottle1")),
    ]),
    (CAFE, "A", [
        ("Bring me the red bottle.", lambda r, s: r.color(r.cat("bottle"), "red")),
    ]),
    (CAFE, "B", [
        ("Go to the window.", lambda r, s: r.cat("window")),
        ("A black one.", lambda r, s: r.color(s, "black")),
        ("The one closest to you.", lambda r, s: r.nearest_viewer(s)),
    ]),
    (CAFE, "A", [
        ("I'd like to sit on the teal chair", lambda r, s: r.color(r.cat("chair"), "teal")),
    ]),
    (CAFE, "A", [
        ("the plant furthest from the door", lambda r, s: r.farthest(r.cat("potted plant"), "door1")),
    ]),
    (CAFE, "B", [
        ("go to the trash can", lambda r, s: r.cat("trash can")),
        ("the blue one", lambda r, s: r.color(s, "blue")),
    ]),
    # ---------------------------------------------------------------- kitchen
    (KITCHEN, "B", [
        ("I'd like to sit on one of the black chairs", lambda r, s: r.color(r.cat("chair"), "black")),
        ("the one nearer the window", lambda r, s: r.nearest(s, "window1")),
    ]),
    (KITCHEN, "A", [
        ("bring me a cup", lambda r, s: r.cat("cup")),
        ("the red one on the table", lambda r, s: r.on(r.color(s, "red"), "table1")),
    ]),
    (KITCHEN, "A", [
        ("Fetch the mug by the sink, please.", lambda r, s: r.nearest(r.cat("mug"), "sink1")),
    ]),
    (KITCHEN, "A", [
        ("the mug between the kettle and the microwave", lambda r, s: r.between(r.cat("mug"), "kettle1", "microwave1")),
    ]),
    (KITCHEN, "B", [
        ("take me to the bar stool", lambda r, s: r.cat("bar stool")),
        ("the black one", lambda r, s: r.color(s, "black")),
        ("the one on the right", lambda r, s: r.rightmost(s)),
    ]),
    (KITCHEN, "A", [
        ("Go to the bar stool on the right.", lambda r, s: r.rightmost(r.cat("bar stool"))),
    ]),
    (KITCHEN, "A", [
        ("the middle bar stool", lambda r, s: r.middle(r.cat("bar stool"))),
    ]),
    (KITCHEN, "A", [
        ("Please go to the bar stool that's closest to you.", lambda r, s: r.nearest_viewer(r.cat("bar stool"))),
    ]),
    (KITCHEN, "A", [
        ("go to the fridge", lambda r, s: r.cat("refrigerator")),
    ]),
    (KITCHEN, "B", [
        ("Go to the white chair.", lambda r, s: r.color(r.cat("chair"), "white")),
        ("same but red", lambda r, s: r.color(r.cat("chair"), "red")),
    ]),
    (KITCHEN, "A", [
        ("Get me the bottle on the kitchen island.", lambda r, s: r.on(r.cat("bottle"), "island1")),
    ]),
    (KITCHEN, "B", [
        ("go to a chair that isn't black", lambda r, s: r.not_color(r.cat("chair"), "black")),
        ("the one further from you", lambda r, s: r.farthest_viewer(s)),
    ]),
    (KITCHEN, "B", [
        ("Go to the black chair.", lambda r, s: r.color(r.cat("chair"), "black")),
        ("The one on the left.", lambda r, s: r.leftmost(s)),
    ]),
    (KITCHEN, "A", [
        ("go to chair3", lambda r, s: {"chair3"}),
    ]),
    (KITCHEN, "A", [
        ("Go to the armchair.", lambda r, s: r.cat("armchair")),
    ]),
    # ---------------------------------------------------------------- lab
    (LAB, "B", [
        ("Go to the monitor.", lambda r, s: r.cat("monitor")),
        ("the one in the middle", lambda r, s: r.middle(s, margin=5.0)),
    ]),
    (LAB, "A", [
        ("go to the tallest monitor", lambda r, s: r.tallest(r.cat("monitor"))),
    ]),
    (LAB, "B", [
        ("Go to the stool.", lambda r, s: r.cat("stool")),
        ("an orange one", lambda r, s: r.color(s, "orange")),
        ("the one next to the white workbench", lambda r, s: r.near(s, "bench1")),
    ]),
    (LAB, "A", [
        ("Bring me the box under the bench.", lambda r, s: r.under(r.cat("box"), "bench2")),
    ]),
    (LAB, "B", [
        ("go to the box", lambda r, s: r.cat("box")),
        ("the brown ones", lambda r, s: r.color(s, "brown")),
        ("the one on the workbench", lambda r, s: r.on(s, "bench2")),
    ]),
    (LAB, "A", [
        ("the biggest box", lambda r, s: r.biggest(r.cat("box"))),
    ]),
    (LAB, "A", [
        ("Empty the trash can near the door.", lambda r, s: r.nearest(r.cat("trash can"), "door1")),
    ]),
    (LAB, "A", [
        ("Go to the office chair.", lambda r, s: r.cat("office chair")),
    ]),
    (LAB, "B", [
        ("Go to the shelf.", lambda r, s: r.cat("shelf")),
        ("The tall one.", lambda r, s: r.tallest(s)),
    ]),
    (LAB, "A", [
        ("go to the stool closest to the microscope", lambda r, s: r.nearest(r.cat("stool"), "microscope1")),
    ]),
    (LAB, "A", [
        ("Check the fire extinguisher.", lambda r, s: r.cat("fire extinguisher")),
    ]),
    (LAB, "A", [
        ("Go to the stool between stool1 and stool3.", lambda r, s: r.between(r.cat("stool"), "stool1", "stool3")),
    ]),
    (LAB, "A", [
        ("go to the printer", lambda r, s: r.cat("printer")),
    ]),
    # ---------------------------------------------------------------- more turns per dialogue
    (MR1, "B", [
        ("hi robot, go to the chair please", lambda r, s: r.cat("chair")),
        ("um, one of the wood ones", lambda r, s: r.color(s, "wood")),
        ("the one facing the coffee table", lambda r, s: r.facing(s, "coffeetable1")),
    ]),
    (MR1, "A", [
        ("Take the yellow cup to the kitchen.", lambda r, s: r.color(r.cat("cup"), "yellow")),
    ]),
    (MR1, "B", [
        ("Go to the cup on the table.", lambda r, s: r.on(r.cat("cup"), "table1")),
        ("not the yellow one", lambda r, s: r.not_color(s, "yellow")),
        ("the one closest to the whiteboard", lambda r, s: r.nearest(s, "whiteboard1")),
    ]),
    (MR1, "A", [
        ("At 3 pm, bring the green book to the sofa.", lambda r, s: r.cat("book")),
    ]),
    (MR1, "B", [
        ("go to the chiar", lambda r, s: r.cat("chair")),
        ("the navy one", lambda r, s: r.color(s, "navy")),
    ]),
    (MR2, "B", [
        ("go to the chair", lambda r, s: r.cat("chair")),
        ("a wooden one", lambda r, s: r.color(s, "wood")),
        ("ok, a high one", lambda r, s: r.taller_than(s, 1.0)),
        ("the one farthest from you", lambda r, s: r.farthest_viewer(s)),
    ]),
    (MR2, "A", [
        ("Find me a chair by the window.", lambda r, s: r.near(r.cat("chair"), "window1")),
    ]),
    (MR2, "B", [
        ("Go to the table.", lambda r, s: r.cat("table")),
        ("One of the low ones.", lambda r, s: r.shorter_than(s, 0.9)),
        ("The one closer to the door.", lambda r, s: r.nearest(s, "door1")),
    ]),
    (MR2, "A", [
        ("Take the cup to the window.", lambda r, s: r.cat("cup")),
    ]),
    (MR2, "B", [
        ("go to the chair which is next to the table with the laptop on it",
         lambda r, s: r.near(r.cat("chair"), next(iter(r.supports(r.cat("table"), "laptop1"))))),
        ("the one that's furthest from you", lambda r, s: r.farthest_viewer(s)),
    ]),
    (MR2, "A", [
        ("go to the table the green bottle is on", lambda r, s: r.supports(r.cat("table"), "bottle2")),
    ]),
    (OFFICE, "B", [
        ("go to the chair", lambda r, s: r.cat("chair")),
        ("a yellow one", lambda r, s: r.color(s, "yellow")),
        ("the one next to the grey chair", lambda r, s: r.nearest(s, "chair4")),
    ]),
    (OFFICE, "B", [
        ("Go to the laptop.", lambda r, s: r.cat("laptop")),
        ("A black one.", lambda r, s: r.color(s, "black")),
        ("The one on the right.", lambda r, s: r.rightmost(s)),
    ]),
    (OFFICE, "A", [
        ("bring me the white bottle", lambda r, s: r.color(r.cat("bottle"), "white")),
    ]),
    (OFFICE, "B", [
        ("Could you go to the keyboard?", lambda r, s: r.cat("keyboard")),
        ("the one closer to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (CLASS, "B", [
        ("go to the chair", lambda r, s: r.cat("chair")),
        ("the black one", lambda r, s: r.color(s, "black")),
    ]),
    (CLASS, "A", [
        ("Go to the backpack closest to you.", lambda r, s: r.nearest_viewer(r.cat("backpack"))),
    ]),
    (CLASS, "B", [
        ("Go to the window.", lambda r, s: r.cat("window")),
        ("a white one", lambda r, s: r.color(s, "white")),
        ("the one nearest the door", lambda r, s: r.nearest(s, "door1")),
    ]),
    (CLASS, "A", [
        ("Bring me the bottle on the desk.", lambda r, s: r.on(r.cat("bottle"), "desk1")),
    ]),
    (CLASS, "A", [
        ("go to the cupboard", lambda r, s: r.cat("cabinet")),
    ]),
    (CAFE, "A", [
        ("go to the dark wood table closest to you", lambda r, s: r.nearest_viewer(r.color(r.cat("table"), "dark wood"))),
    ]),
    (CAFE, "B", [
        ("Go to the chair.", lambda r, s: r.cat("chair")),
        ("the white one", lambda r, s: r.color(s, "white")),
    ]),
    (CAFE, "B", [
        ("go to the orange chair", lambda r, s: r.color(r.cat("chair"), "orange")),
        ("the one closest to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (CAFE, "A", [
        ("Fetch the bottle on the counter.", lambda r, s: r.on(r.cat("bottle"), "counter1") | r.on(r.cat("bottle"), "counter2")),
    ]),
    (KITCHEN, "A", [
        ("the second bar stool from the left", lambda r, s: r.leftmost(r.cat("bar stool"), 2)),
    ]),
    (KITCHEN, "A", [
        ("I'd like a cup of tea, take me to the kettle", lambda r, s: r.cat("kettle")),
    ]),
    (KITCHEN, "B", [
        ("Go to the mug.", lambda r, s: r.cat("mug")),
        ("the blue one", lambda r, s: r.color(s, "blue")),
        ("no, the other one", lambda r, s: r.prev - s),
    ]),
    (KITCHEN, "B", [
        ("go to the chair", lambda r, s: r.cat("chair")),
        ("a black one", lambda r, s: r.color(s, "black")),
        ("no wait, the red one", lambda r, s: r.color(r.cat("chair"), "red")),
    ]),
    (KITCHEN, "A", [
        ("Go to the window on the right.", lambda r, s: r.rightmost(r.cat("window"))),
    ]),
    (KITCHEN, "B", [
        ("Go to the window.", lambda r, s: r.cat("window")),
        ("the one by the sofa", lambda r, s: r.nearest(s, "sofa1")),
    ]),
    (KITCHEN, "A", [
        ("go to the stool just to the left of the yellow one",
         lambda r, s: r.nearest(r.left_of(r.cat("bar stool"), "stool3"), "stool3")),
    ]),
    (LAB, "B", [
        ("go to the stool", lambda r, s: r.cat("stool")),
        ("a black one", lambda r, s: r.color(s, "black")),
        ("the one by the microscope", lambda r, s: r.nearest(s, "microscope1")),
    ]),
    (LAB, "A", [
        ("go to the second monitor from the left", lambda r, s: r.leftmost(r.cat("monitor"), 2, margin=5.0)),
    ]),
    (LAB, "B", [
        ("Go to the monitor.", lambda r, s: r.cat("monitor")),
        ("a black one", lambda r, s: r.color(s, "black")),
        ("the one closest to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (LAB, "A", [
        ("Go to the stool in front of the silver monitor.",
         lambda r, s: r.front_side(r.cat("stool"), "monitor3")),
    ]),
    (LAB, "A", [
        ("go to the computer on the desk", lambda r, s: r.on(r.cat("computer"), "desk1")),
    ]),
    (LAB, "B", [
        ("Go to the trash can.", lambda r, s: r.cat("trash can")),
        ("The black one.", lambda r, s: r.color(s, "black")),
    ]),
    (LAB, "A", [
        ("go to the wooden shelf", lambda r, s: r.color(r.cat("shelf"), "wood")),
    ]),
    # ---------------------------------------------------------------- ordinals, negation, time
    (OFFICE, "A", [
        ("Close the third window from the left.", lambda r, s: r.leftmost(r.cat("window"), 3)),
    ]),
    (OFFICE, "B", [
        ("open a window", lambda r, s: r.cat("window")),
        ("the one in the middle", lambda r, s: r.middle(s)),
    ]),
    (KITCHEN, "A", [
        ("Take me to the chair on the far left.", lambda r, s: r.leftmost(r.cat("chair"))),
    ]),
    (KITCHEN, "B", [
        ("go to the black chair", lambda r, s: r.color(r.cat("chair"), "black")),
        ("not the one by the window", lambda r, s: s - r.nearest(s, "window1")),
    ]),
    (KITCHEN, "A", [
        ("the first bar stool on the left", lambda r, s: r.leftmost(r.cat("bar stool"))),
    ]),
    (LAB, "B", [
        ("Go to the stool in front of the whiteboard.", lambda r, s: r.front_side(r.cat("stool"), "whiteboard1")),
        ("the orange one", lambda r, s: r.color(s, "orange")),
    ]),
    (LAB, "B", [
        ("I need a stool", lambda r, s: r.cat("stool")),
        ("one of the black ones", lambda r, s: r.color(s, "black")),
        ("the one between the benches, nearest you", lambda r, s: r.nearest_viewer(r.between(s, "bench1", "bench2"))),
    ]),
    (LAB, "A", [
        ("teh moniter on the rigth", lambda r, s: r.rightmost(r.cat("monitor"))),
    ]),
    (LAB, "A", [
        ("Tomorrow morning, check the printer.", lambda r, s: r.cat("printer")),
    ]),
    (LAB, "A", [
        ("Take me to stool4 please", lambda r, s: {"stool4"}),
    ]),
    (LAB, "B", [
        ("go to the shelf", lambda r, s: r.cat("shelf")),
        ("the lower one", lambda r, s: r.lowest(s)),
    ]),
    (MR1, "A", [
        ("go to the smallest plant", lambda r, s: r.smallest(r.cat("potted plant"))),
    ]),
    (CLASS, "B", [
        ("Go to the backpack.", lambda r, s: r.cat("backpack")),
        ("the grey coloured one", lambda r, s: r.color(s, "gray")),
        ("the one on the right", lambda r, s: r.rightmost(s)),
    ]),
    (MR2, "B", [
        ("one of the chairs around the high table", lambda r, s: r.near(r.cat("chair"), "table1")),
        ("the one nearest you", lambda r, s: r.nearest_viewer(s)),
    ]),
    # ---------------------------------------------------------------- constraints added, pronouns
    (MR1, "A", [
        ("Go to the chair.", lambda r, s: r.cat("chair")),
        ("It's wooden.", lambda r, s: r.color(s, "wood")),
        ("It faces the table.", lambda r, s: r.facing(s, "table1")),
        ("and it's the one closest to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (MR1, "A", [
        ("Take the laptop to the whiteboard.", lambda r, s: r.cat("laptop")),
    ]),
    (MR2, "A", [
        ("bring me the bottle closest to the window", lambda r, s: r.nearest(r.cat("bottle"), "window1")),
    ]),
    (OFFICE, "B", [
        ("Go to the cup.", lambda r, s: r.cat("cup")),
        ("a white one", lambda r, s: r.color(s, "white")),
        ("the one closest to you", lambda r, s: r.nearest_viewer(s)),
    ]),
    (OFFICE, "B", [
        ("Fetch the water bottle.", lambda r, s: r.cat("bottle")),
        ("the light blue one", lambda r, s: r.color(s, "light blue")),
    ]),
    (CAFE, "A", [
        ("go to the yellow chair", lambda r, s: r.color(r.cat("chair"), "yellow")),
    ]),
    (KITCHEN, "A", [
        ("Go to the mug to the right of the kettle.", lambda r, s: r.right_of(r.cat("mug"), "kettle1")),
    ]),
    (KITCHEN, "A", [
        ("the mug left of the kettle", lambda r, s: r.left_of(r.cat("mug"), "kettle1")),
    ]),
    (KITCHEN, "A", [
        ("uh, could you like go to the yellow stool", lambda r, s: r.color(r.cat("bar stool"), "yellow")),
    ]),
    (LAB, "A", [
        ("Go to the workbench above the blue box.", lambda r, s: r.above(r.cat("workbench"), "box3")),
    ]),
    (LAB, "A", [
        ("Go to the chair at the desk.", lambda r, s: r.near(r.cat("office chair", "stool"), "desk1")),
    ]),
    (LAB, "A", [
        ("go to the orange stool closest to the whiteboard", lambda r, s: r.nearest(r.color(r.cat("stool"), "orange"), "whiteboard1")),
    ]),
    (LAB, "B", [
        ("Go to the stool.", lambda r, s: r.cat("stool")),
        ("The closest one.", lambda r, s: r.nearest_viewer(s)),
    ]),
    (LAB, "A", [
        ("go to the monitor that's furthest from the door", lambda r, s: r.farthest(r.cat("monitor"), "door1")),
    ]),
]


def relations(fn) -> list[str]:
    """The geometric relations a turn's set function uses (cat, color, nearest, ...), for the
    per-relation breakdown; a literal set (an id) is "id", a correction by the earlier set "prev"."""
    names = set(fn.__code__.co_names)
    out = sorted(n for n in names if n not in ("cat", "top") and callable(getattr(Room, n, None)))
    if "prev" in names:
        out.append("other")
    if "top" in names:
        out.append("height")
    if not names:
        out.append("id")
    return out or ["category"]


def expected(dialogues=D) -> list[dict]:
    """The corpus lines: DESIGN.md dialogue batch input plus each turn's expected candidates."""
    rooms: dict[str, Room] = {}
    out = []
    counters: dict[str, int] = {}
    for space, kind, turns in dialogues:
        r = rooms.setdefault(space, Room.load(HERE / "maps" / f"{space}.json"))
        r.prev, s = set(), set()
        sets = []
        for text, fn in turns:
            got = fn(r, s)
            if not got:
                raise ValueError(f"{space}: {text!r} leaves nothing")
            r.prev, s = s, set(got)
            sets.append(sorted(s))
        if len(sets[-1]) != 1:
            raise ValueError(f"{space}: dialogue ending {turns[-1][0]!r} has no single target: {sets[-1]}")
        counters[space] = counters.get(space, 0) + 1
        out.append({"id": f"{space}-{counters[space]:02d}", "map": f"maps/{space}.json", "type": kind,
                    "turns": [{"text": t, "candidates": c, "relations": relations(fn)}
                              for (t, fn), c in zip(turns, sets, strict=True)],
                    "target": sets[-1][0]})
    return out


def main() -> None:
    items = expected()
    if "--show" in sys.argv:
        for it in items:
            print(f"{it['id']} ({it['type']})")
            for t in it["turns"]:
                print(f"   {t['text']!r:70s} -> {t['candidates']}")
        return
    with open(HERE / "corpus.jsonl", "w", encoding="utf-8") as f:
        for it in items:
            f.write(json.dumps(it) + "\n")
    n = sum(len(it["turns"]) for it in items)
    print(f"{len(items)} dialogues, {n} utterances -> {HERE / 'corpus.jsonl'}")


if __name__ == "__main__":
    main()
