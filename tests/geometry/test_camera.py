import math

import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, T_map_cam_from


def test_fov_intrinsics_round_trip():
    K = CameraIntrinsics.from_fov(640, 480, math.radians(70))
    assert K.fx == pytest.approx(640 / (2 * math.tan(math.radians(35))))
    assert K.hfov == pytest.approx(math.radians(70))


def test_optical_axis_points_along_robot_heading():
    T = T_map_cam_from(Pose2D(1.0, 2.0, math.pi / 2), CameraMount(height=1.1))
    forward = T[:3, :3] @ np.array([0, 0, 1.0])
    right = T[:3, :3] @ np.array([1.0, 0, 0])
    np.testing.assert_allclose(forward, [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(right, [1, 0, 0], atol=1e-12)  # facing +y, right is +x
    np.testing.assert_allclose(T[:3, 3], [1, 2, 1.1])


def test_pitch_down_tilts_optical_axis_below_horizon():
    T = CameraMount(pitch=0.3).T_base_cam()
    forward = T[:3, :3] @ np.array([0, 0, 1.0])
    assert forward[2] == pytest.approx(-math.sin(0.3))
    assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)


@pytest.mark.parametrize("bad", [[1], "x", [1, float("nan"), 0], None])
def test_pose_parse_rejects_bad_values(bad):
    with pytest.raises(InputError):
        Pose2D.parse(bad)
