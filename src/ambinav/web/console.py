"""The console's service: the current map, dialogues, the mission runner, the robot, sweep jobs.

    console = Console(ConsoleConfig(data=Path("out/console")))
    console.start()                      # maps the room (sim) in a job, starts the mission runner
    d = console.new_dialogue(); console.say(d, "Please go to the chair.")
    console.stop()

Everything a restart must show again is written to the SQLite file (``Store`` + the
scheduler's missions); the rest (jobs, the live path) is rebuilt or simply starts afresh.
"""

from __future__ import annotations

import ipaddress
import logging
import math
import os
import secrets
import threading
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlparse

import numpy as np

from ambinav.errors import AmbinavError, InputError, NotFoundError
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import ObjectMap
from ambinav.web.robot import Robot, mission_executor
from ambinav.web.store import MapRecord, Store

LOG = logging.getLogger(__name__)
BACKENDS = ("sim", "ros2", "ros1")


class ConflictError(AmbinavError):
    """The request is fine but the robot cannot do it now (busy driving, a job running)."""


def make_token() -> tuple[str, bool]:
    """The API token: AMBINAV_TOKEN, else a fresh random one (and True: it was generated)."""
    env = os.environ.get("AMBINAV_TOKEN", "").strip()
    if env:
        return env, False
    return secrets.token_urlsafe(24), True


def is_loopback(host: str) -> bool:
    if host in ("localhost", ""):
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@dataclass
class ConsoleConfig:
    data: Path = Path("out/console")
    db: Path | None = None
    backend: str = "sim"
    rosbridge: str = "ws://127.0.0.1:9090"
    scene: Path | None = None
    map_path: Path | None = None
    sweeps: list[Path] = field(default_factory=list)  # with --map: the sweep directories it was made from
    grid: Path | None = None
    perception: str = "ssd"
    resolver: str = "map"  # map, vlm:MODEL, hybrid:MODEL (ambinav.dialogue)
    speed: float = 1.0  # sim: times real time
    host: str = "127.0.0.1"
    space: str = "meeting-room-1"
    seed: int = 0
    width: int = 640
    height: int = 480
    omega: int = 8  # views per new sweep
    # ROS backends: keyword arguments of RosbridgeSweepRobot for a new sweep (camera topics, turn="spin")
    capture: dict = field(default_factory=dict)
    cam_height: float = 1.1  # ROS sweeps: the camera's mounting (m above the floor, rad pitched down)
    cam_pitch: float = 0.0
    max_turn: float = 0.6  # ROS sweeps: turn rate limit, rad/s

    def __post_init__(self):
        self.data = Path(self.data)
        self.db = Path(self.db) if self.db else self.data / "console.db"
        if self.backend not in BACKENDS:
            raise InputError(f"--backend {self.backend!r}: choose one of {', '.join(BACKENDS)}.")
        if self.perception not in ("ssd", "sim"):
            raise InputError(f"--perception {self.perception!r}: choose ssd or sim.")
        if not (math.isfinite(self.speed) and 0 < self.speed <= 1000):
            raise InputError(f"--speed must be a number between 0 and 1000, got {self.speed}.")
        import ambinav.dialogue.backends  # noqa: F401  (registers the resolvers)
        from ambinav.dialogue.base import RESOLVERS

        if self.resolver.partition(":")[0] not in RESOLVERS:
            raise InputError(f"--resolver {self.resolver!r}: choose one of {', '.join(sorted(RESOLVERS))} "
                             "(vlm and hybrid take a model string after a colon).")
        if self.omega < 1:
            raise InputError(f"--omega must be at least 1 view per sweep, got {self.omega}.")
        if self.capture.get("turn", "cmd_vel") not in ("cmd_vel", "spin"):
            raise InputError(f"--turn must be cmd_vel or spin, got {self.capture['turn']!r}.")
        if not (math.isfinite(self.max_turn) and self.max_turn > 0):
            raise InputError(f"--max-turn must be a positive turn rate in rad/s, got {self.max_turn}.")
        if not (math.isfinite(self.cam_height) and 0 < self.cam_height < 5):
            raise InputError(f"--cam-height must be the camera's height above the floor in metres (0-5), got {self.cam_height}.")
        if not (math.isfinite(self.cam_pitch) and abs(self.cam_pitch) < math.pi / 2):
            raise InputError(f"--pitch must be an angle in radians within ±π/2, got {self.cam_pitch}.")
        if (self.map_path is None) != (self.grid is None):
            raise InputError("--map and --grid go together: the object map and its occupancy map.")
        if self.backend != "sim" and self.map_path is None:
            raise InputError(f"--backend {self.backend} needs the robot's map: --map objects.json --grid map.yaml.")


