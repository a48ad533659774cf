"""Navigator ``ros2-native``: a ROS 2 node through rclpy (``pip install 'ambinav[ros2]'``).

    nav = make_navigator("ros2-native")
    nav.navigate(Pose2D(3.2, 4.6, -1.57))   # publishes /goal_pose, watches /amcl_pose
    nav.latest("/map")                       # the last nav_msgs/OccupancyGrid, as a dict

It publishes the goal on ``/goal_pose`` (geometry_msgs/PoseStamped in ``map``) exactly as
RViz's "Nav2 Goal" tool does; bt_navigator turns that into a NavigateToPose goal. That topic
has no result, so arrival is judged from ``/amcl_pose``: within ``xy_tolerance`` and
``yaw_tolerance`` of the goal. It also keeps the last ``/map`` and camera messages it heard
(for sweep capture: see ``ambinav.navigation.capture``). Messages cross into the core as the
same plain dicts rosbridge uses, through ``ambinav.navigation.ros.convert``.
"""

from __future__ import annotations

import array
import math
import threading
import time

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D, wrap_angle
from ambinav.navigation.base import (
    CANCELLED,
    FAILED,
    SUCCEEDED,
    Feedback,
    NavResult,
    register_navigator,
)
from ambinav.navigation.ros.convert import pose_from_ros, pose_stamped_to_ros, twist_to_ros


def msg_to_dict(msg) -> dict:
    """A rosidl message as nested dicts and lists (uint8[] stays bytes)."""
    out = {}
    for name in msg.get_fields_and_field_types():
        v = getattr(msg, name)
        if hasattr(v, "get_fields_and_field_types"):
            out[name] = msg_to_dict(v)
        elif isinstance(v, bytes | bytearray):
            out[name] = bytes(v)
        elif isinstance(v, array.array) and v.typecode in ("B", "b") and name == "data":
            out[name] = v.tobytes() if v.typecode == "B" else v.tolist()
        elif isinstance(v, list | tuple | array.array) or type(v).__name__ == "ndarray":
            out[name] = [msg_to_dict(x) if hasattr(x, "get_fields_and_field_types") else x for x in v]
        else:
            out[name] = v
    return out


def dict_to_msg(d: dict, msg):
    """Fill a rosidl message instance from a dict (unknown keys are an InputError)."""
    fields = msg.get_fields_and_field_types()
    for k, v in d.items():
        if k not in fields:
            raise InputError(f"{type(msg).__name__} has no field {k!r}.")
        cur = getattr(msg, k)
        if hasattr(cur, "get_fields_and_field_types"):
            dict_to_msg(v, cur)
        elif isinstance(cur, float):
            setattr(msg, k, float(v))
        elif isinstance(cur, int) and not isinstance(cur, bool):
            setattr(msg, k, int(v))
        else:
            setattr(msg, k, v)
    return msg


class RclpyNode:
    """One rclpy context, node and executor thread, with the last message of each subscription."""

    def __init__(self, name: str = "ambinav", *, domain_id: int | None = None):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        self.context = rclpy.Context()
        kwargs = {} if domain_id is None else {"domain_id": domain_id}
        rclpy.init(context=self.context, **kwargs)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._latest: dict[str, tuple[float, dict]] = {}
        self._lock = threading.Lock()
        self._heard = threading.Condition(self._lock)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # the context was shut down under us
                break

    def subscribe(self, topic: str, msg_type, qos=10) -> None:
        def cb(msg, topic=topic):
            d = msg_to_dict(msg)
            with self._heard:
                self._latest[topic] = (time.monotonic(), d)
                self._heard.notify_all()
        self.node.create_subscription(msg_type, topic, cb, qos)

    def latest(self, topic: str) -> dict | None:
        with self._lock:
            got = self._latest.get(topic)
        return None if got is None else got[1]

    def wait_for(self, topic: str, timeout: float, newer_than: float = -math.inf) -> dict | None:
        end = time.monotonic() + timeout
        with self._heard:
            while True:
                got = self._latest.get(topic)
                if got is not None and got[0] > newer_than:
                    return got[1]
                left = end - time.monotonic()
                if left <= 0:
                    return None
                self._heard.wait(left)

    def close(self) -> None:
        if self.context.ok():
            self.executor.shutdown(timeout_sec=1.0)
            self.node.destroy_node()
            self.context.try_shutdown()
        self._thread.join(2.0)


