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
