"""Run the yolo/sam adapters on a real sweep in an interpreter that has ultralytics (.venv-ultra).

    .venv-ultra/bin/python tests/perception/ultra_worker.py SWEEP_DIR WORK_DIR    # prints one JSON line

Builds random-weight models from ultralytics' packaged architectures (nothing downloaded):
YOLOv8n with the COCO names, YOLOv8n-seg, a FastSAM (a one-class YOLOv8-seg, as FastSAM-s is) and a
MobileSAM. Any connection to a host other than this machine is refused and recorded, so the test
can check that ultralytics stayed offline. test_ultra.py reads the figures printed here.
"""

from __future__ import annotations

import json
import os
import socket
import sys
import time
from pathlib import Path

NETWORK: list[str] = []
_connect, _getaddrinfo = socket.socket.connect, socket.getaddrinfo
LOCAL = {"localhost", "127.0.0.1", "::1", "", None}


def _guarded_connect(sock, address):
    host = address[0] if isinstance(address, tuple) else None
    if sock.family != socket.AF_UNIX and not (host in LOCAL or str(host).startswith("127.")):
        NETWORK.append(f"connect {address!r}")
        raise OSError(f"test_ultra: no network ({address!r})")
    return _connect(sock, address)


def _guarded_getaddrinfo(host, *args, **kwargs):
    if not (host in LOCAL or str(host).startswith("127.")):
        NETWORK.append(f"lookup {host!r}")
        raise socket.gaierror(f"test_ultra: no network ({host!r})")
    return _getaddrinfo(host, *args, **kwargs)


def _summary(dets, seconds: float) -> dict:
    mask = dets.mask
    return {"n": len(dets), "xyxy_shape": list(dets.xyxy.shape), "score_shape": list(dets.score.shape),
            "xyxy_min": float(dets.xyxy.min()) if len(dets) else 0.0,
            "x_max": float(dets.xyxy[:, [0, 2]].max()) if len(dets) else 0.0,
            "y_max": float(dets.xyxy[:, [1, 3]].max()) if len(dets) else 0.0,
            "categories": sorted({str(c) for c in dets.category}),
            "mask_shape": None if mask is None else list(mask.shape),
            "mask_dtype": None if mask is None else str(mask.dtype),
            "mask_pixels": None if mask is None else [int(m.sum()) for m in mask],
            "score_range": [float(dets.score.min()), float(dets.score.max())] if len(dets) else [],
            "meta": {k: v for k, v in dets.meta.items() if isinstance(v, str | int | float)},
            "seconds": round(seconds, 3)}


