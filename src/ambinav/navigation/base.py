"""The Navigator protocol and its registry: ``sim``, ``ros2``, ``ros1``, ``ros2-native``.

    nav = make_navigator("sim", scene="out/scene.json", grid="out/render/map.yaml")
    result = nav.navigate(Pose2D(3.2, 4.6, -1.57))
    result.status, result.reason        # "succeeded", "arrived 0.04 m and 2 deg from the goal"

A navigator drives the robot to a map-frame pose and says how it ended. It never raises for
things that happen on the way (a collision, a refusal, a lost connection): those are a failed
result with a reason. It raises InputError only for bad arguments.
"""

from __future__ import annotations

import importlib
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D

SUCCEEDED, FAILED, CANCELLED = "succeeded", "failed", "cancelled"


@dataclass
class NavResult:
    """How one goal ended: status (succeeded / failed / cancelled), a one-sentence reason, the
    last known pose, the driven path (n, 2) when known, and backend details (error codes...)."""

    status: str
    reason: str
    pose: Pose2D | None = None
    path: np.ndarray | None = None
    distance: float | None = None
    duration: float | None = None
    details: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == SUCCEEDED

    def to_dict(self) -> dict:
        return {"status": self.status, "reason": self.reason,
                "pose": None if self.pose is None else [round(v, 4) for v in self.pose.as_list()],
                "distance": self.distance, "duration": self.duration, "details": self.details}


Feedback = Callable[[dict], None]


class Navigator(Protocol):
    name: str

    def navigate(self, goal: Pose2D, *, cancel: threading.Event | None = None,
                 feedback: Feedback | None = None) -> NavResult:
        """Drive to ``goal`` (map frame); block until it ends; honour ``cancel`` while driving."""

    def current_pose(self) -> Pose2D | None:
        """The robot's pose in the map frame, when known."""

    def close(self) -> None:
        """Release connections."""


NAVIGATORS: dict[str, Callable[..., Navigator]] = {}

# Modules that register navigators; imported on demand so the core never imports ROS.
_MODULES = {"sim": "ambinav.navigation.sim", "ros2": "ambinav.navigation.ros.rosbridge",
            "ros1": "ambinav.navigation.ros.rosbridge", "ros2-native": "ambinav.navigation.ros.native"}


def register_navigator(name: str):
    def deco(factory):
        NAVIGATORS[name] = factory
        return factory
    return deco


def make_navigator(name: str, **kwargs) -> Navigator:
    """A navigator by registry name; the keyword arguments go to its factory."""
    if name not in NAVIGATORS and name in _MODULES:
        importlib.import_module(_MODULES[name])
    if name not in NAVIGATORS:
        raise InputError(f"unknown navigator {name!r}; choose one of: {', '.join(sorted(_MODULES))}.")
    return NAVIGATORS[name](**kwargs)
