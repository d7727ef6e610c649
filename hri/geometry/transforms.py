"""4x4 homogeneous transforms (T_a_b maps points from frame b to frame a) and plane homographies."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def make_transform(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """4x4 transform from a rotation (3, 3) and a translation (3,)."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(t, dtype=float).reshape(3)
    return T


def invert_transform(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4x4 transform: T_b_a from T_a_b."""
    R, t = T[:3, :3], T[:3, 3]
    return make_transform(R.T, -R.T @ t)


def transform_points(T: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (N, 3) in frame b mapped to frame a by T_a_b."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    return p @ T[:3, :3].T + T[:3, 3]


def rotation_angle_deg(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Geodesic angle in degrees between two rotations (3, 3): the angle of R_a^T R_b."""
    return float(np.degrees(Rotation.from_matrix(np.asarray(R_a).T @ np.asarray(R_b)).magnitude()))


def apply_homography(H: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (N, 2) mapped by a 3x3 homography: [a, b, c] = H [x, y, 1], (x', y') = (a/c, b/c).

    The paper's Eq. 1 and 2. Points mapped to infinity (c = 0) come out non-finite.
    """
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    abc = np.column_stack([p, np.ones(len(p))]) @ np.asarray(H, dtype=float).T
    with np.errstate(divide="ignore", invalid="ignore"):
        return abc[:, :2] / abc[:, 2:3]


def homography_from_plane_pose(K: np.ndarray, T_cam_plane: np.ndarray, A_plane_px: np.ndarray) -> np.ndarray:
    """Homography (3, 3) from template pixels to frame pixels for a textured plane.

    ``A_plane_px`` (3, 3) maps template pixels [u, v, 1] to plane points [x, y, 1] (metres, z = 0
    in the plane frame); ``T_cam_plane`` is the plane's pose in the camera frame.
    H = K [r1 r2 t] A.
    """
    T = np.asarray(T_cam_plane, dtype=float)
    M = np.column_stack([T[:3, 0], T[:3, 1], T[:3, 3]])
    H = np.asarray(K, dtype=float) @ M @ np.asarray(A_plane_px, dtype=float)
    return H / H[2, 2]
