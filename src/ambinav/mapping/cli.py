"""Commands of ambinav.mapping: ``map`` and ``map-error``.

    ambinav map out/render/p1 out/render/p2 --detector sim --segmenter sim --out out/map
    ambinav map-error out/map/objects.json scene.json --json
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import typer

from ambinav.errors import InputError


def find_sweep_dirs(paths: list[Path]) -> list[Path]:
    """Sweep directories named directly, or the sweep subdirectories of a render directory."""
    from ambinav.mapping.sweep import SWEEP_FILE

    out = []
    for p in paths:
        if (p / SWEEP_FILE).is_file() or not p.is_dir():
            out.append(p)  # load_sweep names the problem with a missing path
            continue
        subs = sorted(d for d in p.iterdir() if (d / SWEEP_FILE).is_file())
        if not subs:
            raise InputError(f"{p}: no {SWEEP_FILE} in it or in its subdirectories; is it a sweep directory?")
        out.extend(subs)
    return out


def check_one_scene(sweeps) -> None:
    """Refuse sweeps whose sweep.json names different scenes (``scene`` and ``scene_hash``, written
    by ``sim render``); sweeps that name none (a real robot's) are not checked."""
    groups: dict[tuple, list[str]] = {}
    for s in sweeps:
        if "scene" in s.extra:
            groups.setdefault((str(s.extra["scene"]), s.extra.get("scene_hash")), []).append(s.id)
    if len(groups) < 2:
        return
    names = {name for name, _ in groups}
    if len(names) == 1:
        parts = [f"{', '.join(ids)} (version {h})" for (_, h), ids in groups.items()]
        what = f"different versions of scene {next(iter(names))!r}: {'; '.join(parts)}"
    else:
        what = "different scenes: " + "; ".join(f"{', '.join(ids)} from {n!r}" for (n, _), ids in groups.items())
    raise InputError(f"these sweeps are from {what}; map one scene's sweeps (re-render into an empty "
                     "folder) or pass --allow-mixed.")


def run_map(sweep_dirs: list[Path], detector: str, segmenter: str, projection: str, out: Path,
            allow_mixed: bool = False) -> dict:
    """The ``map`` command's work; returns a summary."""
    import cv2

    from ambinav.mapping.draw_map import draw_object_map
    from ambinav.mapping.level1 import build_object_map, marked_views
    from ambinav.mapping.occupancy import OccupancyGrid
    from ambinav.mapping.sweep import load_sweep

    sweeps = [load_sweep(p) for p in find_sweep_dirs(sweep_dirs)]
    if not allow_mixed:
        check_one_scene(sweeps)
    seg = None if segmenter.lower() == "none" else segmenter
    omap = build_object_map(sweeps, detector=detector, segmenter=seg, projection=projection)
    out.mkdir(parents=True, exist_ok=True)
    # The views stay findable for resolvers that show them (vlm, hybrid) when the folder moves.
    omap.extra.update({"detector": detector, "segmenter": segmenter, "projection": projection,
                       "sweeps": [os.path.relpath(s.path.resolve(), out.resolve()) for s in sweeps]})
    omap.save(out / "objects.json")
    for sweep in sweeps:
        for view, img in zip(sweep.views, marked_views(omap, sweep), strict=True):
            cv2.imwrite(str(out / f"marked_{sweep.id}_{view.index}.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    grid = None
    for s in sweeps:
        for cand in (s.path.parent / "map.yaml", s.path / "map.yaml"):
            if grid is None and cand.is_file():
                grid = OccupancyGrid.load(cand)
    cv2.imwrite(str(out / "map_objects.png"), cv2.cvtColor(draw_object_map(omap, grid), cv2.COLOR_RGB2BGR))
    return {"objects": len(omap.objects), "sweeps": len(sweeps), "views": sum(len(s.views) for s in sweeps),
            "warnings": omap.warnings, "map": grid is not None}


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""

    @app.command("map")
    def map_cmd(
        sweep_dirs: list[Path] = typer.Argument(..., help="Sweep directories (or a render directory holding them)."),
        detector: str = typer.Option("sim", help="Detector backend: sim, ssd, yolo:PATH."),
        segmenter: str = typer.Option("sim", help="Segmenter backend: sim, depth, sam:PATH, none."),
        projection: str = typer.Option("pinhole", help="Projection model: pinhole or paper (Eq. 1)."),
        out: Path = typer.Option(..., help="Output directory."),
        allow_mixed: bool = typer.Option(False, "--allow-mixed",
                                         help="Fuse sweeps even when their sweep.json name different scenes."),
    ) -> None:
        """Level-1 mapping: objects.json, marked_<sweep>_<i>.png and map_objects.png."""
        from ambinav.geometry.projection import PROJECTIONS

        if projection not in PROJECTIONS:
            raise InputError(f"--projection {projection!r}: choose one of {', '.join(PROJECTIONS)}.")
        t0 = time.perf_counter()
        s = run_map(sweep_dirs, detector, segmenter, projection, out, allow_mixed)
        for w in s["warnings"]:
            print(f"warning: {w}", file=sys.stderr)
        print(f"{s['objects']} objects from {s['sweeps']} sweep(s), {s['views']} views, in "
              f"{time.perf_counter() - t0:.1f} s -> {out / 'objects.json'}"
              + ("" if s["map"] else " (no map.yaml found: map_objects.png on a blank canvas)"))

    @app.command("map-error")
    def map_error_cmd(
        objects: Path = typer.Argument(..., help="objects.json from `ambinav map`."),
        scene: Path = typer.Argument(..., help="The scene.json with the true positions."),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
        categories: str = typer.Option("", help="Only these scene categories, comma-separated (e.g. chair,table)."),
        radius: float = typer.Option(0.5, help="Match radius (m) for objects without a scene id."),
    ) -> None:
        """Level-1 error (the paper's Table II) and the share of scene objects found."""
        from ambinav.mapping.error import format_table, level1_error, load_truth
        from ambinav.mapping.objectmap import ObjectMap

        if not (radius > 0 and radius < float("inf")):
            raise InputError(f"--radius must be a positive number of metres, got {radius}.")
        cats = [c for c in categories.split(",") if c.strip()] or None
        res = level1_error(ObjectMap.load(objects), load_truth(scene), cats, radius)
        print(json.dumps(res) if as_json else format_table(res))
