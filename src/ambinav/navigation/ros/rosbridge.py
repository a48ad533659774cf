"""Navigators ``ros2`` (Nav2 NavigateToPose) and ``ros1`` (move_base actionlib) over rosbridge.

    nav = make_navigator("ros2", host="robot.local", port=9090)
    nav.navigate(Pose2D(3.2, 4.6, -1.57))     # NavResult; feedback and cancel while it drives

Both speak rosbridge v2 JSON through roslibpy (>= 2, asyncio transport): no ROS install is
needed on this side. ``ros2`` sends ``send_action_goal`` for ``/navigate_to_pose``
(``nav2_msgs/action/NavigateToPose``, goal PoseStamped in ``map``), reads ``action_feedback``
and ``action_result`` (status and Nav2's ``error_code``), and cancels with
``cancel_action_goal``. ``ros1`` uses actionlib topics of ``/move_base`` (``MoveBaseGoal.target_pose``
with a ROS 1 header) and reads the goal status from ``/move_base/result``.

Connection loss mid-goal: roslibpy reconnects with exponential backoff; once the bridge is back
the same goal is sent again (the old goal's result can no longer reach us), at most
``resends`` times. If the bridge does not come back within ``reconnect_timeout``, or the goal
is never confirmed (no feedback, status or result within ``confirm_timeout``), the result is
``failed`` with that reason: a goal is never silently dropped.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass, field

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.navigation.base import (
    CANCELLED,
    FAILED,
    SUCCEEDED,
    Feedback,
    NavResult,
    register_navigator,
)
from ambinav.navigation.ros.convert import (
    MOVE_BASE,
    MOVE_BASE_TYPE,
    NAV2_ACTION,
    NAV2_ACTION_TYPE,
    ROS1_STATUS,
    ROS2_STATUS,
    move_base_goal,
    nav2_error,
    nav2_goal,
    pose_from_ros,
)

LOG = logging.getLogger(__name__)


class Bridge:
    """One rosbridge connection: tracks drops and reconnects, and hears rosbridge's ``status``
    messages (roslibpy drops them), so a refused request becomes an error with its reason."""

    def __init__(self, host: str = "127.0.0.1", port: int = 9090, *, connect_timeout: float = 5.0,
                 backoff: tuple[float, float] = (0.2, 4.0)):
        import roslibpy

        self.url = f"ws://{host}:{port}"
        self.connected = threading.Event()
        self.generation = 0  # +1 on every drop
        self.errors: dict[str, str] = {}  # request id -> rosbridge's error message
        self._lock = threading.Lock()
        self.ros = roslibpy.Ros(host=host, port=port, transport="asyncio")
        f = self.ros.factory
        f.initialDelay, f.maxDelay = backoff
        f._reconnect_delay = backoff[0]  # the first retry too (the factory set it before we could)
        f.on("ready", self._on_ready)
        f.on("close", self._on_close)
        # a distinct callable: roslibpy keys listeners by function, and a one-shot listener
        # under the same key would replace the permanent one
        f.on_ready(lambda proto: self._on_ready(proto))
        self.connect_timeout = connect_timeout

    def _on_ready(self, proto) -> None:
        handlers = proto._message_handlers
        if not getattr(proto, "_ambinav_hooked", False):
            proto._ambinav_hooked = True
            handlers["status"] = self._on_status
            original = handlers["action_result"]

            def action_result(message, original=original):
                # rosbridge reports a failed goal as result: false with the error text as
                # "values"; roslibpy expects a dict there and would raise.
                if isinstance(message.get("values"), str):
                    text = message["values"]
                    message["values"] = {"error": text}
                    self._record(message.get("id"), text)
                return original(message)

            handlers["action_result"] = action_result
        self.connected.set()

    def _on_close(self, _proto) -> None:
        with self._lock:
            self.generation += 1
        self.connected.clear()

    def _on_status(self, message) -> None:
        if str(message.get("level", "")).lower() in ("error", "warning") and message.get("id"):
            self._record(message["id"], str(message.get("msg", "")))

    def _record(self, rid, text: str) -> None:
        if rid:
            with self._lock:
                self.errors[str(rid)] = text

    def error_for(self, rid: str | None) -> str | None:
        with self._lock:
            return self.errors.get(str(rid)) if rid else None

    def first_message(self, topic: str, msg_type: str, timeout: float = 5.0) -> dict:
        """Subscribe, wait for one message (a latched ``/map`` arrives at once), unsubscribe."""
        import roslibpy

        got: list[dict] = []
        heard = threading.Event()
        sub = roslibpy.Topic(self.ros, topic, msg_type)
        sub.subscribe(lambda msg: (got.append(dict(msg)), heard.set()))
        try:
            if not heard.wait(timeout):
                raise InputError(f"nothing on {topic} ({msg_type}) within {timeout:.0f} s at {self.url}.")
        finally:
            sub.unsubscribe()
        return got[0]

    def wait_connected(self, timeout: float | None = None) -> bool:
        return self.connected.wait(self.connect_timeout if timeout is None else timeout)

    def close(self) -> None:
        try:
            if self.ros.is_connected:
                self.ros.close(timeout=2)
        except Exception as e:  # closing a dead socket must not mask the navigation result
            LOG.debug("closing rosbridge: %s", e)


@dataclass
class _Run:
    """The state of one goal as the callbacks see it."""

    confirmed: threading.Event = field(default_factory=threading.Event)
    done: threading.Event = field(default_factory=threading.Event)
    status: str | None = None
    reason: str = ""
    details: dict = field(default_factory=dict)
    last_pose: Pose2D | None = None

    def finish(self, status: str, reason: str, **details) -> None:
        if not self.done.is_set():
            self.status, self.reason = status, reason
            self.details.update(details)
            self.done.set()


class _RosbridgeNavigator:
    """The goal loop shared by ``ros2`` and ``ros1``; subclasses send and cancel goals."""

    name = "rosbridge"
    pose_topic = ("/amcl_pose", "geometry_msgs/PoseWithCovarianceStamped")
    settle = 0.3  # s after a reconnect before re-sending (roslibpy re-subscribes its topics)

    def __init__(self, host: str = "127.0.0.1", port: int = 9090, *, connect_timeout: float = 5.0,
                 confirm_timeout: float = 10.0, reconnect_timeout: float = 15.0, goal_timeout: float = 600.0,
                 cancel_timeout: float = 5.0, resends: int = 1, frame: str = "map",
                 backoff: tuple[float, float] = (0.2, 4.0), bridge: Bridge | None = None):
        import roslibpy

        self.bridge = bridge or Bridge(host, port, connect_timeout=connect_timeout, backoff=backoff)
        self.confirm_timeout, self.reconnect_timeout = confirm_timeout, reconnect_timeout
        self.goal_timeout, self.cancel_timeout, self.resends = goal_timeout, cancel_timeout, resends
        self.frame = frame
        self._pose: Pose2D | None = None
        self._pose_sub = roslibpy.Topic(self.bridge.ros, *self.pose_topic)
        self._pose_sub.subscribe(self._on_pose)

    def _on_pose(self, msg) -> None:
        try:
            self._pose = pose_from_ros(msg)
        except InputError as e:
            LOG.warning("ignoring a bad %s message: %s", self.pose_topic[0], e)

    def current_pose(self) -> Pose2D | None:
        return self._pose

    def fetch_map(self, topic: str = "/map", timeout: float = 5.0):
        """The robot's occupancy map (nav_msgs/OccupancyGrid) as an OccupancyGrid."""
        from ambinav.navigation.ros.convert import grid_from_ros

        if not self.bridge.wait_connected():
            raise InputError(f"cannot reach rosbridge at {self.bridge.url}.")
        return grid_from_ros(self.bridge.first_message(topic, "nav_msgs/OccupancyGrid", timeout))

    def close(self) -> None:
        self.bridge.close()

    # subclasses: send the goal (returns a handle) and cancel it
    def _send(self, goal: Pose2D, run: _Run, feedback: Feedback | None):
        raise NotImplementedError

    def _cancel(self, handle) -> None:
        raise NotImplementedError

    def navigate(self, goal: Pose2D, *, cancel: threading.Event | None = None,
                 feedback: Feedback | None = None) -> NavResult:
        t0 = time.monotonic()
        if not self.bridge.wait_connected():
            return NavResult(FAILED, f"cannot reach rosbridge at {self.bridge.url} within "
                             f"{self.bridge.connect_timeout:.0f} s; the goal was not sent.", self._pose)
        sends = 0
        while True:
            sends += 1
            run = _Run()
            gen = self.bridge.generation
            try:
                handle = self._send(goal, run, feedback)
            except Exception as e:  # roslibpy raises its own timeouts (e.g. no move_base status)
                return NavResult(FAILED, f"could not send the goal: {e}", self._pose, duration=_since(t0))
            sent_at = time.monotonic()
            cancel_sent_at = None
            while not run.done.wait(0.02):
                now = time.monotonic()
                if cancel is not None and cancel.is_set() and cancel_sent_at is None:
                    self._cancel(handle)
                    cancel_sent_at = now
                if cancel_sent_at is not None and now - cancel_sent_at > self.cancel_timeout:
                    run.finish(CANCELLED, f"cancel sent; the robot did not confirm it within "
                               f"{self.cancel_timeout:.0f} s, so it may still be moving.", unconfirmed=True)
                elif self.bridge.generation != gen:
                    break  # connection lost: handled below
                elif not run.confirmed.is_set() and now - sent_at > self.confirm_timeout:
                    self._cancel(handle)
                    run.finish(FAILED, f"the goal was not confirmed within {self.confirm_timeout:.0f} s "
                               "(no status, feedback or result from the robot).")
                elif now - t0 > self.goal_timeout:
                    self._cancel(handle)
                    run.finish(FAILED, f"the robot did not arrive within {self.goal_timeout:.0f} s; "
                               "the goal was cancelled.")
            if run.done.is_set():
                run.details["sends"] = sends
                return NavResult(run.status, run.reason, self._pose or run.last_pose,
                                 duration=_since(t0), details=run.details)
            # the connection dropped mid-goal
            if cancel is not None and cancel.is_set():
                return NavResult(CANCELLED, "the connection to rosbridge dropped after the cancel was sent; "
                                 "the robot may still be moving.", self._pose, duration=_since(t0))
            if sends > self.resends:
                return NavResult(FAILED, f"the connection to rosbridge dropped mid-goal {sends} times; "
                                 "the goal could not be confirmed.", self._pose, duration=_since(t0))
            if not self.bridge.connected.wait(self.reconnect_timeout):
                return NavResult(FAILED, f"lost the connection to rosbridge at {self.bridge.url} mid-goal and "
                                 f"could not reconnect within {self.reconnect_timeout:.0f} s; the goal "
                                 "could not be confirmed.", self._pose, duration=_since(t0))
            time.sleep(self.settle)


