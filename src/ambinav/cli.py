"""The ``ambinav`` command line. Each package adds its own commands through ``<pkg>.cli.register``.

    ambinav --help
"""

from __future__ import annotations

import importlib
import sys

import typer

from ambinav.errors import AmbinavError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Send an indoor robot to an object by talking to it.")

# Packages that contribute commands, in the order --help lists them.
COMMAND_MODULES = [
    "ambinav.web.cli",        # demo, serve
    "ambinav.sim.cli",        # sim render, sim generate
    "ambinav.mapping.cli",    # map, map-error
    "ambinav.grounding.cli",  # ground, chat
    "ambinav.bench.cli",      # bench generate, run, tokens, import-visdia
    "ambinav.mission.cli",    # mission ...
    "ambinav.speech.cli",     # transcribe
]



@app.callback()
def _root() -> None:
    """Send an indoor robot to an object by talking to it."""


@app.command()
def version() -> None:
    """Print the ambinav version."""
    from ambinav import __version__

    print(__version__)


for _name in COMMAND_MODULES:
    importlib.import_module(_name).register(app)


def main(argv: list[str] | None = None) -> None:
    """Entry point: user errors print one line and exit 2; bugs keep their traceback."""
    try:
        app(args=argv)
    except AmbinavError as e:
        print(f"error: {e}", file=sys.stderr)
        raise SystemExit(2) from None


if __name__ == "__main__":
    main()
