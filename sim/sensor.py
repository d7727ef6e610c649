"""RGB-D sensor profiles and their seeded noise models.

Depth noise of the ``kinect_v1`` profile follows Nguyen, Izadi & Lovell (2012), "Modeling Kinect
sensor noise for improved 3D reconstruction and tracking": axial

    sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2   [m]

and lateral sigma_L(theta) = 0.8 + 0.035 theta / (pi/2 - theta) [px], with z in metres and theta
the angle between the surface normal and the viewing ray (radians). Readings outside the working
range and at grazing incidence are missing (NaN). Optional quantisation to 1/8 px disparity steps
of a 7.5 cm baseline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.special import ndtri

from sim.camera import fovy_from_focal


@dataclass(frozen=True)
class SensorProfile:
    """Resolution, field of view and noise of an RGB-D camera. Distances in m, angles in degrees."""

    name: str
    width_px: int
    height_px: int
    fovy_deg: float
    depth_noise: bool
    min_depth_m: float
    max_depth_m: float
    max_incidence_deg: float
    disparity_quantisation: bool = False
    baseline_m: float = 0.075
    disparity_step_px: float = 0.125
    rgb_noise_sigma: float = 0.0
    has_depth: bool = True  # False: an RGB-only camera, every depth pixel NaN


PROFILES: dict[str, SensorProfile] = {
    "kinect_v1": SensorProfile(
        name="kinect_v1", width_px=640, height_px=480, fovy_deg=fovy_from_focal(525.0, 480),
        depth_noise=True, min_depth_m=0.5, max_depth_m=4.0, max_incidence_deg=80.0, rgb_noise_sigma=2.0),
    "ideal": SensorProfile(
        name="ideal", width_px=640, height_px=480, fovy_deg=fovy_from_focal(525.0, 480),
        depth_noise=False, min_depth_m=0.0, max_depth_m=math.inf, max_incidence_deg=90.0),
    # Logitech C920 Pro HD webcam at 1080p, the paper's camera for the person modules: horizontal field
    # of view 70.42 deg (Section 4.3) -> vertical 43.3 deg at 16:9. RGB only.
    "c920": SensorProfile(
        name="c920", width_px=1920, height_px=1080, fovy_deg=43.3, depth_noise=False, min_depth_m=0.0,
        max_depth_m=math.inf, max_incidence_deg=90.0, rgb_noise_sigma=2.0, has_depth=False),
}


# Standard normal quantiles at the centres of 65536 equal-probability bins: indexing this table
# with uniform 16-bit integers samples N(0, 1) (tails cut at +-4.3 sigma) 3-5x faster than
# numpy's generator, which matters at 300k-900k samples per frame.
_NORMAL_TABLE = ndtri((np.arange(65536) + 0.5) / 65536).astype(np.float32)


def standard_normal(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """float32 N(0, 1) samples of ``shape`` from ``rng`` (deterministic for its seed)."""
    n = int(np.prod(shape))
    return np.take(_NORMAL_TABLE, np.frombuffer(rng.bytes(2 * n), np.uint16)).reshape(shape)


def axial_sigma(z: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Kinect v1 axial depth sigma (m) at depth ``z`` (m) and incidence angle ``theta`` (rad)."""
    theta = np.minimum(theta, math.radians(89.0))
    return 0.0012 + 0.0019 * (z - 0.4) ** 2 + 0.0001 / np.sqrt(z) * theta**2 / (np.pi / 2 - theta) ** 2


def lateral_sigma_px(theta: np.ndarray) -> np.ndarray:
    """Kinect v1 lateral depth sigma (px) at incidence angle ``theta`` (rad)."""
    theta = np.minimum(theta, math.radians(89.0))
    return 0.8 + 0.035 * theta / (np.pi / 2 - theta)


