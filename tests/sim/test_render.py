"""Real renders of a small room: depth against geometry, instance masks against the scene."""

from __future__ import annotations

import json
import math

import cv2
import mujoco
import numpy as np
import pytest

from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, T_map_cam_from
from ambinav.mapping.sweep import load_sweep, view_yaws
from ambinav.sim.noise import DepthNoise, RGBNoise, add_depth_noise, add_rgb_noise
from ambinav.sim.render import DEFAULT_HFOV, Simulator
from ambinav.sim.scene import SceneSpec, object_box

K_SMALL = CameraIntrinsics.from_fov(160, 120, DEFAULT_HFOV)


@pytest.fixture(scope="session")
def sim(room):
    with Simulator(room, K_SMALL) as s:
        yield s


def _rays_map(K: CameraIntrinsics, T: np.ndarray) -> np.ndarray:
    """(H, W, 3) map-frame directions of pixel-centre rays scaled so their optical z is 1."""
    u, v = np.meshgrid(np.arange(K.width) + 0.5, np.arange(K.height) + 0.5)
    d_cam = np.stack([(u - K.cx) / K.fx, (v - K.cy) / K.fy, np.ones_like(u)], axis=-1)
    return d_cam @ T[:3, :3].T


def _backproject(depth: np.ndarray, K: CameraIntrinsics, T: np.ndarray) -> np.ndarray:
    """(H, W, 3) map-frame points of a z-depth image."""
    return _rays_map(K, T) * depth[..., None] + T[:3, 3]


K_ODD = CameraIntrinsics(160, 120, 150.0, 130.0, 90.0, 50.0)  # non-square pixels, off-centre


@pytest.mark.parametrize("yaw, pitch, K", [(0.0, 0.15, K_SMALL), (0.5, 0.0, K_SMALL), (-0.3, 0.3, K_SMALL),
                                           (0.3, 0.1, K_ODD)])
def test_wall_depth_equals_analytic_distance(yaw, pitch, K):
    empty = SceneSpec.model_validate({"room": {"polygon": [[0, 0], [6, 0], [6, 4], [0, 4]], "height": 2.8},
                                      "snapshot_points": [{"id": "p", "pose": [2, 2, 0]}]})
    mount = CameraMount(height=1.1, pitch=pitch)
    with Simulator(empty, K, mount) as s:
        pose = Pose2D(2.0, 2.0, yaw)
        _, depth, inst = s.view(pose)
    T = T_map_cam_from(pose, mount)
    ray = _rays_map(K, T)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (6.0 - T[0, 3]) / ray[..., 0]  # z-depth where each ray meets the wall x = 6
    hit = T[:3, 3] + ray * t[..., None]
    on_wall = (t > 0) & (hit[..., 1] > 0.3) & (hit[..., 1] < 3.7) & (hit[..., 2] > 0.15) & (hit[..., 2] < 2.6)
    assert on_wall.sum() > 0.2 * on_wall.size
    assert np.abs(depth[on_wall] - t[on_wall]).max() < 1e-3
    assert not inst.any()  # an empty room has no instances


def test_backprojected_instance_pixels_fall_inside_their_box(rendered, room):
    out, paths = rendered
    seen = 0
    for path in paths:
        sweep = load_sweep(path)
        for view in sweep.views:
            P = _backproject(view.depth, view.intrinsics, view.T_map_cam)
            for value, oid in sweep.instance_ids.items():
                m = view.instances == value
                if not m.any():
                    continue
                seen += 1
                c, size, yaw = object_box(room, oid)
                q = P[m] - c
                cy, sy = math.cos(-yaw), math.sin(-yaw)
                local = np.stack([cy * q[:, 0] - sy * q[:, 1], sy * q[:, 0] + cy * q[:, 1], q[:, 2]], axis=1)
                excess = (np.abs(local) - size / 2).max()
                assert excess < 0.01, f"{oid} in {path.name} view {view.index}: {excess:.3f} m outside its box"
    assert seen >= 20


def test_every_unoccluded_object_in_view_has_a_mask(sim, room):
    """An object whose box centre is in the image and not hidden behind anything else must
    show in the instance mask of that view."""
    m, d = sim.world.model, sim.world.data
    K = sim.intrinsics
    checked = 0
    for point in room.snapshot_points:
        for yaw in view_yaws(point.pose[2]):
            pose = Pose2D(point.pose[0], point.pose[1], yaw)
            _, _, inst = sim.view(pose)
            T = T_map_cam_from(pose, sim.mount)
            eye = T[:3, 3]
            for value, oid in sim.world.instance_ids.items():
                c = object_box(room, oid)[0]
                p_cam = np.linalg.inv(T) @ np.append(c, 1.0)
                if p_cam[2] <= 0.1:
                    continue
                u, v = K.fx * p_cam[0] / p_cam[2] + K.cx, K.fy * p_cam[1] / p_cam[2] + K.cy
                if not (2 <= u < K.width - 2 and 2 <= v < K.height - 2):
                    continue
                body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"obj{value}")
                ray = c - eye
                dist = np.linalg.norm(ray)
                gid = np.zeros(1, np.int32)
                hit = mujoco.mj_ray(m, d, eye, ray / dist, None, 1, body, gid)
                if 0 <= hit < dist:
                    continue  # something stands in front of its centre
                checked += 1
                assert (inst == value).any(), f"{oid} is in view of {point.id} at yaw {yaw:.2f} but has no mask"
    assert checked >= 15


