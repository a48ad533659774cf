"""The words the offline resolver knows: synonyms, plurals, numbers, colours, adjectives, relations.

    >>> singular("shelves"), number_word("third")
    ('shelf', (3, 'ordinal'))

Everything here is data plus a few pure functions; the map's own categories and attribute
values are added per map by ``ambinav.language.vocab.Vocabulary``.
"""

from __future__ import annotations

import re
from functools import lru_cache

# Said word -> categories it may mean, tried in order when the word itself is not a map category.
# ``desk`` <-> ``table`` is the configurable pair (``Vocabulary(desk_is_table=False)`` turns it off).
SYNONYMS: dict[str, tuple[str, ...]] = {
    "seat": ("chair", "office chair", "stool", "armchair"),
    "stool": ("bar stool", "chair"),
    "chair": ("armchair", "office chair", "stool", "bar stool"),
    "couch": ("sofa",),
    "settee": ("sofa",),
    "sofa": ("couch",),
    "bin": ("trash can",),
    "trash": ("trash can",),
    "trashcan": ("trash can",),
    "garbage can": ("trash can",),
    "rubbish bin": ("trash can",),
    "waste bin": ("trash can",),
    "wastebasket": ("trash can",),
    "dustbin": ("trash can",),
    "trash bin": ("trash can",),
    "screen": ("tv", "monitor"),
    "television": ("tv",),
    "tv": ("monitor",),
    "telly": ("tv",),
    "display": ("monitor", "tv"),
    "monitor": ("tv",),
    "computer": ("laptop", "monitor"),
    "notebook": ("laptop",),
    "mug": ("cup",),
    "cup": ("mug",),
    "glass": ("cup",),
    "plant": ("potted plant",),
    "flower": ("potted plant",),
    "flowers": ("potted plant",),
    "board": ("whiteboard",),
    "white board": ("whiteboard",),
    "blackboard": ("whiteboard",),
    "cupboard": ("cabinet",),
    "closet": ("cabinet", "wardrobe"),
    "wardrobe": ("closet", "cabinet"),
    "armoire": ("wardrobe", "closet"),
    "nightstand": ("night stand", "bedside table", "night table"),
    "night stand": ("nightstand", "bedside table"),
    "night table": ("nightstand", "bedside table"),
    "bedside table": ("nightstand", "night stand", "side table"),
    "bedside cabinet": ("nightstand", "bedside table"),
    "bedside": ("nightstand", "bedside table"),
    "dresser": ("chest of drawers",),
    "chest of drawers": ("dresser",),
    "drawers": ("dresser", "chest of drawers"),
    "rug": ("carpet", "mat"),
    "carpet": ("rug",),
    "mat": ("rug", "carpet"),
    "shelf": ("bookshelf", "cabinet"),
    "fridge": ("refrigerator",),
    "refrigerator": ("fridge",),
    "lamp": ("floor lamp",),
    "light": ("lamp", "floor lamp"),
    "shade": ("blind", "curtain"),
    "shades": ("blind", "curtain"),
    "blinds": ("blind",),
    "drape": ("curtain",),
    "entrance": ("door",),
    "exit": ("door",),
    "doorway": ("door",),
    "bag": ("backpack",),
    "rucksack": ("backpack",),
    "brolly": ("umbrella",),
    "printer": ("copier",),
    "projector screen": ("screen",),
    "schoolbag": ("backpack",), "school bag": ("backpack",), "knapsack": ("backpack",),
    "novel": ("book",), "textbook": ("book",), "flask": ("bottle",), "thermos": ("bottle",),
    "locker": ("cabinet",), "side table": ("coffee table", "nightstand", "table"),
    "end table": ("side table", "coffee table", "nightstand"), "teacup": ("cup", "mug"),
    "workstation": ("desk",), "macbook": ("laptop",), "pc": ("laptop", "computer", "monitor"),
    "houseplant": ("potted plant", "plant"), "house plant": ("potted plant", "plant"),
    "pot plant": ("potted plant", "plant"), "bookshelf": ("shelf", "bookcase"), "bookcase": ("bookshelf", "shelf"),
    "shelving": ("shelf", "bookshelf"), "shelving unit": ("shelf", "bookshelf"), "loveseat": ("sofa",),
    "waste basket": ("trash can",), "wastepaper basket": ("trash can",), "waste paper basket": ("trash can",),
    "recycling bin": ("trash can",), "litter bin": ("trash can",), "dry erase board": ("whiteboard",),
    "copier": ("printer",), "photocopier": ("printer", "copier"), "basin": ("sink",), "washbasin": ("sink",),
    "wash basin": ("sink",), "loo": ("toilet",), "wc": ("toilet",), "restroom": ("toilet",), "bath": ("bathtub",),
    "tub": ("bathtub",), "heater": ("radiator",), "radiator": ("heater",),
    "painting": ("picture",), "photo": ("picture",), "photograph": ("picture",), "poster": ("picture",),
    "artwork": ("picture", "painting"), "picture": ("painting", "poster", "photo"), "blind": ("curtain", "shade"),
    "curtain": ("blind",), "coat stand": ("coat rack",), "hat stand": ("coat rack",), "coat hanger": ("coat rack",),
    "beamer": ("projector",), "loudspeaker": ("speaker",), "telephone": ("phone",), "mobile phone": ("phone",),
    "cellphone": ("phone",), "cell phone": ("phone",), "carton": ("box",), "crate": ("box",),
    "cardboard box": ("box",), "cushion": ("pillow",), "pillow": ("cushion",),
    "floor lamp": ("lamp",), "table lamp": ("lamp",), "desk lamp": ("lamp", "table lamp"),
    "reading lamp": ("lamp", "floor lamp", "table lamp"), "standard lamp": ("floor lamp", "lamp"),
    "cooker": ("oven", "stove"),
    "stove": ("oven", "cooker"),
    "oven": ("stove", "cooker"),
    "range": ("oven", "stove"),
    "hob": ("stove", "oven", "cooker"),
    "worktop": ("counter",),
    # a table by its use is a table ("the reading table", "the study desk")
    "reading table": ("table",), "study table": ("table", "desk"), "work table": ("table", "desk"),
    "writing table": ("table", "desk"), "side desk": ("desk", "table"), "study desk": ("desk", "table"),
    "countertop": ("counter",),
    "work surface": ("counter",),
}
DESK_TABLE = {"desk": ("table",), "table": ("desk",)}

