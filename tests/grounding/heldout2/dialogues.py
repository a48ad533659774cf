"""The held-out dialogues: what people say, and what each turn means in geometry (build.py).

Each dialogue names a map and a list of turns ``(texts, rule)``. ``texts`` is one utterance or
a list of phrasings of it as different people would say it; dialogue variant k uses phrasing
k (modulo). ``rule(g, s)`` is the expected candidate set after the turn, from ``Geo`` g and
the set s after the previous turn (None before the first).
"""

from __future__ import annotations


def cat(*c):
    return lambda g, s: g.cat(*c)


def col(*c):
    return lambda g, s: g.color(s, *c)


def keep(pred):
    return lambda g, s: g.where(s, lambda a: pred(g, a))


def near(anchor, r=0.6):
    return lambda g, s: g.near(s, anchor, r)


def on(support):
    return lambda g, s: g.on(s, support)


def least(key, n=1):
    return lambda g, s: g.least(s, lambda a: key(g, a), n)


def most(key, n=1):
    return lambda g, s: g.most(s, lambda a: key(g, a), n)


def ids(*i):
    return lambda g, s: set(i)


def then(*rules):
    """Rules applied in order (one utterance carrying several constraints)."""
    def rule(g, s):
        for r in rules:
            s = r(g, s)
        return s
    return rule


def facing(target):
    return lambda g, s: g.facing(s, target)


LEFTMOST = most(lambda g, a: g.bearing(a))
RIGHTMOST = least(lambda g, a: g.bearing(a))
NEAREST_ME = least(lambda g, a: g.me(a))
FARTHEST_ME = most(lambda g, a: g.me(a))
TALLEST = most(lambda g, a: g.top(a))
LOWEST = least(lambda g, a: g.top(a))


def closest_to(anchor):
    return least(lambda g, a: g.d(a, anchor))


def farthest_from(anchor):
    return most(lambda g, a: g.d(a, anchor))


def behind_as_seen(anchor):
    """Farther from the viewer than the anchor and within 0.8 m of it sideways."""
    return keep(lambda g, a: g.me(a) > g.me(anchor) + 0.3 and abs(g.side(a) - g.side(anchor)) < 0.8
                and g.gap(a, anchor) < 0.6)


def before_as_seen(anchor):
    return keep(lambda g, a: g.me(a) < g.me(anchor) - 0.3 and abs(g.side(a) - g.side(anchor)) < 0.8
                and g.gap(a, anchor) < 0.6)


D = []


def dlg(map_, type_, *turns, tags=""):
    D.append({"map": map_, "type": type_, "turns": list(turns), "tags": tags})


# --- library: robot at the south wall looking north; left = west --------------------------------
L = "library"
dlg(L, "B", (["I need a chair.", "Could you go to a chair, please?", "uh, chair"], cat("chair")),
    (["the blue ones", "one of the blue ones", "I mean a blue one"], col("blue")),
    (["the one closer to you", "whichever's nearest to you", "the nearer one"], NEAREST_ME),
    tags="colour closest_viewer")
dlg(L, "A", (["could you go to the tall chair by the counter please",
              "I want the high chair next to the counter", "the bar chair at the counter, thanks"],
             then(cat("chair"), near("counter1"))), tags="height near")
dlg(L, "B", (["uh, take me to a chair", "Go to the chair.", "Chair, please."], cat("chair")),
    (["a red one", "like, the red one", "red"], col("red")),
    (["the one at the end of the white table", "the one sitting at the end of the white table",
      "at the end of the white table"], ids("chair5")), tags="colour end_of")
dlg(L, "B", (["Find the armchair.", "Go to the armchair", "Could you head over to the armchair?"],
             cat("armchair")),
    (["the one by the window", "the one that's next to the window", "the one near the windows"],
     near("window2", 0.9)), tags="near")
dlg(L, "A", (["I'd like to sit in the armchair on the left", "the armchair on your left please",
              "the left armchair"], then(cat("armchair"), LEFTMOST)), tags="left_view indirect")
dlg(L, "A", (["go to the table with the laptop on it", "the table that has a laptop on it",
              "the table with the laptop"], ids("table1")), tags="supporting")
dlg(L, "B", (["Go to the table.", "take me to a table", "I'm looking for the table"], cat("table")),
    (["the brown one", "the brown table", "no, the brown one"], col("brown")), tags="colour")
dlg(L, "B", (["Go to the bookshelf", "go to the bookcase", "Please go to the book shelf"],
             cat("bookshelf")),
    (["the short one", "the low one", "the smallest one"], LOWEST), tags="height superlative")
dlg(L, "A", (["the second bookshelf from the left", "go to the 2nd bookshelf from the left",
              "take me to the bookshelf second from the left"],
             then(cat("bookshelf"), ids("bookshelf2"))), tags="ordinal")
dlg(L, "A", (["walk over to the rightmost bookshelf", "the bookshelf furthest to the right",
              "the last bookshelf on the right"], then(cat("bookshelf"), RIGHTMOST)),
    tags="right_view ordinal")
dlg(L, "B", (["Go to the bin", "go to the trash can", "Go to the rubbish bin please"], cat("trash can")),
    (["the one near the door", "the one by the door", "the one that's closest to the door"],
     closest_to("door1")), tags="near synonym")
dlg(L, "A", (["find me the blue trash can", "the blue bin", "go to the blue garbage can"],
             then(cat("trash can"), col("blue"))), tags="colour synonym")
dlg(L, "B", (["head to the plant", "go to the potted plant", "the plant please"], cat("potted plant")),
    (["the taller one", "the tall one", "the bigger one"], TALLEST), tags="height multiword")
dlg(L, "B", (["Please go to the chair.", "chair", "go to a chair"], cat("chair")),
    (["the red one nearest the door", "a red one, the one closest to the door",
      "red, the one nearest to the door"], then(col("red"), closest_to("door1"))), tags="colour closest")
dlg(L, "A", (["go to the chair behind the brown table", "the chair on the far side of the brown table",
              "the chair that's behind the brown table"], then(cat("chair"), behind_as_seen("table1"))),
    tags="behind")
dlg(L, "A", (["the chair in front of the white table", "go to the chair in front of the white table",
              "the chair on this side of the white table"], then(cat("chair"), before_as_seen("table2"))),
    tags="in_front")
dlg(L, "B", (["Go to the lamp", "go to the lamp please", "Can you go to the lamp?"],
             cat("lamp", "floor lamp")),
    (["the one on the table", "the one standing on the table", "the desk lamp on the table"],
     on("table2")), tags="multiword on")
dlg(L, "A", (["go to the floor lamp", "the floor lamp, please", "the standing floor lamp"],
             cat("floor lamp")), tags="multiword")
dlg(L, "A", (["chair6", "go to chair6", "Chair6 please"], ids("chair6")), tags="id")
dlg(L, "A", (["take me to chair4", "go to chair4 please", "I need chair4"], ids("chair4")), tags="id")
dlg(L, "A", (["go to the screen on the counter", "the monitor on the counter", "the computer screen"],
             ids("monitor1")), tags="synonym on")
dlg(L, "B", (["pleese go to the chiar", "go to teh chair", "plz go to the chair"], cat("chair")),
    (["the blu one furthest from you", "the blue one farthest away from you",
      "a blue one, the furthest from you"], then(col("blue"), FARTHEST_ME)), tags="typo farthest")
dlg(L, "A", (["the grey bin", "go to the grey trash can", "grey rubbish bin please"],
             then(cat("trash can"), col("gray"))), tags="british colour")
dlg(L, "B", (["Go to a chair", "I want a chair", "go to the chair"], cat("chair")),
    (["not a red one", "not one of the red ones", "not red"], lambda g, s: s - g.color(s, "red")),
    (["not the black one either", "and not the black one", "not the black one"],
     lambda g, s: s - g.color(s, "black")),
    (["the one closer to me", "the nearest one to me", "the closer of the two"], NEAREST_ME),
    tags="negation closest_viewer")
dlg(L, "A", (["go to the blue chair nearest you", "the blue chair closest to you",
              "the nearest blue chair"], then(cat("chair"), col("blue"), NEAREST_ME)),
    (["actually, same thing but red", "same but red", "actually the red one closest to you"],
     then(cat("chair"), col("red"), NEAREST_ME)), tags="correction same_but")
