"""Imports every built-in perception backend so that it registers its name."""

from ambinav.perception import ssd  # noqa: F401
