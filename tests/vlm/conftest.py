"""A small marked room and a real Chat Completions server on 127.0.0.1 with scripted answers."""

from __future__ import annotations

import json
import time
from collections import deque

import cv2
import numpy as np
import pytest
from pytest_httpserver import HTTPServer
from werkzeug.wrappers import Response

from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint, ViewRef
from ambinav.mapping.sweep import Sweep, View

W, H = 320, 240
# id -> (category, colour, centre in the map, {view: box})
OBJECTS = {
    "chair1": ("chair", "black", (2.0, 1.0), {0: [40, 100, 100, 200], 1: [250, 100, 300, 200]}),
    "chair2": ("chair", "red", (2.5, 0.2), {0: [150, 110, 200, 200]}),
    "chair3": ("chair", "blue", (0.5, 2.0), {2: [60, 90, 130, 210]}),
    "chair4": ("chair", "black", (-1.0, -1.5), {5: [200, 100, 260, 200]}),
    "table1": ("table", "brown", (2.2, 0.6), {0: [100, 150, 240, 230]}),
    "door1": ("door", "white", (-2.0, 0.0), {4: [100, 20, 200, 230]}),
}


def make_room() -> tuple[ObjectMap, Sweep]:
    rng = np.random.default_rng(5)
    K = CameraIntrinsics.from_fov(W, H, np.deg2rad(70))
    pose = Pose2D(0.0, 0.0, 0.0)
    views = []
    for i in range(8):
        rgb = np.full((H, W, 3), 200, np.uint8) + rng.integers(0, 20, (H, W, 3), dtype=np.uint8)
        for k, (_, _, _, boxes) in enumerate(OBJECTS.values()):
            if i in boxes:
                x1, y1, x2, y2 = boxes[i]
                colour = tuple(int(c) for c in (40 + 35 * k, 200 - 30 * k, 90 + 20 * k))
                cv2.rectangle(rgb, (x1, y1), (x2, y2), colour, -1)
        views.append(View(i, rgb, np.full((H, W), 2.0, np.float32), K,
                          Pose2D(0.0, 0.0, i * np.pi / 4), CameraMount()))
    sweep = Sweep("p1", pose, views)
    objects = [MapObject(oid, cat, np.array([x, y, 0.4]), np.array([0.5, 0.5, 0.9]), color=col,
                         views=[ViewRef("p1", v, list(map(float, b))) for v, b in boxes.items()])
               for oid, (cat, col, (x, y), boxes) in OBJECTS.items()]
    return ObjectMap(objects, [SnapshotPoint("p1", pose)]), sweep


@pytest.fixture(scope="session")
def room():
    return make_room()


def completion(text: str | None, finish_reason: str = "stop", refusal: str | None = None) -> dict:
    return {"id": "chatcmpl-1", "object": "chat.completion", "created": 1, "model": "test-vlm",
            "choices": [{"index": 0, "finish_reason": finish_reason,
                         "message": {"role": "assistant", "content": text, "refusal": refusal}}],
            "usage": {"prompt_tokens": 100, "completion_tokens": 12, "total_tokens": 112}}


def error(status: int, message: str = "boom", headers: dict | None = None) -> Response:
    return Response(json.dumps({"error": {"message": message, "type": "server_error"}}), status=status,
                    headers=headers or {}, content_type="application/json")


class Hang:
    """Answer only after ``seconds`` (a hung server, from the client's point of view)."""

    def __init__(self, seconds: float, text: str = "The chair is labeled as chair1 in the first image."):
        self.seconds, self.text = seconds, text


class ChatScript:
    """Scripted answers, one per request, and every request as received (JSON body + headers)."""

    def __init__(self):
        self.replies: deque = deque()
        self.requests: list[dict] = []

    def add(self, *replies) -> ChatScript:
        self.replies.extend(replies)
        return self

    def __call__(self, request):
        self.requests.append({"json": request.get_json(silent=True), "headers": dict(request.headers),
                              "path": request.path, "t": time.monotonic()})
        if not self.replies:
            return error(500, "unscripted request")
        item = self.replies.popleft()
        if isinstance(item, Hang):
            time.sleep(item.seconds)
            item = item.text
        if isinstance(item, Response):
            return item
        if isinstance(item, str) or item is None:
            item = completion(item)
        if isinstance(item, dict):
            return Response(json.dumps(item), content_type="application/json")
        return Response(item, content_type="application/json")  # raw bytes: broken bodies


@pytest.fixture(scope="session")
def _server():
    server = HTTPServer(host="127.0.0.1", threaded=True)
    server.start()
    yield server
    server.clear()
    if server.is_running():
        server.stop()


@pytest.fixture
def chat(_server, monkeypatch):
    """(script, model string) for a Chat Completions server on 127.0.0.1 with key ``sk-test-123456``."""
    _server.clear()
    script = ChatScript()
    _server.expect_request("/v1/chat/completions", method="POST").respond_with_handler(script)
    monkeypatch.setenv("AMBINAV_VLM_API_KEY", "sk-test-123456")
    return script, f"http://127.0.0.1:{_server.port}/v1#test-vlm"


FAST = {"timeout": 2.0, "retries": 2, "backoff": 0.01, "turn_deadline": 6.0}


class Kit:
    """Helpers for the tests (a fixture, since conftest modules are not importable by name)."""

    completion = staticmethod(completion)
    error = staticmethod(error)
    Hang = Hang
    FAST = FAST
    make_room = staticmethod(make_room)


@pytest.fixture(scope="session")
def kit():
    return Kit
