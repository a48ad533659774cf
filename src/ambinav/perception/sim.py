"""Detector and segmenter ``sim``: boxes and masks read off the simulator's instance images.

    make_detector("sim")                                   # exact boxes and masks
    make_detector("sim:miss=0.2,jitter=0.05,fp=1,seed=3")  # with realistic faults, seeded
    make_segmenter("sim").segment(view, ssd_detections)    # instance masks for any boxes

A view's ``instances`` (H, W) uint16 holds one value per scene object (0 = none) and
``view.instance_ids`` maps values to scene ids; the category comes from the scene id
("chair-3" -> "chair") unless a table ``{scene id: category}`` is given.

Faults, for stress tests: ``miss`` drops each object with that probability; ``jitter`` moves
each box edge by a normal error of that fraction of the box size (the mask is cut to the new
box, as a box-prompted segmenter would); ``fp`` adds a Poisson number of false boxes per view
whose masks are the whole box (so they leak onto the background). The random stream depends
only on the seed, the view index and the view pose, so results do not depend on call order.
"""

from __future__ import annotations

import re
import zlib

import numpy as np
from scipy import ndimage

from ambinav.errors import InputError
from ambinav.perception.base import Detections, parse_options, register_detector, register_segmenter
from ambinav.perception.boxes import clip_xyxy, crop_slices

_TRAILING_NUMBER = re.compile(r"[-_ ]*\d+$")


def category_of(scene_id: str, categories: dict[str, str] | None = None) -> str:
    """The scene category of a scene object id: the table's entry, else the id without its
    trailing number, matched to ambinav.sim.scene.CATEGORIES ("coffee-table-2" -> "coffee table")."""
    if categories and scene_id in categories:
        return categories[scene_id]
    name = _TRAILING_NUMBER.sub("", scene_id) or scene_id
    try:
        from ambinav.sim.scene import CATEGORIES
    except ImportError:  # the simulator is optional for perception
        return name
    if name not in CATEGORIES:
        spaced = re.sub(r"[-_]+", " ", name)
        if spaced in CATEGORIES:
            return spaced
    return name


def _instances(view) -> np.ndarray:
    inst = getattr(view, "instances", None)
    if inst is None:
        raise InputError(f"view {view.index}: the sim backends need instance images "
                         "(instances_<i>.png), and this view has none.")
    return np.asarray(inst)


def instance_detections(view, categories: dict[str, str] | None = None,
                        min_pixels: int = 30) -> Detections:
    """Exact boxes and masks of every scene object visible in a view with at least min_pixels pixels.

    Values missing from ``view.instance_ids`` (when it is not empty) are not scene objects
    (walls, floor) and are skipped; with no table at all every value is an "object".
    """
    inst = _instances(view)
    h, w = inst.shape
    table = getattr(view, "instance_ids", None) or {}
    counts = np.bincount(inst.ravel().astype(np.int64))
    values = np.flatnonzero(counts >= min_pixels)
    values = values[values > 0]
    if table:
        values = values[np.isin(values, np.fromiter(table, np.int64, len(table)))]
    if len(values) == 0:
        empty = Detections.empty(h, w)
        empty.meta = {"detector": "sim", "scene_ids": []}
        return empty
    slices = ndimage.find_objects(inst.astype(np.int32), max_label=int(values.max()))
    xyxy = np.array([[s[1].start, s[0].start, s[1].stop, s[0].stop] for s in (slices[v - 1] for v in values)],
                    np.float32)
    ids = [table.get(int(v), f"instance-{v}") for v in values]
    cats = [category_of(i, categories) if table else "object" for i in ids]
    mask = inst[None] == values[:, None, None].astype(inst.dtype)
    return Detections(xyxy, np.ones(len(values)), np.array(cats, dtype=object), mask, values.astype(np.int64),
                      meta={"detector": "sim", "scene_ids": ids})


def _view_rng(seed: int, view) -> np.random.Generator:
    pose = getattr(view, "pose", None)
    key = zlib.crc32(repr((getattr(view, "index", 0), pose)).encode())
    return np.random.default_rng([int(seed), key])