def _since(t0: float) -> float:
    return round(time.monotonic() - t0, 3)


class Nav2Navigator(_RosbridgeNavigator):
    """ROS 2 Nav2: the NavigateToPose action through rosbridge's action ops."""

    name = "ros2"

    def __init__(self, *args, action: str = NAV2_ACTION, action_type: str = NAV2_ACTION_TYPE, **kwargs):
        super().__init__(*args, **kwargs)
        self.action, self.action_type = action, action_type

    def _send(self, goal: Pose2D, run: _Run, feedback: Feedback | None):
        import roslibpy

        client = roslibpy.ActionClient(self.bridge.ros, self.action, self.action_type)
        holder: dict = {}

        def on_feedback(fb):
            run.confirmed.set()
            fb = dict(fb)
            info = {"distance_remaining": fb.get("distance_remaining")}
            if fb.get("current_pose"):
                try:
                    run.last_pose = pose_from_ros(fb["current_pose"])
                    info["pose"] = run.last_pose.as_list()
                except InputError:
                    pass
            if feedback is not None:
                feedback(info)

        def on_result(result):
            run.confirmed.set()
            status = result["status"].value if hasattr(result["status"], "value") else int(result["status"])
            values = result.get("values") or {}
            values = values.get("result", values) if isinstance(values, dict) else {}
            err = nav2_error(values)
            name = ROS2_STATUS.get(status, str(status))
            if status == 4 and err is None:
                run.finish(SUCCEEDED, "Nav2 reached the goal.", ros_status=name)
            elif status == 5:
                run.finish(CANCELLED, "Nav2 cancelled the goal.", ros_status=name)
            elif status == 6:
                run.finish(FAILED, f"Nav2 aborted the goal: {err or 'no error code given'}.", ros_status=name,
                           error_code=values.get("error_code"))
            else:
                run.finish(FAILED, f"Nav2 ended the goal with status {name}" + (f": {err}." if err else "."),
                           ros_status=name, error_code=values.get("error_code"))

        def on_error(err):
            run.confirmed.set()
            text = self.bridge.error_for(holder.get("id"))
            if text is None and isinstance(err, dict):
                text = (err.get("values") or {}).get("error")
            run.finish(FAILED, f"rosbridge refused the {self.action_type} goal on {self.action}: "
                       f"{text or err}.")

        holder["id"] = client.send_goal(roslibpy.Goal(nav2_goal(goal, self.frame)), on_result, on_feedback, on_error)
        # a refusal may arrive only as a rosbridge status message, without an action_result
        threading.Thread(target=self._watch_refusal, args=(holder["id"], run), daemon=True).start()
        return client, holder["id"]

    def _watch_refusal(self, rid: str, run: _Run) -> None:
        while not run.done.wait(0.05):
            text = self.bridge.error_for(rid)
            if text is not None:
                run.finish(FAILED, f"rosbridge refused the {self.action_type} goal on {self.action}: {text}.")

    def _cancel(self, handle) -> None:
        client, gid = handle
        client.cancel_goal(gid)


