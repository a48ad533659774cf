"""Detect and segment every view of a sweep, recording what went wrong as warnings.

    dets = perceive(load_sweep("out/render/p1"), detector="ssd", segmenter="depth")
    dets[3].mask          # (n, H, W) bool masks of view 3's objects

One Detections per view, in the sweep's view order. A view with no detections, and a mask
the segmenter could not make, are noted in ``sweep.warnings``, never raised.
"""

from __future__ import annotations

from ambinav.errors import InputError
from ambinav.perception.base import Detections, Detector, Segmenter, make_detector, make_segmenter


def perceive(sweep, detector: str | Detector = "sim", segmenter: str | Segmenter | None = "sim") -> list[Detections]:
    """Detections with masks for each view of ``sweep``; segmenter None keeps the detector's masks."""
    det = make_detector(detector) if isinstance(detector, str) else detector
    seg = make_segmenter(segmenter) if isinstance(segmenter, str) else segmenter
    out = []
    for view in sweep.views:
        h, w = view.depth.shape
        d = det.detect(view)
        if len(d) == 0:
            sweep.warnings.append(f"{sweep.id} view {view.index}: no detections.")
            d = Detections.empty(h, w)
        elif seg is not None:
            d = seg.segment(view, d)
        elif d.mask is None:
            raise InputError(f"detector {det.name} gives no masks; choose a segmenter (--segmenter depth).")
        warned = d.meta.pop("warnings", None)
        if warned is not None:  # the segmenter said which masks it could not make
            sweep.warnings += [f"{sweep.id} {m}" for m in warned]
        elif len(d) and not d.mask.any(axis=(1, 2)).all():
            n = int((~d.mask.any(axis=(1, 2))).sum())
            sweep.warnings.append(f"{sweep.id} view {view.index}: {n} detection(s) got an empty mask.")
        out.append(d)
    return out