IRREGULAR_PLURALS = {
    "shelves": "shelf", "people": "person", "men": "man", "women": "woman", "children": "child",
    "knives": "knife", "leaves": "leaf", "feet": "foot", "teeth": "tooth", "mice": "mouse",
    "couches": "couch", "benches": "bench", "boxes": "box", "glasses": "glass", "dishes": "dish",
    "brushes": "brush", "sofas": "sofa", "bookshelves": "bookshelf", "cabinets": "cabinet",
}
_NOT_PLURAL = {"glass", "bus", "lens", "class", "grass", "blinds", "pants", "scissors", "is", "was",
               "this", "its", "us", "yes", "across", "plus", "thus", "has", "does", "chassis"}


def singular(word: str) -> str:
    """The singular of an English noun ('chairs' -> 'chair'); words that are not plurals pass through."""
    w = word.lower()
    if w in IRREGULAR_PLURALS:
        return IRREGULAR_PLURALS[w]
    if w in _NOT_PLURAL or len(w) <= 3 or not w.endswith("s") or w.endswith("ss"):
        return w
    if w.endswith("ies") and len(w) > 4:
        return w[:-3] + "y"
    if re.search(r"(ches|shes|xes|sses|zes)$", w):
        return w[:-2]
    return w[:-1]


@lru_cache(maxsize=1 << 16)  # ids recur in every sort of every turn
def natural_key(text: str) -> tuple:
    """Sort key reading digit runs as numbers: chair1, chair2, ..., chair10 (not chair1, chair10, chair2)."""
    return tuple((0, int(p), p) if p.isdigit() else (1, 0, p) for p in re.split(r"(\d+)", str(text)) if p)


def natural_sorted(ids) -> list[str]:
    """Ids in the order people count them (see natural_key)."""
    return sorted(ids, key=natural_key)


def count(n: int, noun: str) -> str:
    """'1 chair', '2 chairs', '0 chairs'."""
    return f"{n} {noun if n == 1 else plural(noun)}"


