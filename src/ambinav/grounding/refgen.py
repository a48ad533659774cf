"""Referring-expression generation and the robot's clarifying question.

    descs = describe_each(ev, S)            # {index: "the black one by the door"}
    text, choices = clarifying_question(ev, S, voc)
    # "Do you mean the one by the window, the black one by the door, or the high one?"

Each candidate gets the cheapest distinguishing description by Dale and Reiter's incremental
algorithm: walk a fixed preference order of properties (category, colour, height, size, style,
landmarks, then position as seen from the robot) and keep a property when it rules out some of
the remaining distractors. Every description is checked by parsing it back and resolving it
over the candidates, so what the robot offers is exactly what it understands when it is said
back (or clicked). With many candidates the question splits them into groups instead.
"""

from __future__ import annotations

import numpy as np

from ambinav.grounding import relations as rel
from ambinav.grounding.evaluate import Evaluator
from ambinav.grounding.index import color_family
from ambinav.language import lexicon as lx
from ambinav.language.refexp import NP, Constraint, parse
from ambinav.language.vocab import Vocabulary

MAX_LIST = 4  # candidates listed one by one in a question; more are split into groups
MAX_LANDMARKS = 6
_ADJ_WORDS = {("height", 1): "high", ("height", -1): "low", ("size", 1): "big", ("size", -1): "small"}


def _cat_phrase(cats: np.ndarray) -> str:
    return str(cats[0]) if len(set(cats.tolist())) == 1 else "one"


def landmarks(ev: Evaluator, S: np.ndarray) -> list[str]:
    """Categories to describe candidates by: not among the candidates, rare first, big first."""
    ix = ev.ix
    cand = set(ix.cat[S].tolist())
    counts = ix.counts()
    others = [c for c in counts if c not in cand]
    size = {c: ix.category_volume(c) for c in others}
    others.sort(key=lambda c: (counts[c] > 2, counts[c], -size[c], c))
    return others[:MAX_LANDMARKS]


def properties(ev: Evaluator, r: int, S: np.ndarray, marks: list[str]) -> list[Constraint]:
    """The filter properties r has, in the incremental algorithm's preference order."""
    ix = ev.ix
    out: list[Constraint] = []
    if len(set(ix.cat[S].tolist())) > 1:
        out.append(Constraint("cat", str(ix.cat[r]), text=str(ix.cat[r])))
    if ix.color[r]:  # the shade as stored when it says more ("the navy one" beside a light blue one)
        name = ix.color_name[r] if ix.color_name[r] and len(ix.color_name[r]) <= 12 else ix.color[r]
        out.append(Constraint("color", ix.color[r], text=ix.color[r]))
        if name != ix.color[r]:
            out.append(Constraint("color", ix.color[r], text=name))
    for dim in ("height", "size"):
        cls = ev.classes(np.array([r]), dim)
        if cls is not None and cls[0]:
            out.append(Constraint("adj", (dim, int(cls[0])), text=_ADJ_WORDS[(dim, int(cls[0]))]))
    for st in sorted(ix.styles[r]):
        out.append(Constraint("style", st, text=st))
    if r not in S:
        S = np.array([r])
    k = int(np.flatnonzero(S == r)[0])
    table = _landmark_table(ev, S, marks)
    gaps = {lm: float(g[k]) for lm, (g, _) in table.items() if g[k] <= 0.8}
    for lm in sorted(gaps, key=gaps.get):
        out.append(Constraint("rel", "near", anchors=[NP(categories=[lm], noun=lm)], text="by"))
    if not np.isnan(ix.front[r]):  # Level-1 or a dataset knows which way it faces
        for lm, (_, facing) in table.items():
            if facing[k]:
                out.append(Constraint("rel", "facing", anchors=[NP(categories=[lm], noun=lm)], text="facing"))
    return out