dlg(L, "A", (["I'd like to sit on the chair at the brown table that faces the bookshelves",
              "a chair at the brown table, the one facing the bookshelves",
              "the chair at the brown table that faces the bookshelves"],
             then(cat("chair"), near("table1", 0.3), facing("bookshelf2"))), tags="facing near indirect")

# --- waiting room: robot by the entrance looking north; left = west --------------------------------
W = "waiting"
dlg(W, "B", (["Please go to the chair.", "go to a chair", "Chair please"], cat("chair")),
    (["the orange one", "the orange chair", "um, the orange one"], col("orange")), tags="colour")
dlg(W, "A", (["I'd like to sit on the black chair", "the black chair please", "go to the black seat"],
             then(cat("chair"), col("black"))), tags="colour indirect")
dlg(W, "B", (["Go to a chair", "take me to a chair", "Chair."], cat("chair")),
    (["a gray one", "a grey one", "one of the gray chairs"], col("gray")),
    (["the one in the middle", "the middle one", "the one in the centre"],
     lambda g, s: {g.ranked(s, lambda a: g.bearing(a))[1]}), tags="colour middle british")
dlg(W, "A", (["take me to the blue chair nearest the water cooler",
              "the blue chair closest to the water cooler", "the blue chair by the water cooler"],
             then(cat("chair"), col("blue"), closest_to("watercooler1"))), tags="closest multiword")
dlg(W, "B", (["Go to the gray chair", "go to a grey chair", "one of the gray chairs please"],
             then(cat("chair"), col("gray"))),
    (["the second one from the left", "second from the left", "the 2nd from the left"],
     lambda g, s: {list(reversed(g.ranked(s, lambda a: g.bearing(a))))[1]}), tags="ordinal")
dlg(W, "A", (["go to the couch", "go to the sofa", "take me to the settee"], cat("sofa")),
    tags="synonym")
dlg(W, "B", (["Find the chair facing the sofa", "a chair that faces the sofa", "the chairs facing the couch"],
             then(cat("chair"), facing("sofa1"))),
    (["the orange one", "orange", "the orange one please"], col("orange")), tags="facing colour")
dlg(W, "A", (["go to the cup on the coffee table", "the cup that's on the coffee table",
              "bring me the cup from the coffee table"], then(cat("cup"), on("coffeetable1"))),
    tags="on multiword")
dlg(W, "B", (["Go to the table.", "go to a table", "I want the table"], cat("coffee table", "side table")),
    (["the one with the lamp on it", "the one with a lamp on top", "the table holding the lamp"],
     ids("sidetable1")), tags="supporting multiword")
dlg(W, "B", (["go to the trash can", "go to the bin", "Trash can, please"], cat("trash can")),
    (["the one furthest from you", "the farther one", "the one far away from you"], FARTHEST_ME),
    tags="farthest")
dlg(W, "B", (["go to the plant", "go to the potted plant", "the plant"], cat("potted plant")),
    (["the small one next to the sofa", "the little one beside the sofa", "the small one by the couch"],
     then(LOWEST, near("sofa1"))), tags="size near")
dlg(W, "A", (["go to the bin next to the water cooler", "the trash can beside the water cooler",
              "the bin by the water cooler"], then(cat("trash can"), near("watercooler1"))),
    tags="near multiword")
dlg(W, "A", (["go to the black chair", "the black chair", "black chair please"],
             then(cat("chair"), col("black"))),
    (["sorry, I meant the orange one", "no wait, the orange one", "oops, the orange chair"],
     then(cat("chair"), col("orange"))), tags="correction")
dlg(W, "B", (["Go to the chair", "go to one of the chairs", "a chair"], cat("chair")),
    (["the one on the far right", "the rightmost one", "the one furthest to the right"], RIGHTMOST),
    tags="right_view")
dlg(W, "A", (["could you go to the green armchair in front of the telly?",
              "the armchair in front of the TV", "the green armchair facing the tv"],
             cat("armchair")), tags="british in_front")
dlg(W, "A", (["go to the monitor on the counter", "the computer screen on the reception counter",
              "the screen on the counter"], ids("monitor1")), tags="on synonym")
dlg(W, "B", (["go to the door", "the door please", "take me to a door"], cat("door")),
    (["the one on your right", "the one to your right", "the one over on the right"],
     least(lambda g, a: g.side(a))), tags="right_view")
