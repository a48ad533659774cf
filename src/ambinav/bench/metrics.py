"""The paper's disambiguation metrics (Sec. 4-B, made exact in DESIGN.md) and Level-1 error statistics.

    item_a(predictions=[["chair-1", "chair-4"], ["chair-4"]], target="chair-4")
    # -> {"alpha": 2, "k": 2, "SR": 0.5, "AS": 0.5, "T": 0.5}

Predictions and truths are lists of id sets, one per turn played (ids are scene ids). The
weights λ are keyword arguments so a report can be recomputed with other weights.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

LAMBDA_SR, LAMBDA_AS = 0.8, 0.2
LAMBDA_AR, LAMBDA_NS = 0.6, 0.4

# Table I of the paper (GPT-4o): space row -> (SR or AR, AS or NS, T). Every T follows from its
# row by the formulas except Cafeteria-3, printed 0.993 where 0.6 + 0.4 * 0.972 = 0.989.
PAPER_TABLE1: dict[str, tuple[float, float, float]] = {
    "Meeting room I": (0.636, 0.79, 0.667),
    "Office": (0.866, 0.835, 0.86),
    "Meeting room II": (1.0, 0.783, 0.913),
    "Classroom-1": (0.8, 0.759, 0.784),
    "Classroom-2": (0.4, 0.651, 0.5),
    "Classroom-3": (0.6, 0.663, 0.625),
    "Classroom-4": (1.0, 0.948, 0.979),
    "Cafeteria-1": (0.6, 0.679, 0.632),
    "Cafeteria-2": (1.0, 1.0, 1.0),
    "Cafeteria-3": (1.0, 0.972, 0.993),
}
# Our space names -> the paper's rows (the classroom and cafeteria were reported per case).
PAPER_ROWS: dict[str, list[str]] = {
    "meeting-room-1": ["Meeting room I"],
    "office": ["Office"],
    "meeting-room-2": ["Meeting room II"],
    "classroom": ["Classroom-1", "Classroom-2", "Classroom-3", "Classroom-4"],
    "cafeteria": ["Cafeteria-1", "Cafeteria-2", "Cafeteria-3"],
}
# Table II of the paper: space -> (mean, std, min, max) Level-1 error in metres.
PAPER_TABLE2: dict[str, tuple[float, float, float, float]] = {
    "meeting-room-1": (0.657, 0.566, 0.058, 1.848),
    "office": (0.983, 1.159, 0.121, 4.923),
}


def total_a(sr: float, as_: float, lambda_sr: float = LAMBDA_SR, lambda_as: float = LAMBDA_AS) -> float:
    """λ_sr SR + λ_as AS (for one item, or for means over items: the total is linear)."""
    return lambda_sr * sr + lambda_as * as_


def total_b(ar: float, ns: float, lambda_ar: float = LAMBDA_AR, lambda_ns: float = LAMBDA_NS) -> float:
    """λ_ar AR + λ_ns NS."""
    return lambda_ar * ar + lambda_ns * ns


def item_a(predictions: Sequence[Iterable[str]], target: str, k: int | None = None, *,
           lambda_sr: float = LAMBDA_SR, lambda_as: float = LAMBDA_AS) -> dict:
    """SR, AS and T of one type-A item.

    ``predictions[i]`` is the predicted set x'_{i+1}; the dialogue has ``k`` turns (default:
    ``len(predictions)``; a run may stop playing once the target is unique, so fewer
    predictions than turns is allowed). α is the first turn whose prediction is exactly
    {target}, or k + 1 when there is none.
    """
    preds = [set(p) for p in predictions]
    k = len(preds) if k is None else int(k)
    if k <= 0:
        raise ValueError("a type-A item needs at least one turn")
    if len(preds) > k:
        raise ValueError(f"{len(preds)} predictions for a dialogue of {k} turns")
    alpha = next((i + 1 for i, p in enumerate(preds) if p == {target}), k + 1)
    sr = (k - (alpha - 1)) / k
    if alpha <= k:
        as_ = sum((target in p) / max(1, len(p)) for p in preds[:alpha]) / alpha
    else:
        as_ = 0.0
    return {"alpha": alpha, "k": k, "SR": sr, "AS": as_,
            "T": total_a(sr, as_, lambda_sr, lambda_as)}


def item_b(predictions: Sequence[Iterable[str]], truth: Sequence[Iterable[str]], target: str, *,
           lambda_ar: float = LAMBDA_AR, lambda_ns: float = LAMBDA_NS) -> dict:
    """AR, NS and T of one type-B item: all k turns are played (α = k).

    A turn that was not played (fewer predictions than truths) counts as an empty prediction.
    """
    truth_sets = [set(t) for t in truth]
    k = len(truth_sets)
    if k <= 0:
        raise ValueError("a type-B item needs at least one turn")
    if len(predictions) > k:
        raise ValueError(f"{len(predictions)} predictions for a dialogue of {k} turns")
    preds = [set(p) for p in predictions] + [set()] * (k - len(predictions))
    ar = float(preds[-1] == {target})
    ns = sum(_iou(p, t) for p, t in zip(preds, truth_sets, strict=True)) / k
    return {"alpha": k, "k": k, "AR": ar, "NS": ns, "T": total_b(ar, ns, lambda_ar, lambda_ns)}


def _iou(a: set, b: set) -> float:
    union = a | b
    return 1.0 if not union else len(a & b) / len(union)


def aggregate(items: Sequence[dict], kind: str, **lambdas) -> dict:
    """Mean metrics over a space's items (each a result of ``item_a`` / ``item_b``).

    Returns ``{"type", "n", "SR", "AS", "T"}`` or ``{"type", "n", "AR", "NS", "T"}``; the
    means are None when there is no item.
    """
    keys = ("SR", "AS") if kind == "A" else ("AR", "NS")
    out: dict = {"type": kind, "n": len(items)}
    for key in keys:
        out[key] = float(np.mean([it[key] for it in items])) if items else None
    if not items:
        out["T"] = None
    elif kind == "A":
        out["T"] = total_a(out["SR"], out["AS"], **{k: v for k, v in lambdas.items() if k in ("lambda_sr", "lambda_as")})
    else:
        out["T"] = total_b(out["AR"], out["NS"], **{k: v for k, v in lambdas.items() if k in ("lambda_ar", "lambda_ns")})
    return out


def level1_errors(estimated: np.ndarray, truth: np.ndarray, n_truth: int | None = None) -> dict:
    """Table II statistics of Level-1: 2D centre errors in metres.

    ``estimated`` and ``truth`` are (n, 2) map-frame positions of the n objects that were
    found (row i of each is the same object); ``n_truth`` is how many ground-truth objects
    there were, for the share found. Statistics are None when nothing was found.
    """
    est = np.asarray(estimated, dtype=float).reshape(-1, 2)
    gt = np.asarray(truth, dtype=float).reshape(-1, 2)
    if est.shape != gt.shape:
        raise ValueError(f"estimated {est.shape} and truth {gt.shape} differ in shape")
    return error_stats(np.linalg.norm(est - gt, axis=1), n_truth)


def error_stats(errors, n_truth: int | None = None) -> dict:
    """Mean, std, min, max, median of (n,) errors in metres and the share of ``n_truth`` found."""
    err = np.asarray(errors, dtype=float).reshape(-1)
    n_truth = len(err) if n_truth is None else int(n_truth)
    found = len(err)
    stats = {"n": n_truth, "found": found,
             "found_share": (found / n_truth) if n_truth else None,
             "errors": [round(float(e), 4) for e in err]}
    if found:
        stats.update(mean=float(err.mean()), std=float(err.std()), min=float(err.min()),
                     max=float(err.max()), median=float(np.median(err)))
    else:
        stats.update(mean=None, std=None, min=None, max=None, median=None)
    return stats


def round_metrics(d: dict, digits: int = 3) -> dict:
    """A copy of a metrics dict with floats rounded for reports (NaN -> None)."""
    out = {}
    for k, v in d.items():
        if isinstance(v, float):
            out[k] = None if math.isnan(v) else round(v, digits)
        else:
            out[k] = v
    return out
