"""ros2-native: an in-process ROS 2 node receives /goal_pose and plays the robot on /amcl_pose."""

import math
import os
import threading
import time

import pytest

rclpy = pytest.importorskip("rclpy", reason="rclpy wheels not installed (pip install 'ambinav[ros2]')")

from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped  # noqa: E402
from nav_msgs.msg import OccupancyGrid as GridMsg  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile  # noqa: E402

from ambinav.geometry.camera import Pose2D  # noqa: E402
from ambinav.mapping.occupancy import OccupancyGrid  # noqa: E402
from ambinav.navigation.base import make_navigator  # noqa: E402
from ambinav.navigation.ros.convert import grid_from_ros, grid_to_ros, quaternion_to_yaw  # noqa: E402
from ambinav.navigation.ros.native import RclpyNode, dict_to_msg  # noqa: E402

DOMAIN = 60 + os.getpid() % 100  # keep this test's traffic away from any other ROS graph


@pytest.fixture
def robot():
    """A fake robot: hears /goal_pose, then publishes /amcl_pose poses that walk to it; latches /map."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    node = RclpyNode("fake_robot", domain_id=DOMAIN)
    goals = []
    pub = node.node.create_publisher(PoseWithCovarianceStamped, "/amcl_pose", 10)
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    map_pub = node.node.create_publisher(GridMsg, "/map", latched)
    grid = OccupancyGrid(__import__("numpy").zeros((4, 6), "int8"), 0.05, (-1.0, -2.0, 0.0))
    map_pub.publish(dict_to_msg(grid_to_ros(grid, stamp=1.0), GridMsg()))
    stop = threading.Event()

    def on_goal(msg):
        goals.append(msg)

    node.node.create_subscription(PoseStamped, "/goal_pose", on_goal, 10)

    def walk():
        x, y, yaw = 0.0, 0.0, 0.0
        while not stop.wait(0.05):
            if goals:
                g = goals[-1].pose
                tx, ty, tyaw = g.position.x, g.position.y, quaternion_to_yaw(
                    {"x": g.orientation.x, "y": g.orientation.y, "z": g.orientation.z, "w": g.orientation.w})
                x, y, yaw = x + 0.25 * (tx - x), y + 0.25 * (ty - y), yaw + 0.25 * (tyaw - yaw)
            m = PoseWithCovarianceStamped()
            m.header.frame_id = "map"
            m.pose.pose.position.x, m.pose.pose.position.y = x, y
            m.pose.pose.orientation.z, m.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            pub.publish(m)

    t = threading.Thread(target=walk, daemon=True)
    t.start()
    yield goals, grid
    stop.set()
    t.join(2)
    node.close()


def test_goal_pose_published_like_rviz_and_arrival_from_amcl(robot):
    goals, grid = robot
    nav = make_navigator("ros2-native", domain_id=DOMAIN, confirm_timeout=10.0, goal_timeout=30.0)
    try:
        seen = []
        r = nav.navigate(Pose2D(1.5, -0.5, 0.8), feedback=seen.append)
        assert r.status == "succeeded", r.reason
        g = goals[0]
        assert g.header.frame_id == "map"
        assert (g.pose.position.x, g.pose.position.y, g.pose.position.z) == (1.5, -0.5, 0.0)
        assert g.pose.orientation.z == pytest.approx(math.sin(0.4))
        assert g.header.stamp.sec > 1_600_000_000  # stamped now, as RViz does
        assert math.hypot(r.pose.x - 1.5, r.pose.y + 0.5) <= 0.25
        deadline = time.monotonic() + 5
        while nav.latest("/map") is None and time.monotonic() < deadline:
            time.sleep(0.05)
        back = grid_from_ros(nav.latest("/map"))
        assert back.shape == grid.shape and back.origin == pytest.approx(grid.origin)
    finally:
        nav.close()


def test_no_subscriber_and_no_amcl_pose_fail_with_a_reason(robot):
    nav = make_navigator("ros2-native", domain_id=DOMAIN, goal_topic="/nobody_listens", discovery_timeout=0.5)
    try:
        r = nav.navigate(Pose2D(1.0, 1.0, 0.0))
    finally:
        nav.close()
    assert r.status == "failed" and r.reason.startswith("nothing subscribes to /nobody_listens after 0 s")
    nav = make_navigator("ros2-native", domain_id=DOMAIN, pose_topic="/nobody_publishes_this", confirm_timeout=1.0)
    try:
        r = nav.navigate(Pose2D(1.0, 1.0, 0.0))
    finally:
        nav.close()
    assert r.status == "failed"
    assert r.reason == ("no /nobody_publishes_this within 1 s after publishing /goal_pose; "
                        "arrival cannot be confirmed.")


def test_sweep_capture_through_rclpy(tmp_path):
    """A fake base turns at the /cmd_vel rate and streams odometry and a synchronised camera pair."""
    import numpy as np
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import CameraInfo, Image

    from ambinav.mapping.sweep import load_sweep
    from ambinav.navigation.capture import capture_sweep
    from ambinav.navigation.ros.native import RclpySweepRobot

    base = RclpyNode("fake_base", domain_id=DOMAIN)
    state = {"yaw": 0.0, "w": 0.0}
    n = base.node
    n.create_subscription(Twist, "/cmd_vel", lambda m: state.update(w=m.angular.z), 10)
    pubs = {"odom": n.create_publisher(Odometry, "/odom", 10), "pose": n.create_publisher(PoseWithCovarianceStamped, "/amcl_pose", 10),
            "rgb": n.create_publisher(Image, "/camera/color/image_raw", 5), "depth": n.create_publisher(Image, "/camera/depth/image_raw", 5),
            "info": n.create_publisher(CameraInfo, "/camera/color/camera_info", 5)}
    stop = threading.Event()

    def run():
        k = 0
        while not stop.wait(0.02):
            state["yaw"] += state["w"] * 0.02
            now = n.get_clock().now().to_msg()
            q = (math.sin(state["yaw"] / 2), math.cos(state["yaw"] / 2))
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id = now, "odom"
            odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = q
            pubs["odom"].publish(odom)
            pose = PoseWithCovarianceStamped()
            pose.header.stamp, pose.header.frame_id = now, "map"
            pose.pose.pose.position.x = 2.0
            pose.pose.pose.orientation.z, pose.pose.pose.orientation.w = q
            pubs["pose"].publish(pose)
            k += 1
            if k % 5:
                continue
            rgb = np.zeros((6, 8, 3), np.uint8)
            rgb[..., 0] = int(round(math.degrees(state["yaw"]))) % 256
            for key, enc, arr in (("rgb", "rgb8", rgb), ("depth", "16UC1", np.full((6, 8), 1500, "<u2"))):
                img = Image()
                img.header.stamp, img.height, img.width, img.encoding = now, 6, 8, enc
                img.step, img.data = arr.shape[1] * arr.itemsize * (3 if arr.ndim == 3 else 1), arr.tobytes()
                pubs[key].publish(img)
            info = CameraInfo()
            info.header.stamp, info.height, info.width = now, 6, 8
            info.k = [5.0, 0.0, 4.0, 0.0, 5.0, 3.0, 0.0, 0.0, 1.0]
            pubs["info"].publish(info)

    t = threading.Thread(target=run, daemon=True)
    t.start()
    robot = RclpySweepRobot(domain_id=DOMAIN)
    try:
        capture_sweep(robot, tmp_path / "p1", omega=3, settle=0.05, max_turn=2.5, grab_timeout=10.0)
    finally:
        robot.close()
        stop.set()
        t.join(2)
        base.close()
    sweep = load_sweep(tmp_path / "p1")
    yaws = np.unwrap([v.pose.yaw for v in sweep.views])
    assert np.diff(yaws) == pytest.approx([2 * math.pi / 3] * 2, abs=0.06)
    assert sweep.views[0].pose.x == 2.0 and sweep.views[1].depth[0, 0] == pytest.approx(1.5)
    for v in sweep.views:
        assert abs(int(v.rgb[0, 0, 0]) - (math.degrees(v.pose.yaw) % 360) % 256) < 6