def main(sweep_dir: str, work: str) -> dict:
    work_dir = Path(work)
    work_dir.mkdir(parents=True, exist_ok=True)
    os.environ["YOLO_CONFIG_DIR"] = str(work_dir / "config")  # settings.json here, not in $HOME
    socket.socket.connect, socket.getaddrinfo = _guarded_connect, _guarded_getaddrinfo

    t0 = time.perf_counter()
    from ambinav.errors import InputError
    from ambinav.mapping.sweep import load_sweep
    from ambinav.perception.base import make_detector, make_segmenter
    from ambinav.perception.ultra import _ultralytics, box_masks

    u = _ultralytics()  # the adapter's own import, with its offline settings
    import numpy as np
    import torch
    import yaml
    from ultralytics.models.sam.build import build_mobile_sam
    from ultralytics.nn.tasks import SegmentationModel

    out: dict = {"versions": {"torch": torch.__version__, "ultralytics": u.__version__},
                 "import_s": round(time.perf_counter() - t0, 2)}
    torch.manual_seed(0)
    coco = yaml.safe_load((Path(u.__file__).parent / "cfg/datasets/coco.yaml").read_text())["names"]
    out["coco_names"] = [coco[i] for i in sorted(coco)]

    paths = {}
    for key, cfg, names in [("yolo", "yolov8n.yaml", coco), ("yolo_seg", "yolov8n-seg.yaml", coco),
                            ("fastsam", "yolov8n-seg.yaml", {0: "object"})]:
        model = u.YOLO(cfg)
        if key == "fastsam":  # FastSAM is a one-class YOLOv8-seg: the same network with nc=1
            one = SegmentationModel(cfg, nc=1, verbose=False)
            one.args, one.task = model.model.args, model.model.task
            model.model = one
        model.model.names = names
        paths[key] = work_dir / {"yolo": "yolov8n-random.pt", "yolo_seg": "yolov8n-seg-random.pt",
                                 "fastsam": "fastsam-random.pt"}[key]
        model.save(str(paths[key]))
    paths["mobile_sam"] = work_dir / "mobile_sam.pt"  # the file name tells ultralytics the architecture
    torch.save(build_mobile_sam().state_dict(), paths["mobile_sam"])

    masks: dict = {}
    sweep = load_sweep(sweep_dir)
    view = sweep.views[0]
    out["image"] = list(view.rgb.shape)

    t = time.perf_counter()
    dets = make_detector(f"yolo:{paths['yolo']}", conf=0.0).detect(view)
    out["yolo"] = _summary(dets, time.perf_counter() - t)
    t = time.perf_counter()
    out["yolo_again"] = _summary(make_detector(f"yolo:{paths['yolo']}", conf=0.0).detect(view),
                                 time.perf_counter() - t)
    t = time.perf_counter()
    out["yolo_seg"] = _summary(make_detector(f"yolo:{paths['yolo_seg']}", conf=0.0).detect(view),
                               time.perf_counter() - t)
    t = time.perf_counter()
    out["yolo_strict"] = _summary(make_detector(f"yolo:{paths['yolo']}", conf=0.99).detect(view),
                                  time.perf_counter() - t)

    boxes = make_detector("sim").detect(view)  # real boxes (the simulator's), as prompts
    out["prompts"] = _summary(boxes, 0.0)
    inside = box_masks(boxes.xyxy, *view.depth.shape)
    runs = {"mobile_sam": {}, "fastsam": {"conf": 0.0}, "mobile_sam_strict": None}
    for key, kwargs in runs.items():
        if key == "mobile_sam_strict":  # drop about half of SAM's masks: each box is then asked alone
            scores = np.array(out["mobile_sam"]["mask_score"], float)
            kwargs = {"conf": float(np.median(scores))}
            out["strict_conf"] = kwargs["conf"]
        seg = make_segmenter(f"sam:{paths[key.replace('_strict', '')]}", **kwargs)
        t = time.perf_counter()
        dets = seg.segment(view, boxes)
        out[key] = _summary(dets, time.perf_counter() - t)
        out[key]["mask_score"] = [None if np.isnan(x) else x for x in dets.meta["mask_score"]]
        out[key]["outside_box"] = int((dets.mask & ~inside).sum())
        masks[key] = dets.mask
    keep = np.array([x is not None for x in out["mobile_sam_strict"]["mask_score"]])
    a, b = masks["mobile_sam"][keep], masks["mobile_sam_strict"][keep]
    out["strict_vs_all_iou"] = [float((x & y).sum() / max((x | y).sum(), 1)) for x, y in zip(a, b, strict=True)]

    errors = {}
    junk = work_dir / "junk" / "mobile_sam.pt"  # a name SAM knows, bytes that are no model
    junk.parent.mkdir(exist_ok=True)
    junk.write_bytes(b"not a model")
    unnamed = work_dir / "weights.pt"  # a real SAM state dict under a name that tells no architecture
    unnamed.write_bytes(paths["mobile_sam"].read_bytes())
    for key, make, spec in [("yolo_junk", make_detector, f"yolo:{junk}"),
                            ("sam_junk", make_segmenter, f"sam:{junk}"),
                            ("sam_unnamed", make_segmenter, f"sam:{unnamed}")]:
        try:
            make(spec)
            errors[key] = None
        except InputError as e:
            errors[key] = str(e)
    out["errors"] = errors
    out["network"] = NETWORK
    out["total_s"] = round(time.perf_counter() - t0, 2)
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1], sys.argv[2])))
