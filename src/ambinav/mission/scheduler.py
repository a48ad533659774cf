"""The mission scheduler: one robot, one mission at a time, persisted in SQLite (WAL).

    sched = Scheduler("out/missions.db")
    m = sched.add(Mission(target="chair7", time=parse_when("in 10 minutes")))
    sched.run(executor)            # executor(mission, cancel: threading.Event) -> Outcome

Order: the earliest due time first (an immediate mission is due when it was added), then the
higher priority, then the order of adding.

Crash rule (documented contract). Every move of a mission is one SQLite transaction, and the
claim of a mission (scheduled -> active) increments its ``attempts`` in the same transaction,
so after a SIGKILL at any moment each mission is in exactly one state and no mission is
ever lost. A runner marks the mission it is executing with its owner id (host:pid) and a
heartbeat. When a runner starts (and on every poll), a mission that is ``active`` but whose
owner process is gone, or whose heartbeat is older than ``lease`` seconds, was interrupted:

- cancel was requested for it -> ``cancelled`` ("cancelled while its runner was down");
- it has attempts left (``attempts < max_attempts``, 2 by default) -> ``scheduled`` again
  with its original due time, so it runs next, reason "interrupted during attempt N; re-queued";
- otherwise -> ``failed``, reason "interrupted during attempt N of N; not retried".

A mission is never executed twice at the same time nor after it reached a terminal state:
finishing is guarded by the attempt number (a fencing token), so a runner that lost its
mission cannot overwrite the outcome of a later attempt. An attempt counts as done when its outcome is
committed; a kill between the navigator's result and that commit (one short transaction)
leaves the attempt interrupted, and it is re-run only by the rule above (at most
``max_attempts`` starts in all; driving again to the pose the robot already stands at is
harmless).
"""

from __future__ import annotations

import json
import os
import socket
import sqlite3
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from ambinav.errors import AmbinavError, InputError, NotFoundError
from ambinav.geometry.camera import Pose2D
from ambinav.mission.model import TERMINAL, Mission, Status, check_not_past, check_transition

_SCHEMA = """
CREATE TABLE IF NOT EXISTS missions (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  id TEXT UNIQUE NOT NULL,
  status TEXT NOT NULL,
  target TEXT NOT NULL,
  action TEXT NOT NULL,
  due_ts REAL NOT NULL,
  time_ts REAL,
  priority INTEGER NOT NULL DEFAULT 0,
  reason TEXT,
  attempts INTEGER NOT NULL DEFAULT 0,
  max_attempts INTEGER NOT NULL DEFAULT 2,
  created_ts REAL NOT NULL,
  started_ts REAL,
  finished_ts REAL,
  owner TEXT,
  heartbeat_ts REAL,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  data TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS missions_queue ON missions (status, due_ts, priority);
CREATE TABLE IF NOT EXISTS events (
  n INTEGER PRIMARY KEY AUTOINCREMENT,
  mission TEXT NOT NULL,
  ts REAL NOT NULL,
  status TEXT NOT NULL,
  attempt INTEGER NOT NULL,
  reason TEXT
);
"""


@dataclass
class Outcome:
    """What an executor reports: a terminal status, why, and the goal it used (if any)."""

    status: Status
    reason: str | None = None
    goal: Pose2D | None = None
    extra: dict | None = None


Executor = Callable[[Mission, threading.Event], Outcome]


def owner_id() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def _owner_alive(owner: str | None) -> bool:
    if not owner:
        return False
    host, _, pid = owner.rpartition(":")
    if host != socket.gethostname():
        return True  # cannot tell for another host; the heartbeat lease decides
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, ValueError):
        return True
    return _not_zombie(int(pid))


