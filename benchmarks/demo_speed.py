"""How long ``ambinav demo`` takes, stage by stage (target: <= 60 s after set-up), and the
console's API latency while it runs.

    .venv/bin/python benchmarks/demo_speed.py [--json] [--seeds 0 1 2] [--requests 50]

For each seed: the whole demo in a fresh directory (generate, render 640x480, Level-1 with
ssd + depth, dialogue, mission, plan, drive, report), whether the robot arrived and in how
many turns. Then one console on the first seed's render (uvicorn on 127.0.0.1): the median
and 95th percentile of ``GET /api/state``, ``POST .../turns`` and a marked view.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import tempfile
import threading
import time
from pathlib import Path

import httpx

from ambinav.web.demo import run_demo


def console_latency(n: int) -> dict:
    import uvicorn

    from ambinav.web.app import create_app
    from ambinav.web.console import ConsoleConfig

    data = Path(tempfile.mkdtemp(prefix="ambinav-bench-console-"))
    token = "bench-token-0123456789"
    app = create_app(ConsoleConfig(data=data, speed=100), token)
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=0, log_level="warning", access_log=False))
    t = threading.Thread(target=server.run, daemon=True)
    t0 = time.perf_counter()
    t.start()
    while not server.started:
        time.sleep(0.02)
    url = f"http://127.0.0.1:{server.servers[0].sockets[0].getsockname()[1]}"
    auth = {"Authorization": f"Bearer {token}"}
    out: dict = {}
    with httpx.Client(base_url=url, timeout=60) as c:
        while not c.get("/api/state").json()["ready"]:
            time.sleep(0.05)
        out["start_up_s"] = round(time.perf_counter() - t0, 2)
        did = c.post("/api/dialogues", headers=auth).json()["id"]
        view = c.get("/api/views").json()[0]
        for name, call in (("state", lambda: c.get("/api/state")),
                           ("turn", lambda: c.post(f"/api/dialogues/{did}/turns", json={"text": "Please go to the table."},
                                                   headers=auth)),
                           ("view", lambda: c.get(f"/api/views/{view['sweep']}/{view['view']}.jpg?width=480&shown=240"))):
            ms = []
            for _ in range(n):
                s = time.perf_counter()
                call().raise_for_status()
                ms.append(1000 * (time.perf_counter() - s))
            ms.sort()
            out[name] = {"median_ms": round(statistics.median(ms), 1), "p95_ms": round(ms[int(0.95 * (len(ms) - 1))], 1)}
    server.should_exit = True
    t.join(10)
    shutil.rmtree(data, ignore_errors=True)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="Print one JSON object.")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--requests", type=int, default=50, help="Requests per API call timed.")
    args = ap.parse_args()
    runs = []
    for seed in args.seeds:
        out = Path(tempfile.mkdtemp(prefix=f"ambinav-bench-demo-{seed}-"))
        s = run_demo(out, seed=seed)
        runs.append({"seed": seed, "arrived": s["arrived"], "turns": s["turns"], "target": s["target"],
                     "scene_target": s["scene_target"], "distance_to_goal": s["distance_to_goal"],
                     "objects": s["objects"], "timings": s["timings"]})
        shutil.rmtree(out, ignore_errors=True)
    api = console_latency(args.requests)
    result = {"demo": runs, "worst_total_s": max(r["timings"]["total"] for r in runs), "target_s": 60,
              "arrived": sum(r["arrived"] for r in runs), "console": api}
    if args.json:
        print(json.dumps(result))
        return
    for r in runs:
        t = r["timings"]
        print(f"seed {r['seed']}: total {t['total']:.1f} s (render {t['render']:.1f}, map {t['map']:.1f}, dialogue "
              f"{t['dialogue']:.2f}, drive {t['drive']:.2f}) -> {r['target']} ({r['scene_target']}), arrived "
              f"{r['arrived']} {r['distance_to_goal']:.2f} m, {r['turns']} turns, {r['objects']} objects")
    print(f"worst total {result['worst_total_s']:.1f} s (target <= 60 s); arrived {result['arrived']}/{len(runs)}")
    print(f"console start-up {api['start_up_s']} s; " + "; ".join(
        f"{k} {v['median_ms']} ms median, {v['p95_ms']} ms p95" for k, v in api.items() if isinstance(v, dict)))


if __name__ == "__main__":
    main()
