"""Writes the third held-out corpus: maps/*.json and corpus.jsonl, expected sets by geometry.

    .venv/bin/python tests/grounding/heldout3/build.py

Each dialogue is written as a person would speak it to a robot in that room; the set after
each turn is what that person has in mind, computed by ``Geo`` (category, colour, nearest,
leftmost as the robot sees it, on/under, between, facing...) and never by a resolver. Type B
dialogues start broad and narrow; type A dialogues say the whole description at once (a
second turn, when there is one, adds a constraint). Tags name the kind of phrasing.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from geo import Geo  # noqa: E402
from maps_build import build_maps  # noqa: E402


def meeting2(g: Geo) -> list:
    chairs = g.cat("chair")
    high = [c for c in chairs if g.top(c) > 1.0]
    low = [c for c in chairs if c not in high]
    wood = g.cat("chair", "wood")
    black = g.cat("chair", "black")
    laptops = g.cat("laptop")
    bottles = g.cat("bottle")
    tables = g.cat("table")
    return [
        ("B", ["attribute", "height", "colour"], [
            ("Please go to the chair.", chairs),
            ("The high one.", high),
            ("Hmm, the beige one.", sorted(set(high) & set(g.cat("chair", "beige"))))]),
        ("B", ["height", "closest-to-you"], [
            ("Could you go to a chair for me?", chairs),
            ("One of the tall ones.", high),
            ("The one closest to you.", g.closest_to_robot(high))]),
        ("A", ["next-to", "door"], [
            ("Go to the chair next to the door.", g.nearest(chairs, "door1"))]),
        ("A", ["colour", "terse"], [
            ("white chair", g.cat("chair", "white"))]),
        ("B", ["colour", "correction"], [
            ("I need the laptop, please.", laptops),
            ("The gray one.", g.cat("laptop", "gray")),
            ("No wait, the other one.", sorted(set(laptops) - set(g.cat("laptop", "gray"))))]),
        ("A", ["on", "relative-clause", "anchor-by-content"], [
            ("Bring me the bottle that is on the table with the cup.",
             g.on(bottles, g.supports(tables, "cup1")[0]))]),
        ("B", ["closest-to-you", "comparative"], [
            ("take the bottle", bottles),
            ("the one closer to you", g.closest_to_robot(bottles))]),
        ("A", ["single", "polite"], [
            ("Could you please check on the plant?", g.cat("potted plant"))]),
        ("B", ["colour", "farthest-from-you"], [
            ("go to the wooden chair", wood),
            ("the one farthest from you", g.farthest_from_robot(wood))]),
        ("B", ["negation", "rightmost"], [
            ("chair please", chairs),
            ("not one of the tall ones", low),
            ("the one furthest to your right", g.rightmost(low))]),
        ("A", ["id"], [("go to chair7 please", ["chair7"])]),
        ("A", ["single", "multi-word"], [("Head over to the trash can.", g.cat("trash can"))]),
        ("B", ["height", "superlative"], [
            ("Find the table.", tables),
            ("The highest one.", g.tallest(tables))]),
        ("B", ["with", "colour-anchor"], [
            ("Go to the table", tables),
            ("the one with the black laptop on it", g.supports(tables, g.cat("laptop", "black")[0]))]),
        ("A", ["single", "want"], [("I want to drink something, get me the cup.", g.cat("cup"))]),
        ("B", ["colour", "farthest-from-you", "filler"], [
            ("Move to the black chair.", black),
            ("Uh, the one farthest away from you.", g.farthest_from_robot(black))]),
        ("B", ["colour", "height", "short"], [
            ("go to a chair", chairs),
            ("a beige one", g.cat("chair", "beige")),
            ("the shorter one", [c for c in g.cat("chair", "beige") if c in low])]),
        ("A", ["time", "take", "on", "colour-anchor"], [
            ("At half past four, take the cup on the wooden table to the kitchen.",
             sorted(c for t in g.cat("table", "wood") for c in g.on(g.cat("cup"), t)))]),
        ("A", ["style", "closest-to", "window"], [
            ("Could you go to the four-legged chair closest to the window?", g.nearest(low, "window1"))]),
        ("B", ["left-of", "anchor-by-content", "farther"], [
            ("Go to the chair on the left side of the table with the cup.",
             [c for c in g.within(chairs, "table3", 1.0) if g.lateral(c) > g.lateral("table3")]),
            ("The one farther from you.", g.farthest_from_robot(
                [c for c in g.within(chairs, "table3", 1.0) if g.lateral(c) > g.lateral("table3")]))]),
        ("A", ["question", "on", "height"], [
            ("Can you find me the laptop on the high table?", g.on(laptops, g.tallest(tables)[0]))]),
        ("A", ["next-to", "colour-anchor"], [
            ("Go to the bottle next to the black laptop.", g.nearest(bottles, g.cat("laptop", "black")[0]))]),
        ("A", ["single", "grab"], [("go grab the umbrella", g.cat("umbrella"))]),
        ("A", ["superlative", "longest"], [
            ("Go to the longest table.", g._best(tables, lambda t: -max(g.objs[t]["size"][:2]), 0.3, "longest"))]),
        ("A", ["near", "umbrella"], [
            ("Go to the chair near the umbrella.", g.nearest(chairs, "umbrella1"))]),
    ]


def lobby(g: Geo) -> list:
    sofas, arm = g.cat("sofa"), g.cat("armchair")
    red = g.cat("armchair", "red")
    plants = g.cat("potted plant")
    by_entrance = g.within(plants, "door1", 2.0)
    facing_sofa2 = g.facing(arm, "sofa2")
    return [
        ("B", ["colour", "polite"], [
            ("Please go to the sofa.", sofas),
            ("The brown one, please.", g.cat("sofa", "brown"))]),
        ("A", ["synonym", "left"], [("Go to the couch on the left.", g.leftmost(sofas))]),
        ("B", ["colour", "closest-to-you", "indirect"], [
            ("I'd like to sit in an armchair.", arm),
            ("A red one.", red),
            ("The one nearer to you.", g.closest_to_robot(red))]),
        ("A", ["colour"], [("Go to the green armchair.", g.cat("armchair", "green"))]),
        ("B", ["with", "multi-word"], [
            ("go to the coffee table", g.cat("coffee table")),
            ("the one with the vase on it", g.supports(g.cat("coffee table"), "vase1"))]),
        ("A", ["from", "single"], [("Bring me the book from the coffee table.", g.cat("book"))]),
        ("B", ["multi-word-head", "colour"], [
            ("Go to the lamp.", g.cat("floor lamp")),
            ("The white one.", g.cat("floor lamp", "white"))]),
        ("A", ["next-to", "colour-anchor", "multi-word"], [
            ("Go to the floor lamp next to the gray sofa.", g.nearest(g.cat("floor lamp"), "sofa1"))]),
        ("B", ["superlative", "height"], [
            ("Check the potted plant.", plants),
            ("The tallest one.", g.tallest(plants))]),
        ("B", ["by", "left"], [
            ("go to the plant", plants),
            ("one of the two by the entrance", by_entrance),
            ("the one on your left", g.leftmost(by_entrance))]),
        ("A", ["take", "colour", "destination"], [
            ("Take the red suitcase to the reception desk.", g.cat("suitcase", "red"))]),
        ("B", ["next-to", "multi-word-anchor"], [
            ("go to the suitcase", g.cat("suitcase")),
            ("the one next to the luggage cart", g.nearest(g.cat("suitcase"), "luggagecart1"))]),
        ("A", ["synonym", "right"], [("Go to the bin on your right.", g.rightmost(g.cat("trash can")))]),
        ("A", ["single", "multi-word"], [("Please go to the reception desk.", g.cat("reception desk"))]),
        ("A", ["facing", "colour"], [
            ("Go to the armchair facing the brown sofa.", facing_sofa2),
            ("The beige one.", sorted(set(facing_sofa2) & set(g.cat("armchair", "beige"))))]),
        ("B", ["left", "farther"], [
            ("Go to the armchair", arm),
            ("one of the ones on the left", [a for a in arm if g.lateral(a) > 0]),
            ("the far one", g.farthest_from_robot([a for a in arm if g.lateral(a) > 0]))]),
        ("A", ["on", "multi-word-anchor"], [("Go to the laptop on the reception desk.", g.cat("laptop"))]),
        ("A", ["single", "terse"], [("bell", g.cat("bell"))]),
        ("B", ["colour", "typo"], [
            ("pleese go to the suitcase", g.cat("suitcase")),
            ("teh black one", g.cat("suitcase", "black"))]),
        ("A", ["facing", "tv"], [("Drive to the sofa facing the TV.", g.facing(sofas, "tv1"))]),
        ("B", ["correction", "closest-to-you"], [
            ("go to the red armchair", red),
            ("the one closer to you", g.closest_to_robot(red)),
            ("sorry, I meant the other red one", sorted(set(red) - set(g.closest_to_robot(red))))]),
        ("B", ["corner", "indirect"], [
            ("I need to water a plant.", plants),
            ("The one at the back, in the corner.", ["pottedplant3"])]),
        ("A", ["time", "left"], [("In ten minutes, go to the suitcase on your left.", g.leftmost(g.cat("suitcase")))]),
        ("A", ["right", "relative-clause", "farther"], [
            ("Go to the armchair on the right that's farther from you.",
             g.farthest_from_robot([a for a in arm if g.lateral(a) < 0]))]),
        ("A", ["left-of", "door"], [("Go to the plant to the left of the door.",
                                     [p for p in by_entrance if g.lateral(p) > g.lateral("door1")])]),
        ("A", ["right-of", "synonym"], [("the potted plant right of the entrance",
                                         [p for p in by_entrance if g.lateral(p) < g.lateral("door1")])]),
        ("A", ["between", "multi-word-anchor"], [
            ("Go to the suitcase between the door and the luggage cart.",
             g.between(g.cat("suitcase"), "door1", "luggagecart1"))]),
        ("A", ["behind", "front-known", "colour-anchor"], [
            ("Go to the lamp behind the brown sofa.",
             [f for f in g.cat("floor lamp") if g.dist(f, "sofa2") < 2.0 and g.xy(f)[0] > g.xy("sofa2")[0]])]),
        ("A", ["behind", "front-known", "colour-anchor"], [
            ("the floor lamp behind the gray couch",
             [f for f in g.cat("floor lamp") if g.dist(f, "sofa1") < 2.0 and g.xy(f)[0] < g.xy("sofa1")[0]])]),
        ("B", ["in-front", "front-known", "nearest"], [
            ("Go to the armchair in front of the brown sofa.", [a for a in arm if g.xy(a)[0] < 10.0 and g.dist(a, "sofa2") < 3.0]),
            ("The one nearer the reception desk.", g.nearest(
                [a for a in arm if g.xy(a)[0] < 10.0 and g.dist(a, "sofa2") < 3.0], "receptiondesk1"))]),
        ("A", ["beside", "colour-anchor"], [
            ("Go to the armchair beside the green one.", g.nearest([a for a in arm if a != "armchair3"], "armchair3"))]),
        ("A", ["polite", "single"], [("Would you mind heading to the TV?", g.cat("tv"))]),
        ("B", ["right", "superlative-over-candidates"], [
            ("go to an armchair", arm),
            ("one of the two on the right", [a for a in arm if g.lateral(a) < 0]),
            ("the closer of those", g.closest_to_robot([a for a in arm if g.lateral(a) < 0]))]),
        ("A", ["typo", "colour"], [("Go to the gren armchair.", g.cat("armchair", "green"))]),
        ("A", ["typo", "multi-word"], [("plz go to the recepton desk", g.cat("reception desk"))]),
        ("A", ["polite", "multi-word"], [("Hi robot! Could you go over to the luggage cart?", g.cat("luggage cart"))]),
        ("A", ["no-category", "on", "colour-anchor"], [
            ("Bring me whatever is on the black coffee table.", g.on(list(g.objs), "coffeetable2"))]),
        ("A", ["between", "head-noun", "plural-anchor"], [
            ("Go to the table between the gray sofa and the two red armchairs.",
             sorted(set(g.between(g.cat("coffee table"), "sofa1", "armchair1"))
                    | set(g.between(g.cat("coffee table"), "sofa1", "armchair2"))))]),
    ]


def workshop(g: Geo) -> list:
    wb = g.cat("workbench")
    stools = g.cat("stool")
    black_stools = g.cat("stool", "black")
    tb = g.cat("toolbox")
    return [
        ("B", ["colour"], [("Go to the workbench.", wb), ("The blue one.", g.cat("workbench", "blue"))]),
        ("B", ["with"], [
            ("go to the workbench", wb),
            ("the one with the drill on it", g.supports(wb, "drill1"))]),
        ("A", ["on-top", "colour-anchor", "relative-clause"], [
            ("Go to the workbench that has the red toolbox on top.",
             [w for w in wb if g.on(g.cat("toolbox", "red"), w)])]),
        ("A", ["under"], [("Go to the toolbox under the workbench.",
                           sorted({t for w in wb for t in g.under(tb, w)}))]),
        ("B", ["colour", "fetch"], [("Fetch the toolbox.", tb), ("The blue one.", g.cat("toolbox", "blue"))]),
        ("B", ["colour", "rightmost"], [
            ("go to the stool", stools),
            ("a black one", black_stools),
            ("the one on the far right", g.rightmost(black_stools))]),
        ("A", ["colour", "closest-to-you"], [
            ("go to the red stool closest to you", g.closest_to_robot(g.cat("stool", "red")))]),
        ("A", ["between", "colour-anchor"], [
            ("Go to the workbench between the wooden ones.", g.between(wb, "workbench1", "workbench3"))]),
        ("A", ["single", "multi-word"], [("Go to the office chair.", g.cat("office chair"))]),
        ("A", ["head-noun", "at"], [("could you go to the chair at the desk", g.cat("office chair"))]),
        ("A", ["single", "multi-word"], [("Find the drill press.", g.cat("drill press"))]),
        ("A", ["single", "prefix-category"], [("Bring me the drill.", g.cat("drill"))]),
        ("B", ["near", "multi-word"], [
            ("go to the fire extinguisher", g.cat("fire extinguisher")),
            ("the one near the door", g.nearest(g.cat("fire extinguisher"), "door1"))]),
        ("A", ["take", "id-destination"], [("Take the laptop to workbench2.", g.cat("laptop"))]),
        ("B", ["left", "correction"], [
            ("go to the shelf", g.cat("shelf")),
            ("the one on the right", g.rightmost(g.cat("shelf"))),
            ("no, the other one", g.leftmost(g.cat("shelf")))]),
        ("A", ["closest-to", "multi-word-anchor"], [
            ("Go to the trash can closest to the drill press.", g.nearest(g.cat("trash can"), "drillpress1"))]),
        ("A", ["negation", "next-to", "id-anchor"], [
            ("Go to the stool next to workbench3 that isn't red.",
             [s for s in g.within(stools, "workbench3", 1.0) if g.objs[s]["color"] != "red"])]),
        ("B", ["negation", "behind"], [
            ("head to the stool", stools),
            ("no, not one of the black ones", g.cat("stool", "red")),
            ("the one behind the blue workbench", [s for s in g.cat("stool", "red") if g.ahead(s) > g.ahead("workbench4")])]),
        ("A", ["colour", "single"], [("Go to the blue bucket.", g.cat("bucket", "blue"))]),
        ("B", ["ordinal", "colour"], [
            ("Go to the black stool.", black_stools),
            ("The second one from the left.", [g.left_to_right(black_stools)[1]])]),
        ("A", ["time", "clean", "left"], [
            ("Tomorrow morning, clean the workbench on the left.", g.leftmost(wb))]),
        ("A", ["superlative", "size"], [("Go to the biggest workbench.", g.biggest(wb))]),
        ("B", ["superlative", "size"], [("Fetch a toolbox", tb), ("the biggest one", g.biggest(tb))]),
        ("A", ["in-front", "colour-anchor"], [
            ("Go to the stool in front of the gray workbench.",
             [s for s in g.within(stools, "workbench2", 1.0) if g.ahead(s) < g.ahead("workbench2")])]),
        ("A", ["nested", "at", "left"], [
            ("Go to the stool at the wooden workbench on the left.",
             g.nearest(stools, g.leftmost(g.cat("workbench", "wood"))[0]))]),
        ("A", ["behind", "colour-anchor"], [
            ("Go to the workbench behind the gray one.",
             [w for w in wb if abs(g.lateral(w) - g.lateral("workbench2")) < 1.0 and g.ahead(w) > g.ahead("workbench2")])]),
        ("B", ["on-floor", "colour"], [
            ("go to the toolbox on the floor", [t for t in tb if g.objs[t]["center"][2] < 0.3]),
            ("the blue one", g.cat("toolbox", "blue"))]),
        ("A", ["corner", "multi-word"], [("Go to the fire extinguisher in the corner.", ["fireextinguisher2"])]),
        ("A", ["farthest-from", "door"], [("the stool farthest from the door", g.farthest(stools, "door1"))]),
        ("A", ["ordinal", "last", "right"], [("Go to the last stool on the right.", g.rightmost(stools))]),
        ("A", ["negation", "behind", "colour"], [
            ("Go to the red stool that is not behind the blue workbench.",
             [s for s in g.cat("stool", "red") if g.ahead(s) < g.ahead("workbench4")])]),
        ("A", ["closest-to", "multi-word-anchor"], [
            ("Go to the workbench closest to the drill press.", g.nearest(wb, "drillpress1"))]),
        ("A", ["on", "colour-anchor"], [("Go to the laptop on the white desk.", g.on(g.cat("laptop"), "desk1"))]),
        ("B", ["middle", "colour"], [
            ("go to one of the black stools", black_stools),
            ("the one in the middle", [g.left_to_right(black_stools)[1]])]),
        ("A", ["indirect", "rambling"], [
            ("I left my drill on one of the workbenches, could you go and get it", g.cat("drill"))]),
        ("A", ["single", "ladder"], [("Can you go over to the ladder?", g.cat("ladder"))]),
        ("B", ["colour", "filler"], [
            ("um, go to the trash can", g.cat("trash can")),
            ("uh, the gray one I think", g.cat("trash can", "gray"))]),
    ]


def classroom(g: Geo) -> list:
    chairs = g.cat("chair")
    odd = sorted(c for c in chairs if g.objs[c]["color"] != "teal")
    bps = g.cat("backpack")
    black_bp = g.cat("backpack", "black")
    cups = g.cat("cup")
    books = g.cat("book")
    yellow_books = g.cat("book", "yellow")
    return [
        ("A", ["colour"], [("Go to the orange chair.", g.cat("chair", "orange"))]),
        ("A", ["colour", "terse"], [("green chair", g.cat("chair", "green"))]),
        ("B", ["colour", "closest-to"], [
            ("Go to the backpack.", bps),
            ("A black one.", black_bp),
            ("The one closest to the door.", g.nearest(black_bp, "door1"))]),
        ("B", ["colour", "nearer-plural-anchor"], [
            ("bring me the cup", cups),
            ("the blue one", g.cat("cup", "blue")),
            ("the one closer to you", g.closest_to_robot(g.cat("cup", "blue")))]),
        ("A", ["single"], [("Go to the cabinet.", g.cat("cabinet"))]),
        ("A", ["single", "possessive"], [("Go to the teacher's desk.", g.cat("desk"))]),
        ("A", ["single", "bring"], [("bring me the laptop", g.cat("laptop"))]),
        ("B", ["nearest", "anchor-unique"], [
            ("go to the whiteboard", g.cat("whiteboard")),
            ("the one nearest the teacher's desk", g.nearest(g.cat("whiteboard"), "desk1"))]),
        ("A", ["single", "multi-word"], [("go to the trash can", g.cat("trash can"))]),
        ("B", ["closest-to-you"], [
            ("Go to the window.", g.cat("window")),
            ("The one closest to you.", g.closest_to_robot(g.cat("window")))]),
        ("B", ["colour"], [("go to the bottle", g.cat("bottle")), ("the white one", g.cat("bottle", "white"))]),
        ("A", ["take", "colour", "destination"], [("Take the red cup to the teacher's desk.", g.cat("cup", "red"))]),
        ("A", ["next-to", "colour-anchor"], [
            ("Go to the chair next to the orange backpack.", g.nearest(chairs, g.cat("backpack", "orange")[0]))]),
        ("B", ["negation", "colour"], [
            ("go to a chair", chairs),
            ("not a teal one", odd),
            ("the blue one", g.cat("chair", "blue"))]),
        ("A", ["id"], [("Please go to chair17.", ["chair17"])]),
        ("A", ["with", "colour-anchor"], [
            ("go to the table with the white bottle on it", g.supports(g.cat("table"), g.cat("bottle", "white")[0]))]),
        ("A", ["next-to", "anchor-unique"], [("Find the book next to the laptop.", g.nearest(books, "laptop1"))]),
        ("B", ["colour", "closest-to-you"], [
            ("go to the book", books),
            ("the yellow one", yellow_books),
            ("the one nearer to you", g.closest_to_robot(yellow_books))]),
        ("A", ["colour"], [("go to the wooden chair", g.cat("chair", "wood"))]),
        ("A", ["next-to", "door"], [("Go to the backpack next to the door.", g.nearest(bps, "door1"))]),
        ("B", ["self-correction", "colour"], [
            ("Go to the cup.", cups),
            ("The one by the laptop... no, I mean the green one.", g.cat("cup", "green"))]),
        ("A", ["at", "id-anchor"], [("Go to the chair at table8.", g.nearest(chairs, "table8"))]),
        ("A", ["closest-to-you", "relative-clause"], [
            ("Please go to the backpack that's closest to you.", g.closest_to_robot(bps))]),
        ("B", ["colour", "farthest-from-you"], [
            ("go to the blue backpack", g.cat("backpack", "blue")),
            ("the one farthest from you", g.farthest_from_robot(g.cat("backpack", "blue")))]),
        ("B", ["on", "id-anchor", "colour"], [
            ("go to the book on table15", g.on(books, "table15")),
            ("the red one", sorted(set(g.on(books, "table15")) & set(g.cat("book", "red"))))]),
        ("A", ["closest-to"], [("go to the chair closest to the cabinet", g.nearest(chairs, "cabinet1"))]),
        ("A", ["farthest-from", "door"], [("Go to the window farthest from the door.", g.farthest(g.cat("window"), "door1"))]),
        ("A", ["by", "plural-anchor"], [("Go to the backpack by the windows.",
                                         g._best(bps, lambda b: abs(g.xy(b)[0]), 0.5, "by the windows"))]),
        ("B", ["negation", "colour", "correction"], [
            ("go to a backpack", bps),
            ("not the black ones", sorted(set(bps) - set(black_bp))),
            ("the orange one", g.cat("backpack", "orange")),
            ("sorry, I meant the blue one closer to you", g.closest_to_robot(g.cat("backpack", "blue")))]),
        ("A", ["question", "single"], [("Where's the laptop? Go there.", g.cat("laptop"))]),
        ("A", ["beside", "colour-anchor"], [
            ("go to the chair beside the wooden one", g.nearest([c for c in chairs if c != "chair4"], "chair4"))]),
        ("A", ["next-to", "right-next-to"], [
            ("Go to the table right next to the cabinet.", g.nearest(g.cat("table"), "cabinet1"))]),
        ("A", ["id-anchor", "on"], [("Go to the cup on table4.", g.on(cups, "table4"))]),
    ]


def cafeteria(g: Geo) -> list:
    round_t = sorted(t for t in g.cat("table") if g.objs[t]["color"] == "gray")
    mugs = g.cat("mug")
    counter_mugs = sorted(m for c in g.cat("counter") for m in g.on(mugs, c))
    yellow_chairs = g.cat("chair", "yellow")
    black_chairs = g.cat("chair", "black")
    return [
        ("A", ["single", "synonym"], [("Go to the TV.", g.cat("tv"))]),
        ("A", ["colour"], [("Go to the purple chair.", g.cat("chair", "purple"))]),
        ("B", ["shape", "nearest"], [
            ("go to the round table", round_t),
            ("the one nearest the TV", g.nearest(round_t, "tv1"))]),
        ("B", ["nearest"], [
            ("Go to the counter", g.cat("counter")),
            ("the one closest to the TV", g.nearest(g.cat("counter"), "tv1"))]),
        ("B", ["by", "window"], [
            ("go to the potted plant", g.cat("potted plant")),
            ("the one by the windows", g.nearest(g.cat("potted plant"), "window6", 2.0))]),
        ("B", ["colour"], [
            ("go to the trash can", g.cat("trash can")),
            ("the gray one", g.cat("trash can", "gray"))]),
        ("B", ["on", "colour"], [
            ("Bring me a mug.", mugs),
            ("One of the ones on the counter.", counter_mugs),
            ("The green one.", sorted(set(counter_mugs) & set(g.cat("mug", "green"))))]),
        ("A", ["colour"], [("Go to the navy chair.", g.cat("chair", "navy"))]),
        ("B", ["colour", "next-to", "colour-anchor"], [
            ("go to the yellow chair", yellow_chairs),
            ("the one next to the red backpack", g.nearest(yellow_chairs, g.cat("backpack", "red")[0]))]),
        ("B", ["by", "colour-anchor"], [
            ("go to the door", g.cat("door")),
            ("the one by the gray trash can", g.nearest(g.cat("door"), g.cat("trash can", "gray")[0]))]),
        ("A", ["id"], [("go to backpack4", ["backpack4"])]),
        ("B", ["colour", "at", "shape-anchor"], [
            ("go to the black chair", black_chairs),
            ("the one at the round table", [c for c in black_chairs
                                            if min(g.dist(c, t) for t in round_t) < 1.2])]),
        ("A", ["colour"], [("bring me the red bottle", g.cat("bottle", "red"))]),
        ("A", ["colour", "terse"], [("teal chair", g.cat("chair", "teal"))]),
        ("B", ["closest-to-you", "take-me"], [
            ("take me to the window", g.cat("window")),
            ("the one closest to you", g.closest_to_robot(g.cat("window")))]),
        ("B", ["colour", "closest-to-you"], [
            ("Go to the yellow mug.", g.cat("mug", "yellow")),
            ("the one nearer to you", g.closest_to_robot(g.cat("mug", "yellow")))]),
        ("B", ["colour", "on"], [
            ("bring me the black cup", g.cat("cup", "black")),
            ("the one on the counter", sorted(c for k in g.cat("counter") for c in g.on(g.cat("cup", "black"), k)))]),
        ("B", ["colour", "closest-to-you"], [
            ("go to the wooden chair", g.cat("chair", "wood")),
            ("the one nearer to you", g.closest_to_robot(g.cat("chair", "wood")))]),
        ("B", ["colour", "closest-to-you", "terse"], [
            ("blue chair", g.cat("chair", "blue")),
            ("closest one", g.closest_to_robot(g.cat("chair", "blue")))]),
        ("A", ["with", "colour-anchor"], [
            ("Go to the counter with the red bottle on it.", g.supports(g.cat("counter"), g.cat("bottle", "red")[0]))]),
        ("A", ["on", "shape-anchor"], [
            ("Go to the mug on the round table.", sorted(m for t in round_t for m in g.on(mugs, t)))]),
        ("A", ["closest-to", "tv"], [("go to the plant closest to the TV", g.nearest(g.cat("potted plant"), "tv1"))]),
        ("A", ["colour", "closest-to", "tv"], [("Go to the red chair closest to the TV.", g.nearest(g.cat("chair", "red"), "tv1"))]),
        ("B", ["colour", "closest-to-you"], [
            ("Go to the black backpack", g.cat("backpack", "black")),
            ("the one closest to you", g.closest_to_robot(g.cat("backpack", "black")))]),
        ("B", ["looking-for", "colour", "on", "shape-anchor"], [
            ("I'm looking for a mug.", mugs),
            ("The red one on the round table.",
             sorted(m for t in round_t for m in g.on(g.cat("mug", "red"), t)))]),
        ("B", ["take", "colour", "on"], [
            ("Take the yellow cup to the kitchen.", g.cat("cup", "yellow")),
            ("The one on the counter.", sorted(c for k in g.cat("counter") for c in g.on(g.cat("cup", "yellow"), k)))]),
        ("A", ["colour", "gray"], [("Go to the gray chair.", g.cat("chair", "gray"))]),
        ("B", ["negation", "colour"], [
            ("go to the trash can", g.cat("trash can")),
            ("not the gray one", sorted(set(g.cat("trash can")) - set(g.cat("trash can", "gray")))),
            ("the one closest to the TV", g.nearest(sorted(set(g.cat("trash can")) - set(g.cat("trash can", "gray"))), "tv1"))]),
    ]


WRITERS = {"meeting2": meeting2, "lobby": lobby, "workshop": workshop, "classroom": classroom, "cafeteria": cafeteria}


def build() -> list[dict]:
    maps = build_maps()
    (HERE / "maps").mkdir(exist_ok=True)
    items = []
    for name, m in maps.items():
        (HERE / "maps" / f"{name}.json").write_text(json.dumps(m, indent=1) + "\n", encoding="utf-8")
        g = Geo(m)
        for k, (kind, tags, turns) in enumerate(WRITERS[name](g)):
            for text, exp in turns:
                assert exp and all(i in g.objs for i in exp), f"{name} {text!r}: {exp}"
            last = turns[-1][1]
            assert len(last) == 1, f"{name} {turns[-1][0]!r} ends with {last}"
            items.append({"id": f"{name}-{k + 1:02d}", "map": f"maps/{name}.json", "type": kind, "tags": tags,
                          "turns": [{"text": t, "candidates": sorted(e)} for t, e in turns],
                          "target": last[0]})
    return items


if __name__ == "__main__":
    items = build()
    with (HERE / "corpus.jsonl").open("w", encoding="utf-8") as f:
        for it in items:
            f.write(json.dumps(it) + "\n")
    print(len(items), "dialogues,", sum(len(it["turns"]) for it in items), "turns")
