"""Evaluate a parsed noun phrase over the map: filters first, then selections, anchors recursively.

    ev = Evaluator(ix)
    ids = ev.select(query.np, pool)      # index array into ix, a subset of pool
    ev.notes                             # what could not be used, one sentence each

A constraint that cannot be used (its anchor is not in the map, the map lacks heights, there is
no viewer) is skipped and reported, never raised: the rest of the turn still counts.
"""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np

from ambinav.grounding import relations as rel
from ambinav.grounding.index import MapIndex, color_shade
from ambinav.language import lexicon as lx
from ambinav.language.refexp import NP, Constraint

TIE_M = 0.1  # m: distances this close count as equally close
DIRECTIONAL_MARGIN = 2.0  # m: "the plant right of the door" is the one beside it when the next is this much farther
CENTRE_MARGIN = 0.25  # m: of footprints tied for closest, a middle this much nearer decides
TIE_RAD = 0.035  # rad: bearings this close count as equally far left
OWN_SIDE_RAD = 0.17  # rad: "the ones on your left" are at least 10 degrees left of the heading
AHEAD_RAD = 0.26  # rad: "the ones straight ahead" are within 15 degrees of the one most ahead
TIE_REL = 0.05  # relative: sizes this close count as equal
ADJACENT = 0.5  # m: a gap this small is right by it, however close another one stands
SMALL_ANCHOR_M = 0.6  # m: an anchor no longer than this (a backpack, a bin) touches one thing at most
ADJACENT_SMALL = 0.25  # m: ADJACENT for such a small anchor
MAX_DEPTH = 12  # nested anchors deeper than people speak
ROW_GAP = 0.6  # m: a jump in depth from the front this large starts the next row
FOCAL = ("whiteboard", "blackboard", "chalkboard", "board", "podium", "lectern", "stage", "screen",
         "projector screen", "tv")  # what the front of a room faces