def test_instances_json_holds_the_scene_ids(rendered, room):
    out, paths = rendered
    ids = {o.id for o in room.objects}
    for path in paths:
        table = {int(k): v for k, v in json.loads((path / "instances.json").read_text()).items()}
        assert set(table.values()) == ids
        sweep = load_sweep(path)
        values = set(np.unique(np.concatenate([v.instances.ravel() for v in sweep.views]))) - {0}
        assert values <= set(table)
        assert len(values) >= 5


def test_sweep_directories_follow_the_contract(rendered, room):
    out, paths = rendered
    assert [p.name for p in paths] == ["p1", "p2"]
    for path, point in zip(paths, room.snapshot_points, strict=True):
        sweep = load_sweep(path)
        assert not sweep.warnings
        assert len(sweep.views) == 8
        assert sweep.pose.as_list() == pytest.approx(list(point.pose))
        assert [v.pose.yaw for v in sweep.views] == pytest.approx(view_yaws(point.pose[2]))
        v0 = sweep.views[0]
        assert v0.rgb.shape == (120, 160, 3) and v0.rgb.dtype == np.uint8
        assert v0.depth.dtype == np.float32 and v0.instances.dtype == np.uint16
        assert math.degrees(v0.intrinsics.hfov) == pytest.approx(70.0)
        assert v0.mount.height == pytest.approx(1.1)
        assert (out / f"contact_{point.id}.png").is_file()
    assert (out / "contact.png").is_file() and (out / "scene.json").is_file()


def test_rgb_shows_the_colours_of_the_scene(sim, room):
    """The red chair's pixels are red: colours in the spec reach the image."""
    pose = Pose2D(3.5, 1.2, 1.5708)
    rgb, _, inst = sim.view(pose)
    value = next(k for k, v in sim.world.instance_ids.items() if v == "chair-1")
    px = rgb[inst == value].astype(float)
    assert len(px) > 50
    r, g, b = np.median(px, axis=0)
    assert r > 1.5 * g and r > 1.5 * b


def test_depth_noise_grows_with_distance_and_drops_edges(sim):
    _, clean, _ = sim.view(Pose2D(3.5, 1.2, 1.5708))
    rng = np.random.default_rng(0)
    noisy = add_depth_noise(clean, rng)
    valid = noisy > 0
    err = np.abs(noisy - clean)[valid]
    z = clean[valid]
    model = DepthNoise()
    assert err.max() < 6 * (model.sigma0 + model.sigma2 * (z.max() - 0.4) ** 2)
    near, far = z < np.percentile(z, 30), z > np.percentile(z, 70)
    assert err[far].std() > err[near].std()
    jump = np.zeros_like(clean, bool)
    jump[:, 1:] = np.abs(np.diff(clean, axis=1)) > 0.3
    assert (noisy[jump] == 0).mean() > 0.4  # most edge pixels give no reading
    k = np.ones((5, 5), np.uint8)
    smooth = (cv2.dilate(clean, k) - cv2.erode(clean, k)) < 0.02 * clean
    assert (noisy[smooth] == 0).mean() < 0.01  # away from edges only speckle is missing
    far_model = DepthNoise(max_range=2.0)
    assert (add_depth_noise(clean, rng, far_model)[clean > 2.0] == 0).all()


def test_noise_is_switchable(tmp_path, room):
    from ambinav.sim.render import render_scene

    small = room.model_copy(deep=True)
    small.snapshot_points = small.snapshot_points[:1]
    render_scene(small, tmp_path / "off", noise=False, omega=1, width=64, height=48)
    render_scene(small, tmp_path / "on", noise=True, omega=1, width=64, height=48)
    render_scene(small, tmp_path / "on2", noise=True, omega=1, width=64, height=48)
    off = np.load(tmp_path / "off/p1/depth_0.npy")
    on = np.load(tmp_path / "on/p1/depth_0.npy")
    assert not np.array_equal(off, on)
    assert np.array_equal(on, np.load(tmp_path / "on2/p1/depth_0.npy"))  # seeded: same scene, same bytes
    rgb_off, rgb_on = (cv2.imread(str(tmp_path / d / "p1/rgb_0.png")) for d in ("off", "on"))
    assert 0.5 < np.abs(rgb_on.astype(int) - rgb_off).mean() < 3.0  # mild grain
    assert np.array_equal(rgb_on, cv2.imread(str(tmp_path / "on2/p1/rgb_0.png")))


def test_rgb_noise_grows_with_the_signal_and_keeps_saturation():
    levels = np.array([0, 20, 128, 230, 255], np.uint8)
    flat = np.broadcast_to(levels[:, None, None], (5, 4000, 3)).copy()  # five flat patches
    noisy = add_rgb_noise(flat, np.random.default_rng(0)).astype(np.float64)
    m = RGBNoise()
    sd = noisy[1:4].reshape(3, -1).std(axis=1)
    assert sd == pytest.approx(np.sqrt(m.shot * levels[1:4] + m.read), rel=0.05)
    assert np.abs(noisy[1:4].reshape(3, -1).mean(axis=1) - levels[1:4]).max() < 0.1  # unbiased
    assert (noisy[4] == 255).all() and noisy[0].min() == 0 and noisy[0].max() <= 5
    again = add_rgb_noise(flat, np.random.default_rng(0))
    assert np.array_equal(again, noisy.astype(np.uint8))
