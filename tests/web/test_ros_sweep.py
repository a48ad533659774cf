"""The console's "new sweep" with a ROS robot: POST /api/sweeps turns the robot over rosbridge
(the fake rosbridge of tests/navigation), records its camera, maps again, and serves the new map."""

from __future__ import annotations

import importlib.util
import math
import time
from pathlib import Path

import numpy as np
import pytest

from ambinav.web.console import ConsoleConfig


def _fake():
    spec = importlib.util.spec_from_file_location(
        "fake_rosbridge", Path(__file__).parents[1] / "navigation" / "fake_rosbridge.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


FAKE = _fake()


@pytest.fixture(scope="module")
def robot_map(rendered_room, tmp_path_factory) -> Path:
    """objects.json of the rendered room's first sweep, as if the robot had recorded it."""
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep

    out = tmp_path_factory.mktemp("robot_map") / "objects.json"
    build_object_map([load_sweep(rendered_room / "render" / "p1")]).save(out)
    return out


def _config(tmp_path, rendered_room, robot_map, port, backend="ros2", **kw) -> ConsoleConfig:
    return ConsoleConfig(data=tmp_path / "ros", backend=backend, rosbridge=f"ws://127.0.0.1:{port}",
                         map_path=robot_map, grid=rendered_room / "render" / "map.yaml",
                         sweeps=[rendered_room / "render" / "p1"], **kw)


def _wait_job(s, jid: str, timeout: float = 60) -> tuple[dict, list[float]]:
    seen = []
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        j = s.client.get(f"/api/jobs/{jid}").json()
        seen.append(j["progress"])
        if j["state"] != "running":
            return j, seen
        time.sleep(0.05)
    raise TimeoutError(f"job {jid} still running: {j}")


@pytest.mark.parametrize("backend", ["ros2", "ros1"])
def test_new_sweep_turns_the_robot_records_and_maps_again(rendered_room, robot_map, tmp_path, serve, backend):
    from ambinav.mapping.sweep import load_sweep

    with FAKE.FakeRosbridge() as bridge:
        s = serve(_config(tmp_path, rendered_room, robot_map, bridge.port, backend, omega=2))
        st = s.wait_ready()
        assert st["sweeps"] is True  # the page shows the button
        before = st["map"]["id"]
        assert s.client.post("/api/sweeps").status_code == 401  # mutating: needs the token
        r = s.client.post("/api/sweeps", headers=s.auth)
        assert r.status_code == 202, r.text
        again = s.client.post("/api/sweeps", headers=s.auth)
        assert again.status_code == 409 and "already running" in again.json()["error"]
        target = next(o["id"] for o in s.client.get("/api/map").json()["objects"])
        m = s.client.post("/api/missions", json={"target": target}, headers=s.auth).json()
        job, seen = _wait_job(s, r.json()["id"])
        assert job["state"] == "done", job["error"]
        assert s.wait_mission(m["id"])["status"] == "succeeded"
        ops = [(x.get("op"), x.get("topic") or x.get("action")) for x in bridge.received]
        last_turn = max(i for i, o in enumerate(ops) if o == ("publish", "/cmd_vel"))
        first_goal = min(i for i, (op, name) in enumerate(ops)
                         if op == "send_action_goal" or name == "/move_base/goal")
        assert first_goal > last_turn  # the mission waited until the robot had finished turning
        assert any(0 < p < 1 for p in seen) and seen == sorted(seen)  # progress went up while it ran
        st = s.client.get("/api/state").json()
        assert st["map"]["id"] != before
        turned = [m["msg"]["angular"]["z"] for m in bridge.ops("publish") if m["topic"] == "/cmd_vel"]
    assert any(w > 0 for w in turned) and turned[-1] == 0.0  # it turned counter-clockwise, then stopped
    views = s.client.get("/api/views").json()
    new = [v for v in views if v["sweep"] != "p1"]
    assert len([v for v in views if v["sweep"] == "p1"]) == 8 and len(new) == 2
    sid = new[0]["sweep"]
    # the recorded sweep is on disk, in the format Level-1 reads, half a turn apart
    mp = s.client.get("/api/map").json()
    assert mp["label"].startswith(f"sweep {sid} at (1.00, 1.00)")
    swept = load_sweep(next((tmp_path / "ros" / "sweeps").glob(f"*-{sid}")))
    yaws = np.unwrap([v.pose.yaw for v in swept.views])
    assert yaws[1] - yaws[0] == pytest.approx(math.pi, abs=0.06)
    assert swept.views[0].rgb.shape == (6, 8, 3) and swept.views[0].depth[0, 0] == pytest.approx(2.0)
    img = s.client.get(f"/api/views/{sid}/1.jpg")
    assert img.status_code == 200 and img.headers["content-type"] == "image/jpeg"


def test_sweep_without_camera_fails_in_one_sentence_and_keeps_the_map(rendered_room, robot_map, tmp_path, serve):
    with FAKE.FakeRosbridge() as bridge:
        bridge.camera = False
        s = serve(_config(tmp_path, rendered_room, robot_map, bridge.port, omega=2))
        before = s.wait_ready()["map"]["id"]
        r = s.client.post("/api/sweeps", headers=s.auth)
        job, _ = _wait_job(s, r.json()["id"])
        assert job["state"] == "failed"
        assert job["error"].startswith("no synchronised RGB + depth within 5 s: nothing on /camera/color/image_raw")
        assert s.client.get("/api/state").json()["map"]["id"] == before


def test_sweep_uses_the_configured_topics_and_mounting(rendered_room, robot_map, tmp_path, serve):
    from ambinav.mapping.sweep import load_sweep

    with FAKE.FakeRosbridge() as bridge:  # the fake robot publishes its depth on /camera/depth/image_raw
        s = serve(_config(tmp_path, rendered_room, robot_map, bridge.port, omega=2, cam_height=0.85,
                          cam_pitch=0.1, capture={"depth_topic": "/camera/depth/image_raw"}))
        s.wait_ready()
        job, _ = _wait_job(s, s.client.post("/api/sweeps", headers=s.auth).json()["id"])
        assert job["state"] == "done", job["error"]
        swept = load_sweep(next((tmp_path / "ros" / "sweeps").glob("*")))
        assert swept.views[0].mount.height == pytest.approx(0.85) and swept.views[0].mount.pitch == pytest.approx(0.1)
    with FAKE.FakeRosbridge() as bridge:  # a topic the robot does not publish: named in the failure
        s = serve(_config(tmp_path / "b", rendered_room, robot_map, bridge.port, omega=2,
                          capture={"depth_topic": "/camera/aligned_depth_to_color/image_raw"}))
        s.wait_ready()
        job, _ = _wait_job(s, s.client.post("/api/sweeps", headers=s.auth).json()["id"])
        assert job["state"] == "failed" and "/camera/aligned_depth_to_color/image_raw" in job["error"], job


def test_robot_sweep_with_sim_perception_is_refused(rendered_room, robot_map, tmp_path, serve):
    with FAKE.FakeRosbridge() as bridge:
        s = serve(_config(tmp_path, rendered_room, robot_map, bridge.port, perception="sim"))
        s.wait_ready()
        r = s.client.post("/api/sweeps", headers=s.auth)
        assert r.status_code == 409 and "--perception ssd" in r.json()["error"]


def test_restart_keeps_the_map_of_the_new_sweep(rendered_room, robot_map, tmp_path, serve):
    with FAKE.FakeRosbridge() as bridge:
        cfg = _config(tmp_path, rendered_room, robot_map, bridge.port, omega=2)
        s = serve(cfg)
        s.wait_ready()
        job, _ = _wait_job(s, s.client.post("/api/sweeps", headers=s.auth).json()["id"])
        assert job["state"] == "done", job["error"]
        swept = s.client.get("/api/state").json()["map"]
        s.close()
        again = serve(cfg)  # the same command line
        st = again.wait_ready()
        assert st["map"] == swept
        assert len(again.client.get("/api/views").json()) == 10