class Evaluator:
    """Evaluates NPs over one MapIndex; collects notes on what it could not use."""

    def __init__(self, ix: MapIndex, listing: list[list[str]] | None = None):
        self.ix = ix
        self.listing = listing or []  # the groups the robot last offered, in order
        self.notes: list[str] = []
        self.used: list[Constraint] = []
        self.before_selection: np.ndarray | None = None
        self.fixed = False  # True: trailing superlatives stay where the parser attached them
        self.fixed_colors = False  # True: a colour means exactly that colour (for checking descriptions)
        self._depth = 0
        self._one = False  # the NP being evaluated names one thing ("the chair"), not "a chair"

    def note(self, msg: str) -> None:
        if msg not in self.notes:
            self.notes.append(msg)

    # -- noun phrases --------------------------------------------------------------------------
    def base(self, np_: NP, pool: np.ndarray | None) -> np.ndarray | None:
        """The objects an NP names before its constraints; None for the viewer; empty when absent."""
        ix = self.ix
        if np_.viewer:
            return None
        if np_.pronoun and np_.ref is not None:
            return self.select(np_.ref, None)
        if np_.ids:
            return np.array([ix.pos[i] for i in np_.ids if i in ix.pos], int)
        if np_.missing:
            self.note(f"there is no {np_.missing} here")
            return np.zeros(0, int)
        if np_.bad_ids:
            self.note(f"there is no object {np_.bad_ids[0]} in the map")
            return np.zeros(0, int)
        out = np.arange(ix.n) if pool is None else np.asarray(pool, int)
        if np_.categories:
            out = out[ix.mask(np_.categories)[out]]
        return out

    def select(self, np_: NP, pool: np.ndarray | None) -> np.ndarray:
        """Objects of ``pool`` (all when None) that the NP describes: index array, may be empty."""
        if self._depth > MAX_DEPTH:  # a phrase that refers to itself ("it" bound in a loop)
            self.note("I lost track of what 'it' refers to")
            return np.zeros(0, int)
        self._depth += 1
        try:
            out = self.base(np_, pool)
            return np.zeros(0, int) if out is None else self.apply(np_.constraints, out, np_)
        finally:
            self._depth -= 1

    def apply(self, constraints: list[Constraint], S: np.ndarray, np_: NP | None = None) -> np.ndarray:
        """Filters in the order said, then selections in the order said."""
        if np_ is not None and len(S) > 1 and not self.fixed:
            constraints = self.attach(constraints, S, np_)
        ordered = [c for c in constraints if not c.selects] + [c for c in constraints if c.selects]
        if np_ is not None and np_.one and not np_.categories and not np_.ids and len(S) \
                and len(np.unique(self.ix.cat[S].astype(str))) > 1:
            # "the small thing on the desk": of things of any kind, small among those on the desk
            # (after the other filters, before any selection)
            filters = [c for c in ordered if not c.selects]
            ordered = [c for c in filters if c.kind != "adj"] + [c for c in filters if c.kind == "adj"] + \
                [c for c in ordered if c.selects]
        for k, c in enumerate(ordered):
            if c.selects and self.before_selection is None and np_ is not None:
                self.before_selection = S  # what "the other one" may mean afterwards
            # "the armchair on the right that's farther from you": a side said before another
            # selection is the group on that side, which the next one picks from
            # ("the plant on the left at the back": the left ones, the back one among them; a depth
            # said first picks the farthest or nearest, which ties across a row)
            group = c.kind == "pos" and c.value in ("left", "right", "front", "back") and \
                any(d.selects and (d.kind != "pos" or _axis(c.value) == "x" and _axis(d.value) == "depth")
                    for d in ordered[k + 1:])
            outer, self._then_selects = getattr(self, "_then_selects", False), any(d.selects for d in ordered[k + 1:])
            try:
                S = self.apply_one(c, S, np_, group=group)
            finally:
                self._then_selects = outer  # an anchor's phrase, judged inside, has its own
        return S

    def attach(self, constraints: list[Constraint], S: np.ndarray, np_: NP) -> list[Constraint]:
        """Where a trailing superlative belongs: to the anchor it follows, or to the target.

        "The stool next to the counter closest to you": read both ways and keep the reading that
        leaves a non-empty, smaller set (a tie goes to the target, the English default for a
        trailing superlative); a plural target keeps it on the anchor ("the chairs at the table
        closest to the door"), as does an empty target reading.
        """
        for k, c in enumerate(constraints):
            if c.kind not in ("rel", "super") or not c.anchors:
                continue
            a = c.anchors[0]
            t = a.constraints[-1] if a.constraints else None
            if t is not None and not t.trailing and t.kind == "rel" and t.anchors and not t.selects \
                    and t.value not in ("from", "taken_from") \
                    and not t.negated and self._names_nothing(a) and not self._names_nothing(
                        replace(a, constraints=a.constraints[:-1])):
                # "the chair at the end of the table near the tv" and no table is near the tv: the
                # last relation describes the chair
                t = replace(t, trailing=True)
                a = replace(a, constraints=[*a.constraints[:-1], t])
            if t is None or not t.trailing or np_.plural:
                continue
            if c.selects and t.kind not in ("color", "adj", "style"):
                continue  # "the stool nearest the window that isn't red": a clause may go back; a selection stays
            moved_anchor = replace(a, constraints=a.constraints[:-1])
            moved_rel = replace(c, anchors=[moved_anchor, *c.anchors[1:]])
            moved = [*constraints[:k], moved_rel, *constraints[k + 1:], replace(t, trailing=False)]
            low = self._reading(constraints, S, np_)
            high = self._reading(moved, S, np_)
            if len(high) and (len(low) == 0 or len(high) <= len(low)):
                if len(low) and not np.array_equal(np.sort(low), np.sort(high)):
                    self.note(f"I took {_said(t)} to describe the {np_.noun or 'one'} you want, "
                              f"not {_phrase(a)}")
                return self.attach(moved, S, np_)
        return constraints

    def _names_nothing(self, a: NP) -> bool:
        """True when an anchor phrase of a kind names no object of the map (judged quietly)."""
        if not a.categories or a.ids or a.pronoun or a.viewer or a.place:
            return False
        ev = Evaluator(self.ix, self.listing)
        ev.fixed = True
        return len(ev.select(a, None)) == 0

    def _reading(self, constraints: list[Constraint], S: np.ndarray, np_: NP) -> np.ndarray:
        """The objects one attachment reading leaves, by a quiet evaluator that attaches nothing."""
        ev = Evaluator(self.ix, self.listing)
        ev.fixed = True
        return ev.apply(constraints, S, np_)

    def apply_one(self, c: Constraint, S: np.ndarray, np_: NP | None = None, group: bool = False) -> np.ndarray:
        if len(S) == 0:
            return S
        fn = getattr(self, f"c_{c.kind}")
        if c.selects and c.count is None and np_ is not None and np_.count and np_.count > 1:
            c.count = np_.count
        self._one = bool(np_ is not None and np_.definite and not np_.plural and not np_.count)
        try:
            # "the two on the left" names two, as "the ones on the left" does
            got = fn(c, S, plural=bool(np_ and (np_.plural or (np_.count or 0) > 1)) or group)
        except rel.Unsupported as e:
            self.note(f"{e} ({_said(c)})")
            return S
        if got is None:  # unusable: noted already
            return S
        if got.dtype == bool:
            got = S[got]
        if c.soft and not len(got) and not c.negated:
            return S  # nothing within reach: the nearest, which the selection with it picks
        self.used.append(c)
        if c.negated:
            return S[~np.isin(S, got)]
        return got

    # -- filters -----------------------------------------------------------------------------
    def c_id(self, c, S, plural=False):
        return S[np.asarray([self.ix.ids[i] == c.value for i in S], bool)]

    def c_color(self, c, S, plural=False):
        col = self.ix.color[S]
        if not np.any(col != ""):
            self.note(f"I do not know the colours of these objects ({_said(c)})")
            return None
        want = c.value
        if want == "dark":
            return np.isin(col, list(lx.DARK_COLORS))
        if want == "light":
            return np.isin(col, list(lx.LIGHT_COLORS))
        said = color_shade(c.text) if c.text else want
        shade = self.ix.color_name[S] == said
        if shade.any() and (said != want or (col[~shade] == want).any()):
            # "the navy one" among blue ones, or "the gray one" beside silver ones: the shade as stored
            return shade
        exact = col == want
        if exact.any() or c.negated or self.fixed_colors:
            return exact
        kin = self.ix.where(np.unique(self.ix.cat[S].astype(str)))
        if (self.ix.color[kin] == want).any():
            return exact  # the map does tell this colour on such things: none of these has it
        # Level-1 names colours from pixels under indoor light: when it never says this colour
        # for such things, take the colours it confuses it with and those it could not tell
        near = np.isin(col, list(lx.COLOR_NEIGHBOURS.get(want, ())))
        unknown = col == ""
        if near.any():
            names = " or ".join(sorted(set(col[near].tolist())))
            self.note(f"I see nothing {want} here, so I took the {names} one{'s' if near.sum() > 1 else ''}"
                      + (" and those whose colour I could not tell" if unknown.any() else ""))
            return near | unknown
        if unknown.any():
            self.note(f"I see nothing {want}, but I could not tell the colour of some, so I kept those")
        return unknown

    def c_style(self, c, S, plural=False):
        got = np.array([c.value in self.ix.styles[i] for i in S], bool)
        if not got.any() and c.text in lx.ADJECTIVES:
            # "the high table" where only chairs have the style 'high': the word's everyday sense
            return self.c_adj(Constraint("adj", lx.ADJECTIVES[c.text], text=c.text), S)
        return got

    def gradable(self, S: np.ndarray, dim: str) -> np.ndarray:
        ix = self.ix
        if dim == "aspect":
            return ix.length[S] / np.maximum(ix.size[S, :2].min(axis=1), 1e-3)
        return {"size": ix.volume, "height": ix.top, "length": ix.length, "width": ix.width}[dim][S]

    def classes(self, S: np.ndarray, dim: str) -> np.ndarray | None:
        """+1 / -1 for the upper / lower class of each of S within its category, 0 = no clear split.

        The comparison class is every map object of the same category ("a high chair" is high
        for a chair); the split is the widest gap between sorted values, when it is clear.
        """
        ix = self.ix
        if dim in ("size", "length", "width", "height", "aspect") and not ix.has_size[S].any() and dim != "height":
            return None
        if dim == "height" and ix.flat:
            return None
        out = np.zeros(len(S), int)
        for cat in np.unique(ix.cat[S].astype(str)):
            thr = self.threshold(cat, dim)
            if thr is None:
                continue
            sel = ix.cat[S] == cat
            out[sel] = np.where(self.gradable(S[sel], dim) > thr, 1, -1)
        if not out.any() and len(set(ix.cat[S].tolist())) > 1:
            # one of each kind ("the small table" of a table and a coffee table): compare the pool
            v = self.gradable(S, dim)
            srt = np.sort(v)
            gaps = np.diff(srt)
            k = int(np.argmax(gaps))
            if gaps[k] >= 0.15 * max(abs(srt[-1]), 1e-6):
                out = np.where(v > (srt[k] + srt[k + 1]) / 2, 1, -1)
        return out

    def threshold(self, cat: str, dim: str) -> float | None:
        """The value splitting a category's objects into its upper and lower class, None when unclear."""
        ix = self.ix
        key = ("threshold", cat, dim)
        if key not in ix.memo:
            v = np.sort(self.gradable(ix.where([cat]), dim))
            thr = None
            if len(v) >= 2:
                gaps = np.diff(v)
                k = int(np.argmax(gaps))
                rest = np.delete(gaps, k)
                floor = 0.04 if dim != "size" else 0.0
                wide = gaps[k] >= max(0.15 * max(abs(v[-1]), 1e-6), floor)
                # or two tight groups: bar stools 0.15 m above chairs whose tops differ by 0.01 m
                tight = gaps[k] >= max(floor, 1e-6) and len(rest) > 0 and gaps[k] >= 4 * rest.max()
                if (wide or tight) and v[-1] - v[0] > 0:
                    thr = float((v[k] + v[k + 1]) / 2)
            ix.memo[key] = thr
        return ix.memo[key]

    def c_adj(self, c, S, plural=False):
        dim, direction = c.value
        cls = self.classes(S, dim)
        if cls is None:
            self.note(f"the map does not give sizes, so I cannot use '{c.text}'")
            return None
        if not cls.any():
            if len(S) > 1:
                self.note(f"they all look about as {c.text} as each other")
            return None
        return cls == direction

    def c_rel(self, c, S, plural=False):
        name = c.value
        if name in ("closest", "farthest"):
            return self._extreme_distance(c, S, -1 if name == "closest" else 1, c.count or 1)
        if name == "between":
            return self._between(c, S)
        if name == "middle_of":
            return self._middle_of(c, S)
        if name == "corner_of" and c.anchors and c.anchors[0].place:  # "in the corner of the room"
            return self._corner_or_end("corner", S)
        if c.anchors and c.anchors[0].place in _THIS_SPACE and name in _ROOM_SIDES:
            # "on the right-hand side of the room", "at the far end of the room": that part of it
            # as the speaker looks, the group there
            return self.c_pos(Constraint("pos", _ROOM_SIDES[name], text=c.text), S, plural=len(S) > 2)
        if name == "from":
            return None
        if name == "on" and c.text in ("on top", "on the top") and c.anchors and not c.anchors[0].has_head:
            if self.ix.flat:  # "the toolbox on top": on something, not on the floor
                raise rel.Unsupported("the map has no heights, so I cannot tell what is on top")
            return self.ix.bottom[S] > rel.TOUCH
        if c.anchors and c.anchors[0].place in lx.ROOM_PARTS:
            return self._room_part(c, S, lx.ROOM_PARTS[c.anchors[0].place])
        back = _said_of_it(c)
        if back is not None:
            return self._has_it(c, back, S)
        A, viewer = self.anchor_set(c)
        if A is None and not viewer:
            return None
        if viewer:
            d = self.ix.viewer_dist(S)
            if d is None:
                self.note("I do not know where you are")
                return None
            if name in ("facing", "facing_away"):
                return rel.facing_point(self.ix, S, np.array([self.ix.viewpoint.x, self.ix.viewpoint.y]),
                                        away=name == "facing_away")
            if name in ("near", "with"):
                return d <= 1.5
            if name == "far":
                return d >= rel.FAR
            if name in ("front_of", "behind"):
                # "the one in front of you": ahead of the viewer's heading, not behind its back
                fwd = self.ix.viewer_frame(S)[0]
                return fwd > 0 if name == "front_of" else fwd < 0
            return None
        if name == "taken_from":  # on it, else in it, when the map tells; else by it
            for fn in ((rel.on, rel.inside) if not self.ix.flat else ()) + (rel.near,):
                got = fn(self.ix, S, A)
                if got.any():
                    return got
            return got
        fn = rel.PREDICATES.get(name)
        if fn is None:
            return None
        got = fn(self.ix, S, A)
        if name == "near" and not got.any() and len(S) > 1:
            got = self._relatively_near(S, A, region=c.anchors[0].plural)
        elif name in ("near", "with") and self._one and not c.negated and got.sum() > 1:
            got = self._clearly_nearest(S, A, got)
        elif name == "facing" and self._one and not c.negated and got.sum() > 1:
            got = self._most_facing(S, A, got)
        elif name in _DIRECTIONAL and self._one and not c.negated and got.sum() > 1:
            # "the plant right of the entrance": the one beside it, not another across the room
            picked = self._clearly_nearest(S, A, got, margin=DIRECTIONAL_MARGIN)
            if name in ("left_of", "right_of") and picked.sum() > 1 and not getattr(self, "_then_selects", False):
                # of several, the one clearly nearest along the anchor's row, when one is
                side = got & rel.sideways(self.ix, S, A)
                if 0 < side.sum() < got.sum():
                    if side.sum() > 1:
                        near_side = self._clearly_nearest(S, A, side)
                    else:  # the only one beside it, when it is about as near as any
                        d = rel.distance(self.ix, S, A)
                        near_side = side if d[side].min() <= 1.5 * d[got].min() + 0.1 else got
                    if near_side.sum() == 1:
                        picked = near_side
            got = picked
        return got

    def _has_it(self, c: Constraint, back: Constraint, S: np.ndarray) -> np.ndarray | None:
        """"The shelf that has the red stool in front of it": those of S the anchor stands that way of.

        ``back`` is the anchor's constraint whose 'it' is the head; the rest of the anchor's
        constraints pick the anchor objects (the red stools).
        """
        a = c.anchors[0]
        fn = rel.PREDICATES.get(back.value)
        if fn is None:
            return None
        A = self.select(replace(a, constraints=[x for x in a.constraints if x is not back]), None)
        if len(A) == 0:
            self.note(f"I found no {a.describe().removeprefix('the ')} to use for '{c.text}'")
            return None
        # the relation seen from each of S in turn: is some anchor that way of it (S is a kind's few)
        return np.array([bool(fn(self.ix, A, np.array([s])).any()) for s in S], bool)

    def _room_part(self, c: Constraint, S: np.ndarray, part: str) -> np.ndarray | None:
        """'On the floor' (standing on it, not on furniture), 'by the wall' (within reach of the room's
        outline); other relations to them are noted and skipped."""
        ix, name = self.ix, c.value
        if part == "floor" and name in ("on", "near", "in", "taken_from", "with"):
            if ix.flat:
                raise rel.Unsupported("the map has no heights, so I cannot tell what is on the floor")
            return ix.bottom[S] <= rel.TOUCH
        if part == "wall" and name in ("near", "on", "with", "far", "taken_from"):
            d = rel.wall_gap(ix, S)
            if name == "far":
                return d > rel.NEAR
            got = d <= rel.NEAR
            if name == "near" and self._one and got.sum() > 1:
                srt = np.sort(d[got])
                if srt[1] > ADJACENT and srt[1] >= max(srt[0] + 0.3, 1.5 * srt[0]):
                    got &= d <= srt[0] + 1e-9
            return got
        self.note(f"I cannot use '{c.text} the {c.anchors[0].place}'")
        return None

    def _clearly_nearest(self, S: np.ndarray, A: np.ndarray, got: np.ndarray, margin: float = 0.3) -> np.ndarray:
        """'The chair next to the backpack' (one of them): the one clearly closest, when one is;
        else all of those by it, to ask about. ``margin``: how much farther (m) the next must be."""
        d = rel.distance(self.ix, S, A)
        srt = np.sort(d[got])
        # chairs round a table all stand right by it (the next one within ADJACENT): ask which; by
        # something small (a backpack against one chair) the next within ADJACENT is already apart
        adjacent = ADJACENT if self.ix.size[A, :2].max() >= SMALL_ANCHOR_M else ADJACENT_SMALL
        if srt[1] > adjacent and srt[1] >= max(srt[0] + margin, (1.5 if margin < 1 else 2.0) * srt[0]):
            return got & (d <= srt[0] + 1e-9)
        return got

    def _most_facing(self, S: np.ndarray, A: np.ndarray, got: np.ndarray) -> np.ndarray:
        """'The chair that faces the sofa' (one): of those turned to it, the one both nearest and most
        squarely turned, when the next is clearly farther; a chair across the room that happens to
        point that way is not meant. Else all of them, to ask about."""
        ix = self.ix
        d = np.where(got, rel.distance(ix, S, A), np.inf)
        v = ix.xy[A][None] - ix.xy[S][:, None]  # (s, a, 2)
        off = np.abs((np.arctan2(v[..., 1], v[..., 0]) - np.nan_to_num(ix.front[S])[:, None] + np.pi)
                     % (2 * np.pi) - np.pi).min(axis=1)
        i, j = int(np.argmin(d)), int(np.argmin(np.where(got, off, np.inf)))
        if i == j and np.sort(d)[1] >= d[i] + 0.3:
            return np.arange(len(S)) == i
        return got

    def _relatively_near(self, S: np.ndarray, A: np.ndarray, region: bool = False) -> np.ndarray:
        """'The one by the sofa' when none is right by it: the one clearly closer, within twice NEAR."""
        d = rel.distance(self.ix, S, A)
        srt = np.sort(d)
        if srt[0] <= 2 * rel.NEAR and srt[1] >= max(srt[0] + 0.5, 1.5 * srt[0]):
            return d <= srt[0] + 1e-9
        # "the backpack by the windows" 1.8 m off, the next one twice as far: several anchors name a
        # side of the room, which reaches farther than one window does
        if region and srt[0] <= rel.FAR and srt[1] >= 2 * srt[0]:
            return d <= srt[0] + 1e-9
        return np.zeros(len(S), bool)

    def anchor_set(self, c: Constraint) -> tuple[np.ndarray | None, bool]:
        """Objects the constraint's (first) anchor names; (None, False) when unusable (noted)."""
        if not c.anchors:
            return None, False
        a = c.anchors[0]
        if a.viewer:
            return None, True
        if not a.has_head:
            self.note(f"I did not catch what '{c.text}' refers to")
            return None, False
        if a.pronoun and a.ref is None:
            self.note(f"I did not catch what '{c.text} it' refers to")
            return None, False
        if a.place:
            if c.value in ("in", "inside") and a.place in _THIS_SPACE:
                return None, False  # "the biggest thing in the room": everything here is
            self.note(f"I cannot place objects relative to the {a.place}")
            return None, False
        A = np.zeros(0, int)
        if a.categories and len(a.categories) > 1 and a.categories[0] == a.noun:
            # an anchor named exactly ("the table") means that category, not "coffee table" too -
            # unless only the wider kind fits ("the desk with the blue chair": an office chair)
            exact = Evaluator(self.ix, self.listing)
            exact.fixed_colors = True  # a colour that only the wider kind has must not be stretched here
            A = exact.select(replace(a, categories=[a.noun]), None)
        if len(A) == 0:
            A = self.select(a, None)
        if len(A) == 0:
            if not a.missing and not a.bad_ids:
                self.note(f"I found no {a.describe()[4:] if a.describe().startswith('the ') else a.describe()}"
                          f" to use for '{c.text}'")
            return None, False
        return A, False

    def _extreme_distance(self, c, S, direction, count):
        A, viewer = self.anchor_set(c) if c.anchors else (None, True)
        if A is None and not viewer:
            return None
        d = self.ix.viewer_dist(S) if viewer else rel.distance(self.ix, S, A)
        if d is None:
            self.note("I do not know where you are, so I cannot use 'closest to you'")
            return None
        got = _pick(S, d * direction, count, TIE_M)
        if count == 1 and len(got) > 1 and not viewer:
            # footprints equally close (one along the cabinet's front, one off its end): the one
            # whose middle is clearly nearer is what people call the closest
            c = np.hypot(*(self.ix.xy[got][:, None] - self.ix.xy[A][None]).transpose(2, 0, 1)).min(axis=1)
            score = c * direction  # direction -1: closest, the highest score wins as in _pick
            if score.max() - np.sort(score)[-2] >= CENTRE_MARGIN:
                got = got[score >= score.max() - TIE_M]
        return got

    def _between(self, c, S):
        if not c.anchors:
            return None
        if len(c.anchors) == 1 and c.anchors[0].one and not c.anchors[0].ids:
            # "between the two red ones", "between the other two": of the candidates themselves
            a = c.anchors[0]
            A = self.apply(a.constraints, self.base(a, S), a)
            if len(A) >= 2:
                return rel.between(self.ix, S, A, A)
        if len(c.anchors) == 1:
            A, _ = self.anchor_set(c)
            if A is None:
                return None
            if len(A) < 2:
                self.note(f"between needs two things, and I found one {c.anchors[0].describe()[4:]}")
                return None
            return rel.between(self.ix, S, A, A)
        A, _ = self.anchor_set(c)
        B, _ = self.anchor_set(Constraint("rel", "between", anchors=[c.anchors[1]], text=c.text))
        if A is None or B is None:
            return None
        return rel.between(self.ix, S, A, B)

    def _middle_of(self, c, S):
        a = c.anchors[0] if c.anchors else None
        if a is not None and a.place:
            return self.c_pos(Constraint("pos", "middle"), S, centroid=True)
        A, _ = self.anchor_set(c)
        if A is None:
            return None
        d = np.hypot(*(self.ix.xy[S] - self.ix.xy[A].mean(axis=0)).T)
        return _pick(S, -d, 1, TIE_M)

    # -- selections --------------------------------------------------------------------------
    def c_super(self, c, S, plural=False):
        dim, direction = c.value
        count = c.count or 1
        if dim == "distance":
            return self._extreme_distance(c, S, direction, count)
        if dim in ("lateral", "depth"):
            return self.c_pos(Constraint("pos", {("lateral", 1): "left", ("lateral", -1): "right",
                                                 ("depth", -1): "front", ("depth", 1): "back"}[(dim, direction)]),
                              S, count=count)
        if dim != "height" and not self.ix.has_size[S].any() or dim == "height" and self.ix.flat:
            self.note(f"the map does not give sizes, so I cannot use '{c.text}'")
            return None
        v = self.gradable(S, dim)
        tol = TIE_REL * max(np.abs(v).max(), 1e-9)
        return _pick(S, v * direction, count, tol)

    def order(self, c: Constraint, S: np.ndarray) -> np.ndarray | None:
        """S sorted first-to-last for an ordinal; None when the order cannot be judged (noted)."""
        ix = self.ix
        o = c.order
        if c.anchors:
            A, viewer = self.anchor_set(c)
            if viewer:
                d = ix.viewer_dist(S)
                return None if d is None else S[np.argsort(d, kind="stable")]
            if A is None:
                return None
            sign = -1 if o == ("distance", 1) else 1
            return S[np.argsort(sign * rel.distance(ix, S, A), kind="stable")]
        if o == "listing":
            if self.listing:
                out = [ix.pos[i] for grp in self.listing for i in grp if i in ix.pos]
                return np.array([i for i in dict.fromkeys(out) if i in set(S.tolist())], int)
            o = "left"
        if isinstance(o, tuple):
            dim, direction = o
            if dim == "distance":
                d = ix.viewer_dist(S)
                if d is None:
                    self.note("I do not know where you are")
                    return None
                # ("distance", -1) is closest first: "the second closest chair" (to you)
                return S[np.argsort(-direction * d, kind="stable")]
            if dim in ("lateral", "depth"):
                o = {("lateral", 1): "left", ("lateral", -1): "right", ("depth", -1): "front",
                     ("depth", 1): "back"}[o]
            else:
                return S[np.argsort(-direction * self.gradable(S, dim), kind="stable")]
        if o in ("left", "right"):
            b = ix.side_bearing(S)
            if b is None:
                self.note("there is no viewpoint, so I do not know what is left or right")
                return None
            return S[np.argsort(-b if o == "left" else b, kind="stable")]
        if o in ("front", "back", "end"):
            d = ix.viewer_dist(S)
            if d is None:
                self.note("I do not know where you are")
                return None
            return S[np.argsort(d if o == "front" else -d, kind="stable")]
        return None

    def c_ord(self, c, S, plural=False):
        n = int(c.value)
        srt = self.order(c, S)
        if srt is None:
            return None
        if c.order == "listing" and self.listing and c.anchors == []:
            groups = [np.array([self.ix.pos[i] for i in g if i in self.ix.pos], int) for g in self.listing]
            k = n - 1 if n > 0 else len(groups) + n
            if 0 <= k < len(groups):
                return groups[k][np.isin(groups[k], S)]
        if n < 0 and c.at_side:
            n = -n  # "the last one on the right" is the rightmost: the end of the row on that side
        k = n - 1 if n > 0 else len(srt) + n
        if not 0 <= k < len(srt):
            self.note(f"there are only {len(srt)} to count, so I cannot take the {c.text} one")
            return None
        return srt[k:k + 1]

    def c_pos(self, c, S, plural=False, count=1, centroid=False):
        ix = self.ix
        side = c.value
        if side in ("corner", "end"):
            return self._corner_or_end(side, S)
        if str(side).startswith("row:"):
            return self._row(side[4:], S)
        if centroid or ix.viewpoint is None and side == "middle":
            d = np.hypot(*(ix.xy[S] - ix.xy.mean(axis=0)).T) if centroid else \
                np.hypot(*(ix.xy[S] - ix.xy[S].mean(axis=0)).T)
            return _pick(S, -d, 1, TIE_M)
        if side in ("left", "right", "middle"):
            b = ix.side_bearing(S)
            if b is None:
                self.note(f"there is no viewpoint, so I do not know what is {side}")
                return None
            if side == "middle":
                srt = S[np.argsort(-b, kind="stable")]
                m = len(srt)
                return srt[(m - 1) // 2: m // 2 + 1]
            v = b if side == "left" else -b
            if plural and c.count and 1 < c.count < len(S):
                return _pick(S, v, c.count, TIE_RAD)  # "the two on the right"
            if plural and re.search(r"\b(your|my|our)\b", c.text or "") and (v > OWN_SIDE_RAD).any():
                # "the desks on your left": all on the speaker's own left, behind-left too, not
                # the left half of whatever is there
                return v > OWN_SIDE_RAD
            if plural:
                return v > (v.max() + v.min()) / 2 + TIE_RAD
            return _pick(S, v, count, TIE_RAD)
        if side == "ahead":
            # "the one straight ahead": least off the viewer's heading, counting only what is before it
            f = ix.viewer_frame(S)
            if f is None:
                self.note("I do not know which way you face")
                return None
            off = np.where(f[0] > 0, np.abs(np.arctan2(f[1], f[0])), np.pi)
            if plural:
                return S[off <= off.min() + AHEAD_RAD]
            return _pick(S, -off, count, TIE_RAD)
        if side in ("front", "back"):
            # "the one in front": nearest the speaker (rows, not this, count from a room's board)
            d = ix.viewer_dist(S)
            if d is None:
                self.note("I do not know where you are")
                return None
            v = -d if side == "front" else d
            if plural and c.count and 1 < c.count < len(S):
                return _pick(S, v, c.count, TIE_M)
            if plural:
                return v > (v.max() + v.min()) / 2
            return _pick(S, v, count, TIE_M)
        return None

    def _row(self, which: str, S: np.ndarray):
        """The k-th row from the front: S's depths cut where they jump by more than ROW_GAP.

        The front is where a room faces (its whiteboard, podium or screen: a classroom's front
        row is by the board, wherever the robot stands); in a room without one, the viewer.
        """
        ix = self.ix
        depth = self._room_depth(S)
        if depth is None:
            f = ix.viewer_frame(S)
            if f is None:
                self.note("there is no viewpoint, so I do not know which row is the front one")
                return None
            depth = f[0]
        order = np.argsort(depth, kind="stable")
        row = np.zeros(len(S), int)
        row[order] = np.concatenate([[0], np.cumsum(np.diff(depth[order]) > ROW_GAP)])
        n_rows = int(row.max()) + 1
        if n_rows < 2:
            self.note("they stand in one row")
            return None
        k = (n_rows - 1) // 2 if which == "mid" else int(which)
        k = k - 1 if k > 0 else n_rows + k if k < 0 else k
        if not 0 <= k < n_rows:
            self.note(f"there are only {n_rows} rows")
            return None
        return row == k

    def _room_depth(self, S: np.ndarray) -> np.ndarray | None:
        """How far back from the room's front each of S stands (m, along the walls), or None when the
        room has nothing a front faces (whiteboard, podium, screen) apart from S itself."""
        ix = self.ix
        focal = ix.where(FOCAL)
        focal = focal[~np.isin(focal, S)]
        if not len(focal):
            return None
        u = ix.xy[focal].mean(axis=0) - ix.xy[S].mean(axis=0)
        c = ix.room_corners()
        a = c[1] - c[0]
        a = a / max(float(np.hypot(*a)), 1e-9)
        axes = np.array([a, -a, [-a[1], a[0]], [a[1], -a[0]]])
        along = ix.xy[S] @ axes[int(np.argmax(axes @ u))]
        return along.max() - along

    def _corner_or_end(self, side, S):
        ix = self.ix
        if side == "corner":
            # the room's corners: its outline or occupancy map when the map leads to one, else the
            # objects' bounding box (see ambinav.grounding.room)
            corners = ix.room_corners()
            d = np.linalg.norm(ix.xy[S][:, None] - corners[None], axis=-1).min(axis=1) - ix.radius[S]
            return d <= max(d.min(), 0.0) + 0.5
        P = ix.xy[S] - ix.xy[S].mean(axis=0)
        if len(S) < 3:
            return np.ones(len(S), bool)
        _, _, vt = np.linalg.svd(P, full_matrices=False)
        u = P @ vt[0]
        return (u <= u.min() + TIE_M) | (u >= u.max() - TIE_M)


_ROOM_SIDES = {"left_of": "left", "left_side_of": "left", "right_of": "right", "right_side_of": "right",
               "far_end_of": "back", "near_end_of": "front", "far_side_of": "back", "behind": "back", "near_side_of": "front",
               "front_of": "front", "end_of": "back"}
_DIRECTIONAL = {"left_of", "right_of", "front_of", "behind", "left_side_of", "right_side_of"}
_THIS_SPACE = {"room", "here", "office", "classroom", "cafeteria", "meeting room", "kitchen", "lab", "hall",
               "living room"}


def _said_of_it(c: Constraint) -> Constraint | None:
    """The anchor's constraint that points back at the head ("that has a stool in front of it"), or None."""
    if c.value != "with" or not c.anchors:
        return None
    for x in c.anchors[0].constraints:
        if x.kind == "rel" and x.anchors and x.anchors[0].pronoun and x.anchors[0].ref is None \
                and not x.anchors[0].categories and x.value in rel.PREDICATES:
            return x
    return None


def _phrase(a: NP) -> str:
    """'the red chair': an anchor with its colour and size words."""
    words = [c.text for c in a.constraints if c.kind in ("color", "adj", "style") and not c.negated]
    return " ".join(["the", *words, a.noun]) if a.noun and not a.ids else a.describe()


def _axis(side) -> str | None:
    """Which way a viewer side runs: 'x' (left/right), 'depth' (front/back), None for others."""
    return {"left": "x", "right": "x", "front": "depth", "back": "depth"}.get(side) if isinstance(side, str) else None


def _pick(S: np.ndarray, score: np.ndarray, count: int, tol: float) -> np.ndarray:
    """The ``count`` highest-scoring of S, plus any tied with the last within ``tol``."""
    if len(S) == 0:
        return S
    order = np.argsort(-score, kind="stable")
    k = min(count, len(S))
    cut = score[order[k - 1]] - tol
    return S[score >= cut] if k == 1 else S[order[:k]]


def _said(c: Constraint) -> str:
    words = c.text
    if c.anchors and c.anchors[0].has_head:
        words = f"{words} {c.anchors[0].describe()}".strip()
    return f"'{words}'" if words else "that"