def plural(word: str) -> str:
    """The plural of a (possibly multi-word) category name: 'trash can' -> 'trash cans'."""
    head, _, last = word.rpartition(" ")
    for pl, sg in IRREGULAR_PLURALS.items():
        if sg == last:
            out = pl
            break
    else:
        if re.search(r"(s|x|z|ch|sh)$", last):
            out = last + "es"
        elif re.search(r"[^aeiou]y$", last):
            out = last[:-1] + "ies"
        else:
            out = last + "s"
    return f"{head} {out}" if head else out


NUMBERS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
           "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "a couple of": 2, "both": 2,
           "a pair of": 2, "several": 3, "a few": 3, "pair": 2, "couple": 2}
ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6, "seventh": 7,
            "eighth": 8, "ninth": 9, "tenth": 10, "eleventh": 11, "twelfth": 12, "last": -1,
            "final": -1, "second last": -2, "second to last": -2, "penultimate": -2,
            "next to last": -2, "last but one": -2, "third last": -3, "third to last": -3}
ORDINAL_NAMES = ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth",
                 "ninth", "tenth", "eleventh", "twelfth"]


def number_word(word: str) -> tuple[int, str] | None:
    """``(value, 'cardinal'|'ordinal')`` for 'two', '2', 'third', '3rd', 'last'; None otherwise."""
    w = word.lower()
    if w in ORDINALS:
        return ORDINALS[w], "ordinal"
    if w in NUMBERS:
        return NUMBERS[w], "cardinal"
    m = re.fullmatch(r"(\d{1,3})(st|nd|rd|th)?", w)
    if m:
        return int(m.group(1)), "ordinal" if m.group(2) else "cardinal"
    return None


def ordinal_name(i: int) -> str:
    """'first' for 1, ..., falling back to '9th'-style for large numbers."""
    if 1 <= i <= len(ORDINAL_NAMES):
        return ORDINAL_NAMES[i - 1]
    suffix = "th" if 10 <= i % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(i % 10, "th")
    return f"{i}{suffix}"


# Colour words -> the canonical colour a map stores; several may share one family.
COLORS = {
    "black": "black", "white": "white", "grey": "gray", "gray": "gray", "silver": "gray",
    "red": "red", "maroon": "red", "crimson": "red", "pink": "pink", "orange": "orange",
    "yellow": "yellow", "gold": "yellow", "golden": "yellow", "green": "green", "olive": "green",
    "blue": "blue", "navy": "blue", "teal": "blue", "cyan": "blue", "purple": "purple",
    "violet": "purple", "brown": "brown", "beige": "beige", "tan": "beige", "cream": "beige",
    "scarlet": "red", "ruby": "red", "burgundy": "red", "wine": "red", "cherry": "red",
    "charcoal": "gray", "slate": "gray", "graphite": "gray", "ivory": "white", "snow": "white",
    "khaki": "beige", "sand": "beige", "sandy": "beige", "camel": "beige", "rose": "pink", "salmon": "pink",
    "magenta": "pink", "fuchsia": "pink", "turquoise": "blue", "aqua": "blue", "azure": "blue", "cobalt": "blue",
    "indigo": "blue", "lime": "green", "emerald": "green", "mint": "green", "sage": "green", "amber": "yellow",
    "mustard": "yellow", "lemon": "yellow", "lilac": "purple", "lavender": "purple", "mauve": "purple",
    "plum": "purple", "chocolate": "brown", "walnut": "brown", "mahogany": "brown", "oak": "brown",
    "reddish": "red", "bluish": "blue", "blueish": "blue", "greenish": "green", "greyish": "gray", "grayish": "gray",
    "yellowish": "yellow", "brownish": "brown", "whitish": "white", "blackish": "black", "pinkish": "pink",
    "purplish": "purple", "orangey": "orange", "orangish": "orange",
    # metal finishes name the colour a camera sees of them ("the brass lamp")
    "brass": "yellow", "brassy": "yellow", "bronze": "brown", "copper": "orange", "coppery": "orange",
    "chrome": "gray", "steel": "gray", "metallic": "gray", "pewter": "gray",
    "wooden": "brown", "wood": "brown", "dark": "dark", "light": "light", "light colored": "light", "dark colored": "dark",
}
SHADE_WORDS = {"light", "dark", "pale", "bright", "deep", "navy", "sky", "baby", "royal", "off", "jet"}
# Colours a camera under indoor light confuses with each other (a navy chair named black): when
# nothing has the said colour, the resolver takes these, and says so.
COLOR_NEIGHBOURS = {
    "black": ("gray", "blue", "brown"), "gray": ("black", "white", "blue"), "white": ("gray", "beige"),
    "beige": ("white", "yellow", "brown"), "brown": ("orange", "red", "black", "beige"),
    "orange": ("brown", "yellow", "red"), "yellow": ("orange", "beige", "green"),
    "red": ("pink", "orange", "brown", "purple"), "pink": ("red", "purple"), "purple": ("blue", "pink", "red"),
    "blue": ("purple", "gray", "black", "green"), "green": ("blue", "yellow", "gray"),
}
DARK_COLORS = {"black", "gray", "brown", "blue", "purple", "red", "green"}
LIGHT_COLORS = {"white", "beige", "yellow", "pink", "gray", "orange"}

