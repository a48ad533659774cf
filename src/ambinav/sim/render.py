"""Render a scene at its snapshot points: ω RGB-D views with instance masks, LiDAR maps and
contact sheets.

    ambinav sim render scenes/meeting-room-1.json --out out/render

    paths = render_scene(load_scene("scene.json"), "out/render")   # one sweep dir per point
    sim = Simulator(scene); rgb, depth, inst = sim.view(Pose2D(4, 3, 0))

Output (DESIGN.md): ``<out>/<point id>/`` sweep directories (rgb, z-depth, instances +
instances.json), ``map.yaml|pgm`` (LiDAR log-odds map), ``map_gt.yaml|pgm`` (ground truth),
``contact_<point>.png`` and ``contact.png`` (all points), and a copy of ``scene.json``. Each
sweep.json records the scene's name and ``scene_hash``; sweep directories an earlier render left
in ``<out>`` for points this scene does not have are removed.
"""

from __future__ import annotations

import hashlib
import json
import math
import shutil
import zlib
from collections.abc import Callable
from pathlib import Path

import cv2
import mujoco
import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, T_map_cam_from
from ambinav.mapping.sweep import SWEEP_FILE, Sweep, View, save_sweep, view_yaws
from ambinav.sim.contact import contact_sheet
from ambinav.sim.lidar import ground_truth_map, lidar_map
from ambinav.sim.noise import add_depth_noise, add_rgb_noise
from ambinav.sim.scene import SceneSpec, as_scene, load_scene
from ambinav.sim.world import build_world

DEFAULT_HFOV = math.radians(70.0)
DEFAULT_MOUNT = CameraMount(height=1.1, pitch=0.15)  # ~8.6° down: chairs near the robot stay in view

CULL_MARGIN = 0.3  # m; geoms this close to the view's edge are still drawn (shadows, rounding)
HIDDEN_GROUP = 5  # a geom group MjvOption does not draw

# MuJoCo's optical frame looks along -z with y up; ours looks along +z with y down.
_FLIP = np.diag([1.0, -1.0, -1.0])


