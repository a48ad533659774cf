"""A fake rosbridge v2 server on 127.0.0.1 that answers like Nav2 and move_base would.

    with FakeRosbridge(nav2="succeed") as bridge:
        ...  # connect to ws://127.0.0.1:{bridge.port}
        bridge.received        # every JSON message the client sent, in order

Behaviours (``nav2`` for the ROS 2 action, ``move_base`` for ROS 1 actionlib):
``succeed``, ``abort``, ``reject`` (move_base) / ``refuse`` (rosbridge does not know the action
type), ``hang`` (accepted, never finishes until cancelled), ``drop_once`` (the first goal gets
one feedback, then the server drops the connection; later goals succeed), ``drop_forever``
(drops and stops listening), ``silent`` (never answers the goal at all).
"""

from __future__ import annotations

import asyncio
import json
import math
import threading

import websockets

NAV2_TYPE = "nav2_msgs/action/NavigateToPose"
ROBOT_TOPICS = {"/amcl_pose", "/odom", "/camera/color/image_raw", "/camera/depth/image_raw",
                "/camera/color/camera_info"}


def _pose_stamped(x: float, y: float, ros: int = 2) -> dict:
    stamp = {"sec": 0, "nanosec": 0} if ros == 2 else {"secs": 0, "nsecs": 0}
    header = {"stamp": stamp, "frame_id": "map"}
    if ros == 1:
        header = {"seq": 0, **header}
    return {"header": header, "pose": {"position": {"x": x, "y": y, "z": 0.0},
                                       "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}}


class FakeRosbridge:
    def __init__(self, nav2: str = "succeed", move_base: str = "succeed", *, steps: int = 3,
                 step_delay: float = 0.05):
        self.nav2, self.move_base = nav2, move_base
        self.steps, self.step_delay = steps, step_delay
        self.received: list[dict] = []
        self.goals: list[dict] = []  # goal messages (send_action_goal or /move_base/goal publishes)
        self.connections = 0
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, daemon=True)
        self._server = None
        self._clients: set = set()
        self._cancelled: set[str] = set()
        self._goal_count = 0
        self.port = 0
        self.yaw, self.turn_rate, self.turn_gain, self._tick = 0.0, 0.0, 1.0, 0
        self.camera = True  # False: the camera topics stay silent
        self._robot_subs: dict[int, set] = {}
        self._robot_loops: set[int] = set()

    # -- lifecycle ---------------------------------------------------------------------------
    def __enter__(self) -> FakeRosbridge:
        self._thread.start()
        asyncio.run_coroutine_threadsafe(self._start(), self._loop).result(5)
        return self

    def __exit__(self, *exc) -> None:
        asyncio.run_coroutine_threadsafe(self._stop(), self._loop).result(5)
        self._loop.call_soon_threadsafe(self._loop.stop)
        self._thread.join(5)

    async def _start(self) -> None:
        self._server = await websockets.serve(self._handle, "127.0.0.1", self.port or 0)
        self.port = self._server.sockets[0].getsockname()[1]

    async def _stop(self) -> None:
        if self._server is not None:
            self._server.close()
            for ws in list(self._clients):
                await ws.close()
            await self._server.wait_closed()
            self._server = None

    def ops(self, op: str) -> list[dict]:
        return [m for m in self.received if m.get("op") == op]

    # -- protocol ----------------------------------------------------------------------------
    async def _handle(self, ws) -> None:
        self.connections += 1
        self._clients.add(ws)
        tasks = []
        try:
            async for raw in ws:
                msg = json.loads(raw)
                self.received.append(msg)
                op = msg.get("op")
                if op == "subscribe":
                    tasks.append(asyncio.ensure_future(self._on_subscribe(ws, msg)))
                elif op == "send_action_goal" and msg["action"] == "/spin":
                    tasks.append(asyncio.ensure_future(self._spin(ws, msg)))
                elif op == "send_action_goal":
                    tasks.append(asyncio.ensure_future(self._nav2_goal(ws, msg)))
                elif op == "cancel_action_goal":
                    self._cancelled.add(msg["id"])
                elif op == "publish" and msg["topic"] == "/move_base/goal":
                    tasks.append(asyncio.ensure_future(self._move_base_goal(ws, msg["msg"])))
                elif op == "publish" and msg["topic"] == "/move_base/cancel":
                    self._cancelled.add(msg["msg"].get("id", ""))
                elif op == "publish" and msg["topic"] == "/cmd_vel":
                    self.turn_rate = float(msg["msg"]["angular"]["z"])
        except websockets.ConnectionClosed:
            pass
        finally:
            self._clients.discard(ws)
            self._robot_loops.discard(id(ws))
            self._robot_subs.pop(id(ws), None)
            for t in tasks:
                t.cancel()

    async def _send(self, ws, msg: dict) -> None:
        await ws.send(json.dumps(msg))

    async def _drop(self, ws, forever: bool) -> None:
        if forever:
            self._server.close()
        await ws.close()

    async def _on_subscribe(self, ws, msg: dict) -> None:
        topic = msg["topic"]
        if topic == "/move_base/status":
            while True:  # actionlib servers publish their status list continuously
                await self._send(ws, {"op": "publish", "topic": topic,
                                      "msg": {"header": {}, "status_list": self._status_list}})
                await asyncio.sleep(0.1)
        elif topic == "/map":  # map_server latches its map
            await self._send(ws, {"op": "publish", "topic": "/map", "msg": {
                "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "map"},
                "info": {"map_load_time": {"sec": 0, "nanosec": 0}, "resolution": 0.05, "width": 3, "height": 2,
                         "origin": {"position": {"x": -1.0, "y": -0.5, "z": 0.0},
                                    "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}},
                "data": [0, 0, 100, -1, 0, 0]}})
        elif topic in ROBOT_TOPICS:
            self._robot_subs.setdefault(id(ws), set()).add(topic)
            if id(ws) not in self._robot_loops:
                self._robot_loops.add(id(ws))
                await self._robot_loop(ws)

    async def _robot_loop(self, ws) -> None:
        """The robot: turns at the commanded rate; publishes pose, odometry and a camera pair
        (same stamp) whose red channel is the heading in degrees."""
        import base64
        import time as _time

        import numpy as np

        dt = 0.02
        while True:
            self.yaw += self.turn_rate * dt * self.turn_gain
            subs = self._robot_subs.get(id(ws), set())
            stamp = _time.time()
            st = {"sec": int(stamp), "nanosec": int((stamp % 1) * 1e9)}
            pose = _pose_stamped(1.0, 1.0)
            pose["header"]["stamp"] = st
            pose["pose"]["orientation"] = {"x": 0.0, "y": 0.0, "z": math.sin(self.yaw / 2), "w": math.cos(self.yaw / 2)}
            if "/amcl_pose" in subs:
                await self._send(ws, {"op": "publish", "topic": "/amcl_pose", "msg": {
                    "header": pose["header"], "pose": {"pose": pose["pose"], "covariance": [0.0] * 36}}})
            if "/odom" in subs:
                await self._send(ws, {"op": "publish", "topic": "/odom", "msg": {
                    "header": pose["header"], "child_frame_id": "base_link",
                    "pose": {"pose": pose["pose"], "covariance": [0.0] * 36}}})
            self._tick += 1
            if self._tick % 5 == 0 and self.camera:
                h, w = 6, 8
                if "/camera/color/image_raw" in subs:
                    rgb = np.zeros((h, w, 3), np.uint8)
                    rgb[..., 0] = int(round(math.degrees(self.yaw))) % 256
                    await self._send(ws, {"op": "publish", "topic": "/camera/color/image_raw", "msg": {
                        "header": {"stamp": st, "frame_id": "camera"}, "height": h, "width": w, "encoding": "rgb8",
                        "is_bigendian": 0, "step": w * 3, "data": base64.b64encode(rgb.tobytes()).decode()}})
                if "/camera/depth/image_raw" in subs:
                    depth = np.full((h, w), 2000, "<u2")
                    await self._send(ws, {"op": "publish", "topic": "/camera/depth/image_raw", "msg": {
                        "header": {"stamp": st, "frame_id": "camera"}, "height": h, "width": w, "encoding": "16UC1",
                        "is_bigendian": 0, "step": w * 2, "data": base64.b64encode(depth.tobytes()).decode()}})
                if "/camera/color/camera_info" in subs:
                    await self._send(ws, {"op": "publish", "topic": "/camera/color/camera_info", "msg": {
                        "header": {"stamp": st, "frame_id": "camera"}, "height": h, "width": w,
                        "k": [5.0, 0, 4.0, 0, 5.0, 3.0, 0, 0, 1]}})
            await asyncio.sleep(dt)

    _status_list: list = []

    async def _nav2_goal(self, ws, msg: dict) -> None:
        self.goals.append(msg)
        self._goal_count += 1
        gid, action = msg["id"], msg["action"]
        mode = self.nav2
        if msg.get("action_type") != NAV2_TYPE or mode == "refuse":
            text = f"Unable to import action type {msg.get('action_type')!r}"
            await self._send(ws, {"op": "status", "level": "error", "id": gid,
                                  "msg": f"send_action_goal ValueError: {text}"})
            await self._send(ws, {"op": "action_result", "id": gid, "action": action,
                                  "values": f"ValueError: {text}", "result": False})
            return
        if mode == "silent":
            return
        target = msg["args"]["pose"]["pose"]["position"]
        for i in range(self.steps if mode != "hang" else 10_000):
            if gid in self._cancelled:
                await self._send(ws, {"op": "action_result", "id": gid, "action": action,
                                      "values": {"error_code": 0, "error_msg": ""}, "status": 5, "result": True})
                return
            frac = (i + 1) / self.steps if mode != "hang" else 0.0
            await self._send(ws, {"op": "action_feedback", "id": gid, "action": action, "values": {
                "current_pose": _pose_stamped(1.0 + frac * (target["x"] - 1.0), 1.0 + frac * (target["y"] - 1.0)),
                "navigation_time": {"sec": i, "nanosec": 0}, "estimated_time_remaining": {"sec": 1, "nanosec": 0},
                "number_of_recoveries": 0, "distance_remaining": 1.0 - frac}})
            if (mode == "drop_once" and self._goal_count == 1) or mode == "drop_forever":
                await self._drop(ws, forever=mode == "drop_forever")
                return
            await asyncio.sleep(self.step_delay)
        if mode == "abort":
            values, status = {"error_code": 9003, "error_msg": "Navigation timed out in the controller"}, 6
        else:
            values, status = {"error_code": 0, "error_msg": ""}, 4
        await self._send(ws, {"op": "action_result", "id": gid, "action": action, "values": values,
                              "status": status, "result": True})

    async def _spin(self, ws, msg: dict) -> None:
        """Nav2's Spin behaviour: turns by target_yaw at 2 rad/s, then succeeds."""
        self.goals.append(msg)
        target = float(msg["args"]["target_yaw"])
        steps = max(1, int(abs(target) / 2.0 / 0.02))
        for _ in range(steps):
            self.yaw += target / steps * self.turn_gain
            await asyncio.sleep(0.02)
        await self._send(ws, {"op": "action_result", "id": msg["id"], "action": "/spin",
                              "values": {"error_code": 0, "total_elapsed_time": {"sec": 0, "nanosec": 0}},
                              "status": 4 if self.turn_gain > 0 else 6, "result": True})

    async def _move_base_goal(self, ws, goal_msg: dict) -> None:
        self.goals.append(goal_msg)
        self._goal_count += 1
        gid = goal_msg["goal_id"]["id"]
        mode = self.move_base
        goal_id = {"stamp": {"secs": 0, "nsecs": 0}, "id": gid}

        async def result(status: int, text: str) -> None:
            self._status_list = [{"goal_id": goal_id, "status": status, "text": text}]
            await self._send(ws, {"op": "publish", "topic": "/move_base/result", "msg": {
                "header": {"seq": 1, "stamp": {"secs": 0, "nsecs": 0}, "frame_id": ""},
                "status": {"goal_id": goal_id, "status": status, "text": text}, "result": {}}})

        if mode == "silent":
            return
        if mode == "reject":
            await result(5, "This goal was rejected because the target pose is in an obstacle.")
            return
        self._status_list = [{"goal_id": goal_id, "status": 1, "text": "This goal has been accepted."}]
        target = goal_msg["goal"]["target_pose"]["pose"]["position"]
        for i in range(self.steps if mode != "hang" else 10_000):
            if gid in self._cancelled:
                await result(2, "Preempted by a cancel request.")
                return
            frac = (i + 1) / self.steps if mode != "hang" else 0.0
            await self._send(ws, {"op": "publish", "topic": "/move_base/feedback", "msg": {
                "header": {}, "status": {"goal_id": goal_id, "status": 1, "text": ""},
                "feedback": {"base_position": _pose_stamped(1.0 + frac * (target["x"] - 1.0),
                                                            1.0 + frac * (target["y"] - 1.0), ros=1)}}})
            if (mode == "drop_once" and self._goal_count == 1) or mode == "drop_forever":
                await self._drop(ws, forever=mode == "drop_forever")
                return
            await asyncio.sleep(self.step_delay)
        if mode == "abort":
            await result(4, "Failed to find a valid plan. Even after executing recovery behaviors.")
        else:
            await result(3, "Goal reached.")