# Gradable adjectives: word -> (dimension, direction); +1 = the upper end of the dimension.
ADJECTIVES = {
    "big": ("size", 1), "large": ("size", 1), "huge": ("size", 1), "bigger": ("size", 1),
    "larger": ("size", 1), "giant": ("size", 1), "long": ("length", 1), "longer": ("length", 1),
    "small": ("size", -1), "little": ("size", -1), "tiny": ("size", -1), "smaller": ("size", -1),
    "short": ("height", -1), "shorter": ("height", -1), "low": ("height", -1), "lower": ("height", -1),
    "high": ("height", 1), "tall": ("height", 1), "higher": ("height", 1), "taller": ("height", 1),
    "wide": ("width", 1), "wider": ("width", 1), "narrow": ("width", -1), "narrower": ("width", -1),
    # the footprint's length over its width: a long top against a square one (round needs a shape)
    "rectangular": ("aspect", 1), "oblong": ("aspect", 1), "elongated": ("aspect", 1),
    "square": ("aspect", -1), "squared": ("aspect", -1),
}
SUPERLATIVES = {
    "biggest": ("size", 1), "largest": ("size", 1), "smallest": ("size", -1), "tiniest": ("size", -1),
    "tallest": ("height", 1), "highest": ("height", 1), "lowest": ("height", -1),
    "shortest": ("height", -1), "longest": ("length", 1), "widest": ("width", 1),
    "narrowest": ("width", -1),
    "closest": ("distance", -1), "nearest": ("distance", -1), "farthest": ("distance", 1),
    "furthest": ("distance", 1), "most distant": ("distance", 1), "farthest away": ("distance", 1),
    "furthest away": ("distance", 1), "farther away": ("distance", 1), "further away": ("distance", 1),
    # comparatives pick one of two the same way ("the one nearer the window")
    "nearer": ("distance", -1), "closer": ("distance", -1), "farther": ("distance", 1),
    "further": ("distance", 1), "far": ("distance", 1),
    "leftmost": ("lateral", 1), "left most": ("lateral", 1), "rightmost": ("lateral", -1),
    "right most": ("lateral", -1), "frontmost": ("depth", -1), "front most": ("depth", -1),
    "backmost": ("depth", 1), "rearmost": ("depth", 1),
}