class Simulator:
    """One compiled world and one offscreen GL context, reused across views.

    A view costs two draws: a shaded one read back as RGB, and a flat segmentation draw
    whose colours encode the drawn geom, read back with the depth buffer."""

    def __init__(self, scene: SceneSpec | dict, intrinsics: CameraIntrinsics | None = None,
                 mount: CameraMount = DEFAULT_MOUNT):
        self.scene = as_scene(scene)
        K = intrinsics or CameraIntrinsics.from_fov(640, 480, DEFAULT_HFOV)
        self.intrinsics, self.mount = K, mount
        fovy = math.degrees(K.vfov)
        self.world = build_world(self.scene, K.width, K.height, fovy)
        m = self.world.model
        self.cam = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "eye")
        m.cam_fovy[self.cam] = fovy
        # Any pinhole K: a sensor of 0.1 mm pixels; MuJoCo's principal offset is measured from
        # the principal point to the image centre (checked against analytic depth in the tests).
        px = 1e-4
        m.cam_resolution[self.cam] = (K.width, K.height)
        m.cam_sensorsize[self.cam] = (K.width * px, K.height * px)
        m.cam_intrinsic[self.cam] = (K.fx * px, K.fy * px, (K.width / 2 - K.cx) * px, (K.height / 2 - K.cy) * px)
        self._gl = mujoco.GLContext(K.width, K.height)
        self._gl.make_current()
        self._con = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._con.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._scn = mujoco.MjvScene(m, maxgeom=m.ngeom + 100)
        self._opt = mujoco.MjvOption()
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._camera.fixedcamid = self.cam
        self._rect = mujoco.MjrRect(0, 0, K.width, K.height)
        extent = m.stat.extent
        self._near = np.float32(m.vis.map.znear * extent)
        self._far = np.float32(m.vis.map.zfar * extent)
        # Geoms outside the view are hidden before each draw (see _cull); the world is static, so
        # their bounding spheres are fixed. Planes (rbound 0) are never hidden.
        self._groups = m.geom_group.copy()
        self._centers = self.world.data.geom_xpos.copy()
        self._radii = m.geom_rbound.copy()
        # Side planes of the view frustum in the optical frame, (2, 3) unit normals pointing out.
        tl, tr = K.cx / K.fx, (K.width - K.cx) / K.fx
        self._side_normals = np.array([[-1.0, 0.0, -tl], [1.0, 0.0, -tr]]) / np.sqrt(1 + np.array([[tl], [tr]]) ** 2)

    def close(self) -> None:
        if getattr(self, "_gl", None) is not None:
            self._con.free()
            self._gl.free()
            self._gl = None

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: GL may already be gone
            pass

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _place_camera(self, pose: Pose2D) -> None:
        T = T_map_cam_from(pose, self.mount)
        m, d = self.world.model, self.world.data
        d.cam_xpos[self.cam] = T[:3, 3]
        d.cam_xmat[self.cam] = (T[:3, :3] @ _FLIP).ravel()
        m.geom_group[self._cull(T)] = HIDDEN_GROUP
        try:
            mujoco.mjv_updateScene(m, d, self._opt, None, self._camera, mujoco.mjtCatBit.mjCAT_ALL, self._scn)
        finally:
            m.geom_group[:] = self._groups  # the LiDAR and the next view see every geom again

    def _cull(self, T_map_cam: np.ndarray) -> np.ndarray:
        """(ngeom,) bool: geoms wholly behind the camera or beyond the left or right edge of the
        view (by more than CULL_MARGIN). The software rasteriser pays for every triangle it is
        given, in the shadow map too; most of a large room lies outside a 70-degree view.
        The key light shines straight down, so a hidden geom's shadow falls outside the view too."""
        q = (self._centers - T_map_cam[:3, 3]) @ T_map_cam[:3, :3]  # (ngeom, 3) optical frame
        reach = self._radii + CULL_MARGIN
        out = (q[:, 2] < -reach) | ((q @ self._side_normals.T) > reach[:, None]).any(axis=1)
        return out & (self._radii > 0)

    def _metric_depth(self, buf: np.ndarray) -> np.ndarray:
        """Reversed-Z depth buffer values -> z-depth in metres (the inverse of the perspective
        projection MuJoCo sets up; the same arithmetic as mujoco.Renderer)."""
        zf, zn = self._far, self._near
        c = np.float32(-0.5) * (-(zf + zn) / (zf - zn)) - np.float32(0.5)
        d = np.float32(-0.5) * (-(np.float32(2) * zf * zn) / (zf - zn))
        return (d / (buf.astype(np.float64) + c)).astype(np.float32)

    def view(self, pose: Pose2D) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Render from a robot pose: rgb (H, W, 3) uint8, z-depth (H, W) float32 metres (no noise),
        instances (H, W) uint16 (0 = wall, floor, ceiling or nothing)."""
        K = self.intrinsics
        self._gl.make_current()
        self._place_camera(pose)
        rgb = np.empty((K.height, K.width, 3), np.uint8)
        zbuf = np.empty((K.height, K.width), np.float32)
        flags = self._scn.flags
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = 0
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 0
        mujoco.mjr_render(self._rect, self._scn, self._con)
        mujoco.mjr_readPixels(rgb, None, self._rect, self._con)
        # Depth comes from the segmentation draw: it skips the multisampled buffer, whose
        # resolved depth is off by a few millimetres.
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = 1
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 1
        seg = np.empty((K.height, K.width, 3), np.uint8)
        mujoco.mjr_render(self._rect, self._scn, self._con)
        mujoco.mjr_readPixels(seg, zbuf, self._rect, self._con)
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = 0
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 0
        segid = seg[..., 0].astype(np.int32) | (seg[..., 1].astype(np.int32) << 8) | (seg[..., 2].astype(np.int32) << 16)
        inst = self._segid_table()[np.minimum(segid, self._scn.ngeom + 1)]
        # GL rows start at the bottom
        return rgb[::-1].copy(), self._metric_depth(zbuf[::-1]), inst[::-1].copy()

    def _segid_table(self) -> np.ndarray:
        """(ngeom + 2,) instance value per segmentation id (id = scene geom index + 1; 0 = nothing)."""
        n = self._scn.ngeom
        table = np.zeros(n + 2, np.uint16)
        geom_type = int(mujoco.mjtObj.mjOBJ_GEOM)
        gi = self.world.geom_instance
        for g in self._scn.geoms[:n]:
            if g.segid >= 0 and g.objtype == geom_type:
                table[g.segid + 1] = gi[g.objid]
        return table


def render_scene(scene: SceneSpec | dict | str | Path, out_dir: str | Path, *, noise: bool = True,
                 omega: int = 8, width: int = 640, height: int = 480, hfov: float = DEFAULT_HFOV,
                 mount: CameraMount = DEFAULT_MOUNT, intrinsics: CameraIntrinsics | None = None,
                 progress: Callable[[int, int, str], None] | None = None) -> list[Path]:
    """Render every snapshot point of a scene; returns the sweep directories.

    ``intrinsics`` (any pinhole K) overrides ``width``, ``height`` and ``hfov`` (radians).

    ``noise`` switches the depth and RGB sensor noise (``ambinav.sim.noise``) together.
    ``progress(done, total, label)`` is called after each view. Noise is seeded by the scene's
    seed and the point id, so the same scene renders the same bytes."""
    if isinstance(scene, str | Path):
        scene = load_scene(scene)
    scene = as_scene(scene)
    if omega < 1:
        raise InputError(f"omega must be at least 1, got {omega}.")
    if intrinsics is not None:
        width, height = intrinsics.width, intrinsics.height
    if not (16 <= width <= 4096 and 16 <= height <= 4096):
        raise InputError(f"image size {width}x{height} must be between 16 and 4096 pixels a side.")
    if not (math.isfinite(mount.height) and 0.05 <= mount.height < scene.room.height):
        raise InputError(f"camera height {mount.height} m must lie between 0.05 m and the ceiling "
                         f"({scene.room.height} m).")
    if not (math.isfinite(mount.pitch) and abs(mount.pitch) < math.pi / 2):
        raise InputError(f"camera pitch {mount.pitch} rad must be finite and within ±pi/2.")
    if not (math.isfinite(hfov) and 0 < hfov < math.pi):
        raise InputError(f"horizontal field of view {hfov} rad must be between 0 and pi.")
    if not scene.snapshot_points:
        raise InputError(f"scene {scene.name!r} has no snapshot points to render from.")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: exists and is not a directory; --out needs a directory.")
    out.mkdir(parents=True, exist_ok=True)
    _remove_stale_sweeps(out, {p.id for p in scene.snapshot_points})
    spec_text = json.dumps(scene.to_dict(), indent=1)
    (out / "scene.json").write_text(spec_text, encoding="utf-8")
    # Which scene the sweeps show, so `ambinav map` can refuse to fuse sweeps of different scenes.
    scene_hash = hashlib.sha1(json.dumps(scene.to_dict(), sort_keys=True).encode()).hexdigest()[:12]
    K = intrinsics or CameraIntrinsics.from_fov(width, height, hfov)
    total = omega * len(scene.snapshot_points)
    paths, sheets = [], []
    with Simulator(scene, K, mount) as sim:
        for pi, point in enumerate(scene.snapshot_points):
            rng = np.random.default_rng([scene.seed or 0, zlib.crc32(point.id.encode())])
            # its own stream, so the depth noise of a scene does not change with the RGB model
            rgb_rng = np.random.default_rng([scene.seed or 0, zlib.crc32(point.id.encode()), 1])
            x, y, yaw = point.pose
            views = []
            for i, vyaw in enumerate(view_yaws(yaw, omega)):
                pose = Pose2D(x, y, vyaw)
                rgb, depth, inst = sim.view(pose)
                if noise:
                    depth = add_depth_noise(depth, rng)
                    rgb = add_rgb_noise(rgb, rgb_rng)
                views.append(View(i, rgb, depth, K, pose, mount, inst))
                if progress:
                    progress(pi * omega + i + 1, total, point.id)
            sweep = Sweep(point.id, Pose2D(x, y, yaw), views, dict(sim.world.instance_ids),
                          extra={"scene": scene.name, "scene_hash": scene_hash, "noise": noise})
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


def _remove_stale_sweeps(out: Path, point_ids: set[str]) -> None:
    """Delete the sweep directories (and contact sheets) of an earlier render in ``out`` whose
    point is not one of this scene's, so the folder holds only this scene's sweeps. Only
    rendered sweeps (their sweep.json names a scene) are touched; a robot's stay."""
    for d in sorted(out.iterdir()):
        if not (d.is_dir() and d.name not in point_ids and (d / SWEEP_FILE).is_file()):
            continue
        try:
            rendered = "scene" in json.loads((d / SWEEP_FILE).read_text(encoding="utf-8"))
        except (ValueError, TypeError, OSError):
            rendered = False
        if rendered:
            shutil.rmtree(d)
            (out / f"contact_{d.name}.png").unlink(missing_ok=True)