@dataclass
class Job:
    """A long task (mapping, a sweep) the page shows with its progress."""

    id: str
    kind: str
    state: str = "running"  # running, done, failed
    progress: float = 0.0
    message: str = ""
    error: str | None = None
    started: float = field(default_factory=time.time)
    finished: float | None = None

    def to_dict(self) -> dict:
        return {"id": self.id, "kind": self.kind, "state": self.state, "progress": round(self.progress, 3),
                "message": self.message, "error": self.error, "started": self.started, "finished": self.finished}


class Console:
    """See the module docstring. Public methods raise AmbinavError subclasses for user errors."""

    def __init__(self, cfg: ConsoleConfig):
        from ambinav.mission.execute import MapCache
        from ambinav.mission.scheduler import Scheduler

        self.cfg = cfg
        cfg.data.mkdir(parents=True, exist_ok=True)
        self.sched = Scheduler(cfg.db)
        self.store = Store(cfg.db)
        self.lock = threading.RLock()
        self.map: MapRecord | None = None
        self.robot: Robot | None = None
        self.jobs: dict[str, Job] = {}
        self._sessions: dict[str, object] = {}
        self._resolvers: dict[int, object] = {}  # per map version: a VLM resolver shows that map's sweeps
        self._sweeps: dict[tuple[int, str], object] = {}
        self._cache = MapCache(None, None)  # object maps and costmaps by file, for every map version
        self._stop = threading.Event()
        self._runner: threading.Thread | None = None
        self._job_seq = 0
        self._drive = threading.Lock()  # a mission and a robot's sweep never move the base at once

    # -- life cycle ------------------------------------------------------------------------------

    def start(self, block: bool = False) -> Job:
        """Load (or build) the map, connect the robot, start the mission runner, in a job."""
        job = self._new_job("start-up")
        t = threading.Thread(target=self._run_job, args=(job, self._start_up), daemon=True)
        t.start()
        if block:
            t.join()
        return job

    def stop(self) -> None:
        self._stop.set()
        if self._runner is not None:
            self._runner.join(timeout=10)
        if self.robot is not None:
            self.robot.close()
        self.sched.close()

    def _start_up(self, job: Job) -> None:
        cfg = self.cfg
        rec = self.store.latest_map()
        if cfg.map_path is not None:
            rec = self._load_given_map(rec)
        elif rec is None:
            rec = self._map_new_room(job)
        with self.lock:
            self._set_map(rec)
        self.resolver(rec)  # an unusable --resolver is a start-up error, not a failure at the first turn
        job.message, job.progress = "connecting to the robot", 0.97
        self.robot = Robot(self._navigator(rec), costmap=self.costmap,
                           on_stop=lambda pose: self.store.put("robot_pose", pose.as_list()))
        self._runner = threading.Thread(target=self._run_missions, daemon=True, name="missions")
        self._runner.start()
        job.message = f"ready: map {rec.id} with {len(rec.omap.objects)} objects"

    def _load_given_map(self, latest: MapRecord | None) -> MapRecord:
        """--map/--grid (and --sweeps, else the map's own "sweeps"): stored unless the latest
        stored map is the same."""
        from ambinav.mapping.occupancy import OccupancyGrid
        from ambinav.mapping.sweep import load_sweep

        cfg = self.cfg
        omap = ObjectMap.load(cfg.map_path)
        OccupancyGrid.load(cfg.grid)  # a clear error now rather than at the first mission
        known = self.store.find_map(omap)
        if latest is not None and known is not None:
            given = self.store.get_map(known)
            # the latest map is the given one, or was made from it by new sweeps: a restart keeps it
            if known == latest.id or (latest.grid == given.grid and set(given.sweeps) < set(latest.sweeps)):
                return latest
        dirs = list(cfg.sweeps) or [cfg.map_path.parent / str(s) for s in omap.extra.get("sweeps", [])]
        sweeps = {}
        for d in dirs:
            sweep = load_sweep(d)  # names the directory and what is wrong with it
            sweeps[sweep.id] = str(Path(d).resolve())
        known = {r.sweep for o in omap.objects for r in o.views}
        notes = [f"Loaded from {cfg.map_path}."]
        if not sweeps and known:
            notes.append("No sweep directories given (--sweeps), so the camera views cannot be shown.")
        mid = self.store.add_map(omap, label=f"loaded from {cfg.map_path.name}", grid=cfg.grid.resolve(),
                                 scene=cfg.scene.resolve() if cfg.scene else None, sweeps=sweeps, notes=notes)
        return self.store.get_map(mid)

    def _map_new_room(self, job: Job) -> MapRecord:
        """sim: generate (or read) the scene, render it, map it; store the map."""
        import json

        from ambinav.mapping.sweep import load_sweep
        from ambinav.sim.generate import generate_scene
        from ambinav.web.pipeline import render_room

        cfg = self.cfg
        if cfg.scene is not None:
            from ambinav.sim.scene import load_scene

            spec = load_scene(cfg.scene).to_dict()
        else:
            job.message = f"generating {cfg.space}"
            spec = generate_scene(cfg.space, cfg.seed)
        render = cfg.data / "render"
        done = render / "DONE"
        key = json.dumps([spec, cfg.width, cfg.height], sort_keys=True)
        if done.is_file() and done.read_text(encoding="utf-8") == key:
            paths = sorted(p.parent for p in render.glob("*/sweep.json"))
        else:
            paths = render_room(spec, render, width=cfg.width, height=cfg.height,
                                progress=lambda f, msg: _progress(job, 0.05 + 0.55 * f, msg))
            done.write_text(key, encoding="utf-8")
        _progress(job, 0.62, f"Level-1 mapping ({cfg.perception})")
        sweeps = [load_sweep(p) for p in paths]
        omap, notes = self._map_room(sweeps)
        mid = self.store.add_map(omap, label=f"{spec['name']}: first sweep", grid=(render / "map.yaml").resolve(),
                                 scene=(render / "scene.json").resolve(),
                                 sweeps={s.id: str(p.resolve()) for s, p in zip(sweeps, paths, strict=True)},
                                 notes=notes)
        return self.store.get_map(mid)

    def _map_room(self, sweeps):
        """Level-1 with the configured perception; without the SSD model file, the simulator's
        masks, and the map's notes say so (the console works out of the box)."""
        from ambinav.web.pipeline import map_room

        try:
            return map_room(sweeps, self.cfg.perception)
        except NotFoundError as e:
            if self.cfg.perception != "ssd" or self.cfg.backend != "sim":  # a robot's views have no masks
                raise
            omap, notes = map_room(sweeps, "sim")
            return omap, [f"The offline detector is not available ({e}) so the simulator's masks were used."] + notes

    def _navigator(self, rec: MapRecord):
        from ambinav.mapping.occupancy import OccupancyGrid
        from ambinav.navigation.base import make_navigator

        cfg = self.cfg
        if cfg.backend == "sim":
            if rec.scene is None:
                raise InputError("the sim backend needs the scene the map was made in (--scene scene.json).")
            saved = self.store.get("robot_pose")
            start = Pose2D(*saved) if saved else rec.omap.viewpoint()
            return make_navigator("sim", scene=rec.scene, grid=OccupancyGrid.load(rec.grid), omap=rec.omap,
                                  start=start, realtime=cfg.speed)
        u = urlparse(cfg.rosbridge)
        if u.scheme not in ("ws", "wss") or not u.hostname:
            raise InputError(f"--rosbridge {cfg.rosbridge!r}: expected ws://host:port.")
        return make_navigator(cfg.backend, host=u.hostname, port=u.port or 9090)

    def _set_map(self, rec: MapRecord) -> None:
        path = self.map_file(rec)
        if not path.is_file():
            rec.omap.save(path)
        self.map = rec
        if self.robot is not None and self.cfg.backend == "sim" and not self.robot.moving:
            self.robot.inner = self._navigator(rec)  # its costmap follows the new map

    def map_file(self, rec: MapRecord) -> Path:
        return self.cfg.data / "maps" / str(rec.id) / "objects.json"

    def costmap(self):
        rec, cache = self.map, self._cache
        if rec is None or rec.grid is None or cache is None:
            return None
        from ambinav.mission.model import Mission

        try:
            return cache.costmap(Mission(target="-", map=str(self.map_file(rec)), grid=rec.grid))
        except AmbinavError:
            return None

    # -- missions ------------------------------------------------------------------------------

    def _run_missions(self) -> None:
        drive = mission_executor(self.robot, self._cache)

        def run(mission, cancel):
            while not self._drive.acquire(timeout=0.1):  # a sweep is turning the robot
                if cancel.is_set() or self._stop.is_set():
                    break
            else:
                try:
                    return drive(mission, cancel)
                finally:
                    self._drive.release()
            return drive(mission, cancel)  # cancelled while waiting: the executor reports it

        while not self._stop.is_set():
            try:
                self.sched.run(run, stop=self._stop, poll=0.2)
            except Exception:  # keep the queue alive; the mission itself is failed by the scheduler
                LOG.error("mission runner: %s", traceback.format_exc())
                self._stop.wait(1.0)

    def add_mission(self, target: str, *, action: str = "go_to", when: str | None = None,
                    position: str | None = None, priority: int = 0, dialogue: str | None = None):
        from ambinav.mission.execute import check_mission
        from ambinav.mission.model import ACTIONS, Mission, parse_when

        rec = self._need_map()
        rec.omap.get(target)  # NotFoundError names the id
        if action not in ACTIONS:
            raise InputError(f"unknown action {action!r}; choose one of: {', '.join(ACTIONS)}.")
        m = Mission(target=target, action=action, time=parse_when(when), time_text=when, position=position,
                    priority=priority, map=str(self.map_file(rec)), grid=rec.grid,
                    extra={"dialogue": dialogue} if dialogue else {})
        return self.sched.add(m, validate=check_mission(self._cache))

    def missions(self, finished: int | None = None) -> list[dict]:
        """Missions in queue order; of the finished ones only the last ``finished`` (None: all)."""
        out = []
        live = self.robot.to_dict() if self.robot else {}
        ms = self.sched.list()
        if finished is not None:
            done = [m for m in ms if m.status.terminal]
            ms = [m for m in ms if not m.status.terminal] + done[max(0, len(done) - finished):]
        for m in ms:
            d = m.to_dict()
            d.pop("map", None)
            d.pop("grid", None)
            if m.status.value == "active" and live.get("mission") == m.id:
                d["remaining"] = live.get("remaining")
            out.append(d)
        return out

    def cancel(self, mission_id: str):
        return self.sched.cancel(mission_id, "cancelled by the operator")

    # -- dialogues -----------------------------------------------------------------------------

    def new_dialogue(self) -> str:
        rec = self._need_map()
        with self.lock:
            did = self.store.add_dialogue(rec.id)
            self._sessions[did] = self._session(rec)
        return did

    def resolver(self, rec: MapRecord):
        """The configured resolver for a map version (made once; bad names fail at start-up)."""
        from ambinav.dialogue.base import make_resolver

        if rec.id not in self._resolvers:
            name = self.cfg.resolver
            kwargs = {} if name.partition(":")[0] == "map" else {"sweeps": list(rec.sweeps.values())}
            self._resolvers[rec.id] = make_resolver(name, **kwargs)
        return self._resolvers[rec.id]

    def _session(self, rec: MapRecord):
        from ambinav.dialogue.session import DialogueSession

        # "left" and "right" as seen in the map's first sweep: the views the operator looks at
        return DialogueSession(rec.omap, self.resolver(rec), viewpoint=rec.omap.viewpoint())

    def dialogue(self, did: str) -> dict:
        d = self.store.get_dialogue(did)
        return {"id": d.id, "map": d.map_id, "created": d.created, "updated": d.updated, "turns": d.turns,
                "transcript": d.transcript, "target": d.target, "mission": d.mission,
                "candidates": (d.transcript.get("turns") or [{}])[-1].get("candidates", []) if d.turns else []}

    def speech_context(self, did: str | None):
        """The DialogueContext of a dialogue held in this process (None: unknown or not yet resumed),
        for the speech recogniser to expect answers to the robot's last question."""
        session = self._sessions.get(did) if did else None
        return session.ctx if session is not None else None

    def say(self, did: str, text: str) -> dict:
        """One user turn: the robot's resolution; a single target queues (or re-targets) the mission."""
        text = " ".join(str(text).split())
        if not text:
            raise InputError("say something: the turn is empty.")
        with self.lock:
            rec = self.store.get_dialogue(did)
            session = self._sessions.get(did)
            if session is None:  # after a restart: replay what was said
                m = self.store.get_map(rec.map_id)
                session = self._session(m)
                for t in rec.turns:
                    session.turn(t)
                self._sessions[did] = session
            if rec.map_id != (self.map.id if self.map else None):
                raise ConflictError(f"dialogue {did} was held on map {rec.map_id}, and the robot now uses "
                                    f"map {self.map.id}; start a new request.")
            res = session.turn(text)
            mission, note = rec.mission, None
            if session.target is not None:
                mission, note = self._mission_for(did, session, rec.mission)
            turns = rec.turns + [text]
            self.store.save_dialogue(did, turns, session.transcript(), session.target, mission)
        out = res.to_dict()
        out["reply"] = out["reply"] + (f" {note}" if note else "")
        return {"dialogue": did, "resolution": out, "target": session.target, "mission": mission,
                "turn": len(turns)}

    def _mission_for(self, did: str, session, current: str | None) -> tuple[str | None, str | None]:
        """Queue the dialogue's mission, or move it to a corrected target."""
        from ambinav.mission.model import TERMINAL

        if current is not None:
            old = self.sched.get(current)
            if old.target == session.target:
                return current, None
            if old.status not in TERMINAL:
                self.sched.cancel(current, f"replaced: the user meant {session.target}")
        spec = session.mission
        try:
            m = self.add_mission(session.target, action=_action(spec.action if spec else None),
                                 when=spec.time if spec else None, position=spec.position if spec else None,
                                 dialogue=did)
        except AmbinavError as e:
            return current, f"I cannot go there: {e}"
        when = "now" if m.time is None else f"at {m.time.astimezone().strftime('%H:%M')}"
        return m.id, f"Mission {m.id} queued ({when})."

    # -- sweeps --------------------------------------------------------------------------------

    def start_sweep(self) -> Job:
        """sim: render a sweep where the robot stands; ROS: turn the robot in ω steps and record
        its camera (``ambinav.navigation.capture``). Then Level-1 over all the map's sweeps."""
        if self.cfg.backend != "sim" and self.cfg.perception == "sim":
            raise ConflictError("a robot's camera has no simulator masks: start the console with "
                                "--perception ssd to map a new sweep.")
        rec = self._need_map()
        if self.robot is None or self.robot.moving:
            raise ConflictError("the robot is driving; take the sweep when it stands still.")
        if any(j.state == "running" for j in list(self.jobs.values())):
            raise ConflictError("a sweep or mapping is already running; wait for it to finish.")
        job = self._new_job("sweep")
        threading.Thread(target=self._run_job, args=(job, lambda j: self._sweep(j, rec)), daemon=True).start()
        return job

    def _sweep(self, job: Job, rec: MapRecord) -> None:
        from ambinav.mapping.sweep import load_sweep
        from ambinav.web.pipeline import take_sweep

        sid = f"s{len(rec.sweeps) + 1}"
        while sid in rec.sweeps:
            sid += "b"
        out = (self.cfg.data / "sweeps" / f"{rec.id}-{sid}").resolve()
        if self.cfg.backend == "sim":
            pose = self.robot.current_pose()
            take_sweep(rec.scene, pose, sid, out, width=self.cfg.width, height=self.cfg.height,
                       progress=lambda f, msg: _progress(job, 0.05 + 0.55 * f, msg))
        else:
            missing = {r.sweep for o in rec.omap.objects for r in o.views} - set(rec.sweeps)
            if missing:  # Level-1 fuses all sweeps again: without these the map would lose their objects
                raise ConflictError(f"the current map was made from sweeps {', '.join(sorted(missing))} whose "
                                    "directories the console does not have; start it with --sweeps DIR for each.")
            pose = self._capture(job, sid, out)
        _progress(job, 0.62, f"Level-1 mapping of {len(rec.sweeps) + 1} sweeps ({self.cfg.perception})")
        dirs = {**rec.sweeps, sid: str(out)}
        sweeps = [load_sweep(p) for p in dirs.values()]
        omap, notes = self._map_room(sweeps)
        mid = self.store.add_map(omap, label=f"sweep {sid} at ({pose.x:.2f}, {pose.y:.2f})", grid=rec.grid,
                                 scene=rec.scene, sweeps=dirs, notes=notes)
        with self.lock:
            self._set_map(self.store.get_map(mid))
        job.message = f"map {mid}: {len(omap.objects)} objects from {len(sweeps)} sweeps"

    def _capture(self, job: Job, sid: str, out: Path) -> Pose2D:
        """Record a sweep with the robot's camera over rosbridge (its own connection, so the
        navigator's subscriptions are untouched); returns the pose it was taken at."""
        from ambinav.geometry.camera import CameraMount
        from ambinav.navigation.capture import RosbridgeSweepRobot, capture_sweep

        cfg = self.cfg
        u = urlparse(cfg.rosbridge)
        _progress(job, 0.02, "connecting to the robot's camera")
        with self._drive:
            cam = RosbridgeSweepRobot(u.hostname or "127.0.0.1", u.port or 9090, **cfg.capture)
            try:
                sweep = capture_sweep(_Counted(cam, lambda i: _progress(
                    job, 0.05 + 0.55 * i / cfg.omega, f"recorded view {i} of {cfg.omega}")), out,
                    sweep_id=sid, omega=cfg.omega, max_turn=cfg.max_turn,
                    mount=CameraMount(height=cfg.cam_height, pitch=cfg.cam_pitch))
            finally:
                cam.close()
                cam.bridge.close()
        return sweep.pose

    # -- views ---------------------------------------------------------------------------------

    def sweep(self, sweep_id: str):
        """A sweep of the current map, loaded once (the id must be one of the map's)."""
        from ambinav.mapping.sweep import load_sweep

        rec = self._need_map()
        if sweep_id not in rec.sweeps:
            raise NotFoundError(f"the current map has no sweep {sweep_id!r}.")
        key = (rec.id, sweep_id)
        if key not in self._sweeps:
            self._sweeps[key] = load_sweep(rec.sweeps[sweep_id])
        return self._sweeps[key]

    def views(self) -> list[dict]:
        rec = self._need_map()
        shown: dict[tuple[str, int], list[str]] = {}
        for o in rec.omap.objects:
            for r in o.views:
                shown.setdefault((r.sweep, r.view), []).append(o.id)
        out = []
        for sid in rec.sweeps:
            try:
                n = len(self.sweep(sid).views)
            except AmbinavError:
                continue
            out += [{"sweep": sid, "view": i, "objects": sorted(set(shown.get((sid, i), [])))} for i in range(n)]
        return out

    def marked_view(self, sweep_id: str, index: int, highlight: list[str], width: int | None = None,
                    shown: int | None = None, only: bool = True) -> np.ndarray:
        """The view (H, W, 3) RGB, scaled down to ``width``, with the map's boxes; with
        ``highlight``, those objects emphasised (and with ``only`` the only ones drawn). ``shown``: the width it is displayed at,
        so the id tags come out about 11 px high on the screen."""
        from ambinav.web.pipeline import mark_view

        rec = self._need_map()
        sweep = self.sweep(sweep_id)
        if not (0 <= index < len(sweep.views)):
            raise NotFoundError(f"sweep {sweep_id} has no view {index}.")
        # with candidates, only they are drawn: the operator sees at once where they are
        return mark_view(rec.omap, sweep, index, highlight, only_highlight=only, width=width, shown=shown)

    # -- state ---------------------------------------------------------------------------------

    def map_json(self) -> dict:
        from ambinav.mapping.fusion import footprint
        from ambinav.marks.draw import id_color

        rec = self._need_map()
        grid = None
        if rec.grid:
            g = self.grid()
            grid = {"origin": list(g.origin[:2]), "resolution": g.resolution, "width": g.shape[1],
                    "height": g.shape[0]}
        objs = []
        for o in rec.omap.objects:
            d = o.to_dict()
            fp = o.footprint if o.footprint is not None and len(o.footprint) >= 3 else \
                footprint(o.center, o.size if o.size is not None else np.array([0.3, 0.3, 0.0]), o.yaw or 0.0)
            d["footprint"] = np.round(np.asarray(fp, float), 3).tolist()
            d["rgb"] = "#{:02x}{:02x}{:02x}".format(*id_color(o.id))
            objs.append({k: d[k] for k in ("id", "category", "center", "size", "yaw", "color", "footprint", "rgb")
                         if k in d})
        return {"id": rec.id, "label": rec.label, "created": rec.created, "objects": objs,
                "snapshot_points": [s.to_dict() for s in rec.omap.snapshot_points], "grid": grid,
                "notes": rec.notes, "warnings": len(rec.omap.warnings), "maps": self.store.list_maps()}

    def grid(self):
        from ambinav.mapping.occupancy import OccupancyGrid

        rec = self._need_map()
        key = ("grid", rec.grid)
        if key not in self._sweeps:
            self._sweeps[key] = OccupancyGrid.load(rec.grid)
        return self._sweeps[key]

    def state(self) -> dict:
        rec = self.map
        jobs = list(self.jobs.values())  # a job thread may add one meanwhile
        running = [j.to_dict() for j in jobs if j.state == "running"]
        last = max(jobs, key=lambda j: j.started).to_dict() if jobs else None
        return {"backend": self.cfg.backend, "ready": self.robot is not None and rec is not None,
                "sweeps": True,  # sim renders a sweep, a ROS robot records one with its camera
                "map": None if rec is None else {"id": rec.id, "label": rec.label, "objects": len(rec.omap.objects)},
                "robot": None if self.robot is None else self.robot.to_dict(),
                "job": running[0] if running else last,
                "missions": self.missions(finished=30)}  # polled often: the queue and the latest

    # -- internals -----------------------------------------------------------------------------

    def _need_map(self) -> MapRecord:
        if self.map is None:
            raise ConflictError("the robot has no map yet; wait for the mapping to finish.")
        return self.map

    def _new_job(self, kind: str) -> Job:
        self._job_seq += 1
        job = Job(f"j{self._job_seq}", kind)
        self.jobs[job.id] = job
        for old in sorted(self.jobs.values(), key=lambda j: j.started)[:-20]:
            self.jobs.pop(old.id, None)
        return job

    def _run_job(self, job: Job, work) -> None:
        try:
            work(job)
            job.state, job.progress = "done", 1.0
        except AmbinavError as e:
            job.state, job.error = "failed", str(e)
        except Exception as e:  # a bug: keep the console up, say what broke
            LOG.error("job %s: %s", job.kind, traceback.format_exc())
            job.state, job.error = "failed", f"internal error: {e.__class__.__name__}: {e}"
        job.finished = time.time()


class _Counted:
    """A SweepRobot that reports each grabbed view (1, 2, ...) to ``on_view``."""

    def __init__(self, robot, on_view):
        self._robot, self._on_view, self._n = robot, on_view, 0

    def __getattr__(self, name):  # current_pose, heading, turn and (Nav2) rotate
        return getattr(self._robot, name)

    def grab(self, timeout: float):
        frame = self._robot.grab(timeout)
        self._n += 1
        self._on_view(self._n)
        return frame


def _progress(job: Job, fraction: float, message: str) -> None:
    job.progress, job.message = min(max(fraction, 0.0), 1.0), message


def _action(action: str | None) -> str:
    from ambinav.mission.model import ACTIONS

    return action if action in ACTIONS else "go_to"