# Relation phrases -> relation name. Longest match wins, so "on the left of" beats "on the left".
# "*_of" relations take an anchor; "pos_*" select among the candidates from the viewer.
RELATIONS = {
    "next to": "near", "right next to": "near", "beside": "near", "besides": "near", "by": "near",
    "near": "near", "nearby": "near", "near to": "near", "close to": "near", "close by": "near",
    "adjacent to": "near", "alongside": "near", "along": "near", "at": "near", "around": "near",
    "by the side of": "near", "at the side of": "near", "neighbouring": "near", "neighboring": "near",
    "beside of": "near", "sitting by": "near", "standing by": "near", "sits by": "near",
    "not far from": "near", "just by": "near", "just next to": "near", "against": "near",
    "closest to": "closest", "nearest to": "closest",
    "the closest to": "closest", "the nearest to": "closest", "most close to": "closest",
    "closer to": "closest", "nearer to": "closest",
    "farthest from": "farthest", "furthest from": "farthest", "farthest away from": "farthest",
    "furthest away from": "farthest", "the farthest from": "farthest", "most distant from": "farthest",
    "farther from": "farthest", "further from": "farthest", "further away from": "farthest",
    "farthest to": "farthest", "furthest to": "farthest",
    "far from": "far", "far away from": "far", "away from": "far", "not near": "far",
    "between": "between", "in between": "between", "in the middle of": "middle_of",
    "betwixt": "between",
    "on": "on", "on top of": "on", "upon": "on", "atop": "on", "resting on": "on", "lying on": "on",
    "sitting on": "on", "standing on": "on", "placed on": "on", "onto": "on",
    "sits on": "on", "is on": "on", "that is on": "on", "in": "in",
    "under": "under", "underneath": "under", "beneath": "under", "below": "below", "under neath": "under",
    "above": "above", "over": "above", "up above": "above",
    "supporting": "supports", "holding": "supports", "carrying": "supports", "with": "with",
    "that has": "with", "which has": "with", "having": "with",
    "in front of": "front_of", "before": "front_of", "ahead of": "front_of", "facing away from": "facing_away",
    "that faces away from": "facing_away", "which faces away from": "facing_away", "faces away from": "facing_away",
    "that is facing away from": "facing_away", "directly opposite": "opposite", "right opposite": "opposite",
    "directly across from": "opposite", "straight across from": "opposite", "over by": "near", "over near": "near",
    "over next to": "near", "over at": "near",
    "on its left": "left_side_of", "to its left": "left_side_of", "at its left": "left_side_of",
    "on its right": "right_side_of", "to its right": "right_side_of", "at its right": "right_side_of",
    "with its back to": "facing_away", "with its back towards": "facing_away", "with the back to": "facing_away",
    "its back to": "facing_away", "turned away from": "facing_away", "back towards": "facing_away",
    # having none of it: read as 'with', negated by the parser ("the table without a laptop")
    "without": "with", "doesnt have": "with", "does not have": "with", "dont have": "with", "do not have": "with",
    "that has no": "with", "which has no": "with", "has no": "with", "have no": "with", "with no": "with",
    "in the front of": "front_of", "right in front of": "front_of", "directly in front of": "front_of",
    "just in front of": "front_of", "opposite": "opposite", "opposite to": "opposite",
    "opposite of": "opposite", "across from": "opposite", "across the room from": "opposite",
    "behind": "behind", "in back of": "behind", "at the back of": "behind", "back of": "behind",
    "right behind": "behind", "directly behind": "behind", "just behind": "behind",
    "left of": "left_of", "to the left of": "left_of", "on the left of": "left_of",
    "on the left side of": "left_of", "to the left side of": "left_of", "at the left of": "left_of",
    "on the lefthand side of": "left_of", "on the left hand side of": "left_of",
    "right of": "right_of", "to the right of": "right_of", "on the right of": "right_of",
    "on the right side of": "right_of", "to the right side of": "right_of", "at the right of": "right_of",
    "on the righthand side of": "right_of", "on the right hand side of": "right_of",
    "facing": "facing", "facing towards": "facing", "facing toward": "facing", "looking at": "facing",
    "turned towards": "facing", "turned toward": "facing", "pointing at": "facing",
    "that faces": "facing", "which faces": "facing", "faces": "facing", "oriented towards": "facing",
    "at the end of": "end_of", "at the ends of": "end_of", "at the head of": "end_of",
    "at the foot of": "end_of", "at the far end of": "far_end_of", "at the other end of": "far_end_of",
    "at the near end of": "near_end_of", "at the nearer end of": "near_end_of", "at the close end of": "near_end_of",
    "at this end of": "near_end_of", "at the closer end of": "near_end_of", "at the end nearest you of": "near_end_of", "at the short side of": "end_of",
    "on the end of": "end_of", "at either end of": "end_of", "at one end of": "end_of",
    "at the corner of": "corner_of", "at a corner of": "corner_of", "on the corner of": "corner_of",
    "at the corners of": "corner_of", "in the corner of": "corner_of",
    "at the edge of": "edge_of", "on the edge of": "edge_of", "at the side of the": "near",
    "along the side of": "side_of", "at the long side of": "side_of", "on the side of": "side_of",
    "on the long side of": "side_of",
    # beyond or before an anchor as the viewer sees it
    "on the far side of": "far_side_of", "on the other side of": "far_side_of", "at the far side of": "far_side_of",
    "the far side of": "far_side_of", "beyond": "far_side_of", "across": "far_side_of",
    # round the back of it: behind as the anchor's front, or the viewer, says
    "round the back of": "behind", "around the back of": "behind", "round the back": "behind",
    "on the back side of": "behind", "at the rear of": "behind", "to the rear of": "behind",
    "round behind": "behind", "around behind": "behind",
    # "the toolbox on top" (of something), "a table with a lamp on top": on an anchor said before
    "on top": "on", "on the top": "on", "up on top of": "on",
    "on the near side of": "near_side_of", "on this side of": "near_side_of", "on our side of": "near_side_of",
    "this side of": "near_side_of", "on the nearer side of": "near_side_of", "at the near side of": "near_side_of",
}
# "on the left side of X", "the left-hand side of X": left of X *and* by it (its own side), not
# anywhere left of it across the room
for _side in ("left", "right"):
    for _pre in ("on the", "to the", "at the", "by the", "along the", "the", "", "on your", "on my"):
        for _mid in ("side", "hand side", "handside"):
            RELATIONS[f"{_pre} {_side} {_mid} of".strip()] = f"{_side}_side_of"
    for _pre in ("on the", "to the", "the"):
        RELATIONS[f"{_pre} {_side}hand side of"] = f"{_side}_side_of"
