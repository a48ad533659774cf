"""The offline map resolver (``map``): a turn's referring expression resolved over the object map.

    r = make_resolver("map")
    res = r.resolve("Please go to the chair.", DialogueContext(omap, omap.viewpoint()))
    res.candidates, res.question    # ['chair1', 'chair4', 'chair9'], 'Do you mean ...?'

No network, no model: parse the turn with the map's vocabulary, evaluate it over the current
candidates (or over the whole map when it names another category), keep the previous set when
a turn would leave nothing, and ask one question while more than one candidate remains.
"""

from __future__ import annotations

import copy
import re
import time
from dataclasses import replace

import numpy as np

from ambinav.dialogue.base import DialogueContext, Resolution, register_resolver
from ambinav.grounding.evaluate import Evaluator
from ambinav.grounding.index import MapIndex
from ambinav.grounding.refgen import clarifying_question
from ambinav.language import lexicon as lx
from ambinav.language.mission import split_mission, unread_time
from ambinav.language.refexp import NP, one_means_head, parse
from ambinav.language.vocab import Vocabulary, is_mostly_foreign, normalize
from ambinav.mapping.objectmap import ObjectMap

MAX_CHARS = 2000
MAX_LINES = 8  # candidates spelled out in a reply
_PREPARED: dict = {}  # (map identity, viewpoint) -> (MapIndex, Vocabulary); maps are not edited in place


