"""Gaze from head pose and pupils (Algorithm 4, Eqs. 14-17)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from hri.errors import InputError
from hri.geometry.euler import euler_deg_from_rotation
from hri.gaze.corners import EyeCalibration, blend_directions, corner_gaze, plausible_eyes
from hri.gaze.head_pose import image_to_model_affine, project, solve_head_pose
from hri.gaze.model import GENERIC_FACE, FaceModel
from hri.landmarks.face import FaceLandmarks
from hri.uoi.weights import recency_weights

METHODS = ("paper", "sphere", "corners")


@dataclass
class GazeResult:
    """Gaze of one face in one frame (or voted over frames).

    T_cam_face: 4x4 head pose (model frame of `hri.gaze.model`). head_euler_deg: (phi, theta, psi).
    pupils_px: (2, 2) iris centres, rows (person's left, person's right) — Algorithm 4's P.
    gaze_points_px: (2, 2) head-compensated gaze points g of Eq. 16, same rows; D_g = [P, g].
    origin_px, direction_px: the 2D gaze line (pupil midpoint, unit direction in the image).
    origin_cam, direction_cam: the 3D gaze ray in the camera frame (metres, unit vector).
    """

    T_cam_face: np.ndarray
    head_euler_deg: np.ndarray
    pupils_px: np.ndarray
    gaze_points_px: np.ndarray
    origin_px: np.ndarray
    direction_px: np.ndarray
    origin_cam: np.ndarray
    direction_cam: np.ndarray


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(n, 1e-12)


class GazeEstimator:
    """Algorithm 4 on MediaPipe face landmarks.

    K: 3x3 intrinsics. method: "paper" maps the pupil pixels into the model by the image-to-model
    affine (Algorithm 4, lines 11-13); "sphere" back-projects each pupil pixel through the head pose
    onto the model's eyeball sphere, which keeps the pupil's depth; "corners" reads each iris against
    its eye corners (`hri.gaze.corners`, needs `eye_calibration`) and uses only the head ROTATION,
    the gaze starting between the model's eyeball centres, its direction blended with the
    uncalibrated reading's where the calibration carries one (`EyeCalibration.prior`); an eye read
    implausibly far from the head's axis is left out while the other is not (`hri.gaze.plausible_eyes`). gaze_distance: d of Eq. 15
    (model units are metres; any value > 1 works, it only lengthens the line).
    n_frames, alpha, base: the Eq. 17 weighted vote of `estimate_sequence`.
    poses: a dict shared by estimators that read the same faces (e.g. every variant of one look):
    head poses memoised by (K, model points, landmark pixels). `solve_head_pose` is deterministic,
    so sharing gives every estimator the pose it would solve itself, bit for bit.
    """

    def __init__(self, K: np.ndarray, method: str = "paper", face_model: FaceModel = GENERIC_FACE,
                 gaze_distance: float = 10.0, n_frames: int = 5, alpha: float = 0.1, base: float = 2.0,
                 eye_calibration: EyeCalibration | None = None, poses: dict | None = None):
        K = np.asarray(K, dtype=np.float64)
        if K.shape != (3, 3):
            raise InputError(f"camera matrix K must be 3x3, got shape {K.shape}")
        if method not in METHODS:
            raise InputError(f"unknown gaze method {method!r}; choose one of {', '.join(METHODS)}")
        if method == "corners" and eye_calibration is None:
            raise InputError("gaze method 'corners' needs an eye_calibration (hri.gaze.calibrate_eyes)")
        self.K = K
        self.method = method
        self.face_model = face_model
        self.gaze_distance = gaze_distance
        self.n_frames = n_frames
        self.alpha = alpha
        self.base = base
        self.eye_calibration = eye_calibration
        self.poses = poses

    def _head_pose(self, points: np.ndarray, f: np.ndarray) -> np.ndarray:
        """`solve_head_pose` of model `points` at pixels `f`, through the shared `poses` if any (a copy)."""
        if self.poses is None:
            return solve_head_pose(points, f, self.K)
        key = (self.K.tobytes(), points.shape, np.asarray(points, np.float64).tobytes(), np.asarray(f, np.float64).tobytes())
        if key not in self.poses:
            self.poses[key] = solve_head_pose(points, f, self.K)
        return self.poses[key].copy()

    def _pupils_in_model(self, P: np.ndarray, f: np.ndarray, T: np.ndarray) -> np.ndarray:
        m = self.face_model
        if self.method == "paper":
            A = image_to_model_affine(f, m.points)
            return np.c_[P, np.zeros(len(P)), np.ones(len(P))] @ A.T
        R, t = T[:3, :3], T[:3, 3]
        origin = -R.T @ t
        rays = _unit(np.c_[P, np.ones(len(P))] @ np.linalg.inv(self.K).T @ R)  # model frame, (2, 3)
        out = np.empty((len(P), 3))
        for i, (d, c) in enumerate(zip(rays, m.eye_centers)):
            oc = origin - c
            b = d @ oc
            disc = b * b - (oc @ oc - m.eye_radius**2)
            if disc >= 0:
                out[i] = origin + (-b - np.sqrt(disc)) * d
            else:  # ray misses the sphere: nearest point of the sphere to the ray
                q = origin - b * d
                out[i] = c + m.eye_radius * _unit(q - c)
        return out

    def estimate(self, face: FaceLandmarks) -> GazeResult:
        """Gaze of one face in one frame; InputError for landmarks that are not finite (N, 2+) pixels."""
        m = self.face_model
        pts = np.asarray(face.points_px, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] < 2 or not np.all(np.isfinite(pts[:, :2])):
            raise InputError(f"gaze: face landmarks must be finite (N, 2+) pixels, got shape {pts.shape}"
                             + ("" if pts.ndim != 2 else f" with {int((~np.isfinite(pts[:, :2])).any(axis=1).sum())} non-finite"))
        f = face.points_px[list(m.landmarks), :2]
        T = self._head_pose(m.points, f)
        P = face.points_px[list(m.iris), :2]
        if self.method == "corners":
            g, origin_cam, direction_cam = self._gaze_corners(face, T, P)
        else:
            g, origin_cam, direction_cam = self._gaze_model(f, T, P)
        euler = euler_deg_from_rotation(T[:3, :3])  # (phi, theta, psi), also at gimbal lock
        return GazeResult(
            T_cam_face=T,
            head_euler_deg=euler,
            pupils_px=P,
            gaze_points_px=g,
            origin_px=P.mean(axis=0),
            direction_px=_unit((g - P).mean(axis=0)),
            origin_cam=origin_cam,
            direction_cam=direction_cam,
        )

    def _gaze_model(self, f: np.ndarray, T: np.ndarray, P: np.ndarray):
        """Algorithm 4 ("paper", "sphere"): gaze points (2, 2) px, origin (3,) and direction (3,) in the camera frame."""
        m = self.face_model
        Pw = self._pupils_in_model(P, f, T)
        G = m.eye_centers + (Pw - m.eye_centers) * self.gaze_distance  # Eq. 15
        g = project(G, T, self.K)
        p_i = project(Pw, T, self.K)
        g = P + (g - P) - (p_i - P)  # Eq. 16: head-motion compensation
        direction_cam = _unit(_unit(Pw - m.eye_centers).mean(axis=0) @ T[:3, :3].T)
        return g, T[:3, :3] @ m.eye_centers.mean(axis=0) + T[:3, 3], direction_cam

    def _gaze_corners(self, face: FaceLandmarks, T: np.ndarray, P: np.ndarray):
        """Iris against the eye corners ("corners"): gaze points (2, 2) px, origin and direction in the
        camera frame. The direction is the mean of the eyes `plausible_eyes` keeps; with the
        calibration's `prior`, blended with the prior's own (its head pose, its eyes kept), and
        each eye's line likewise."""
        m = self.face_model
        gaze, direction = self._corner_reading(face, T[:3, :3], self.eye_calibration)  # camera frame
        prior = self.eye_calibration.prior
        if prior is not None and prior.weight > 0.0:
            pm = prior.face_model
            R = self._head_pose(pm.points, face.points_px[list(pm.landmarks), :2])[:3, :3]
            gaze_p, direction_p = self._corner_reading(face, R, prior.eyes)
            gaze = blend_directions(gaze, gaze_p, prior.weight)
            direction = blend_directions(direction, direction_p, prior.weight)
        centres = m.eye_centers @ T[:3, :3].T + T[:3, 3]
        r = m.eye_radius
        p_i = project(centres + r * gaze, np.eye(4), self.K)
        g = P + project(centres + r * self.gaze_distance * gaze, np.eye(4), self.K) - p_i
        return g, centres.mean(axis=0), direction

    def _corner_reading(self, face: FaceLandmarks, R: np.ndarray, calib: EyeCalibration):
        """(2, 3) eye directions (`corner_gaze`) and their plausible eyes' mean direction (3,), camera frame."""
        gaze = corner_gaze(face.points_px, self.K, R, calib)
        return gaze, _unit(gaze[plausible_eyes(gaze, R)].mean(axis=0))

    def estimate_sequence(self, faces: list[FaceLandmarks]) -> GazeResult:
        """The newest frame's gaze with directions replaced by the Eq. 17 vote over the last n frames.

        faces: one face's landmarks over consecutive frames, oldest to newest.
        """
        if not faces:
            raise InputError("estimate_sequence needs at least one frame of face landmarks")
        results = [self.estimate(f) for f in faces[-self.n_frames :]]
        w = recency_weights(len(results), self.alpha, self.base)
        return dataclasses.replace(
            results[-1],
            direction_cam=_unit(w @ np.stack([r.direction_cam for r in results])),
            direction_px=_unit(w @ np.stack([r.direction_px for r in results])),
        )