def _landmark_table(ev: Evaluator, S: np.ndarray, marks: list[str]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per landmark category: the gap from each of S to its nearest one, and whether each faces one.

    Computed once per candidate set and reused for every candidate's description.
    """
    ix = ev.ix
    cache = ev.__dict__.setdefault("_landmarks", {})
    key = (S.tobytes(), tuple(marks))
    if key not in cache:
        fronts = not np.isnan(ix.front[S]).all()
        table = {}
        for lm in marks:
            A = ix.where([lm])
            if len(A):
                # "facing the door" tells things apart; "facing a table" among a hall of tables does not
                faces = fronts and (len(A) <= MAX_LIST or len(S) <= MAX_LIST)
                table[lm] = (ix.gap(S, A).min(axis=1),
                             rel.facing(ix, S, A, strict=True) if faces else np.zeros(len(S), bool))
        cache[key] = table
    return cache[key]


def _filter(ev: Evaluator, c: Constraint, S: np.ndarray) -> np.ndarray:
    if c.kind == "cat":  # a said noun also covers categories ending in it ("chair" -> "office chair")
        cats = ev.ix.cat[S].astype(str)
        return S[(cats == c.value) | np.char.endswith(cats, " " + c.value)]
    quiet = Evaluator(ev.ix, ev.listing)
    return quiet.apply_one(c, S)


def render(props: list[Constraint], selector: str | None, cats: np.ndarray, article: str = "the") -> str:
    """'the black one by the door', 'the high sofa on the left', 'the one on the left facing the tv'."""
    noun = next((c.value for c in props if c.kind == "cat"), None) or "one"
    colors = [c for c in props if c.kind == "color"]
    # a shade says its family too: "the navy one", not "the blue navy one"
    adjs = [c.text for c in props if c.kind in ("adj", "style") or colors and c is colors[-1]]
    rels = [f"{c.text or 'by'} the {c.anchors[0].noun}" for c in props if c.kind == "rel"]
    # the place in the row right after the noun, so it cannot attach to a landmark ("the bottle second
    # from the left"); "and" between relations keeps each on the target
    words = [article] + adjs + [noun] + ([selector] if selector else []) + ([" and ".join(rels)] if rels else [])
    text = " ".join(words)
    if article == "a" and text.startswith("a ") and text[2] in "aeiou":
        text = "an " + text[2:]
    if article == "" :
        text = text.strip()
    return text


def describe(ev: Evaluator, r: int, S: np.ndarray, marks: list[str] | None = None) -> str:
    """The cheapest distinguishing description of r among S (Dale and Reiter, incremental)."""
    ix = ev.ix
    marks = landmarks(ev, S) if marks is None else marks
    R = S
    chosen: list[Constraint] = []
    for p in properties(ev, r, S, marks):
        if len(R) == 1:
            break
        kept = _filter(ev, p, R)
        if r in kept and len(kept) < len(R):
            chosen.append(p)
            R = kept
    selector = None
    if len(R) > 1:
        selector = _position_phrase(ev, r, R)
        if selector is None:
            return ix.ids[r]
    return render(chosen, selector, ix.cat[S])


def _position_phrase(ev: Evaluator, r: int, R: np.ndarray) -> str | None:
    ix = ev.ix
    b = ix.side_bearing(R)
    if b is not None:
        order = R[np.argsort(-b, kind="stable")]
        k = int(np.flatnonzero(order == r)[0])
        bs = np.sort(b)[::-1]
        distinct = len(bs) < 2 or np.min(np.abs(np.diff(bs))) > 0.035
        if distinct:
            if k == 0:
                return "on the left"
            if k == len(R) - 1:
                return "on the right"
            if len(R) == 3 and k == 1:
                return "in the middle"
            return f"{lx.ordinal_name(k + 1)} from the left"
        d = ix.viewer_dist(R)
        if d is not None:
            srt, mine = np.sort(d), d[np.flatnonzero(R == r)[0]]
            if srt[1] - srt[0] > 0.1 and mine == srt[0]:
                return "closest to you"
            if srt[-1] - srt[-2] > 0.1 and mine == srt[-1]:
                return "farthest from you"
            k = int(np.searchsorted(srt, mine))
            if np.min(np.diff(srt)) > 0.1 and 0 < k < len(srt) - 1:
                return f"{lx.ordinal_name(k + 1)} closest to you"  # a column of look-alikes
    return None


def describe_each(ev: Evaluator, S: np.ndarray, voc: Vocabulary) -> dict[int, str]:
    """A checked description per candidate: resolving it over S gives exactly that candidate."""
    marks = landmarks(ev, S)
    out = {}
    for r in S:
        text = describe(ev, int(r), S, marks)
        if not _resolves_to(ev, text, S, [int(r)], voc):
            text = ev.ix.ids[int(r)]
        out[int(r)] = text
    return out


def _resolves_to(ev: Evaluator, text: str, S: np.ndarray, want: list[int], voc: Vocabulary) -> bool:
    q = parse(text, voc)
    check = Evaluator(ev.ix, ev.listing)
    check.fixed_colors = True
    got = check.select(q.np, S)
    return sorted(got.tolist()) == sorted(want) and not check.notes


def _join_or(items: list[str]) -> str:
    if len(items) == 1:
        return items[0]
    if len(items) == 2:
        return f"{items[0]} or {items[1]}"
    return ", ".join(items[:-1]) + ", or " + items[-1]


def clarifying_question(ev: Evaluator, S: np.ndarray, voc: Vocabulary) -> tuple[str | None, list[dict]]:
    """One question that splits the candidates best, and the choices for buttons."""
    ix = ev.ix
    if len(S) < 2:
        return None, []
    if len(S) <= MAX_LIST:
        descs = describe_each(ev, S, voc)
        order = _listing_order(ev, S)
        choices = [{"id": ix.ids[r], "label": descs[r]} for r in order]
        return f"Do you mean {_join_or([c['label'] for c in choices])}?", choices
    groups = best_split(ev, S, voc)
    if not groups:
        return ("Which one do you mean? You can say where it is, like 'the second from the left', "
                "or its label."), []
    choices = [{"id": ix.ids[g[0]] if len(g) == 1 else None, "ids": lx.natural_sorted(ix.ids[i] for i in g), "label": label}
               for label, g in groups]
    noun = _cat_phrase(ix.cat[S])
    many = lx.plural(noun) if noun != "one" else "of them"
    return (f"There are {len(S)} {many}. Do you mean {_join_or([c['label'] for c in choices])}?",
            choices)


def _listing_order(ev: Evaluator, S: np.ndarray) -> list[int]:
    """Candidates left to right as the robot sees them (by id without a viewer)."""
    b = ev.ix.side_bearing(S)
    if b is None:
        return sorted(S.tolist(), key=lambda i: lx.natural_key(ev.ix.ids[i]))
    return [int(i) for i in S[np.argsort(-b, kind="stable")]]


def best_split(ev: Evaluator, S: np.ndarray, voc: Vocabulary) -> list[tuple[str, np.ndarray]]:
    """Groups (label, members) of one property that leave the fewest candidates on average."""
    ix = ev.ix
    options: list[list[tuple[str, np.ndarray]]] = []
    cats = ix.cat[S]
    if len(set(cats.tolist())) > 1:
        options.append([(f"a {c}" if c[0] not in "aeiou" else f"an {c}", S[cats == c])
                        for c in sorted(set(cats.tolist()))])
    shades = ix.color_name[S]
    for col in (ix.color[S],) + ((shades,) if (shades != ix.color[S]).any() else ()):  # family, then shade
        if (col != "").any() and len(set(col.tolist()) - {""}) > 1:
            options.append([(render([Constraint("color", color_family(c), text=c)], None, cats, "a"), S[col == c])
                            for c in sorted(set(col.tolist()) - {""})])
    for dim in ("height", "size"):
        cls = ev.classes(S, dim)
        if cls is not None and (cls == 1).any() and (cls == -1).any():
            options.append([(render([Constraint("adj", (dim, d), text=_ADJ_WORDS[(dim, d)])], None, cats, "a"),
                             S[cls == d]) for d in (1, -1)])
    marks = landmarks(ev, S)
    table = _landmark_table(ev, S, marks)
    lm_groups = []
    for lm, (gap, _) in table.items():
        inside = S[gap <= 0.8]
        if 0 < len(inside) < len(S):
            lm_groups.append((f"one by the {lm}", inside))
    if len(lm_groups) >= 2:
        lm_groups.sort(key=lambda g: -len(g[1]))
        options.append(lm_groups[:MAX_LIST])
    groups = _by_instance(ev, S)
    if len(groups) >= 2:
        options.append(groups)
    if not np.isnan(ix.front[S]).all():  # which way they face, when the map knows
        groups = []
        for lm, (_, faces) in table.items():
            facing = S[faces]
            if 0 < len(facing) < len(S):
                groups.append((f"one facing the {lm}", facing))
        if len(groups) >= 2:
            groups.sort(key=lambda g: -len(g[1]))
            options.append(groups[:MAX_LIST])
    best, best_cost = [], float(len(S))
    for opt in options:
        opt = [(label, g) for label, g in opt if len(g)][:MAX_LIST]
        if len(opt) < 2:
            continue
        covered = np.unique(np.concatenate([g for _, g in opt]))
        rest = len(S) - len(covered)
        # expected candidates left after the answer; a target not offered counts half-way between
        # its rest of the set and the whole set (the user has to describe it unaided)
        cost = (sum(len(g) ** 2 for _, g in opt) + rest * (rest + len(S)) / 2) / len(S)
        if cost < best_cost and all(_resolves_to(ev, label, S, g.tolist(), voc) for label, g in opt):
            best, best_cost = opt, cost
    if not best:  # a row of look-alikes: by place in the row, as the robot sees it
        opt = _row_positions(ev, S)
        if opt and all(_resolves_to(ev, label, S, g.tolist(), voc) for label, g in opt):
            best = opt
    return best


def _by_instance(ev: Evaluator, S: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """Groups by the landmark each candidate stands at, named by its label ("one by T21"): of the
    kinds with several instances, the one most candidates stand at; its largest MAX_LIST groups."""
    ix = ev.ix
    cand = set(ix.cat[S].tolist())
    best, best_at = None, len(S) // 2  # at least half of them must stand at one
    for lm, members in ix.by_cat.items():
        if lm in cand or len(members) < 2:
            continue
        g = ix.gap(S, members)
        own = np.argmin(g, axis=1)
        at = g[np.arange(len(S)), own] <= 0.8
        if at.sum() > best_at and len(np.unique(own[at])) >= 2:
            best, best_at = (members, own, at), int(at.sum())
    if best is None:
        return []
    members, own, at = best
    sizes = np.bincount(own[at], minlength=len(members))
    top = sorted(np.flatnonzero(sizes), key=lambda j: (-sizes[j], lx.natural_key(ix.ids[members[j]])))[:MAX_LIST]
    return [(f"one by {ix.ids[members[j]]}", S[at & (own == j)]) for j in top]


def _row_positions(ev: Evaluator, S: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """'the one on the left', 'the second from the left', ... for up to 8 candidates apart in bearing."""
    b = ev.ix.side_bearing(S)
    if b is None or len(S) > 8:
        return []
    order = S[np.argsort(-b, kind="stable")]
    if np.min(np.abs(np.diff(np.sort(b)))) <= 0.035:
        return []
    labels = ["the one on the left", "the second from the left", "the second from the right", "the one on the right"]
    picks = [order[0], order[1], order[-2], order[-1]] if len(S) >= 4 else list(order)
    return [(label, np.array([i])) for label, i in zip(labels, picks, strict=False)]