class MapResolver:
    """Relations over the ObjectMap; see the module docstring."""

    name = "map"

    def __init__(self, desk_is_table: bool = True):
        self.desk_is_table = desk_is_table
        self._cache: dict = {}

    def prepare(self, omap: ObjectMap, viewpoint) -> tuple[MapIndex, Vocabulary]:
        """The map's arrays and vocabulary, built once per (map, viewpoint) and shared by sessions."""
        o = omap.objects
        key = (id(omap), len(o), o[0].id if o else None, o[-1].id if o else None,
               tuple(o[0].center.tolist()) if o else None, self.desk_is_table,
               None if viewpoint is None else tuple(viewpoint.as_list()))
        if key not in _PREPARED:
            if len(_PREPARED) >= 16:
                _PREPARED.pop(next(iter(_PREPARED)))
            _PREPARED[key] = (MapIndex.build(omap, viewpoint).warm(),
                              Vocabulary.from_map(omap, self.desk_is_table))
        return _PREPARED[key]

    def resolve(self, text: str, ctx: DialogueContext) -> Resolution:
        t0 = time.perf_counter()
        res = self._resolve(text if isinstance(text, str) else str(text), ctx)
        if not hasattr(res, "rejected"):  # a turn that changed nothing forgets nothing
            res.rejected = list(getattr(ctx.resolutions[-1], "rejected", [])) if ctx.resolutions else []
        res.usage["ms"] = round(1000 * (time.perf_counter() - t0), 3)
        return res

    def _resolve(self, text: str, ctx: DialogueContext) -> Resolution:
        omap = ctx.omap
        cur = ctx.candidates
        keep = list(cur) if cur is not None else []
        if not omap.objects:
            return Resolution([], "The map has no objects, so I cannot find anything yet; "
                                  "please map the room first.", not_understood=[], confidence=0.0)
        ix, voc = self.prepare(omap, ctx.viewpoint)
        stripped = text.strip()
        if not stripped:
            return self._unchanged(ix, keep, "I did not hear anything; please tell me which object you mean.")
        if len(stripped) > MAX_CHARS:
            return self._unchanged(ix, keep, f"That turn is too long ({len(stripped)} characters); "
                                             "please say it in a sentence or two.")
        if not normalize(stripped).replace(",", "").strip():
            return self._unchanged(ix, keep, "I can only read words, not symbols or emoji; "
                                             "please say which object you mean.")
        if is_mostly_foreign(stripped):
            return self._unchanged(ix, keep, "I only understand English; please say it in English, "
                                             "like 'the chair by the window'.", [stripped[:40]])
        # None before the first turn; [] when the earlier turns left nothing (an empty line, emoji,
        # "the piano"): either way the dialogue starts now
        first = not cur
        mission = None
        body = stripped
        if first:
            mission, body = split_mission(stripped, voc)
            bad_time = unread_time(stripped) if mission.time is None else None
            bad_place = _unknown_destination(mission.destination, voc)
            if bad_place:
                mission.destination = None  # said, not kept: the mission must not name a place that is not here
        q = parse(body, voc, followup=not first)
        np_ = q.np
        restated = None if first else _restate(body, np_, getattr(ctx.resolutions[-1], "last_np", None))
        if restated is not None:
            np_ = restated
        prev_anchor = getattr(ctx.resolutions[-1], "last_anchor", None) if ctx.resolutions else None
        if prev_anchor is None and len(keep) == 1:
            prev_anchor = NP(ids=list(keep))  # "no, the black one next to it": it = the one just found
        _bind_pronouns(np_, prev_anchor)
        if not first and not np_.categories and keep:
            # "the one next to the black one", said of stools: the black one is a stool too
            kinds = sorted({str(ix.cat[ix.pos[i]]) for i in keep if i in ix.pos})
            if kinds:
                typed = copy.deepcopy(np_)
                one_means_head(typed, NP(categories=kinds, noun=kinds[0]))
                if _anchors_name_something(ix, typed, np_):  # else "the one by the green one": the green bin
                    np_ = typed
        listing = [c.get("ids") or [c["id"]] for c in ctx.resolutions[-1].choices] if ctx.resolutions else []
        ev = Evaluator(ix, listing)
        notes: list[str] = []

        if q.n_known == 0 and q.unknown:
            return self._unchanged(ix, keep, f"I did not understand '{' '.join(q.unknown[:8])}'. "
                                   f"{self._inventory(ix)}", q.unknown, mission=mission)
        # The pool: what this turn chooses from.
        all_idx = np.arange(ix.n)
        cur_idx = np.array([ix.pos[i] for i in keep if i in ix.pos], int)
        prev = ctx.resolutions[-2].candidates if len(ctx.resolutions) >= 2 else None
        correction = q.correction or ("not_that" if q.leading_no and len(keep) == 1 else None)
        if correction is None and len(keep) == 1 and not first and np_.constraints and not np_.categories \
                and all(c.selects for c in np_.constraints) and _sounds_corrected(body):
            correction = "not_that"  # "actually the right one" after the one on the left: another pick
        if correction in ("not_that", "other") and len(keep) > 1 and np_.constraints and len(cur_idx):
            # "not that one, the green one" to a question over several: nothing was singled out to
            # turn down - the description picks among them when it can
            among = cur_idx[np.isin(ix.cat[cur_idx], np_.categories)] if np_.categories else cur_idx
            picked = Evaluator(ix, listing).apply(np_.constraints, among, np_) if len(among) else among
            if 0 < len(picked) < len(cur_idx):
                correction = None
        rejected = list(getattr(ctx.resolutions[-1], "rejected", [])) if ctx.resolutions else []
        if correction and not first and len(keep) == 1:
            rejected = [*rejected, *keep]
        if correction and not first and np_.ids:
            pool = np.array([ix.pos[i] for i in np_.ids], int)  # "no, chair 12 actually": the one named
        elif correction and not first:
            before = np.array([ix.pos[i] for i in (prev or []) if i in ix.pos], int)
            alt = getattr(ctx.resolutions[-1], "alternatives", None) if ctx.resolutions else None
            from_alt = bool(alt) and not np.isin([ix.pos[i] for i in alt if i in ix.pos], cur_idx).all()
            if from_alt:
                before = np.array([ix.pos[i] for i in alt if i in ix.pos], int)
            # "the blue one on the right" -> "no sorry, the left one": another pick among what the
            # last pick chose from (the blue ones); a new filter ("the red one") opens the kind
            only_picks = from_alt and not np_.categories and all(c.selects for c in np_.constraints)
            if (np_.constraints or np_.categories) and not only_picks:
                # "not that one, the red one": anything else of that kind
                before = ix.where(np_.categories or sorted(set(ix.cat[cur_idx].tolist())))
            if len(before) == 0 or np.isin(before, cur_idx).all():
                cats = sorted(set(ix.cat[cur_idx].tolist()))
                before = ix.where(cats)
            # what the user turned down before stays turned down ("no, not that one" twice)
            refused = [ix.pos[i] for i in rejected if i in ix.pos]
            pool = before[~np.isin(before, cur_idx) & ~np.isin(before, refused)]
            if len(pool) == 0 and len(refused):
                pool = before[~np.isin(before, cur_idx)]
            if len(pool) == 0:
                return self._unchanged(ix, keep, "There is no other one to choose. "
                                                 + self._lines(ix, cur_idx, ctx), q.unknown)
        elif np_.ids:
            pool = np.array([ix.pos[i] for i in np_.ids], int)
        elif np_.bad_ids:
            nm = np_.bad_ids[0]
            return self._unchanged(ix, keep, f"There is no object {nm} in the map; the labels look like "
                                             f"{', '.join(ix.ids[:3])}.", [nm], mission=mission)
        elif np_.missing or (np_.place and not np_.categories):
            said = np_.missing or np_.place
            return self._unchanged(ix, keep, f"There is no {said} here; {self._inventory(ix)}",
                                   [said], mission=mission)
        elif restated is not None and np_.categories:
            pool = ix.where(np_.categories)  # "same but red": the earlier description, changed, anew
        elif np_.categories:
            in_cur = cur_idx[np.isin(ix.cat[cur_idx], np_.categories)] if len(cur_idx) else cur_idx
            if len(in_cur):
                pool = in_cur
            else:
                pool = ix.where(np_.categories)
                if not first:
                    notes.append(f"Now looking for {lx.plural(np_.noun) if np_.plural else 'the ' + np_.noun}.")
        else:
            pool = cur_idx if not first else all_idx
            if first and not np_.constraints:
                return self._unchanged(ix, [], f"Which object do you mean? {self._inventory(ix)}",
                                       q.unknown, mission=mission)

        got = ev.apply(np_.constraints, pool, np_)
        for alt in q.alternatives if not correction and restated is None else []:
            # "the green armchair or the beige one": what any of the descriptions names
            alt_pool = pool if alt.categories == np_.categories else self._kind_pool(ix, alt, cur_idx, first)
            got = np.union1d(got, ev.apply(alt.constraints, alt_pool, alt)).astype(int)
        if len(got) == 0 and q.retracted is not None:
            # "the armchair by the vase, I mean the beige one" and no beige one is by the vase
            np_ = q.retracted
            got = ev.apply(np_.constraints, pool, np_)
            q.self_corrected = q.retracted_text
        notes += [_sentence(n) for n in ev.notes]
        if len(got) == 0:
            said = _constraint_text(body)
            if first or correction:
                kept = pool
                notes.append(f"I found nothing that is {said}, so I kept "
                             + (f"all {len(pool)} candidates." if len(pool) > 1 else "the one candidate."))
            else:
                kept = cur_idx
                # "no wait, the red one", "sorry, I meant the orange one" after a single target: the
                # user changed their mind, not the set - the kind re-opens, with what else they said
                reopen = q.leading_no or len(cur_idx) == 1 or _sounds_corrected(body)
                wider = self._widen(ix, ev, np_, cur_idx, earlier_np(ctx)) if reopen else np.zeros(0, int)
                if len(wider):
                    kept = wider
                else:
                    notes.append(f"None of the candidates is {said}, so I kept "
                                 f"{'them' if len(cur_idx) > 1 else 'it'}.")
            got = kept
        got = np.array(sorted(set(got.tolist()), key=lambda i: lx.natural_key(ix.ids[i])), int)
        if first and bad_time:
            notes.append(f"I could not read the time '{bad_time}', so the mission is for now.")
        if first and bad_place:
            notes.append(bad_place)
        if q.corrected:
            notes.insert(0, "I read " + ", ".join(f"'{a}' as '{b}'" for a, b in q.corrected[:4]) + ".")
        if q.self_corrected:
            notes.insert(0, f"You took back '{_short_said(q.self_corrected)}', so I went by what came after.")
        if q.owners:
            notes.append(f"I cannot tell whose things are whose, so I did not use '{q.owners[0]}'s'.")
        if q.unknown:
            notes.append(f"I did not understand: {', '.join(q.unknown[:8])}.")
        wanted = (mission or ctx.mission).quantity if (mission or ctx.mission) is not None else 1
        res = self._reply(ix, voc, ev, got, notes, ctx, wanted)
        res.mission = mission
        res.last_anchor = _last_anchor(np_) or prev_anchor
        earlier = getattr(ctx.resolutions[-1], "last_np", None) if ctx.resolutions else None
        res.last_np = np_ if np_.categories else earlier  # what "same but red" restates
        if ev.before_selection is not None and len(ev.before_selection) > len(got):
            res.alternatives = [ix.ids[i] for i in ev.before_selection]
        res.rejected = [i for i in rejected if i not in res.candidates]
        res.not_understood = list(q.unknown)
        res.confidence = q.confidence * (0.8 if ev.notes else 1.0) * (0.9 if q.corrected else 1.0)
        return res

    def _kind_pool(self, ix: MapIndex, np_: NP, cur_idx: np.ndarray, first: bool) -> np.ndarray:
        """What a description naming a kind chooses from: those of the candidates, else all of it."""
        if not np_.categories:
            return cur_idx if not first else np.arange(ix.n)
        in_cur = cur_idx[np.isin(ix.cat[cur_idx], np_.categories)] if len(cur_idx) else cur_idx
        return in_cur if len(in_cur) else ix.where(np_.categories)

    def _widen(self, ix: MapIndex, ev: Evaluator, np_, cur_idx: np.ndarray, earlier: NP | None = None) -> np.ndarray:
        """What the turn describes among all objects of the candidates' kinds outside the candidates.

        The earlier description's other constraints still hold ("the black chair by the door" ->
        "sorry, the orange one": the orange chair by the door) when any object meets them all.
        """
        cats = np_.categories or sorted(set(ix.cat[cur_idx].tolist()))
        pool = ix.where(cats)
        pool = pool[~np.isin(pool, cur_idx)]
        if not len(pool):
            return pool
        if earlier is not None and (not np_.categories or set(np_.categories) & set(earlier.categories or [])):
            kept = [c for c in earlier.constraints if not any(_same_attribute(c, n) for n in np_.constraints)]
            if kept:
                got = Evaluator(ix, ev.listing).apply(kept + np_.constraints, pool, np_)
                if len(got):
                    return got
        return Evaluator(ix, ev.listing).apply(np_.constraints, pool, np_)

    # -- replies -------------------------------------------------------------------------------
    def _reply(self, ix: MapIndex, voc: Vocabulary, ev: Evaluator, S: np.ndarray, notes: list[str],
               ctx: DialogueContext, wanted: int = 1) -> Resolution:
        ids = [ix.ids[i] for i in S]
        body = self._lines(ix, S, ctx)
        if 1 < len(S) == wanted:
            # "bring me two cups" and two are left: those are the ones, nothing to ask
            return Resolution(ids, " ".join(notes + [body, f"Those are the {len(S)} you asked for."]))
        question, choices = clarifying_question(Evaluator(ix), S, voc) if len(S) > 1 else (None, [])
        reply = " ".join(notes + [body] + ([question] if question else []))
        return Resolution(ids, reply, question=question, choices=choices)

    def _lines(self, ix: MapIndex, S: np.ndarray, ctx: DialogueContext) -> str:
        if len(S) == 0:
            return "I have no candidates."
        sweep = _viewpoint_sweep(ctx)
        parts = [paper_line(ix.objects[i], sweep) for i in S[:MAX_LINES]]
        if len(S) > MAX_LINES:
            n = len(S) - MAX_LINES
            parts.append("There is 1 more." if n == 1 else f"There are {n} more.")
        return " ".join(parts)

    def _unchanged(self, ix: MapIndex, keep: list[str], msg: str, unknown=None, mission=None) -> Resolution:
        return Resolution(list(keep), msg, not_understood=list(unknown or []),
                          confidence=0.0, mission=mission)

    def _inventory(self, ix: MapIndex) -> str:
        counts = ix.counts()
        names = sorted(counts, key=lambda c: (-counts[c], c))[:6]
        said = [lx.plural(c) if counts[c] > 1 else f"a {c}" if c[0] not in "aeiou" else f"an {c}" for c in names]
        if len(said) > 1:
            return f"I can see {', '.join(said[:-1])} and {said[-1]}."
        return f"I can see {said[0]}."


