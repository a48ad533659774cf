"""``ambinav serve`` as a user starts it: the real command in a subprocess."""

from __future__ import annotations

import os
import re
import socket
import subprocess
import sys
import time

import httpx


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_serve_prints_a_token_and_never_logs_it(rendered_room, tmp_path):
    import shutil

    data = tmp_path / "console"
    shutil.copytree(rendered_room, data)
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if k != "AMBINAV_TOKEN"}
    log = open(tmp_path / "serve.log", "w+")
    p = subprocess.Popen([sys.executable, "-m", "ambinav.cli", "serve", "--port", str(port), "--data", str(data),
                          "--perception", "sim"], stdout=log, stderr=subprocess.STDOUT, env=env)
    try:
        url = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + 60
        token = None
        while time.monotonic() < deadline:
            text = (tmp_path / "serve.log").read_text()
            m = re.search(r"#token=([\w-]+)", text)
            if m:
                token = m.group(1)
                try:
                    if httpx.get(f"{url}/api/state", timeout=2).json()["ready"]:
                        break
                except httpx.HTTPError:
                    pass
            time.sleep(0.2)
        assert token and len(token) >= 24
        auth = {"Authorization": f"Bearer {token}"}
        assert httpx.post(f"{url}/api/dialogues", timeout=10).status_code == 401
        did = httpx.post(f"{url}/api/dialogues", headers=auth, timeout=10).json()["id"]
        r = httpx.post(f"{url}/api/dialogues/{did}/turns", json={"text": "Please go to the chair."}, headers=auth,
                       timeout=30)
        assert r.status_code == 200
        assert token not in httpx.get(url, timeout=10).text
    finally:
        p.terminate()
        p.wait(timeout=20)
    text = (tmp_path / "serve.log").read_text()
    assert text.count(token) == 2, text  # printed once at start (address and plain), never again


def test_serve_refuses_bad_options_in_one_line(tmp_path):
    for args, words in ((["--backend", "ros3"], "--backend"), (["--backend", "ros2"], "--map"),
                        (["--speed", "-1"], "--speed"), (["--port", "70000"], "--port"),
                        (["--port", "99999"], "--port"), (["--port", "0"], "--port"),
                        (["--host", "no.such.host.invalid"], "--host"),
                        (["--omega", "0"], "--omega"), (["--turn", "twirl"], "--turn"), (["--pitch", "3"], "--pitch"),
                        (["--cam-height", "-1"], "--cam-height"), (["--max-turn", "0"], "--max-turn"), (["--host", "10.255.255.254"], "--host")):
        p = subprocess.run([sys.executable, "-m", "ambinav.cli", "serve", "--data", str(tmp_path), *args],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 2, p.stderr
        last = p.stderr.strip().splitlines()[-1]
        assert last.startswith("error: ") and words in last and "Traceback" not in p.stderr


def test_serve_refuses_a_port_in_use_in_one_line(tmp_path):
    with socket.socket() as held:
        held.bind(("127.0.0.1", 0))
        held.listen()
        port = held.getsockname()[1]
        p = subprocess.run([sys.executable, "-m", "ambinav.cli", "serve", "--data", str(tmp_path), "--port", str(port)],
                           capture_output=True, text=True, timeout=60)
    assert p.returncode == 2, p.stderr
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ") and "already in use" in last and str(port) in last
    assert "Traceback" not in p.stderr and "token" not in p.stderr
