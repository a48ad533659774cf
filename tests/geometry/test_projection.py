import math

import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D
from ambinav.geometry.projection import Cameras, backproject, project_points


class _View:  # the three fields Cameras.from_views reads, as a sweep View has them
    def __init__(self, K, pose, mount):
        from ambinav.geometry.camera import T_map_cam_from

        self.intrinsics, self.pose, self.mount = K, pose, mount
        self.T_map_cam = T_map_cam_from(pose, mount)


K = CameraIntrinsics.from_fov(64, 48, math.radians(70))


def _cams(*views):
    return Cameras.from_views([_View(K, p, m) for p, m in views])


def test_empty_input_gives_no_points():
    cams = _cams((Pose2D(0, 0, 0), CameraMount()))
    assert backproject([], [], [], [], cams).shape == (0, 3)


def test_unknown_model_is_one_clear_error():
    cams = _cams((Pose2D(0, 0, 0), CameraMount()))
    with pytest.raises(InputError, match="projection"):
        backproject([1], [1], [1.0], [0], cams, model="fisheye")


@pytest.mark.parametrize("mount", [CameraMount(), CameraMount(x=0.1, y=-0.05, height=1.3, pitch=0.25)])
def test_pinhole_inverts_projection(mount):
    cams = _cams((Pose2D(1.0, 2.0, 0.7), mount))
    rng = np.random.default_rng(0)
    u, v = rng.integers(0, 64, 200), rng.integers(0, 48, 200)
    z = rng.uniform(0.5, 6.0, 200).astype(np.float32)
    pts = backproject(u, v, z, np.zeros(200, int), cams)
    uv, zz = project_points(pts, cams, 0)
    np.testing.assert_allclose(uv, np.c_[u, v] + 0.5, atol=2e-3)
    np.testing.assert_allclose(zz, z, rtol=1e-5)


def test_views_in_any_order_match_view_by_view():
    cams = _cams((Pose2D(0, 0, 0), CameraMount()), (Pose2D(1, 1, 2.0), CameraMount(pitch=0.1)),
                 (Pose2D(-1, 3, -1.0), CameraMount()))
    rng = np.random.default_rng(1)
    n = 300
    u, v, z = rng.integers(0, 64, n), rng.integers(0, 48, n), rng.uniform(1, 5, n)
    view = rng.integers(0, 3, n)
    for model in ("pinhole", "paper"):
        allp = backproject(u, v, z, view, cams, model)
        for i in range(3):
            m = view == i
            np.testing.assert_allclose(allp[m], backproject(u[m], v[m], z[m], view[m], cams, model), atol=1e-5)


def test_paper_eq1_as_written():
    """Θ linear in the column, Φ in the row, D_h = d cos Φ, P_cur + D_h (cos, sin)(Θ + A_cur)."""
    pose = Pose2D(2.0, 1.0, 0.5)
    cams = _cams((pose, CameraMount(x=0.3, height=1.2, pitch=0.2)))  # Eq. 1 ignores offset and pitch
    u, v, d = np.array([5, 32, 60]), np.array([40, 24, 3]), np.array([2.0, 3.0, 4.0])
    pts = backproject(u, v, d, np.zeros(3, int), cams, "paper")
    theta = K.hfov / 64 * (32 - (u + 0.5))  # counter-clockwise positive: right of centre is clockwise
    phi = K.vfov / 48 * ((v + 0.5) - 24)
    dh = d * np.cos(phi)
    np.testing.assert_allclose(pts[:, 0], 2.0 + dh * np.cos(theta + 0.5), atol=1e-5)
    np.testing.assert_allclose(pts[:, 1], 1.0 + dh * np.sin(theta + 0.5), atol=1e-5)
    np.testing.assert_allclose(pts[:, 2], 1.2 - d * np.sin(phi), atol=1e-5)


def test_paper_and_pinhole_agree_on_the_optical_axis_and_differ_at_the_edge():
    # With an odd width the centre of column 32 lies on the optical axis.
    Kodd = CameraIntrinsics.from_fov(65, 49, math.radians(70))
    cams = Cameras.from_views([_View(Kodd, Pose2D(0, 0, 0), CameraMount(height=1.0))])
    c = backproject([32, 0], [24, 24], [3.0, 3.0], [0, 0], cams, "pinhole")
    p = backproject([32, 0], [24, 24], [3.0, 3.0], [0, 0], cams, "paper")
    np.testing.assert_allclose(c[0], [3.0, 0.0, 1.0], atol=1e-5)
    np.testing.assert_allclose(p[0], c[0], atol=1e-5)
    # At the left edge the pinhole point is ~3 m ahead and ~2 m left; Eq. 1 takes z-depth as range.
    assert c[1, 0] == pytest.approx(3.0, abs=1e-5) and c[1, 1] > 1.9
    assert np.linalg.norm(p[1, :2]) == pytest.approx(3.0, abs=1e-4)
    assert np.linalg.norm(p[1, :2] - c[1, :2]) > 0.5
