"""Pure conversions between ambinav records and ROS messages as rosbridge JSON dicts.

    pose_stamped_to_ros(Pose2D(1.0, 2.0, 0.5), stamp=12.5)          # ROS 2 header: sec/nanosec
    pose_stamped_to_ros(Pose2D(1.0, 2.0, 0.5), stamp=12.5, ros=1)   # ROS 1 header: seq, secs/nsecs
    grid_to_ros(OccupancyGrid.load("map.yaml"))                      # nav_msgs/OccupancyGrid

Nothing here imports ROS; rclpy messages are built from these dicts in ``native.py``.
Frames follow REP 103/105: poses in ``map``, yaw counter-clockwise about +z.
"""

from __future__ import annotations

import base64
import math
import time

import cv2
import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import CameraIntrinsics, Pose2D
from ambinav.mapping.occupancy import OccupancyGrid

NAV2_ACTION = "/navigate_to_pose"
NAV2_ACTION_TYPE = "nav2_msgs/action/NavigateToPose"
MOVE_BASE = "/move_base"
MOVE_BASE_TYPE = "move_base_msgs/MoveBaseAction"

# nav2_msgs/action/NavigateToPose result error codes (Nav2 Jazzy and later).
NAV2_ERRORS = {0: "NONE", 9000: "UNKNOWN", 9001: "FAILED_TO_LOAD_BEHAVIOR_TREE", 9002: "TF_ERROR",
               9003: "TIMEOUT"}
# action_msgs/GoalStatus (ROS 2) and actionlib_msgs/GoalStatus (ROS 1).
ROS2_STATUS = {0: "UNKNOWN", 1: "ACCEPTED", 2: "EXECUTING", 3: "CANCELING", 4: "SUCCEEDED",
               5: "CANCELED", 6: "ABORTED"}
ROS1_STATUS = {0: "PENDING", 1: "ACTIVE", 2: "PREEMPTED", 3: "SUCCEEDED", 4: "ABORTED", 5: "REJECTED",
               6: "PREEMPTING", 7: "RECALLING", 8: "RECALLED", 9: "LOST"}


def stamp_to_ros(t: float | None = None, ros: int = 2) -> dict:
    """Time (s since the epoch; now when None) as builtin_interfaces/Time (ROS 2: sec, nanosec)
    or ROS 1 time (secs, nsecs)."""
    t = time.time() if t is None else float(t)
    sec = int(math.floor(t))
    nsec = int(round((t - sec) * 1e9))
    if nsec >= 1_000_000_000:
        sec, nsec = sec + 1, nsec - 1_000_000_000
    return {"sec": sec, "nanosec": nsec} if ros == 2 else {"secs": sec, "nsecs": nsec}


def stamp_from_ros(stamp: dict) -> float:
    """Seconds from either header flavour."""
    if "sec" in stamp:
        return stamp["sec"] + stamp.get("nanosec", 0) * 1e-9
    return stamp.get("secs", 0) + stamp.get("nsecs", 0) * 1e-9


def header_to_ros(frame: str = "map", stamp: float | None = None, ros: int = 2, seq: int = 0) -> dict:
    """std_msgs/Header: ROS 2 has no ``seq``; ROS 1 does."""
    h = {"stamp": stamp_to_ros(stamp, ros), "frame_id": frame}
    if ros == 1:
        h = {"seq": int(seq), **h}
    return h


def yaw_to_quaternion(yaw: float) -> dict:
    """geometry_msgs/Quaternion of a rotation by ``yaw`` about +z."""
    return {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2.0), "w": math.cos(yaw / 2.0)}


def quaternion_to_yaw(q: dict) -> float:
    """Yaw (rad) of a geometry_msgs/Quaternion (the rotation's heading in the x-y plane)."""
    x, y, z, w = (float(q.get(k, 0.0)) for k in ("x", "y", "z", "w"))
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def pose_to_ros(pose: Pose2D, z: float = 0.0) -> dict:
    """geometry_msgs/Pose of a 2D pose."""
    return {"position": {"x": float(pose.x), "y": float(pose.y), "z": float(z)},
            "orientation": yaw_to_quaternion(pose.yaw)}


def pose_stamped_to_ros(pose: Pose2D, frame: str = "map", stamp: float | None = None, ros: int = 2) -> dict:
    """geometry_msgs/PoseStamped."""
    return {"header": header_to_ros(frame, stamp, ros), "pose": pose_to_ros(pose)}


