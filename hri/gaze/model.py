"""The generic six-point 3D face model and eyeball centres of Algorithm 4 (F and E).

Model frame (metres): origin at the nose tip; x toward the person's LEFT, y toward the chin,
z into the head. A face squarely facing an OpenCV camera has R_cam_face = identity.
Numbers: the widely used generic head-pose model (mm) behind the paper's open-source basis,
re-expressed in this right-handed frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hri.errors import InputError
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
    """points: (N, 3) model points in metres (N >= 4) for `landmarks` (MediaPipe indices).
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

def calibrate_face_model(face, K: np.ndarray, eye_span_m: float = 0.0866, eye_radius: float = 12.0e-3,
                         landmarks: tuple[int, ...] = GENERIC_FACE.landmarks) -> FaceModel:
    """A person's own face model from one frame in which they face and look at the camera.

    face: `FaceLandmarks` of that frame; K: 3x3 intrinsics. MediaPipe's (x, y, z) points (z scaled
    like x) form a near-orthographic 3D shape of the face; the `landmarks` points are centred on the
    nose tip and scaled to metres so that the outer eye corners lie `eye_span_m` apart (the generic
    model's span). The head pose of this frame is then solved with that model, and each eyeball
    centre placed `eye_radius` behind its pupil along the camera ray through the pupil (the eyes
    look at the camera), expressed in the model frame: the frame itself reads back as gazing at
    the camera.
    """
    from hri.gaze.head_pose import solve_head_pose

    pts = np.asarray(face.points_px, dtype=np.float64)
    span = np.linalg.norm(pts[LEFT_EYE_OUTER] - pts[RIGHT_EYE_OUTER])
    if span < 1e-6:
        raise InputError("face calibration: the eye corners coincide; not a usable face")
    model = (pts - pts[NOSE_TIP]) * (eye_span_m / span)
    iris = (LEFT_IRIS_CENTER, RIGHT_IRIS_CENTER)
    points = model[list(landmarks)]
    T = solve_head_pose(points, pts[list(landmarks), :2], K)
    rays = np.c_[pts[list(iris), :2], np.ones(2)] @ np.linalg.inv(np.asarray(K, dtype=np.float64)).T
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    pupil_depth = (model[list(iris)] @ T[:3, :3].T + T[:3, 3])[:, 2]
    eyes_cam = rays * (pupil_depth / rays[:, 2])[:, None] + eye_radius * rays
    eyes = (eyes_cam - T[:3, 3]) @ T[:3, :3]
    return FaceModel(points=points, landmarks=tuple(landmarks), eye_centers=eyes, iris=iris, eye_radius=eye_radius)
