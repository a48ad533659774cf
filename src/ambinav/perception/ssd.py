"""Detector ``ssd``: MediaPipe's MobileNetV2-SSD trained on Open Images v4 (24 classes), offline.

    make models                                  # fetches and checks the .tflite once
    det = make_detector("ssd")                   # or "ssd:/path/to/model.tflite"
    dets = det.detect(view)                      # boxes in view pixels, scene categories

The graph takes a 300x300 RGB image scaled to [-1, 1] and returns raw box encodings
[1, 1917, 4] and class logits [1, 1917, 24]; decoding follows MediaPipe's
SsdAnchorsCalculator and TensorsToDetectionsCalculator for this graph, then class-aware NMS
per scene category (so a "Desk" and a "Table" box on the same object merge).
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from contextlib import contextmanager
from functools import cache
from pathlib import Path

import cv2
import numpy as np

from ambinav.errors import InputError
from ambinav.perception.base import Detections, register_detector
from ambinav.perception.boxes import clip_xyxy, nms
from ambinav.perception.models import find_model

MODEL_FILE = "object_detection_ssd_mobilenetv2_oidv4_fp16.tflite"
LABELS_FILE = "object_detection_oidv4_labelmap.txt"
INPUT_SIZE = 300

# The label map shipped with the model (index 0 is the background class, never reported).
OIDV4_LABELS = (
    "???", "Bicycle", "Boot", "Laptop", "Person", "Chair", "Cattle", "Desk", "Cat",
    "Computer mouse", "Computer monitor", "Box", "Mug", "Coffee cup", "Stationary bicycle",
    "Table", "Bottle", "High heels", "Vehicle", "Footwear", "Dog", "Book", "Camera", "Car",
)

# THE table from Open Images class names to scene categories (ambinav.sim.scene.CATEGORIES).
# None = not something an indoor robot maps (dropped). Footwear of every kind is one "shoe".
OI_TO_CATEGORY: dict[str, str | None] = {
    "Chair": "chair",
    "Desk": "table", "Table": "table",
    "Mug": "cup", "Coffee cup": "cup",
    "Computer monitor": "monitor",
    "Laptop": "laptop",
    "Computer mouse": "mouse",
    "Bottle": "bottle",
    "Book": "book",
    "Box": "box",
    "Person": "person",
    "Footwear": "shoe", "Boot": "shoe", "High heels": "shoe",
    "Camera": "camera",
    "Bicycle": "bicycle", "Stationary bicycle": "bicycle",
    "Cat": "cat", "Dog": "dog",
    "Cattle": None, "Vehicle": None, "Car": None, "???": None,
}
# What the detector reports by default: the mapped categories that rooms of the simulator hold
# (ambinav.sim.scene.CATEGORIES). The rest (person, shoe, box, mouse, ...) mostly fire on chair
# legs and shadows in rooms without them; ``categories="all"`` keeps them.
DEFAULT_CATEGORIES = frozenset({"chair", "table", "cup", "monitor", "laptop", "bottle", "book"})


def ssd_anchors(input_size: int = INPUT_SIZE, num_layers: int = 6, min_scale: float = 0.2,
                max_scale: float = 0.95, strides=(16, 32, 64, 128, 256, 512),
                aspect_ratios=(1.0, 2.0, 0.5, 3.0, 0.3333), interpolated_scale_aspect_ratio: float = 1.0,
                reduce_boxes_in_lowest_layer: bool = True, offset: float = 0.5) -> np.ndarray:
    """Anchors (n, 4) [y_center, x_center, h, w], normalised to the input, in MediaPipe's order
    (per layer, per feature-map row, per column, per anchor); 1917 for this graph."""
    def scale_at(i):
        return min_scale + (max_scale - min_scale) * i / (len(strides) - 1)

    out = []
    layer = 0
    while layer < num_layers:
        ars, scales = [], []
        last = layer
        # Consecutive layers with the same stride share one feature map (none here, kept general).
        while last < len(strides) and strides[last] == strides[layer]:
            scale = scale_at(last)
            if last == 0 and reduce_boxes_in_lowest_layer:
                ars += [1.0, 2.0, 0.5]
                scales += [0.1, scale, scale]
            else:
                ars += list(aspect_ratios)
                scales += [scale] * len(aspect_ratios)
                if interpolated_scale_aspect_ratio > 0:
                    nxt = 1.0 if last == len(strides) - 1 else scale_at(last + 1)
                    ars.append(interpolated_scale_aspect_ratio)
                    scales.append(math.sqrt(scale * nxt))
            last += 1
        ratio = np.sqrt(np.array(ars))
        h, w = np.array(scales) / ratio, np.array(scales) * ratio
        fm = math.ceil(input_size / strides[layer])
        yc, xc = np.meshgrid((np.arange(fm) + offset) / fm, (np.arange(fm) + offset) / fm, indexing="ij")
        k = len(ars)
        out.append(np.column_stack([np.repeat(yc.ravel(), k), np.repeat(xc.ravel(), k),
                                    np.tile(h, fm * fm), np.tile(w, fm * fm)]))
        layer = last
    return np.concatenate(out).astype(np.float32)


def decode_boxes(raw: np.ndarray, anchors: np.ndarray, scales=(10.0, 10.0, 5.0, 5.0)) -> np.ndarray:
    """Raw encodings (n, 4) [ty, tx, th, tw] -> boxes (n, 4) [x1, y1, x2, y2] normalised to the input."""
    ys, xs, hs, ws = scales
    yc = raw[:, 0] / ys * anchors[:, 2] + anchors[:, 0]
    xc = raw[:, 1] / xs * anchors[:, 3] + anchors[:, 1]
    h = np.exp(raw[:, 2] / hs) * anchors[:, 2]
    w = np.exp(raw[:, 3] / ws) * anchors[:, 3]
    return np.column_stack([xc - w / 2, yc - h / 2, xc + w / 2, yc + h / 2])


def _sigmoid(x):
    return 1.0 / (1.0 + np.exp(-np.clip(x, -80, 80)))


def read_labels(model_path: Path) -> tuple[str, ...]:
    """The label map beside the model when present, else the one this model ships with."""
    p = model_path.with_name(LABELS_FILE)
    if p.is_file():
        labels = tuple(line.strip() for line in p.read_text(encoding="utf-8").splitlines() if line.strip())
        if len(labels) == len(OIDV4_LABELS):
            return labels
    return OIDV4_LABELS


@cache
def _interpreter(path: str, threads: int):
    from ai_edge_litert.interpreter import Interpreter

    try:
        with _without_info_logs():
            it = Interpreter(model_path=path, num_threads=threads)
            it.allocate_tensors()
    except (ValueError, RuntimeError) as e:
        raise InputError(f"{path} is not a usable TFLite model ({e}).") from None
    return it


@contextmanager
def _without_info_logs():
    """Run with file descriptor 2 captured; pass on every line except the runtime's "INFO: "
    notes (its C++ logger prints "Created TensorFlow Lite XNNPACK delegate for CPU." into every
    command's output otherwise, and Python cannot set its level)."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            for line in tmp.read().decode("utf-8", "replace").splitlines():
                if not line.startswith("INFO: "):
                    print(line, file=sys.stderr)


class SSDDetector:
    """MobileNetV2-SSD (Open Images v4) through ai-edge-litert.

    min_score: sigmoid score threshold; iou: NMS overlap; categories: keep only these scene
    categories (default DEFAULT_CATEGORIES; "all" = every mapped one).
    """

    name = "ssd"

    def __init__(self, path: str | None = None, *, min_score: float = 0.3, iou: float = 0.45,
                 categories: set[str] | str | None = None, threads: int | None = None):
        self.model_path = find_model(MODEL_FILE, path, how="run `make models` to fetch it "
                                     "(bash scripts/fetch-models.sh), or pass --detector ssd:PATH")
        self.labels = read_labels(self.model_path)
        self.min_score, self.iou = float(min_score), float(iou)
        if categories == "all":
            self.categories = None
        else:
            self.categories = set(DEFAULT_CATEGORIES if categories is None else categories)
        self.threads = threads or min(2, os.cpu_count() or 1)
        self.anchors = ssd_anchors()
        cats = [OI_TO_CATEGORY.get(label, label.lower()) for label in self.labels]
        self.class_category = np.array(cats, dtype=object)
        keep = np.array([c is not None and (self.categories is None or c in self.categories) for c in cats])
        keep[0] = False  # background
        self.class_keep = keep
        # One NMS group per scene category, so synonyms suppress each other.
        names = sorted({c for c in cats if c})
        self.class_group = np.array([names.index(c) if c else -1 for c in cats])
        # load now: a wrong model file is one error here, not a skipped view per view later
        it = _interpreter(str(self.model_path), self.threads)
        shapes = sorted(tuple(int(v) for v in d["shape"]) for d in it.get_output_details())
        want = sorted([(1, len(self.anchors), 4), (1, len(self.anchors), len(self.labels))])
        if tuple(it.get_input_details()[0]["shape"]) != (1, INPUT_SIZE, INPUT_SIZE, 3) or shapes != want:
            raise InputError(f"{self.model_path} is not the MobileNetV2-SSD Open Images model this "
                             f"detector decodes (outputs {shapes}, expected {want}).")

    def _run(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        it = _interpreter(str(self.model_path), self.threads)
        inp = it.get_input_details()[0]
        x = cv2.resize(rgb, (INPUT_SIZE, INPUT_SIZE), interpolation=cv2.INTER_AREA)
        x = (x.astype(np.float32) / 127.5 - 1.0)[None]
        it.set_tensor(inp["index"], x)
        it.invoke()
        outs = {tuple(d["shape"])[-1]: it.get_tensor(d["index"])[0] for d in it.get_output_details()}
        n_cls = len(self.labels)
        if 4 not in outs or n_cls not in outs:
            raise InputError(f"{self.model_path}: expected outputs [1, 1917, 4] and [1, 1917, {n_cls}].")
        return outs[4], outs[n_cls]

    def detect(self, view) -> Detections:
        """Detections in view pixels for one View (rgb (H, W, 3) uint8)."""
        rgb = np.asarray(view.rgb)
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.size == 0:
            raise InputError(f"view {getattr(view, 'index', '?')}: rgb has shape {rgb.shape}, expected (H, W, 3).")
        h, w = rgb.shape[:2]
        raw, logits = self._run(rgb.astype(np.uint8, copy=False))
        scores = _sigmoid(logits)
        scores[:, ~self.class_keep] = 0.0
        cls = np.argmax(scores, axis=1)
        best = scores[np.arange(len(cls)), cls]
        sel = np.flatnonzero(best >= self.min_score)
        if len(sel) == 0:
            return Detections.empty(h, w)
        boxes = decode_boxes(raw[sel], self.anchors[sel]) * np.array([w, h, w, h], np.float32)
        boxes = clip_xyxy(boxes, w, h)
        ok = (boxes[:, 2] - boxes[:, 0] >= 2) & (boxes[:, 3] - boxes[:, 1] >= 2)
        sel, boxes = sel[ok], boxes[ok]
        keep = nms(boxes, best[sel], self.class_group[cls[sel]], self.iou)
        if len(keep) == 0:
            return Detections.empty(h, w)
        c = cls[sel][keep]
        return Detections(boxes[keep], best[sel][keep], self.class_category[c],
                          meta={"detector": self.name, "labels": [self.labels[i] for i in c]})


@register_detector("ssd")
def _make_ssd(path: str | None = None, **kwargs) -> SSDDetector:
    return SSDDetector(path, **kwargs)