class SimDetector:
    """Boxes, masks and categories from a view's instance image, with optional faults."""

    name = "sim"

    def __init__(self, *, miss: float = 0.0, jitter: float = 0.0, fp: float = 0.0, seed: int = 0,
                 min_pixels: int = 30, categories: dict[str, str] | None = None):
        for key, val in (("miss", miss), ("jitter", jitter), ("fp", fp)):
            if not np.isfinite(val) or val < 0 or (key == "miss" and val > 1):
                raise InputError(f"detector sim: {key}={val} is out of range.")
        self.miss, self.jitter, self.fp, self.seed = float(miss), float(jitter), float(fp), int(seed)
        self.min_pixels, self.categories = int(min_pixels), categories

    def detect(self, view) -> Detections:
        dets = instance_detections(view, self.categories, self.min_pixels)
        if not (self.miss or self.jitter or self.fp):
            return dets
        rng = _view_rng(self.seed, view)
        h, w = _instances(view).shape
        dets = dets[rng.random(len(dets)) >= self.miss]  # meta["scene_ids"] follows
        if self.jitter and len(dets):
            size = np.tile(dets.xyxy[:, 2:] - dets.xyxy[:, :2], 2)  # (n, 4): w, h, w, h
            xyxy = clip_xyxy(dets.xyxy + rng.normal(0, self.jitter, (len(dets), 4)) * size, w, h)
            dets.mask &= _box_masks(xyxy, h, w)
            dets.xyxy = xyxy
            dets.score = np.clip(1 - np.abs(rng.normal(0, 0.1, len(dets))), 0.5, 1).astype(np.float32)
        n_fp = rng.poisson(self.fp) if self.fp else 0
        if n_fp:
            dets = _concat(dets, self._false_positives(rng, n_fp, h, w, dets))
            dets.meta["scene_ids"] = dets.meta["scene_ids"] + [None] * n_fp
        return dets

    def _false_positives(self, rng, n: int, h: int, w: int, dets: Detections) -> Detections:
        wh = rng.uniform(0.05, 0.3, (n, 2)) * (w, h)
        x1y1 = rng.uniform(0, 1, (n, 2)) * ((w, h) - wh)
        xyxy = np.column_stack([x1y1, x1y1 + wh])
        pool = sorted(set(dets.category)) or ["chair", "table"]
        cats = np.array([pool[i] for i in rng.integers(0, len(pool), n)], dtype=object)
        return Detections(xyxy, rng.uniform(0.3, 0.6, n), cats, _box_masks(xyxy, h, w), np.full(n, -1))


def _box_masks(xyxy: np.ndarray, h: int, w: int) -> np.ndarray:
    """Masks (n, H, W) of the pixels whose centres lie inside each box."""
    xyxy = np.asarray(xyxy, np.float32).reshape(-1, 4)
    u, v = np.arange(w) + 0.5, np.arange(h) + 0.5
    in_u = (u[None] >= xyxy[:, :1]) & (u[None] < xyxy[:, 2:3])
    in_v = (v[None] >= xyxy[:, 1:2]) & (v[None] < xyxy[:, 3:4])
    return in_v[:, :, None] & in_u[:, None, :]


def _concat(a: Detections, b: Detections) -> Detections:
    return Detections(np.concatenate([a.xyxy, b.xyxy]), np.concatenate([a.score, b.score]),
                      np.concatenate([a.category, b.category]), np.concatenate([a.mask, b.mask]),
                      np.concatenate([a.instance, b.instance]), dict(a.meta))


class SimSegmenter:
    """Instance masks for any boxes: the scene object that best fills each box."""

    name = "sim"

    def segment(self, view, detections: Detections) -> Detections:
        inst = _instances(view)
        h, w = inst.shape
        table = getattr(view, "instance_ids", None) or {}
        known = np.fromiter(table, np.int64, len(table)) if table else None
        n = len(detections)
        masks = np.zeros((n, h, w), bool)
        values = np.asarray(detections.instance, np.int64).copy()
        total = np.bincount(inst.ravel().astype(np.int64))
        eligible = np.arange(len(total)) > 0
        if known is not None:
            eligible &= np.isin(np.arange(len(total)), known)
        for i in range(n):
            sl = crop_slices(detections.xyxy[i], w, h)
            if sl is None:
                values[i] = -1
                continue
            if values[i] <= 0:
                # The object that lies inside the box and fills it: an occluder in front fills
                # much of a box but spreads far beyond it; a cup on a table fills little of its box.
                inside = np.bincount(inst[sl].ravel().astype(np.int64), minlength=len(total))
                fit = np.where(eligible & (inside > 0),
                               inside / np.maximum(total, 1) * np.sqrt(inside / inst[sl].size), 0.0)
                values[i] = int(np.argmax(fit)) if fit.max(initial=0) > 0 else -1
            if values[i] > 0:
                masks[i][sl] = inst[sl] == values[i]
        out = detections[np.arange(n)]
        out.mask, out.instance = masks, values
        return out


@register_detector("sim")
def _make_sim_detector(arg: str = "", **kwargs) -> SimDetector:
    opts = parse_options(arg, {"miss": float, "jitter": float, "fp": float, "seed": int,
                               "min_pixels": int}, "detector sim")
    return SimDetector(**{**opts, **kwargs})


@register_segmenter("sim")
def _make_sim_segmenter(arg: str = "", **kwargs) -> SimSegmenter:
    if arg:
        raise InputError(f"segmenter sim takes no options, got {arg!r}.")
    return SimSegmenter(**kwargs)
