"""Back-projection of image pixels with depth to map-frame points, for all views at once.

    cams = Cameras.from_views(sweep.views)
    xyz = backproject(u, v, depth, view, cams, model="pinhole")   # (n, 3) map frame

Two models, chosen by name (``--projection``):

- ``pinhole`` (default): exact back-projection of z-depth through the intrinsics, the camera
  mounting (height, offset, pitch) and the robot pose, ``P_map = T_map_cam @ (z K^-1 [u, v, 1])``.
- ``paper``: the paper's Eq. 1 as written — azimuth and elevation linear in the pixel offset
  (``Θ = FoV_x / w (x_p - x_c)``, ``Φ = FoV_y / h (y_p - y_c)``), the depth reading taken as the
  range, ``D_h = d cos Φ``, and the point at ``P_cur + (D_h cos(Θ + A_cur), D_h sin(Θ + A_cur))``
  (no mount offset, no pitch). The paper leaves sign conventions open; with REP 103 yaw
  (counter-clockwise) and columns growing to the right, a column right of centre lies clockwise,
  so Θ is taken counter-clockwise positive: ``Θ = FoV_x / w (x_c - x_p)``. Eq. 1 gives no height;
  for the height band we add ``z = h_cam - d sin Φ`` in the same spirit.

Pixel ``(u, v)`` is an integer column/row index; its centre is at ``(u + 0.5, v + 0.5)`` because
the image origin is the top-left pixel's corner (DESIGN.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ambinav.errors import InputError

PROJECTIONS = ("pinhole", "paper")


@dataclass(frozen=True)
class Cameras:
    """Per-view camera parameters, arrays with the view count V first.

    K (V, 4) fx, fy, cx, cy in pixels; size (V, 2) width, height; T_map_cam (V, 4, 4) optical
    frame -> map; pose (V, 3) robot x, y, yaw in the map; mount_height (V,) metres.
    """

    K: np.ndarray
    size: np.ndarray
    T_map_cam: np.ndarray
    pose: np.ndarray
    mount_height: np.ndarray

    @classmethod
    def from_views(cls, views) -> Cameras:
        """From ``ambinav.mapping.sweep.View`` objects (any sweeps, in the order given)."""
        K = np.array([[v.intrinsics.fx, v.intrinsics.fy, v.intrinsics.cx, v.intrinsics.cy]
                      for v in views], float).reshape(-1, 4)
        size = np.array([[v.intrinsics.width, v.intrinsics.height] for v in views], float).reshape(-1, 2)
        T = np.array([v.T_map_cam for v in views], float).reshape(-1, 4, 4)
        pose = np.array([v.pose.as_list() for v in views], float).reshape(-1, 3)
        h = np.array([v.mount.height for v in views], float)
        return cls(K, size, T, pose, h)

    def __len__(self) -> int:
        return len(self.K)

    @property
    def centers(self) -> np.ndarray:
        """(V, 3) camera optical centres in the map frame."""
        return self.T_map_cam[:, :3, 3]


def backproject(u, v, depth, view, cams: Cameras, model: str = "pinhole") -> np.ndarray:
    """Map-frame points (n, 3) float32 of pixels ``u, v`` (n,) with z-depth ``depth`` (n,) metres,
    taken in views ``view`` (n,) int indexing ``cams``.

    Invalid depth gives NaN rows. Points grouped by view (as ``np.nonzero`` over a stack gives
    them) are handled without a sort; the work is whole-array per view, never per pixel. The
    result is the transpose of a contiguous (3, n) array (x, y, z rows: each written at once).
    """
    if model not in PROJECTIONS:
        raise InputError(f"unknown projection {model!r}; choose one of: {', '.join(PROJECTIONS)}.")
    u = np.asarray(u)
    v = np.asarray(v)
    depth = np.asarray(depth, np.float32)
    view = np.asarray(view)
    n = len(depth)
    if not (len(u) == len(v) == len(view) == n):
        raise ValueError("u, v, depth and view must have the same length")
    out = np.empty((3, n), np.float32)
    if n == 0:
        return out.T
    order = None
    if np.any(view[1:] < view[:-1]):
        order = np.argsort(view, kind="stable")
        u, v, depth, view = u[order], v[order], depth[order], view[order]
    # where each view's run starts: a search over the few view ids, not a pass over the points
    ids = np.arange(int(view[0]), int(view[-1]) + 2)
    edges = np.searchsorted(view, ids).tolist()
    fn = _pinhole if model == "pinhole" else _paper
    for i, s, e in zip(ids[:-1].tolist(), edges[:-1], edges[1:], strict=True):
        if e > s:
            fn(u[s:e], v[s:e], depth[s:e], i, cams, out[:, s:e])
    if order is not None:
        back = np.empty_like(out)
        back[:, order] = out
        out = back
    return out.T


def _pinhole(u, v, z, i, cams: Cameras, out) -> None:
    fx, fy, cx, cy = cams.K[i]
    R = cams.T_map_cam[i, :3, :3].astype(np.float32)
    t = cams.T_map_cam[i, :3, 3].astype(np.float32)
    xc = u.astype(np.float32)
    xc += np.float32(0.5 - cx)
    xc *= z * np.float32(1.0 / fx)
    yc = v.astype(np.float32)
    yc += np.float32(0.5 - cy)
    yc *= z * np.float32(1.0 / fy)
    # the three map coordinates, each ((R0 xc + R1 yc) + R2 z) + t, accumulated in its row
    tmp = np.empty_like(xc)
    for k in range(3):
        row = out[k]
        np.multiply(xc, R[k, 0], out=row)
        row += np.multiply(yc, R[k, 1], out=tmp)
        row += np.multiply(z, R[k, 2], out=tmp)
        row += t[k]


def _paper(u, v, d, i, cams: Cameras, out) -> None:
    w, h = cams.size[i]
    fx, fy = cams.K[i, :2]
    fov_x, fov_y = 2 * np.arctan(w / (2 * fx)), 2 * np.arctan(h / (2 * fy))
    x0, y0, a_cur = cams.pose[i]
    theta = (np.float32(w / 2.0 - 0.5) - u.astype(np.float32)) * np.float32(fov_x / w)
    phi = (v.astype(np.float32) - np.float32(h / 2.0 - 0.5)) * np.float32(fov_y / h)
    d_h = d * np.cos(phi)
    ang = theta + np.float32(a_cur)
    out[0] = d_h * np.cos(ang) + np.float32(x0)
    out[1] = d_h * np.sin(ang) + np.float32(y0)
    out[2] = np.float32(cams.mount_height[i]) - d * np.sin(phi)


def project_points(xyz, cams: Cameras, i: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Pinhole projection of map points ``xyz`` (..., 3) into view ``i``: pixel coordinates
    (..., 2) (continuous, origin at the top-left corner) and z-depth (...,) in the optical frame.
    With ``i=None``, into every view at once: (V, ..., 2) and (V, ...)."""
    xyz = np.asarray(xyz, float)
    views = np.arange(len(cams)) if i is None else np.array([i])
    T_cam_map = np.linalg.inv(cams.T_map_cam[views])  # (v, 4, 4)
    flat = xyz.reshape(-1, 3)
    p = flat @ T_cam_map[:, :3, :3].transpose(0, 2, 1) + T_cam_map[:, None, :3, 3]  # (v, n, 3)
    z = p[..., 2]
    K = cams.K[views]
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = np.stack([K[:, None, 0] * p[..., 0] / z + K[:, None, 2],
                       K[:, None, 1] * p[..., 1] / z + K[:, None, 3]], axis=-1)
    uv, z = uv.reshape(len(views), *xyz.shape[:-1], 2), z.reshape(len(views), *xyz.shape[:-1])
    return (uv, z) if i is None else (uv[0], z[0])
