"""Detector ``yolo:PATH`` and segmenter ``sam:PATH``: weights the user has, run through ultralytics.

    pip install 'ambinav[ultralytics]'                  # optional extra (torch CPU + ultralytics)
    make_detector("yolo:/models/yolov8n.pt").detect(view)
    make_segmenter("sam:/models/mobile_sam.pt").segment(view, dets)   # SAM, MobileSAM or FastSAM

Nothing is downloaded: the path must exist, and ultralytics' online checks are switched off
before it is imported. COCO class names become scene categories by COCO_TO_CATEGORY; other
names (a custom model's) are used as they are, lower-cased.
"""

from __future__ import annotations

import os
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
        raise InputError("the yolo and sam backends need the optional extra: "
                         "pip install 'ambinav[ultralytics]' (torch CPU and ultralytics).") from None
    return ultralytics


def _weights(path: str | None, kind: str) -> str:
    if not path:
        raise InputError(f"{kind} needs a weights file: --{'detector' if kind == 'yolo' else 'segmenter'} "
                         f"{kind}:PATH.")
    p = Path(path).expanduser()
    if not p.is_file():
        raise NotFoundError(f"{kind} weights {p} do not exist.")
    return str(p)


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
            raise InputError(f"{self.path} is not a usable YOLO model ({type(e).__name__}: {e}).") from None
        self.conf, self.iou, self.imgsz = float(conf), float(iou), int(imgsz)

    def detect(self, view) -> Detections:
        rgb = np.asarray(view.rgb)
        h, w = rgb.shape[:2]
        # ultralytics takes numpy images as BGR, like OpenCV.
        res = self.model.predict(np.ascontiguousarray(rgb[..., ::-1]), conf=self.conf, iou=self.iou,
                                 imgsz=self.imgsz, device="cpu", verbose=False)[0]
        boxes = res.boxes
        if boxes is None or len(boxes) == 0:
            return Detections.empty(h, w)
        names = res.names
        cls = boxes.cls.cpu().numpy().astype(int)
        cats = np.array([scene_category(names.get(c, c) if isinstance(names, dict) else names[c]) for c in cls],
                        dtype=object)
        mask = None
        if res.masks is not None:
            from ultralytics.utils.ops import scale_masks

            mask = scale_masks(res.masks.data[None].float(), (h, w))[0].cpu().numpy() > 0.5
        return Detections(clip_xyxy(boxes.xyxy.cpu().numpy(), w, h), boxes.conf.cpu().numpy(), cats, mask,
                          meta={"detector": self.name})


class SamSegmenter:
    """Box-prompted SAM / MobileSAM (ultralytics ``SAM``) or FastSAM (file name containing "fastsam")."""

    name = "sam"

    def __init__(self, path: str | None = None, *, imgsz: int = 1024):
        self.path = _weights(path, "sam")
        u = _ultralytics()
        cls = u.FastSAM if "fastsam" in Path(self.path).name.lower() else u.SAM
        try:
            self.model = cls(self.path)
        except Exception as e:
            raise InputError(f"{self.path} is not a usable SAM model ({type(e).__name__}: {e}).") from None
        self.imgsz = int(imgsz)

    def segment(self, view, detections: Detections) -> Detections:
        rgb = np.asarray(view.rgb)
        h, w = rgb.shape[:2]
        n = len(detections)
        masks = np.zeros((n, h, w), bool)
        boxes = clip_xyxy(detections.xyxy, w, h)
        ok = np.flatnonzero((boxes[:, 2] > boxes[:, 0]) & (boxes[:, 3] > boxes[:, 1]))
        if len(ok):
            res = self.model(np.ascontiguousarray(rgb[..., ::-1]), bboxes=boxes[ok].tolist(),
                             device="cpu", verbose=False)[0]
            if res.masks is not None:
                got = res.masks.data.cpu().numpy() > 0.5
                if got.shape[1:] != (h, w):
                    import cv2

                    got = np.stack([cv2.resize(m.astype(np.uint8), (w, h), interpolation=cv2.INTER_NEAREST)
                                    for m in got]).astype(bool)
                masks[ok[: len(got)]] = got[: len(ok)]
        out = detections[np.arange(n)]
        out.mask = masks
        return out


@register_detector("yolo")
def _make_yolo(path: str | None = None, **kwargs) -> YoloDetector:
    return YoloDetector(path, **kwargs)


@register_segmenter("sam")
def _make_sam(path: str | None = None, **kwargs) -> SamSegmenter:
    return SamSegmenter(path, **kwargs)
