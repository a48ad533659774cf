"""Sweep capture on a real robot: turn in place in ω steps, grab synchronised RGB + depth and
the pose at each step, write the sweep directory (DESIGN.md) that Level-1 reads.

    robot = RosbridgeSweepRobot(host="robot.local", rgb_topic="/camera/color/image_raw",
                                depth_topic="/camera/aligned_depth_to_color/image_raw",
                                info_topic="/camera/color/camera_info")
    capture_sweep(robot, "out/sweeps/p1", sweep_id="p1", omega=8)
    ambinav map out/sweeps/p1 --detector yolo:yolov8n.pt --segmenter depth --out out/map

The turn uses ``cmd_vel`` closed on the odometry heading (works with any base, no Nav2
needed), or Nav2's ``/spin`` behaviour (``RosbridgeSweepRobot(turn="spin")``). Each view records the map pose the robot had when its images were taken, so the
drift of a real in-place turn does not smear the map. After that the sweep goes the same
code path as the simulator's (``load_sweep`` -> ``build_object_map``).
"""

from __future__ import annotations

import math
import threading
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, wrap_angle
from ambinav.mapping.sweep import Sweep, View, save_sweep


@dataclass
class Frame:
    """One synchronised capture: rgb (H, W, 3) uint8, depth (H, W) float32 metres (0/NaN = none),
    the robot's map pose, the intrinsics of the (depth-aligned) colour camera, and the stamp."""

    rgb: np.ndarray
    depth: np.ndarray
    pose: Pose2D
    intrinsics: CameraIntrinsics
    stamp: float


class SweepRobot(Protocol):
    def current_pose(self) -> Pose2D | None:
        """The robot's pose in the map frame."""

    def heading(self) -> float | None:
        """The odometry yaw (rad); only its changes matter."""

    def turn(self, w: float) -> None:
        """Command an in-place turn at ``w`` rad/s (0 stops)."""

    def grab(self, timeout: float) -> Frame:
        """A synchronised RGB + depth pair that arrived after this call started."""


def rotate_by(robot: SweepRobot, angle: float, *, max_turn: float = 0.6, min_turn: float = 0.08,
              tolerance: float = 0.02, timeout: float = 30.0, period: float = 0.02) -> float:
    """Turn in place by ``angle`` rad (counter-clockwise positive) on odometry; returns the angle
    turned. InputError when the heading does not follow within ``timeout``."""
    last = _wait(robot.heading, 2.0)
    if last is None:
        raise InputError("no odometry heading: cannot turn the robot for the sweep.")
    turned = 0.0
    t0 = time.monotonic()
    try:
        while True:
            h = robot.heading()
            turned += float(wrap_angle(h - last))  # unwrap across +-pi
            last = h
            err = angle - turned
            if abs(err) <= tolerance:
                return turned
            if time.monotonic() - t0 > timeout:
                raise InputError(f"the robot did not turn by {math.degrees(angle):.0f} deg within {timeout:.0f} s "
                                 f"(odometry shows {math.degrees(turned):.0f} deg).")
            w = float(np.clip(3.0 * err, -max_turn, max_turn))
            robot.turn(math.copysign(max(abs(w), min_turn), w))
            time.sleep(period)
    finally:
        robot.turn(0.0)


def capture_sweep(robot: SweepRobot, out_dir: str | Path, *, sweep_id: str = "p1", omega: int = 8,
                  mount: CameraMount | None = None, settle: float = 0.3, grab_timeout: float = 5.0,
                  turn_timeout: float = 30.0, max_turn: float = 0.6) -> Sweep:
    """Record ω views 2π/ω apart, counter-clockwise from the current heading; write and return
    the sweep. The sweep's pose is the robot's pose before the first view."""
    if omega < 1:
        raise InputError(f"omega must be at least 1, got {omega}.")
    start = _wait(robot.current_pose, grab_timeout)  # a fresh connection hears its first pose soon
    if start is None:
        raise InputError("no robot pose in the map frame: cannot record where the sweep was taken.")
    mount = mount or CameraMount()
    views = []
    for i in range(omega):
        if i > 0:
            if getattr(robot, "rotate", None) is not None:  # the robot turns itself (Nav2's spin)
                robot.rotate(2.0 * math.pi / omega, turn_timeout)
            else:
                rotate_by(robot, 2.0 * math.pi / omega, timeout=turn_timeout, max_turn=max_turn)
            time.sleep(settle)  # let the image settle: no motion blur, depth and pose in step
        f = robot.grab(grab_timeout)
        if f.rgb.shape[:2] != f.depth.shape:
            raise InputError(f"view {i}: RGB {f.rgb.shape[1]}x{f.rgb.shape[0]} and depth "
                             f"{f.depth.shape[1]}x{f.depth.shape[0]} differ; use a depth image aligned to colour.")
        views.append(View(i, f.rgb, f.depth.astype(np.float32), f.intrinsics, f.pose, mount))
    sweep = Sweep(sweep_id, start, views, extra={"source": "robot", "omega": omega})
    sweep.path = save_sweep(sweep, out_dir)
    return sweep