class RclpyNavigator:
    """``/goal_pose`` out, ``/amcl_pose`` in; ``/map`` and camera topics kept for the caller."""

    name = "ros2-native"

    def __init__(self, node: RclpyNode | None = None, *, goal_topic: str = "/goal_pose",
                 pose_topic: str = "/amcl_pose", frame: str = "map", xy_tolerance: float = 0.25,
                 yaw_tolerance: float = 0.35, confirm_timeout: float = 10.0, goal_timeout: float = 600.0,
                 discovery_timeout: float = 10.0, camera_topics: tuple[str, ...] = (),
                 domain_id: int | None = None):
        from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist
        from nav_msgs.msg import OccupancyGrid
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from sensor_msgs.msg import CompressedImage, Image

        self.ros = node or RclpyNode(domain_id=domain_id)
        self.frame, self.goal_topic, self.pose_topic = frame, goal_topic, pose_topic
        self.xy_tolerance, self.yaw_tolerance = xy_tolerance, yaw_tolerance
        self.confirm_timeout, self.goal_timeout = confirm_timeout, goal_timeout
        self.discovery_timeout = discovery_timeout
        self._PoseStamped, self._Twist = PoseStamped, Twist
        self._goal_pub = self.ros.node.create_publisher(PoseStamped, goal_topic, 10)
        self._cmd_pub = self.ros.node.create_publisher(Twist, "/cmd_vel", 10)
        self.ros.subscribe(pose_topic, PoseWithCovarianceStamped)
        self.ros.subscribe("/map", OccupancyGrid, QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        for t in camera_topics:
            self.ros.subscribe(t, CompressedImage if t.endswith("compressed") else Image)

    def latest(self, topic: str) -> dict | None:
        return self.ros.latest(topic)

    def current_pose(self) -> Pose2D | None:
        msg = self.ros.latest(self.pose_topic)
        return None if msg is None else pose_from_ros(msg)

    def publish_goal(self, goal: Pose2D) -> None:
        d = pose_stamped_to_ros(goal, self.frame, stamp=time.time(), ros=2)
        self._goal_pub.publish(dict_to_msg(d, self._PoseStamped()))

    def publish_twist(self, v: float, w: float) -> None:
        self._cmd_pub.publish(dict_to_msg(twist_to_ros(v, w), self._Twist()))

    def close(self) -> None:
        self.ros.close()

    def navigate(self, goal: Pose2D, *, cancel: threading.Event | None = None,
                 feedback: Feedback | None = None) -> NavResult:
        t0 = time.monotonic()
        # a message published before discovery matched a subscriber is lost: wait for Nav2
        while self._goal_pub.get_subscription_count() == 0:
            if time.monotonic() - t0 > self.discovery_timeout:
                return NavResult(FAILED, f"nothing subscribes to {self.goal_topic} after "
                                 f"{self.discovery_timeout:.0f} s (is Nav2's bt_navigator running?); "
                                 "the goal was not sent.", self.current_pose())
            if cancel is not None and cancel.is_set():
                return NavResult(CANCELLED, "cancelled before the goal was sent.", self.current_pose())
            time.sleep(0.02)
        self.publish_goal(goal)
        t0 = time.monotonic()
        heard = False
        last_fb = 0.0
        while True:
            time.sleep(0.02)
            now = time.monotonic()
            pose = self.current_pose()
            msg_t = self.ros._latest.get(self.pose_topic, (-math.inf,))[0]
            if msg_t > t0:
                heard = True
            if cancel is not None and cancel.is_set():
                if pose is not None:
                    self.publish_goal(pose)  # /goal_pose has no cancel: a goal where it stands stops it
                return NavResult(CANCELLED, "cancelled; a goal at the robot's current pose was sent to stop it.",
                                 pose, duration=round(now - t0, 3))
            if not heard and now - t0 > self.confirm_timeout:
                return NavResult(FAILED, f"no {self.pose_topic} within {self.confirm_timeout:.0f} s after "
                                 f"publishing {self.goal_topic}; arrival cannot be confirmed.", pose,
                                 duration=round(now - t0, 3))
            if pose is not None and heard:
                d = math.hypot(goal.x - pose.x, goal.y - pose.y)
                dyaw = abs(float(wrap_angle(goal.yaw - pose.yaw)))
                if feedback is not None and now - last_fb > 0.5:
                    last_fb = now
                    feedback({"pose": pose.as_list(), "distance_remaining": d})
                if d <= self.xy_tolerance and dyaw <= self.yaw_tolerance:
                    return NavResult(SUCCEEDED, f"arrived {d:.2f} m and {math.degrees(dyaw):.0f} deg from the goal "
                                     f"(by {self.pose_topic}).", pose, duration=round(now - t0, 3))
            if now - t0 > self.goal_timeout:
                return NavResult(FAILED, f"the robot did not arrive within {self.goal_timeout:.0f} s.", pose,
                                 duration=round(now - t0, 3))


class RclpySweepRobot:
    """A SweepRobot through rclpy (see ``ambinav.navigation.capture``): camera, odometry and
    pose topics in, ``/cmd_vel`` out."""

    def __init__(self, node: RclpyNode | None = None, *, rgb_topic: str = "/camera/color/image_raw",
                 depth_topic: str = "/camera/depth/image_raw", info_topic: str = "/camera/color/camera_info",
                 odom_topic: str = "/odom", pose_topic: str = "/amcl_pose", cmd_vel: str = "/cmd_vel",
                 max_skew: float = 0.05, domain_id: int | None = None):
        from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import CameraInfo, CompressedImage, Image

        from ambinav.navigation.capture import FrameBuffer, image_type

        self.ros = node or RclpyNode("ambinav_sweep", domain_id=domain_id)
        self.buffer = FrameBuffer({"rgb": rgb_topic, "depth": depth_topic, "info": info_topic,
                                   "pose": pose_topic}, max_skew)
        n = self.ros.node
        for topic, kind in ((rgb_topic, "rgb"), (depth_topic, "depth")):
            cls = CompressedImage if image_type(topic).endswith("CompressedImage") else Image
            n.create_subscription(cls, topic, lambda m, k=kind: self.buffer.on(k)(msg_to_dict(m)), 5)
        for topic, cls, kind in ((info_topic, CameraInfo, "info"), (odom_topic, Odometry, "odom"),
                                 (pose_topic, PoseWithCovarianceStamped, "pose")):
            n.create_subscription(cls, topic, lambda m, k=kind: self.buffer.on(k)(msg_to_dict(m)), 10)
        self._Twist = Twist
        self._cmd = n.create_publisher(Twist, cmd_vel, 10)

    def current_pose(self) -> Pose2D | None:
        return self.buffer.current_pose()

    def heading(self) -> float | None:
        return self.buffer.heading()

    def grab(self, timeout: float):
        return self.buffer.grab(timeout)

    def turn(self, w: float) -> None:
        self._cmd.publish(dict_to_msg(twist_to_ros(0.0, w), self._Twist()))

    def close(self) -> None:
        self.turn(0.0)
        self.ros.close()


@register_navigator("ros2-native")
def _make_native(**kwargs) -> RclpyNavigator:
    try:
        import rclpy  # noqa: F401
    except ImportError:
        raise InputError("navigator 'ros2-native' needs rclpy: pip install 'ambinav[ros2]'.") from None
    return RclpyNavigator(**kwargs)
