"""The console's JSON API over real HTTP: tokens, limits, file routes, dialogues to missions,
sweeps, persistence across a restart, and the ROS 2 backend against a fake rosbridge."""

from __future__ import annotations

import math
import time

import cv2
import numpy as np
import pytest

from ambinav.web.console import ConsoleConfig


def test_reads_are_open_writes_need_the_token(served, token):
    c = served.client
    assert c.get("/api/state").status_code == 200
    assert c.get("/api/map").status_code == 200
    for method, path in (("POST", "/api/dialogues"), ("POST", "/api/sweeps"), ("DELETE", "/api/missions/m1"),
                         ("POST", "/api/missions")):
        r = c.request(method, path, json={"target": "chair1"})
        assert r.status_code == 401, (method, path)
        assert "token" in r.json()["error"]
        r = c.request(method, path, json={"target": "chair1"}, headers={"Authorization": "Bearer wrong-token-xyz"})
        assert r.status_code == 401
        r = c.request(method, path, json={"target": "chair1"}, headers={"Authorization": token})  # no scheme
        assert r.status_code == 401
    r = c.post("/api/dialogues", headers=served.auth)
    assert r.status_code == 201 and r.json()["id"].startswith("d")
    # open reads answer loopback names only: a rebinding page under another name gets nothing
    assert c.get("/api/state", headers={"Host": "attacker.example"}).status_code == 400
    assert c.get("/api/state", headers={"Host": "localhost:8000"}).status_code == 200


def test_openapi_and_page_hold_no_secret(served, token):
    c = served.client
    doc = c.get("/openapi.json").json()
    for p in ("/api/state", "/api/map", "/api/dialogues/{dialogue_id}/turns", "/api/missions", "/api/sweeps"):
        assert p in doc["paths"]
    page = c.get("/")
    assert page.status_code == 200 and "ambinav console" in page.text
    assert page.headers["content-security-policy"].startswith("default-src 'self'")
    for path in ("/", "/static/app.js", "/static/style.css", "/api/state", "/api/map", "/openapi.json"):
        assert token not in c.get(path).text


def test_body_and_text_limits(served):
    c = served.client
    r = c.post("/api/dialogues", content=b"x" * 20000, headers={**served.auth, "Content-Type": "application/json"})
    assert r.status_code == 413 and "larger than" in r.json()["error"]

    def chunks():  # no Content-Length: streamed chunked, counted as it arrives
        for _ in range(40):
            yield b"y" * 1024

    r = c.post("/api/missions", content=chunks(), headers={**served.auth, "Content-Type": "application/json"})
    assert r.status_code == 413
    did = c.post("/api/dialogues", headers=served.auth).json()["id"]
    r = c.post(f"/api/dialogues/{did}/turns", json={"text": "go to the chair " * 40}, headers=served.auth)
    assert r.status_code == 422 and r.json()["error"].startswith("text:")
    r = c.post(f"/api/dialogues/{did}/turns", content=b"{not json", headers={**served.auth, "Content-Type": "application/json"})
    assert r.status_code == 422 and "error" in r.json()
    r = c.get("/api/views/p1/0.jpg", params={"highlight": "a," * 3000})
    assert r.status_code == 422


@pytest.mark.parametrize("path", [
    "/static/..%2F..%2F..%2Fetc%2Fpasswd", "/static/%2e%2e%2fconsole.py", "/static/console.py",
    "/api/views/..%2F..%2Fetc/0.jpg", "/api/views/%2e%2e/0.jpg", "/api/views/p1/99.jpg", "/api/views/p1/-1.jpg",
    "/static/app.js%00.html", "/api/dialogues/..%2F1", "/api/missions/..%2Fm1",
])
def test_no_path_traversal(served, path):
    r = served.client.get(path)
    assert r.status_code in (404, 422), path
    assert b"root:" not in r.content and b"def " not in r.content


