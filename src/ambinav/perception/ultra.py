"""Detector ``yolo:PATH`` and segmenter ``sam:PATH``: weights the user has, run through ultralytics.

    make ultra          # .venv-ultra: torch 2.14.1, torchvision 0.29.1, ultralytics (scripts/setup-ultra.sh)
    .venv-ultra/bin/ambinav map SWEEP --detector yolo:/models/yolov8n.pt --segmenter sam:/models/mobile_sam.pt ...
    make_detector("yolo:/models/yolov8n.pt").detect(view)
    make_segmenter("sam:/models/mobile_sam.pt").segment(view, dets)   # SAM, MobileSAM, SAM 2 or FastSAM

Nothing is downloaded: the path must exist, and ultralytics' online checks are switched off
before it is imported. COCO class names become scene categories by COCO_TO_CATEGORY; other
names (a custom model's) are used as they are, lower-cased.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from ambinav.errors import InputError, NotFoundError
from ambinav.perception.base import Detections, register_detector, register_segmenter
from ambinav.perception.boxes import clip_xyxy

# COCO names (what stock YOLO weights report) -> scene categories (ambinav.sim.scene.CATEGORIES).
COCO_TO_CATEGORY: dict[str, str] = {
    "dining table": "table", "couch": "sofa", "tv": "tv", "cup": "cup", "wine glass": "cup",
    "potted plant": "potted plant", "cell phone": "phone", "mouse": "mouse",
}


def _ultralytics():
    os.environ.setdefault("YOLO_OFFLINE", "true")  # no connectivity probe, no asset downloads
    os.environ.setdefault("YOLO_VERBOSE", "false")
    try:
        import ultralytics
    except ImportError:
        raise InputError("the yolo and sam backends need torch and ultralytics: run `make ultra` and use "
                         ".venv-ultra/bin/ambinav (or pip install 'ambinav[ultralytics]').") from None
    return ultralytics


def _weights(path: str | None, kind: str) -> str:
    if not path:
        raise InputError(f"{kind} needs a weights file: --{'detector' if kind == 'yolo' else 'segmenter'} "
                         f"{kind}:PATH.")
    p = Path(path).expanduser()
    if not p.is_file():
        raise NotFoundError(f"{kind} weights {p} do not exist.")
    return str(p)


def _first_line(e: Exception) -> str:
    """An exception as one short line (ultralytics' messages run to several, with advice)."""
    text = str(e).strip().splitlines()[0] if str(e).strip() else ""
    text = re.sub(r"^(?:ERROR|WARNING)\s*[^\w\s/.~]*\s*", "", text)  # ultralytics' own "ERROR ❌" prefix
    return f"{type(e).__name__}: {text[:200].rstrip('. ')}" if text else type(e).__name__


def scene_category(name: str) -> str:
    name = str(name).strip().lower()
    return COCO_TO_CATEGORY.get(name, name)


class YoloDetector:
    """Any ultralytics detection (or instance segmentation) model; masks are kept when it has them."""

    name = "yolo"

    def __init__(self, path: str | None = None, *, conf: float = 0.25, iou: float = 0.45,
                 imgsz: int = 640):
        self.path = _weights(path, "yolo")
        YOLO = _ultralytics().YOLO
        try:
            self.model = YOLO(self.path)
        except Exception as e:  # ultralytics raises many kinds for a bad file
            raise InputError(f"{self.path} is not a usable YOLO model ({_first_line(e)}).") from None
        self.conf, self.iou, self.imgsz = float(conf), float(iou), int(imgsz)

    def detect(self, view) -> Detections:
        rgb = np.asarray(view.rgb)
        h, w = rgb.shape[:2]
        # ultralytics takes numpy images as BGR, like OpenCV.
        res = self.model.predict(np.ascontiguousarray(rgb[..., ::-1]), conf=self.conf, iou=self.iou,
                                 imgsz=self.imgsz, device="cpu", retina_masks=True, verbose=False)[0]
        boxes = res.boxes
        if boxes is None or len(boxes) == 0:
            out = Detections.empty(h, w)
            out.meta["detector"] = self.name
            return out
        names = res.names
        cls = boxes.cls.cpu().numpy().astype(int)
        cats = np.array([scene_category(names.get(c, c) if isinstance(names, dict) else names[c]) for c in cls],
                        dtype=object)
        mask = None
        if res.masks is not None:  # retina_masks: already (n, h, w), no letterbox padding to undo
            mask = res.masks.data.cpu().numpy() > 0.5
        return Detections(clip_xyxy(boxes.xyxy.cpu().numpy(), w, h), boxes.conf.cpu().numpy(), cats, mask,
                          meta={"detector": self.name})


class SamSegmenter:
    """Box-prompted SAM / MobileSAM / SAM 2 (ultralytics ``SAM``), or FastSAM.

    ultralytics tells the SAM architecture by the file's name (sam_b.pt, mobile_sam.pt,
    sam2.1_t.pt, ...); a name containing "fastsam" is FastSAM, a YOLOv8-seg that segments
    everything: each box then takes the mask that best fills it (IoU of the mask with the box).
    Masks are cut to their box either way, as the fusion expects of a detection's mask, and
    ``meta["mask_score"]`` holds one score per detection (SAM's predicted mask quality, or
    FastSAM's mask-box IoU; NaN where the box got no mask). conf: the least SAM mask quality
    kept (default 0), or FastSAM's detection confidence (default 0.25).
    """

    name = "sam"

    def __init__(self, path: str | None = None, *, imgsz: int = 1024, conf: float | None = None,
                 iou: float = 0.7):
        self.path = _weights(path, "sam")
        u = _ultralytics()
        self.fast = "fastsam" in Path(self.path).name.lower()
        try:
            self.model = (u.FastSAM if self.fast else u.SAM)(self.path)
        except FileNotFoundError:  # build_sam: a name it knows no architecture for
            raise InputError(f"{self.path}: name a SAM weights file after its model (sam_b.pt, "
                             "mobile_sam.pt, sam2.1_t.pt, ... or *fastsam*.pt); ultralytics picks "
                             "the architecture by the name.") from None
        except Exception as e:
            raise InputError(f"{self.path} is not a usable SAM model ({_first_line(e)}).") from None
        self.imgsz, self.iou = int(imgsz), float(iou)
        self.conf = float(conf if conf is not None else 0.25 if self.fast else 0.0)
        self.predictor = None
        if not self.fast:  # SAM's own predictor, so one image embedding serves every prompt
            self.predictor = self.model.task_map["segment"]["predictor"](overrides={
                "task": "segment", "mode": "predict", "imgsz": self.imgsz, "conf": self.conf,
                "device": "cpu", "verbose": False, "save": False})
            self.predictor.setup_model(model=self.model.model, verbose=False)

    def segment(self, view, detections: Detections) -> Detections:
        rgb = np.asarray(view.rgb)
        h, w = rgb.shape[:2]
        n = len(detections)
        boxes = clip_xyxy(detections.xyxy, w, h)
        inside = box_masks(boxes, h, w)
        masks, score = np.zeros((n, h, w), bool), np.full(n, np.nan)
        ok = np.flatnonzero(inside.any(axis=(1, 2)))
        bgr = np.ascontiguousarray(rgb[..., ::-1])  # ultralytics takes numpy images as BGR
        if len(ok):
            masks[ok], score[ok] = (self._everything if self.fast else self._prompted)(bgr, boxes[ok])
        out = detections[np.arange(n)]
        out.mask = masks & inside
        out.meta = {**out.meta, "segmenter": self.name, "mask_score": score.tolist()}
        return out

    def _masks(self, res, h: int, w: int) -> tuple[np.ndarray, np.ndarray]:
        """A result's masks (m, h, w) bool and their scores (m,)."""
        if res.masks is None:
            return np.zeros((0, h, w), bool), np.zeros(0)
        got = res.masks.data.cpu().numpy() > 0.5
        if got.shape[1:] != (h, w):
            raise InputError(f"{self.path}: the model gave {got.shape[1]}x{got.shape[2]} masks for a "
                             f"{h}x{w} image.")
        return got, res.boxes.conf.cpu().numpy().astype(float)

    def _everything(self, bgr: np.ndarray, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        res = self.model.predict(bgr, imgsz=self.imgsz, conf=self.conf, iou=self.iou, retina_masks=True,
                                 device="cpu", verbose=False)[0]
        return best_mask_per_box(self._masks(res, *bgr.shape[:2])[0], boxes)

    def _prompted(self, bgr: np.ndarray, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """SAM's mask (n, H, W) and quality (n,) for each box prompt (n, 4); none (NaN) for a box
        whose mask SAM dropped.

        The image is encoded once (set_image). SAM answers in prompt order but drops the masks
        whose quality is not above conf, so a short answer does not say whose mask went
        missing: then each box is asked alone, which runs only the small prompt decoder."""
        h, w = bgr.shape[:2]
        self.predictor.set_image(bgr)
        try:
            got, quality = self._masks(self.predictor(bboxes=boxes.tolist())[0], h, w)
            if len(got) == len(boxes):
                return got, quality
            got, quality = np.zeros((len(boxes), h, w), bool), np.full(len(boxes), np.nan)
            for i, box in enumerate(boxes.tolist()):
                one, q = self._masks(self.predictor(bboxes=[box])[0], h, w)
                if len(one):
                    got[i], quality[i] = one[0], q[0]
            return got, quality
        finally:
            self.predictor.reset_image()


def box_masks(xyxy: np.ndarray, height: int, width: int) -> np.ndarray:
    """(n, H, W) bool: the pixels each box (n, 4) [x1, y1, x2, y2] covers, pixel corners at
    integers (the same pixels as ``boxes.crop_slices``)."""
    b = clip_xyxy(xyxy, width, height)
    c0, r0 = np.floor(b[:, 0]), np.floor(b[:, 1])
    c1, r1 = np.ceil(b[:, 2]), np.ceil(b[:, 3])
    rows, cols = np.arange(height), np.arange(width)
    in_r = (rows >= r0[:, None]) & (rows < r1[:, None])
    in_c = (cols >= c0[:, None]) & (cols < c1[:, None])
    return in_r[:, :, None] & in_c[:, None, :]


def best_mask_per_box(masks: np.ndarray, xyxy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each box (n, 4) the mask of masks (m, H, W) bool whose IoU with the box's rectangle is
    highest: (n, H, W) bool and that IoU (n,); all False and NaN for a box no mask touches."""
    n, (m, h, w) = len(xyxy), masks.shape
    if m == 0:
        return np.zeros((n, h, w), bool), np.full(n, np.nan)
    inside = box_masks(xyxy, h, w)
    area = masks.reshape(m, -1).sum(1)
    inter = np.empty((n, m), np.int64)
    for i, box in enumerate(inside):  # per box, not per pixel: crop the masks to its rows and columns
        rs, cs = np.flatnonzero(box.any(1)), np.flatnonzero(box.any(0))
        inter[i] = masks[:, rs[0]:rs[-1] + 1, cs[0]:cs[-1] + 1].sum((1, 2)) if len(rs) else 0
    union = inside.reshape(n, -1).sum(1)[:, None] + area[None] - inter
    iou = inter / np.maximum(union, 1)
    best = iou.argmax(1)
    score = iou[np.arange(n), best]
    return masks[best] & (score > 0)[:, None, None], np.where(score > 0, score, np.nan)


@register_detector("yolo")
def _make_yolo(path: str | None = None, **kwargs) -> YoloDetector:
    return YoloDetector(path, **kwargs)


@register_segmenter("sam")
def _make_sam(path: str | None = None, **kwargs) -> SamSegmenter:
    return SamSegmenter(path, **kwargs)