# Viewer-relative positions among the candidates (no anchor).
POSITIONS = {
    "on the left": "left", "to the left": "left", "at the left": "left", "on your left": "left",
    "on the left side": "left", "on the left hand side": "left", "on the lefthand side": "left",
    "left side": "left", "left one": "left", "on my left": "left", "to your left": "left",
    "on the right": "right", "to the right": "right", "at the right": "right", "on your right": "right",
    "on the right side": "right", "on the right hand side": "right", "on the righthand side": "right",
    "right side": "right", "right one": "right", "on my right": "right", "to your right": "right",
    "in the middle": "middle", "in the center": "middle", "in the centre": "middle",
    "at the center": "middle", "at the centre": "middle", "middle": "middle", "center": "middle",
    "centre": "middle", "central": "middle", "in between": "middle",
    "in the front": "front", "at the front": "front", "in front": "front", "up front": "front",
    "in the back": "back", "at the back": "back", "in the rear": "back", "at the rear": "back",
    "in the corner": "corner", "in a corner": "corner", "in the corners": "corner",
    "at the end": "end", "at the end of the row": "end", "at the edge": "end",
    # the near and far halves as the speaker sees them ("no, the one on this side")
    "on this side": "front", "on the near side": "front", "on the far side": "back", "on the closer side": "front",
    "on the far left": "left", "at the far left": "left", "to the far left": "left", "far left": "left",
    "on the very left": "left", "furthest left": "left",
    # the extreme of a row as the viewer sees it ("the one furthest to the right")
    "furthest to the right": "right", "farthest to the right": "right", "furthest on the right": "right",
    "farthest on the right": "right", "most to the right": "right", "furthest to the left": "left",
    "farthest to the left": "left", "furthest on the left": "left", "farthest on the left": "left",
    "most to the left": "left", "farthest right": "right", "farthest left": "left",
    "on the far right": "right", "at the far right": "right", "to the far right": "right",
    "far right": "right", "on the very right": "right", "furthest right": "right",
    # the one the viewer looks straight at: least off its heading
    "straight ahead": "ahead", "straight ahead of you": "ahead", "directly ahead": "ahead",
    "directly ahead of you": "ahead", "dead ahead": "ahead", "right ahead": "ahead", "right ahead of you": "ahead",
    "straight in front of you": "ahead", "straight on": "ahead", "ahead of you": "ahead", "ahead": "ahead",
}
# "to your right", "on my left", "furthest to your right": the speaker's own side is the viewer's
for _k, _v in list(POSITIONS.items()):
    if " the " in f" {_k} " and _v in ("left", "right"):
        for _who in ("your", "my", "our"):
            POSITIONS.setdefault(re.sub(r"\bthe\b", _who, _k, count=1), _v)
