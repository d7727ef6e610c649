"""Landmark features: normalisation for the facing classifier, the mouth opening for the speaking detector."""

from __future__ import annotations

import numpy as np

from hri.errors import InputError
from hri.landmarks.face import CHIN, INNER_LIP_PAIRS, LEFT_EYE_OUTER, N_MESH, RIGHT_EYE_OUTER

FOREHEAD = 10  # MediaPipe's top-of-forehead midline point
# The points `lip_opening` reads: upper inner lips, lower inner lips, then its head-axis points.
LIP_LANDMARKS = (*(u for u, _ in INNER_LIP_PAIRS), *(v for _, v in INNER_LIP_PAIRS), FOREHEAD, CHIN, RIGHT_EYE_OUTER, LEFT_EYE_OUTER)
_N_PAIRS = len(INNER_LIP_PAIRS)


def normalize_landmarks(points: np.ndarray) -> np.ndarray:
    """Mean-shift and min-max scale face landmarks, frame by frame.

    points: (..., >=468, 3) landmarks (pixels or MediaPipe's normalised units); only the 468 mesh
    points are used. Each frame is centred on its mean and divided by its largest x/y extent
    (max - min), so faces at any distance and image position compare; the ratio of width to height,
    which carries the head's yaw, is kept. Returns (..., 468, 3).
    """
    points = np.asarray(points, dtype=np.float64)
    if points.ndim < 2 or points.shape[-1] != 3 or points.shape[-2] < N_MESH:
        raise InputError(f"face landmarks must have shape (..., {N_MESH} or more, 3), got {points.shape}")
    mesh = points[..., :N_MESH, :]
    centred = mesh - mesh.mean(axis=-2, keepdims=True)
    extent = (mesh[..., :2].max(axis=-2) - mesh[..., :2].min(axis=-2)).max(axis=-1)
    return centred / np.maximum(extent, 1e-12)[..., None, None]


def _as_landmarks(points: np.ndarray) -> np.ndarray:
    points = np.asarray(points, dtype=np.float64)
    if points.ndim < 2 or points.shape[-1] != 3 or points.shape[-2] < N_MESH:
        raise InputError(f"face landmarks must have shape (..., {N_MESH} or more, 3), got {points.shape}")
    return points


def mesh_radius(points: np.ndarray) -> np.ndarray:
    """RMS 3D distance of the 468 mesh points from their mean: the face's size, unchanged by head rotation.

    points: (..., >=468, 3) landmarks with z scaled like x (MediaPipe's pixels). Returns (...,) in the same unit.
    """
    mesh = _as_landmarks(points)[..., :N_MESH, :]
    return np.sqrt(((mesh - mesh.mean(axis=-2, keepdims=True)) ** 2).sum(axis=-1).mean(axis=-1))


def lip_opening(lip_points: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Sum over the inner-lip pairs of |lower - upper| along the head's own vertical axis, over `radius`.

    lip_points: (..., len(LIP_LANDMARKS), 3) = points[..., LIP_LANDMARKS, :]; radius: (...,) `mesh_radius`.
    The axis is 3D: forehead -> chin made perpendicular to the line through the eye corners, so the
    measure does not change when the head turns, and a lateral slip of the lips does not count.
    NaN points give NaN. Returns (...,) in units of the face's RMS radius (0 with the lips together).
    """
    p = np.asarray(lip_points, dtype=np.float64)
    if p.ndim < 2 or p.shape[-2:] != (len(LIP_LANDMARKS), 3):
        raise InputError(f"lip points must have shape (..., {len(LIP_LANDMARKS)}, 3), got {p.shape}")
    upper, lower = p[..., :_N_PAIRS, :], p[..., _N_PAIRS : 2 * _N_PAIRS, :]
    forehead, chin, right_eye, left_eye = (p[..., 2 * _N_PAIRS + k, :] for k in range(4))
    across = left_eye - right_eye
    across = across / np.linalg.norm(across, axis=-1, keepdims=True)
    down = chin - forehead
    down = down - (down * across).sum(axis=-1, keepdims=True) * across
    down = down / np.linalg.norm(down, axis=-1, keepdims=True)
    gaps = ((lower - upper) * down[..., None, :]).sum(axis=-1)
    return np.abs(gaps).sum(axis=-1) / np.asarray(radius, dtype=np.float64)


def lip_distance(points: np.ndarray) -> np.ndarray:
    """The mouth opening of one or more frames: `lip_opening` of the inner lips over `mesh_radius`.

    points: (..., >=468, 3) raw landmarks, z scaled like x (MediaPipe's `points_px`). Returns (...,):
    the summed vertical gaps of the inner-lip pairs in units of the face's RMS radius, invariant to the
    head's 3D rotation, distance and image position (0 with the lips together).
    """
    points = _as_landmarks(points)
    return lip_opening(points[..., LIP_LANDMARKS, :], mesh_radius(points))
