"""A marked room on disk (objects.json + one sweep directory) and a Chat Completions server on 127.0.0.1."""

from __future__ import annotations

import json
from collections import deque

import numpy as np
import pytest
from pytest_httpserver import HTTPServer
from werkzeug.wrappers import Response

from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint, ViewRef
from ambinav.mapping.sweep import Sweep, View, save_sweep

W, H = 160, 120
# id -> (category, colour, centre, {view: box})
OBJECTS = {
    "chair1": ("chair", "black", (2.0, 1.0), {0: [20, 50, 50, 100]}),
    "chair2": ("chair", "red", (2.0, -1.0), {0: [110, 50, 140, 100]}),
    "chair3": ("chair", "blue", (-2.0, 0.5), {4: [60, 40, 90, 100]}),
    "table1": ("table", "brown", (2.3, 0.0), {0: [55, 70, 105, 110]}),
}


@pytest.fixture(scope="session")
def vlm_room(tmp_path_factory):
    """(objects.json path, sweep directory) of a small room seen from p1 at the origin."""
    root = tmp_path_factory.mktemp("vlm_room")
    K = CameraIntrinsics.from_fov(W, H, np.deg2rad(70))
    pose = Pose2D(0.0, 0.0, 0.0)
    views = []
    for i in range(8):
        rgb = np.full((H, W, 3), 180, np.uint8)
        for k, (_, _, _, boxes) in enumerate(OBJECTS.values()):
            if i in boxes:
                x1, y1, x2, y2 = boxes[i]
                rgb[y1:y2, x1:x2] = (40 * k, 200 - 40 * k, 90)
        views.append(View(i, rgb, np.full((H, W), 2.0, np.float32), K, Pose2D(0.0, 0.0, i * np.pi / 4),
                          CameraMount()))
    sweep_dir = save_sweep(Sweep("p1", pose, views), root / "p1")
    objects = [MapObject(oid, cat, np.array([x, y, 0.4]), np.array([0.5, 0.5, 0.9]), color=col,
                         views=[ViewRef("p1", v, list(map(float, b))) for v, b in boxes.items()])
               for oid, (cat, col, (x, y), boxes) in OBJECTS.items()]
    path = root / "objects.json"
    ObjectMap(objects, [SnapshotPoint("p1", pose)]).save(path)
    return path, sweep_dir


class ChatScript:
    """Scripted answers (one per request) and the JSON body of every request received."""

    def __init__(self):
        self.replies: deque = deque()
        self.requests: list[dict] = []

    def __call__(self, request):
        self.requests.append(request.get_json(silent=True))
        text = self.replies.popleft() if self.replies else None
        body = {"id": "c1", "object": "chat.completion", "created": 1, "model": "test-vlm",
                "choices": [{"index": 0, "finish_reason": "stop",
                             "message": {"role": "assistant", "content": text}}],
                "usage": {"prompt_tokens": 10, "completion_tokens": 5, "total_tokens": 15}}
        return Response(json.dumps(body), content_type="application/json")

    def images(self, i: int) -> list[dict]:
        return [p for m in self.requests[i]["messages"] if isinstance(m["content"], list)
                for p in m["content"] if p["type"] == "image_url"]


@pytest.fixture
def vlm_chat(monkeypatch):
    """(script, model string) of a real Chat Completions server on 127.0.0.1."""
    server = HTTPServer(host="127.0.0.1", threaded=True)
    server.start()
    script = ChatScript()
    server.expect_request("/v1/chat/completions", method="POST").respond_with_handler(script)
    monkeypatch.setenv("AMBINAV_VLM_API_KEY", "sk-test")
    for var in ("AMBINAV_VLM_STRATEGY", "AMBINAV_VLM_DETAIL", "AMBINAV_VLM_SWEEPS", "AMBINAV_VLM_MODEL"):
        monkeypatch.delenv(var, raising=False)
    yield script, f"http://127.0.0.1:{server.port}/v1#test-vlm"
    server.clear()
    server.stop()
