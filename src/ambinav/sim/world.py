"""Build a MuJoCo world (MJCF) from a scene spec: floor, walls with window and door openings,
ceiling with light panels, and every object from primitives.

    world = build_world(scene, width=640, height=480)
    world.model, world.data                 # compiled, kinematics done
    world.geom_instance[geom_id]            # instance value (0 = room), see world.instance_ids

Each scene object is one static body named ``obj<k>``; its instance value is k (1-based, in
scene order) and ``instance_ids[k]`` is its scene id.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

import mujoco
import numpy as np

from ambinav.sim.objects import Part, object_parts
from ambinav.sim.scene import (
    IN_WALL,
    SceneObject,
    SceneSpec,
    _signed_area,
    base_height,
    color_rgb,
    snap_to_wall,
)
from ambinav.sim.textures import TEXTURES

WALL_T = 0.15  # wall thickness, m (outside the room polygon)
# Geom groups: all three are drawn (MuJoCo shows groups 0-2 by default); the LiDAR sees solids only.
GROUP_SOLID, GROUP_FLOOR, GROUP_DECAL = 0, 1, 2
LIDAR_GROUPS = np.array([1, 0, 0, 0, 0, 0], np.uint8)


@dataclass
class World:
    scene: SceneSpec
    model: mujoco.MjModel
    data: mujoco.MjData
    xml: str
    geom_instance: np.ndarray  # (ngeom,) int32 instance value per geom, 0 = room
    instance_ids: dict[int, str] = field(default_factory=dict)
    polygon: np.ndarray | None = None  # (m, 2) counter-clockwise room corners


def _f(v) -> str:
    return " ".join(f"{float(x):.5g}" for x in v)


def _material(p: Part) -> str:
    if p.material:
        return p.material
    return "matte" if p.shiny < 0.35 else ("plastic" if p.shiny < 0.7 else "metal")


def _geom_xml(p: Part, group: int | None = None) -> str:
    attrs = [f'type="{p.type}"', f'material="{_material(p)}"', 'contype="0" conaffinity="0"']
    attrs.append(f'group="{GROUP_DECAL if p.decal else (group if group is not None else GROUP_SOLID)}"')
    if p.fromto is not None:
        attrs.append(f'fromto="{_f(p.fromto)}" size="{_f(p.size[:1])}"')
    else:
        attrs.append(f'size="{_f(p.size)}" pos="{_f(p.pos)}"')
    if p.euler is not None:
        attrs.append(f'euler="{_f(p.euler)}"')
    if p.xyaxes is not None:
        attrs.append(f'xyaxes="{_f(p.xyaxes)}"')
    if not p.decal:
        attrs.append(f'rgba="{_f(p.rgb)} 1"')
    return f"<geom {' '.join(attrs)}/>"


def _ccw(poly: np.ndarray) -> np.ndarray:
    return poly if _signed_area(poly) > 0 else poly[::-1].copy()


def _walls(scene: SceneSpec, poly: np.ndarray, openings: dict[int, list[tuple[float, float, float, float]]]) -> list[str]:
    """Wall boxes outside each edge, with holes for windows and doors, plus skirting boards."""
    H = scene.room.height
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        d = b - a
        L = float(np.linalg.norm(d))
        d = d / L
        nrm = np.array([d[1], -d[0]])  # outward for a counter-clockwise polygon

        def convex(k):  # corner k turns left (convex) on a counter-clockwise polygon
            p0, p1, p2 = poly[k - 1], poly[k], poly[(k + 1) % n]
            return (p1[0] - p0[0]) * (p2[1] - p1[1]) - (p1[1] - p0[1]) * (p2[0] - p1[0]) > 0

        t0 = -WALL_T if convex(i) else 0.0
        t1 = L + (WALL_T if convex((i + 1) % n) else 0.0)
        yaw = math.atan2(d[1], d[0])
        pieces = []  # (ta, tb, za, zb)
        cur = t0
        for (tc, hw, z0, z1) in sorted(openings.get(i, [])):
            lo, hi = max(tc - hw, cur), min(tc + hw, t1)
            if lo > cur:
                pieces.append((cur, lo, 0.0, H))
            if z0 > 0:
                pieces.append((lo, hi, 0.0, z0))
            if z1 < H:
                pieces.append((lo, hi, z1, H))
            cur = max(cur, hi)
        if cur < t1:
            pieces.append((cur, t1, 0.0, H))
        for ta, tb, za, zb in pieces:
            c = a + d * (ta + tb) / 2 + nrm * WALL_T / 2
            out.append(f'<geom type="box" material="wall" contype="0" conaffinity="0" group="{GROUP_SOLID}" '
                       f'pos="{_f([c[0], c[1], (za + zb) / 2])}" size="{_f([(tb - ta) / 2, WALL_T / 2, (zb - za) / 2])}" '
                       f'euler="0 0 {yaw:.6f}"/>')
        # skirting boards, skipping door openings
        cur = 0.0
        doors = sorted((tc - hw, tc + hw) for tc, hw, z0, _ in openings.get(i, []) if z0 <= 0)
        for lo, hi in [*doors, (L, L)]:
            if lo - cur > 0.02:
                c = a + d * (cur + lo) / 2 - nrm * 0.006
                out.append(f'<geom type="box" material="matte" rgba="0.35 0.33 0.3 1" contype="0" conaffinity="0" '
                           f'group="{GROUP_DECAL}" pos="{_f([c[0], c[1], 0.04])}" size="{_f([(lo - cur) / 2, 0.006, 0.04])}" '
                           f'euler="0 0 {yaw:.6f}"/>')
            cur = max(cur, hi)
    return out


def _object_pose(scene: SceneSpec, o: SceneObject, poly: np.ndarray) -> tuple[np.ndarray, float, int | None, float]:
    """Body position (3,), yaw, and for windows/doors the wall edge and offset along it."""
    if o.category in IN_WALL:
        i, t = snap_to_wall(poly, np.asarray(o.position, float))
        return np.array([o.position[0], o.position[1], o.elevation or 0.0]), o.yaw, i, t
    return np.array([o.position[0], o.position[1], base_height(scene, o)]), o.yaw, None, 0.0


def _ceiling_lights(poly: np.ndarray, H: float) -> list[str]:
    from ambinav.sim.scene import _points_in_polygon

    lo, hi = poly.min(0), poly.max(0)
    xs = np.arange(lo[0] + 1.5, hi[0] - 0.5, 3.0)
    ys = np.arange(lo[1] + 1.5, hi[1] - 0.5, 3.0)
    if len(xs) == 0:
        xs = np.array([(lo[0] + hi[0]) / 2])
    if len(ys) == 0:
        ys = np.array([(lo[1] + hi[1]) / 2])
    pts = np.array([(x, y) for x in xs for y in ys])
    pts = pts[_points_in_polygon(pts, poly, 0.0)]
    return [f'<geom type="box" material="lamp" contype="0" conaffinity="0" group="{GROUP_DECAL}" '
            f'pos="{_f([x, y, H - 0.005])}" size="0.3 0.6 0.006"/>' for x, y in pts]


# Lighting. MuJoCo shades a surface as rgb * (sum of ambient + sum of diffuse * cos) with no tone
# mapping, so these sums decide how bright a palette colour comes out: a face towards the camera
# gets ~0.95 (the colour as named: a white chair near white, Lab L > 80), a top face ~1.1 (white
# clips at white), the floor under a table ~0.7. The headlight stands in for the light bounced off
# walls and ceiling, which lets a camera see the side of a thing that no lamp faces; the key light
# is the ceiling panels, straight down, casting the soft shadows under tables and chairs; the fill
# lights the faces it misses. Three lights in all: each costs per pixel in the software rasteriser.
HEADLIGHT = {"ambient": 0.50, "diffuse": 0.45, "specular": 0.02}
KEY = {"diffuse": 0.45, "specular": 0.08}
FILL = {"dir": (0.3, -0.25, -0.8), "diffuse": 0.15}


def _headlight() -> str:
    h = HEADLIGHT
    return (f'<headlight ambient="{_f([h["ambient"]] * 3)}" diffuse="{_f([h["diffuse"]] * 3)}" '
            f'specular="{_f([h["specular"]] * 3)}"/>')


def _room_lights(ctr: np.ndarray, H: float) -> str:
    """The key light (straight down, casting shadows) and the fill light, as MJCF.

    A directional light's shadow map is an orthographic view from its ``pos`` looking along
    ``dir``: only what lies beyond the plane through ``pos`` casts shadows. So the key light
    hangs just under the ceiling and looks straight down; above it, or tilted, the ceiling
    itself would shadow the whole room."""
    return (f'<light name="key" directional="true" castshadow="true" pos="{ctr[0]:.3f} {ctr[1]:.3f} {H - 0.05:.3f}" '
            f'dir="0 0 -1" diffuse="{_f([KEY["diffuse"]] * 3)}" specular="{_f([KEY["specular"]] * 3)}"/>\n'
            f'  <light name="fill" directional="true" castshadow="false" pos="{ctr[0]:.3f} {ctr[1]:.3f} {H - 0.05:.3f}" '
            f'dir="{_f(FILL["dir"])}" diffuse="{_f([FILL["diffuse"]] * 3)}" specular="0 0 0"/>')


def world_xml(scene: SceneSpec, width: int = 640, height: int = 480, fovy_deg: float = 55.0) -> tuple[str, dict[str, bytes]]:
    """The MJCF text and its texture assets for a scene."""
    poly = _ccw(np.asarray(scene.room.polygon, float))
    H = scene.room.height
    lo, hi = poly.min(0) - WALL_T, poly.max(0) + WALL_T
    ctr, half = (lo + hi) / 2, (hi - lo) / 2
    extent = float(max(half.max() * 2, H))

    openings: dict[int, list[tuple[float, float, float, float]]] = {}
    bodies = []
    for k, o in enumerate(scene.objects, start=1):
        pos, yaw, edge, t = _object_pose(scene, o, poly)
        if edge is not None:
            z0 = o.elevation or 0.0
            openings.setdefault(edge, []).append((t, o.size[1] / 2, z0, z0 + o.size[2]))
            parts = object_parts(o, wall_t=WALL_T)
        else:
            parts = object_parts(o)
        geoms = "\n    ".join(_geom_xml(p) for p in parts)
        bodies.append(f'<body name="obj{k}" pos="{_f(pos)}" euler="0 0 {yaw:.6f}">\n    {geoms}\n  </body>')

    wall_rgb = color_rgb(scene.room.wall_color)
    floor_tex = scene.room.floor
    floor_rep = {"wood": 0.5, "carpet": 1.0, "tile": 1.0}[floor_tex]
    textures = "\n  ".join(f'<texture name="{n}" type="2d" file="{n}.png"/>' for n in TEXTURES)
    glow = {"screen": ' emission="0.6"', "tvscreen": ' emission="0.6"', "outside": ' emission="0.7"'}
    decal_mats = "\n  ".join(
        f'<material name="{n}" texture="{n}" texuniform="false" texrepeat="1 1" specular="0.1" '
        f'shininess="0.2"{glow.get(n, "")}/>'
        for n in ("board0", "board1", "board2", "screen", "tvscreen", "outside"))
    xml = f"""<mujoco model={quoteattr(scene.name)}>
 <compiler angle="radian"/>
 <statistic extent="{extent:.3f}" center="{ctr[0]:.3f} {ctr[1]:.3f} {H / 2:.3f}"/>
 <visual>
  <global offwidth="{max(width, 64)}" offheight="{max(height, 64)}" fovy="{fovy_deg:.6f}"/>
  <quality shadowsize="1024" offsamples="2" numslices="12" numstacks="6" numquads="1"/>
  {_headlight()}
  <map znear="{0.02 / extent:.6f}" zfar="{60.0 / extent:.6f}" shadowclip="1.2" shadowscale="0.8"/>
 </visual>
 <asset>
  {textures}
  <material name="floor" texture="{floor_tex}" texuniform="true" texrepeat="{floor_rep} {floor_rep}" specular="0.25" shininess="0.35"/>
  <material name="wall" texture="wall" texuniform="true" texrepeat="0.5 0.5" rgba="{_f(wall_rgb)} 1" specular="0.05" shininess="0.05"/>
  <material name="ceiling" texture="ceiling" texuniform="true" texrepeat="0.83 0.83" specular="0" shininess="0" emission="0.55"/>
  <material name="lamp" rgba="1 1 0.97 1" emission="1"/>
  <material name="matte" specular="0.08" shininess="0.1"/>
  <material name="plastic" specular="0.35" shininess="0.45"/>
  <material name="metal" specular="0.8" shininess="0.9"/>
  {decal_mats}
 </asset>
 <worldbody>
  {_room_lights(ctr, H)}
  <camera name="eye" pos="{ctr[0]:.3f} {ctr[1]:.3f} 1.1" fovy="{fovy_deg:.6f}"/>
  <geom name="floor" type="plane" material="floor" contype="0" conaffinity="0" group="{GROUP_FLOOR}" pos="{ctr[0]:.4f} {ctr[1]:.4f} 0" size="{half[0]:.4f} {half[1]:.4f} 0.1"/>
  <geom name="ceiling" type="box" material="ceiling" contype="0" conaffinity="0" group="{GROUP_FLOOR}" pos="{ctr[0]:.4f} {ctr[1]:.4f} {H + 0.05:.4f}" size="{half[0]:.4f} {half[1]:.4f} 0.05"/>
  {chr(10).join('  ' + w for w in _walls(scene, poly, openings))}
  {chr(10).join('  ' + w for w in _ceiling_lights(poly, H))}
  {chr(10).join('  ' + b for b in bodies)}
 </worldbody>
</mujoco>
"""
    assets = {f"{n}.png": fn() for n, fn in TEXTURES.items()}
    return xml, assets


def build_world(scene: SceneSpec, width: int = 640, height: int = 480, fovy_deg: float = 55.0) -> World:
    """Compile the scene into a MuJoCo model with its kinematics computed."""
    xml, assets = world_xml(scene, width, height, fovy_deg)
    model = mujoco.MjModel.from_xml_string(xml, assets)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    body_inst = np.zeros(model.nbody, np.int32)
    for k in range(1, len(scene.objects) + 1):
        body_inst[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"obj{k}")] = k
    geom_instance = body_inst[model.geom_bodyid]
    ids = {k: o.id for k, o in enumerate(scene.objects, start=1)}
    return World(scene, model, data, xml, geom_instance, ids, _ccw(np.asarray(scene.room.polygon, float)))
