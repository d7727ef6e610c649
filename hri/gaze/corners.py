"""Eye-in-head gaze from the iris centre relative to the eye corners (the "corners" method).

Each eye is read on its own: the iris centre's offset from the midpoint of that eye's two corners,
measured on the plane through the eye perpendicular to the camera ray (so off-axis eyes are not
skewed), scaled to metres by the eye width (`EYE_WIDTH_M` along the head's x axis, foreshortened
by the head rotation), is the projection of (eyeball-centre offset + eye_radius * gaze). One frame
in which the person looks at the camera fixes the eyeball-centre offset; afterwards only the head
ROTATION enters, not its position, and the gaze follows from the orthographic sphere model
sin(eye angle) ~ iris offset / eye radius.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hri.errors import InputError
from hri.landmarks.face import (
    LEFT_EYE_INNER,
    LEFT_EYE_OUTER,
    LEFT_IRIS_CENTER,
    RIGHT_EYE_INNER,
    RIGHT_EYE_OUTER,
    RIGHT_IRIS_CENTER,
)

EYE_WIDTH_M = 0.030  # corner to corner of a typical eye opening
EYE_RADIUS_M = 0.012  # a typical 24 mm eyeball
# How far the pupil lies in front of the eye corners' midpoint (toward the camera, when looking at
# it): the eyeball centre sits eye_radius - this behind the corners. Anatomically the cornea stands
# well in front of the corners. Chosen on the gaze suite's validation seeds 1 and 2 with the corners
# found on the image (`hri.gaze.refine_eyes`), median error over the looks at objects and the camera:
# 7.5 / 6.3 deg at 6 mm, 5.5 / 3.6 at 7 mm, 3.3 / 3.3 at 8 mm, 5.1 / 4.6 at 9 mm, 6.9 / 5.6 at 10 mm.
# The error is sensitive to it (about 2 deg per mm): a person's own value would do better.
PUPIL_PROTRUSION_M = 0.008
# An eye read further than this from the head's forward axis is not believed while the other eye
# is within it: such reads are the far eye at the face's silhouette or a pupil the lid hides. The
# mannequin's true eye-in-head angle has a median of 20-23 deg and a 95th percentile of 35-37 deg
# in the gaze suite. Chosen on its validation seeds 1 and 2 (median error of corners_refined with
# `hri.gaze.refine_eyes`): 4.1 / 4.2 deg with no limit, 3.7 / 3.1 at 40, 3.3 / 3.3 at 35,
# 4.5 / 3.8 at 30, 4.4 / 3.9 at 25.
MAX_EYE_IN_HEAD_DEG = 35.0
# A calibrated eyeball centre further than this (metres) across the head (face-model x and y) from
# its corners' midpoint was read on a lost pupil (`checked_calibration`). Development population,
# validation seeds 1 and 2, the shipped eyes of the 384 calibration frames (768 eyes): eyes whose
# pupil lies within 0.1 eye widths of the true one are 0.6 mm off the midpoint (median; 99th
# percentile 3.3, largest 5.6); the three eyes read 0.26-0.99 eye widths off (a shadowed eye, side
# light) are 8.6-10.7 mm off. Shipped method, calibrated median error, headline band / far band
# worst group, seed 1 / seed 2: no check 3.50 / 4.18 deg, 29.2 / 44.7; 4 mm 3.50 / 4.31, 29.2 / 27.8;
# 5 mm the same; 6 mm 3.50 / 4.18, 29.2 / 27.8; 8 mm the same as 6 (the shipped eyes of this commit's
# predecessor, eye_net.pt a52df0c4f7de).
MAX_CALIBRATION_OFFSET_M = 0.006
# Rows (person's left eye, person's right eye): (corner toward the person's left, corner toward their right, iris).
EYES = ((LEFT_EYE_OUTER, LEFT_EYE_INNER, LEFT_IRIS_CENTER), (RIGHT_EYE_INNER, RIGHT_EYE_OUTER, RIGHT_IRIS_CENTER))


@dataclass(frozen=True)
class EyeCalibration:
    """centers_face: (2, 3) eyeball centre minus corner midpoint, metres, face-model frame (rows
    person's left, right eye). eye_width, eye_radius: metres.
    """

    centers_face: np.ndarray
    eye_width: float = EYE_WIDTH_M
    eye_radius: float = EYE_RADIUS_M


def _plane(points_px: np.ndarray, K: np.ndarray, ray: np.ndarray) -> np.ndarray:
    """(N, 3) camera-frame points on the plane ray . X = 1 hit by the pixels' rays (units: metres / depth)."""
    r = np.c_[points_px, np.ones(len(points_px))] @ np.linalg.inv(K).T
    return r / (r @ ray)[:, None]


def eye_geometry(points_px: np.ndarray, K: np.ndarray, R_cam_face: np.ndarray, eye_width: float = EYE_WIDTH_M):
    """Per eye: camera ray to the corner midpoint (2, 3), iris offset from the midpoint (2, 3) in metres
    on the plane perpendicular to that ray (camera frame), and the metres-per-plane-unit scale (2,).

    points_px: (478, >=2) MediaPipe landmarks in pixels; R_cam_face: head rotation (face-model frame).
    """
    K = np.asarray(K, dtype=np.float64)
    rays, offsets, depth = np.empty((2, 3)), np.empty((2, 3)), np.empty(2)
    axis = R_cam_face[:, 0]  # the head's x axis (toward the person's left) in the camera frame
    for e, (a, b, iris) in enumerate(EYES):
        mid = 0.5 * (points_px[a, :2] + points_px[b, :2])
        ray = np.linalg.solve(K, np.append(mid, 1.0))
        ray /= np.linalg.norm(ray)
        pa, pb, pi = _plane(points_px[[a, b, iris], :2], K, ray)
        axis_perp = np.linalg.norm(axis - (axis @ ray) * ray)
        if axis_perp < 1e-3 or np.linalg.norm(pa - pb) < 1e-9:
            raise InputError("corner gaze: the eye is seen edge-on or its corners coincide")
        depth[e] = eye_width * axis_perp / np.linalg.norm(pa - pb)  # metres per plane unit = eye depth
        rays[e] = ray
        offsets[e] = (pi - 0.5 * (pa + pb)) * depth[e]
    return rays, offsets, depth


def calibrate_eyes(face, K: np.ndarray, R_cam_face: np.ndarray, eye_width: float = EYE_WIDTH_M,
                   eye_radius: float = EYE_RADIUS_M, mesh_depth: bool = False,
                   pupil_protrusion: float = PUPIL_PROTRUSION_M) -> EyeCalibration:
    """Eyeball-centre offsets from one frame in which the person looks at the camera.

    face: `FaceLandmarks` of that frame; R_cam_face: its head rotation. Each pupil lies at its
    measured offset from the corner midpoint, `pupil_protrusion` in front of the corners' depth
    (mesh_depth=False) or shifted from it by MediaPipe's relative z of iris vs corners
    (mesh_depth=True); the eyeball centre is `eye_radius` behind the pupil along the camera ray.
    """
    pts = np.asarray(face.points_px, dtype=np.float64)
    K = np.asarray(K, dtype=np.float64)
    rays, offsets, depth = eye_geometry(pts, K, R_cam_face, eye_width)
    centers = np.empty((2, 3))
    for e, (a, b, iris) in enumerate(EYES):
        pupil = offsets[e]
        if mesh_depth:  # MediaPipe z is in pixels like x; nearer the camera = smaller
            pupil = pupil + (pts[iris, 2] - 0.5 * (pts[a, 2] + pts[b, 2])) / K[0, 0] * depth[e] * rays[e]
        else:
            pupil = pupil - pupil_protrusion * rays[e]
        centers[e] = R_cam_face.T @ (pupil + eye_radius * rays[e])
    return EyeCalibration(centers_face=centers, eye_width=eye_width, eye_radius=eye_radius)


def corner_gaze(points_px: np.ndarray, K: np.ndarray, R_cam_face: np.ndarray, calib: EyeCalibration) -> np.ndarray:
    """(2, 3) unit gaze directions (camera frame) of the (person's left, right) eye.

    Orthographic along each eye's camera ray: iris offset = proj(R c + r g); the gaze's component
    along the ray is chosen pointing back toward the camera (the eye is visible).
    """
    rays, offsets, _ = eye_geometry(np.asarray(points_px, dtype=np.float64), K, R_cam_face, calib.eye_width)
    out = np.empty((2, 3))
    for e in range(2):
        ray = rays[e]
        c = R_cam_face @ calib.centers_face[e]
        b = (offsets[e] - (c - (c @ ray) * ray)) / calib.eye_radius
        b -= (b @ ray) * ray
        n = np.linalg.norm(b)
        if n > 1.0:
            b /= n
            n = 1.0
        out[e] = b - np.sqrt(1.0 - n * n) * ray
    return out


def plausible_eyes(gaze_cam: np.ndarray, R_cam_face: np.ndarray, limit_deg: float = MAX_EYE_IN_HEAD_DEG) -> np.ndarray:
    """(2,) bool: which of the (person's left, right) eyes' gaze (2, 3) (camera frame, unit) lies
    within `limit_deg` of the head's forward axis (-z of the face-model frame); both when neither does."""
    forward = -R_cam_face[:, 2]
    ok = gaze_cam @ forward >= np.cos(np.radians(limit_deg))
    return ok if ok.any() else np.ones(2, dtype=bool)


def checked_calibration(calib: EyeCalibration, limit_m: float = MAX_CALIBRATION_OFFSET_M) -> EyeCalibration:
    """`calib` with an eye whose centre lies more than `limit_m` across the head (face-model x, y)
    from its corners' midpoint replaced: by the other eye's centre mirrored (x negated) where that
    one is within the limit, else by the midpoint's own axis (x = y = 0, its depth kept). A person
    looking at the camera has each pupil near its corners' midpoint; further off, the pupil was
    lost on the calibration frame."""
    c = np.array(calib.centers_face, dtype=np.float64)
    bad = np.hypot(c[:, 0], c[:, 1]) > limit_m
    if not bad.any():
        return calib
    out = c.copy()
    for e in np.flatnonzero(bad):
        if bad[1 - e]:
            out[e, :2] = 0.0
        else:
            out[e] = c[1 - e] * (-1.0, 1.0, 1.0)
    return EyeCalibration(centers_face=out, eye_width=calib.eye_width, eye_radius=calib.eye_radius)


def calibrate_user(face, K: np.ndarray, pupil_protrusion: float = PUPIL_PROTRUSION_M,
                   max_offset_m: float | None = MAX_CALIBRATION_OFFSET_M):
    """The user's own face model (`hri.gaze.calibrate_face_model`) and eyes (`calibrate_eyes`,
    then `checked_calibration` with `max_offset_m`; None: unchecked) from one frame in which they
    face and look at the camera: (FaceModel, EyeCalibration), the `face_model` and
    `eye_calibration` of a "corners" GazeEstimator."""
    from hri.gaze.head_pose import solve_head_pose
    from hri.gaze.model import calibrate_face_model

    model = calibrate_face_model(face, K)
    T = solve_head_pose(model.points, np.asarray(face.points_px)[list(model.landmarks), :2], K)
    eyes = calibrate_eyes(face, K, T[:3, :3], pupil_protrusion=pupil_protrusion)
    return model, eyes if max_offset_m is None else checked_calibration(eyes, max_offset_m)
