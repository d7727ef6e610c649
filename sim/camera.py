"""Pinhole camera geometry: intrinsics from MuJoCo's fovy, projection, MuJoCo <-> OpenCV frames.

MuJoCo cameras look along their -z axis with +y up; the OpenCV camera frame used everywhere
else has x right, y down, z forward: R_mjcam_cvcam = diag(1, -1, -1).

Auto-exposure (`AutoExposure`, a profile's default in `AUTO_EXPOSURE`, `settle_gain`): the gain
`sim.world.World` scales the scene's radiance by (every light and glowing surface) before the
image is rendered and clipped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

R_MJCAM_CVCAM = np.diag([1.0, -1.0, -1.0])


def fovy_from_focal(focal_px: float, height_px: int) -> float:
    """Vertical field of view (deg) of a pinhole camera with focal length ``focal_px``."""
    return math.degrees(2.0 * math.atan(height_px / (2.0 * focal_px)))


def intrinsics(width_px: int, height_px: int, fovy_deg: float) -> np.ndarray:
    """3x3 K of MuJoCo's camera with vertical field of view ``fovy_deg``: square pixels, principal
    point at the image centre, pixel centres at integer coordinates (OpenCV), so cx = (W - 1) / 2."""
    f = height_px / (2.0 * math.tan(math.radians(fovy_deg) / 2.0))
    return np.array([[f, 0.0, (width_px - 1) / 2.0], [0.0, f, (height_px - 1) / 2.0], [0.0, 0.0, 1.0]])


def project(K: np.ndarray, points_cam: np.ndarray) -> np.ndarray:
    """(..., 2) pixel coordinates of (..., 3) points in the OpenCV camera frame (metres)."""
    uvw = np.asarray(points_cam, float) @ np.asarray(K, float).T
    return uvw[..., :2] / uvw[..., 2:3]


def transform(T: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply the 4x4 transform ``T`` to (N, 3) points."""
    return np.asarray(points, float) @ T[:3, :3].T + T[:3, 3]


def pose_matrix(R: np.ndarray, t) -> np.ndarray:
    """4x4 homogeneous transform from a 3x3 rotation and a translation."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def T_world_cvcam(cam_xpos: np.ndarray, cam_xmat: np.ndarray) -> np.ndarray:
    """4x4 pose of the OpenCV camera frame in the world from MuJoCo's ``data.cam_xpos/cam_xmat``."""
    return pose_matrix(np.asarray(cam_xmat, float).reshape(3, 3) @ R_MJCAM_CVCAM, cam_xpos)


