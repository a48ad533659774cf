"""Render a scene at its snapshot points: ω RGB-D views with instance masks, LiDAR maps and
contact sheets.

    ambinav sim render scenes/meeting-room-1.json --out out/render

    paths = render_scene(load_scene("scene.json"), "out/render")   # one sweep dir per point
    sim = Simulator(scene); rgb, depth, inst = sim.view(Pose2D(4, 3, 0))

Output (DESIGN.md): ``<out>/<point id>/`` sweep directories (rgb, z-depth, instances +
instances.json), ``map.yaml|pgm`` (LiDAR log-odds map), ``map_gt.yaml|pgm`` (ground truth),
``contact_<point>.png`` and ``contact.png`` (all points), and a copy of ``scene.json``.
"""

from __future__ import annotations

import json
import math
import zlib
from collections.abc import Callable
from pathlib import Path

import cv2
import mujoco
import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, T_map_cam_from
from ambinav.mapping.sweep import Sweep, View, save_sweep, view_yaws
from ambinav.sim.contact import contact_sheet
from ambinav.sim.lidar import ground_truth_map, lidar_map
from ambinav.sim.noise import add_depth_noise
from ambinav.sim.scene import SceneSpec, as_scene, load_scene
from ambinav.sim.world import build_world

DEFAULT_HFOV = math.radians(70.0)
DEFAULT_MOUNT = CameraMount(height=1.1, pitch=0.15)  # ~8.6° down: chairs near the robot stay in view

# MuJoCo's optical frame looks along -z with y up; ours looks along +z with y down.
_FLIP = np.diag([1.0, -1.0, -1.0])


class Simulator:
    """One compiled world and one offscreen renderer, reused across views."""

    def __init__(self, scene: SceneSpec | dict, intrinsics: CameraIntrinsics | None = None,
                 mount: CameraMount = DEFAULT_MOUNT):
        self.scene = as_scene(scene)
        K = intrinsics or CameraIntrinsics.from_fov(640, 480, DEFAULT_HFOV)
        if abs(K.fx - K.fy) > 1e-6 * K.fx or abs(K.cx - K.width / 2) > 1e-6 or abs(K.cy - K.height / 2) > 1e-6:
            raise InputError("intrinsics: the simulator renders square pixels with the principal point "
                             "at the image centre (fx = fy, cx = W/2, cy = H/2).")
        self.intrinsics, self.mount = K, mount
        fovy = math.degrees(K.vfov)
        self.world = build_world(self.scene, K.width, K.height, fovy)
        m = self.world.model
        self.cam = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "eye")
        m.cam_fovy[self.cam] = fovy
        self.renderer = mujoco.Renderer(m, K.height, K.width, max_geom=max(10000, m.ngeom + 100))
        self._seg_to_inst = None

    def close(self) -> None:
        self.renderer.close()

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _place_camera(self, pose: Pose2D) -> None:
        T = T_map_cam_from(pose, self.mount)
        d = self.world.data
        d.cam_xpos[self.cam] = T[:3, 3]
        d.cam_xmat[self.cam] = (T[:3, :3] @ _FLIP).ravel()
        self.renderer.update_scene(d, camera=self.cam)

    def view(self, pose: Pose2D) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Render from a robot pose: rgb (H, W, 3) uint8, z-depth (H, W) float32 metres (no noise),
        instances (H, W) uint16 (0 = wall, floor, ceiling or nothing)."""
        self._place_camera(pose)
        r = self.renderer
        rgb = r.render().copy()
        r.enable_depth_rendering()
        depth = r.render().copy()
        r.disable_depth_rendering()
        r.enable_segmentation_rendering()
        seg = r.render()
        r.disable_segmentation_rendering()
        geom = np.where(seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), seg[..., 0], -1)
        lut = np.concatenate([[0], self.world.geom_instance]).astype(np.uint16)
        inst = lut[geom + 1]
        return rgb, depth.astype(np.float32), inst


def render_scene(scene: SceneSpec | dict | str | Path, out_dir: str | Path, *, noise: bool = True,
                 omega: int = 8, width: int = 640, height: int = 480, hfov: float = DEFAULT_HFOV,
                 mount: CameraMount = DEFAULT_MOUNT,
                 progress: Callable[[int, int, str], None] | None = None) -> list[Path]:
    """Render every snapshot point of a scene; returns the sweep directories.

    ``progress(done, total, label)`` is called after each view. Noise is seeded by the scene's
    seed and the point id, so the same scene renders the same bytes."""
    if isinstance(scene, str | Path):
        scene = load_scene(scene)
    scene = as_scene(scene)
    if omega < 1:
        raise InputError(f"omega must be at least 1, got {omega}.")
    if not (16 <= width <= 4096 and 16 <= height <= 4096):
        raise InputError(f"image size {width}x{height} must be between 16 and 4096 pixels a side.")
    if not scene.snapshot_points:
        raise InputError(f"scene {scene.name!r} has no snapshot points to render from.")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "scene.json").write_text(json.dumps(scene.to_dict(), indent=1), encoding="utf-8")
    K = CameraIntrinsics.from_fov(width, height, hfov)
    total = omega * len(scene.snapshot_points)
    paths, sheets = [], []
    with Simulator(scene, K, mount) as sim:
        for pi, point in enumerate(scene.snapshot_points):
            rng = np.random.default_rng([scene.seed or 0, zlib.crc32(point.id.encode())])
            x, y, yaw = point.pose
            views = []
            for i, vyaw in enumerate(view_yaws(yaw, omega)):
                pose = Pose2D(x, y, vyaw)
                rgb, depth, inst = sim.view(pose)
                if noise:
                    depth = add_depth_noise(depth, rng)
                views.append(View(i, rgb, depth, K, pose, mount, inst))
                if progress:
                    progress(pi * omega + i + 1, total, point.id)
            sweep = Sweep(point.id, Pose2D(x, y, yaw), views, dict(sim.world.instance_ids),
                          extra={"scene": scene.name, "noise": noise})
            paths.append(save_sweep(sweep, out / point.id))
            sheet = contact_sheet([v.rgb for v in views], title=f"{scene.name} / {point.id}")
            cv2.imwrite(str(out / f"contact_{point.id}.png"), cv2.cvtColor(sheet, cv2.COLOR_RGB2BGR))
            sheets.append(sheet)
        lidar_rng = np.random.default_rng([scene.seed or 0, 7]) if noise else None
        grid = lidar_map(sim.world, [p.pose[:2] for p in scene.snapshot_points], rng=lidar_rng)
    grid.save(out / "map.yaml")
    ground_truth_map(scene).save(out / "map_gt.yaml")
    cv2.imwrite(str(out / "contact.png"), cv2.cvtColor(np.concatenate(sheets, axis=0), cv2.COLOR_RGB2BGR))
    return paths
