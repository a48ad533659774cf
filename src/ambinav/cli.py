"""The ``ambinav`` command line. Each package adds its own commands through ``<pkg>.cli.register``.

    ambinav --help
"""

from __future__ import annotations

import errno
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
    """Entry point: user errors print one line and exit 2; bugs keep their traceback.

    A user error is an AmbinavError, a command-line usage error (unknown option, missing
    argument, a value of the wrong type), or a file the system refuses (no such directory,
    permission denied, disk full); Ctrl-C prints one line and exits 130.
    """
    try:
        code = app(args=argv, standalone_mode=False)
    except AmbinavError as e:
        _fail(str(e), 2)
    except typer.TyperException as e:  # click's ClickException: usage errors, bad parameter values
        if type(e).__name__ == "NoArgsIsHelpError":  # the help is already printed
            raise SystemExit(e.exit_code) from None
        ctx = getattr(e, "ctx", None)
        hint = f"; see '{ctx.command_path} --help'" if ctx is not None else ""
        _fail(_sentence(e.format_message().rstrip(". ") + hint), e.exit_code)
    except typer.Abort:  # end of input at a prompt
        _fail("aborted.", 1)
    except OSError as e:
        if e.errno not in _USER_ERRNOS or e.filename is None:
            raise
        reason = (e.strerror or "cannot be used").lower()
        if e.errno == errno.EEXIST:  # mkdir(parents=True, exist_ok=True) met a file on the way
            reason = "exists and is not a directory"
        _fail(f"{e.filename}: {_sentence(reason)}", 2)
    # not standalone, typer returns the exit code of typer.Exit and turns Ctrl-C into Exit(130)
    if code == 130:
        _fail("interrupted.", 130)
    raise SystemExit(code if isinstance(code, int) and not isinstance(code, bool) else 0)


# Errors of the file system that the user's paths cause (not bugs): a one-line error each.
_USER_ERRNOS = {errno.ENOENT, errno.EACCES, errno.EPERM, errno.ENOTDIR, errno.EISDIR, errno.EEXIST,
                errno.EROFS, errno.ENOSPC, errno.ENAMETOOLONG, errno.EDQUOT}


def _sentence(text: str) -> str:
    """The message on one line, ending in a full stop."""
    text = " ".join(str(text).split())
    return text if text.endswith((".", "!", "?")) else text + "."


def _fail(message: str, code: int) -> None:
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(code) from None


if __name__ == "__main__":
    main()