def test_views_are_marked_and_highlighted(served):
    c = served.client
    views = c.get("/api/views").json()
    assert len(views) == 8 and {v["sweep"] for v in views} == {"p1"}
    v = max(views, key=lambda v: len(v["objects"]))
    plain = cv2.imdecode(np.frombuffer(c.get(f"/api/views/p1/{v['view']}.jpg").content, np.uint8), cv2.IMREAD_COLOR)
    one = v["objects"][0]
    hl = c.get(f"/api/views/p1/{v['view']}.jpg", params={"highlight": one, "width": 160})
    assert hl.headers["content-type"] == "image/jpeg"
    small = cv2.imdecode(np.frombuffer(hl.content, np.uint8), cv2.IMREAD_COLOR)
    assert plain.shape[:2] == (240, 320) and small.shape[:2] == (120, 160)
    grid = c.get("/api/map/grid.png")
    assert grid.headers["content-type"] == "image/png"
    m = c.get("/api/map").json()
    assert m["grid"]["width"] > 10 and all(len(o["footprint"]) >= 3 and o["rgb"].startswith("#") for o in m["objects"])


def _talk_to_target(served, pick: int = 0) -> tuple[str, dict]:
    """Open a dialogue about a chair and answer the robot's questions with choice ``pick``
    (then the first)."""
    c = served.client
    did = c.post("/api/dialogues", headers=served.auth).json()["id"]
    out = c.post(f"/api/dialogues/{did}/turns", json={"text": "Please go to the chair."}, headers=served.auth).json()
    res = out["resolution"]
    assert len(res["candidates"]) > 1 and res["question"] and res["choices"]
    for k in range(4):
        if out["target"]:
            break
        choices = out["resolution"].get("choices")
        if choices:
            text = choices[min(pick, len(choices) - 1) if k == 0 else 0]["label"]
        else:  # the robot asks for a position or the label
            cands = out["resolution"]["candidates"]
            text = f"I mean {cands[min(pick, len(cands) - 1)]}."
        out = c.post(f"/api/dialogues/{did}/turns", json={"text": text}, headers=served.auth).json()
    assert out["target"] and out["mission"], out
    return did, out


def _drive_somewhere(served) -> tuple[str, dict, dict]:
    """Dialogues until one's mission succeeds (the sim navigator may fail a goal near an
    obstacle the map missed; that is its own test's business): (dialogue, turn, mission)."""
    reasons = []
    for pick in range(4):
        did, out = _talk_to_target(served, pick)
        m = served.wait_mission(out["mission"])
        if m["status"] == "succeeded":
            return did, out, m
        assert m["status"] == "failed" and m["reason"], m  # a failure says why
        reasons.append(m["reason"])
    raise AssertionError(f"no mission succeeded: {reasons}")


def test_dialogue_queues_a_mission_that_drives_there(served):
    did, out, m = _drive_somewhere(served)
    assert f"Mission {out['mission']} queued" in out["resolution"]["reply"]
    assert m["target"] == out["target"] and m["extra"]["dialogue"] == did
    assert [e["status"] for e in m["events"]][:3] == ["pending", "scheduled", "active"]
    robot = served.client.get("/api/state").json()["robot"]
    gx, gy, _ = m["goal"]
    assert math.hypot(robot["pose"][0] - gx, robot["pose"][1] - gy) < 0.15
    assert len(robot["planned"]) >= 2 and len(robot["driven"]) >= 2
    d = served.client.get(f"/api/dialogues/{did}").json()
    assert d["target"] == out["target"] and d["mission"] == out["mission"] and len(d["turns"]) >= 2
    # again to where it stands: no motion at all (an infinite clearance), still valid JSON
    again = served.client.post("/api/missions", json={"target": out["target"]}, headers=served.auth).json()
    assert served.wait_mission(again["id"])["status"] == "succeeded"
    assert served.client.get("/api/state").status_code == 200


def test_missions_queue_and_cancel(served):
    c = served.client
    target = c.get("/api/map").json()["objects"][0]["id"]
    r = c.post("/api/missions", json={"target": target, "time": "in 10 minutes"}, headers=served.auth)
    assert r.status_code == 201, r.text
    m = r.json()
    assert m["status"] == "scheduled" and m["time"]
    assert any(x["id"] == m["id"] for x in c.get("/api/missions").json())
    r = c.delete(f"/api/missions/{m['id']}", headers=served.auth)
    assert r.status_code == 200 and r.json()["status"] == "cancelled"
    r = c.delete(f"/api/missions/{m['id']}", headers=served.auth)
    assert r.status_code == 400 and "already cancelled" in r.json()["error"]