class FrameBuffer:
    """The last camera, odometry and pose messages (rosbridge-style dicts) of a robot, and the
    synchronised grab over them; fed by the rosbridge or rclpy subscriptions."""

    def __init__(self, topics: dict[str, str], max_skew: float = 0.05):
        self.topics, self.max_skew = topics, max_skew
        self._lock = threading.Condition()
        self._rgb: deque = deque(maxlen=10)
        self._depth: deque = deque(maxlen=10)
        self.info = self.odom = self.pose = None

    def on(self, kind: str):
        """A subscription callback for ``rgb``, ``depth``, ``info``, ``odom`` or ``pose`` messages."""
        def cb(msg):
            with self._lock:
                if kind in ("rgb", "depth"):
                    (self._rgb if kind == "rgb" else self._depth).append((time.monotonic(), msg))
                else:
                    setattr(self, kind, msg)
                self._lock.notify_all()
        return cb

    def current_pose(self) -> Pose2D | None:
        from ambinav.navigation.ros.convert import pose_from_ros

        msg = self.pose or self.odom
        return None if msg is None else pose_from_ros(msg)

    def heading(self) -> float | None:
        from ambinav.navigation.ros.convert import pose_from_ros

        return None if self.odom is None else pose_from_ros(self.odom).yaw

    def grab(self, timeout: float) -> Frame:
        from ambinav.navigation.ros.convert import (
            image_from_ros,
            intrinsics_from_ros,
            stamp_from_ros,
        )

        t0 = time.monotonic()
        with self._lock:
            while True:
                pair = _closest_pair([m for m in self._rgb if m[0] >= t0], [m for m in self._depth if m[0] >= t0],
                                     self.max_skew)
                if pair is not None and self.info is not None:
                    break
                left = t0 + timeout - time.monotonic()
                if left <= 0:
                    missing = [k for k, q in (("rgb", self._rgb), ("depth", self._depth)) if not q]
                    what = (f"nothing on {', '.join(self.topics[k] for k in missing)}" if missing
                            else f"nothing on {self.topics['info']}" if self.info is None
                            else f"no RGB and depth stamped within {self.max_skew * 1000:.0f} ms of each other")
                    raise InputError(f"no synchronised RGB + depth within {timeout:.0f} s: {what}.")
                self._lock.wait(left)
            rgb_msg, depth_msg = pair
            info = self.info
        pose = self.current_pose()
        if pose is None:
            raise InputError(f"no robot pose on {self.topics['pose']} when the images were taken.")
        rgb, depth = image_from_ros(rgb_msg), image_from_ros(depth_msg)
        if rgb.ndim != 3 or depth.ndim != 2:
            raise InputError("the RGB topic must carry colour images and the depth topic depth images.")
        return Frame(rgb, depth, pose, intrinsics_from_ros(info), stamp_from_ros(rgb_msg["header"]["stamp"]))


def image_type(topic: str) -> str:
    """sensor_msgs/CompressedImage for a ``.../compressed`` or ``compressedDepth`` topic, else Image."""
    return "sensor_msgs/CompressedImage" if "compressed" in topic.rsplit("/", 1)[-1].lower() else "sensor_msgs/Image"