# Rows as the viewer sees them (a classroom's desks, a cafeteria's tables): "row:1" is the row
# nearest the viewer, "row:-1" the farthest.
_ROW_WORDS = {"front": 1, "first": 1, "nearest": 1, "closest": 1, "second": 2, "third": 3, "fourth": 4,
              "fifth": 5, "sixth": 6, "back": -1, "last": -1, "rear": -1, "farthest": -1,
              "furthest": -1, "second last": -2, "second to last": -2}
for _w, _k in _ROW_WORDS.items():
    for _pre in ("in the", "on the", "at the", "from the", "of the", ""):
        POSITIONS[f"{_pre} {_w} row".strip()] = f"row:{_k}"
POSITIONS.update({"in the middle row": "row:mid", "middle row": "row:mid", "in the center row": "row:mid"})

# Words for the viewer (the robot, and the speaker standing by it).
VIEWER_WORDS = {"you", "me", "us", "robot", "yourself", "myself", "here", "the robot", "where you are",
                "where i am", "where i stand", "where you stand"}
NEGATIONS = {"not", "except", "other than", "apart from", "but not", "rather than", "instead of",
             "excluding", "except for", "anything but", "isnt", "arent", "nor", "never", "no",
             "dont mean", "do not mean", "didnt mean", "did not mean", "wrong", "doesnt", "does not", "dont",
             "do not", "never mind", "nevermind", "forget it", "forget that", "scratch that", "none of",
             "neither of", "not any of", "non"}
# Said first, they turn the last answer down rather than negate what follows ("never mind, the red one")
INTERJECTIONS = {"never mind", "nevermind", "forget it", "forget that", "scratch that"}
# Words that carry no constraint; knowing them keeps them out of "not understood".
FILLERS = set("""
option options choice all every way
a an the please go to get me my i im i'm we you your yours it its it's is are was were be been
being do does did done can could would should will shall might may must want wanted wanna need
needs needed like liked love mean meant means think thought guess believe suppose actually really
just also too well so then now ok okay yes yeah yep hmm hm um uh er erm ah oh sorry hi hello hey
robot thanks thank and or of one ones that this these those which who what where there here
that's thats there's theres let lets let's us our ours help find look looking search see seen
show tell take bring fetch grab carry move drive head walk navigate come came visit reach
make sure kind sort bit little quite very rather some any other another same exactly precisely
finally first also again still though however but either neither one's ones one's its' by
towards toward into onto up down out about over for with at from as than if when while because
since until till thing things object objects item items stuff piece spot place position location
please, sir madam hmm, okay, right, correct yes, no, ah, cool great good fine sure alright
something someone whatever whichever picked pick choose chose chosen select selected mentioned
said say saying talk talking talked referring refer refers meaning spoke speaking regarding
actual particular specific specifically exact right, i'd id i've ive you're youre he she they
them him her his their theirs being have has had having located sitting standing placed put
kept lying stands sits lies set positioned one, also, which, that, to, is, seems seem seemed
looks looked appear appears appeared needs, should, must, also, so, really, definitely certainly
probably maybe perhaps possibly hopefully surely obviously clearly literally basically
wait oops whoops sorry, excuse pardon hang mistake my bad immediately directly
mind heading headed sit sitting wanna gonna gotta lemme kindly quickly slowly carefully
clean wipe open close shut switch turn check inspect examine tidy bring fetch deliver give hand
mr mrs ms miss dr prof professor mister throw toss dump chuck drop leave lay hang
situated mounted hanging hung installed attached parked leaning propped
""".split())
CORRECTIONS = {"no the other one": "other", "the other one": "other", "the other": "other",
               "other one": "other", "the others": "other", "the other ones": "other",
               "not that one": "not_that", "not this one": "not_that", "not those": "not_that",
               "not these": "not_that", "not that": "not_that", "not it": "not_that",
               "wrong one": "not_that", "thats wrong": "not_that", "that's wrong": "not_that",
               "not the one you said": "not_that", "not them": "not_that", "another one": "other",
               # an answer to "Do you mean A or B?" that turns all of them down
               "neither": "other", "neither of them": "other", "neither of those": "other", "none of them": "other",
               "none of those": "other", "none of these": "other", "not any of them": "other"}

