"""A small MuJoCo meeting corner (a table, chairs, a cabinet against the wall) rendered as a real
sweep: RGB, z-depth and instance images, written and read back through the sweep directory format.

The simulator's own renderer (ambinav.sim.render) builds whole rooms; these tests only need a
few real renders of furniture, so the scene is written here in MJCF directly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ambinav.geometry.camera import CameraIntrinsics, CameraMount, Pose2D, T_map_cam_from
from ambinav.mapping.sweep import Sweep, View, load_sweep, save_sweep

ROBOT = Pose2D(0.0, 0.0, 0.0)
MOUNT = CameraMount(height=1.1, pitch=math.radians(15))


def _box(name, pos, size, rgba):
    return (f'<geom name="{name}" type="box" pos="{pos[0]} {pos[1]} {pos[2]}" '
            f'size="{size[0] / 2} {size[1] / 2} {size[2] / 2}" rgba="{rgba}"/>')


def _table(name, x, y, length=1.6, width=0.8, height=0.74, rgba="0.55 0.36 0.2 1"):
    parts = [_box(f"{name}_top", (0, 0, height - 0.02), (length, width, 0.04), rgba)]
    for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)]):
        parts.append(_box(f"{name}_leg{i}", (sx * (length / 2 - 0.06), sy * (width / 2 - 0.06),
                                              (height - 0.04) / 2), (0.05, 0.05, height - 0.04),
                          "0.25 0.25 0.25 1"))
    return f'<body name="{name}" pos="{x} {y} 0">' + "".join(parts) + "</body>"


def _chair(name, x, y, yaw, rgba="0.1 0.1 0.12 1"):
    """A chair whose back is on its -x side (it faces +x in its own frame)."""
    parts = [_box(f"{name}_seat", (0, 0, 0.45), (0.46, 0.46, 0.06), rgba),
             _box(f"{name}_back", (-0.21, 0, 0.72), (0.05, 0.44, 0.5), rgba)]
    for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)]):
        parts.append(_box(f"{name}_leg{i}", (sx * 0.2, sy * 0.2, 0.21), (0.035, 0.035, 0.42),
                          "0.6 0.6 0.6 1"))
    return (f'<body name="{name}" pos="{x} {y} 0" euler="0 0 {yaw}">' + "".join(parts) + "</body>")


# scene id -> MJCF body; ids follow the scene spec's "<category>-<n>" convention.
OBJECTS = {
    "table-1": _table("table-1", 2.6, 0.0),
    "chair-1": _chair("chair-1", 2.6, 0.75, -math.pi / 2),
    "chair-2": _chair("chair-2", 2.6, -0.75, math.pi / 2),
    "chair-3": _chair("chair-3", 3.65, 0.05, math.pi),
    "cup-1": ('<body name="cup-1" pos="2.25 0.15 0.74"><geom name="cup-1_body" type="cylinder" '
              'size="0.045 0.05" pos="0 0 0.05" rgba="0.85 0.15 0.1 1"/></body>'),
    "laptop-1": ('<body name="laptop-1" pos="2.45 -0.2 0.74" euler="0 0 3.14159">'
                 + _box("laptop-1_base", (0, 0, 0.01), (0.24, 0.34, 0.02), "0.7 0.7 0.72 1")
                 + '<geom name="laptop-1_lid" type="box" size="0.005 0.17 0.11" pos="-0.12 0 0.12" '
                   'euler="0 -0.25 0" rgba="0.2 0.2 0.22 1"/></body>'),
    "cabinet-1": ('<body name="cabinet-1" pos="4.2 -1.4 0">'
                  + _box("cabinet-1_box", (0, 0, 0.45), (0.5, 0.9, 0.9), "0.8 0.8 0.75 1") + "</body>"),
}


def _camera_xml(name: str, T_map_cam: np.ndarray, vfov: float) -> str:
    # MuJoCo cameras look along their -z with y up; the optical frame looks along z with y down.
    right, up = T_map_cam[:3, 0], -T_map_cam[:3, 1]
    p = T_map_cam[:3, 3]
    return (f'<camera name="{name}" pos="{p[0]} {p[1]} {p[2]}" fovy="{math.degrees(vfov)}" '
            f'xyaxes="{right[0]} {right[1]} {right[2]} {up[0]} {up[1]} {up[2]}"/>')


def room_xml(cams: list[str]) -> str:
    walls = [_box("wall_e", (5.0, 0, 1.4), (0.1, 8, 2.8), "0.86 0.84 0.78 1"),
             _box("wall_w", (-3.0, 0, 1.4), (0.1, 8, 2.8), "0.86 0.84 0.78 1"),
             _box("wall_n", (1.0, 3.0, 1.4), (8, 0.1, 2.8), "0.80 0.82 0.84 1"),
             _box("wall_s", (1.0, -3.0, 1.4), (8, 0.1, 2.8), "0.80 0.82 0.84 1")]
    return f"""<mujoco>
  <compiler angle="radian"/>
  <visual><global offwidth="640" offheight="480"/><quality shadowsize="1024"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4"/></visual>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.62 0.6 0.56" rgb2="0.56 0.54 0.5"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="1 0 2.7" dir="0 0 -1" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <geom name="floor" type="plane" size="6 6 0.1" material="floor"/>
    {''.join(walls)}
    {''.join(OBJECTS.values())}
    {''.join(cams)}
  </worldbody>
