"""Pure ROS message conversions, on their own."""

import base64
import math

import cv2
import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.occupancy import OccupancyGrid
from ambinav.navigation.ros.convert import (
    grid_from_ros,
    grid_to_ros,
    header_to_ros,
    image_from_ros,
    image_to_ros,
    intrinsics_from_ros,
    move_base_goal,
    nav2_error,
    nav2_goal,
    path_to_ros,
    pose_from_ros,
    pose_stamped_to_ros,
    quaternion_to_yaw,
    stamp_to_ros,
    yaw_to_quaternion,
)


def test_headers_differ_between_ros1_and_ros2():
    assert header_to_ros("map", 12.25) == {"stamp": {"sec": 12, "nanosec": 250_000_000}, "frame_id": "map"}
    assert header_to_ros("map", 12.25, ros=1, seq=3) == {"seq": 3, "stamp": {"secs": 12, "nsecs": 250_000_000},
                                                          "frame_id": "map"}
    assert stamp_to_ros(1.9999999999) == {"sec": 2, "nanosec": 0}


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.5, math.pi - 1e-9])
def test_yaw_quaternion_round_trip(yaw):
    q = yaw_to_quaternion(yaw)
    assert math.isclose(sum(v * v for v in q.values()), 1.0)
    assert math.remainder(quaternion_to_yaw(q) - yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)


def test_pose_round_trip_through_every_wrapper():
    p = Pose2D(1.5, -2.0, 1.2)
    ps = pose_stamped_to_ros(p, stamp=3.0)
    for msg in (ps, ps["pose"], {"pose": {"pose": ps["pose"], "covariance": [0] * 36}},
                {"header": {}, "child_frame_id": "base_link", "pose": {"pose": ps["pose"]}}):
        q = pose_from_ros(msg)
        assert (q.x, q.y) == (1.5, -2.0) and q.yaw == pytest.approx(1.2)
    with pytest.raises(InputError, match="not a pose message"):
        pose_from_ros({"header": {}})


def test_goals():
    g2 = nav2_goal(Pose2D(1, 2, 0), stamp=5.0)
    assert g2["behavior_tree"] == "" and g2["pose"]["header"]["stamp"] == {"sec": 5, "nanosec": 0}
    g1 = move_base_goal(Pose2D(1, 2, 0), stamp=5.0)
    assert g1["target_pose"]["header"] == {"seq": 0, "stamp": {"secs": 5, "nsecs": 0}, "frame_id": "map"}
    assert nav2_error({"error_code": 0}) is None
    assert nav2_error({"error_code": 9002, "error_msg": "no map->odom"}) == "error 9002 (TF_ERROR): no map->odom"


def test_path_faces_along_its_segments():
    msg = path_to_ros(np.array([[0, 0], [1, 0], [1, 1]]), stamp=0.0)
    yaws = [quaternion_to_yaw(p["pose"]["orientation"]) for p in msg["poses"]]
    assert yaws == pytest.approx([0.0, math.pi / 2, math.pi / 2])
    assert msg["header"]["frame_id"] == "map" and len(msg["poses"]) == 3


def test_grid_round_trip_keeps_row_order_and_origin():
    data = np.full((3, 4), 0, np.int8)
    data[0, 0], data[2, 3] = 100, -1  # row 0 is the bottom row, at the origin
    g = OccupancyGrid(data, 0.05, (-1.0, 2.0, 0.0))
    msg = grid_to_ros(g, stamp=1.0)
    assert msg["info"]["width"] == 4 and msg["info"]["height"] == 3
    assert msg["data"][0] == 100 and msg["data"][-1] == -1
    back = grid_from_ros(msg)
    assert np.array_equal(back.data, data) and back.origin == pytest.approx((-1.0, 2.0, 0.0))
    msg["data"] = msg["data"][:-1]
    with pytest.raises(InputError, match="carries 11 values"):
        grid_from_ros(msg)


def test_images_raw_compressed_and_depth():
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, (6, 5, 3), dtype=np.uint8)
    assert np.array_equal(image_from_ros(image_to_ros(rgb)), rgb)
    bgr_msg = {"height": 6, "width": 5, "encoding": "bgr8", "step": 16,  # padded rows
               "data": base64.b64encode(np.pad(rgb[..., ::-1].reshape(6, 15), ((0, 0), (0, 1))).tobytes()).decode()}
    assert np.array_equal(image_from_ros(bgr_msg), rgb)
    depth_mm = np.array([[0, 1500], [2000, 65535]], np.uint16)
    d = image_from_ros({"height": 2, "width": 2, "encoding": "16UC1", "data": list(depth_mm.tobytes())})
    assert d.dtype == np.float32 and d[0, 1] == pytest.approx(1.5) and d[0, 0] == 0
    f32 = np.array([[1.25, np.nan]], np.float32)
    out = image_from_ros(image_to_ros(f32))
    assert out[0, 0] == 1.25 and np.isnan(out[0, 1])
    ok, png = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    comp = {"format": "png", "data": base64.b64encode(png.tobytes()).decode()}
    assert np.array_equal(image_from_ros(comp), rgb)
    ok, dpng = cv2.imencode(".png", depth_mm)
    cd = {"format": "16UC1; compressedDepth png", "data": base64.b64encode(b"\0" * 12 + dpng.tobytes()).decode()}
    assert image_from_ros(cd)[1, 0] == pytest.approx(2.0)
    with pytest.raises(InputError, match="unsupported image encoding 'yuv422'"):
        image_from_ros({"height": 1, "width": 1, "encoding": "yuv422", "data": ""})
    with pytest.raises(InputError, match="holds 2 bytes, expected 6"):
        image_from_ros({"height": 1, "width": 2, "encoding": "rgb8", "data": [1, 2]})


def test_camera_info():
    k = intrinsics_from_ros({"width": 640, "height": 480, "k": [500, 0, 320, 0, 510, 240, 0, 0, 1]})
    assert (k.fx, k.fy, k.cx, k.cy) == (500, 510, 320, 240)
    assert intrinsics_from_ros({"width": 640, "height": 480, "K": [1, 0, 2, 0, 3, 4, 0, 0, 1]}).fy == 3
    with pytest.raises(InputError, match="CameraInfo"):
        intrinsics_from_ros({"width": 640})