def pose_from_ros(msg: dict) -> Pose2D:
    """Pose2D from a Pose, PoseStamped, PoseWithCovariance(Stamped) or nav_msgs/Odometry dict."""
    m = msg
    try:
        while "position" not in m:
            m = m["pose"]
        p, q = m["position"], m["orientation"]
        out = Pose2D(float(p["x"]), float(p["y"]), quaternion_to_yaw(q))
    except (KeyError, TypeError, ValueError):
        raise InputError(f"not a pose message: {str(msg)[:80]!r}.") from None
    if not all(math.isfinite(v) for v in out.as_list()):
        raise InputError(f"pose message with non-finite values: {out.as_list()}.")
    return out


def path_to_ros(path, frame: str = "map", stamp: float | None = None, ros: int = 2) -> dict:
    """nav_msgs/Path from (n, 2) waypoints (each facing the next) or a list of Pose2D."""
    if len(path) and isinstance(path[0], Pose2D):
        poses = list(path)
    else:
        pts = np.asarray(path, float).reshape(-1, 2)
        d = np.diff(pts, axis=0)
        yaws = np.arctan2(d[:, 1], d[:, 0]) if len(d) else np.zeros(0)
        yaws = np.append(yaws, yaws[-1] if len(yaws) else 0.0)
        poses = [Pose2D(float(x), float(y), float(a)) for (x, y), a in zip(pts, yaws, strict=True)]
    return {"header": header_to_ros(frame, stamp, ros),
            "poses": [pose_stamped_to_ros(p, frame, stamp, ros) for p in poses]}


def grid_to_ros(grid: OccupancyGrid, frame: str = "map", stamp: float | None = None, ros: int = 2) -> dict:
    """nav_msgs/OccupancyGrid: row-major from the origin cell, values -1 / 0..100."""
    rows, cols = grid.shape
    return {"header": header_to_ros(frame, stamp, ros),
            "info": {"map_load_time": stamp_to_ros(stamp, ros), "resolution": float(grid.resolution),
                     "width": int(cols), "height": int(rows),
                     "origin": pose_to_ros(Pose2D(grid.origin[0], grid.origin[1], grid.origin[2]))},
            "data": np.asarray(grid.data, np.int8).ravel().tolist()}


def grid_from_ros(msg: dict) -> OccupancyGrid:
    """OccupancyGrid from a nav_msgs/OccupancyGrid dict (``/map``)."""
    try:
        info = msg["info"]
        w, h, res = int(info["width"]), int(info["height"]), float(info["resolution"])
        origin = pose_from_ros(info["origin"])
        data = msg["data"]
    except (KeyError, TypeError, ValueError):
        raise InputError("not a nav_msgs/OccupancyGrid: needs info.width, height, resolution, origin and data.") from None
    if isinstance(data, str):  # some bridges send int8[] base64-encoded
        arr = np.frombuffer(base64.b64decode(data), np.int8)
    else:
        arr = np.asarray(data, np.int16).astype(np.int8)
    if res <= 0 or arr.size != w * h:
        raise InputError(f"OccupancyGrid of {w}x{h} cells carries {arr.size} values (resolution {res}).")
    return OccupancyGrid(arr.reshape(h, w).copy(), res, (origin.x, origin.y, origin.yaw))


def twist_to_ros(v: float, w: float) -> dict:
    """geometry_msgs/Twist: forward speed v (m/s) and turn rate w (rad/s)."""
    return {"linear": {"x": float(v), "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": float(w)}}


def nav2_goal(pose: Pose2D, frame: str = "map", stamp: float | None = None) -> dict:
    """nav2_msgs/action/NavigateToPose goal (the default behaviour tree)."""
    return {"pose": pose_stamped_to_ros(pose, frame, stamp, ros=2), "behavior_tree": ""}


def move_base_goal(pose: Pose2D, frame: str = "map", stamp: float | None = None) -> dict:
    """move_base_msgs/MoveBaseGoal: ``target_pose`` with a ROS 1 header."""
    return {"target_pose": pose_stamped_to_ros(pose, frame, stamp, ros=1)}


def intrinsics_from_ros(msg: dict) -> CameraIntrinsics:
    """CameraIntrinsics from sensor_msgs/CameraInfo (ROS 2 ``k``, ROS 1 ``K``)."""
    k = msg.get("k", msg.get("K"))
    try:
        fx, cx, fy, cy = float(k[0]), float(k[2]), float(k[4]), float(k[5])
        return CameraIntrinsics(int(msg["width"]), int(msg["height"]), fx, fy, cx, cy)
    except (TypeError, KeyError, IndexError, ValueError):
        raise InputError("not a sensor_msgs/CameraInfo: needs width, height and k (3x3, row-major).") from None


