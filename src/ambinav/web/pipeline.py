"""The steps the demo and the console share: render a room, map it with offline perception,
name the scene's objects by the map's ids, take a new sweep where the robot stands.

    paths = render_room(generate_scene("meeting-room-1"), "out/demo/render")
    omap, notes = map_room([load_sweep(p) for p in paths])     # ssd + depth, sim where it must
    truth = truth_map(load_scene("out/demo/render/scene.json"), omap)

Perception ``ssd`` is MobileNetV2-SSD (Open Images) with the ``depth`` segmenter. That model
knows chairs, tables, cups, bottles, laptops, monitors and books; for every other category of
the simulator (sofa, whiteboard, window, door, plant, ...) no offline detector exists here, so
those objects come from the simulator's instance masks (``sim``), and the notes say which.
"""

from __future__ import annotations

import zlib
from collections import Counter
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import MapObject, ObjectMap
from ambinav.mapping.sweep import Sweep, View, save_sweep, view_yaws
from ambinav.perception.base import Detections

# Scene categories the SSD model reports (its "Desk"/"Table" cover desks and coffee tables,
# "Mug"/"Coffee cup" cover mugs); everything else needs the simulator's masks.
SSD_COVERS = frozenset({"chair", "table", "desk", "coffee table", "cup", "mug", "bottle", "laptop",
                        "monitor", "book"})

Progress = Callable[[float, str], None]  # (fraction done 0..1, what is happening)

# An SSD detection whose depth mask lies at least this much on one fallback object's instance
# mask is that object seen by the wrong model (SSD calls a sofa "Chair", a cabinet "Table").
ON_FALLBACK = 0.5


class FallbackDetector:
    """``ssd`` boxes with ``depth`` masks, plus ``sim`` instance masks for the categories in no
    offline model. Detections carry masks, so ``build_object_map(..., segmenter=None)``.

    The rule where the two meet: an SSD detection whose depth mask lies for ``ON_FALLBACK`` or
    more of its pixels on one fallback object's instance mask is dropped, since SSD cannot
    know that category and would otherwise map a second, wrong object in its place (a "chair"
    the size of the sofa). A chair standing in front of a sofa keeps its own pixels and stays.
    """

    name = "ssd+depth (sim fallback)"

    def __init__(self, covers: frozenset[str] = SSD_COVERS):
        from ambinav.perception.base import make_detector, make_segmenter

        self.ssd = make_detector("ssd")
        self.depth = make_segmenter("depth")
        self.sim = make_detector("sim")
        self.covers = covers
        self.fallback: Counter = Counter()  # category -> detections taken from the simulator
        self.dropped: Counter = Counter()  # (ssd category, fallback category) -> SSD detections dropped

    def detect(self, view: View) -> Detections:
        h, w = view.depth.shape[:2]
        d = self.ssd.detect(view)
        if len(d):
            d = self.depth.segment(view, d)
            d.meta.pop("warnings", None)
        else:
            d = Detections.empty(h, w)
        if view.instances is None:
            return d
        s = self.sim.detect(view)
        keep = np.array([c not in self.covers for c in s.category], bool)
        s = s[keep]
        self.fallback.update(str(c) for c in s.category)
        if not len(s):
            return d
        d = self._drop_on_fallback(d, s)
        return Detections(np.concatenate([d.xyxy, s.xyxy]), np.concatenate([d.score, s.score]),
                          np.concatenate([d.category, s.category]), np.concatenate([d.mask, s.mask]),
                          np.concatenate([np.full(len(d), -1), s.instance]), {"detector": self.name})

    def _drop_on_fallback(self, d: Detections, s: Detections) -> Detections:
        """``d`` (SSD, depth masks) without the detections lying mostly on a mask of ``s`` (sim)."""
        if not len(d):
            return d
        a = d.mask.reshape(len(d), -1).astype(np.float32)
        b = s.mask.reshape(len(s), -1).astype(np.float32)
        shared = a @ b.T  # (n_ssd, n_sim) pixels in both masks
        frac = shared / np.maximum(a.sum(1), 1.0)[:, None]
        best = frac.argmax(1)
        drop = frac[np.arange(len(d)), best] >= ON_FALLBACK
        self.dropped.update((str(d.category[i]), str(s.category[best[i]])) for i in np.flatnonzero(drop))
        return d[~drop]


def map_room(sweeps: list[Sweep], perception: str = "ssd") -> tuple[ObjectMap, list[str]]:
    """Level-1 over the sweeps; returns the map and plain-words notes on how it was made.

    ``perception``: ``ssd`` (the offline model, sim fallback where it must) or ``sim``
    (the simulator's exact instance masks for everything).
    """
    from ambinav.mapping.level1 import build_object_map

    if perception == "sim":
        omap = build_object_map(sweeps, detector="sim", segmenter="sim")
        omap.extra.update({"detector": "sim", "segmenter": "sim"})
        return omap, ["All objects come from the simulator's instance masks (perception 'sim')."]
    if perception != "ssd":
        raise InputError(f"perception {perception!r}: choose ssd or sim.")
    det = FallbackDetector()
    omap = build_object_map(sweeps, detector=det, segmenter=None)
    omap.extra.update({"detector": "ssd", "segmenter": "depth",
                       "sim_fallback": sorted(det.fallback)})
    notes = ["Chairs, tables, cups, bottles, laptops, monitors and books: detected by the offline "
             "SSD model (Open Images), masks from depth."]
    if det.fallback:
        cats = ", ".join(f"{c} ({n})" for c, n in sorted(det.fallback.items()))
        notes.append(f"No offline detector knows these categories, so they come from the simulator's "
                     f"instance masks: {cats} detections.")
    if det.dropped:
        said = ", ".join(f"{n} '{a}' on a {b}" for (a, b), n in sorted(det.dropped.items()))
        notes.append(f"SSD detections lying on an object from the simulator's masks were dropped "
                     f"(that object is not in the model's categories): {said}.")
    return omap, notes


