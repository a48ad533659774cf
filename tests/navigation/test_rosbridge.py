"""The ros2 and ros1 navigators against a fake rosbridge server on 127.0.0.1."""

import math
import threading
import time

import pytest

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D
from ambinav.navigation.base import make_navigator
from ambinav.navigation.ros.convert import NAV2_ACTION_TYPE

GOAL = Pose2D(3.2, 4.6, -math.pi / 2)
FAST = {"connect_timeout": 3.0, "confirm_timeout": 1.0, "reconnect_timeout": 3.0, "cancel_timeout": 2.0,
        "backoff": (0.1, 0.4)}


def _nav(kind, bridge, **kw):
    return make_navigator(kind, host="127.0.0.1", port=bridge.port, **{**FAST, **kw})


def test_ros2_goal_message_feedback_and_success(fake_bridge):
    with fake_bridge(nav2="succeed") as b:
        nav = _nav("ros2", b)
        seen = []
        r = nav.navigate(GOAL, feedback=seen.append)
        nav.close()
    assert r.status == "succeeded", r.reason
    assert r.details["ros_status"] == "SUCCEEDED" and r.details["sends"] == 1
    (goal,) = b.ops("send_action_goal")
    assert set(goal) == {"op", "id", "action", "action_type", "args", "feedback"}
    assert goal["action"] == "/navigate_to_pose" and goal["action_type"] == NAV2_ACTION_TYPE
    assert goal["feedback"] is True
    args = goal["args"]
    assert args["behavior_tree"] == ""
    assert args["pose"]["header"]["frame_id"] == "map"
    assert set(args["pose"]["header"]["stamp"]) == {"sec", "nanosec"}  # ROS 2 header, no seq
    assert "seq" not in args["pose"]["header"]
    pos, q = args["pose"]["pose"]["position"], args["pose"]["pose"]["orientation"]
    assert (pos["x"], pos["y"], pos["z"]) == (3.2, 4.6, 0.0)
    assert q["z"] == pytest.approx(math.sin(-math.pi / 4)) and q["w"] == pytest.approx(math.cos(-math.pi / 4))
    assert len(seen) == 3 and seen[-1]["distance_remaining"] == pytest.approx(0.0)
    assert seen[-1]["pose"][:2] == pytest.approx([3.2, 4.6])
    (sub,) = [m for m in b.ops("subscribe") if m["topic"] == "/amcl_pose"]
    assert sub["type"] == "geometry_msgs/PoseWithCovarianceStamped"
    assert r.pose is not None


def test_ros2_abort_reports_the_nav2_error_code(fake_bridge):
    with fake_bridge(nav2="abort") as b:
        nav = _nav("ros2", b)
        r = nav.navigate(GOAL)
        nav.close()
    assert r.status == "failed"
    assert r.reason == "Nav2 aborted the goal: error 9003 (TIMEOUT): Navigation timed out in the controller."
    assert r.details["error_code"] == 9003


def test_ros2_refused_action_type_is_a_clear_failure(fake_bridge):
    with fake_bridge() as b:
        nav = _nav("ros2", b, action_type="nav2_msgs/action/NavigateToPoze")
        r = nav.navigate(GOAL)
        nav.close()
    assert r.status == "failed"
    assert "rosbridge refused the nav2_msgs/action/NavigateToPoze goal on /navigate_to_pose" in r.reason
    assert "Unable to import action type" in r.reason


def test_ros2_cancel_sends_cancel_action_goal(fake_bridge):
    with fake_bridge(nav2="hang") as b:
        nav = _nav("ros2", b)
        cancel = threading.Event()
        threading.Timer(0.4, cancel.set).start()
        r = nav.navigate(GOAL, cancel=cancel)
        nav.close()
    assert r.status == "cancelled" and r.reason == "Nav2 cancelled the goal."
    (goal,) = b.ops("send_action_goal")
    (c,) = b.ops("cancel_action_goal")
    assert c == {"op": "cancel_action_goal", "id": goal["id"], "action": "/navigate_to_pose"}


def test_ros2_unconfirmed_goal_fails(fake_bridge):
    with fake_bridge(nav2="silent") as b:
        nav = _nav("ros2", b)
        r = nav.navigate(GOAL)
        nav.close()
    assert r.status == "failed" and "not confirmed within 1 s" in r.reason
    assert len(b.ops("cancel_action_goal")) == 1  # the unconfirmed goal is cancelled, not left behind


def test_ros2_connection_drop_reconnects_and_resends(fake_bridge):
    with fake_bridge(nav2="drop_once") as b:
        nav = _nav("ros2", b)
        r = nav.navigate(GOAL)
        nav.close()
    assert r.status == "succeeded", r.reason
    assert r.details["sends"] == 2 and b.connections >= 2
    first, second = b.ops("send_action_goal")
    assert first["args"]["pose"]["pose"] == second["args"]["pose"]["pose"]


