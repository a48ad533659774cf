"""Commands of ambinav.sim: ``sim render`` and ``sim generate``.

    ambinav sim generate --space meeting-room-1 --seed 0 --out out/mr1
    ambinav sim render out/mr1/scene.json --out out/mr1/render
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer

sim_app = typer.Typer(no_args_is_help=True, help="Simulated rooms: generate scene specs, render sweeps and maps.")


@sim_app.command("render")
def render_cmd(
    scene: Path = typer.Argument(..., help="scene.json (DESIGN.md scene spec)."),
    out: Path = typer.Option(..., "--out", help="Output directory: one sweep directory per snapshot point, maps, contact sheets."),
    noise: bool = typer.Option(True, "--noise/--no-noise", help="Depth and RGB sensor noise models (on by default)."),
    omega: int = typer.Option(8, "--omega", help="Views per snapshot point, every 360°/omega from the robot's heading."),
    width: int = typer.Option(640, "--width", help="Image width in pixels."),
    height: int = typer.Option(480, "--height", help="Image height in pixels."),
    hfov: float = typer.Option(70.0, "--hfov", help="Horizontal field of view in degrees."),
    cam_height: float = typer.Option(1.1, "--cam-height", help="Camera height above the floor, m."),
    pitch: float = typer.Option(0.15, "--pitch", help="Camera pitch downward, rad."),
) -> None:
    """Render RGB, z-depth and instance masks at every snapshot point, plus the LiDAR map."""
    from ambinav.errors import InputError
    from ambinav.geometry.camera import CameraMount
    from ambinav.sim.scene import load_scene

    if not (1.0 <= hfov <= 170.0):
        raise InputError(f"--hfov must be between 1 and 170 degrees, got {hfov}.")
    spec = load_scene(scene)
    paths = render_with_progress(spec, out, noise=noise, omega=omega, width=width, height=height,
                                 hfov=math.radians(hfov), mount=CameraMount(height=cam_height, pitch=pitch))
    for p in paths:
        print(p)
    print(out / "map.yaml")
    print(out / "contact.png")


def render_with_progress(spec, out: Path, **kw) -> list[Path]:
    """``render_scene`` with a rich progress bar over the views."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ambinav.sim.render import render_scene

    with Progress(TextColumn("[bold]rendering[/] {task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), transient=False) as bar:
        task = bar.add_task(spec.name, total=kw.get("omega", 8) * max(1, len(spec.snapshot_points)))

        def step(done: int, total: int, label: str) -> None:
            bar.update(task, completed=done, description=f"{spec.name} {label}")

        return render_scene(spec, out, progress=step, **kw)


@sim_app.command("generate")
def generate_cmd(
    space: str = typer.Option(..., "--space", help="meeting-room-1, office, meeting-room-2, classroom or cafeteria."),
    out: Path = typer.Option(..., "--out", help="Directory for scene.json (or a .json file name)."),
    seed: int = typer.Option(0, "--seed", help="Layout seed; the same seed gives the same scene."),
) -> None:
    """Write a scene spec of one of the paper's five spaces."""
    from ambinav.sim.generate import generate_scene  # simgen's; imported only when used

    spec = generate_scene(space, seed)
    path = out if out.suffix == ".json" else out / "scene.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(spec, indent=1) + "\n", encoding="utf-8")
    print(path)


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""
    app.add_typer(sim_app, name="sim")