def render_room(scene, out_dir: str | Path, *, width: int = 640, height: int = 480,
                progress: Progress | None = None) -> list[Path]:
    """Render every snapshot point of a scene (sweeps, LiDAR map.yaml) into ``out_dir``."""
    from ambinav.sim.render import render_scene

    def step(done: int, total: int, label: str) -> None:
        if progress:
            progress(done / total, f"rendering {label}: view {done} of {total}")

    return render_scene(scene, out_dir, width=width, height=height, progress=step)


def take_sweep(scene, pose: Pose2D, sweep_id: str, out_dir: str | Path, *, omega: int = 8,
               width: int = 640, height: int = 480, progress: Progress | None = None) -> Path:
    """Render ω views at the robot's pose (as the robot turning on the spot would record them)
    and save them as the sweep directory ``out_dir``; returns it."""
    from ambinav.geometry.camera import CameraIntrinsics
    from ambinav.sim.noise import add_depth_noise
    from ambinav.sim.render import DEFAULT_HFOV, DEFAULT_MOUNT, Simulator

    if isinstance(scene, str | Path):
        from ambinav.sim.scene import load_scene

        scene = load_scene(scene)
    K = CameraIntrinsics.from_fov(width, height, DEFAULT_HFOV)
    rng = np.random.default_rng([zlib.crc32(sweep_id.encode()), 11])
    views = []
    with Simulator(scene, K, DEFAULT_MOUNT) as sim:
        for i, yaw in enumerate(view_yaws(pose.yaw, omega)):
            vpose = Pose2D(pose.x, pose.y, yaw)
            rgb, depth, inst = sim.view(vpose)
            views.append(View(i, rgb, add_depth_noise(depth, rng), K, vpose, DEFAULT_MOUNT, inst))
            if progress:
                progress((i + 1) / omega, f"sweep {sweep_id}: view {i + 1} of {omega}")
        sweep = Sweep(sweep_id, pose, views, dict(sim.world.instance_ids), extra={"noise": True})
    return save_sweep(sweep, out_dir)


def truth_map(scene, omap: ObjectMap, radius: float = 0.5) -> tuple[ObjectMap, dict[str, str]]:
    """The scene's objects at their true places, named by the map id each was matched to (so
    a simulated user's words and the robot's ids agree); and scene id -> that name."""
    from ambinav.mapping.error import TruthObject, match
    from ambinav.sim.scene import as_scene, object_box

    scene = as_scene(scene)
    truth = [TruthObject(o.id, o.category, np.asarray(o.position, float)) for o in scene.objects]
    pairs = match(omap, truth, radius)
    names = {truth[j].id: omap.objects[i].id for i, j in pairs}
    objs = []
    for o in scene.objects:
        center, size, yaw = object_box(scene, o.id)
        objs.append(MapObject(names.get(o.id, o.id), o.category, center, size, yaw, color=o.color))
    return ObjectMap(objs, omap.snapshot_points), {o.id: names.get(o.id, o.id) for o in scene.objects}


def mark_view(omap: ObjectMap, sweep: Sweep, index: int, highlight=(), *, only_highlight: bool = False,
              width: int | None = None, shown: int | None = None) -> np.ndarray:
    """View ``index`` of ``sweep`` (H, W, 3) RGB with the map's boxes and id tags, scaled down to
    ``width``; ``highlight`` ids emphasised (and, with ``only_highlight``, the only ones drawn).
    ``shown``: the width the picture is displayed at, so tags come out ~11 px high on screen."""
    import cv2

    from ambinav.marks.draw import annotate

    boxes, ids = [], []
    for o in omap.objects:
        for r in o.views:
            if r.sweep == sweep.id and r.view == index:
                boxes.append(r.bbox)
                ids.append(o.id)
                break
    hl = set(highlight)
    if hl and only_highlight:
        keep = [k for k, i in enumerate(ids) if i in hl]
        boxes, ids = [boxes[k] for k in keep], [ids[k] for k in keep]
    rgb = sweep.views[index].rgb
    k = 1.0
    if width is not None and width < rgb.shape[1]:
        k = width / rgb.shape[1]
        rgb = cv2.resize(rgb, (width, round(rgb.shape[0] * k)), interpolation=cv2.INTER_AREA)
    font = None
    if shown:  # HERSHEY_SIMPLEX is ~22 px high at scale 1
        font = float(np.clip(11.0 * rgb.shape[1] / shown / 22.0, 0.3, 3.0))
    return annotate(rgb, np.asarray(boxes, float).reshape(-1, 4) * k, ids, hl, font_scale=font)