@pytest.mark.parametrize("body, code, words", [
    ({"target": "no-such-thing"}, 404, "no object 'no-such-thing'"),
    ({"target": "chair1", "time": "yesterday at noon"}, 400, "in the past"),
    ({"target": "chair1", "time": "whenever the moon is blue"}, 400, "could not understand the time"),
    ({"target": "chair1", "action": "dance"}, 422, "action"),
    ({"target": ""}, 422, "target"),
    ({"target": "chair1", "priority": "high"}, 422, "priority"),
])
def test_bad_missions_get_one_sentence(served, body, code, words):
    r = served.client.post("/api/missions", json=body, headers=served.auth)
    assert r.status_code == code, r.text
    assert words in r.json()["error"]


def test_unknown_ids_are_404(served):
    c = served.client
    assert c.get("/api/dialogues/d999999").status_code == 404
    assert c.get("/api/missions/m999999").status_code == 404
    assert c.get("/api/jobs/j999").status_code == 404
    r = c.post("/api/dialogues/nope/turns", json={"text": "hi"}, headers=served.auth)
    assert r.status_code == 404 and "no dialogue" in r.json()["error"]


def test_a_sweep_maps_again_with_progress(served):
    c = served.client
    before = c.get("/api/state").json()["map"]["id"]
    r = c.post("/api/sweeps", headers=served.auth)
    assert r.status_code == 202
    job = r.json()
    seen = set()
    for _ in range(600):
        job = c.get(f"/api/jobs/{job['id']}").json()
        seen.add(round(job["progress"], 1))
        if job["state"] != "running":
            break
        time.sleep(0.05)
    assert job["state"] == "done", job["error"]
    assert len(seen) >= 3  # progress was reported along the way
    st = c.get("/api/state").json()
    assert st["map"]["id"] > before
    sweeps = {v["sweep"] for v in c.get("/api/views").json()}
    assert sweeps == {"p1", "s2"}
    # the dialogue of the old map is refused on the new one, in words
    old = [d for d in c.get("/api/dialogues").json() if d["map"] == before]
    if old:
        r = c.post(f"/api/dialogues/{old[0]['id']}/turns", json={"text": "The left one."}, headers=served.auth)
        assert r.status_code == 409 and "new request" in r.json()["error"]


def test_restart_shows_the_same_state(fresh_data, serve):
    data = fresh_data
    cfg = dict(data=data, perception="sim", width=320, height=240, speed=50)
    a = serve(ConsoleConfig(**cfg))
    a.wait_ready()
    did, out, _ = _drive_somewhere(a)
    later = a.client.post("/api/missions", json={"target": out["target"], "time": "in 2 hours"}, headers=a.auth).json()
    state_a = a.client.get("/api/state").json()
    dialogue_a = a.client.get(f"/api/dialogues/{did}").json()
    a.close()

    b = serve(ConsoleConfig(**cfg))
    state_b = b.wait_ready()
    assert state_b["map"] == state_a["map"]
    assert state_b["robot"]["pose"] == pytest.approx(state_a["robot"]["pose"], abs=1e-3)
    ids = {m["id"]: m["status"] for m in state_b["missions"]}
    assert ids[out["mission"]] == "succeeded" and ids[later["id"]] == "scheduled"
    assert b.client.get(f"/api/dialogues/{did}").json()["transcript"] == dialogue_a["transcript"]
    # the dialogue goes on after the restart (its turns are replayed)
    r = b.client.post(f"/api/dialogues/{did}/turns", json={"text": "Yes, that one."}, headers=b.auth)
    assert r.status_code == 200 and r.json()["turn"] == len(dialogue_a["turns"]) + 1


def test_exposed_console_needs_the_token_for_reads(fresh_data, serve):
    s = serve(ConsoleConfig(data=fresh_data, perception="sim", width=320, height=240,
                            host="0.0.0.0"))
    assert s.client.get("/api/state").status_code == 401
    assert s.client.get("/openapi.json").status_code == 401
    assert s.client.get("/").status_code == 200  # the page itself, to type the token into
    assert s.client.get("/api/state", headers=s.auth).status_code == 200