def test_ros2_connection_lost_for_good_fails_with_a_reason(fake_bridge):
    with fake_bridge(nav2="drop_forever") as b:
        nav = _nav("ros2", b, reconnect_timeout=1.0)
        t0 = time.monotonic()
        r = nav.navigate(GOAL)
        nav.close()
    assert r.status == "failed"
    assert "could not reconnect within 1 s; the goal could not be confirmed" in r.reason
    assert time.monotonic() - t0 < 8


def test_no_rosbridge_at_all():
    nav = make_navigator("ros2", host="127.0.0.1", port=9, **{**FAST, "connect_timeout": 0.5})
    r = nav.navigate(GOAL)
    nav.close()
    assert r.status == "failed" and r.reason.startswith("cannot reach rosbridge at ws://127.0.0.1:9")


def test_ros1_move_base_goal_and_success(fake_bridge):
    with fake_bridge(move_base="succeed") as b:
        nav = _nav("ros1", b)
        seen = []
        r = nav.navigate(GOAL, feedback=seen.append)
        nav.close()
    assert r.status == "succeeded", r.reason
    adv = {m["topic"]: m["type"] for m in b.ops("advertise")}
    assert adv == {"/move_base/goal": "move_base_msgs/MoveBaseActionGoal", "/move_base/cancel": "actionlib_msgs/GoalID"}
    subs = {m["topic"]: m["type"] for m in b.ops("subscribe")}
    assert subs["/move_base/status"] == "actionlib_msgs/GoalStatusArray"
    assert subs["/move_base/result"] == "move_base_msgs/MoveBaseActionResult"
    (pub,) = [m for m in b.ops("publish") if m["topic"] == "/move_base/goal"]
    target = pub["msg"]["goal"]["target_pose"]
    assert set(target["header"]) == {"seq", "stamp", "frame_id"}
    assert set(target["header"]["stamp"]) == {"secs", "nsecs"}  # ROS 1 header
    assert target["header"]["frame_id"] == "map"
    assert target["pose"]["position"] == {"x": 3.2, "y": 4.6, "z": 0.0}
    assert pub["msg"]["goal_id"]["id"].startswith("goal_")
    assert seen and seen[-1]["pose"][:2] == pytest.approx([3.2, 4.6])


@pytest.mark.parametrize(("mode", "status", "text"), [
    ("reject", "failed", "move_base rejected the goal: This goal was rejected because the target pose is in an obstacle."),
    ("abort", "failed", "move_base ended the goal with status ABORTED: Failed to find a valid plan."),
])
def test_ros1_refusals(fake_bridge, mode, status, text):
    with fake_bridge(move_base=mode) as b:
        nav = _nav("ros1", b)
        r = nav.navigate(GOAL)
        nav.close()
    assert r.status == status and r.reason.startswith(text)


def test_ros1_cancel_publishes_the_goal_id(fake_bridge):
    with fake_bridge(move_base="hang") as b:
        nav = _nav("ros1", b)
        cancel = threading.Event()
        threading.Timer(0.4, cancel.set).start()
        r = nav.navigate(GOAL, cancel=cancel)
        nav.close()
    assert r.status == "cancelled" and "preempted" in r.reason
    (goal,) = [m for m in b.ops("publish") if m["topic"] == "/move_base/goal"]
    (c,) = [m for m in b.ops("publish") if m["topic"] == "/move_base/cancel"]
    assert c["msg"] == {"id": goal["msg"]["goal_id"]["id"]}


def test_ros1_connection_drop_reconnects_and_resends(fake_bridge):
    with fake_bridge(move_base="drop_once") as b:
        nav = _nav("ros1", b)
        r = nav.navigate(GOAL)
        nav.close()
    assert r.status == "succeeded", r.reason
    goals = [m for m in b.ops("publish") if m["topic"] == "/move_base/goal"]
    assert len(goals) == 2 and goals[0]["msg"]["goal_id"]["id"] != goals[1]["msg"]["goal_id"]["id"]
    assert goals[0]["msg"]["goal"] == goals[1]["msg"]["goal"] or (
        goals[0]["msg"]["goal"]["target_pose"]["pose"] == goals[1]["msg"]["goal"]["target_pose"]["pose"])


def test_fetch_the_robots_map(fake_bridge):
    with fake_bridge() as b:
        nav = _nav("ros2", b)
        grid = nav.fetch_map()
        with pytest.raises(InputError, match="nothing on /no_map"):
            nav.fetch_map("/no_map", timeout=0.3)
        nav.close()
    assert grid.shape == (2, 3) and grid.origin == pytest.approx((-1.0, -0.5, 0.0))
    assert grid.data[0, 2] == 100 and grid.data[1, 0] == -1