def paper_line(obj, sweep: str | None = None) -> str:
    """'The chair is labeled as chair7 in the third image.' (the views it is marked in)."""
    views = [v for v in obj.views if sweep is None or v.sweep == sweep] or obj.views
    if not views:
        return f"The {obj.category} is labeled as {obj.id}."
    nums = sorted({v.view for v in views})
    names = [lx.ordinal_name(n + 1) for n in nums]
    where = names[0] + " image" if len(names) == 1 else \
        ", ".join(names[:-1]) + " and " + names[-1] + " images"
    sweeps = sorted({v.sweep for v in views})
    suffix = f" of {sweeps[0]}" if sweep is None and len(sweeps) == 1 and len({v.sweep for v in obj.views}) > 1 else ""
    return f"The {obj.category} is labeled as {obj.id} in the {where}{suffix}."


def _viewpoint_sweep(ctx: DialogueContext) -> str | None:
    vp = ctx.viewpoint
    for sp in ctx.omap.snapshot_points:
        if vp is not None and abs(sp.pose.x - vp.x) < 1e-3 and abs(sp.pose.y - vp.y) < 1e-3:
            return sp.id
    return None


def earlier_np(ctx: DialogueContext) -> NP | None:
    """The last description that named a kind (what a correction keeps the rest of)."""
    return getattr(ctx.resolutions[-1], "last_np", None) if ctx.resolutions else None


