"""What the console keeps across restarts, in the scheduler's SQLite file beside its missions.

    store = Store("out/console/console.db")
    mid = store.add_map(omap, grid="render/map.yaml", scene="scene.json", sweeps={"p1": "render/p1"})
    store.latest_map()            # MapRecord: the map the robot uses now
    did = store.add_dialogue(mid); store.save_dialogue(did, turns, transcript, target, mission_id)

Tables ``console_maps`` (every object map version with the files it belongs to),
``console_dialogues`` (the turns said, so a dialogue is replayed after a restart, and its
transcript) and ``console_state`` (small values: the robot's last pose). The missions
themselves live in the scheduler's own tables of the same file.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from ambinav.errors import InputError, NotFoundError
from ambinav.mapping.objectmap import ObjectMap

_SCHEMA = """
CREATE TABLE IF NOT EXISTS console_maps (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  created_ts REAL NOT NULL,
  label TEXT NOT NULL,
  objects TEXT NOT NULL,
  digest TEXT NOT NULL,
  grid TEXT,
  scene TEXT,
  sweeps TEXT NOT NULL,
  notes TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS console_dialogues (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id INTEGER NOT NULL,
  created_ts REAL NOT NULL,
  updated_ts REAL NOT NULL,
  turns TEXT NOT NULL,
  transcript TEXT NOT NULL,
  target TEXT,
  mission TEXT
);
CREATE TABLE IF NOT EXISTS console_state (key TEXT PRIMARY KEY, value TEXT NOT NULL);
"""


@dataclass
class MapRecord:
    """One object map version: the map, the occupancy map and scene it goes with, and its
    sweeps (sweep id -> directory)."""

    id: int
    created: float
    label: str
    omap: ObjectMap
    grid: str | None
    scene: str | None
    sweeps: dict[str, str]
    notes: list[str] = field(default_factory=list)


@dataclass
class DialogueRecord:
    id: str
    map_id: int
    created: float
    updated: float
    turns: list[str]
    transcript: dict
    target: str | None
    mission: str | None


class Store:
    """The console's tables; one connection per thread, each write one transaction."""

    def __init__(self, db_path: str | Path):
        self.path = Path(db_path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._local = threading.local()
        try:
            con = self._con()
            con.execute("PRAGMA journal_mode=WAL")
            con.executescript(_SCHEMA)
        except sqlite3.DatabaseError as e:
            raise InputError(f"{self.path}: not a console database ({e}).") from None

    def _con(self) -> sqlite3.Connection:
        con = getattr(self._local, "con", None)
        if con is None:
            con = sqlite3.connect(self.path, timeout=30.0, isolation_level=None, check_same_thread=False)
            con.row_factory = sqlite3.Row
            con.execute("PRAGMA busy_timeout=30000")
            self._local.con = con
        return con

    # -- maps ------------------------------------------------------------------------------

    def add_map(self, omap: ObjectMap, *, label: str, grid: str | Path | None, scene: str | Path | None,
                sweeps: dict[str, str], notes: list[str] | None = None) -> int:
        text = json.dumps(omap.to_dict())
        cur = self._con().execute(
            "INSERT INTO console_maps (created_ts, label, objects, digest, grid, scene, sweeps, notes)"
            " VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (time.time(), label, text, hashlib.sha256(text.encode()).hexdigest(),
             None if grid is None else str(grid), None if scene is None else str(scene),
             json.dumps(sweeps), json.dumps(notes or [])))
        return int(cur.lastrowid)

    def latest_map(self) -> MapRecord | None:
        row = self._con().execute("SELECT * FROM console_maps ORDER BY id DESC LIMIT 1").fetchone()
        return None if row is None else _map(row)

    def get_map(self, map_id: int) -> MapRecord:
        row = self._con().execute("SELECT * FROM console_maps WHERE id = ?", (map_id,)).fetchone()
        if row is None:
            raise NotFoundError(f"there is no map {map_id} in {self.path}.")
        return _map(row)

    def find_map(self, omap: ObjectMap) -> int | None:
        """The id of a stored map with exactly this content, if any."""
        digest = hashlib.sha256(json.dumps(omap.to_dict()).encode()).hexdigest()
        row = self._con().execute("SELECT id FROM console_maps WHERE digest = ? ORDER BY id DESC LIMIT 1",
                                  (digest,)).fetchone()
        return None if row is None else int(row["id"])

    def list_maps(self) -> list[dict]:
        rows = self._con().execute("SELECT id, created_ts, label FROM console_maps ORDER BY id").fetchall()
        return [{"id": r["id"], "created": r["created_ts"], "label": r["label"]} for r in rows]

    # -- dialogues ---------------------------------------------------------------------------

    def add_dialogue(self, map_id: int) -> str:
        now = time.time()
        cur = self._con().execute(
            "INSERT INTO console_dialogues (map_id, created_ts, updated_ts, turns, transcript)"
            " VALUES (?, ?, ?, '[]', '{}')", (map_id, now, now))
        return f"d{cur.lastrowid}"

    def save_dialogue(self, did: str, turns: list[str], transcript: dict, target: str | None,
                      mission: str | None) -> None:
        self._con().execute(
            "UPDATE console_dialogues SET turns = ?, transcript = ?, target = ?, mission = ?, updated_ts = ?"
            " WHERE id = ?", (json.dumps(turns), json.dumps(transcript), target, mission, time.time(), _num(did)))

    def get_dialogue(self, did: str) -> DialogueRecord:
        row = self._con().execute("SELECT * FROM console_dialogues WHERE id = ?", (_num(did),)).fetchone()
        if row is None:
            raise NotFoundError(f"there is no dialogue {did!r}.")
        return _dialogue(row)

    def list_dialogues(self, limit: int = 50) -> list[DialogueRecord]:
        rows = self._con().execute("SELECT * FROM console_dialogues ORDER BY id DESC LIMIT ?", (limit,)).fetchall()
        return [_dialogue(r) for r in rows]

    # -- small values ------------------------------------------------------------------------

    def put(self, key: str, value) -> None:
        self._con().execute("INSERT INTO console_state (key, value) VALUES (?, ?) ON CONFLICT(key)"
                            " DO UPDATE SET value = excluded.value", (key, json.dumps(value)))

    def get(self, key: str, default=None):
        row = self._con().execute("SELECT value FROM console_state WHERE key = ?", (key,)).fetchone()
        return default if row is None else json.loads(row["value"])


def _num(did: str) -> int:
    s = str(did)
    if not (s.startswith("d") and s[1:].isdigit()):
        raise NotFoundError(f"there is no dialogue {did!r}.")
    return int(s[1:])


def _map(row) -> MapRecord:
    omap = ObjectMap.from_dict(json.loads(row["objects"]), f"stored map {row['id']}")
    return MapRecord(int(row["id"]), row["created_ts"], row["label"], omap, row["grid"], row["scene"],
                     json.loads(row["sweeps"]), json.loads(row["notes"]))


def _dialogue(row) -> DialogueRecord:
    return DialogueRecord(f"d{row['id']}", int(row["map_id"]), row["created_ts"], row["updated_ts"],
                          json.loads(row["turns"]), json.loads(row["transcript"]), row["target"], row["mission"])
