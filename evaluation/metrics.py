"""Accuracy metrics for planar object detection and pose, scored against rendered ground truth.

Poses are 4x4 homogeneous transforms T_cam_obj (object frame -> OpenCV camera frame, metres).
Angles are returned in degrees, translations in millimetres, image distances in pixels.

MSSD and MSPD follow Hodan et al., "BOP Challenge 2020 on 6D Object Localization" (ECCV 2020
workshops), Eq. 1 and 2: the maximum over the model's vertices of the 3D (MSSD) or projected 2D
(MSPD) distance between the vertex under the estimated and the ground-truth pose, minimised over
the object's set of symmetry transformations. Our planar boxes carry a texture on the front face
only, so their symmetry set is the identity alone; these functions take one pose pair and thus
implement exactly that case (no minimum over symmetries).
"""

from __future__ import annotations

import numpy as np

from hri.geometry.camera import project
from hri.geometry.transforms import transform_points


def rotation_error_deg(R_est: np.ndarray, R_gt: np.ndarray) -> float:
    """Geodesic angle of R_est^T R_gt in degrees, in [0, 180].

    R_est, R_gt: (3, 3) rotation matrices (or 4x4 poses, whose rotation block is used).
    """
    R_est = np.asarray(R_est, dtype=float)[:3, :3]
    R_gt = np.asarray(R_gt, dtype=float)[:3, :3]
    R = R_est.T @ R_gt
    cos = (np.trace(R) - 1.0) / 2.0
    sin = np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2.0
    return float(np.degrees(np.arctan2(sin, cos)))  # atan2 stays accurate near 0 and 180 deg


def translation_error_mm(T_est: np.ndarray, T_gt: np.ndarray) -> float:
    """Euclidean distance between the translations of two 4x4 poses (metres in), in millimetres."""
    t_est = np.asarray(T_est, dtype=float)[:3, 3]
    t_gt = np.asarray(T_gt, dtype=float)[:3, 3]
    return float(np.linalg.norm(t_est - t_gt) * 1000.0)


def mean_corner_error_px(corners_est: np.ndarray, corners_gt: np.ndarray) -> float:
    """Mean Euclidean distance (px) between corresponding corners, both (N, 2) in the same order."""
    corners_est = np.asarray(corners_est, dtype=float).reshape(-1, 2)
    corners_gt = np.asarray(corners_gt, dtype=float).reshape(-1, 2)
    if corners_est.shape != corners_gt.shape:
        raise ValueError(f"corner arrays differ in shape: {corners_est.shape} vs {corners_gt.shape}")
    return float(np.linalg.norm(corners_est - corners_gt, axis=1).mean())


def box_model_points(width_m: float, height_m: float, thickness_m: float = 0.0) -> np.ndarray:
    """Vertices (N, 3) of a planar box in its object frame, metres.

    The frame is the planar-object convention: origin at the centre of the textured front face,
    x right, y up, z out of the front face; the box extends from z = 0 back to z = -thickness.
    Returns the 8 box corners, or the 4 face corners when thickness is 0.
    """
    w, h = width_m / 2.0, height_m / 2.0
    face = np.array([[-w, h], [w, h], [w, -h], [-w, -h]])
    depths = [0.0] if thickness_m <= 0 else [0.0, -float(thickness_m)]
    return np.array([[x, y, z] for z in depths for x, y in face])


def mssd_mm(T_est: np.ndarray, T_gt: np.ndarray, model_points: np.ndarray) -> float:
    """BOP Maximum Symmetry-aware Surface Distance (symmetry set = identity), millimetres.

    max_i || T_est x_i - T_gt x_i || over the model vertices x_i (N, 3) in metres.
    """
    pts = np.asarray(model_points, dtype=float).reshape(-1, 3)
    d = np.linalg.norm(transform_points(T_est, pts) - transform_points(T_gt, pts), axis=1)
    return float(d.max() * 1000.0)


def mspd_px(T_est: np.ndarray, T_gt: np.ndarray, model_points: np.ndarray, K: np.ndarray) -> float:
    """BOP Maximum Symmetry-aware Projection Distance (symmetry set = identity), pixels.

    max_i || proj(K, T_est x_i) - proj(K, T_gt x_i) || over the model vertices x_i (N, 3), metres.
    """
    pts = np.asarray(model_points, dtype=float).reshape(-1, 3)
    d = np.linalg.norm(project(transform_points(T_est, pts), K) - project(transform_points(T_gt, pts), K), axis=1)
    return float(d.max())


def epsilon_frame(x_vec: np.ndarray, y_vec: np.ndarray) -> float:
    """The per-frame quantity of the paper's Eq. 18: ||x' - x|| for unit vectors.

    x_vec, y_vec: (3,) the estimated in-plane basis vectors (x - c, y - c, camera frame). The paper
    recomputes x' = y cross (x cross y) to make the frame orthogonal; both x and x' are normalised
    here, so the value is dimensionless, 0 for orthogonal x and y, and 2 sin(delta/2) when x is
    off by delta from the perpendicular to y (within the plane).
    """
    x = np.asarray(x_vec, dtype=float)
    y = np.asarray(y_vec, dtype=float)
    z = np.cross(x, y)
    x_re = np.cross(y, z)
    return float(np.linalg.norm(x_re / np.linalg.norm(x_re) - x / np.linalg.norm(x)))


def epsilon_aggregate(per_frame: list[float] | np.ndarray) -> float:
    """The paper's Eq. 18: epsilon = (1/N) sum_i ||x'_i - x_i|| over N frames (NaN/None skipped).

    Returns NaN when no frame has a value.
    """
    vals = np.array([np.nan if v is None else float(v) for v in per_frame], dtype=float)
    vals = vals[np.isfinite(vals)]
    return float(vals.mean()) if vals.size else float("nan")


def max_out_of_plane_deg(recognised_by_angle: dict[float, bool]) -> float:
    """The paper's Table 1 rule: the largest tested angle A such that every tested angle from 0 up
    to A is recognised. A gap at one angle stops the run there. An object not recognised even at
    0 deg has an empty range, reported as 0 (so that means over objects penalise it).

    recognised_by_angle: tested angle (deg, >= 0) -> recognised. Must include 0.
    """
    if 0 not in recognised_by_angle:
        raise ValueError("the recognition table must include angle 0")
    best = 0.0
    for angle in sorted(recognised_by_angle):
        if not recognised_by_angle[angle]:
            break
        best = float(angle)
    return best
