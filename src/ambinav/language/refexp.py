"""Referring-expression parsing: one turn -> a noun phrase tree of constraints, with anchors.

    q = parse("the chair next to the table with the laptop on it", Vocabulary.from_map(omap))
    q.np.categories, q.np.constraints[0].value, q.np.constraints[0].anchors[0].categories
    # ['chair'], 'near', ['table']   (and the table carries 'supports' -> laptop)

The parser is a tolerant left-to-right chunker, not a grammar: fillers are skipped, unknown
words are collected (they lower the confidence), relations attach to the nearest noun phrase
before them (right attachment) until "and" or a comma sends them back to the target. A turn
that takes back its first words ("by the laptop... no, I mean the green one") is read from
the words after; "X or Y" keeps Y in ``Query.alternatives``; an owner ("the teacher's desk")
reads as 'the' and is listed in ``Query.owners``.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field, replace

from ambinav.language import lexicon as lx
from ambinav.language.vocab import Token, Vocabulary

_WEAK_PREPOSITIONS = {"at", "on", "in", "over", "around", "along", "with", "by", "before", "from",
                      "upon", "onto", "against"}
_SELECTING_RELS = {"closest", "farthest"}
_DETERMINERS = {"the", "a", "an", "this", "that"}
_INVERSE = {"on": "supports", "near": "near", "under": "above", "above": "below", "below": "above",
            "supports": "on", "in": "supports"}
_OPENERS = {"no", "wait", "sorry", "hmm", "uh", "um", "oh", "ok", "okay", "well", "actually", "so", "and",
            "maybe", "probably", "perhaps", "i", "think", "guess", "mean", "meant", "just", "its", "it", "thats",
            "the", "one", "whichever", "is", "whichevers", "that", "which", "ones"}
_MODIFIERS = ("color", "adj", "style")
_POS_PREPS = {"on": "on", "at": "near", "in": "in", "by": "near"}
_LACKS = {"without", "doesnt have", "does not have", "dont have", "do not have", "that has no", "which has no",
          "has no", "have no", "with no"}
_AFTER_NO = {"the", "a", "an", "this", "that", "its", "it", "i", "wait", "sorry", "actually", "not", "no", "one",
             "thats", "im", "rather", "instead", "make"}
_ANY_OF = {"either", "any", "each", "some"}
_ON_TOP = {"on top", "on the top"}
_RIGHT_BY = {"just", "immediately", "directly", "right"}
_ADJACENT_RELS = {"left_of", "right_of", "front_of", "behind", "above", "below", "under", "near"}


@dataclass
class Constraint:
    """One property a referent must have. ``kind``: color, adj, style, rel, super, ord, pos, id."""

    kind: str
    value: object
    anchors: list[NP] = field(default_factory=list)
    negated: bool = False
    count: int | None = None
    order: object = None  # for ord: "listing", a side ("left", "front"...), or a (dim, dir) pair
    text: str = ""
    # a superlative said after an anchor's noun ("the stool next to the counter closest to you"):
    # attached to the anchor, but it may describe the target; the evaluator decides
    trailing: bool = False
    # an ordinal said with a side ("the last one on the right"): counted from that side's end
    at_side: bool = False
    # "right next to the cabinet": when nothing is within reach, the nearest one still is (the
    # selection said with it decides)
    soft: bool = False

    @property
    def selects(self) -> bool:
        """True for constraints that pick among the candidates (superlatives, ordinals, positions)."""
        if self.kind == "pos" and str(self.value).startswith("row:"):
            return False  # a row narrows like a filter: "the third desk in the second row"
        return self.kind in ("super", "ord", "pos") or (self.kind == "rel" and self.value in _SELECTING_RELS)


@dataclass
class NP:
    """A noun phrase: what it names (categories, ids, a pronoun, the viewer, a place) and its constraints."""

    categories: list[str] | None = None
    noun: str | None = None
    plural: bool = False
    missing: str | None = None  # a known noun the map does not have ("piano")
    ids: list[str] = field(default_factory=list)
    bad_ids: list[str] = field(default_factory=list)
    pronoun: bool = False
    ref: NP | None = None  # what a pronoun anchor refers to
    viewer: bool = False
    place: str | None = None
    one: bool = False
    count: int | None = None
    constraints: list[Constraint] = field(default_factory=list)
    definite: bool = False  # "the chair", "that one": one particular thing, not "a chair"
    anything: bool = False  # "something", "anything": an object of any kind ("the shelf with something on it")

    @property
    def has_head(self) -> bool:
        return bool(self.categories or self.ids or self.bad_ids or self.pronoun or self.viewer
                    or self.place or self.one or self.missing or self.anything)

    def describe(self) -> str:
        """The phrase roughly as said: 'the table', 'you'."""
        if self.viewer:
            return "you"
        if self.ids:
            return " and ".join(self.ids)
        name = self.noun or self.missing or self.place or ("thing" if self.anything else None) or \
            (self.ref.describe() if self.ref else "it")
        if self.ref is not None and self.pronoun:
            return self.ref.describe()
        return f"the {name}"


@dataclass
class Query:
    """A parsed turn."""

    text: str
    np: NP
    correction: str | None = None  # "other" | "not_that"
    leading_no: bool = False
    unknown: list[str] = field(default_factory=list)
    n_known: int = 0
    corrected: list[tuple[str, str]] = field(default_factory=list)  # (as typed, as read) for slips
    owners: list[str] = field(default_factory=list)  # "teacher" of "the teacher's desk": not judged
    self_corrected: str | None = None  # "the red one... no, the blue one": the part taken back
    alternatives: list[NP] = field(default_factory=list)  # "... or the beige one": any of them will do
    # "the red one, I mean the one by the vase" is read as both; this is the second alone, for when
    # both together name nothing (then the first words were taken back after all)
    retracted: NP | None = None
    retracted_text: str | None = None

    @property
    def confidence(self) -> float:
        """Share of content words understood (fillers excluded)."""
        total = self.n_known + len(self.unknown)
        return 1.0 if total == 0 else round(self.n_known / total, 3)


def parse(text: str, voc: Vocabulary, followup: bool = False) -> Query:
    """Parse one turn with the map's vocabulary. Never raises on any text.

    ``followup``: a reply to the robot's question, where a phrase that opens with a preposition
    or a comparative ("on the long table", "nearer the lamp") describes the candidates.
    """
    turn = _taken_back(text)
    if turn is not None:
        q = _corrected_parse(text, *turn, voc, followup)
        if q is not None:
            return q
    if isinstance(text, str) and " or " in text.lower():
        q = _either_parse(text, voc, followup)
        if q is not None:
            return q
    return _Parser(voc.tokenize(text), text, voc, followup).run()


_OR = re.compile(r"\s*,?\s+or\s+(?!rather\b|so\b|something\b|anything\b|not\b)", re.I)


_LIST_COMMA = re.compile(r"\s*,\s*")
_LIST_ITEM = re.compile(r"\s*(?:either\s+)?(?:the|a|an|one|that|this)\b", re.I)


def _either_parse(text: str, voc: Vocabulary, followup: bool) -> Query | None:
    """'the green armchair or the beige one', 'the chair by the door or the window': the first
    description, with the others as ``alternatives`` (any of them will do), or None."""
    parts = _OR.split(text)
    if len(parts) >= 2:
        listed = _LIST_COMMA.split(parts[0])
        if len(listed) > 1 and all(_LIST_ITEM.match(p) for p in listed):
            parts = listed + parts[1:]  # "the sofa, the armchair or the lamp": a list of three
    if len(parts) < 2 or len(parts) > 6 or len(text) > 400:
        return None
    first_text = re.sub(r"^\s*(either|whether)\s+", "", parts[0], flags=re.I)
    q = _Parser(voc.tokenize(first_text), first_text, voc, followup).run()
    if not (q.np.has_head or q.np.constraints) or q.np.ids:
        return None
    alts = []
    for part in parts[1:]:
        a = _Parser(voc.tokenize(part), part, voc, True).run()
        np_ = a.np
        if not (np_.has_head or np_.constraints) or np_.ids:
            return None
        anchors = [c.anchors[0] for c in q.np.constraints if c.anchors and c.anchors[0].has_head]
        other_kind = np_.categories and not set(np_.categories) & set(q.np.categories or [])
        if other_kind and anchors and (not np_.constraints or set(np_.categories) & set(anchors[-1].categories or [])):
            # "the chair by the door or the window": another anchor for the same relation
            alt = copy.deepcopy(q.np)
            last = [c for c in alt.constraints if c.anchors and c.anchors[0].has_head][-1]
            last.anchors[0] = np_
            np_ = alt
        elif not (np_.categories or np_.missing or np_.place) and q.np.categories:
            np_.categories, np_.noun = q.np.categories, q.np.noun  # "... or the beige one"
            np_.plural = np_.plural or q.np.plural
        alts.append(np_)
        q.unknown += a.unknown
        q.n_known += a.n_known
    if re.match(r"\s*(?:not|never|neither)\b", first_text, re.I) and all(
            a.constraints and not a.categories and all(c.kind in _MODIFIERS for c in a.constraints) for a in alts):
        # "not black or red": neither of them - each one more thing it is not
        for a in alts:
            q.np.constraints += [replace(c, negated=True) for c in a.constraints]
        alts = []
    q.text, q.alternatives = text, alts
    return q


# A speaker taking back what they just said inside one turn ("the one by the laptop... no, I mean
# the green one"): a strong marker anywhere after some words, a weak one only after a pause mark
_STRONG_BACK = r"no(?=\s+(?:the|a|an|that|this|its)\s)|never\s*mind|forget\s+that|forget\s+it|no[\s,.!]+wait|no[\s,.!]+i\s+mean[t]?|no[\s,.!]+sorry|sorry[\s,.!]+i\s+mean[t]?|i\s+mean[t]?|" \
    r"or\s+rather|scratch\s+that|make\s+that|actually[\s,.!]+no|oops|whoops|my\s+bad"
_TAKEN_BACK = re.compile(rf"(?:[.,;:!?\u2026\u2014-]+\s*|\s+)(?:{_STRONG_BACK})\b[\s,.!]*"
                         r"|(?:\.\.+|[,;:!?\u2026\u2014\u2013]|\s-+)\s*(?:no|wait|sorry|actually|rather)\b[\s,.!]*", re.I)


def _taken_back(text: str) -> tuple[str, str, str] | None:
    """(what was taken back, what replaces it, the marker) at the last marker with words on both
    sides, or None."""
    if not isinstance(text, str) or len(text) > 400:
        return None
    last = None
    for m in _TAKEN_BACK.finditer(text):
        before, after = text[:m.start()], text[m.end():]
        if re.search(r"[a-z0-9]", before, re.I) and re.search(r"[a-z0-9]", after, re.I):
            last = (before, after, m.group(0))
    return last


def _corrected_parse(text: str, before: str, after: str, marker: str, voc: Vocabulary,
                     followup: bool) -> Query | None:
    """The replacing words, of the kind the taken-back words named when they name none.

    A bare "I mean" explains rather than retracts ("the black chair, I mean the one by the
    window"): what it does not restate still holds.
    """
    first = _Parser(voc.tokenize(before), before, voc, followup).run()
    if not (first.np.has_head or first.np.constraints):
        return None  # "I mean the high one" after nothing: no words were taken back
    q = _Parser(voc.tokenize(after), after, voc, followup or first.np.has_head).run()
    if not (q.np.has_head or q.np.constraints):
        return None
    np_ = q.np
    no_kind = not (np_.categories or np_.ids or np_.missing or np_.place)
    if no_kind and first.np.categories:
        np_.categories, np_.noun = first.np.categories, first.np.noun
        np_.plural = np_.plural or first.np.plural
    # "the red chair at the left table, no wait, at the right table": a bare phrase (no "one",
    # no kind) replaces only what it restates; the red stays
    fragment = no_kind and not np_.pronoun and not np_.viewer \
        and not any(t.kind in ("one", "color", "adj", "style", "pron") for t in voc.tokenize(after))
    if no_kind and not first.np.ids and (fragment or re.fullmatch(
            r"[\s,.;:!?\u2026\u2014-]*i\s+mean[t]?[\s,.!]*", marker, re.I)):
        kept = [c for c in first.np.constraints if not any(_restates(c, n) for n in np_.constraints)]
        if kept:
            q.retracted = replace(np_, constraints=list(np_.constraints))  # if the two together name nothing
            q.retracted_text = before.strip()
            np_.constraints = kept + np_.constraints
        q.text, q.unknown = text, first.unknown + q.unknown
        if fragment:
            q.self_corrected = before.strip()  # taken back all the same, and said so
        return q
    q.text, q.self_corrected = text, before.strip()
    q.unknown = first.unknown + q.unknown
    return q


def _restates(old: Constraint, new: Constraint) -> bool:
    """True when ``new`` says again what ``old`` said: a colour a colour, a size a size, a place a place."""
    if old.kind in ("color", "style") or new.kind in ("color", "style"):
        return old.kind == new.kind
    if old.kind == new.kind == "adj":
        return old.value[0] == new.value[0]
    return old.kind == new.kind == "rel" or (old.selects and new.selects)


class _Parser:
    def __init__(self, tokens: list[Token], text: str, voc: Vocabulary | None = None, followup: bool = False):
        self.voc = voc
        self.followup = followup
        self.toks = tokens
        self.q = Query(text, NP())
        self.head = self.q.np
        self.anchor: NP | None = None  # the anchor NP being read
        self.open: Constraint | None = None  # the constraint the anchor belongs to
        self.pending: list[Constraint] = []
        self.neg: str | None = None
        self.last_anchor: NP | None = None
        self.prev_word = ""
        self.prev_sig = ""
        self.prep: str | None = None
        self.fronted: Constraint | None = None

    # -- helpers ---------------------------------------------------------------------------
    def cur(self) -> NP:
        return self.anchor if self.anchor is not None else self.head

    def owner(self) -> NP:
        """Who the next relation attaches to: the anchor just read (right attachment), else the target."""
        if self.anchor is not None and self.anchor.has_head and self.anchor.place not in lx.ROOM_PARTS:
            return self.anchor
        return self.head  # the floor and the walls stand in no relation: "on the floor under the table"

    def add(self, c: Constraint, np: NP | None = None) -> None:
        if self.neg:
            c.negated, self.neg = True, None
        np = np or self.cur()
        if np.has_head and not (c.kind in ("color", "adj", "style") and self.prev_word in _DETERMINERS):
            if c.kind in _MODIFIERS and np is self.anchor and self._clause_before(self.i):
                # "the stool next to workbench3 that isn't red": the clause may describe the stool;
                # the evaluator reads it both ways (see Evaluator.attach)
                c.trailing = True
            np.constraints.append(c)
        else:  # no noun yet, or a new phrase begins ("the table the green bottle is on")
            self.pending.append(c)

    def flush(self, np: NP) -> None:
        # "closest door ...": a selection waiting for its noun anchors that very noun - it
        # belongs to the target, never inside its own anchor (a loop)
        own = [c for c in self.pending if any(_contains(a, np) for a in c.anchors)] if np is not self.head else []
        np.constraints.extend(c for c in self.pending if not any(c is o for o in own))
        self.head.constraints.extend(own)
        self.pending = []

    def next_kind(self, i: int) -> str | None:
        for t in self.toks[i + 1:]:
            if t.kind not in ("filler", "poss"):
                return t.kind
        return None

    # -- main loop -------------------------------------------------------------------------
    def run(self) -> Query:
        q = self.q
        for i, t in enumerate(self.toks):
            self.i = i
            k = t.kind
            if k not in ("filler", "unknown", "comma"):
                q.n_known += 1
                if t.said is not None:
                    a_, b_ = t.said.split(), t.text.split()
                    q.corrected += [(a, b) for a, b in zip(a_, b_, strict=False) if a != b] if len(a_) == len(b_) \
                        else [(t.said, t.text)]  # "infront of" read as "in front of"
            handler = getattr(self, f"on_{k}", None)
            if handler is not None:
                handler(t, i)
            elif k == "unknown":
                q.unknown.append(t.text)
            self.prev_word = "the" if k == "poss" else t.text  # "the teacher's red chair": 'red' starts a phrase
            if k not in ("filler", "poss"):
                self.prev_sig = t.text
                if k not in _MODIFIERS:  # "the closest one to the blue bin": 'to' waits for the noun
                    self.prep = None
            elif t.text in ("to", "from"):
                self.prep = t.text
        target = self.head
        if self.pending:
            # Modifiers with no noun after them ("the red", "closest to it") belong to the target.
            self.flush(self.anchor if self.anchor is not None and self.anchor.has_head else target)
        if self.fronted is not None and not target.has_head:
            target.one = True
        _rewrite_with(target)
        _reduced_relative(target)
        _one_means_head(target, target)
        return q

    def on_comma(self, t: Token, i: int) -> None:
        if self.neg == "no" and not self.cur().constraints and not self.pending:
            self.q.leading_no, self.neg = True, None
        self.close_anchor()

    def on_and(self, t: Token, i: int) -> None:
        if (self.open is not None and self.open.value == "between" and len(self.open.anchors) == 1
                and self.anchor is not None and not self.anchor.has_head and self.pending
                and all(c.kind in _MODIFIERS for c in self.pending)):
            # "between the red and the black one": the first is a 'one' too
            self.anchor.one = True
            self.anchor.constraints += self.pending
            self.pending = []
        if (self.open is not None and self.open.value == "between" and len(self.open.anchors) == 1
                and self.anchor is not None and self.anchor.has_head):
            self.anchor = NP()
            self.open.anchors.append(self.anchor)
            return
        self.close_anchor()

    def close_anchor(self) -> None:
        if self.anchor is not None and self.pending:
            self.flush(self.anchor if self.anchor.has_head else self.head)
        if self.fronted is None:
            self.anchor, self.open = None, None

    def on_any(self, t: Token, i: int) -> None:
        np = self.cur()
        if np is self.anchor and not np.has_head:
            np.anything = True
            self.set_head(np, t)

    def on_poss(self, t: Token, i: int) -> None:
        self.q.owners.append(t.text)

    def on_neg(self, t: Token, i: int) -> None:
        nxt = self.toks[i + 1].text if i + 1 < len(self.toks) else ""
        opening = not self.head.constraints and not self.pending and self.anchor is None and not self.head.has_head
        if opening and (t.text in lx.INTERJECTIONS or t.text == "no" and (nxt in _AFTER_NO or nxt.startswith("the "))):
            # "no the beige one" (a transcript has no comma), "never mind, the green one": the
            # speaker turns the last answer down; nothing here is negated
            self.q.leading_no = True
            return
        if self.open is not None and self.open.kind == "rel" and self.anchor is not None \
                and not self.anchor.has_head and not self.anchor.constraints and self.prev_sig == self.open.text:
            self.open.negated = not self.open.negated  # "that has not a cup", "near no window"
            return
        if t.text.startswith("but") and self.anchor is not None and self.anchor.has_head:
            # "the stool nearest the fridge but not the red one": 'but' goes back to the target
            self.close_anchor()
        self.neg = "no" if t.text == "no" else "not"

    def on_corr(self, t: Token, i: int) -> None:
        if self.open is not None and self.open.value == "between" and self.anchor is not None \
                and not self.anchor.has_head:
            self.anchor.one = self.anchor.plural = True  # "between the other two": the rest of them
            return
        if i > 0 and self.toks[i - 1].text == "than" and t.value == "other":
            return  # "taller than the others": what the comparative is measured against, not "another one"
        self.q.correction = t.value
        if t.value == "not_that":
            self.neg = None

    def on_color(self, t: Token, i: int) -> None:
        if t.value == "light" and self.next_kind(i) not in ("cat", "one", "color", "adj", "noun"):
            cats = self.voc.category_for("light") if self.voc is not None else []
            if cats:
                self.on_cat(Token("cat", t.text, (cats, "light", False)), i)
            else:
                self.on_noun(Token("noun", t.text, ("light", False)), i)
            return
        self._prep_anchor()
        self.add(Constraint("color", t.value, text=t.text))

    def on_adj(self, t: Token, i: int) -> None:
        self._prep_anchor()
        self.add(Constraint("adj", t.value, text=t.text))

    def on_style(self, t: Token, i: int) -> None:
        self._prep_anchor()
        c = self.open
        if c is not None and c.value == "with" and self.anchor is not None and not self.anchor.has_head \
                and self.next_kind(i) not in ("cat", "noun", "one", "id"):
            # "the stool with four legs": what it has is its style, not a thing beside it
            owner = next((n for n in [self.head, *_all_anchors(self.head)] if c in n.constraints), self.head)
            owner.constraints.remove(c)
            self.anchor, self.open = None, None
            owner.constraints.append(Constraint("style", t.value, text=t.text))
            return
        self.add(Constraint("style", t.value, text=t.text))

    def on_ord(self, t: Token, i: int) -> None:
        self.add(Constraint("ord", t.value, order="listing", text=t.text))

    def on_num(self, t: Token, i: int) -> None:
        if self._one_of(i):
            self.head.plural, self.head.count = True, t.value  # "one of the two on the right": those two
            return
        if self.prev_sig == "of" or [x.text for x in self.toks[max(0, i - 2):i]] == ["of", "the"]:
            return  # "the closer of the two": how many there are to choose from, not how many to take
        nk = self.next_kind(i)
        if nk == "super":
            self.pending_count = t.value
        self._count = t.value
        np = self.cur()
        if not np.has_head:
            np.count = t.value

    def on_pos(self, t: Token, i: int) -> None:
        nxt = self.toks[i + 1] if i + 1 < len(self.toks) else None
        words = t.text.split()
        if nxt is not None and nxt.kind == "cat":
            if self.anchor is not None and not self.anchor.has_head:
                # "the one by the middle microscope": the position picks the anchor
                self.pending.append(Constraint("pos", t.value, text=t.text))
                return
            if self.anchor is None and len(words) >= 3 and words[0] in _POS_PREPS and words[1] == "the" \
                    and (self.head.has_head or self.followup):
                # "the one on the right bench": on [the right bench], the bench the position picks
                if not self.head.has_head:
                    self.head.one = True
                c = Constraint("rel", _POS_PREPS[words[0]], text=words[0])
                self.head.constraints.append(c)
                self.open_anchor(c)
                self.pending.append(Constraint("pos", t.value, text=" ".join(words[2:])))
                return
        for c in self.pending + self.head.constraints:
            if c.kind == "ord" and c.order == "listing" and not c.anchors and t.value in ("left", "right", "front", "back"):
                c.order, c.at_side = t.value, True  # "the second one on the left"
                return
        prev = self.toks[i - 1] if i else None
        if self.anchor is not None and self.anchor.plural and self.anchor.categories and prev is not None \
                and prev.kind == "cat" and t.value in ("left", "right") and re.search(r"\b(your|my|our)\b", t.text):
            # "a chair at the desks on your left": the speaker's side places the group of desks
            self.anchor.constraints.append(Constraint("pos", t.value, text=t.text))
            return
        if t.value == "ahead" and self.anchor is not None and self.anchor.one and not self.anchor.constraints:
            # "right of the one straight ahead of you": ahead picks that one, the anchor
            self.anchor.constraints.append(Constraint("pos", "ahead", text=t.text))
            return
        # viewer positions describe the target, not an anchor ("the chair at the head of the table on the left")
        c = Constraint("pos", t.value, text=t.text)
        if self.neg:
            c.negated, self.neg = True, None
        (self.head.constraints if self.head.has_head else self.pending).append(c)

    def on_side(self, t: Token, i: int) -> None:
        last = self._last_unanchored()
        if self.prev_sig == "from" and last is not None:
            last.order = t.text if t.text != "rear" else "back"
            return
        if self.next_kind(i) in ("cat", "one", "color", "adj", "style", "num"):  # "the left two"
            c = Constraint("pos", {"rear": "back"}.get(t.text, t.text), text=t.text)
            if self.anchor is not None and not self.anchor.has_head:
                self.pending.append(c)  # "nearest the right table": the side picks the anchor
                return
            self.add(c)
        elif self.followup and self.next_kind(i) is None and self.anchor is None and not self.head.has_head \
                and t.text in ("left", "right", "front", "back", "rear"):
            # a one-word reply ("brown", then "left"): the one on that side
            self.head.constraints.append(Constraint("pos", {"rear": "back"}.get(t.text, t.text), text=t.text))

    def _last_unanchored(self) -> Constraint | None:
        np = self.cur()
        for c in reversed(self.pending + np.constraints + self.head.constraints):
            if c.kind in ("ord", "super") and not c.anchors:
                return c
        return None

    def on_from(self, t: Token, i: int) -> None:
        last = self._last_unanchored()
        if t.text == "from" and last is not None and self.next_kind(i) in ("cat", "noun", "id", "viewer", "pron"):
            self.open_anchor(last, ordinal=True)

    def on_super(self, t: Token, i: int) -> None:
        dim, direction = t.value
        count = getattr(self, "pending_count", None)
        self.pending_count = None
        last = self.pending[-1] if self.pending else (self.cur().constraints[-1] if self.cur().constraints else None)
        if last is not None and last.kind == "ord" and last.order == "listing":
            last.order = (dim, direction)  # "the second closest to ..."
            if dim == "distance" and self.cur().has_head:
                self._maybe_anchor(last, i)
            return
        c = Constraint("super", (dim, direction), count=count, text=t.text)
        if dim == "distance" and self.cur().has_head:
            owner = self.owner()
            c.trailing = owner is not self.head and not self._relative_clause(i)
            self.add(c, owner)
            self._maybe_anchor(c, i)
            return
        nxt = self.toks[i + 1] if i + 1 < len(self.toks) else None
        if dim == "distance" and self.anchor is None and not self.pending and nxt is not None \
                and nxt.text in _DETERMINERS and self._noun_after(i):
            # "nearer the lamp", "whichever is nearest the fridge": the noun is what it is near
            if not self.head.has_head:
                self.head.one = True
            self.head.constraints.append(c)
            self.open_anchor(c, ordinal=True)
            return
        self.add(c)
        if dim == "distance" and self.next_kind(i) in ("id", "viewer", "pron", "noun", "place"):
            self._maybe_anchor(c, i)

    def _maybe_anchor(self, c: Constraint, i: int) -> None:
        k = next((j for j in range(i + 1, len(self.toks)) if self.toks[j].kind != "filler"), None)
        if k is not None and self.toks[k].kind in ("pos", "side") and k + 1 < len(self.toks) and self.toks[k + 1].kind == "cat":
            self.open_anchor(c, ordinal=True)  # "nearest the middle microscope"
            return
        if self.next_kind(i) in ("cat", "noun", "id", "viewer", "pron", "place", "color", "adj", "style", "filler"):
            self.open_anchor(c, ordinal=True)

    def open_anchor(self, c: Constraint, ordinal: bool = False) -> None:
        self.anchor = NP()
        c.anchors.append(self.anchor)
        self.open = c

    def on_rel(self, t: Token, i: int) -> None:
        head = self.head
        if "its" in t.text.split() and head.has_head and (self.last_anchor is not None or self.followup):
            # "the plant next to the door, on its left": the plant, left of the door just named;
            # with none named, a reply's "its" is the one found before (bound by the resolver)
            c = Constraint("rel", t.value, anchors=[NP(pronoun=True, ref=self.last_anchor)], text=t.text)
            if self.neg:
                c.negated, self.neg = True, None
            head.constraints.append(c)
            self.anchor, self.open = None, None
            return
        if not head.has_head and not self.pending and self.anchor is None and " " not in t.text \
                and t.text in _WEAK_PREPOSITIONS:
            if not (self.followup and self._opens(i)) and not (self.neg and self.q.correction):
                return  # "look at the chair", "go over to the sofa": not a relation yet
            # ("the other one, not by the fridge": a negated place describes the one meant)
            head.one = True  # a reply "on the long table": the one on it, of the candidates
        if not head.has_head and self.anchor is None and " " in t.text and not self.pending:
            # Fronted: "next to the window, there is a chair ..." -> the target comes later.
            c = Constraint("rel", t.value, negated=bool(self.neg), text=t.text)
            self.neg = None
            self.fronted = c
            head.constraints.append(c)
            self.open_anchor(c)
            return
        # facing needs the target's own orientation: it describes the target, not the last anchor;
        # nothing stands in a relation to the viewer ("the stool closest to you next to the counter")
        owner = self.owner()
        if self.head.has_head and (t.value in ("facing", "facing_away") or owner.viewer):
            owner = self.head
        if self.pending:
            self.flush(owner if owner.has_head else head)
        last = owner.constraints[-1] if owner.constraints else None
        if t.value in _SELECTING_RELS and last is not None and last.kind == "ord" and last.order == "listing":
            last.order = ("distance", -1 if t.value == "closest" else 1)
            self.open_anchor(last)
            return
        if t.value == "from":
            lu = self._last_unanchored()
            if lu is not None:
                self.open_anchor(lu)
            return
        c = Constraint("rel", t.value, text=t.text)
        if self.neg:
            c.negated, self.neg = True, None
        if t.value == "with" and t.text in _LACKS:
            c.negated = not c.negated  # "without a laptop", "the table that has no cup"
        c.trailing = t.value in _SELECTING_RELS and owner is not head and not self._relative_clause(i)
        owner.constraints.append(c)
        self.open_anchor(c)
        first, _, rest = t.text.partition(" ")
        # "right next to", "just behind" - not "right of", where 'right' is the side
        close = self.prev_word if self.prev_word in _RIGHT_BY else \
            first if first in _RIGHT_BY and rest in lx.RELATIONS else None
        if close and t.value in _ADJACENT_RELS and not owner.plural:
            # "just to the left of the yellow one", "the table right next to the cabinet": the
            # nearest of those to its left, the nearest to it
            c.soft = t.value == "near"
            owner.constraints.append(Constraint("super", ("distance", -1), anchors=[self.anchor],
                                                text=t.text if close == first else f"{close} {t.text}"))

    def _definite(self, i: int) -> bool:
        """True when the noun at token ``i`` follows 'the', 'this' or 'that' (past its modifiers)."""
        for t in reversed(self.toks[:i]):
            if t.kind in ("color", "adj", "style", "pos", "super"):
                continue
            return t.text in ("the", "this", "that") or t.kind == "poss"
        return False

    def _opens(self, i: int) -> bool:
        """True when only hesitations stand before token ``i`` ("uh, on the table")."""
        return all(t.kind == "comma" or t.text in _OPENERS for t in self.toks[:i])

    def _noun_after(self, i: int) -> bool:
        """True when a noun follows token ``i`` directly, past a determiner ("nearest [the] fridge")."""
        rest = [t for t in self.toks[i + 1:i + 4] if t.kind != "poss"]
        if rest and rest[0].text in _DETERMINERS:
            rest = rest[1:]
        return bool(rest) and rest[0].kind in ("cat", "noun")

    def _clause_before(self, i: int) -> bool:
        """'... that isn't red', 'which is big and': a relative clause opens before token ``i``."""
        for t in reversed(self.toks[max(0, i - 5):i]):
            if t.text in ("that", "which", "who", "thats", "whichs"):
                return True
            if not (t.kind in ("neg", "and", "comma") or t.kind in _MODIFIERS
                    or t.text in ("is", "are", "s", "isnt", "arent", "not", "looks", "seems")):
                return False
        return False

    def _relative_clause(self, i: int) -> bool:
        """'... the table that is closest to the door': the clause marks the anchor explicitly."""
        for t in reversed(self.toks[max(0, i - 3):i]):
            if t.text in ("that", "which", "who", "thats", "whichs"):
                return True
            if t.text not in ("is", "are", "s", "sits", "stands", "one", "ones"):
                return False
        return False

    # -- heads -----------------------------------------------------------------------------
    def set_head(self, np: NP, t: Token) -> None:
        if np is self.anchor:
            self.last_anchor = np
        self.flush(np)
        if self.fronted is not None and np is self.anchor and np.has_head:
            pass
        if np is not self.head and self.fronted is not None and self.open is self.fronted and np.has_head:
            # the fronted anchor is complete; what follows is the target
            self.anchor, self.open, self.fronted = None, None, None

    def target_for_head(self) -> NP | None:
        """The NP a new head word fills, or None when both are full."""
        np = self.cur()
        if self.fronted is not None and self.anchor is not None and self.anchor.has_head:
            self.anchor, self.open, self.fronted = None, None, None
            np = self.head
        return np

    def _prep_anchor(self) -> None:
        """'the closest one to the door': the noun after 'to' anchors the selection said before."""
        if self.prep is not None and self.anchor is None and \
                (c := self._last_unanchored()) is not None and (c.kind == "ord" or c.value[0] == "distance"):
            self.open_anchor(c)

    def on_cat(self, t: Token, i: int) -> None:
        cats, noun, plural = t.value
        self._prep_anchor()
        np = self.target_for_head()
        if np.has_head and (np.one or np.pronoun) and not np.categories and np.ref is None:
            np.categories, np.noun, np.plural = cats, noun, plural or np.plural
            self.flush(np)
            return
        if np.has_head and np.categories:
            if self.prev_word == np.noun.split()[-1] if np.noun else False:
                both = [c for c in cats if c in np.categories]
                if both:  # "the computer screen": a screen that is a computer - the kinds both name
                    np.categories, np.noun, np.plural = both, f"{np.noun} {noun}", plural
                    return
                # Noun-noun compound "the window seat": the first noun is a 'near' anchor.
                first = NP(categories=np.categories, noun=np.noun, plural=np.plural)
                np.categories, np.noun, np.plural = cats, noun, plural
                np.constraints.append(Constraint("rel", "near", anchors=[first], text=first.noun))
                return
            if np is self.head and self.prev_word in ("of",):
                return
            # A second noun with no relation between: treat it as a new anchor of 'near' ('from' it:
            # where it is taken from, "the bowl from the table")
            c = Constraint("rel", "taken_from", text="from") if "from" in (self.prep, self.prev_sig) \
                and self.anchor is None \
                else Constraint("rel", "near", text="")
            self.owner().constraints.append(c)
            self.open_anchor(c)
            np = self.anchor
        if np.has_head and (np.viewer or np.ids):
            return
        np.categories, np.noun, np.plural = cats, noun, plural
        np.definite = self._definite(i)
        if self.neg and np is self.head:
            self.neg = None
        self.set_head(np, t)

    def on_noun(self, t: Token, i: int) -> None:
        noun, plural = t.value
        np = self.target_for_head()
        if np.has_head and np is self.head:
            c = Constraint("rel", "near", text="")
            self.owner().constraints.append(c)
            self.open_anchor(c)
            np = self.anchor
        if not np.has_head:
            np.missing, np.plural = noun, plural
            self.set_head(np, t)

    def on_place(self, t: Token, i: int) -> None:
        np = self.cur()
        if t.text in lx.ROOM_PARTS and self.voc is not None and t.text in self.voc.styles \
                and self.next_kind(i) in ("cat", "one"):
            self.on_style(Token("style", t.text, self.voc.styles[t.text]), i)  # "the floor one": a floor lamp
            return
        if not np.has_head:
            np.place = t.text
            self.set_head(np, t)

    def on_id(self, t: Token, i: int) -> None:
        np = self.target_for_head()
        if self.neg and np is self.head:
            self.neg = None
            self.head.constraints.append(Constraint("id", t.value, negated=True, text=t.text))
            return
        if np is self.head and np.categories and not np.ids and "from" in (self.prep, self.prev_sig):
            # "the cup from tab2": where it is taken from, like "the bowl from the table"
            c = Constraint("rel", "taken_from", text="from")
            np.constraints.append(c)
            self.open_anchor(c)
            np = self.anchor
        if np.categories and np.has_head and np is self.head and not np.ids:
            np.categories = None
        np.ids.append(t.value)
        self.set_head(np, t)

    def on_badid(self, t: Token, i: int) -> None:
        np = self.cur()
        if t.value and len(t.value) == 1:
            np.ids.append(t.value[0])
        else:
            np.bad_ids.append(t.text)
        self.set_head(np, t)

    def on_viewer(self, t: Token, i: int) -> None:
        np = self.cur()
        if np is self.anchor and not np.has_head:
            np.viewer = True
            self.set_head(np, t)

    def on_pron(self, t: Token, i: int) -> None:
        np = self.cur()
        if t.text in ("those", "these") and np is self.head and self._one_of(i + 1):
            self.head.plural = True  # "one of those on the left", "any of these"
        elif np is self.anchor and not np.has_head:
            # "the table with the laptop on it", "which table is the laptop on? go there": 'it' is
            # not the phrase it sits in; what it is, the sentence's structure says (see below)
            loop = self.last_anchor is not None and _contains(self.last_anchor, np)
            np.pronoun, np.ref = True, None if loop else self.last_anchor
            self.set_head(np, t)
        elif not np.has_head and np is self.head:
            np.pronoun = True
            np.plural = t.text in ("those", "these", "them")  # "those on the left": all of them
            self.flush(np)

    def _one_of(self, i: int) -> bool:
        """'one of the ones ...', 'one of those two': the words describe a group, of which any one will do."""
        before = [x for x in self.toks[:i] if x.text not in ("the", "those", "these")
                  and x.kind not in ("color", "adj", "style", "side")]  # "one of the left ones"
        if self.anchor is not None or self.head.categories or len(before) < 2 or before[-1].text != "of":
            return False
        if before[-2].text in _ANY_OF and not self.head.has_head:
            self.head.one = True  # "either of the two on the right", "any of those"
        return self.head.one and (before[-2].kind == "one" or before[-2].text in _ANY_OF)

    def on_one(self, t: Token, i: int) -> None:
        np = self.cur()
        if np is self.head and np.pronoun and np.ref is None and not np.categories and not np.constraints \
                and not self.pending:
            np.pronoun = False  # "it's one of the right ones", "it is the one by the door": 'one' heads it
        if t.value and self._one_of(i):
            self.head.plural = True
            return
        if not np.has_head:
            np.one, np.plural = True, bool(t.value)
            np.definite = self._definite(i)
            self.flush(np)


def _all_anchors(np: NP) -> list[NP]:
    return [x for c in np.constraints for a in c.anchors for x in (a, *_all_anchors(a))]


def _contains(np: NP, part: NP) -> bool:
    """True when ``part`` is ``np`` or one of its anchors, at any depth."""
    return np is part or any(_contains(a, part) for c in np.constraints for a in c.anchors)


def _reduced_relative(np: NP) -> None:
    """'the table the green bottle is on': the second noun's dangling relation, turned round, is the
    target's ('the table that supports the green bottle')."""
    for c in np.constraints:
        if c.kind != "rel" or c.value != "near" or c.text or not c.anchors:
            continue
        a = c.anchors[0]
        last = a.constraints[-1] if a.constraints else None
        dangling = not last.anchors or not last.anchors[0].has_head or \
            (last.anchors[0].pronoun and last.anchors[0].ref is None) if last is not None else False
        if last is not None and last.kind == "rel" and last.value in _INVERSE and dangling:
            a.constraints.pop()
            c.value, c.text = _INVERSE[last.value], last.text


def one_means_head(np: NP, target: NP) -> None:
    """An anchor 'one' without a noun is one of ``target``'s kind (recursive); the resolver calls
    it with the candidates' kinds for a reply that names none ("the one next to the black one")."""
    _one_means_head(np, target)


def _one_means_head(np: NP, target: NP) -> None:
    """'the chair between the grey one and the navy one': an anchor 'one' is one of the target's kind."""
    for c in np.constraints:
        for a in c.anchors:
            if a.one and not a.categories and target.categories:
                a.categories, a.noun = target.categories, target.noun
            _one_means_head(a, target)


def _rewrite_with(np: NP) -> None:
    """'the table with the laptop on it' -> table supports laptop; recursive over anchors."""
    for c in np.constraints:
        for a in c.anchors:
            _rewrite_with(a)
        if c.kind == "rel" and c.value == "with" and c.anchors:
            inner = c.anchors[0]
            for ic in list(inner.constraints):
                # "with the laptop on it", "that has the red toolbox on top": on the one said first
                bare = ic.anchors and (ic.anchors[0].pronoun or not ic.anchors[0].has_head and ic.text in _ON_TOP)
                if ic.kind == "rel" and ic.value in ("on", "above") and bare:
                    inner.constraints.remove(ic)
                    c.value = "supports"
                elif ic.kind == "rel" and ic.value in ("near", "under", "below") and ic.anchors \
                        and ic.anchors[0].pronoun and c.value == "with":
                    # "the cart with a suitcase next to it", "the table with a bag under it"
                    inner.constraints.remove(ic)
                    c.value = _INVERSE[ic.value]