</mujoco>"""


def render_sweep(yaws: list[float], width: int = 320, height: int = 240, hfov: float = math.radians(70),
                 noise: float | str = 0.0, seed: int = 0) -> Sweep:
    """Render one view per robot heading at ROBOT's position; instance values index OBJECTS (1-based).

    noise: a relative depth error (Gaussian, per pixel), or "sim" for the simulator's sensor model."""
    import mujoco

    K = CameraIntrinsics.from_fov(width, height, hfov)
    poses = [Pose2D(ROBOT.x, ROBOT.y, yaw) for yaw in yaws]
    cams = [_camera_xml(f"view{i}", T_map_cam_from(p, MOUNT), K.vfov) for i, p in enumerate(poses)]
    model = mujoco.MjModel.from_xml_string(room_xml(cams))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    ids = list(OBJECTS)
    body_value = np.zeros(model.nbody, np.uint16)
    for value, sid in enumerate(ids, start=1):
        body_value[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, sid)] = value
    geom_value = body_value[model.geom_bodyid]
    rng = np.random.default_rng(seed)
    views = []
    with mujoco.Renderer(model, height, width) as r:
        for i, pose in enumerate(poses):
            r.update_scene(data, camera=f"view{i}")
            rgb = r.render().copy()
            r.enable_depth_rendering()
            depth = r.render().astype(np.float32)
            r.disable_depth_rendering()
            r.enable_segmentation_rendering()
            seg = r.render()
            r.disable_segmentation_rendering()
            geom = seg[..., 0]
            is_geom = (seg[..., 1] == mujoco.mjtObj.mjOBJ_GEOM) & (geom >= 0)
            inst = np.where(is_geom, geom_value[np.clip(geom, 0, None)], 0).astype(np.uint16)
            if noise == "sim":
                from ambinav.sim.noise import add_depth_noise

                depth = add_depth_noise(depth, rng)
            elif noise:
                depth = depth * (1 + noise * rng.standard_normal(depth.shape)).astype(np.float32)
            views.append(View(i, rgb, depth, K, pose, MOUNT, inst))
    return Sweep("p1", ROBOT, views, {v: sid for v, sid in enumerate(ids, start=1)})


@pytest.fixture(scope="session")
def sweep_dir(tmp_path_factory):
    """A 4-view sweep (0°, 45°, 90°, -45°) of the meeting corner, saved as a sweep directory."""
    sweep = render_sweep([0.0, math.pi / 4, math.pi / 2, -math.pi / 4])
    return save_sweep(sweep, tmp_path_factory.mktemp("sweep") / "p1")


@pytest.fixture(scope="session")
def sweep(sweep_dir) -> Sweep:
    return load_sweep(sweep_dir)


@pytest.fixture(scope="session")
def big_view() -> View:
    """One 640x480 view straight at the table, for the real detector."""
    return render_sweep([0.0], 640, 480).views[0]