def convex_polygon_mask(polygon_px: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: pixels whose centre lies inside the convex polygon (N, 2) (either winding),
    the rasteriser's rule, so it matches rendered masks."""
    h, w = shape
    mask = np.zeros((h, w), bool)
    poly = np.asarray(polygon_px, float)
    x0, y0 = np.clip(np.floor(poly.min(axis=0)).astype(int), 0, [w, h])
    x1, y1 = np.clip(np.ceil(poly.max(axis=0)).astype(int) + 1, 0, [w, h])
    if x1 <= x0 or y1 <= y0:
        return mask
    xs, ys = np.meshgrid(np.arange(x0, x1, dtype=float), np.arange(y0, y1, dtype=float))
    inside_pos = np.ones(xs.shape, bool)
    inside_neg = np.ones(xs.shape, bool)
    for (ax, ay), (bx, by) in zip(poly, np.roll(poly, -1, axis=0)):
        cross = (bx - ax) * (ys - ay) - (by - ay) * (xs - ax)
        inside_pos &= cross >= 0
        inside_neg &= cross <= 0
    mask[y0:y1, x0:x1] = inside_pos | inside_neg
    return mask


# ---- auto-exposure ----------------------------------------------------------------------------

# Mid-grey, the level the auto-exposure brings the scene's mean luma to: ISO 12232:2006's
# standard output sensitivity places an 18 % grey reflector (CIE L* = 50, Y = 0.184) at the 8-bit
# sRGB level 118 (0.461 x 255), the level reflected-light meters are calibrated to.
MID_GREY_LEVEL = 118.0
# Rec. 709 / sRGB luma weights of R, G, B (ITU-R BT.709-6) for the metered luminance.
LUMA_WEIGHTS = np.array([0.2126, 0.7152, 0.0722], np.float32)
# Exposure steps: the gain settles on multiples of 1/12 EV, as a camera's exposure/gain registers
# are discrete; once adjusting, it converges to within half a step of the target.
EV_STEP = 1.0 / 12.0
# The AE's stable zone (hysteresis, so the exposure does not hunt): at the nominal exposure a
# metered level within +-1/2 EV of the target keeps the gain at 1. Chosen so the bundled default
# scenes keep their pixels: they meter +0.24 (single_object), +0.22 (six_objects), +0.42
# (level_object) and -0.12 EV (cluttered) at nominal; with no stable zone (gain 0.84 on
# single_object) the rotation quick slice (SIFT, seed 0) kept its limits (45 / 47.5 deg) and
# recognition (0.604) but its paper-pose median rotation error rose 0.75 -> 0.86 deg and the IPPE
# one 0.51 -> 0.64 deg (fewer SIFT keypoints in the darker frames).
STABLE_ZONE_EV = 0.5


@dataclass(frozen=True)
class AutoExposure:
    """A camera's auto-exposure: the exposure gain (exposure time x analog gain, relative to the
    simulation's nominal exposure, 1.0) that brings the mean luma of the image to ``target``
    (0-255 levels), limited to [``min_gain``, ``max_gain``]. Use `AUTO_EXPOSURE` for a profile's,
    `settle_gain` to meter."""

    target: float = MID_GREY_LEVEL
    min_gain: float = 0.125
    max_gain: float = 8.0

    def __post_init__(self) -> None:
        if not (0.0 < self.target < 255.0 and 0.0 < self.min_gain <= 1.0 <= self.max_gain):
            raise ValueError(f"AutoExposure: need 0 < target < 255 and min_gain <= 1 <= max_gain, got {self}")


# Per sensor profile (sim.sensor.PROFILES): the real cameras auto-expose by default (the C920's UVC
# "exposure, auto" control defaults to aperture-priority auto; the Kinect v1's RGB camera runs
# auto-exposure and auto-gain unless the driver turns them off); "ideal" keeps the fixed nominal
# exposure. Range: +-3 EV around nominal (1/8x-8x), an assumption (a dim room at 8x is 1/30 s
# at a high analog gain for a webcam), not a datasheet figure.
AUTO_EXPOSURE: dict[str, AutoExposure | None] = {
    "kinect_v1": AutoExposure(),
    "c920": AutoExposure(),
    "ideal": None,
}


def metered_level(rgb: np.ndarray) -> float:
    """Mean luma (0-255) of an (H, W, 3) uint8 RGB image: average metering over the whole frame."""
    return float(np.mean(rgb.reshape(-1, 3) @ LUMA_WEIGHTS))


def settle_gain(render_at, exposure: AutoExposure, iterations: int = 4) -> float:
    """The exposure gain ``exposure`` settles on: ``render_at(gain)`` -> (H, W, 3) uint8 RGB is
    rendered at the current gain (starting at 1.0); a level within `STABLE_ZONE_EV` of the target
    keeps gain 1, else the gain is scaled by target / metered level, limited to the camera's range
    and rounded to `EV_STEP`, until it stops changing (at most ``iterations`` renders; clipped
    highlights make the level non-linear in the gain)."""
    gain = 1.0
    for i in range(iterations):
        level = max(metered_level(render_at(gain)), 0.5)
        if i == 0 and abs(math.log2(level / exposure.target)) <= STABLE_ZONE_EV:
            break
        wanted = gain * exposure.target / level
        wanted = min(max(wanted, exposure.min_gain), exposure.max_gain)
        wanted = 2.0 ** (round(math.log2(wanted) / EV_STEP) * EV_STEP)
        if wanted == gain:
            break
        gain = wanted
    return gain