def _same_attribute(old, new) -> bool:
    """True when a new constraint replaces an old one: a colour a colour, a height a height, a
    selection (closest, the one on the left) any selection."""
    if old.kind in ("color", "style") or new.kind in ("color", "style"):
        return old.kind == new.kind
    if old.kind == "adj" and new.kind == "adj":
        return old.value[0] == new.value[0]
    return old.selects and new.selects


_CORRECTED = re.compile(r"^(sorry|oops|whoops|actually|rather|my bad|i meant|i mean|no|wait|hmm no|never ?mind|"
                        r"forget (it|that)|scratch that)\b")


def _sounds_corrected(text: str) -> bool:
    return bool(_CORRECTED.search(normalize(text)))


_SAME = re.compile(r"\b(same|similar|like that|like it|like before|like the last)\b.*\b(but|only|except)\b")


def _restate(text: str, np_: NP, prev: NP | None) -> NP | None:
    """'Same but red' after 'the white chair by the door': the red chair by the door, or None."""
    if prev is None or not _SAME.search(normalize(text)):
        return None
    new = [c for c in np_.constraints if c.kind in ("color", "adj", "style")]
    if not new:
        return None
    # a new colour replaces the old colour, a new height the old height; the rest stays
    kept = [c for c in prev.constraints
            if not any(c.kind == n.kind and (c.kind != "adj" or c.value[0] == n.value[0]) for n in new)]
    return replace(prev, constraints=kept + new, categories=np_.categories or prev.categories,
                   noun=np_.noun if np_.categories else prev.noun)


