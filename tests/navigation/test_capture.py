"""Sweep capture over rosbridge: turn on odometry, grab synchronised RGB + depth, write the sweep."""

import math

import numpy as np
import pytest

from ambinav.errors import InputError
from ambinav.mapping.sweep import load_sweep
from ambinav.navigation.capture import RosbridgeSweepRobot, capture_sweep


def test_capture_sweep_turns_in_steps_and_writes_a_loadable_sweep(fake_bridge, tmp_path):
    with fake_bridge() as b:
        b.turn_gain = 0.9  # the base turns a little slower than commanded, like a real one
        robot = RosbridgeSweepRobot(port=b.port)
        sweep = capture_sweep(robot, tmp_path / "p1", sweep_id="p1", omega=4, settle=0.05, max_turn=2.5)
        robot.close()
    back = load_sweep(tmp_path / "p1")
    assert back.id == "p1" and len(back.views) == 4 and not back.warnings
    yaws = [v.pose.yaw for v in back.views]
    steps = np.diff(np.unwrap(yaws))
    assert steps == pytest.approx([math.pi / 2] * 3, abs=0.06)
    # the image of each view was taken at that view's heading (the fake camera paints it in red)
    for v in back.views:  # the fake's heading runs 0..270 deg here, painted modulo 256
        expected = (math.degrees(v.pose.yaw) % 360) % 256
        assert abs(int(v.rgb[0, 0, 0]) - expected) < 6
    assert back.views[0].depth[0, 0] == pytest.approx(2.0)
    assert back.intrinsics.fx == 5.0 and back.intrinsics.cx == 4.0
    twists = [m for m in b.ops("publish") if m["topic"] == "/cmd_vel"]
    assert twists[-1]["msg"] == {"linear": {"x": 0.0, "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}
    assert sweep.path == tmp_path / "p1"


def test_capture_without_camera_or_turning_fails_clearly(fake_bridge, tmp_path):
    with fake_bridge() as b:
        b.camera = False
        robot = RosbridgeSweepRobot(port=b.port)
        with pytest.raises(InputError, match="no synchronised RGB \\+ depth within 1 s: nothing on /camera/color"):
            capture_sweep(robot, tmp_path / "p1", omega=2, grab_timeout=1.0)
        b.camera, b.turn_gain = True, 0.0  # a stuck base
        with pytest.raises(InputError, match="did not turn by 180 deg within 1 s"):
            capture_sweep(robot, tmp_path / "p2", omega=2, turn_timeout=1.0)
        robot.close()


def test_capture_with_nav2_spin(fake_bridge, tmp_path):
    with fake_bridge() as b:
        robot = RosbridgeSweepRobot(port=b.port, turn="spin")
        capture_sweep(robot, tmp_path / "p1", omega=4, settle=0.05)
        robot.close()
    spins = [m for m in b.ops("send_action_goal") if m["action"] == "/spin"]
    assert len(spins) == 3 and spins[0]["action_type"] == "nav2_msgs/action/Spin"
    assert spins[0]["args"]["target_yaw"] == pytest.approx(math.pi / 2)
    assert not [m for m in b.ops("publish") if m["topic"] == "/cmd_vel" and m["msg"]["angular"]["z"] != 0]
    yaws = np.unwrap([v.pose.yaw for v in load_sweep(tmp_path / "p1").views])
    assert np.diff(yaws) == pytest.approx([math.pi / 2] * 3, abs=0.06)
