"""Imports every built-in perception backend so that it registers its name.

The ultralytics adapters (yolo, sam) import ultralytics only when one is made.
"""

from ambinav.perception import depth, sim, ssd, ultra  # noqa: F401
