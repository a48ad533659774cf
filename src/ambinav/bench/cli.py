"""Commands of ambinav.bench (registered on the main app by ambinav.cli)."""

import typer


def register(app: typer.Typer) -> None:
    """Add this package's commands to the main app."""