class MoveBaseNavigator(_RosbridgeNavigator):
    """ROS 1 move_base: actionlib over rosbridge topics (goal, cancel, status, feedback, result)."""

    name = "ros1"
    settle = 1.5  # roslibpy re-advertises actionlib topics 1 s after a reconnect

    def __init__(self, *args, server: str = MOVE_BASE, action_type: str = MOVE_BASE_TYPE, **kwargs):
        super().__init__(*args, **kwargs)
        self.server, self.action_type = server, action_type
        self._client = None
        self._runs: dict[str, _Run] = {}
        self.bridge.ros.on(self.server + "/result", self._on_result)

    def _action_client(self):
        from roslibpy.ros1.actionlib import ActionClient

        if self._client is None:
            self._client = ActionClient(self.bridge.ros, self.server, self.action_type)
        return self._client

    def _on_result(self, msg) -> None:
        try:
            gid, status = msg["status"]["goal_id"]["id"], int(msg["status"]["status"])
        except (KeyError, TypeError, ValueError):
            LOG.warning("ignoring a malformed %s/result message", self.server)
            return
        run = self._runs.get(gid)
        if run is None:
            return
        run.confirmed.set()
        text = str(msg["status"].get("text") or "").strip()
        name = ROS1_STATUS.get(status, str(status))
        why = f": {text}" if text else ""
        if status == 3:
            run.finish(SUCCEEDED, "move_base reached the goal.", ros_status=name)
        elif status in (2, 8):
            run.finish(CANCELLED, f"move_base cancelled the goal ({name.lower()}).", ros_status=name)
        elif status == 5:
            run.finish(FAILED, f"move_base rejected the goal{why}.", ros_status=name)
        else:
            run.finish(FAILED, f"move_base ended the goal with status {name}{why}.", ros_status=name)

    def _send(self, goal: Pose2D, run: _Run, feedback: Feedback | None):
        import roslibpy
        from roslibpy.ros1.actionlib import Goal

        try:
            client = self._action_client()
        except Exception as e:
            raise InputError(f"move_base is not answering on {self.server} (no status): {e}") from None
        g = Goal(client, roslibpy.Message(move_base_goal(goal, self.frame)))
        self._runs[g.goal_id] = run

        def on_status(st):
            if int(st.get("status", -1)) in (0, 1):
                run.confirmed.set()

        def on_feedback(fb):
            run.confirmed.set()
            try:
                run.last_pose = pose_from_ros(fb["base_position"])
            except (InputError, KeyError, TypeError):
                return
            if feedback is not None:
                feedback({"pose": run.last_pose.as_list()})

        g.on("status", on_status)
        g.on("feedback", on_feedback)
        g.send()
        return g

    def _cancel(self, handle) -> None:
        handle.cancel()


@register_navigator("ros2")
def _make_ros2(**kwargs) -> Nav2Navigator:
    return Nav2Navigator(**kwargs)


@register_navigator("ros1")
def _make_ros1(**kwargs) -> MoveBaseNavigator:
    return MoveBaseNavigator(**kwargs)
