"""Synthetic MediaPipe-like face landmarks with known head pose, eye rotation and mouth opening."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from hri.gaze.model import GENERIC_FACE
from hri.landmarks.face import INNER_LIP_PAIRS, FaceLandmarks
from hri.uoi.features import FOREHEAD

K = np.array([[600.0, 0.0, 320.0], [0.0, 600.0, 240.0], [0.0, 0.0, 1.0]])

_rng = np.random.default_rng(1234)
_u = _rng.uniform(-1, 1, (478, 2))
# Points on the front of an ellipsoid head (model frame: x person's left, y chin, z into the head).
BASE = np.c_[0.07 * _u[:, 0], 0.09 * _u[:, 1], 0.09 - 0.09 * np.sqrt(np.clip(1 - _u[:, 0] ** 2 * 0.8 - _u[:, 1] ** 2 * 0.8, 0, 1))]
BASE[list(GENERIC_FACE.landmarks)] = GENERIC_FACE.points
BASE[FOREHEAD] = (0.0, -0.09, 0.035)  # midline, above the eyes


def face_model_points(mouth_open_m: float = 0.0, eye_yaw_deg: float = 0.0, eye_pitch_deg: float = 0.0,
                      lip_slip_m: float = 0.0) -> np.ndarray:
    """(478, 3) model-frame points: the mouth open by `mouth_open_m`, both eyes turned.

    Eye yaw > 0 turns the gaze toward the person's left (+x), pitch > 0 toward the chin (+y).
    lip_slip_m: the lower inner lip shifted sideways (+x) by this much (a lateral slip, not an opening).
    """
    pts = BASE.copy()
    for k, (u, l) in enumerate(INNER_LIP_PAIRS):
        x = -0.02 + 0.04 * k / (len(INNER_LIP_PAIRS) - 1)
        pts[u] = (x, 0.03 - mouth_open_m / 2, 0.02)
        pts[l] = (x + lip_slip_m, 0.03 + mouth_open_m / 2, 0.02)
    gaze = gaze_direction_model(eye_yaw_deg, eye_pitch_deg)
    for idx, c in zip(GENERIC_FACE.iris, GENERIC_FACE.eye_centers):
        pts[idx] = c + GENERIC_FACE.eye_radius * gaze
    return pts


def gaze_direction_model(eye_yaw_deg: float, eye_pitch_deg: float) -> np.ndarray:
    """Unit gaze direction in the model frame; (0, 0, -1) looks out of the face."""
    return Rotation.from_euler("YX", [-eye_yaw_deg, eye_pitch_deg], degrees=True).apply([0.0, 0.0, -1.0])


def head_pose(yaw_deg: float, pitch_deg: float = 0.0, roll_deg: float = 0.0, distance_m: float = 0.8,
              offset_m=(0.0, 0.0)) -> np.ndarray:
    """T_cam_face of a face at `distance_m` turned by yaw (about its vertical axis), pitch, roll."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("YXZ", [yaw_deg, pitch_deg, roll_deg], degrees=True).as_matrix()
    T[:3, 3] = (offset_m[0], offset_m[1], distance_m)
    return T


def landmarks(T_cam_face: np.ndarray, model_points: np.ndarray, noise_px: float = 0.0, seed: int = 0) -> FaceLandmarks:
    """Project model points like MediaPipe: pixels x, y and a relative depth z scaled like x."""
    p = model_points @ T_cam_face[:3, :3].T + T_cam_face[:3, 3]
    uv = p @ K.T
    uv = uv[:, :2] / uv[:, 2:3]
    if noise_px:
        uv = uv + np.random.default_rng(seed).normal(0, noise_px, uv.shape)
    z = (p[:, 2] - p[:, 2].mean()) * K[0, 0] / p[:, 2].mean()
    return FaceLandmarks(points_px=np.c_[uv, z], image_size=(640, 480))
