"""Errors a user can cause. Each carries one sentence naming the file, field or value at fault.

The command line prints ``error: <message>`` and exits 2 for these; anything else is a bug and
keeps its traceback.
"""


class AmbinavError(Exception):
    """A problem with the user's input or environment, stated in one clear sentence."""


class InputError(AmbinavError):
    """A malformed file, a missing field or a value out of range."""


class NotFoundError(AmbinavError):
    """An id, file or object that does not exist."""
