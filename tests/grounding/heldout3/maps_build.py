"""Writes maps/*.json: three generated scenes converted to object maps and the two hand-made rooms.

    .venv/bin/python tests/grounding/heldout3/maps_build.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from geo import scene_to_map  # noqa: E402
from rooms import LOBBY, WORKSHOP  # noqa: E402

SCENES = {"classroom": ("classroom", 5), "cafeteria": ("cafeteria", 9), "meeting2": ("meeting-room-2", 11)}


def build_maps() -> dict[str, dict]:
    from ambinav.sim.generate import generate_scene

    maps = {name: scene_to_map(generate_scene(space, seed)) for name, (space, seed) in SCENES.items()}
    maps["lobby"] = LOBBY
    maps["workshop"] = WORKSHOP
    return maps


if __name__ == "__main__":
    (HERE / "maps").mkdir(exist_ok=True)
    for name, m in build_maps().items():
        (HERE / "maps" / f"{name}.json").write_text(json.dumps(m, indent=1) + "\n", encoding="utf-8")
        print(name, len(m["objects"]), "objects")
