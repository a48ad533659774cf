"""The VisDia dataset file (``dataset.json``, a DESIGN.md contract) as plain records.

    ds = load_dataset("visdia/dataset.json")
    ds.items[0].truth          # [["chair-1", "chair-4"], ["chair-4"]]: scene ids per turn

Paths inside the file (``scene``, ``render``, ``map``) are relative to the file's folder.
An item imported from the published VisDia data may know only how many objects a turn
covers (``count``) and not which (``candidates`` null); metrics that need ids then report
None.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from ambinav.errors import InputError, NotFoundError

DATASET_FILE = "dataset.json"


@dataclass
class Turn:
    text: str
    candidates: list[str] | None  # scene ids the turn covers (cumulative), None when unknown
    count: int | None = None  # how many objects it covers, when only that is known
    relation: list[dict] | None = None  # the constraints the generator said (for reading, not for resolvers)

    def to_dict(self) -> dict:
        d: dict = {"text": self.text, "candidates": self.candidates}
        if self.count is not None:
            d["count"] = self.count
        if self.relation is not None:
            d["relation"] = self.relation
        return d


@dataclass
class Item:
    id: str
    space: str
    type: str  # "A" or "B"
    target: str | None
    turns: list[Turn]
    scene: str | None = None  # scene spec path (relative to the dataset file)
    snapshot_point: str | None = None
    render: str | None = None  # folder with one sweep directory per snapshot point
    map: str | None = None  # a ready object map (imported data, no sweeps)
    extra: dict = field(default_factory=dict)

    @property
    def truth(self) -> list[list[str]] | None:
        """Ground-truth id sets per turn, None when any turn lacks ids."""
        if any(t.candidates is None for t in self.turns):
            return None
        return [list(t.candidates) for t in self.turns]

    @property
    def texts(self) -> list[str]:
        return [t.text for t in self.turns]

    def to_dict(self) -> dict:
        d = dict(self.extra)
        d.update({"id": self.id, "space": self.space, "scene": self.scene,
                  "snapshot_point": self.snapshot_point, "type": self.type, "target": self.target,
                  "turns": [t.to_dict() for t in self.turns]})
        for key in ("render", "map"):
            if getattr(self, key) is not None:
                d[key] = getattr(self, key)
        return d

    @classmethod
    def from_dict(cls, d: dict, where: str) -> Item:
        if not isinstance(d, dict):
            raise InputError(f"{where}: expected an object.")
        for key in ("id", "space", "type", "turns"):
            if key not in d:
                raise InputError(f"{where}: missing field {key!r}.")
        where = f"{where} ({d['id']})"
        kind = str(d["type"]).upper()
        if kind not in ("A", "B"):
            raise InputError(f"{where}: type must be 'A' or 'B', got {d['type']!r}.")
        if not isinstance(d["turns"], list) or not d["turns"]:
            raise InputError(f"{where}: 'turns' must be a non-empty list.")
        turns = []
        for i, t in enumerate(d["turns"]):
            if not isinstance(t, dict) or not isinstance(t.get("text"), str) or not t["text"].strip():
                raise InputError(f"{where}: turns[{i}] needs a non-empty 'text'.")
            cands = t.get("candidates")
            if cands is not None and not (isinstance(cands, list) and all(isinstance(c, str) for c in cands)):
                raise InputError(f"{where}: turns[{i}].candidates must be a list of id strings or null.")
            count = t.get("count")
            if count is not None and (not isinstance(count, int) or count < 0):
                raise InputError(f"{where}: turns[{i}].count must be a non-negative integer.")
            turns.append(Turn(t["text"], cands, count, t.get("relation")))
        target = d.get("target")
        if kind == "A" and target is None:
            raise InputError(f"{where}: a type-A item needs a target.")
        known = {"id", "space", "scene", "snapshot_point", "type", "target", "turns", "render", "map"}
        return cls(str(d["id"]), str(d["space"]), kind, None if target is None else str(target), turns,
                   d.get("scene"), d.get("snapshot_point"), d.get("render"), d.get("map"),
                   {k: v for k, v in d.items() if k not in known})


@dataclass
class Dataset:
    name: str
    items: list[Item]
    version: int = 1
    root: Path = Path(".")
    extra: dict = field(default_factory=dict)

    def resolve(self, rel: str | None) -> Path | None:
        """A path named in the file, made absolute against the file's folder."""
        return None if rel is None else (self.root / rel)

    def spaces(self) -> list[str]:
        """Space names in first-seen order."""
        return list(dict.fromkeys(it.space for it in self.items))

    def to_dict(self) -> dict:
        d = dict(self.extra)
        d.update({"name": self.name, "version": self.version, "items": [it.to_dict() for it in self.items]})
        return d


def save_dataset(ds: Dataset, path: str | Path) -> Path:
    path = Path(path)
    if path.suffix != ".json":
        path = path / DATASET_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(ds.to_dict(), indent=1, ensure_ascii=False), encoding="utf-8")
    return path


def load_dataset(path: str | Path) -> Dataset:
    """Read ``dataset.json`` (or the folder holding it)."""
    path = Path(path)
    if path.is_dir():
        path = path / DATASET_FILE
    if not path.is_file():
        raise NotFoundError(f"{path}: no such dataset file.")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e.msg} at line {e.lineno}).") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text.") from None
    if not isinstance(data, dict) or not isinstance(data.get("items"), list):
        raise InputError(f"{path}: expected an object with an 'items' list.")
    items = [Item.from_dict(d, f"{path}: items[{i}]") for i, d in enumerate(data["items"])]
    seen: set[str] = set()
    for it in items:
        if it.id in seen:
            raise InputError(f"{path}: item id {it.id!r} appears twice.")
        seen.add(it.id)
    return Dataset(str(data.get("name", path.parent.name)), items, int(data.get("version", 1)),
                   path.parent, {k: v for k, v in data.items() if k not in ("name", "version", "items")})
