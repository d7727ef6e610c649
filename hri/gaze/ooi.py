"""Object of interest from gaze: the nearest object within theta_d of the gaze line (Section 4.5)."""

from __future__ import annotations

import numpy as np

from hri.errors import InputError

# A gaze within this angle of the eyes-to-camera line is a look at the robot (mutual gaze), not at
# an object. Chosen on the gaze suite's validation seeds 1 and 2 (corners_refined): looks into the
# camera came out at 0.6-9.7 deg (2.2 deg at most with the eye corners refined on the image), looks
# at objects at 31.6 deg and more.
MUTUAL_GAZE_DEG = 15.0
# Our acceptance cone for the nearest-object rule (the paper's theta_d is 45 px, about 5 deg at
# 525 px focal length), matched to the gaze error (median 4.6-6.3 deg on validation, with a tail past
# 20 deg) instead of a pointing-like precision. Chosen on validation seeds 1 and 2: the smallest angle
# on the gaze suite's plateau (objects, looks at the camera and away: 0.73 / 0.79 at 4.9 deg, 0.92 /
# 0.90 at 16, 0.94 / 0.92 at 18 and 20) and inside the fusion gaze layout's (0.93 / 0.93 from 10 to 22).
GAZE_CONE_DEG = 18.0


def gaze_distances(origin: np.ndarray, direction: np.ndarray, centers: dict[str, np.ndarray]) -> dict[str, float]:
    """Distance of each object centre from the gaze ray (origin + s * direction, s >= 0).

    Works in the image (pixels, (2,) arrays) or in 3D (metres, (3,) arrays); centres behind the
    origin are at their distance from the origin.
    """
    o = np.asarray(origin, dtype=np.float64)
    d = np.asarray(direction, dtype=np.float64)
    norm = np.linalg.norm(d)
    if norm < 1e-12:
        raise InputError("the gaze direction has zero length")
    d = d / norm
    out = {}
    for name, c in centers.items():
        c = np.asarray(c, dtype=np.float64)
        if c.shape != o.shape:
            raise InputError(f"object {name!r} centre has shape {c.shape}, the gaze origin {o.shape}")
        v = c - o
        s = max(float(v @ d), 0.0)
        out[name] = float(np.linalg.norm(v - s * d))
    return out


def gaze_object(origin: np.ndarray, direction: np.ndarray, centers: dict[str, np.ndarray], theta_d: float) -> str | None:
    """Name of the object whose centre is nearest the gaze ray, if within theta_d; else None.

    centers: name -> (2,) pixel or (3,) camera-frame centre (same space as origin and direction);
    theta_d: the threshold distance in that space's unit.
    """
    if theta_d <= 0:
        raise InputError(f"theta_d must be > 0, got {theta_d}")
    dist = gaze_distances(origin, direction, centers)
    if not dist:
        return None
    name = min(dist, key=dist.get)
    return name if dist[name] <= theta_d else None


def theta_d_pixels(theta_d_deg: float, K: np.ndarray) -> float:
    """The image threshold theta_d (pixels) that a visual angle of `theta_d_deg` degrees spans at
    the centre of a camera with intrinsics K (3x3): fx * tan(angle). The same angle serves every
    camera resolution and field of view."""
    if not 0 < theta_d_deg < 90:
        raise InputError(f"theta_d_deg must be in (0, 90), got {theta_d_deg}")
    return float(np.asarray(K, dtype=np.float64)[0, 0] * np.tan(np.radians(theta_d_deg)))


def camera_angle_deg(origin_cam: np.ndarray, direction_cam: np.ndarray) -> float:
    """Angle (degrees) between a 3D gaze ray (camera frame, metres) and the line from its origin
    (the eyes) to the camera: 0 when the person looks straight into the robot's camera."""
    o = np.asarray(origin_cam, dtype=np.float64).reshape(3)
    d = np.asarray(direction_cam, dtype=np.float64).reshape(3)
    if np.linalg.norm(o) < 1e-9 or np.linalg.norm(d) < 1e-12:
        raise InputError("camera_angle_deg needs a gaze origin away from the camera and a non-zero direction")
    return float(np.degrees(np.arccos(np.clip(-o @ d / (np.linalg.norm(o) * np.linalg.norm(d)), -1.0, 1.0))))


def looks_at_camera(origin_cam: np.ndarray, direction_cam: np.ndarray, theta_deg: float = MUTUAL_GAZE_DEG) -> bool:
    """Whether the 3D gaze ray (camera frame) points at the camera within `theta_deg` (mutual gaze)."""
    return camera_angle_deg(origin_cam, direction_cam) < theta_deg
