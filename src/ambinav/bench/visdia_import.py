"""Import the published VisDia data (one folder per space) into our dataset format.

    ambinav bench import-visdia VisDia/Meeting_room_I --out visdia-real/dataset.json

A space folder holds ``RGB_image/color_image_{0..7}.jpg``, LabelMe rectangle JSONs in
``Object_Bounding_Box/`` (labels like ``whiteboard2``), ``Object_coordinate_points.csv``
(``Objects,x-coordinate,y-coordinate``, names like ``chair_7``), robot pose logs and dialogue
CSVs: type A ``Question,Ground Truth,First Dialogue Turn,...`` and type B
``Question,First Dialogue Turn,Object Count (1st Turn),...``. Objects become a ground-truth
object map (id, category, centre, and the boxes they were labelled with); type-B turns keep
their counts, since the published data does not say which objects they cover.
"""

from __future__ import annotations

import csv
import json
import math
import re
import shutil
from pathlib import Path

import numpy as np

from ambinav.bench.dataset import Dataset, Item, Turn, save_dataset
from ambinav.errors import InputError, NotFoundError
from ambinav.geometry.camera import Pose2D
from ambinav.mapping.objectmap import MapObject, ObjectMap, SnapshotPoint, ViewRef

COORDS_FILE = "Object_coordinate_points.csv"
BOXES_DIR = "Object_Bounding_Box"
IMAGES_DIR = "RGB_image"

_ROMAN = {"i": "1", "ii": "2", "iii": "3", "iv": "4", "v": "5"}


def object_id(name: str) -> str:
    """``chair_7``, ``chair 7``, ``Chair7`` -> ``chair7`` (the published files spell ids three ways)."""
    return re.sub(r"[^0-9a-z]+", "", name.strip().lower())


def category_of(name: str) -> str:
    """``chair_7`` -> ``chair``; ``coffee_table2`` -> ``coffee table``."""
    words = re.sub(r"[\d\s_\-]+$", "", name.strip().lower())
    return re.sub(r"[_\-\s]+", " ", words).strip() or name.strip().lower()


def space_name(folder: str) -> str:
    """``Meeting_room_II`` -> ``meeting-room-2``; ``Cafeteria`` -> ``cafeteria``."""
    words = [w for w in re.split(r"[^0-9a-zA-Z]+", folder.lower()) if w]
    return "-".join(_ROMAN.get(w, w) for w in words) or folder


def is_space_folder(path: Path) -> bool:
    return (path / COORDS_FILE).is_file() or (path / IMAGES_DIR).is_dir()


def import_visdia(src: str | Path, out: str | Path, name: str = "visdia") -> Dataset:
    """Turn one space folder, or a folder of space folders, into ``out`` (dataset.json + maps)."""
    src = Path(src)
    if not src.is_dir():
        raise NotFoundError(f"{src}: no such folder.")
    spaces = [src] if is_space_folder(src) else sorted(p for p in src.iterdir() if p.is_dir() and is_space_folder(p))
    if not spaces:
        raise InputError(f"{src}: neither a VisDia space folder (no {COORDS_FILE} or {IMAGES_DIR}/) "
                         f"nor a folder of them.")
    out = Path(out)
    ds_path = out if out.suffix == ".json" else out / "dataset.json"
    root = ds_path.parent
    items: list[Item] = []
    warnings: list[str] = []
    for folder in spaces:
        space = space_name(folder.name)
        omap, images, notes = _space_map(folder, root / "spaces" / space)
        map_rel = (Path("spaces") / space / "objects.json").as_posix()
        omap.save(root / map_rel)
        warnings += [f"{space}: {n}" for n in notes]
        for csv_path in sorted(folder.glob("*.csv")):
            if csv_path.name == COORDS_FILE:
                continue
            got, notes = _dialogues(csv_path, space, map_rel, set(omap.by_id), images)
            items += got
            warnings += [f"{space}: {n}" for n in notes]
    seen: dict[str, int] = {}
    for it in items:  # two dialogue files of one kind in one space would repeat question numbers
        seen[it.id] = seen.get(it.id, 0) + 1
        if seen[it.id] > 1:
            it.id = f"{it.id}-{seen[it.id]}"
    if not items:
        raise InputError(f"{src}: no dialogue could be imported"
                         + (f" ({'; '.join(warnings)})." if warnings else "."))
    ds = Dataset(name, items, 1, root, {"source": "visdia", "warnings": warnings} if warnings else {"source": "visdia"})
    save_dataset(ds, ds_path)
    return ds