def _not_zombie(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return True
    return stat.rpartition(")")[2].split()[0] != "Z"


class Scheduler:
    """Missions in a SQLite file. Safe to use from several processes; each thread gets its own
    connection. ``lease`` is how stale (s) a heartbeat may be before its mission counts as
    interrupted."""

    def __init__(self, db_path: str | Path, *, lease: float = 30.0, clock: Callable[[], float] = time.time):
        self.path = Path(db_path)
        if self.path.is_dir():
            raise InputError(f"{self.path}: is a directory; give the mission database's file name.")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.lease = lease
        self.clock = clock
        self.owner = owner_id()
        self._local = threading.local()
        try:
            con = self._con()
            mode = con.execute("PRAGMA journal_mode=WAL").fetchone()[0]
            con.executescript(_SCHEMA)
        except sqlite3.OperationalError as e:  # cannot open or write the file
            self.close()
            raise InputError(f"{self.path}: cannot open the mission database ({e}).") from None
        except sqlite3.DatabaseError as e:
            self.close()
            raise InputError(f"{self.path}: not a mission database ({e}).") from None
        if mode.lower() != "wal":
            raise InputError(f"{self.path}: SQLite refused WAL mode (journal_mode={mode}).")

    # -- connections and transactions -------------------------------------------------------

    def _con(self) -> sqlite3.Connection:
        con = getattr(self._local, "con", None)
        if con is None:
            con = sqlite3.connect(self.path, timeout=30.0, isolation_level=None, check_same_thread=False)
            con.row_factory = sqlite3.Row
            con.execute("PRAGMA synchronous=FULL")
            con.execute("PRAGMA busy_timeout=30000")
            self._local.con = con
        return con

    def _tx(self):
        return _Tx(self._con())

    def close(self) -> None:
        con = getattr(self._local, "con", None)
        if con is not None:
            con.close()
            self._local.con = None

    # -- adding, reading, cancelling ---------------------------------------------------------

    def add(self, mission: Mission, *, validate: Callable[[Mission], Mission] | None = None) -> Mission:
        """Store a mission and place it in the queue; returns it with its id and status.

        A scheduled time in the past is an InputError and nothing is stored. ``validate`` may
        compute the goal pose (or raise AmbinavError): on error the mission is stored as
        ``failed`` with that reason and the error is raised again.
        """
        now = self.clock()
        check_not_past(mission.time, datetime.fromtimestamp(now, UTC))
        if mission.max_attempts < 1:
            raise InputError("max_attempts must be at least 1.")
        with self._tx() as con:
            seq = con.execute("SELECT COALESCE(MAX(seq), 0) + 1 FROM missions").fetchone()[0]
            if mission.id is None:
                mission.id = f"m{seq}"
            elif con.execute("SELECT 1 FROM missions WHERE id = ?", (mission.id,)).fetchone():
                raise InputError(f"a mission with id {mission.id!r} already exists.")
            mission.status, mission.reason, mission.attempts = Status.PENDING, None, 0
            mission.created = datetime.fromtimestamp(now, UTC)
            time_ts = None if mission.time is None else mission.time.timestamp()
            con.execute(
                "INSERT INTO missions (id, status, target, action, due_ts, time_ts, priority,"
                " max_attempts, created_ts, data) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (mission.id, Status.PENDING.value, mission.target, mission.action,
                 now if time_ts is None else time_ts, time_ts, mission.priority,
                 mission.max_attempts, now, json.dumps(_data(mission))))
            _event(con, mission.id, now, Status.PENDING, 0, None)
        error: AmbinavError | None = None
        if validate is not None:
            try:
                mission = validate(mission)
            except AmbinavError as e:
                error = e
        if error is not None:
            self._set(mission.id, Status.FAILED, str(error), expect=(Status.PENDING,))
            raise error
        self._set(mission.id, Status.SCHEDULED, None, expect=(Status.PENDING,),
                  data=_data(mission))
        return self.get(mission.id)

    def get(self, mission_id: str) -> Mission:
        row = self._con().execute("SELECT * FROM missions WHERE id = ?", (mission_id,)).fetchone()
        if row is None:
            raise NotFoundError(f"there is no mission {mission_id!r} in {self.path}.")
        return _mission(row)

    def list(self, status: Status | str | None = None, *, include_done: bool = True) -> list[Mission]:
        """Missions in queue order (due time, priority, order of adding), finished ones last."""
        sql, args = "SELECT * FROM missions", []
        if status is not None:
            sql, args = sql + " WHERE status = ?", [Status(status).value]
        elif not include_done:
            sql += " WHERE status NOT IN ('succeeded', 'failed', 'cancelled')"
        rows = self._con().execute(sql + " ORDER BY finished_ts IS NOT NULL, finished_ts,"
                                   " due_ts, priority DESC, seq", args).fetchall()
        return [_mission(r) for r in rows]

    def events(self, mission_id: str | None = None) -> list[dict]:
        """The history of status moves: ``{"mission", "ts", "status", "attempt", "reason"}``."""
        sql, args = "SELECT * FROM events", ()
        if mission_id is not None:
            sql, args = sql + " WHERE mission = ?", (mission_id,)
        return [dict(r) for r in self._con().execute(sql + " ORDER BY n", args).fetchall()]

    def cancel(self, mission_id: str, reason: str = "cancelled by the user") -> Mission:
        """Cancel a waiting mission at once; an active one is asked to stop (its runner cancels
        the navigation and records ``cancelled``)."""
        with self._tx() as con:
            row = con.execute("SELECT status FROM missions WHERE id = ?", (mission_id,)).fetchone()
            if row is None:
                raise NotFoundError(f"there is no mission {mission_id!r} in {self.path}.")
            status = Status(row["status"])
            if status in TERMINAL:
                raise InputError(f"mission {mission_id} is already {status.value}.")
            if status is Status.ACTIVE:
                con.execute("UPDATE missions SET cancel_requested = 1, reason = ? WHERE id = ?",
                            (reason, mission_id))
            else:
                self._move(con, mission_id, status, Status.CANCELLED, reason)
        return self.get(mission_id)

    # -- the run loop -----------------------------------------------------------------------

    def recover(self) -> list[Mission]:
        """Apply the crash rule to missions whose runner is gone; returns the missions moved."""
        now = self.clock()
        moved = []
        with self._tx() as con:
            for row in con.execute("SELECT * FROM missions WHERE status = 'active'").fetchall():
                stale = row["heartbeat_ts"] is None or now - row["heartbeat_ts"] > self.lease
                if row["owner"] == self.owner and not stale:
                    continue
                if _owner_alive(row["owner"]) and not stale:
                    continue
                n, cap = row["attempts"], row["max_attempts"]
                if row["cancel_requested"]:
                    new, why = Status.CANCELLED, "cancelled while its runner was down"
                elif n < cap:
                    new, why = Status.SCHEDULED, f"interrupted during attempt {n}; re-queued"
                else:
                    new, why = Status.FAILED, f"interrupted during attempt {n} of {cap}; not retried"
                self._move(con, row["id"], Status.ACTIVE, new, why)
                moved.append(row["id"])
        return [self.get(i) for i in moved]

    def next_due(self) -> Mission | None:
        """The mission that should run next, due or not (None when the queue is empty)."""
        row = self._con().execute(
            "SELECT * FROM missions WHERE status = 'scheduled' ORDER BY due_ts, priority DESC, seq"
            " LIMIT 1").fetchone()
        return None if row is None else _mission(row)

    def claim(self) -> Mission | None:
        """Atomically make the first due mission active for this runner (None if none is due or
        the robot is busy)."""
        now = self.clock()
        with self._tx() as con:
            if con.execute("SELECT 1 FROM missions WHERE status = 'active'").fetchone():
                return None  # one robot: one mission at a time
            row = con.execute(
                "SELECT * FROM missions WHERE status = 'scheduled' AND due_ts <= ?"
                " ORDER BY due_ts, priority DESC, seq LIMIT 1", (now,)).fetchone()
            if row is None:
                return None
            attempt = row["attempts"] + 1
            con.execute("UPDATE missions SET status = 'active', attempts = ?, owner = ?,"
                        " heartbeat_ts = ?, started_ts = ?, reason = NULL WHERE id = ?",
                        (attempt, self.owner, now, now, row["id"]))
            _event(con, row["id"], now, Status.ACTIVE, attempt, None)
        return self.get(row["id"])

    def finish(self, mission: Mission, outcome: Outcome) -> Mission:
        """Record the outcome of the attempt ``mission.attempts`` (ignored if that attempt is no
        longer the mission's current one)."""
        if outcome.status not in TERMINAL:
            raise ValueError(f"an outcome must be terminal, got {outcome.status}")
        with self._tx() as con:
            row = con.execute("SELECT status, attempts, data FROM missions WHERE id = ?",
                              (mission.id,)).fetchone()
            if row is None or row["status"] != "active" or row["attempts"] != mission.attempts:
                return self.get(mission.id)
            data = json.loads(row["data"])
            if outcome.goal is not None:
                data["goal"] = outcome.goal.as_list()
            if outcome.extra:
                data.setdefault("extra", {}).update(outcome.extra)
            con.execute("UPDATE missions SET data = ? WHERE id = ?", (json.dumps(data), mission.id))
            self._move(con, mission.id, Status.ACTIVE, outcome.status, outcome.reason)
        return self.get(mission.id)

    def run(self, executor: Executor, *, stop: threading.Event | None = None, poll: float = 0.5,
            until_idle: bool = False, on_change: Callable[[Mission], None] | None = None) -> int:
        """Run due missions one at a time until ``stop`` is set (or, with ``until_idle``, until
        nothing is scheduled any more). An executor that raises fails its mission with the
        error as the reason; the loop keeps running. Returns the number of missions run."""
        if not 0 < poll < float("inf"):  # 0 or less spun the CPU while waiting for a scheduled time
            raise InputError(f"poll must be a positive number of seconds, got {poll}.")
        stop = stop or threading.Event()
        ran = 0
        while not stop.is_set():
            for m in self.recover():
                on_change and on_change(m)
            m = self.claim()
            if m is None:
                nxt = self.next_due()
                if until_idle and nxt is None and not self.list(Status.ACTIVE):
                    break
                due = self.clock() if nxt is None or nxt.time is None else nxt.time.timestamp()
                stop.wait(min(poll, max(0.01, due - self.clock())) if nxt is not None else poll)
                continue
            on_change and on_change(m)
            self.finish_after(m, executor, on_change)
            ran += 1
        return ran

    def finish_after(self, m: Mission, executor: Executor,
                     on_change: Callable[[Mission], None] | None = None) -> Mission:
        """Execute an active mission with a heartbeat, then record its outcome."""
        cancel = threading.Event()
        done = threading.Event()
        beat = threading.Thread(target=self._heartbeat, args=(m, cancel, done), daemon=True)
        beat.start()
        try:
            outcome = executor(m, cancel)
        except AmbinavError as e:
            outcome = Outcome(Status.FAILED, str(e))
        except Exception as e:  # a bug in a navigator must not stop the robot's queue
            outcome = Outcome(Status.FAILED, f"internal error: {e.__class__.__name__}: {e}")
        finally:
            done.set()
            beat.join()
        out = self.finish(m, outcome)
        on_change and on_change(out)
        return out

    def _heartbeat(self, m: Mission, cancel: threading.Event, done: threading.Event) -> None:
        period = max(0.05, min(1.0, self.lease / 4))
        con = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
        try:
            while not done.wait(period):
                con.execute("UPDATE missions SET heartbeat_ts = ? WHERE id = ? AND attempts = ?",
                            (self.clock(), m.id, m.attempts))
                row = con.execute("SELECT cancel_requested, reason FROM missions WHERE id = ?",
                                  (m.id,)).fetchone()
                if row and row[0] and not cancel.is_set():
                    cancel.set()
        finally:
            con.close()

    # -- internals --------------------------------------------------------------------------

    def _set(self, mission_id: str, new: Status, reason: str | None, *, expect: tuple[Status, ...],
             data: dict | None = None) -> None:
        with self._tx() as con:
            row = con.execute("SELECT status FROM missions WHERE id = ?", (mission_id,)).fetchone()
            old = Status(row["status"])
            if old not in expect:
                raise InputError(f"mission {mission_id} is {old.value}, expected {expect[0].value}.")
            if data is not None:
                con.execute("UPDATE missions SET data = ? WHERE id = ?", (json.dumps(data), mission_id))
            self._move(con, mission_id, old, new, reason)

    def _move(self, con, mission_id: str, old: Status, new: Status, reason: str | None) -> None:
        check_transition(old, new, mission_id)
        now = self.clock()
        finished = now if new in TERMINAL else None
        con.execute("UPDATE missions SET status = ?, reason = ?, finished_ts = ?,"
                    " owner = CASE WHEN ? THEN NULL ELSE owner END WHERE id = ?",
                    (new.value, reason, finished, new is not Status.ACTIVE, mission_id))
        attempt = con.execute("SELECT attempts FROM missions WHERE id = ?", (mission_id,)).fetchone()[0]
        _event(con, mission_id, now, new, attempt, reason)


