"""What this robot can be told: a domain corpus sampled from the map and the parser's vocabulary.

    sentences = domain_corpus(ObjectMap.load("objects.json"))   # ~8000 lowercase sentences

The corpus feeds the domain language model (``lm.py``). It is sampled from templates over the
map's categories, colours and ids and the parser's own tables (``ambinav.language.lexicon``:
relations, positions, superlatives, adjectives, ordinals, numbers, synonyms, corrections) plus
actions and times, so it changes when the map changes and never needs the test dialogues.
Everyday phrasings get more weight than rare ones, so the model prefers "next to the door" to
"in back of the door" while still allowing both.
"""

from __future__ import annotations

import random
import re

from ambinav.language import lexicon as lx
from ambinav.mapping.objectmap import ObjectMap

NUMBER_WORDS = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
                "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
                "eighteen", "nineteen", "twenty", "thirty", "forty", "fifty", "sixty", "seventy",
                "eighty", "ninety"]

# (phrase, weight): the common way of saying a thing first and heaviest.
ACTIONS = [("go to", 8), ("please go to", 3), ("take me to", 2), ("navigate to", 2), ("find", 3),
           ("help me find", 1), ("drive to", 1), ("move to", 1), ("head to", 1), ("head over to", 1),
           ("go over to", 1), ("bring me", 2), ("get me", 1), ("fetch", 1), ("check", 1),
           ("look at", 1), ("clean", 1), ("wipe", 1), ("open", 0.3), ("close", 0.3), ("turn on", 1),
           ("turn off", 1), ("show me", 1), ("come to", 1), ("approach", 1), ("visit", 1),
           ("i want you to go to", 1), ("can you go to", 1), ("could you go to", 1), ("take", 1),
           ("walk to", 0.5), ("get to", 0.5), ("reach", 0.5), ("locate", 0.5), ("look for", 1),
           ("search for", 0.5), ("where is", 1), ("point to", 0.5), ("grab", 0.5), ("carry", 0.5),
           ("move", 0.5), ("put", 0.5), ("deliver", 0.5), ("hand me", 0.5), ("give me", 0.5),
           ("tidy", 0.5), ("dust", 0.3), ("vacuum", 0.3), ("wash", 0.3), ("shut", 0.5),
           ("switch on", 0.5), ("switch off", 0.5), ("inspect", 0.5), ("examine", 0.3),
           ("have a look at", 0.5), ("take a look at", 0.5), ("lead me to", 0.3), ("guide me to", 0.3)]
# "switch the lamp off": a verb whose particle follows the object
SPLIT_ACTIONS = [("turn", "on"), ("turn", "off"), ("switch", "on"), ("switch", "off")]
OPENERS = [("", 20), ("please", 3), ("hmm", 1), ("okay", 1), ("ok", 1), ("robot", 1), ("hey robot", 1),
           ("now", 1), ("well", 1), ("so", 1), ("and", 1), ("no", 1), ("yes", 1), ("actually", 1),
           ("sorry", 1), ("oh", 1)]
LEADS = [("", 20), ("i mean", 4), ("i meant", 1), ("it is", 2), ("its", 1), ("it should be", 1),
         ("it needs to be", 1), ("i want", 1), ("i need", 1), ("i think", 1), ("no", 2), ("hmm", 1),
         ("hmm i mean", 1), ("well", 1), ("actually", 1), ("and", 1), ("also", 1), ("it is also", 1),
         ("the one that is", 1), ("which is", 1), ("yes", 1)]
COMMON_RELATIONS = {"next to": 6, "by": 5, "near": 4, "beside": 3, "closest to": 6, "nearest to": 3,
                    "farthest from": 3, "furthest from": 1, "on": 5, "under": 2, "in front of": 5,
                    "behind": 4, "left of": 2, "right of": 2, "to the left of": 3, "to the right of": 3,
                    "facing": 3, "at the end of": 3, "at the head of": 1, "opposite": 1, "across from": 1,
                    "with": 2, "between": 2, "far from": 1, "away from": 1, "close to": 2, "at": 1,
                    "against": 1, "on top of": 1, "at the corner of": 1, "above": 1}