def _space_map(folder: Path, out_dir: Path) -> tuple[ObjectMap, list[str], list[str]]:
    """The ground-truth object map of one space, its copied images (relative paths) and warnings."""
    notes: list[str] = []
    coords = folder / COORDS_FILE
    if not coords.is_file():
        raise InputError(f"{folder}: missing {COORDS_FILE}.")
    objects: dict[str, MapObject] = {}
    with coords.open(encoding="utf-8-sig", newline="") as f:
        reader = csv.DictReader(f)
        cols = {(c or "").strip().lower(): c for c in (reader.fieldnames or [])}
        need = ("objects", "x-coordinate", "y-coordinate")
        if any(c not in cols for c in need):
            raise InputError(f"{coords}: expected columns Objects,x-coordinate,y-coordinate, "
                             f"got {','.join(reader.fieldnames or [])}.")
        for line, row in enumerate(reader, start=2):
            raw = (row[cols["objects"]] or "").strip()
            if not raw:
                continue
            try:
                x, y = float(row[cols["x-coordinate"]]), float(row[cols["y-coordinate"]])
            except (TypeError, ValueError):
                raise InputError(f"{coords}: line {line}: coordinates of {raw!r} are not numbers.") from None
            if not (math.isfinite(x) and math.isfinite(y)):
                raise InputError(f"{coords}: line {line}: coordinates of {raw!r} are not finite.")
            oid = object_id(raw)
            if oid in objects:
                raise InputError(f"{coords}: line {line}: object {raw!r} appears twice.")
            objects[oid] = MapObject(oid, category_of(raw), np.array([x, y, 0.0]), extra={"name": raw})
    images: list[str] = []
    img_dir = folder / IMAGES_DIR
    if img_dir.is_dir():
        (out_dir / "images").mkdir(parents=True, exist_ok=True)
        for p in sorted(img_dir.glob("color_image_*.*"), key=_image_index):
            shutil.copyfile(p, out_dir / "images" / p.name)
            images.append((Path("spaces") / out_dir.name / "images" / p.name).as_posix())
    box_dir = folder / BOXES_DIR
    for jp in sorted(box_dir.glob("*.json")) if box_dir.is_dir() else []:
        for label, bbox, view in _labelme_boxes(jp):
            oid = object_id(label)
            if oid not in objects:
                notes.append(f"{jp.name}: box {label!r} has no coordinates in {COORDS_FILE}; skipped")
                continue
            objects[oid].views.append(ViewRef("p1", view, bbox))
    pose, pose_note = _robot_pose(folder)
    if pose_note:
        notes.append(pose_note)
    sps = [SnapshotPoint("p1", pose)] if pose is not None else []
    # the map names its images relative to its own file (as "sweeps"), the items relative to the dataset
    beside = [f"images/{Path(p).name}" for p in images]
    omap = ObjectMap(list(objects.values()), sps, extra={"images": beside} if images else {})
    return omap, images, notes


def _image_index(path: Path) -> int:
    m = re.search(r"(\d+)", path.stem)
    return int(m.group(1)) if m else 0


