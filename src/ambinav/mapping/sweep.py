"""Sweep directories: what a robot (or the simulator) records at one snapshot point.

Layout (DESIGN.md, a contract)::

    sweep.json            {"id", "pose", "intrinsics", "mount", "views": [...], "instances": ...}
    rgb_<i>.png           HxWx3 uint8
    depth_<i>.npy         HxW float32 metres of z-depth; 0 or NaN = no reading
    instances_<i>.png     optional uint16 instance ids, 0 = none
    instances.json        optional {"<value>": "<scene object id>"}

Each view records the robot pose at which it was taken (a real robot's in-place turn drifts),
so ``T_map_cam`` is exact per view.

    sweep = load_sweep("out/render/p1")
    sweep.views[3].T_map_cam          # (4, 4)
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from ambinav.errors import InputError, NotFoundError
from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, T_map_cam_from

SWEEP_FILE = "sweep.json"


@dataclass
class View:
    """One RGB-D view: rgb (H, W, 3) uint8, depth (H, W) float32 metres, optional instances (H, W) uint16."""

    index: int
    rgb: np.ndarray
    depth: np.ndarray
    intrinsics: CameraIntrinsics
    pose: Pose2D
    mount: CameraMount
    instances: np.ndarray | None = None
    # The sweep's instance value -> scene id table (shared), so a detector given only a view can name them.
    instance_ids: dict[int, str] = field(default_factory=dict)

    @property
    def T_map_cam(self) -> np.ndarray:
        return _T_map_cam(self.pose, self.mount).copy()


@functools.lru_cache(maxsize=4096)
def _T_map_cam(pose: Pose2D, mount: CameraMount) -> np.ndarray:
    # Level-1 asks for every view's transform on each map it makes; poses and mounts are frozen
    return T_map_cam_from(pose, mount)


@dataclass
class Sweep:
    """The ω views of one snapshot point, with the instance-value -> scene id table when known."""

    id: str
    pose: Pose2D
    views: list[View]
    instance_ids: dict[int, str] = field(default_factory=dict)
    path: Path | None = None
    warnings: list[str] = field(default_factory=list)
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        for v in self.views:
            v.instance_ids = v.instance_ids or self.instance_ids

    @property
    def intrinsics(self) -> CameraIntrinsics:
        return self.views[0].intrinsics


def view_yaws(pose_yaw: float, omega: int = 8) -> list[float]:
    """Robot headings of the ω views of a sweep, starting at the current heading, counter-clockwise."""
    return [pose_yaw + 2.0 * math.pi * i / omega for i in range(omega)]


def save_sweep(sweep: Sweep, out_dir: str | Path) -> Path:
    """Write a sweep directory; returns its path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    views = []
    for v in sweep.views:
        entry = {"index": v.index, "pose": [round(x, 6) for x in v.pose.as_list()],
                 "rgb": f"rgb_{v.index}.png", "depth": f"depth_{v.index}.npy"}
        cv2.imwrite(str(out / entry["rgb"]), cv2.cvtColor(v.rgb, cv2.COLOR_RGB2BGR))
        np.save(out / entry["depth"], v.depth.astype(np.float32))
        if v.instances is not None:
            entry["instances"] = f"instances_{v.index}.png"
            cv2.imwrite(str(out / entry["instances"]), v.instances.astype(np.uint16))
        views.append(entry)
    first = sweep.views[0]
    meta = dict(sweep.extra)
    meta.update({"id": sweep.id, "pose": sweep.pose.as_list(), "intrinsics": first.intrinsics.to_dict(),
                 "mount": first.mount.to_dict(), "views": views})
    if sweep.instance_ids:
        (out / "instances.json").write_text(
            json.dumps({str(k): v for k, v in sorted(sweep.instance_ids.items())}, indent=1))
        meta["instances"] = "instances.json"
    (out / SWEEP_FILE).write_text(json.dumps(meta, indent=1), encoding="utf-8")
    return out


def load_sweep(path: str | Path) -> Sweep:
    """Read a sweep directory. Views whose files are missing or unreadable are skipped with a
    warning in ``Sweep.warnings``; a sweep with no readable view is an error."""
    path = Path(path)
    meta_path = path / SWEEP_FILE
    if not path.is_dir():
        raise NotFoundError(f"{path}: no such sweep directory.")
    if not meta_path.is_file():
        raise InputError(f"{path}: not a sweep directory (no {SWEEP_FILE}).")
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{meta_path}: not valid JSON ({e}).") from None
    if not isinstance(meta, dict):
        raise InputError(f"{meta_path}: expected a JSON object.")
    for key in ("pose", "intrinsics", "views"):
        if key not in meta:
            raise InputError(f"{meta_path}: missing field {key!r}.")
    K = CameraIntrinsics.from_dict(meta["intrinsics"], f"{meta_path}: intrinsics")
    mount = CameraMount.from_dict(meta.get("mount"), f"{meta_path}: mount")
    pose = Pose2D.parse(meta["pose"], f"{meta_path}: pose")
    if not isinstance(meta["views"], list) or not meta["views"]:
        raise InputError(f"{meta_path}: 'views' must be a non-empty list.")
    warnings: list[str] = []
    omega = len(meta["views"])
    views = []
    skipped: dict[str, list[int]] = {}  # reason -> view indices, so eight equal reasons read as one
    for j, entry in enumerate(meta["views"]):
        idx = entry.get("index", j) if isinstance(entry, dict) else j
        try:
            if isinstance(idx, bool) or not isinstance(idx, int) or idx < 0:
                raise InputError(f"index {idx!r} is not a whole number >= 0")
            if any(v.index == idx for v in views):
                raise InputError(f"index {idx} appears twice in 'views'")
            views.append(_load_view(path, entry, idx, K, mount, pose, omega, warnings))
        except InputError as e:
            label = f"view {idx}" if isinstance(idx, int) and not isinstance(idx, bool) else f"views[{j}]"
            warnings.append(f"{label} skipped: {e}")
            skipped.setdefault(str(e), []).append(j)
    if not views:
        reasons = "; ".join(f"{'view' if len(js) == 1 else 'views'} {', '.join(map(str, js))}: {why}"
                            for why, js in skipped.items())
        raise InputError(f"{path}: no readable view ({reasons}).")
    instance_ids: dict[int, str] = {}
    inst_name = meta.get("instances")
    if inst_name:
        try:
            raw = json.loads((path / inst_name).read_text(encoding="utf-8"))
            instance_ids = {int(k): str(v) for k, v in raw.items()}
        except (OSError, ValueError, AttributeError) as e:
            warnings.append(f"{inst_name} unreadable, instance ids ignored: {e}")
    known = {"id", "pose", "intrinsics", "mount", "views", "instances"}
    return Sweep(str(meta.get("id", path.name)), pose, views, instance_ids, path, warnings,
                 {k: v for k, v in meta.items() if k not in known})


