"""Landmark normalisation shared by the facing classifier and the speaking detector."""

from __future__ import annotations

import numpy as np

from hri.errors import InputError
from hri.landmarks.face import INNER_LIP_PAIRS, N_MESH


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


def lip_distance(points: np.ndarray) -> np.ndarray:
    """Sum over the inner-lip pairs of |upper - lower| (x and y) on normalised landmarks.

    points: (..., >=468, 3) raw landmarks of one or more frames. Returns (...,): the mouth opening
    in units of the face's extent (0 with the lips together).
    """
    norm = normalize_landmarks(points)
    upper = norm[..., [u for u, _ in INNER_LIP_PAIRS], :2]
    lower = norm[..., [v for _, v in INNER_LIP_PAIRS], :2]
    return np.abs(upper - lower).sum(axis=(-1, -2))