def _labelme_boxes(path: Path) -> list[tuple[str, list[float], int]]:
    """(label, [x1, y1, x2, y2], view index) for every rectangle of a LabelMe 5.x file."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not a LabelMe JSON file ({e}).") from None
    if not isinstance(data, dict) or not isinstance(data.get("shapes"), list):
        raise InputError(f"{path}: not a LabelMe file (no 'shapes' list).")
    view = _image_index(Path(str(data.get("imagePath") or path.stem).replace("\\", "/")))
    out = []
    for i, shape in enumerate(data["shapes"]):
        if not isinstance(shape, dict) or shape.get("shape_type", "rectangle") != "rectangle":
            continue
        try:
            pts = np.asarray(shape["points"], dtype=float).reshape(-1, 2)
            label = str(shape["label"])
        except (KeyError, TypeError, ValueError):
            raise InputError(f"{path}: shapes[{i}] needs a label and two corner points.") from None
        if len(pts) < 2 or not np.all(np.isfinite(pts)):
            raise InputError(f"{path}: shapes[{i}] ({label}) needs two finite corner points.")
        # LabelMe keeps the corners in the order they were dragged; any two opposite corners
        x1, y1 = pts.min(axis=0)
        x2, y2 = pts.max(axis=0)
        out.append((label, [float(x1), float(y1), float(x2), float(y2)], view))
    return out


_POSE_KEYS = {"x": ("x", "pos_x", "position.x", "position_x", "pose.x"),
              "y": ("y", "pos_y", "position.y", "position_y", "pose.y"),
              "yaw": ("yaw", "theta", "heading", "th"),
              "qz": ("qz", "orientation.z", "orientation_z", "oz", "z_orientation"),
              "qw": ("qw", "orientation.w", "orientation_w", "ow", "w")}


def _robot_pose(folder: Path) -> tuple[Pose2D | None, str | None]:
    """The snapshot point's pose from the first robot pose log, read leniently.

    Accepts a CSV with x, y and yaw (or quaternion z, w) columns, or text with ``x: ..``,
    ``y: ..`` and ``yaw: ..`` / ``z: .. w: ..`` (as ``rostopic echo`` prints).
    """
    logs = sorted(p for p in folder.rglob("*") if p.is_file() and "pose" in p.name.lower()
                  and p.suffix.lower() in (".csv", ".txt", ".log", ".yaml", ".json"))
    if not logs:
        return None, "no robot pose log found; the map has no snapshot point"
    path = logs[0]
    text = path.read_text(encoding="utf-8", errors="replace")
    values: dict[str, float] = {}
    rows = list(csv.reader(text.splitlines()))
    if len(rows) >= 2 and rows[0] and not _is_number(rows[0][0]):
        header = [h.strip().lower() for h in rows[0]]
        first = rows[1]
        for key, names in _POSE_KEYS.items():
            for n in names:
                if n in header and header.index(n) < len(first) and _is_number(first[header.index(n)]):
                    values[key] = float(first[header.index(n)])
                    break
    if "x" not in values:
        for key in ("x", "y", "yaw", "theta", "z", "w"):
            m = re.search(rf"\b{key}\s*[:=]\s*(-?\d+(?:\.\d*)?(?:[eE]-?\d+)?)", text)
            if m:
                values[{"theta": "yaw", "z": "qz", "w": "qw"}.get(key, key)] = float(m.group(1))
    if "x" not in values or "y" not in values:
        return None, f"{path.name}: no x, y found; the map has no snapshot point"
    if "yaw" in values:
        yaw = values["yaw"]
    elif "qz" in values and "qw" in values:
        yaw = 2.0 * math.atan2(values["qz"], values["qw"])
    else:
        return Pose2D(values["x"], values["y"], 0.0), f"{path.name}: no heading found; yaw 0 assumed"
    return Pose2D(values["x"], values["y"], yaw), None


def _is_number(s: str) -> bool:
    try:
        return math.isfinite(float(s))
    except (TypeError, ValueError):
        return False


def _dialogues(path: Path, space: str, map_rel: str, ids: set[str],
               images: list[str]) -> tuple[list[Item], list[str]]:
    """Items of one dialogue CSV; its kind (A or B) follows from its header."""
    with path.open(encoding="utf-8-sig", newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [], [f"{path.name}: empty file; skipped"]
    header = [h.strip() for h in rows[0]]
    low = [h.lower() for h in header]
    turn_cols = [i for i, h in enumerate(low) if "dialogue turn" in h]
    count_cols = [i for i, h in enumerate(low) if h.startswith("object count")]
    if not turn_cols:
        return [], [f"{path.name}: no 'Dialogue Turn' columns; not a dialogue file, skipped"]
    kind = "A" if "ground truth" in low else "B" if count_cols else None
    if kind is None:
        raise InputError(f"{path}: a dialogue file needs a 'Ground Truth' column (type A) "
                         f"or 'Object Count' columns (type B).")
    if kind == "B" and len(count_cols) != len(turn_cols):
        raise InputError(f"{path}: {len(turn_cols)} dialogue turn columns but {len(count_cols)} object count columns.")
    q_col = low.index("question") if "question" in low else None
    gt_col = low.index("ground truth") if kind == "A" else None
    items, notes = [], []
    prefix = f"{space}-{kind.lower()}"
    for line, row in enumerate(rows[1:], start=2):
        row = row + [""] * (len(header) - len(row))
        texts = [row[c].strip() for c in turn_cols]
        n_turns = len(texts) - next((i for i, t in enumerate(reversed(texts)) if t), len(texts))
        if n_turns == 0:
            continue
        # a bad row is skipped with a note naming its line; the other rows are still imported
        if any(not t for t in texts[:n_turns]):
            notes.append(f"{path.name}: line {line}: a dialogue turn is empty before the last one; skipped")
            continue
        qid = row[q_col].strip() if q_col is not None and row[q_col].strip() else str(line - 1)
        item_id = f"{prefix}-{object_id(qid) or line - 1}"
        if kind == "A":
            raw = row[gt_col].strip()
            target = object_id(raw)
            if not raw or target not in ids:
                notes.append(f"{path.name}: line {line}: "
                             + (f"ground truth {raw!r} is not in {COORDS_FILE}" if raw else "the ground truth is empty")
                             + "; skipped")
                continue
            turns = [Turn(t, [target]) for t in texts[:n_turns]]
        else:
            target = None
            turns = []
            for t, c in zip(texts[:n_turns], count_cols[:n_turns], strict=True):
                val = row[c].strip()
                if not val.isdigit():
                    notes.append(f"{path.name}: line {line}: object count {val!r} of {t!r} is not a whole number; "
                                 "skipped")
                    break
                turns.append(Turn(t, None, int(val)))
            if len(turns) < n_turns:
                continue
        items.append(Item(item_id, space, kind, target, turns, snapshot_point="p1", map=map_rel,
                          extra={"question": qid, "source": path.name, "images": images}))
    return items, notes
