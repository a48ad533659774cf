"""Where model files live: a path given, else $AMBINAV_MODELS, else <repo>/models.

    bash scripts/fetch-models.sh        # or: make models
    find_model("object_detection_ssd_mobilenetv2_oidv4_fp16.tflite")

Nothing here downloads; a missing file is one clear error saying how to get it.
"""

from __future__ import annotations

import os
from pathlib import Path

from ambinav.errors import NotFoundError

REPO_MODELS = Path(__file__).resolve().parents[3] / "models"


def model_dirs() -> list[Path]:
    """The folders searched, in order."""
    dirs = []
    if os.environ.get("AMBINAV_MODELS"):
        dirs.append(Path(os.environ["AMBINAV_MODELS"]).expanduser())
    dirs += [REPO_MODELS, Path.cwd() / "models"]
    return list(dict.fromkeys(dirs))


def find_model(name: str, path: str | Path | None = None, *, how: str = "run `make models`") -> Path:
    """The model file ``name`` (or the file or folder ``path`` when given); NotFoundError if absent."""
    if path:
        p = Path(path).expanduser()
        if p.is_dir():
            p = p / name
        if not p.is_file():
            raise NotFoundError(f"model file {p} does not exist.")
        return p
    for d in model_dirs():
        if (d / name).is_file():
            return d / name
    where = ", ".join(str(d) for d in model_dirs())
    raise NotFoundError(f"model {name} not found in {where}; {how} (or set AMBINAV_MODELS).")
