"""Commands of ambinav.web: ``demo`` and ``serve``.

    ambinav demo --out out/demo
    ambinav serve --port 8000                     # then open the printed address
    ambinav serve --backend ros2 --rosbridge ws://robot:9090 --map objects.json --grid map.yaml
"""

from __future__ import annotations

import errno
import socket
import sys
from pathlib import Path

import typer


def demo(
    out: Path = typer.Option(Path("out/demo"), "--out", help="Output directory (report.html, summary.json)."),
    perception: str = typer.Option("ssd", "--perception", help="ssd (offline model, sim only where it must) or sim."),
    seed: int = typer.Option(0, "--seed", help="Layout seed of the meeting room."),
) -> None:
    """The whole pipeline on the built-in meeting room: map, dialogue, mission, drive, report."""
    from rich.console import Console
    from rich.table import Table

    from ambinav.language.lexicon import count
    from ambinav.web.demo import run_demo

    con = Console(highlight=False)
    labels = {"generate": "generating the meeting room", "render": "rendering the sweep and LiDAR map",
              "map": "Level-1: detecting, segmenting and fusing objects", "dialogue": "talking to the robot",
              "mission": "queueing the mission", "plan": "planning the path", "drive": "driving the robot",
              "report": "writing the report"}
    with con.status("starting") as status:
        s = run_demo(out, perception=perception, seed=seed,
                     on_stage=lambda name: status.update(labels.get(name, name) + " ..."))
    for note in s["perception"]:
        con.print(f"[yellow]perception:[/yellow] {note}")
    for t in s["dialogue"]:
        con.print(f"[bold blue]you>[/bold blue] {t['user']}")
        con.print(f"[bold]robot>[/bold] {t['robot']}  [dim]({count(len(t['candidates']), 'candidate')})[/dim]")
    tab = Table(title=f"ambinav demo: {s['space']}", show_header=False)
    tab.add_row("target", f"{s['target']} (scene object {s['scene_target']})")
    tab.add_row("mission", f"{s['mission']['id']} {s['mission']['status']}: {s['mission']['reason']}")
    tab.add_row("arrived", f"{'yes' if s['arrived'] else 'no'}, {s['distance_to_goal']:.2f} m from the goal")
    tab.add_row("turns", str(s["turns"]))
    tab.add_row("objects", f"{s['objects']} ({', '.join(s['categories'])})")
    tab.add_row("path", f"planned {s['planned_length']:.2f} m, driven {s['driven_length']:.2f} m")
    tab.add_row("timings", ", ".join(f"{k} {v:.1f} s" for k, v in s["timings"].items()))
    con.print(tab)
    con.print(f"report: {out / 'report.html'}\nsummary: {out / 'summary.json'}")
    if not s["arrived"]:
        raise SystemExit(1)


