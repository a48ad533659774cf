"""Level-1 error: estimated object centres against the scene's footprint centres (paper Table II).

    res = level1_error(ObjectMap.load("out/map/objects.json"), load_truth("scene.json"))
    print(format_table(res))      # mean, standard deviation, min, max (m) and the share found

Matching is one-to-one. An object carrying ``extra["scene_id"]`` (simulator instance masks)
is matched to that scene object; when several claim the same one, the nearest wins. The rest
are matched to scene objects of the same category whose centre lies within ``radius``
(0.5 m), minimising the total distance.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from ambinav.errors import InputError, NotFoundError
from ambinav.mapping.objectmap import ObjectMap


@dataclass
class TruthObject:
    id: str
    category: str
    xy: np.ndarray  # (2,) footprint centre, map frame


def load_truth(path: str | Path) -> list[TruthObject]:
    """The objects of a ``scene.json`` (only id, category and position are read)."""
    path = Path(path)
    if not path.is_file():
        raise NotFoundError(f"{path}: no such scene file.")
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e.msg} at line {e.lineno}).") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text.") from None
    if not isinstance(raw, dict) or not isinstance(raw.get("objects"), list):
        raise InputError(f"{path}: expected a scene with an 'objects' list.")
    out = []
    for i, o in enumerate(raw["objects"]):
        try:
            xy = np.array([float(v) for v in o["position"]][:2])
            if len(xy) != 2 or not np.all(np.isfinite(xy)):
                raise ValueError
            out.append(TruthObject(str(o["id"]), str(o["category"]).strip().lower(), xy))
        except (KeyError, TypeError, ValueError):
            raise InputError(f"{path}: objects[{i}] needs id, category and a finite position [x, y].") from None
    return out


def match(omap: ObjectMap, truth: list[TruthObject], radius: float = 0.5) -> list[tuple[int, int]]:
    """One-to-one (map object index, truth index) pairs."""
    tidx = {t.id: j for j, t in enumerate(truth)}
    pairs: dict[int, tuple[int, float]] = {}  # truth index -> (object index, distance)
    rest = []
    for i, o in enumerate(omap.objects):
        j = tidx.get(o.extra.get("scene_id"))
        if j is None:
            rest.append(i)
            continue
        d = float(np.linalg.norm(o.xy - truth[j].xy))
        if j not in pairs or d < pairs[j][1]:
            if j in pairs:
                rest.append(pairs[j][0])
            pairs[j] = (i, d)
        else:
            rest.append(i)
    free = [j for j in range(len(truth)) if j not in pairs]
    if rest and free:
        P = np.array([omap.objects[i].xy for i in rest])
        T = np.array([truth[j].xy for j in free])
        D = np.linalg.norm(P[:, None] - T[None], axis=2)
        same = np.array([[omap.objects[i].category == truth[j].category for j in free] for i in rest])
        allowed = same & (D <= radius)
        r, c = linear_sum_assignment(np.where(allowed, D, 1e6))
        for a, b in zip(r, c, strict=True):
            if allowed[a, b]:
                pairs[free[b]] = (rest[a], float(D[a, b]))
    return sorted((i, j) for j, (i, _) in pairs.items())


def _stats(err: list[float], total: int) -> dict:
    e = np.asarray(err, float)
    pick = (lambda f: round(float(f(e)), 4)) if len(e) else (lambda f: None)
    return {"mean": pick(np.mean), "std": pick(np.std), "min": pick(np.min), "max": pick(np.max),
            "found": round(len(e) / total, 4) if total else None, "n": len(e), "scene_objects": total}


def level1_error(omap: ObjectMap, truth: list[TruthObject], categories=None, radius: float = 0.5) -> dict:
    """``{"mean", "std", "min", "max", "found", "n", "by_category"}``: 2D centre error (m) over
    the matched scene objects, ``found`` = matched share of the scene objects (of ``categories``
    when given), ``n`` = matched count; the same per scene category in ``by_category``."""
    if not (np.isfinite(radius) and radius > 0):
        raise InputError(f"the match radius must be a positive number of metres, got {radius}.")
    if categories:
        wanted = {c.strip().lower() for c in categories}
        unknown = sorted(wanted - {t.category for t in truth})
        if unknown:
            known = ", ".join(sorted({t.category for t in truth}))
            raise InputError(f"the scene has no object of categor{'ies' if len(unknown) > 1 else 'y'} "
                             f"{', '.join(unknown)}; it has: {known}.")
        truth = [t for t in truth if t.category in wanted]
        omap = ObjectMap([o for o in omap.objects if o.category in wanted or
                          o.extra.get("scene_id") in {t.id for t in truth}], omap.snapshot_points)
    pairs = match(omap, truth, radius)
    err = {j: float(np.linalg.norm(omap.objects[i].xy - truth[j].xy)) for i, j in pairs}
    out = _stats(list(err.values()), len(truth))
    out["by_category"] = {}
    for cat in sorted({t.category for t in truth}):
        js = [j for j, t in enumerate(truth) if t.category == cat]
        out["by_category"][cat] = _stats([err[j] for j in js if j in err], len(js))
    out["unmatched_objects"] = len(omap.objects) - len(pairs)
    return out


def format_table(res: dict) -> str:
    """The paper's Table II: rows mean, standard deviation, min, max (m), then objects found."""
    cols = [("all", res)] + list(res["by_category"].items())
    head = f"{'':26s}" + "".join(f"{name:>14s}" for name, _ in cols)
    lines = [head]
    for label, key in (("Mean Error (m)", "mean"), ("Standard Deviation (m)", "std"),
                       ("Min Error (m)", "min"), ("Max Error (m)", "max")):
        lines.append(f"{label:26s}" + "".join(f"{'-' if r[key] is None else format(r[key], '.3f'):>14s}"
                                                for _, r in cols))
    lines.append(f"{'Found':26s}" + "".join(f"{str(r['n']) + '/' + str(r['scene_objects']):>14s}" for _, r in cols))
    lines.append(f"{'Found (share)':26s}" + "".join(f"{'-' if r['found'] is None else format(r['found'], '.0%'):>14s}"
                                                     for _, r in cols))
    if res.get("unmatched_objects"):
        lines.append(f"{res['unmatched_objects']} map object(s) matched no scene object.")
    return "\n".join(lines)
