"""Occupancy grids and the map_server ``map.yaml`` + ``map.pgm`` pair.

``data`` follows nav_msgs/OccupancyGrid: int8 (rows, cols), row 0 at the bottom (the cell at
``origin``), values 0 free, 100 occupied, -1 unknown. The PGM is trinary: 0 occupied,
254 free, 205 unknown, with its first row at the top, as map_server reads it.

    grid = OccupancyGrid.load("out/render/map.yaml")
    grid.world_to_cell(np.array([[2.0, 3.0]]))  # (n, 2) int rows, cols
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from ambinav.errors import InputError, NotFoundError

FREE, OCCUPIED, UNKNOWN = 0, 100, -1


@dataclass
class OccupancyGrid:
    data: np.ndarray  # (rows, cols) int8
    resolution: float  # metres per cell
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)  # pose of the lower-left cell's corner

    @property
    def shape(self) -> tuple[int, int]:
        return self.data.shape

    def world_to_cell(self, xy: np.ndarray) -> np.ndarray:
        """(n, 2) map-frame points -> (n, 2) int (row, col); may lie outside the grid."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        col = np.floor((xy[:, 0] - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((xy[:, 1] - self.origin[1]) / self.resolution).astype(int)
        return np.stack([row, col], axis=1)

    def cell_to_world(self, rc: np.ndarray) -> np.ndarray:
        """(n, 2) (row, col) -> (n, 2) map-frame centres of those cells."""
        rc = np.asarray(rc, dtype=float).reshape(-1, 2)
        x = self.origin[0] + (rc[:, 1] + 0.5) * self.resolution
        y = self.origin[1] + (rc[:, 0] + 0.5) * self.resolution
        return np.stack([x, y], axis=1)

    def inside(self, rc: np.ndarray) -> np.ndarray:
        rc = np.asarray(rc).reshape(-1, 2)
        return (rc[:, 0] >= 0) & (rc[:, 0] < self.shape[0]) & (rc[:, 1] >= 0) & (rc[:, 1] < self.shape[1])

    def save(self, yaml_path: str | Path, image_name: str | None = None) -> Path:
        """Write ``map.yaml`` and its PGM beside it."""
        yaml_path = Path(yaml_path)
        yaml_path.parent.mkdir(parents=True, exist_ok=True)
        image_name = image_name or yaml_path.with_suffix(".pgm").name
        pgm = np.full(self.shape, 205, np.uint8)
        pgm[self.data == FREE] = 254
        pgm[self.data == OCCUPIED] = 0
        pgm = pgm[::-1]
        header = f"P5\n{pgm.shape[1]} {pgm.shape[0]}\n255\n".encode()
        (yaml_path.parent / image_name).write_bytes(header + pgm.tobytes())
        meta = {"image": image_name, "mode": "trinary", "resolution": float(self.resolution),
                "origin": [float(v) for v in self.origin], "negate": 0,
                "occupied_thresh": 0.65, "free_thresh": 0.196}
        yaml_path.write_text(yaml.safe_dump(meta, sort_keys=False))
        return yaml_path

    @classmethod
    def load(cls, yaml_path: str | Path) -> OccupancyGrid:
        yaml_path = Path(yaml_path)
        if not yaml_path.is_file():
            raise NotFoundError(f"{yaml_path}: no such map file.")
        try:
            meta = yaml.safe_load(yaml_path.read_text(encoding="utf-8"))
        except yaml.YAMLError as e:
            raise InputError(f"{yaml_path}: not valid YAML ({e.__class__.__name__}).") from None
        except UnicodeDecodeError:
            raise InputError(f"{yaml_path}: not a text file; give the map's .yaml, not its image.") from None
        if not isinstance(meta, dict):
            raise InputError(f"{yaml_path}: expected a mapping with image, resolution and origin.")
        for key in ("image", "resolution", "origin"):
            if key not in meta:
                raise InputError(f"{yaml_path}: missing field {key!r}.")
        try:
            res = float(meta["resolution"])
            origin = tuple(float(v) for v in meta["origin"])
        except (TypeError, ValueError):
            raise InputError(f"{yaml_path}: resolution and origin must be numbers.") from None
        if not (res > 0 and math.isfinite(res)) or len(origin) != 3 or not all(map(math.isfinite, origin)):
            raise InputError(f"{yaml_path}: resolution must be positive and origin [x, y, yaw] finite numbers.")
        try:
            occ_t, free_t = float(meta.get("occupied_thresh", 0.65)), float(meta.get("free_thresh", 0.196))
            negate = int(meta.get("negate", 0))
        except (TypeError, ValueError):
            raise InputError(f"{yaml_path}: occupied_thresh and free_thresh must be numbers, negate 0 or 1.") from None
        if not 0 <= free_t <= occ_t <= 1:
            raise InputError(f"{yaml_path}: need 0 <= free_thresh <= occupied_thresh <= 1, "
                             f"got {free_t} and {occ_t}.")
        pgm = _read_pgm(yaml_path.parent / str(meta["image"]))
        p = pgm.astype(float) / 255.0
        if not negate:
            p = 1.0 - p  # dark = occupied
        data = np.full(pgm.shape, UNKNOWN, np.int8)
        data[p > occ_t] = OCCUPIED
        data[p < free_t] = FREE
        return cls(data[::-1].copy(), res, origin)  # type: ignore[arg-type]


def _read_pgm(path: Path) -> np.ndarray:
    if not path.is_file():
        raise NotFoundError(f"{path}: the map image named in the yaml does not exist.")
    raw = path.read_bytes()
    tokens, pos = [], 0
    while len(tokens) < 4:  # magic, width, height, maxval; comments start with '#'
        while pos < len(raw) and raw[pos:pos + 1].isspace():
            pos += 1
        if raw[pos:pos + 1] == b"#":
            pos = raw.find(b"\n", pos) + 1 or len(raw)
            continue
        start = pos
        while pos < len(raw) and not raw[pos:pos + 1].isspace():
            pos += 1
        tokens.append(raw[start:pos])
    if tokens[0] != b"P5":
        raise InputError(f"{path}: only binary PGM (P5) maps are supported.")
    try:
        w, h, maxval = int(tokens[1]), int(tokens[2]), int(tokens[3])
    except ValueError:
        raise InputError(f"{path}: the PGM header (width, height, maxval) is cut off or not numbers.") from None
    body = raw[pos + 1:pos + 1 + w * h]
    if maxval > 255 or len(body) != w * h:
        raise InputError(f"{path}: truncated or 16-bit PGM ({len(body)} of {w * h} bytes).")
    return np.frombuffer(body, np.uint8).reshape(h, w)