class _Tx:
    """BEGIN IMMEDIATE ... COMMIT: one writer at a time, all-or-nothing under SIGKILL."""

    def __init__(self, con: sqlite3.Connection):
        self.con = con

    def __enter__(self) -> sqlite3.Connection:
        self.con.execute("BEGIN IMMEDIATE")
        return self.con

    def __exit__(self, exc_type, exc, tb) -> None:
        self.con.execute("ROLLBACK" if exc_type else "COMMIT")


def _event(con, mission_id: str, ts: float, status: Status, attempt: int, reason: str | None) -> None:
    con.execute("INSERT INTO events (mission, ts, status, attempt, reason) VALUES (?, ?, ?, ?, ?)",
                (mission_id, ts, status.value, attempt, reason))


def _data(m: Mission) -> dict:
    """The fields that only the mission's own code reads, kept as JSON."""
    d = m.to_dict()
    return {k: d[k] for k in ("time_text", "position", "goal", "map", "grid", "extra")}


def _ts(v: float | None) -> datetime | None:
    return None if v is None else datetime.fromtimestamp(v, UTC)


def _mission(row: sqlite3.Row) -> Mission:
    data = json.loads(row["data"])
    return Mission(
        target=row["target"], action=row["action"], time=_ts(row["time_ts"]),
        time_text=data.get("time_text"), position=data.get("position"),
        goal=None if data.get("goal") is None else Pose2D(*data["goal"]),
        priority=row["priority"], status=Status(row["status"]), reason=row["reason"], id=row["id"],
        attempts=row["attempts"], max_attempts=row["max_attempts"], created=_ts(row["created_ts"]),
        started=_ts(row["started_ts"]), finished=_ts(row["finished_ts"]), map=data.get("map"),
        grid=data.get("grid"), extra=data.get("extra") or {})
