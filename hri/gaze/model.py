"""The generic six-point 3D face model and eyeball centres of Algorithm 4 (F and E).

Model frame (metres): origin at the nose tip; x toward the person's LEFT, y toward the chin,
z into the head. A face squarely facing an OpenCV camera has R_cam_face = identity.
Numbers: the widely used generic head-pose model (mm) behind the paper's open-source basis,
re-expressed in this right-handed frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hri.landmarks.face import (
    CHIN,
    LEFT_EYE_OUTER,
    LEFT_IRIS_CENTER,
    LEFT_MOUTH_CORNER,
    NOSE_TIP,
    RIGHT_EYE_OUTER,
    RIGHT_IRIS_CENTER,
    RIGHT_MOUTH_CORNER,
)


@dataclass(frozen=True)
class FaceModel:
    """points: (6, 3) model points in metres for `landmarks` (MediaPipe indices).
    eye_centers: (2, 3) eyeball centres, rows (person's left, person's right).
    iris: MediaPipe indices of the (left, right) iris centres. eye_radius: metres, centre to pupil.
    """

    points: np.ndarray
    landmarks: tuple[int, ...]
    eye_centers: np.ndarray
    iris: tuple[int, int]
    eye_radius: float


GENERIC_FACE = FaceModel(
    points=np.array(
        [
            (0.0, 0.0, 0.0),  # nose tip
            (0.0, 63.6, 12.5),  # chin
            (43.3, -32.7, 26.0),  # left eye, outer corner
            (-43.3, -32.7, 26.0),  # right eye, outer corner
            (28.9, 28.9, 24.1),  # left mouth corner
            (-28.9, 28.9, 24.1),  # right mouth corner
        ]
    )
    * 1e-3,
    landmarks=(NOSE_TIP, CHIN, LEFT_EYE_OUTER, RIGHT_EYE_OUTER, LEFT_MOUTH_CORNER, RIGHT_MOUTH_CORNER),
    eye_centers=np.array([(29.05, -32.7, 39.5), (-29.05, -32.7, 39.5)]) * 1e-3,
    iris=(LEFT_IRIS_CENTER, RIGHT_IRIS_CENTER),
    eye_radius=12.0e-3,
)
