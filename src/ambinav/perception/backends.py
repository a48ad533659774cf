"""Imports every built-in perception backend so that it registers its name."""

from ambinav.perception import depth, sim, ssd  # noqa: F401
