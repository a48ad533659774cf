"""Detections, and the Detector and Segmenter protocols with their registries.

A backend registers itself by name; the command line, config files and reports use the same
name (``--detector ssd``, ``--segmenter depth``). A name may carry an argument after a colon
(``yolo:/path/weights.pt``).

    det = make_detector("sim")
    dets = det.detect(view)            # Detections for one View
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ambinav.errors import InputError


@dataclass
class Detections:
    """The objects found in one image, as arrays with the object count first.

    xyxy (n, 4) float pixels [x1, y1, x2, y2]; score (n,) float; category (n,) str (scene
    categories, e.g. "chair"); mask (n, H, W) bool or None; instance (n,) int scene instance
    values when known (simulator), else -1.
    """

    xyxy: np.ndarray
    score: np.ndarray
    category: np.ndarray
    mask: np.ndarray | None = None
    instance: np.ndarray | None = None
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        self.xyxy = np.asarray(self.xyxy, dtype=np.float32).reshape(-1, 4)
        self.score = np.asarray(self.score, dtype=np.float32).reshape(-1)
        self.category = np.asarray(self.category, dtype=object).reshape(-1)
        n = len(self.xyxy)
        if len(self.score) != n or len(self.category) != n:
            raise ValueError("xyxy, score and category must have the same length")
        if self.instance is None:
            self.instance = np.full(n, -1, dtype=np.int64)
        if self.mask is not None and len(self.mask) != n:
            raise ValueError("mask must have one entry per detection")

    def __len__(self) -> int:
        return len(self.xyxy)

    @classmethod
    def empty(cls, height: int | None = None, width: int | None = None) -> Detections:
        mask = None if height is None else np.zeros((0, height, width), bool)
        return cls(np.zeros((0, 4)), np.zeros(0), np.array([], dtype=object), mask)

    def __getitem__(self, index) -> Detections:
        """Select by a boolean array or index array, like supervision's Detections. Lists in
        ``meta`` with one entry per detection (``scene_ids``, ``labels``) are selected too."""
        index = np.asarray(index)
        n = len(self)
        picked = np.arange(n)[index].reshape(-1)
        meta = {k: [v[i] for i in picked] if isinstance(v, list) and len(v) == n and k != "warnings" else v
                for k, v in self.meta.items()}
        return Detections(self.xyxy[index], self.score[index], self.category[index],
                          None if self.mask is None else self.mask[index],
                          None if self.instance is None else self.instance[index], meta)


class Detector(Protocol):
    name: str

    def detect(self, view) -> Detections:
        """Boxes (and masks, if the backend has them) for one ``ambinav.mapping.sweep.View``."""


class Segmenter(Protocol):
    name: str

    def segment(self, view, detections: Detections) -> Detections:
        """The same detections with ``mask`` (n, H, W) filled in."""


DETECTORS: dict[str, Callable[..., Detector]] = {}
SEGMENTERS: dict[str, Callable[..., Segmenter]] = {}


def register_detector(name: str):
    def deco(factory):
        DETECTORS[name] = factory
        return factory
    return deco


def register_segmenter(name: str):
    def deco(factory):
        SEGMENTERS[name] = factory
        return factory
    return deco


def _make(kind: str, table: dict, spec: str, **kwargs):
    import ambinav.perception.backends  # noqa: F401  (registers the built-in backends)

    name, _, arg = spec.partition(":")
    if name not in table:
        raise InputError(f"unknown {kind} {spec!r}; choose one of: {', '.join(sorted(table))}.")
    return table[name](arg, **kwargs) if arg else table[name](**kwargs)


def make_detector(spec: str, **kwargs) -> Detector:
    return _make("detector", DETECTORS, spec, **kwargs)


def make_segmenter(spec: str, **kwargs) -> Segmenter:
    return _make("segmenter", SEGMENTERS, spec, **kwargs)


def parse_options(arg: str, allowed: dict[str, type], what: str) -> dict:
    """Options written after a backend's colon: ``"miss=0.2,jitter=0.05"`` -> {"miss": 0.2, ...}."""
    out: dict = {}
    for part in filter(None, (p.strip() for p in arg.split(","))):
        key, eq, value = part.partition("=")
        key = key.strip()
        if not eq or key not in allowed:
            raise InputError(f"{what}: bad option {part!r}; expected key=value with key one of "
                             f"{', '.join(allowed)}.")
        try:
            out[key] = allowed[key](value.strip())
        except ValueError:
            kind = {int: "an integer", float: "a number"}.get(allowed[key], "a value like 0/1, yes/no or on/off")
            raise InputError(f"{what}: option {key} needs {kind}, got {value!r}.") from None
    return out
