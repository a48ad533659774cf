"""A tiny analytic world for the Level-1 tests: yawed boxes in a rectangular room, ray-cast
exactly (z-depth and instance images), so expected positions are known to the millimetre."""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest

from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D
from ambinav.mapping.sweep import Sweep, View, view_yaws


@dataclass
class Box:
    scene_id: str
    center: tuple[float, float]  # footprint centre (m)
    size: tuple[float, float, float]  # along own x, y, z
    yaw: float = 0.0
    bottom: float = 0.0
    color: tuple[int, int, int] = (200, 60, 40)


def raycast(boxes: list[Box], room: tuple[float, float, float], view_pose: Pose2D, K: CameraIntrinsics,
            mount: CameraMount, noise: float = 0.0, rng=None):
    """(rgb (H, W, 3) uint8, depth (H, W) float32 z-depth, instances (H, W) uint16) of one view."""
    from ambinav.geometry.camera import T_map_cam_from

    T = T_map_cam_from(view_pose, mount)
    u, v = np.meshgrid(np.arange(K.width) + 0.5, np.arange(K.height) + 0.5)
    d_cam = np.stack([(u - K.cx) / K.fx, (v - K.cy) / K.fy, np.ones_like(u)], -1).reshape(-1, 3)
    d = d_cam @ T[:3, :3].T  # ray per unit z-depth, map frame
    o = T[:3, 3]
    best = np.full(len(d), np.inf)
    inst = np.zeros(len(d), np.uint16)
    rgb = np.tile(np.array([180, 180, 170], np.uint8), (len(d), 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis, lo, hi in ((0, 0.0, room[0]), (1, 0.0, room[1]), (2, 0.0, room[2])):
            for plane in (lo, hi):
                t = (plane - o[axis]) / d[:, axis]
                t[t <= 0] = np.inf
                closer = t < best
                best[closer] = t[closer]
                rgb[closer] = (120, 100, 80) if axis == 2 and plane == 0 else (200, 200, 190)
        for k, b in enumerate(boxes):
            c, s = math.cos(b.yaw), math.sin(b.yaw)
            R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
            ctr = np.array([b.center[0], b.center[1], b.bottom + b.size[2] / 2])
            ol = R.T @ (o - ctr)
            dl = d @ R
            half = np.asarray(b.size) / 2
            t1, t2 = (-half - ol) / dl, (half - ol) / dl
            tn = np.nanmax(np.minimum(t1, t2), axis=1)
            tf = np.nanmin(np.maximum(t1, t2), axis=1)
            hit = (tn <= tf) & (tn > 0) & (tn < best)
            best[hit] = tn[hit]
            inst[hit] = k + 1
            rgb[hit] = b.color
    depth = best.astype(np.float32)
    if noise:
        rng = rng or np.random.default_rng(0)
        depth = depth + rng.normal(0, noise, depth.shape).astype(np.float32) * depth ** 2
    shape = (K.height, K.width)
    return rgb.reshape(*shape, 3), depth.reshape(shape), inst.reshape(shape)


def make_sweep(boxes, pose=(4.0, 3.2, 0.0), sweep_id="p1", room=(8.0, 6.5, 2.8), width=160, height=120,
               hfov=math.radians(70), omega=8, noise=0.0, pitch=0.0, seed=0) -> Sweep:
    K = CameraIntrinsics.from_fov(width, height, hfov)
    mount = CameraMount(height=1.1, pitch=pitch)
    p = Pose2D(*pose)
    rng = np.random.default_rng(seed)
    views = []
    for i, yaw in enumerate(view_yaws(p.yaw, omega)):
        vp = Pose2D(p.x, p.y, yaw)
        rgb, depth, inst = raycast(boxes, room, vp, K, mount, noise, rng)
        views.append(View(i, rgb, depth, K, vp, mount, inst))
    return Sweep(sweep_id, p, views, {k + 1: b.scene_id for k, b in enumerate(boxes)})


MEETING = [
    Box("chair-1", (6.0, 3.2), (0.55, 0.55, 0.9), 0.3),
    Box("chair-2", (5.8, 4.4), (0.55, 0.55, 0.9), -0.4, color=(40, 60, 200)),
    Box("chair-3", (2.5, 4.6), (0.55, 0.55, 0.9), 1.0),
    Box("table-1", (4.0, 5.4), (1.6, 0.8, 0.75), 0.0, color=(150, 110, 60)),
    Box("chair-4", (2.2, 1.5), (0.55, 0.55, 0.9), 2.0),
    Box("cabinet-1", (6.8, 1.0), (0.45, 0.9, 1.0), math.pi / 2, color=(230, 230, 230)),
]


@pytest.fixture(scope="session")
def synth():
    """The analytic world: ``synth.MEETING`` boxes, ``synth.Box``, ``synth.make_sweep``."""
    return SimpleNamespace(MEETING=MEETING, Box=Box, make_sweep=make_sweep, raycast=raycast,
                           truth={b.scene_id: b for b in MEETING})


@pytest.fixture(scope="session")
def meeting_sweep():
    return make_sweep(MEETING)


# A small furnished room rendered by the simulator (MuJoCo, depth noise on), for what the
# analytic boxes cannot show: chairs with backrests, a sofa, colours under the simulator's light.
ROOM = {
    "name": "l1-test-room", "seed": 3,
    "room": {"polygon": [[0, 0], [7, 0], [7, 5.5], [0, 5.5]], "height": 2.8},
    "objects": [
        {"id": "chair-1", "category": "chair", "position": [5.0, 2.7], "yaw": 3.1416, "color": "red", "style": "office"},
        {"id": "chair-2", "category": "chair", "position": [3.6, 4.3], "yaw": -1.5708, "color": "blue", "style": "four-leg"},
        {"id": "chair-3", "category": "chair", "position": [2.0, 2.9], "yaw": 0.0, "color": "green", "style": "office"},
        {"id": "chair-4", "category": "chair", "position": [3.4, 1.1], "yaw": 1.5708, "color": "orange", "style": "four-leg"},
        {"id": "chair-5", "category": "chair", "position": [5.2, 1.3], "yaw": 2.36, "color": "black", "style": "office"},
        {"id": "sofa-1", "category": "sofa", "position": [0.9, 4.3], "yaw": -0.7854, "color": "gray", "style": "armchair"},
        {"id": "cabinet-1", "category": "cabinet", "position": [6.76, 4.2], "yaw": 3.1416, "color": "white"},
        {"id": "whiteboard-1", "category": "whiteboard", "position": [3.5, 5.47], "yaw": -1.5708},
        {"id": "table-1", "category": "table", "position": [1.2, 1.0], "size": [0.62, 0.46, 0.72], "color": "wood"},
        {"id": "table-2", "category": "table", "position": [2.0, 1.0], "size": [0.62, 0.46, 0.72], "color": "wood"},
        {"id": "table-3", "category": "table", "position": [5.9, 4.6], "size": [0.62, 0.46, 0.72], "color": "wood"},
    ],
    "snapshot_points": [{"id": "p1", "pose": [3.5, 2.7, 0.0]}],
}


@pytest.fixture(scope="session")
def rendered_room(tmp_path_factory):
    """(scene spec, [Sweep]) of ``ROOM`` rendered at 320x240, 8 views, depth noise on."""
    from ambinav.mapping.sweep import load_sweep
    from ambinav.sim.render import render_scene
    from ambinav.sim.scene import SceneSpec

    out = tmp_path_factory.mktemp("l1room")
    scene = SceneSpec.model_validate(ROOM)
    dirs = render_scene(scene, out, width=320, height=240)
    return scene, [load_sweep(d) for d in dirs]
