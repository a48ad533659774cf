"""Commands of ambinav.web (registered on the main app by ambinav.cli).

    ambinav demo --out out/demo
"""

from pathlib import Path

import typer


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""

    @app.command()
    def demo(out: Path = typer.Option(Path("out/demo"), "--out", help="Output directory.")) -> None:
        """Render the built-in meeting room and write its contact sheet (provisional demo)."""
        from ambinav.sim.cli import render_with_progress
        from ambinav.sim.scene import SceneSpec, load_scene

        try:
            from ambinav.sim.generate import generate_scene

            spec = SceneSpec.model_validate(generate_scene("meeting-room-1", 0))
        except ImportError:
            spec = load_scene(Path(__file__).parents[1] / "sim" / "scenes" / "meeting-room.json")
        render_with_progress(spec, out)
        print(f"contact sheet: {out / 'contact.png'}")
        print(f"sweeps: {', '.join(str(out / p.id) for p in spec.snapshot_points)}; maps: {out / 'map.yaml'}")