# Everyday indoor nouns: a said noun from here that is not in the map is "not here", not "not understood".
KNOWN_NOUNS = set("""
chair office chair armchair stool bar stool bench sofa couch table desk coffee table dining table
side table nightstand bed shelf bookshelf bookcase cabinet cupboard drawer dresser wardrobe closet
door window wall floor ceiling corner whiteboard blackboard board screen tv television monitor
laptop computer keyboard mouse phone printer copier projector speaker lamp light floor lamp
plant potted plant flower vase clock picture painting poster mirror curtain blind shade rug carpet
mat pillow cushion blanket towel trash can bin basket box bag backpack suitcase umbrella coat
jacket hat helmet shoe bottle cup mug glass plate bowl kettle microwave oven stove fridge
refrigerator sink toilet bathtub shower fan heater radiator air conditioner piano guitar book
paper pen pencil marker eraser water dispenser vending machine coffee machine counter bar kitchen
bathroom bedroom hallway corridor room stairs elevator lift pillar column podium lectern stage
person man woman child dog cat ball toy bucket paint bucket fire extinguisher sign qr code
locker partition divider railing handrail socket router cable tray cart trolley ladder
""".split("\n"))
_PARTS = {"coffee", "machine", "dining", "side", "floor", "potted", "trash", "can", "air", "conditioner",
          "water", "dispenser", "vending", "fire", "extinguisher", "paint", "qr", "code", "office", "bar"}
KNOWN_NOUNS = {w.strip() for line in KNOWN_NOUNS for w in line.split() if w.strip()} - _PARTS | {
    "office chair", "bar stool", "coffee table", "dining table", "side table", "floor lamp",
    "potted plant", "trash can", "air conditioner", "water dispenser", "vending machine",
    "coffee machine", "fire extinguisher", "paint bucket", "qr code"}
# Places a robot is sent to ("to the kitchen") without being objects of the map.
PLACES = {"kitchen", "bathroom", "bedroom", "hallway", "corridor", "office", "lobby", "entrance",
          "reception", "hall", "room", "meeting room", "classroom", "cafeteria", "lab", "garage",
          "living room", "dining room", "toilet", "restroom", "balcony", "elevator", "lift", "stairs",
          "charging station", "dock", "home", "base"}
# Parts of the room itself an object stands on or against ("the toolbox on the floor", "the ones by the
# wall"): judged from heights and the room's outline, not looked up as objects
ROOM_PARTS = {"floor": "floor", "ground": "floor", "wall": "wall", "walls": "wall"}

# Chat spellings and slips read as the word meant (longer slips are matched by similarity).
SPELLINGS = {"pls": "please", "plz": "please", "teh": "the", "u": "you", "ur": "your", "thx": "thanks",
             "hte": "the", "adn": "and", "nd": "and", "n": "and", "r": "are", "cn": "can", "2nd": "second",
             "3rd": "third", "1st": "first", "nxt": "next", "lft": "left", "rght": "right",
             # short colour slips, too short for the similarity match
             "blu": "blue", "bleu": "blue", "grn": "green", "blk": "black", "wht": "white", "gry": "gray",
             "yelow": "yellow",
             # relation slips: short, or closer to another word than to the one meant ('neer' is no 'never')
             "nex": "next", "neer": "near", "nere": "near", "behing": "behind", "behnd": "behind",
             "infront": "in front", "infornt": "in front", "inbetween": "in between", "betwen": "between",
             "beween": "between", "ontop": "on top", "underneth": "underneath", "nexto": "next to",
             "nextto": "next to", "closeset": "closest", "clostest": "closest", "nearst": "nearest",
             "furthur": "further", "oposite": "opposite", "opposit": "opposite", "lef": "left"}


def known_words() -> set[str]:
    """Every word some table of this module knows, alone or inside a phrase."""
    tables = (SYNONYMS, NUMBERS, ORDINALS, COLORS, ADJECTIVES, SUPERLATIVES, RELATIONS, POSITIONS,
              VIEWER_WORDS, NEGATIONS, FILLERS, CORRECTIONS, KNOWN_NOUNS, PLACES, SHADE_WORDS)
    words = {w for t in tables for phrase in t for w in phrase.split()}
    words |= {w for alts in SYNONYMS.values() for phrase in alts for w in phrase.split()}
    return words | set(ORDINAL_NAMES) | {"one", "ones", "it", "that", "this", "them", "those", "these",
                                         "there", "and", "plus", "also", "but", "from", "of", "left",
                                         "right", "front", "back", "middle", "end", "rear", "door"}