@pytest.mark.parametrize("backend", ["ros2", "ros1"])
def test_ros_backends_through_rosbridge(rendered_room, tmp_path, serve, backend):
    """A mission goes to the robot as a Nav2 NavigateToPose (ros2) or move_base (ros1) goal over rosbridge."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "fake_rosbridge", Path(__file__).parents[1] / "navigation" / "fake_rosbridge.py")
    fake = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fake)
    from ambinav.mapping.level1 import build_object_map
    from ambinav.mapping.sweep import load_sweep

    omap = build_object_map([load_sweep(rendered_room / "render" / "p1")])
    omap.save(tmp_path / "objects.json")
    with fake.FakeRosbridge(nav2="succeed", move_base="succeed") as bridge:
        s = serve(ConsoleConfig(data=tmp_path / "ros", backend=backend, rosbridge=f"ws://127.0.0.1:{bridge.port}",
                                map_path=tmp_path / "objects.json", grid=rendered_room / "render" / "map.yaml",
                                sweeps=[rendered_room / "render" / "p1"]))
        st = s.wait_ready()
        assert st["backend"] == backend and st["sweeps"]  # a new sweep: tests/web/test_ros_sweep.py
        assert len(s.client.get("/api/views").json()) == 8  # the robot's sweep, for the marked views
        target = next(o.id for o in omap.objects if o.category == "chair")
        m = s.client.post("/api/missions", json={"target": target}, headers=s.auth).json()
        done = s.wait_mission(m["id"])
        assert done["status"] == "succeeded", done["reason"]
        assert bridge.goals, "no goal reached the fake rosbridge"


def test_config_errors_are_sentences():
    from ambinav.errors import InputError

    for kwargs, words in (({"backend": "ros3"}, "--backend"), ({"speed": 0}, "--speed"),
                          ({"backend": "ros2"}, "--map"), ({"perception": "yolo"}, "--perception"),
                          ({"resolver": "oracle"}, "--resolver")):
        with pytest.raises(InputError, match=words):
            ConsoleConfig(**kwargs)


def test_a_correction_moves_the_mission(served):
    """A later mission ('in 10 minutes') waits in the queue; 'I mean X' cancels it and queues X."""
    c = served.client
    did = c.post("/api/dialogues", headers=served.auth).json()["id"]
    out = c.post(f"/api/dialogues/{did}/turns", json={"text": "Please go to the chair in 10 minutes."},
                 headers=served.auth).json()
    cands = out["resolution"]["candidates"]
    assert len(cands) > 1
    first, other = cands[0], cands[1]
    out = c.post(f"/api/dialogues/{did}/turns", json={"text": f"I mean {first}."}, headers=served.auth).json()
    assert out["target"] == first and out["mission"]
    m1 = c.get(f"/api/missions/{out['mission']}").json()
    assert m1["status"] == "scheduled" and m1["time"] is not None
    out2 = c.post(f"/api/dialogues/{did}/turns", json={"text": f"I mean {other}."}, headers=served.auth).json()
    assert out2["target"] == other and out2["mission"] != m1["id"]
    assert c.get(f"/api/missions/{m1['id']}").json()["status"] == "cancelled"
    m2 = c.get(f"/api/missions/{out2['mission']}").json()
    assert m2["target"] == other and m2["status"] == "scheduled"
    c.delete(f"/api/missions/{m2['id']}", headers=served.auth)


def test_watch_and_stop_an_active_mission(fresh_data, serve):
    """At real-time speed the robot's progress shows while it drives, and Stop ends it there."""
    s = serve(ConsoleConfig(data=fresh_data, perception="sim", width=320, height=240, speed=1))
    st = s.wait_ready()
    x, y = st["robot"]["pose"][:2]
    objs = s.client.get("/api/map").json()["objects"]
    far = max((o for o in objs if o["category"] in ("chair", "table", "sofa", "cabinet")),
              key=lambda o: math.hypot(o["center"][0] - x, o["center"][1] - y))
    m = s.client.post("/api/missions", json={"target": far["id"]}, headers=s.auth).json()
    s.wait_mission(m["id"], status=("active",), timeout=30)
    seen = []
    for _ in range(60):
        robot = s.client.get("/api/state").json()["robot"]
        if robot["remaining"] is not None and len(robot["driven"]) >= 2:
            seen.append(robot["remaining"])
        if len(set(seen)) >= 2:
            break
        time.sleep(0.1)
    assert len(set(seen)) >= 2 and seen[-1] < seen[0]  # it gets closer, and the page can show it
    r = s.client.delete(f"/api/missions/{m['id']}", headers=s.auth)
    assert r.status_code == 200
    done = s.wait_mission(m["id"], timeout=30)
    assert done["status"] == "cancelled" and "cancel" in done["reason"]
    robot = s.client.get("/api/state").json()["robot"]
    assert not robot["moving"]
    gx, gy, _ = done["goal"]
    assert math.hypot(robot["pose"][0] - gx, robot["pose"][1] - gy) > 0.2  # it stopped on the way
