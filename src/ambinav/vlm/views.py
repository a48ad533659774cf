"""Image strategies: what the model is shown of one sweep, and which ids each image marks.

    shown = show("focused", omap, sweep, candidates=["chair1", "chair4"])
    shown.images        # RGB arrays to send, in order
    shown.marked[i]     # ids marked in "the (i+1)-th image" (panels for grid and strip)

Strategies (``--strategy``):

- ``multi``: all ω marked views, one image each (the paper).
- ``grid`` / ``strip``: the ω marked views composed into one picture, panels numbered (the
  paper's first alternative, for models that take one image).
- ``sequential``: the ω marked views one per round before the question (its second
  alternative); the images are those of ``multi``, the rounds are the resolver's business.
- ``focused``: only views that show current candidates (a greedy cover: fewest views that show
  each visible candidate once), each cropped around its candidates with some context, only
  candidates marked; a crop that fits 512 px with every box still >= 28 px goes at ``low``
  detail (85 tokens), else ``high``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from ambinav.errors import InputError
from ambinav.mapping.objectmap import ObjectMap
from ambinav.mapping.sweep import Sweep
from ambinav.marks import compose
from ambinav.marks.draw import annotate
from ambinav.vlm.images import crop_box, fit_low_detail

STRATEGIES = ("multi", "grid", "strip", "sequential", "focused")


@dataclass
class Shown:
    """The images of one request and what each marks."""

    strategy: str
    images: list[np.ndarray]  # (H, W, 3) uint8 RGB, in sending order
    details: list[str]  # detail level per image
    marked: list[set[str]]  # ids marked per numbered image (or panel)
    boxes: list[dict[str, list[float]]] = field(default_factory=list)  # per numbered image: id -> box as sent
    visible: list[dict[str, float]] = field(default_factory=list)  # per numbered image: id -> share of its box inside
    sources: list[dict] = field(default_factory=list)  # per numbered image: {"view", "crop", "scale"}
    rows: int = 1
    cols: int = 1
    hidden: list[str] = field(default_factory=list)  # candidates this sweep does not show

    @property
    def n(self) -> int:
        return len(self.marked)


def view_boxes(omap: ObjectMap, sweep_id: str) -> dict[int, dict[str, list[float]]]:
    """view index -> {object id: [x1, y1, x2, y2]} for the objects the map saw in that sweep."""
    out: dict[int, dict[str, list[float]]] = {}
    for o in omap.objects:
        for ref in o.views:
            if ref.sweep == sweep_id:
                out.setdefault(ref.view, {})[o.id] = list(ref.bbox)
    return out


def show(strategy: str, omap: ObjectMap, sweep: Sweep, candidates: list[str] | None = None,
         detail: str = "high") -> Shown:
    """Build the images a strategy sends for the current candidates (None = every object)."""
    if strategy not in STRATEGIES:
        raise InputError(f"unknown image strategy {strategy!r}; choose one of {', '.join(STRATEGIES)}.")
    boxes = view_boxes(omap, sweep.id)
    if strategy == "focused":
        return _focused(omap, sweep, boxes, candidates)
    panels, marked, pboxes = [], [], []
    for v in sweep.views:
        vb = boxes.get(v.index, {})
        ids = sorted(vb)
        panels.append(annotate(v.rgb, np.array([vb[i] for i in ids]).reshape(-1, 4), ids))
        marked.append(set(ids))
        pboxes.append({i: vb[i] for i in ids})
    sources = [{"view": v.index, "crop": None, "scale": 1.0} for v in sweep.views]
    visible = [dict.fromkeys(b, 1.0) for b in pboxes]
    if strategy in ("multi", "sequential"):
        return Shown(strategy, panels, [detail] * len(panels), marked, pboxes, visible, sources)
    n = len(panels)
    if strategy == "strip":
        rows, cols, image = 1, n, compose.strip(panels)
    else:
        cols = math.ceil(math.sqrt(n))
        rows, image = math.ceil(n / cols), compose.grid(panels, cols=cols)
    return Shown(strategy, [image], [detail], marked, pboxes, visible, sources, rows, cols)


def _focused(omap: ObjectMap, sweep: Sweep, boxes: dict, candidates: list[str] | None) -> Shown:
    cand = [o.id for o in omap.objects] if candidates is None else list(candidates)
    cset = set(cand)
    by_view = {v.index: {i: b for i, b in boxes.get(v.index, {}).items() if i in cset} for v in sweep.views}
    views = {v.index: v for v in sweep.views}
    covered: set[str] = set()
    chosen: list[tuple[int, list[str]]] = []
    visible_ids = {i for vb in by_view.values() for i in vb}
    while covered != visible_ids:
        # the view adding most uncovered candidates; ties: the larger boxes (the nearer view)
        def gain(vi):
            new = [i for i in by_view[vi] if i not in covered]
            return len(new), sum(_area(by_view[vi][i]) for i in new)
        vi = max(by_view, key=gain)
        new = sorted(i for i in by_view[vi] if i not in covered)
        chosen.append((vi, new))
        covered.update(new)
    chosen.sort(key=lambda c: c[0])  # keep the turning order, which relations like "left" rely on
    shown = Shown("focused", [], [], [], hidden=sorted(cset - visible_ids))
    for vi, assigned in chosen:
        v = views[vi]
        H, W = v.rgb.shape[:2]
        crop = _grow(crop_box(np.array([by_view[vi][i] for i in assigned]), (H, W)), (H, W), 160)
        x1, y1, x2, y2 = crop
        # mark every candidate whose centre falls inside the crop, clipped to it
        inside, share = {}, {}
        for i, b in by_view[vi].items():
            cx, cy = (b[0] + b[2]) / 2, (b[1] + b[3]) / 2
            if x1 <= cx < x2 and y1 <= cy < y2:
                cb = [max(b[0], x1) - x1, max(b[1], y1) - y1, min(b[2], x2) - x1, min(b[3], y2) - y1]
                inside[i] = cb
                share[i] = _area(cb) / max(_area(b), 1e-9)
        ids = sorted(inside)
        wh = np.array([[b[2] - b[0], b[3] - b[1]] for b in inside.values()])
        s = fit_low_detail((x2 - x1, y2 - y1), wh)
        detail = "high" if s is None else "low"
        s = 1.0 if s is None else s
        if detail == "low" and max(x2 - x1, y2 - y1) * s < 256:
            s = 256.0 / max(x2 - x1, y2 - y1)  # room for legible tags; low detail costs the same
        img = v.rgb[y1:y2, x1:x2]
        if s != 1.0:
            size = (max(1, round((x2 - x1) * s)), max(1, round((y2 - y1) * s)))
            img = cv2.resize(img, size, interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
        sb = {i: [c * s for c in inside[i]] for i in ids}
        shown.images.append(annotate(img, np.array([sb[i] for i in ids]).reshape(-1, 4), ids))
        shown.details.append(detail)
        shown.marked.append(set(ids))
        shown.boxes.append(sb)
        shown.visible.append(share)
        shown.sources.append({"view": vi, "crop": crop, "scale": round(s, 4)})
    return shown


def _area(b) -> float:
    return max(0.0, b[2] - b[0]) * max(0.0, b[3] - b[1])


def _grow(box: list[int], shape: tuple[int, int], min_side: int) -> list[int]:
    """Widen a box to at least ``min_side`` px each way (context around small objects), inside shape (H, W)."""
    H, W = shape
    out = list(box)
    for a, limit in ((0, W), (1, H)):
        lo, hi = out[a], out[a + 2]
        side = min(min_side, limit)
        if hi - lo < side:
            lo = min(max(0, round((lo + hi - side) / 2)), limit - side)
            hi = lo + side
        out[a], out[a + 2] = int(lo), int(hi)
    return out
