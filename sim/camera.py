"""Pinhole camera geometry: intrinsics from MuJoCo's fovy, projection, MuJoCo <-> OpenCV frames.

MuJoCo cameras look along their -z axis with +y up; the OpenCV camera frame used everywhere
else has x right, y down, z forward: R_mjcam_cvcam = diag(1, -1, -1).
"""

from __future__ import annotations

import math

import numpy as np

R_MJCAM_CVCAM = np.diag([1.0, -1.0, -1.0])


def fovy_from_focal(focal_px: float, height_px: int) -> float:
    """Vertical field of view (deg) of a pinhole camera with focal length ``focal_px``."""
    return math.degrees(2.0 * math.atan(height_px / (2.0 * focal_px)))


def intrinsics(width_px: int, height_px: int, fovy_deg: float) -> np.ndarray:
    """3x3 K of MuJoCo's camera with vertical field of view ``fovy_deg``: square pixels, principal
    point at the image centre, pixel centres at integer coordinates (OpenCV), so cx = (W - 1) / 2."""
    f = height_px / (2.0 * math.tan(math.radians(fovy_deg) / 2.0))
    return np.array([[f, 0.0, (width_px - 1) / 2.0], [0.0, f, (height_px - 1) / 2.0], [0.0, 0.0, 1.0]])


def project(K: np.ndarray, points_cam: np.ndarray) -> np.ndarray:
    """(..., 2) pixel coordinates of (..., 3) points in the OpenCV camera frame (metres)."""
    uvw = np.asarray(points_cam, float) @ np.asarray(K, float).T
    return uvw[..., :2] / uvw[..., 2:3]


def transform(T: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply the 4x4 transform ``T`` to (N, 3) points."""
    return np.asarray(points, float) @ T[:3, :3].T + T[:3, 3]


def pose_matrix(R: np.ndarray, t) -> np.ndarray:
    """4x4 homogeneous transform from a 3x3 rotation and a translation."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def T_world_cvcam(cam_xpos: np.ndarray, cam_xmat: np.ndarray) -> np.ndarray:
    """4x4 pose of the OpenCV camera frame in the world from MuJoCo's ``data.cam_xpos/cam_xmat``."""
    return pose_matrix(np.asarray(cam_xmat, float).reshape(3, 3) @ R_MJCAM_CVCAM, cam_xpos)


def convex_polygon_mask(polygon_px: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: pixels whose centre lies inside the convex polygon (N, 2) (either winding),
    the rasteriser's rule, so it matches rendered masks."""
    h, w = shape
    mask = np.zeros((h, w), bool)
    poly = np.asarray(polygon_px, float)
    x0, y0 = np.clip(np.floor(poly.min(axis=0)).astype(int), 0, [w, h])
    x1, y1 = np.clip(np.ceil(poly.max(axis=0)).astype(int) + 1, 0, [w, h])
    if x1 <= x0 or y1 <= y0:
        return mask
    xs, ys = np.meshgrid(np.arange(x0, x1, dtype=float), np.arange(y0, y1, dtype=float))
    inside_pos = np.ones(xs.shape, bool)
    inside_neg = np.ones(xs.shape, bool)
    for (ax, ay), (bx, by) in zip(poly, np.roll(poly, -1, axis=0)):
        cross = (bx - ax) * (ys - ay) - (by - ay) * (xs - ax)
        inside_pos &= cross >= 0
        inside_neg &= cross <= 0
    mask[y0:y1, x0:x1] = inside_pos | inside_neg
    return mask