def incidence_angle(depth: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Angle (rad, float32) between the surface normal and the viewing ray, from a noise-free
    depth image (H, W) in metres (NaN = nothing); pixels on the image border or next to a
    missing reading get pi/2.

    With rays r = (a, b, 1), a = (u - cx) / f, b = (v - cy) / f, and central differences z_u,
    z_v (per pixel), the normal of the back-projected surface is n = (-z_u, -z_v, a z_u + b z_v
    + z / f) and n . r = z / f, so cos(theta) = (z / f) / (|n| |r|) (square pixels).
    """
    h, w = depth.shape
    f = np.float32(K[0, 0])
    a = ((np.arange(1, w - 1, dtype=np.float32) - np.float32(K[0, 2])) / f)[None, :]
    b = ((np.arange(1, h - 1, dtype=np.float32) - np.float32(K[1, 2])) / np.float32(K[1, 1]))[:, None]
    z = depth.astype(np.float32, copy=False)
    zc = z[1:-1, 1:-1] / f
    zu = np.subtract(z[1:-1, 2:], z[1:-1, :-2])
    zu *= np.float32(0.5)
    zv = np.subtract(z[2:, 1:-1], z[:-2, 1:-1])
    zv *= np.float32(0.5)
    nz = a * zu
    nz += b * zv
    nz += zc
    norm2 = np.square(zu, out=zu)
    norm2 += np.square(zv, out=zv)
    norm2 += np.square(nz, out=nz)
    norm2 *= a * a + b * b + np.float32(1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        np.sqrt(norm2, out=norm2)
        cos = np.divide(zc, norm2, out=zc)
    np.clip(cos, 0.0, 1.0, out=cos)
    theta = np.full((h, w), np.pi / 2, np.float32)
    theta[1:-1, 1:-1] = np.nan_to_num(np.arccos(cos, out=cos), nan=np.pi / 2)
    return theta


def lateral_jitter(depth: np.ndarray, theta: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Lateral noise: a pixel near a depth discontinuity reads the depth (and incidence angle) of
    the pixel displaced by rint(N(0, sigma_L^2)) px in u and v when that pixel lies across the
    discontinuity, so edges jitter while smooth surfaces stay on themselves (their scatter is
    the axial term). Pixels more than 4 px from any discontinuity are left alone."""
    import cv2

    h, w = depth.shape
    jump_threshold = 0.01 + 0.02 * np.nan_to_num(depth, nan=0.0)
    finite = np.isfinite(depth)
    jump = np.zeros((h, w), np.uint8)
    with np.errstate(invalid="ignore"):
        ju = (np.abs(depth[:, 1:] - depth[:, :-1]) > jump_threshold[:, 1:]) | (finite[:, 1:] != finite[:, :-1])
        jv = (np.abs(depth[1:] - depth[:-1]) > jump_threshold[1:]) | (finite[1:] != finite[:-1])
    jump[:, 1:] |= ju
    jump[:, :-1] |= ju
    jump[1:] |= jv
    jump[:-1] |= jv
    near = cv2.dilate(jump, np.ones((9, 9), np.uint8)).astype(bool)
    vs, us = np.nonzero(near)
    sigma = lateral_sigma_px(theta[vs, us])
    du = np.rint(sigma * standard_normal(rng, (len(us),))).astype(np.int32)
    dv = np.rint(sigma * standard_normal(rng, (len(us),))).astype(np.int32)
    su, sv = np.clip(us + du, 0, w - 1), np.clip(vs + dv, 0, h - 1)
    own, source = depth[vs, us], depth[sv, su]
    gu = (depth[vs, np.clip(us + 1, 0, w - 1)] - depth[vs, np.clip(us - 1, 0, w - 1)]) * 0.5
    gv = (depth[np.clip(vs + 1, 0, h - 1), us] - depth[np.clip(vs - 1, 0, h - 1), us]) * 0.5
    with np.errstate(invalid="ignore"):
        same_surface = (np.abs(source - (own + gu * du + gv * dv)) <= 0.01 + 0.02 * own) | ((du == 0) & (dv == 0))
    take = ~same_surface
    depth, theta = depth.copy(), theta.copy()
    depth[vs[take], us[take]] = source[take]
    theta[vs[take], us[take]] = theta[sv[take], su[take]]
    return depth, theta


def apply_depth_noise(depth: np.ndarray, K: np.ndarray, profile: SensorProfile, rng: np.random.Generator) -> np.ndarray:
    """Noisy depth (H, W) float32 m, NaN = no reading, from a noise-free depth image.

    With ``profile.depth_noise``: lateral jitter of depth edges (`lateral_jitter`), then axial
    N(0, sigma_z^2) per pixel; then the optional disparity quantisation, the working range and
    the grazing-incidence limit.
    """
    grazing_limit = profile.max_incidence_deg < 90.0
    if not (profile.depth_noise or grazing_limit or profile.disparity_quantisation) and math.isinf(profile.max_depth_m):
        return np.where(depth >= profile.min_depth_m, depth, np.float32(np.nan)).astype(np.float32)
    theta = incidence_angle(depth, K)
    h, w = depth.shape
    if profile.depth_noise:
        depth, theta = lateral_jitter(depth, theta, rng)
        depth = depth + axial_sigma(depth, theta).astype(np.float32) * standard_normal(rng, (h, w))
    if profile.disparity_quantisation:
        fb = K[0, 0] * profile.baseline_m
        with np.errstate(divide="ignore", invalid="ignore"):
            disparity = np.round(fb / depth / profile.disparity_step_px) * profile.disparity_step_px
            depth = (fb / disparity).astype(np.float32)
    valid = (depth >= profile.min_depth_m) & (depth <= profile.max_depth_m)
    if grazing_limit:
        valid &= theta <= math.radians(profile.max_incidence_deg)
    return np.where(valid, depth, np.float32(np.nan)).astype(np.float32)


def apply_rgb_noise(rgb: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """RGB (H, W, 3) uint8 plus rint(N(0, sigma^2)) intensity noise, clipped to 0-255."""
    if sigma <= 0:
        return rgb
    steps = np.rint(sigma * _NORMAL_TABLE).astype(np.int16)
    noisy = rgb.astype(np.int16)
    noisy += np.take(steps, np.frombuffer(rng.bytes(2 * rgb.size), np.uint16)).reshape(rgb.shape)
    return np.clip(noisy, 0, 255).astype(np.uint8)


def resolve_profile(name: str, **overrides) -> SensorProfile:
    """The profile ``name`` with the non-None ``overrides`` (SensorProfile field names) applied."""
    return replace(PROFILES[name], **{k: v for k, v in overrides.items() if v is not None})
