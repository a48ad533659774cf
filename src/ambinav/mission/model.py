"""The Mission record, its status lifecycle, and the parsing of when it should run.

    m = Mission(target="chair7", time=parse_when("in 10 minutes"))
    m.status                    # Status.PENDING until a Scheduler places it

Lifecycle: ``pending -> scheduled -> active -> succeeded | failed | cancelled``; a mission that
was ``active`` when its runner died goes back to ``scheduled`` (re-queued) or to ``failed`` by
the rule in ``ambinav.mission.scheduler``. Every terminal state carries a reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta
from enum import StrEnum

from ambinav.errors import InputError
from ambinav.geometry.camera import Pose2D


class Status(StrEnum):
    PENDING = "pending"
    SCHEDULED = "scheduled"
    ACTIVE = "active"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELLED = "cancelled"

    @property
    def terminal(self) -> bool:
        return self in TERMINAL


TERMINAL = frozenset({Status.SUCCEEDED, Status.FAILED, Status.CANCELLED})

# Allowed moves; ACTIVE -> SCHEDULED is the re-queue of an interrupted mission.
TRANSITIONS: dict[Status, frozenset[Status]] = {
    Status.PENDING: frozenset({Status.SCHEDULED, Status.FAILED, Status.CANCELLED}),
    Status.SCHEDULED: frozenset({Status.ACTIVE, Status.FAILED, Status.CANCELLED}),
    Status.ACTIVE: frozenset({Status.SUCCEEDED, Status.FAILED, Status.CANCELLED, Status.SCHEDULED}),
    Status.SUCCEEDED: frozenset(),
    Status.FAILED: frozenset(),
    Status.CANCELLED: frozenset(),
}

ACTIONS = ("go_to", "find", "take", "bring", "look_at", "wait_at")


def check_transition(old: Status, new: Status, mission_id: str = "?") -> None:
    """Raise InputError when ``old -> new`` is not a move of the lifecycle."""
    if new not in TRANSITIONS[old]:
        raise InputError(f"mission {mission_id} is {old.value} and cannot become {new.value}.")


@dataclass
class Mission:
    """One job for the robot: go to ``target`` (an object id of the map) and do ``action`` there.

    ``time`` is when to start (timezone-aware; None = as soon as the robot is free);
    ``goal`` is the map-frame pose the robot drives to, filled in when the goal is computed;
    ``map`` / ``grid`` name the objects.json and map.yaml the goal is computed on.
    """

    target: str
    action: str = "go_to"
    time: datetime | None = None
    time_text: str | None = None
    position: str | None = None  # the positional phrase as the user said it
    goal: Pose2D | None = None
    priority: int = 0  # higher runs first among missions due at the same time
    status: Status = Status.PENDING
    reason: str | None = None
    id: str | None = None
    attempts: int = 0
    max_attempts: int = 2
    created: datetime | None = None
    started: datetime | None = None
    finished: datetime | None = None
    map: str | None = None
    grid: str | None = None
    extra: dict = field(default_factory=dict)

    @property
    def immediate(self) -> bool:
        return self.time is None

    def to_dict(self) -> dict:
        def iso(t: datetime | None) -> str | None:
            return None if t is None else t.isoformat(timespec="seconds")

        return {"id": self.id, "target": self.target, "action": self.action, "time": iso(self.time),
                "time_text": self.time_text, "position": self.position,
                "goal": None if self.goal is None else [round(v, 4) for v in self.goal.as_list()],
                "priority": self.priority, "status": self.status.value, "reason": self.reason,
                "attempts": self.attempts, "max_attempts": self.max_attempts,
                "created": iso(self.created), "started": iso(self.started),
                "finished": iso(self.finished), "map": self.map, "grid": self.grid,
                "extra": self.extra}

    @classmethod
    def from_dict(cls, d: dict, where: str = "mission") -> Mission:
        """The inverse of ``to_dict``; only ``target`` is required."""
        if not isinstance(d, dict) or not d.get("target"):
            raise InputError(f"{where}: a mission needs a 'target' object id.")
        action = str(d.get("action") or "go_to")
        if action not in ACTIONS:
            raise InputError(f"{where}: unknown action {action!r}; choose one of: {', '.join(ACTIONS)}.")
        try:
            priority = int(d.get("priority", 0))
        except (TypeError, ValueError):
            raise InputError(f"{where}: priority must be an integer, got {d.get('priority')!r}.") from None
        try:
            status = Status(d.get("status", "pending"))
        except ValueError:
            raise InputError(f"{where}: unknown status {d.get('status')!r}.") from None
        return cls(
            target=str(d["target"]), action=action, time=_parse_iso(d.get("time"), f"{where}.time"),
            time_text=d.get("time_text"), position=d.get("position"),
            goal=None if d.get("goal") is None else Pose2D.parse(d["goal"], f"{where}.goal"),
            priority=priority, status=status, reason=d.get("reason"), id=d.get("id"),
            attempts=int(d.get("attempts", 0)), max_attempts=int(d.get("max_attempts", 2)),
            created=_parse_iso(d.get("created"), f"{where}.created"),
            started=_parse_iso(d.get("started"), f"{where}.started"),
            finished=_parse_iso(d.get("finished"), f"{where}.finished"),
            map=d.get("map"), grid=d.get("grid"), extra=dict(d.get("extra") or {}))


def now_utc() -> datetime:
    return datetime.now(UTC)


def parse_when(text: str | None, now: datetime | None = None) -> datetime | None:
    """When a mission should start, from what the user said: None for "now" / no time.

    Accepts ISO 8601 ("2026-12-12T15:00"), clock times ("at 15:00", "at 3 pm": the next such
    time, today or tomorrow), relative times ("in 10 minutes") and dates ("tomorrow at 9").
    Naive times are local time. Returns a timezone-aware datetime.

        parse_when("in 10 minutes", now=datetime(2026, 12, 12, 16, 0).astimezone())
    """
    if text is None or not str(text).strip():
        return None
    s = str(text).strip()
    if s.lower() in ("now", "right now", "immediately", "asap", "at once"):
        return None
    now = (now or datetime.now()).astimezone()
    try:
        t = datetime.fromisoformat(s)
    except ValueError:
        t = None
    if t is None:
        import dateparser  # slow to import; only needed for spoken times

        clean = s.lower().removeprefix("at ").strip() if s.lower().startswith("at ") else s
        t = dateparser.parse(clean, settings={
            "RELATIVE_BASE": now.replace(tzinfo=None), "PREFER_DATES_FROM": "future",
            "RETURN_AS_TIMEZONE_AWARE": False})
        if t is None:
            raise InputError(f"could not understand the time {s!r}; say e.g. 'at 15:00' or 'in 10 minutes'.")
    if t.tzinfo is None:
        t = t.replace(tzinfo=now.tzinfo)
    return t


def check_not_past(t: datetime | None, now: datetime | None = None, grace: float = 5.0) -> None:
    """InputError when ``t`` lies in the past (beyond a few seconds of clock slack)."""
    if t is None:
        return
    now = now or now_utc()
    if (now - t).total_seconds() > grace:
        ago = _human(now - t)
        raise InputError(f"the scheduled time {t.isoformat(timespec='minutes')} is in the past ({ago} ago).")


def _human(dt: timedelta) -> str:
    s = dt.total_seconds()
    if s < 120:
        return f"{math.floor(s)} s"
    if s < 7200:
        return f"{math.floor(s / 60)} min"
    if s < 172800:
        return f"{s / 3600:.1f} h"
    return f"{s / 86400:.0f} days"


def _parse_iso(value, where: str) -> datetime | None:
    if value is None or value == "":
        return None
    if isinstance(value, datetime):
        return value if value.tzinfo else value.astimezone()
    try:
        t = datetime.fromisoformat(str(value))
    except ValueError:
        raise InputError(f"{where}: expected an ISO 8601 time, got {value!r}.") from None
    return t if t.tzinfo else t.astimezone()


def mission_from_spec(spec, target: str, **kwargs) -> Mission:
    """A Mission for ``target`` from the dialogue's MissionSpec (action, time, position).

        mission_from_spec(session.resolutions[0].mission, session.target, map="out/objects.json")
    """
    if spec is None:
        return Mission(target=target, **kwargs)
    when = spec.time or spec.time_text
    action = spec.action if spec.action in ACTIONS else "go_to"
    extra = dict(kwargs.pop("extra", {}) or {})
    if spec.action not in ACTIONS:
        extra["requested_action"] = spec.action
    if spec.destination:
        extra["destination"] = spec.destination
    return Mission(target=target, action=action, time=parse_when(when), time_text=spec.time_text,
                   position=spec.position, extra=extra, **kwargs)
