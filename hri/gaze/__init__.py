"""Gaze (Section 3.6, Algorithm 4): head pose by solvePnP, pupils, gaze line, object of interest."""

from hri.gaze.corners import (MAX_EYE_IN_HEAD_DEG, EyeCalibration, UncalibratedPrior, calibrate_eyes, calibrate_user, checked_calibration,
                              corner_gaze, plausible_eyes, uncalibrated_eyes)
from hri.gaze.estimator import METHODS, GazeEstimator, GazeResult
from hri.gaze.eye_net import learned_eyes
from hri.gaze.hybrid import blend_eyes, shipped_eyes
from hri.gaze.iris import refine_iris
from hri.gaze.head_pose import image_to_model_affine, project, solve_head_pose
from hri.gaze.model import GENERIC_FACE, FaceModel, calibrate_face_model
from hri.gaze.opening import refine_corners, refine_eyes
from hri.gaze.shipped import SHIPPED_METHOD, shipped_estimator
from hri.gaze.ooi import GAZE_CONE_DEG, MUTUAL_GAZE_DEG, camera_angle_deg, gaze_distances, gaze_object, looks_at_camera, theta_d_pixels

__all__ = [
    "GENERIC_FACE", "METHODS", "EyeCalibration", "UncalibratedPrior", "calibrate_eyes", "calibrate_user", "checked_calibration", "corner_gaze", "plausible_eyes", "MAX_EYE_IN_HEAD_DEG", "FaceModel", "calibrate_face_model", "GazeEstimator", "GazeResult", "GAZE_CONE_DEG", "MUTUAL_GAZE_DEG", "camera_angle_deg", "gaze_distances", "gaze_object", "looks_at_camera",
    "SHIPPED_METHOD", "blend_eyes", "shipped_eyes", "shipped_estimator", "uncalibrated_eyes", "image_to_model_affine", "learned_eyes", "project", "refine_corners", "refine_eyes", "refine_iris", "solve_head_pose", "theta_d_pixels",
]
