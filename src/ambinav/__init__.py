"""ambinav: send an indoor robot to an object by talking to it.

    ambinav demo --out out/demo
"""

import os as _os

# Headless rendering on the CPU: MuJoCo reads this at import, so set it before anyone imports it.
_os.environ.setdefault("MUJOCO_GL", "egl")
_os.environ.setdefault("PYOPENGL_PLATFORM", _os.environ["MUJOCO_GL"])

__version__ = "0.1.0"
