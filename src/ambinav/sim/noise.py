"""A structured-light / ToF depth noise model for simulated depth images.

    noisy = add_depth_noise(depth, np.random.default_rng(0))

Axial noise grows with the square of the distance (Nguyen, Izadi and Lovell, 2012:
sigma(z) = 1.2 mm + 1.9 mm (z - 0.4 m)^2), readings vanish at depth discontinuities (mixed
pixels and shadowed projector patterns) and outside the sensor's range.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class DepthNoise:
    min_range: float = 0.3  # m
    max_range: float = 8.0  # m
    sigma0: float = 0.0012  # m at 0.4 m
    sigma2: float = 0.0019  # m per m^2 beyond 0.4 m
    edge_jump: float = 0.06  # relative depth jump (fraction of z) that counts as an edge
    edge_drop: float = 0.7  # probability that an edge pixel gives no reading
    speckle: float = 0.002  # probability of a random missing pixel


def add_depth_noise(depth: np.ndarray, rng: np.random.Generator, model: DepthNoise = DepthNoise()) -> np.ndarray:
    """Noisy copy of a clean z-depth image (H, W) float32 metres; 0 = no reading."""
    d = depth.astype(np.float32, copy=True)
    valid = np.isfinite(d) & (d > 0)
    z = np.where(valid, d, 0.0)
    sigma = model.sigma0 + model.sigma2 * np.square(np.maximum(z - 0.4, 0.0))
    d = z + rng.standard_normal(z.shape).astype(np.float32) * sigma
    k = np.ones((3, 3), np.uint8)
    jump = cv2.dilate(z, k) - cv2.erode(z, k)
    edge = jump > model.edge_jump * np.maximum(z, 1e-3)
    drop = (edge & (rng.random(z.shape) < model.edge_drop)) | (rng.random(z.shape) < model.speckle)
    drop |= ~valid | (z < model.min_range) | (z > model.max_range)
    d[drop] = 0.0
    return d