def _bytes(data) -> bytes:
    if isinstance(data, str):
        return base64.b64decode(data)
    if isinstance(data, bytes | bytearray | memoryview):
        return bytes(data)
    return bytes(bytearray(np.asarray(data, np.uint8)))


def image_from_ros(msg: dict) -> np.ndarray:
    """sensor_msgs/Image or CompressedImage -> (H, W, 3) uint8 RGB, or (H, W) float32 metres of
    depth for depth encodings (16UC1 millimetres, 32FC1 metres, compressedDepth PNG)."""
    if "format" in msg:  # CompressedImage
        raw = _bytes(msg.get("data", ""))
        fmt = str(msg["format"]).lower()
        if "compresseddepth" in fmt:
            raw = raw[12:]  # compressed_depth_image_transport's config header
            img = cv2.imdecode(np.frombuffer(raw, np.uint8), cv2.IMREAD_UNCHANGED)
            if img is None:
                raise InputError(f"compressed depth image ({fmt}) could not be decoded.")
            return img.astype(np.float32) / 1000.0 if img.dtype == np.uint16 else img.astype(np.float32)
        img = cv2.imdecode(np.frombuffer(raw, np.uint8), cv2.IMREAD_COLOR)
        if img is None:
            raise InputError(f"compressed image ({fmt}) could not be decoded.")
        return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)
    try:
        h, w, enc = int(msg["height"]), int(msg["width"]), str(msg["encoding"]).lower()
        raw = _bytes(msg["data"])
        step = int(msg.get("step") or 0)
    except (KeyError, TypeError, ValueError):
        raise InputError("not a sensor_msgs/Image: needs height, width, encoding and data.") from None
    layouts = {"rgb8": (np.uint8, 3), "bgr8": (np.uint8, 3), "rgba8": (np.uint8, 4), "bgra8": (np.uint8, 4),
               "mono8": (np.uint8, 1), "16uc1": (np.uint16, 1), "mono16": (np.uint16, 1),
               "32fc1": (np.float32, 1)}
    if enc not in layouts:
        raise InputError(f"unsupported image encoding {enc!r}; use one of: {', '.join(layouts)}.")
    dtype, ch = layouts[enc]
    bpp = np.dtype(dtype).itemsize * ch
    step = step or w * bpp
    if len(raw) < step * h:
        raise InputError(f"image data holds {len(raw)} bytes, expected {step * h} for {w}x{h} {enc}.")
    big = bool(msg.get("is_bigendian", 0))
    rows = np.frombuffer(raw[:step * h], np.uint8).reshape(h, step)[:, :w * bpp]
    arr = rows.copy().view(np.dtype(dtype).newbyteorder(">" if big else "<")).reshape(h, w, ch)
    if enc in ("16uc1", "mono16"):
        return arr[..., 0].astype(np.float32) / 1000.0
    if enc == "32fc1":
        return arr[..., 0].astype(np.float32)
    if enc == "mono8":
        return np.repeat(arr, 3, axis=2)
    if enc.startswith("bgr"):
        arr = arr[..., [2, 1, 0]]
    return np.ascontiguousarray(arr[..., :3])


def image_to_ros(img: np.ndarray, frame: str = "camera", stamp: float | None = None, ros: int = 2) -> dict:
    """sensor_msgs/Image: (H, W, 3) uint8 as rgb8, (H, W) float32 metres as 32FC1; data base64
    (as rosbridge sends uint8[])."""
    img = np.ascontiguousarray(img)
    if img.ndim == 3:
        enc, step = "rgb8", img.shape[1] * 3
        raw = img.astype(np.uint8).tobytes()
    else:
        enc, step = "32FC1", img.shape[1] * 4
        raw = img.astype("<f4").tobytes()
    return {"header": header_to_ros(frame, stamp, ros), "height": int(img.shape[0]), "width": int(img.shape[1]),
            "encoding": enc, "is_bigendian": 0, "step": step, "data": base64.b64encode(raw).decode()}


def nav2_error(values: dict | None) -> str | None:
    """'error 9003 (TIMEOUT): <msg>' from a NavigateToPose result, or None for no error."""
    if not isinstance(values, dict):
        return None
    code = int(values.get("error_code", 0) or 0)
    if code == 0:
        return None
    msg = str(values.get("error_msg") or "").strip()
    name = NAV2_ERRORS.get(code, "planner/controller error" if code < 9000 else "UNKNOWN")
    return f"error {code} ({name})" + (f": {msg}" if msg else "")