class RosbridgeSweepRobot:
    """A SweepRobot over rosbridge: camera, odometry and pose topics in, ``cmd_vel`` out."""

    def __init__(self, host: str = "127.0.0.1", port: int = 9090, *, rgb_topic: str = "/camera/color/image_raw",
                 depth_topic: str = "/camera/depth/image_raw", info_topic: str = "/camera/color/camera_info",
                 odom_topic: str = "/odom", pose_topic: str = "/amcl_pose", cmd_vel: str = "/cmd_vel",
                 max_skew: float = 0.05, bridge=None, connect_timeout: float = 5.0, turn: str = "cmd_vel"):
        import roslibpy

        from ambinav.navigation.ros.rosbridge import Bridge

        if turn not in ("cmd_vel", "spin"):
            raise InputError(f"turn must be cmd_vel or spin, got {turn!r}.")
        if turn == "spin":
            self.rotate = self._spin
        self.bridge = bridge or Bridge(host, port, connect_timeout=connect_timeout)
        if not self.bridge.wait_connected():
            raise InputError(f"cannot reach rosbridge at {self.bridge.url} to capture a sweep.")
        ros = self.bridge.ros
        self.buffer = FrameBuffer({"rgb": rgb_topic, "depth": depth_topic, "info": info_topic,
                                   "pose": pose_topic}, max_skew)
        self._subs = [
            roslibpy.Topic(ros, rgb_topic, image_type(rgb_topic), queue_length=1),
            roslibpy.Topic(ros, depth_topic, image_type(depth_topic), queue_length=1),
            roslibpy.Topic(ros, info_topic, "sensor_msgs/CameraInfo"),
            roslibpy.Topic(ros, odom_topic, "nav_msgs/Odometry"),
            roslibpy.Topic(ros, pose_topic, "geometry_msgs/PoseWithCovarianceStamped"),
        ]
        for topic, kind in zip(self._subs, ("rgb", "depth", "info", "odom", "pose"), strict=True):
            topic.subscribe(self.buffer.on(kind))
        self._cmd = roslibpy.Topic(ros, cmd_vel, "geometry_msgs/Twist")

    def current_pose(self) -> Pose2D | None:
        return self.buffer.current_pose()

    def heading(self) -> float | None:
        return self.buffer.heading()

    def grab(self, timeout: float) -> Frame:
        return self.buffer.grab(timeout)

    def turn(self, w: float) -> None:
        import roslibpy

        from ambinav.navigation.ros.convert import twist_to_ros

        self._cmd.publish(roslibpy.Message(twist_to_ros(0.0, w)))

    def _spin(self, angle: float, timeout: float) -> None:
        """Nav2's Spin behaviour (nav2_msgs/action/Spin) by ``angle`` rad; InputError unless it succeeds."""
        import roslibpy

        client = roslibpy.ActionClient(self.bridge.ros, "/spin", "nav2_msgs/action/Spin")
        done, out = threading.Event(), {}

        def finish(kind):
            return lambda r: (out.update(kind=kind, result=r), done.set())

        sec = int(math.ceil(timeout))
        gid = client.send_goal(roslibpy.Goal({"target_yaw": float(angle), "time_allowance": {"sec": sec, "nanosec": 0}}),
                               finish("result"), lambda fb: None, finish("error"))
        if not done.wait(timeout + 2.0):
            client.cancel_goal(gid)
            raise InputError(f"Nav2's /spin did not finish a {math.degrees(angle):.0f} deg turn within {timeout:.0f} s.")
        status = getattr(out["result"].get("status"), "value", out["result"].get("status"))
        if out["kind"] != "result" or status != 4:
            why = self.bridge.error_for(gid) or (out["result"].get("values") or {})
            raise InputError(f"Nav2's /spin failed (status {status}): {why}.")

    def close(self) -> None:
        self.turn(0.0)
        for topic in self._subs:
            topic.unsubscribe()


def _wait(fn, timeout: float):
    """Poll ``fn()`` until it returns something other than None, or ``timeout`` s pass."""
    end = time.monotonic() + timeout
    while (value := fn()) is None and time.monotonic() < end:
        time.sleep(0.02)
    return value


def _closest_pair(rgb: list, depth: list, max_skew: float):
    """The newest (rgb, depth) messages whose header stamps differ by at most ``max_skew`` s."""
    from ambinav.navigation.ros.convert import stamp_from_ros

    best = None
    for _, r in reversed(rgb):
        tr = stamp_from_ros(r["header"]["stamp"])
        for _, d in reversed(depth):
            if abs(stamp_from_ros(d["header"]["stamp"]) - tr) <= max_skew:
                return r, d
    return best