dlg(W, "A", (["the chair closest to the lamp", "go to the chair nearest the lamp",
              "the chair that's nearest to the lamp"], then(cat("chair"), closest_to("lamp1"))),
    tags="closest")

# --- meeting room 1, seed 3: robot at the north-west, looking south-east at the long table -------
M = "meeting1_s3"
dlg(M, "B", (["go to the chair", "Please go to a chair.", "chair"], cat("chair")),
    (["the yellow one", "yellow", "the one that's yellow"], col("yellow")), tags="colour")
dlg(M, "A", (["the chair at the head of the table", "go to the chair at the end of the table",
              "the chair at the head of the big table"], ids("chair9")), tags="end_of")
dlg(M, "A", (["Go to the chair by the coffee table", "the chair next to the coffee table",
              "the chair near the coffee table"], then(cat("chair"), near("coffeetable1"))),
    tags="near multiword")
dlg(M, "B", (["go to the mug", "bring me the mug", "the mug please"], cat("mug")),
    (["a yellow one", "one of the yellow mugs", "yellow"], col("yellow")),
    (["the one further from you", "the farther one", "the one that's farther away"], FARTHEST_ME),
    tags="colour farthest")
dlg(M, "B", (["bring me the laptop", "go to the laptop", "laptop"], cat("laptop")),
    (["a black one", "the black one", "one of the black laptops"], col("black")),
    (["the one on your left", "the one to your left", "the left one from where you are"], LEFTMOST),
    tags="colour left_view")
dlg(M, "A", (["the cup on the coffee table", "go to the cup that's on the coffee table",
              "the cup sitting on the coffee table"], then(cat("cup"), on("coffeetable1"))), tags="on")
dlg(M, "B", (["go to the potted plant", "the plant", "go to a plant"], cat("potted plant")),
    (["the one on the cabinet", "the one on top of the cabinet", "the plant standing on the cabinet"],
     on("cabinet1")), tags="on")
dlg(M, "A", (["go to the biggest plant", "the largest plant", "the big plant"],
             then(cat("potted plant"), most(lambda g, a: float(g.o[a].size.prod())))), tags="size")
dlg(M, "A", (["go to the chair closest to the door", "the chair nearest the door",
              "the chair that's closest to the door"], then(cat("chair"), closest_to("door1"))),
    tags="closest")
dlg(M, "B", (["Go to the cup", "go to a cup", "cup please"], cat("cup")),
    (["the one that's on the big table", "one on the big table", "on the long table"], on("table1")),
    (["the white one", "white", "the white cup"], col("white")), tags="on colour")
dlg(M, "A", (["the chair farthest from you", "go to the chair furthest away from you",
              "the chair that's farthest from you"], then(cat("chair"), FARTHEST_ME)), tags="farthest")
dlg(M, "A", (["the laptop closest to the blue bottle", "go to the laptop nearest the blue bottle",
              "the laptop right by the blue bottle"], then(cat("laptop"), closest_to("bottle1"))),
    tags="closest")

# --- office, seed 7: robot in the middle looking west-south-west ----------------------------------
OF = "office_s7"
dlg(OF, "A", (["go to the orange chair", "the orange chair please", "orange chair"],
             then(cat("chair"), col("orange"))), tags="colour")
dlg(OF, "B", (["go to the chair", "a chair please", "Go to a chair."], cat("chair")),
    (["one of the purple ones", "a purple one", "purple"], col("purple")),
    (["the one closest to you", "the nearest one", "the one nearest to you"], NEAREST_ME),
    tags="colour closest_viewer")
dlg(OF, "A", (["go to the table with the lamp on it", "the table that has the lamp",
              "the table with a lamp"], ids("table3")), tags="supporting")
dlg(OF, "B", (["I'd like a chair at the table with the lamp on it",
              "a chair at the table that has a lamp", "a chair at the lamp table"],
             then(cat("chair"), near("table3", 0.4))),
    (["whichever is closer to you", "the closer one", "the one nearest you"], NEAREST_ME),
    tags="near supporting closest_viewer")
dlg(OF, "B", (["go to the monitor", "the screen", "go to a monitor"], cat("monitor")),
    (["the black one", "black", "the one that's black"], col("black")), tags="colour")
dlg(OF, "B", (["find the keyboard", "go to the keyboard", "keyboard"], cat("keyboard")),
    (["the white one", "white", "the white keyboard"], col("white")), tags="colour")
