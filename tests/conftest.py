"""Shared fixtures. Tests never reach the internet; servers bind to 127.0.0.1."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