def _anchors(np_) -> list:
    out = []
    for c in np_.constraints:
        for a in c.anchors:
            out.append(a)
            out += _anchors(a)
    return out


def _bind_pronouns(np_, prev) -> None:
    """'the one closest to it': an unbound 'it' is the previous turn's last anchor."""
    for a in _anchors(np_):
        if a.pronoun and a.ref is None and prev is not None:
            a.ref = prev


def _anchors_name_something(ix: MapIndex, typed: NP, said: NP) -> bool:
    """True when every anchor given the candidates' kind still names an object of the map (its
    colour as stored, no neighbouring colours)."""
    ev = Evaluator(ix)
    ev.fixed = ev.fixed_colors = True
    for new, old in zip(_anchors(typed), _anchors(said), strict=False):
        if new.categories != old.categories and len(ev.select(new, None)) == 0:
            return False
    return True


def _last_anchor(np_):
    named = [a for a in _anchors(np_) if (a.categories or a.ids) and not a.pronoun]
    return named[-1] if named else None


def _unknown_destination(dest: str | None, voc: Vocabulary) -> str | None:
    """What is wrong with where a thing is to be taken ("to workbench9", "to the piano"), or None."""
    if not dest or dest.lower() in lx.PLACES or dest.lower() in ("me", "us", "him", "her", "them"):
        return None
    np_ = parse(dest, voc).np
    if np_.bad_ids:
        return f"There is no object {np_.bad_ids[0]} in the map to take it to; please say where it should go."
    if np_.missing and not np_.categories:
        return f"There is no {np_.missing} here to take it to; please say where it should go."
    return None


def _short_said(text: str) -> str:
    words = normalize(text).replace(" , ", " ").split()
    return " ".join(words[-8:]) if len(words) <= 8 else "... " + " ".join(words[-8:])


def _sentence(s: str) -> str:
    s = s.strip()
    return (s[0].upper() + s[1:] + ("" if s.endswith(".") else ".")) if s else s


_LEADING = {"no", "wait", "sorry", "hmm", "uh", "um", "oh", "ok", "okay", "well", "then", "actually", "so",
            "please", "and", ","}


def _constraint_text(text: str) -> str:
    """The description as said, without the 'no, wait,' in front of it."""
    words = normalize(text).split()
    while len(words) > 1 and words[0] in _LEADING:
        words.pop(0)
    return f"'{' '.join(w for w in words if w != ',')[:60]}'"


@register_resolver("map")
def _make_map(**kwargs) -> MapResolver:
    return MapResolver(**{k: v for k, v in kwargs.items() if k in ("desk_is_table",)})