COMMON_POSITIONS = {"on the left": 6, "on the right": 6, "in the middle": 4, "in the center": 1,
                    "on your left": 1, "on your right": 1, "on my left": 1, "on my right": 1,
                    "in the front": 1, "at the back": 1, "in the corner": 1, "at the end": 1}
COMMON_SUPERLATIVES = {"closest": 4, "nearest": 2, "farthest": 2, "biggest": 2, "largest": 1,
                       "smallest": 2, "tallest": 2, "highest": 1, "lowest": 1, "shortest": 1,
                       "leftmost": 1, "rightmost": 1, "longest": 1}
VIEWERS = [("you", 4), ("me", 3), ("the robot", 1), ("us", 1)]
LANDMARKS = ["door", "window", "wall", "whiteboard", "table", "corner", "entrance"]
ANSWERS = [("yes", 4), ("no", 3), ("yes that one", 3), ("yes please", 1), ("exactly", 1),
           ("correct", 1), ("thats right", 1), ("that one", 2), ("the first one", 1),
           ("the second one", 1), ("the third one", 1), ("the last one", 1), ("neither", 1),
           ("none of them", 1), ("the other one", 2), ("no the other one", 3), ("not that one", 2)]
TIMES = [("now", 3), ("right now", 1), ("tomorrow", 2), ("tomorrow morning", 2), ("this afternoon", 1),
         ("tonight", 1), ("this evening", 1), ("later", 1), ("at noon", 1), ("in an hour", 1),
         ("in half an hour", 1), ("in {n} minutes", 3), ("in {n} hours", 1), ("at {h} pm", 3),
         ("at {h} am", 2), ("at {h} oclock", 1), ("at {h} thirty", 1), ("at {h}", 1)]
# Determiners: people say "the"; "that window" is rare in a request and easily misheard for "the".
DETS = [("the", 12), ("a", 2), ("that", 0.3), ("this", 0.3), ("my", 0.2)]
ANCHOR_DETS = [("the", 20), ("a", 1), ("that", 0.2)]
ONE_OF = [("one of the", 3), ("any of the", 1), ("either of the", 0.5)]
COMPARATIVES = [("nearer", 2), ("closer", 2), ("farther", 1), ("further", 1), ("bigger", 1), ("smaller", 1),
                ("taller", 1), ("higher", 1), ("lower", 1), ("longer", 0.5), ("left", 1), ("right", 1),
                ("other", 2)]
SIZES = ["high", "tall", "low", "short", "big", "large", "small", "little", "long", "wide", "narrow"]


def spoken_id(oid: str) -> str:
    """How an id is said: ``chair7`` -> ``chair seven``, ``C11n`` -> ``c eleven n``, ``c8`` -> ``c eight``."""
    parts = re.findall(r"[a-z]+|\d+", oid.lower())
    return " ".join(number_to_words(int(p)) if p.isdigit() else p for p in parts)


def number_to_words(n: int) -> str:
    """``27`` -> ``twenty seven``; numbers of 1000 and more digit by digit."""
    if n < 20:
        return NUMBER_WORDS[n]
    if n < 100:
        tens, ones = divmod(n, 10)
        return NUMBER_WORDS[18 + tens] + ("" if ones == 0 else " " + NUMBER_WORDS[ones])
    if n < 1000:
        h, rest = divmod(n, 100)
        return NUMBER_WORDS[h] + " hundred" + ("" if rest == 0 else " " + number_to_words(rest))
    return " ".join(number_to_words(int(d)) for d in str(n))


def _pick(rng: random.Random, items) -> str:
    """A weighted choice from ``[(phrase, weight)]``, a dict ``{phrase: weight}`` or a plain list."""
    items = list(items.items()) if isinstance(items, dict) else list(items)
    if isinstance(items[0], str):
        return rng.choice(items)
    return rng.choices([p for p, _ in items], weights=[w for _, w in items])[0]


def _weighted(common: dict[str, int], every, rare: float = 0.05) -> list[tuple[str, float]]:
    """The common phrases with their weights, every other phrase of the parser with a small one."""
    out = dict(common)
    for p in every:
        out.setdefault(p, rare)
    return list(out.items())


class _Sampler:
    """Random sentences over one map's words; one method per kind of turn."""

    def __init__(self, omap: ObjectMap | None, seed: int):
        self.rng = random.Random(seed)
        objs = omap.objects if omap else []
        cats = sorted({o.category for o in objs}) or ["chair", "table", "sofa", "window", "door", "cup"]
        said = {c: 6.0 for c in cats}
        for word, alts in lx.SYNONYMS.items():  # "seat" for a chair, "couch" for a sofa
            if any(a in cats for a in alts) and word not in said:
                said[word] = 1.0
        self.nouns = list(said.items())
        self.anchors = [(c, 3.0) for c in cats] + [(w, 2.0) for w in LANDMARKS if w not in said]
        colours = sorted({o.color for o in objs if o.color})
        # other colour words stay possible but rare; phrases ("light colored") would crowd out nouns
        self.colours = [(c, 4.0) for c in colours] + [(c, 0.2) for c in lx.COLORS
                                                      if c not in colours and " " not in c]
        self.ids = [spoken_id(o.id) for o in objs]
        self.relations = _weighted(COMMON_RELATIONS, lx.RELATIONS)
        self.positions = _weighted(COMMON_POSITIONS, lx.POSITIONS)
        self.supers = _weighted(COMMON_SUPERLATIVES, lx.SUPERLATIVES)
        self.adjs = [(a, 2.0) for a in SIZES] + [(a, 0.1) for a in lx.ADJECTIVES if a not in SIZES]
        self.ordinals = [(o, 3.0 if i < 4 else 1.0) for i, o in enumerate(lx.ORDINAL_NAMES)] + [("last", 2.0)]

    def pick(self, items) -> str:
        return _pick(self.rng, items)

    def p(self, prob: float) -> bool:
        return self.rng.random() < prob

    def noun(self, plural: bool = False) -> str:
        n = self.pick(self.nouns)
        return lx.plural(n) if plural and not n.endswith("s") else n

    def modifier(self) -> str:
        r = self.rng.random()
        if r < 0.45:
            return self.pick(self.colours)
        if r < 0.75:
            return self.pick(self.adjs)
        if r < 0.9:
            return self.pick(self.supers)
        return f"{self.pick(self.colours)} {self.pick(self.adjs)}"

    def anchor(self) -> str:
        if self.p(0.12):
            return self.pick(VIEWERS)
        mod = f"{self.pick(self.colours)} " if self.p(0.1) else ""
        return f"{self.pick(ANCHOR_DETS)} {mod}{self.pick(self.anchors)}"

    def relation(self) -> str:
        rel = self.pick(self.relations)
        if lx.RELATIONS.get(rel) == "between":
            return f"{rel} the {self.pick(self.anchors)} and the {self.pick(self.anchors)}"
        return f"{rel} {self.anchor()}"

    def qualifier(self) -> str:
        """What follows a noun: a relation, a position, both, or a clause."""
        r = self.rng.random()
        if r < 0.55:
            out = self.relation()
            if self.p(0.15):
                out += f" and {self.relation()}"
            return out
        if r < 0.8:
            return self.pick(self.positions)
        if r < 0.9:
            return f"{self.pick(['that is', 'which is', 'thats'])} {self.relation()}"
        return f"{self.pick(self.supers)} to {self.anchor()}"

    def np(self) -> str:
        det = self.pick(DETS)
        mod = f"{self.modifier()} " if self.p(0.35) else ""
        if self.p(0.08):
            return f"{self.pick(['the', 'all the'])} {mod}{self.noun(plural=True)}"
        if self.p(0.08):
            return f"the {self.pick(self.ordinals)} {mod}{self.noun()}"
        return f"{det} {mod}{self.noun()}"

    def time(self) -> str:
        t = self.pick(TIMES)
        return t.format(n=self.pick([(w, 1) for w in NUMBER_WORDS[1:21]] + [("thirty", 2), ("forty", 1)]),
                        h=self.pick([(w, 1) for w in NUMBER_WORDS[1:13]]))

    def command(self) -> str:
        parts = [self.pick(OPENERS)]
        if self.p(0.08):
            parts.append(self.time())
        if self.p(0.02):
            verb, particle = self.rng.choice(SPLIT_ACTIONS)
            parts += [verb, self.np(), particle]
        else:
            parts += [self.pick(ACTIONS), self.np()]
        if self.p(0.55):
            parts.append(self.qualifier())
        if self.p(0.06):
            parts.append(f"to the {self.pick([(p, 1) for p in lx.PLACES] + [(c, 2) for c, _ in self.anchors])}")
        if self.p(0.05):
            parts.append(self.time())
        if self.p(0.06):
            parts.append(self.pick(["please", "thanks", "thank you", "now"]))
        return " ".join(parts)

    def follow_up(self) -> str:
        lead = self.pick(LEADS)
        r = self.rng.random()
        if r < 0.35:
            body = f"the {self.modifier()} {self.pick([('one', 6), ('ones', 1)])}"
            if self.p(0.3):
                body += f" {self.qualifier()}"
        elif r < 0.65:
            body = f"the {self.pick([('one', 8), ('ones', 1)])} {self.qualifier()}"
        elif r < 0.8:
            body = f"{self.pick(['a', 'the'])} {self.modifier()} {self.noun()}"
        elif r < 0.9:
            body = f"the {self.pick(self.ordinals)} {self.pick([('one', 3), (self.noun(), 2)])}"
            body += " " + self.pick([("from the left", 3), ("from the right", 3), ("", 3),
                                     (f"from the {self.pick(self.anchors)}", 2),
                                     (self.pick(self.positions), 1)])
        else:
            body = f"{self.pick(['not', 'not the', 'no not the'])} {self.modifier()} {self.pick(['one', 'ones'])}"
        return f"{lead} {body}"

    def answer(self) -> str:
        """Short answers to the robot's question: "purple", "the mug please", "one of the blue ones"."""
        r = self.rng.random()
        if r < 0.2:
            body = self.noun()
        elif r < 0.35:
            body = f"{self.pick(self.colours)} {self.noun()}" if self.p(0.6) else f"{self.pick(self.adjs)} {self.noun()}"
        elif r < 0.5:
            body = self.pick(self.colours) if self.p(0.7) else self.pick(self.adjs)
        elif r < 0.6:
            body = f"{self.pick(['the', 'a'])} {self.noun()}"
        elif r < 0.72:
            body = f"{self.pick(ONE_OF)} {self.modifier()} {self.pick([('ones', 3), (self.noun(plural=True), 1)])}"
        elif r < 0.84:
            body = (f"the {self.pick([('one', 3), (self.noun(), 1)])} {self.pick(['that is', 'thats', 'which is'])} "
                    f"{self.pick(self.colours) if self.p(0.6) else self.pick(self.adjs)}")
        elif r < 0.92:
            body = f"the {self.pick(COMPARATIVES)} one"
        else:
            body = f"{self.pick(['whichever is', 'whichever', 'the one'])} {self.pick(self.supers)} to {self.anchor()}"
        lead = self.pick([("", 10), ("um", 1), ("uh", 1), ("er", 0.5), ("oh", 0.5), ("i mean", 1), ("a", 1)])
        return f"{lead} {body} {self.pick([('', 10), ('please', 2), ('thanks', 1), ('thank you', 0.5)])}"

    def counted(self) -> str:
        """Groups named by number: "between the two red ones", "the other two", "both tables"."""
        group = f"{self.pick([('the two', 4), ('both', 1), ('the other two', 1), ('the three', 1)])} "
        group += f"{self.modifier() + ' ' if self.p(0.5) else ''}{self.pick([('ones', 2), (self.noun(plural=True), 2)])}"
        return f"{self.pick([('the one', 3), (self.np(), 2)])} {self.pick(['between', 'next to', 'near', 'in front of'])} {group}"

    def short(self) -> str:
        r = self.rng.random()
        if r < 0.45:
            return self.pick(ANSWERS)
        if r < 0.7 and self.ids:
            return f"{self.pick(['', '', 'go to', 'i mean', 'its', 'the one labeled', 'number'])} {self.pick([(i, 1) for i in self.ids])}"
        if r < 0.85:
            return f"{self.pick(['which', 'where is the', 'is it the'])} {self.noun()} {self.qualifier()}"
        return f"{self.pick(LEADS)} {self.pick(['the', 'a'])} {self.noun()} {self.qualifier()}"