dlg(OF, "A", (["the gray bin furthest from you", "the grey bin farthest from you",
              "the gray trash can that's furthest away"],
             then(cat("trash can"), col("gray"), FARTHEST_ME)), tags="farthest colour")
dlg(OF, "B", (["go to the whiteboard", "the whiteboard", "go to a whiteboard"], cat("whiteboard")),
    (["the smallest one", "the small one", "the narrowest one"],
     least(lambda g, a: float(g.o[a].size[1]))), tags="size")
dlg(OF, "B", (["the laptop", "go to the laptop", "a laptop"], cat("laptop")),
    (["a silver one", "one of the silver ones", "silver"], col("silver")),
    (["the one on the table with the lamp", "on the lamp table", "one on the table with the lamp"],
     on("table3")),
    (["the one closer to the lamp", "nearer the lamp", "the one right next to the lamp"],
     closest_to("lamp1")), tags="colour on closest")
dlg(OF, "A", (["the chair next to the backpack", "go to the chair beside the backpack",
              "the chair by the backpack"], then(cat("chair"), closest_to("backpack1"))), tags="near")
dlg(OF, "B", (["the bottle", "go to the bottle", "a bottle"], cat("bottle")),
    (["the red one", "red", "the red bottle"], col("red")), tags="colour")
dlg(OF, "B", (["take me to the window", "go to a window", "window"], cat("window")),
    (["the gray one", "the grey one", "gray"], col("gray")), tags="colour british")
dlg(OF, "A", (["the plant on the table", "go to the potted plant on the table",
              "the plant that's on a table"], then(cat("potted plant"), keep(lambda g, a: g.o[a].center[2] > 0.6))),
    tags="on")
dlg(OF, "A", (["chair7", "go to chair7", "chair7 please"], ids("chair7")), tags="id")

# --- kitchen: robot at the south wall looking north at the counter; left = west -------------------
K = "kitchen"
MIDDLE = lambda g, s: {g.ranked(s, lambda a: g.bearing(a))[1]}  # noqa: E731  (of three)
dlg(K, "B", (["Go to the mug", "could you get me a mug", "mug please"], cat("mug")),
    (["the blue one between the red ones", "the one in the middle", "the one between the two red ones"],
     MIDDLE), tags="between middle")
dlg(K, "A", (["the mug between the two red mugs", "go to the mug that's between the red mugs",
              "fetch the mug sitting between the two red ones"], ids("mug2")), tags="between")
dlg(K, "B", (["Go to the cup", "I want a cup", "get me the cup"], cat("cup")),
    (["the one on the shelf", "the one up on the shelf above the counter", "the cup on the shelf"],
     on("shelf1")), tags="on above")
dlg(K, "B", (["go to the bowl", "find the bowl", "the bowl, please"], cat("bowl")),
    (["the one under the table", "the one on the floor under the table", "the bowl underneath the table"],
     ids("bowl1")), tags="under")
dlg(K, "A", (["fetch the bowl that's on the table", "the bowl on top of the table",
              "bring me the bowl from the table"], then(cat("bowl"), on("table1"))), tags="on")
dlg(K, "A", (["the bin next to the fridge", "go to the trash can beside the fridge",
              "the bin by the refrigerator"], then(cat("trash can"), near("fridge1"))), tags="near synonym")
dlg(K, "B", (["go to the bar stool", "go to a bar stool", "bar stool"], cat("bar stool")),
    (["the one nearer the fridge", "the one closer to the fridge", "whichever is nearest the fridge"],
     closest_to("fridge1")), tags="multiword closest")
dlg(K, "B", (["go to a chair", "Please go to the chair.", "chair"], cat("chair")),
    (["a blue one", "the blue ones", "blue"], col("blue")),
    (["the one on the far side of the table", "the one behind the table", "the one further away"],
     FARTHEST_ME), tags="colour behind")
dlg(K, "A", (["the chair closest to the window", "go to the chair nearest the window",
              "the chair nearest to the window"], then(cat("chair"), closest_to("window1"))), tags="closest")
dlg(K, "A", (["the red chair on the left", "the red chair on your left", "the left red chair"],
             then(cat("chair"), col("red"), LEFTMOST)), tags="left_view colour")
