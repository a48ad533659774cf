"""Commands of ambinav.mission: add, list, show, cancel and run missions; compute goal poses.

    ambinav mission add chair7 --map out/map/objects.json --grid out/render/map.yaml --at "in 10 minutes"
    ambinav mission list
    ambinav mission run --navigator sim --scene out/render/scene.json --until-idle
    ambinav mission goal chair7 --map out/map/objects.json --grid out/render/map.yaml
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer

DEFAULT_DB = Path("out/missions.db")

mission_app = typer.Typer(no_args_is_help=True, help="Missions: the robot's queue (SQLite) and its runner.")

DB = typer.Option(DEFAULT_DB, "--db", envvar="AMBINAV_MISSIONS_DB", help="Mission database (SQLite, WAL).")


@mission_app.command("add")
def add_cmd(
    target: str = typer.Argument(..., help="Object id in the map, e.g. chair7."),
    map_: Path = typer.Option(..., "--map", help="objects.json the target id belongs to."),
    grid: Path = typer.Option(..., "--grid", help="Occupancy map (map.yaml) to plan on."),
    at: str = typer.Option(None, "--at", help="When: 'at 15:00', 'in 10 minutes', an ISO time; default now."),
    priority: int = typer.Option(0, "--priority", help="Higher runs first among missions due together."),
    action: str = typer.Option("go_to", "--action", help="go_to, find, take, bring, look_at, wait_at."),
    position: str = typer.Option(None, "--position", help="The positional phrase the user said (kept for the record)."),
    side: float = typer.Option(None, "--side", help="Approach from this side: a yaw in degrees from the object."),
    max_attempts: int = typer.Option(2, "--max-attempts", help="Starts allowed when a runner dies mid-mission."),
    check: bool = typer.Option(True, "--check/--no-check", help="Compute the goal pose now and refuse a bad target."),
    db: Path = DB,
    as_json: bool = typer.Option(False, "--json", help="Print the mission as JSON."),
) -> None:
    """Place a mission in the queue (immediate or scheduled)."""
    from ambinav.errors import InputError
    from ambinav.mission.execute import MapCache, check_mission
    from ambinav.mission.model import ACTIONS, Mission, parse_when
    from ambinav.mission.scheduler import Scheduler

    if action not in ACTIONS:
        raise InputError(f"unknown action {action!r}; choose one of: {', '.join(ACTIONS)}.")
    extra = {} if side is None else {"side": math.radians(side)}
    if side is not None and not math.isfinite(side):
        raise InputError(f"--side must be a finite angle in degrees, got {side}.")
    # absolute paths: the runner may start in another directory
    m = Mission(target=target, action=action, time=parse_when(at), time_text=at, position=position,
                priority=priority, max_attempts=max_attempts, map=str(map_.resolve()), grid=str(grid.resolve()),
                extra=extra)
    sched = Scheduler(db)
    m = sched.add(m, validate=check_mission(MapCache(map_, grid)) if check else None)
    _print(m, as_json)


@mission_app.command("list")
def list_cmd(db: Path = DB, all_: bool = typer.Option(False, "--all", help="Also finished missions."),
             as_json: bool = typer.Option(False, "--json", help="One JSON object a line.")) -> None:
    """The queue in run order (with --all, finished missions after it)."""
    from rich.console import Console
    from rich.table import Table

    from ambinav.mission.scheduler import Scheduler

    missions = Scheduler(db).list(include_done=all_)
    if as_json:
        for m in missions:
            print(json.dumps(m.to_dict()))
        return
    table = Table("id", "status", "target", "action", "time", "prio", "goal", "reason")
    for m in missions:
        goal = "" if m.goal is None else f"{m.goal.x:.2f}, {m.goal.y:.2f}, {math.degrees(m.goal.yaw):.0f}°"
        when = "now" if m.time is None else m.time.astimezone().strftime("%Y-%m-%d %H:%M:%S")
        table.add_row(m.id, m.status.value, m.target, m.action, when, str(m.priority), goal, m.reason or "")
    Console().print(table)


@mission_app.command("show")
def show_cmd(mission_id: str = typer.Argument(...), db: Path = DB) -> None:
    """One mission as JSON, with its history of status moves."""
    from ambinav.mission.scheduler import Scheduler

    sched = Scheduler(db)
    d = sched.get(mission_id).to_dict()
    d["events"] = sched.events(mission_id)
    print(json.dumps(d, indent=1))


@mission_app.command("cancel")
def cancel_cmd(mission_id: str = typer.Argument(...), db: Path = DB,
               reason: str = typer.Option("cancelled by the user", "--reason")) -> None:
    """Cancel a waiting mission, or ask the runner to stop the active one."""
    from ambinav.mission.scheduler import Scheduler

    m = Scheduler(db).cancel(mission_id, reason)
    print(f"{m.id}: {'cancel requested (it is running)' if m.status.value == 'active' else m.status.value}")


@mission_app.command("run")
def run_cmd(
    db: Path = DB,
    navigator: str = typer.Option("sim", "--navigator", help="sim, ros2, ros1 or ros2-native."),
    scene: Path = typer.Option(None, "--scene", help="sim: scene.json the collisions are judged on."),
    grid: Path = typer.Option(None, "--grid", help="sim: the robot's map.yaml (default: each mission's)."),
    map_: Path = typer.Option(None, "--map", help="sim: objects.json for the costmap (default: each mission's)."),
    start: str = typer.Option(None, "--start", help="sim: start pose 'x,y,yaw_deg' (default: first snapshot point)."),
    host: str = typer.Option("127.0.0.1", "--host", help="ros1/ros2: rosbridge host."),
    port: int = typer.Option(9090, "--port", help="ros1/ros2: rosbridge port."),
    until_idle: bool = typer.Option(False, "--until-idle", help="Stop when nothing is scheduled any more."),
    poll: float = typer.Option(0.5, "--poll", help="Seconds between queue checks."),
) -> None:
    """Run due missions one at a time (Ctrl-C stops; an interrupted mission is re-queued on restart)."""
    from ambinav.errors import InputError
    from ambinav.geometry.camera import Pose2D
    from ambinav.mission.execute import MapCache, NavigationExecutor
    from ambinav.mission.scheduler import Scheduler
    from ambinav.navigation.base import make_navigator

    sched = Scheduler(db)
    if navigator == "sim":
        if scene is None:
            raise InputError("--navigator sim needs --scene scene.json to check collisions against.")
        # the robot's own map: the first queued mission whose files still exist (a mission whose
        # map is gone fails on its own when its turn comes; it must not stop the runner)
        for m in sched.list(include_done=False):
            if m.grid and m.map and Path(m.grid).is_file() and Path(m.map).is_file():
                grid, map_ = grid or Path(m.grid), map_ or Path(m.map)
                break
        kw = {"scene": scene, "grid": grid, "omap": map_}
        if start:
            vals = _numbers(start, "--start", "x,y or x,y,yaw_deg", (2, 3))
            kw["start"] = Pose2D(vals[0], vals[1], math.radians(vals[2]) if len(vals) > 2 else 0.0)
    elif navigator in ("ros1", "ros2"):
        kw = {"host": host, "port": port}
    else:
        kw = {}
    nav = make_navigator(navigator, **kw)

    def on_change(m) -> None:
        print(f"{m.id} {m.status.value:9s} {m.target}" + (f": {m.reason}" if m.reason else ""), flush=True)

    try:
        n = sched.run(NavigationExecutor(nav, cache=MapCache(map_, grid)), poll=poll, until_idle=until_idle,
                      on_change=on_change)
    finally:
        nav.close()
    print(f"{n} mission(s) run")


@mission_app.command("goal")
def goal_cmd(
    target: str = typer.Argument(...),
    map_: Path = typer.Option(..., "--map", help="objects.json."),
    grid: Path = typer.Option(..., "--grid", help="map.yaml."),
    side: float = typer.Option(None, "--side", help="Approach side, yaw in degrees from the object."),
    start: str = typer.Option(None, "--from", help="Plan a path from 'x,y' too."),
) -> None:
    """The goal pose for an object (and a path to it with --from), as JSON."""
    from ambinav.geometry.camera import Pose2D
    from ambinav.mapping.objectmap import ObjectMap
    from ambinav.mapping.occupancy import OccupancyGrid
    from ambinav.navigation.costmap import build_costmap
    from ambinav.navigation.goal import choose_goal
    from ambinav.navigation.planner import path_length, plan

    omap = ObjectMap.load(map_)
    cmap = build_costmap(OccupancyGrid.load(grid), omap)
    origin = None
    if start:
        x, y = _numbers(start, "--from", "x,y", (2,))
        origin = Pose2D(x, y)
    choice = choose_goal(omap, target, cmap, start=origin, side=None if side is None else math.radians(side))
    out = {"target": target, "goal": [round(v, 4) for v in choice.pose.as_list()], "side": choice.side,
           "standoff": round(choice.standoff, 3), "note": choice.note}
    if origin is not None:
        path = plan(cmap, origin, choice.pose)
        out["path"] = [[round(float(a), 3), round(float(b), 3)] for a, b in path]
        out["length"] = round(path_length(path), 3)
    print(json.dumps(out))


def _numbers(text: str, flag: str, form: str, counts: tuple[int, ...]) -> list[float]:
    """Comma-separated finite numbers, as many as one of ``counts``; InputError naming the flag."""
    from ambinav.errors import InputError

    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) not in counts or not all(math.isfinite(v) for v in vals):
        raise InputError(f"{flag} needs {form} (numbers), got {text!r}.")
    return vals


def _print(m, as_json: bool) -> None:
    if as_json:
        print(json.dumps(m.to_dict()))
        return
    goal = "" if m.goal is None else f" goal ({m.goal.x:.2f}, {m.goal.y:.2f}, {math.degrees(m.goal.yaw):.0f}°)"
    when = "now" if m.time is None else m.time.astimezone().strftime("%Y-%m-%d %H:%M")
    print(f"{m.id} {m.status.value} {m.target} at {when}{goal}")


robot_app = typer.Typer(no_args_is_help=True, help="A real robot over ROS: record a sweep, fetch its map.")

VIA = typer.Option("rosbridge", "--via", help="rosbridge (ROS 1 or 2, websocket) or rclpy (ROS 2, the ros2 extra).")
HOST = typer.Option("127.0.0.1", "--host", help="rosbridge host.")
PORT = typer.Option(9090, "--port", help="rosbridge port.")


@robot_app.command("sweep")
def robot_sweep_cmd(
    out: Path = typer.Option(..., "--out", help="Sweep directory to write (sweep.json, rgb_i.png, depth_i.npy)."),
    sweep_id: str = typer.Option("p1", "--id", help="Snapshot point id."),
    omega: int = typer.Option(8, "--omega", help="Views, 360/omega degrees apart."),
    via: str = VIA, host: str = HOST, port: int = PORT,
    rgb_topic: str = typer.Option("/camera/color/image_raw", "--rgb", help="Colour image topic (Image or .../compressed)."),
    depth_topic: str = typer.Option("/camera/aligned_depth_to_color/image_raw", "--depth",
                                    help="Depth topic aligned to colour (16UC1 mm or 32FC1 m)."),
    info_topic: str = typer.Option("/camera/color/camera_info", "--info", help="CameraInfo of the colour camera."),
    odom_topic: str = typer.Option("/odom", "--odom"), pose_topic: str = typer.Option("/amcl_pose", "--pose"),
    cmd_vel: str = typer.Option("/cmd_vel", "--cmd-vel"),
    cam_height: float = typer.Option(1.1, "--cam-height", help="Camera height above the floor, m."),
    pitch: float = typer.Option(0.0, "--pitch", help="Camera pitch downward, rad."),
    max_turn: float = typer.Option(0.6, "--max-turn", help="Turn rate limit, rad/s."),
    turn: str = typer.Option("cmd_vel", "--turn", help="cmd_vel (closed on odometry) or spin (Nav2's /spin; rosbridge)."),
) -> None:
    """Turn in place in omega steps and record RGB + depth + pose at each (a Level-1 sweep)."""
    from ambinav.errors import InputError
    from ambinav.geometry.camera import CameraMount
    from ambinav.navigation.capture import RosbridgeSweepRobot, capture_sweep

    if omega < 1:
        raise InputError(f"--omega must be at least 1, got {omega}.")
    if not 0 < max_turn < math.inf:
        raise InputError(f"--max-turn must be a positive turn rate in rad/s, got {max_turn}.")
    if turn not in ("cmd_vel", "spin"):
        raise InputError(f"--turn must be cmd_vel or spin, got {turn!r}.")
    topics = {"rgb_topic": rgb_topic, "depth_topic": depth_topic, "info_topic": info_topic,
              "odom_topic": odom_topic, "pose_topic": pose_topic, "cmd_vel": cmd_vel}
    if via == "rosbridge":
        robot = RosbridgeSweepRobot(host, port, turn=turn, **topics)
    elif via == "rclpy":
        from ambinav.navigation.ros.native import RclpySweepRobot

        robot = RclpySweepRobot(**topics)
    else:
        raise InputError(f"--via must be rosbridge or rclpy, got {via!r}.")
    try:
        sweep = capture_sweep(robot, out, sweep_id=sweep_id, omega=omega, max_turn=max_turn,
                              mount=CameraMount(height=cam_height, pitch=pitch))
    finally:
        robot.close()
    print(sweep.path)


@robot_app.command("map")
def robot_map_cmd(out: Path = typer.Option(..., "--out", help="map.yaml to write (with its .pgm)."),
                  topic: str = typer.Option("/map", "--topic"), host: str = HOST, port: int = PORT,
                  ros: int = typer.Option(2, "--ros", help="1 (move_base) or 2 (Nav2): only the navigator differs.")) -> None:
    """Save the robot's /map (nav_msgs/OccupancyGrid over rosbridge) as map_server files."""
    from ambinav.errors import InputError
    from ambinav.navigation.base import make_navigator

    if ros not in (1, 2):
        raise InputError(f"--ros must be 1 or 2, got {ros}.")
    nav = make_navigator("ros2" if ros == 2 else "ros1", host=host, port=port)
    try:
        print(nav.fetch_map(topic).save(out))
    finally:
        nav.close()


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""
    app.add_typer(mission_app, name="mission")
    app.add_typer(robot_app, name="robot")