def domain_corpus(omap: ObjectMap | None = None, n: int = 8000, seed: int = 0) -> list[str]:
    """Sentences a user could say to this robot about this map (lowercase words, no punctuation)."""
    s = _Sampler(omap, seed)
    kinds = [s.command] * 42 + [s.follow_up] * 36 + [s.answer] * 6 + [s.counted] * 2 + [s.short] * 14
    out = []
    for _ in range(n):
        text = s.rng.choice(kinds)()
        out.append(re.sub(r"\s+", " ", text).strip())
    return [t for t in out if t]


# How people answer "Do you mean A, B or C?": a choice as offered, shortened, or with a lead-in.
ANSWER_LEADS = [("", 12), ("i mean", 2), ("yes", 2), ("no", 2), ("the", 0), ("hmm", 1), ("um", 1),
                ("okay", 0.5), ("its", 1), ("i want", 0.5), ("no i mean", 1), ("yes please", 0.5)]
ANSWER_TAILS = [("", 12), ("please", 2), ("thanks", 0.5), ("thank you", 0.5)]


def _said(label: str) -> str:
    text = re.sub(r"[^\w\s']", " ", label.lower())
    return " ".join(spoken_id(w) if re.search(r"\d", w) else w for w in text.split())


def answer_forms(label: str) -> list[str]:
    """A choice's label and the short forms people give it: "a black one" -> "the black one", "black"."""
    if re.fullmatch(r"[a-z]+[_-]?\d+[a-z]?", label.lower().strip()):
        return [spoken_id(label)]  # a map id offered as the choice ("a1")
    said = _said(label)
    words = said.split()
    if not words:
        return []
    forms = [said]
    if words[0] in ("a", "an"):
        forms.append(" ".join(["the"] + words[1:]))
    if words[0] == "one":  # "one by t1" -> "the one by t1"
        forms.append(" ".join(["the"] + words))
    if len(words) == 3 and words[0] in ("a", "an", "the") and words[2] in ("one", "ones"):
        forms.append(words[1])  # "a black one" -> "black"
    if words[0] in ("the", "a", "an") and len(words) > 2 and words[1] == "one":
        forms.append(" ".join(words[2:]))  # "the one on the left" -> "on the left"
    return forms


ANSWER_SENTENCES = 5000  # beside the map's 8000; dev set WER 9.6 % with 600, 9.2 % with 2000, 8.6 % with 5000


def answer_sentences(labels: list[str], ids: list[str] = (), n: int = ANSWER_SENTENCES,
                     seed: int = 0) -> list[str]:
    """Sentences answering a question that offered ``labels`` about the candidates ``ids``.

    The domain model of one dialogue state: added to the map's corpus, they make the answers
    the robot just asked for likelier than other sentences, without ruling anything out.
    """
    forms = [f for label in labels for f in answer_forms(label)]
    forms += [f for i in ids for f in (spoken_id(i), f"go to {spoken_id(i)}", f"number {spoken_id(i)}")]
    if not forms:
        return []
    rng = random.Random(seed)
    out = []
    for k in range(n):
        body = forms[k % len(forms)]
        lead = _pick(rng, ANSWER_LEADS)
        if lead == "the":
            lead = ""
        out.append(" ".join(f"{lead} {body} {_pick(rng, ANSWER_TAILS)}".split()))
    return out
