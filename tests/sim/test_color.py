"""Rendered colours match the scene's colour words: every palette colour of CATEGORIES, on a
box-like cabinet and on chairs, comes out of the renderer close to its named value (CIELAB)."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from ambinav.geometry.camera import CameraIntrinsics, Pose2D
from ambinav.mapping.colornames import BASIC, color_name
from ambinav.mapping.sweep import view_yaws
from ambinav.sim.render import DEFAULT_HFOV, Simulator
from ambinav.sim.scene import CATEGORIES, SceneSpec, color_rgb

PALETTE = sorted({c for cat in CATEGORIES.values() for c in cat.colors})
WORDS = [c for c in PALETTE if BASIC.get(c) == c]  # the basic colour terms the map stores
K = CameraIntrinsics.from_fov(240, 180, DEFAULT_HFOV)
CENTER = (4.0, 4.0)


def _lab(rgb: np.ndarray) -> np.ndarray:
    """(..., 3) uint8 or [0, 1] float sRGB -> CIELAB (L in 0..100)."""
    x = np.asarray(rgb, np.float32)
    x = x / 255.0 if x.max() > 1.0 else x
    return cv2.cvtColor(x.reshape(1, -1, 3), cv2.COLOR_RGB2Lab).reshape(x.shape)


def _ring(category: str, style: str | None, size) -> SceneSpec:
    """One object per palette colour on a circle around the robot, each facing it."""
    objs = []
    for k, c in enumerate(PALETTE):
        a = 2 * math.pi * (k + 0.5) / len(PALETTE)
        objs.append({"id": f"{category}-{k}", "category": category, "style": style, "size": size, "color": c,
                     "position": [CENTER[0] + 2.4 * math.cos(a), CENTER[1] + 2.4 * math.sin(a)], "yaw": a + math.pi})
    return SceneSpec.model_validate({"room": {"polygon": [[0, 0], [8, 0], [8, 8], [0, 8]], "floor": "wood"},
                                     "objects": objs, "snapshot_points": [{"id": "p", "pose": [*CENTER, 0.0]}]})


@pytest.fixture(scope="module", params=[("cabinet", None, [0.4, 0.6, 0.8]), ("chair", "four-leg", None),
                                        ("chair", "office", None)], ids=["cabinet", "four-leg", "office"])
def seen(request):
    """{colour: (n, 3) uint8 pixels of its object in the view that shows it best}."""
    scene = _ring(*request.param)
    with Simulator(scene, K) as sim:
        views = [sim.view(Pose2D(*CENTER, yaw)) for yaw in view_yaws(0.0, 8)]
    out = {}
    for k, o in enumerate(scene.objects, start=1):
        rgb, _, inst = max(views, key=lambda v: int((v[2] == k).sum()))
        out[o.color] = rgb[inst == k]
    return out


@pytest.mark.parametrize("color", PALETTE)
def test_palette_colour_renders_close_to_its_value(seen, color):
    px = seen[color]
    assert len(px) > 300, f"{color}: only {len(px)} pixels in view"
    got = np.median(_lab(px), axis=0)
    want = _lab(np.array(color_rgb(color)))
    assert np.linalg.norm(got - want) < 12.0, f"{color}: rendered Lab {got.round(1)}, named {want.round(1)}"
    chroma = math.hypot(want[1], want[2])
    if chroma > 20:  # a colourful colour keeps its hue and most of its saturation
        hue = math.degrees(math.atan2(got[2], got[1]) - math.atan2(want[2], want[1]))
        assert abs((hue + 180) % 360 - 180) < 12, f"{color}: hue off by {hue:.0f} deg"
        assert math.hypot(got[1], got[2]) > 0.75 * chroma


def test_white_is_near_white_and_black_near_black(seen):
    assert np.median(_lab(seen["white"])[:, 0]) >= 80
    assert np.median(_lab(seen["black"])[:, 0]) <= 15


@pytest.mark.parametrize("color", WORDS)
def test_level1_colour_words_name_the_raw_render(seen, color):
    # No white balance: the render alone must carry the word ("the white chair").
    assert color_name(seen[color]) == color
