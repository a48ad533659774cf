"""Fixtures of the console tests: a rendered meeting room (once), and real consoles served by
uvicorn on 127.0.0.1 in a thread."""

from __future__ import annotations

import shutil
import threading
import time
from pathlib import Path

import httpx
import pytest

TOKEN = "test-token-0123456789"


@pytest.fixture(scope="session")
def rendered_room(tmp_path_factory) -> Path:
    """A console data directory whose render is done: meeting-room-1 at 320x240 (copied per console)."""
    from ambinav.web.console import Console, ConsoleConfig

    data = tmp_path_factory.mktemp("rendered")
    con = Console(ConsoleConfig(data=data, perception="sim", width=320, height=240))
    job = con.start(block=True)
    assert job.state == "done", job.error
    con.stop()
    for p in data.glob("console.db*"):
        p.unlink()
    shutil.rmtree(data / "maps", ignore_errors=True)
    return data


class Served:
    """A console app served on 127.0.0.1: ``url``, an httpx ``client`` (no token) and ``auth``."""

    def __init__(self, cfg, token: str = TOKEN):
        import uvicorn

        from ambinav.web.app import create_app

        self.cfg = cfg
        self.app = create_app(cfg, token)
        self.console = self.app.state.console
        self.server = uvicorn.Server(uvicorn.Config(self.app, host="127.0.0.1", port=0, log_level="warning",
                                                    access_log=False))
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            if time.monotonic() > deadline or not self.thread.is_alive():
                raise RuntimeError("uvicorn did not start")
            time.sleep(0.02)
        port = self.server.servers[0].sockets[0].getsockname()[1]
        self.url = f"http://127.0.0.1:{port}"
        self.client = httpx.Client(base_url=self.url, timeout=30)
        self.auth = {"Authorization": f"Bearer {token}"}

    def wait_ready(self, timeout: float = 60) -> dict:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            st = self.client.get("/api/state").json()
            if st["ready"]:
                return st
            job = st.get("job") or {}
            if job.get("state") == "failed":
                raise RuntimeError(job.get("error"))
            time.sleep(0.1)
        raise TimeoutError("the console did not get ready")

    def wait_mission(self, mid: str, timeout: float = 60, status=("succeeded", "failed", "cancelled")) -> dict:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            m = self.client.get(f"/api/missions/{mid}").json()
            if m["status"] in status:
                return m
            time.sleep(0.05)
        raise TimeoutError(f"mission {mid} stayed {m['status']}")

    def close(self) -> None:
        self.client.close()
        self.server.should_exit = True
        self.thread.join(timeout=20)


def console_data(rendered_room: Path, tmp_path: Path) -> Path:
    """A fresh console data directory holding a copy of the rendered room."""
    data = tmp_path / "console"
    shutil.copytree(rendered_room, data)
    return data


@pytest.fixture
def fresh_data(rendered_room, tmp_path) -> Path:
    return console_data(rendered_room, tmp_path)


@pytest.fixture
def token() -> str:
    return TOKEN


@pytest.fixture
def serve():
    """A factory of served consoles, all closed at the end of the test."""
    made = []

    def make(cfg, token: str = TOKEN) -> Served:
        s = Served(cfg, token)
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()


@pytest.fixture(scope="module")
def served(rendered_room, tmp_path_factory):
    """One sim console shared by a module's tests (they leave missions behind; tests allow for that)."""
    from ambinav.web.console import ConsoleConfig

    data = console_data(rendered_room, tmp_path_factory.mktemp("served"))
    s = Served(ConsoleConfig(data=data, perception="sim", width=320, height=240, speed=50))
    s.wait_ready()
    yield s
    s.close()