def _load_view(root: Path, entry, idx: int, K: CameraIntrinsics, mount: CameraMount,
               pose: Pose2D, omega: int, warnings: list[str]) -> View:
    if not isinstance(entry, dict) or "rgb" not in entry or "depth" not in entry:
        raise InputError("needs 'rgb' and 'depth' file names")
    rgb_path, depth_path = root / entry["rgb"], root / entry["depth"]
    for p in (rgb_path, depth_path):
        if not p.is_file():
            raise InputError(f"{p.name} is missing")
    bgr = cv2.imread(str(rgb_path), cv2.IMREAD_COLOR)
    if bgr is None:
        raise InputError(f"{rgb_path.name} is not a readable image")
    try:
        depth = np.load(depth_path, allow_pickle=False)
    except (ValueError, OSError) as e:
        raise InputError(f"{depth_path.name} is not a .npy array ({e})") from None
    if depth.ndim != 2:
        raise InputError(f"{depth_path.name} has shape {depth.shape}, expected (H, W)")
    if depth.shape != bgr.shape[:2]:
        raise InputError(f"rgb {bgr.shape[1]}x{bgr.shape[0]} and depth {depth.shape[1]}x{depth.shape[0]} differ in size")
    if depth.shape != (K.height, K.width):
        raise InputError(f"image is {depth.shape[1]}x{depth.shape[0]} but intrinsics say {K.width}x{K.height}")
    if np.issubdtype(depth.dtype, np.integer):
        # 16UC1 depth images count millimetres (REP 118); the sweep format wants float32 metres
        depth = depth.astype(np.float32) / 1000.0
        note = "depth files hold integers; read as millimetres"
        if note not in warnings:
            warnings.append(note)
    elif not np.issubdtype(depth.dtype, np.floating):
        raise InputError(f"{depth_path.name} holds {depth.dtype} values, expected float32 metres")
    depth = depth.astype(np.float32, copy=False)
    if "pose" in entry:
        vpose = Pose2D.parse(entry["pose"], f"views[{idx}].pose")
    else:
        vpose = Pose2D(pose.x, pose.y, view_yaws(pose.yaw, omega)[idx % omega])
    inst = None
    if entry.get("instances"):
        ip = root / entry["instances"]
        inst = cv2.imread(str(ip), cv2.IMREAD_UNCHANGED) if ip.is_file() else None
        if inst is None or inst.shape[:2] != depth.shape:
            inst = None
    return View(idx, cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), depth, K, vpose, mount, inst)


def clean_depth(depth: np.ndarray, max_range: float = 10.0) -> np.ndarray:
    """Depth with NaN, inf, zero, negative and out-of-range readings set to NaN (no reading)."""
    d = depth.astype(np.float32, copy=True)
    d[~np.isfinite(d) | (d <= 0) | (d > max_range)] = np.nan
    return d


def image_sweep(sweep_id: str, pose: Pose2D, images: list[str | Path], hfov: float = math.radians(70.0)) -> Sweep:
    """A sweep of colour images only (published datasets such as VisDia): view i is ``images[i]``,
    turned 360/ω degrees from ``pose``, with no depth reading (NaN) and intrinsics from ``hfov``.

    Enough to show the marked views to a VLM; Level-1 mapping needs depth and cannot use it.
    """
    views = []
    for i, p in enumerate(images):
        bgr = cv2.imread(str(p), cv2.IMREAD_COLOR)
        if bgr is None:
            raise InputError(f"{p}: not a readable image.")
        h, w = bgr.shape[:2]
        K = CameraIntrinsics.from_fov(w, h, hfov)
        yaw = view_yaws(pose.yaw, len(images))[i]
        views.append(View(i, cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), np.full((h, w), np.nan, np.float32), K,
                          Pose2D(pose.x, pose.y, yaw), CameraMount()))
    if not views:
        raise InputError(f"snapshot point {sweep_id}: no images.")
    return Sweep(sweep_id, pose, views, extra={"source": "images"})


def map_image_sweeps(omap) -> list[Sweep]:
    """The sweep an object map's ``"images"`` make (imported data): the views of its first
    snapshot point; none when the map lists no images."""
    images = omap.extra.get("images")
    if not images or not isinstance(images, list) or not omap.snapshot_points:
        return []
    sp = omap.snapshot_points[0]
    return [image_sweep(sp.id, sp.pose, images)]
