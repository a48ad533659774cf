"""Camera intrinsics, the camera's mounting on the robot, 2D robot poses and the map<-camera transform.

Frames: ``map`` and ``base_link`` are x forward, y left, z up; the camera optical frame is
z forward, x right, y down. ``T_a_b`` maps points in frame b to frame a.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ambinav.errors import InputError


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels; pixel (u, v) has its origin at the top-left pixel's corner."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fov(cls, width: int, height: int, hfov: float, vfov: float | None = None) -> CameraIntrinsics:
        """Square-pixel intrinsics from a horizontal field of view in radians (``fx = W / (2 tan(hfov/2))``)."""
        fx = width / (2.0 * math.tan(hfov / 2.0))
        fy = fx if vfov is None else height / (2.0 * math.tan(vfov / 2.0))
        return cls(width, height, fx, fy, width / 2.0, height / 2.0)

    @property
    def hfov(self) -> float:
        return 2.0 * math.atan(self.width / (2.0 * self.fx))

    @property
    def vfov(self) -> float:
        return 2.0 * math.atan(self.height / (2.0 * self.fy))

    @property
    def K(self) -> np.ndarray:
        """The 3x3 camera matrix."""
        return np.array([[self.fx, 0, self.cx], [0, self.fy, self.cy], [0, 0, 1.0]])

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict, where: str = "intrinsics") -> CameraIntrinsics:
        try:
            out = cls(int(d["width"]), int(d["height"]), float(d["fx"]), float(d["fy"]),
                      float(d["cx"]), float(d["cy"]))
        except KeyError as e:
            raise InputError(f"{where}: missing field {e.args[0]!r}.") from None
        except (TypeError, ValueError):
            raise InputError(f"{where}: width, height, fx, fy, cx, cy must be numbers.") from None
        if out.width <= 0 or out.height <= 0 or not (0 < out.fx < math.inf and 0 < out.fy < math.inf):
            raise InputError(f"{where}: width, height, fx and fy must be positive.")
        if not (math.isfinite(out.cx) and math.isfinite(out.cy)):
            raise InputError(f"{where}: cx and cy must be finite numbers.")
        return out


@dataclass(frozen=True)
class CameraMount:
    """Where the camera sits on the robot: offset in base_link (m) and downward pitch (rad)."""

    x: float = 0.0
    y: float = 0.0
    height: float = 1.1
    pitch: float = 0.0

    def T_base_cam(self) -> np.ndarray:
        """4x4 transform from the optical frame to base_link."""
        c, s = math.cos(self.pitch), math.sin(self.pitch)
        forward = np.array([c, 0.0, -s])  # optical z
        right = np.array([0.0, -1.0, 0.0])  # optical x
        down = np.cross(forward, right)  # optical y
        T = np.eye(4)
        T[:3, 0], T[:3, 1], T[:3, 2] = right, down, forward
        T[:3, 3] = (self.x, self.y, self.height)
        return T

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict | None, where: str = "mount") -> CameraMount:
        d = d or {}
        if not isinstance(d, dict):
            raise InputError(f"{where}: expected an object with x, y, height and pitch, got {d!r}.")
        try:
            vals = [float(d.get(k, default)) for k, default in (("x", 0.0), ("y", 0.0), ("height", 1.1),
                                                                 ("pitch", 0.0))]
        except (TypeError, ValueError):
            raise InputError(f"{where}: x, y, height and pitch must be numbers.") from None
        if not all(math.isfinite(v) for v in vals):
            raise InputError(f"{where}: x, y, height and pitch must be finite, got {vals}.")
        return cls(*vals)


@dataclass(frozen=True)
class Pose2D:
    """A robot pose in the map frame: metres and radians, yaw counter-clockwise from +x."""

    x: float
    y: float
    yaw: float = 0.0

    @classmethod
    def parse(cls, value, where: str = "pose") -> Pose2D:
        """From ``[x, y, yaw]`` or ``[x, y]``, with a clear error otherwise."""
        try:
            vals = [float(v) for v in value]
        except (TypeError, ValueError):
            raise InputError(f"{where}: expected [x, y, yaw] numbers, got {value!r}.") from None
        if len(vals) not in (2, 3) or not all(math.isfinite(v) for v in vals):
            raise InputError(f"{where}: expected [x, y, yaw] finite numbers, got {value!r}.")
        return cls(*vals)

    def as_list(self) -> list[float]:
        return [self.x, self.y, self.yaw]

    def T_map_base(self) -> np.ndarray:
        """4x4 transform from base_link to map."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[:2, 3] = (self.x, self.y)
        return T


def T_map_cam_from(pose: Pose2D, mount: CameraMount) -> np.ndarray:
    """4x4 transform from the camera optical frame to the map: ``T_map_base @ T_base_cam``."""
    return pose.T_map_base() @ mount.T_base_cam()


def wrap_angle(a):
    """Wrap angles (scalar or array) to [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi
