"""The scheduler on real SQLite files: order, cancel, bad input, and SIGKILL of a real runner."""

import os
import random
import signal
import socket
import subprocess
import sys
import threading
import time
from collections import defaultdict
from datetime import UTC, datetime, timedelta
from pathlib import Path

import pytest

from ambinav.errors import InputError, NotFoundError
from ambinav.geometry.camera import Pose2D
from ambinav.mission.model import Mission, Status, parse_when
from ambinav.mission.scheduler import Outcome, Scheduler

CHILD = Path(__file__).with_name("crash_child.py")


def _later(seconds: float) -> datetime:
    return datetime.now(UTC) + timedelta(seconds=seconds)


def test_runs_in_time_then_priority_order(tmp_path):
    s = Scheduler(tmp_path / "m.db")
    base = _later(0.0)
    late = s.add(Mission(target="table1", time=base + timedelta(seconds=0.6)))
    low = s.add(Mission(target="chair1", priority=0))
    high = s.add(Mission(target="chair2", priority=5))
    soon = s.add(Mission(target="sofa1", time=base + timedelta(seconds=0.3), priority=9))
    assert [m.status for m in (late, low, high, soon)] == [Status.SCHEDULED] * 4
    order = []

    def executor(m, cancel):
        order.append(m.id)
        return Outcome(Status.SUCCEEDED, goal=Pose2D(1.0, 2.0, 0.5))

    assert s.run(executor, poll=0.02, until_idle=True) == 4
    # immediate missions are due when added, so both run before the scheduled ones;
    # among the two immediates the higher priority wins only on an equal due time.
    assert order[2:] == [soon.id, late.id]
    assert set(order[:2]) == {low.id, high.id}
    assert all(m.status is Status.SUCCEEDED for m in s.list())
    assert s.get(late.id).goal == Pose2D(1.0, 2.0, 0.5)
    assert s.get(late.id).started >= late.time


def test_equal_due_time_goes_by_priority(tmp_path):
    s = Scheduler(tmp_path / "m.db")
    t = _later(0.15)
    a = s.add(Mission(target="a", time=t, priority=1))
    b = s.add(Mission(target="b", time=t, priority=3))
    order = []
    s.run(lambda m, c: order.append(m.id) or Outcome(Status.SUCCEEDED), poll=0.02, until_idle=True)
    assert order == [b.id, a.id]


def test_past_time_and_unknown_ids_are_clear_errors(tmp_path):
    s = Scheduler(tmp_path / "m.db")
    with pytest.raises(InputError, match="in the past"):
        s.add(Mission(target="chair1", time=_later(-3600)))
    assert s.list() == []
    with pytest.raises(NotFoundError, match="no mission 'm9'"):
        s.cancel("m9")
    with pytest.raises(InputError, match="could not understand the time"):
        parse_when("at blorp o'clock")


@pytest.mark.parametrize("poll", [0.0, -1.0, float("nan")])
def test_a_poll_that_would_spin_is_refused(tmp_path, poll):
    s = Scheduler(tmp_path / "m.db")
    s.add(Mission(target="chair1", time=_later(3600)))
    with pytest.raises(InputError, match="poll must be a positive number of seconds"):
        s.run(lambda m, cancel: Outcome(Status.SUCCEEDED), poll=poll, until_idle=True)


def test_validate_failure_stores_a_failed_mission(tmp_path):
    s = Scheduler(tmp_path / "m.db")

    def validate(m):
        raise NotFoundError(f"there is no object {m.target!r} in the map.")

    with pytest.raises(NotFoundError):
        s.add(Mission(target="chair99"), validate=validate)
    (m,) = s.list()
    assert m.status is Status.FAILED and "chair99" in m.reason
    assert [e["status"] for e in s.events(m.id)] == ["pending", "failed"]


def test_failing_executor_fails_its_mission_and_the_queue_goes_on(tmp_path):
    s = Scheduler(tmp_path / "m.db")
    bad = s.add(Mission(target="chair1"))
    good = s.add(Mission(target="chair2"))

    def executor(m, cancel):
        if m.id == bad.id:
            raise InputError("the goal (9.0, 9.0) lies off the map.")
        if m.id == "never":
            raise RuntimeError
        return Outcome(Status.SUCCEEDED)

    s.run(executor, poll=0.02, until_idle=True)
    assert s.get(bad.id).status is Status.FAILED
    assert s.get(bad.id).reason == "the goal (9.0, 9.0) lies off the map."
    assert s.get(good.id).status is Status.SUCCEEDED


def test_cancel_waiting_and_active_missions(tmp_path):
    s = Scheduler(tmp_path / "m.db", lease=2.0)
    waiting = s.add(Mission(target="chair1", time=_later(60)))
    assert s.cancel(waiting.id).status is Status.CANCELLED
    with pytest.raises(InputError, match="already cancelled"):
        s.cancel(waiting.id)
    active = s.add(Mission(target="chair2"))
    started = threading.Event()

    def executor(m, cancel):
        started.set()
        assert cancel.wait(10), "the cancel request never reached the executor"
        return Outcome(Status.CANCELLED, "navigation cancelled")

    t = threading.Thread(target=s.run, args=(executor,), kwargs={"poll": 0.02, "until_idle": True})
    t.start()
    assert started.wait(5)
    other = Scheduler(tmp_path / "m.db")  # another process would do the same
    assert other.cancel(active.id, "the user changed their mind").status is Status.ACTIVE
    t.join(10)
    assert s.get(active.id).status is Status.CANCELLED


def test_restart_requeues_then_fails_an_interrupted_mission(tmp_path):
    db = tmp_path / "m.db"
    s = Scheduler(db)
    m = s.add(Mission(target="chair1", max_attempts=2))
    s.claim()
    ghost = f"{socket.gethostname()}:999999999"  # a runner process that no longer exists
    with s._tx() as con:
        con.execute("UPDATE missions SET owner = ?", (ghost,))
    fresh = Scheduler(db)
    (moved,) = fresh.recover()
    assert moved.status is Status.SCHEDULED and moved.reason == "interrupted during attempt 1; re-queued"
    fresh.claim()
    with fresh._tx() as con:
        con.execute("UPDATE missions SET owner = ?", (ghost,))
    (moved,) = Scheduler(db).recover()
    assert moved.status is Status.FAILED
    assert moved.reason == "interrupted during attempt 2 of 2; not retried"
    assert moved.id == m.id


def test_sigkill_at_random_moments_loses_nothing_and_runs_nothing_twice(tmp_path):
    db, log = tmp_path / "missions.db", tmp_path / "run.log"
    s = Scheduler(db)
    ids = [s.add(Mission(target=f"chair{i}", priority=i % 3, max_attempts=3,
                         time=None if i % 2 else _later(0.1 + 0.05 * i))).id for i in range(14)]
    rng = random.Random(7)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    kills = 0
    for _round in range(40):
        if all(m.status.terminal for m in s.list()):
            break
        proc = subprocess.Popen([sys.executable, str(CHILD), str(db), str(log)], env=env)
        if _round < 10:
            time.sleep(rng.uniform(0.3, 0.9))  # the interpreter needs ~0.3 s to import
            proc.send_signal(signal.SIGKILL)
            kills += 1
        proc.wait(60)
        with open(log, "a") as f:
            f.write(f"dead {proc.pid}\n")
    missions = {m.id: m for m in s.list()}
    assert sorted(missions) == sorted(ids), "a mission was lost"
    assert all(m.status.terminal for m in missions.values()), [m.to_dict() for m in missions.values()]

    # The log of executions: never two at once, never again after an end, at most max_attempts.
    running: dict[str, str] = {}
    ended: set[str] = set()
    starts = defaultdict(list)
    for line in log.read_text().splitlines():
        kind, *rest = line.split()
        if kind == "dead":
            running = {k: v for k, v in running.items() if v != rest[0]}
            continue
        mid, attempt, pid = rest
        if kind == "start":
            assert not running, f"{mid} started while {list(running)} was running"
            assert mid not in ended, f"{mid} ran again after it had finished"
            starts[mid].append(int(attempt))
            running[mid] = pid
        else:
            running.pop(mid)
            ended.add(mid)
    for mid, attempts in starts.items():
        assert attempts == sorted(set(attempts)) and max(attempts) <= 3, (mid, attempts)
        assert len(attempts) <= missions[mid].attempts
    for mid, m in missions.items():
        if m.status is Status.SUCCEEDED:
            # Its last attempt ran; "end" is logged just after the commit, so a kill between the
            # two leaves a committed success without its log line, never the reverse.
            assert starts[mid] and starts[mid][-1] == m.attempts, (mid, starts[mid], m.to_dict())
        else:
            assert m.status is Status.FAILED and "not retried" in m.reason, m.to_dict()
        claims = [e for e in s.events(mid) if e["status"] == "active"]
        assert [e["attempt"] for e in claims] == list(range(1, m.attempts + 1))
    assert kills >= 4
    requeued = [e for e in s.events() if e["status"] == "scheduled" and e["reason"]]
    assert requeued, "no kill hit a running mission: the test proved nothing"
