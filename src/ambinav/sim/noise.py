"""Sensor noise for simulated RGB-D views: a structured-light / ToF depth model and a colour
camera's shot and read noise.

    noisy = add_depth_noise(depth, np.random.default_rng(0))
    grainy = add_rgb_noise(rgb, np.random.default_rng(1))

Depth: axial noise grows with the square of the distance (Nguyen, Izadi and Lovell, 2012:
sigma(z) = 1.2 mm + 1.9 mm (z - 0.4 m)^2), readings vanish at depth discontinuities (mixed
pixels and shadowed projector patterns) and outside the sensor's range.

RGB: the Poissonian-Gaussian model of a camera sensor (Foi et al., 2008), variance a * v + b
in 8-bit levels v: photon shot noise grows with the signal, read noise sets a floor;
saturated pixels stay saturated. Mild by default (about 2 levels at mid-grey), like a
well-lit indoor RGB-D camera.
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


@dataclass(frozen=True)
class RGBNoise:
    shot: float = 0.025  # variance per 8-bit level of signal (photon shot noise)
    read: float = 1.0  # variance in levels^2 at zero signal (read noise)


def add_rgb_noise(rgb: np.ndarray, rng: np.random.Generator, model: RGBNoise = RGBNoise()) -> np.ndarray:
    """Noisy copy of a clean (H, W, 3) uint8 image, each channel independently."""
    sigma = np.sqrt(model.shot * np.arange(256, dtype=np.float32) + model.read)
    sigma[255] = 0.0  # a saturated photosite reads full scale whatever the noise
    noisy = rgb + rng.standard_normal(rgb.shape, dtype=np.float32) * sigma[rgb]
    return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)