dlg(K, "A", (["the third mug from the left", "the 3rd mug from the left", "the mug third from the left"],
             then(cat("mug"), lambda g, s: {list(reversed(g.ranked(s, lambda a: g.bearing(a))))[2]})),
    tags="ordinal")
dlg(K, "A", (["the rightmost mug", "the mug furthest to the right", "the mug on the far right"],
             then(cat("mug"), RIGHTMOST)), tags="right_view")
dlg(K, "A", (["a mug, but not a red one", "the mug that isn't red", "any mug except the red ones"],
             then(cat("mug"), lambda g, s: s - g.color(s, "red"))), tags="negation")
dlg(K, "A", (["go to the blue chair nearest you", "the closest blue chair", "the blue chair closest to you"],
             then(cat("chair"), col("blue"), NEAREST_ME)),
    (["actually, the other blue one", "no, the other one", "not that one, the other blue chair"],
     ids("chair3")), tags="correction")

# --- lab: robot at the west end looking east along the benches; left = north --------------------
LB = "lab"
dlg(LB, "B", (["go to the microscope", "take me to a microscope", "microscope"], cat("microscope")),
    (["the one in the middle", "the middle one", "the one between the other two"], MIDDLE),
    tags="middle between")
dlg(LB, "A", (["the white microscope", "go to the white microscope", "the microscope that's white"],
             then(cat("microscope"), col("white"))), tags="colour")
dlg(LB, "A", (["the second closest microscope to you", "the microscope second nearest to you",
              "the second microscope from you"],
             then(cat("microscope"), least(lambda g, a: g.me(a), 2))), tags="ordinal")
dlg(LB, "A", (["the last microscope", "the microscope at the far end of the bench",
              "the microscope farthest from you"], then(cat("microscope"), FARTHEST_ME)),
    tags="ordinal farthest")
dlg(LB, "B", (["go to the lab bench", "go to a lab bench", "the lab bench"], cat("lab bench")),
    (["the one on your left", "the left one", "the one to your left"], LEFTMOST),
    tags="left_view multiword")
dlg(LB, "A", (["the laptop between the two monitors", "go to the laptop that's between the monitors",
              "the laptop in between the monitors"], then(cat("laptop"), ids("laptop1"))), tags="between")
dlg(LB, "B", (["go to the laptop", "a laptop", "find the laptop"], cat("laptop")),
    (["the one on the bench on your right", "the one on the right bench", "the one on the bench to your right"],
     on("bench2")), tags="on right_view")
dlg(LB, "B", (["go to an office chair", "go to the office chair", "office chair please"], cat("office chair")),
    (["a gray one", "a grey one", "one of the gray ones"], col("gray")),
    (["not the one nearer the fume hood", "not the one closer to the fume hood",
      "the one that's not next to the fume hood"], ids("oc3")), tags="negation multiword british")
dlg(LB, "B", (["go to the fire extinguisher", "the fire extinguisher", "find a fire extinguisher"],
              cat("fire extinguisher")),
    (["the one furthest from you", "the far one", "the one farthest away"], FARTHEST_ME),
    tags="multiword farthest")
dlg(LB, "B", (["go to the cabinet", "the cabinet please", "a cabinet"], cat("cabinet")),
    (["the one closer to the door", "the one nearest the door", "the one nearer to the door"], closest_to("door1")),
    tags="closest")
dlg(LB, "A", (["the black office chair closest to you", "the nearest black office chair",
              "the black office chair nearest to you"], then(cat("office chair"), col("black"), NEAREST_ME)),
    tags="closest_viewer multiword")
dlg(LB, "B", (["a chair at the bench with the microscopes", "a chair at the microscope bench",
              "one of the chairs at the bench with the microscopes"],
             then(cat("office chair"), near("bench1", 0.6))),
    (["the one closest to the middle microscope", "the one nearest the middle microscope",
      "the one by the middle microscope"], closest_to("microscope2")), tags="near supporting closest")

DIALOGUES = []
for d in D:
    n = max(len(t) if isinstance(t, list) else 1 for t, _ in d["turns"])
    for k in range(n):
        DIALOGUES.append({**d, "turns": [((t[k % len(t)] if isinstance(t, list) else t), r)
                                         for t, r in d["turns"]]})