def serve(
    host: str = typer.Option("127.0.0.1", "--host", help="Address to bind; anything but loopback exposes the robot."),
    port: int = typer.Option(8000, "--port", help="TCP port."),
    backend: str = typer.Option("sim", "--backend", help="sim (the simulated robot), ros2 or ros1."),
    rosbridge: str = typer.Option("ws://127.0.0.1:9090", "--rosbridge", help="rosbridge address for ros2/ros1."),
    db: Path = typer.Option(None, "--db", help="SQLite file for maps, dialogues and missions (default: DATA/console.db)."),
    data: Path = typer.Option(Path("out/console"), "--data", help="Directory for renders and map files."),
    scene: Path = typer.Option(None, "--scene", help="sim: scene.json to use (default: the built-in meeting room)."),
    map_path: Path = typer.Option(None, "--map", help="objects.json to start from (a robot's map)."),
    grid: Path = typer.Option(None, "--grid", help="map.yaml occupancy map that goes with --map."),
    sweeps: list[Path] = typer.Option([], "--sweeps", help="With --map: a sweep directory it was made from (repeat), for the views."),
    perception: str = typer.Option("ssd", "--perception", help="sim backend: ssd (sim fallback where it must) or sim."),
    resolver: str = typer.Option("map", "--resolver", help="map (offline), vlm:MODEL or hybrid:MODEL (see 'Using a real VLM')."),
    speed: float = typer.Option(1.0, "--speed", help="sim backend: how many times faster than real time the robot drives."),
    omega: int = typer.Option(8, "--omega", help="Views per new sweep, 360/omega degrees apart."),
    rgb_topic: str = typer.Option("/camera/color/image_raw", "--rgb", help="ros: colour image topic for new sweeps (Image or .../compressed)."),
    depth_topic: str = typer.Option("/camera/aligned_depth_to_color/image_raw", "--depth",
                                    help="ros: depth topic aligned to colour (16UC1 mm or 32FC1 m)."),
    info_topic: str = typer.Option("/camera/color/camera_info", "--info", help="ros: CameraInfo of the colour camera."),
    odom_topic: str = typer.Option("/odom", "--odom", help="ros: odometry topic (closes the turn)."),
    pose_topic: str = typer.Option("/amcl_pose", "--pose", help="ros: the robot's pose in the map frame."),
    cmd_vel: str = typer.Option("/cmd_vel", "--cmd-vel", help="ros: velocity command topic for the turn."),
    turn: str = typer.Option("cmd_vel", "--turn", help="ros: cmd_vel (closed on odometry) or spin (Nav2's /spin)."),
    cam_height: float = typer.Option(1.1, "--cam-height", help="ros: camera height above the floor, m."),
    pitch: float = typer.Option(0.0, "--pitch", help="ros: camera pitch downward, rad."),
    max_turn: float = typer.Option(0.6, "--max-turn", help="ros: turn rate limit for a sweep, rad/s."),
) -> None:
    """The operator console and the robot's JSON API (OpenAPI at /openapi.json)."""
    import uvicorn

    from ambinav.web.app import create_app
    from ambinav.web.console import ConsoleConfig, is_loopback, make_token

    check_bind(host, port)
    token, generated = make_token()
    cfg = ConsoleConfig(data=data, db=db, backend=backend, rosbridge=rosbridge, scene=scene, map_path=map_path,
                        grid=grid, sweeps=list(sweeps), perception=perception, resolver=resolver, speed=speed, host=host,
                        omega=omega, cam_height=cam_height, cam_pitch=pitch, max_turn=max_turn,
                        capture={"rgb_topic": rgb_topic, "depth_topic": depth_topic, "info_topic": info_topic,
                                 "odom_topic": odom_topic, "pose_topic": pose_topic, "cmd_vel": cmd_vel, "turn": turn})
    app = create_app(cfg, token)
    shown = "localhost" if host in ("127.0.0.1", "::1", "localhost") else host
    url = f"http://{shown}:{port}/"
    if not is_loopback(host):
        print(f"warning: --host {host} exposes the robot to the network; every request then needs the "
              "token, and the traffic is not encrypted (put it behind TLS).", file=sys.stderr)
    if generated:
        print(f"ambinav console: open {url}#token={token}\n(the token, for POST/DELETE as "
              f"'Authorization: Bearer TOKEN': {token}; set AMBINAV_TOKEN to choose it)", file=sys.stderr)
    else:
        print(f"ambinav console: open {url} (token from AMBINAV_TOKEN)", file=sys.stderr)
    uvicorn.run(app, host=host, port=port, log_level="warning", access_log=False)


def check_bind(host: str, port: int) -> None:
    """Raise one InputError line unless ``host:port`` can be bound now (checked before the slow
    start, so a typo or a port in use is not a server's traceback after it)."""
    from ambinav.errors import InputError

    if not 1 <= port <= 65535:
        raise InputError(f"--port {port}: choose a TCP port between 1 and 65535.")
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
    except (socket.gaierror, UnicodeError) as e:
        raise InputError(f"--host {host}: not an address or host name this machine knows "
                         f"({getattr(e, 'strerror', None) or e}).") from None
    family, kind, proto, _, addr = infos[0]
    with socket.socket(family, kind, proto) as s:
        # as uvicorn binds: SO_REUSEADDR lets a port in TIME_WAIT through, not one a server holds
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(addr)
        except OSError as e:
            if e.errno == errno.EADDRINUSE:
                raise InputError(f"--port {port}: already in use on {host}; stop the program using it "
                                 "or choose another port.") from None
            if e.errno == errno.EACCES:
                raise InputError(f"--port {port}: this user may not bind it (ports below 1024 need "
                                 "privileges); choose a port from 1024 up.") from None
            if e.errno == errno.EADDRNOTAVAIL:
                raise InputError(f"--host {host}: not an address of this machine.") from None
            raise InputError(f"--host {host} --port {port}: cannot bind ({e.strerror}).") from None


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""
    app.command("demo")(demo)
    app.command("serve")(serve)
