"""RGB-D sensor profiles and their seeded noise models.

Depth noise of the ``kinect_v1`` profile follows Nguyen, Izadi & Lovell (2012), "Modeling Kinect
sensor noise for improved 3D reconstruction and tracking": axial

    sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2   [m]

and lateral sigma_L(theta) = 0.8 + 0.035 theta / (pi/2 - theta) [px], with z in metres and theta
the angle between the surface normal and the viewing ray (radians). Readings outside the working
range and at grazing incidence are missing (NaN). Optional quantisation to 1/8 px disparity steps
of a 7.5 cm baseline.

Cost (issue 19): uniform draws replayed from ``random_raw`` (`uniform_uint16`, the numbers of
``Generator.bytes``), the angle terms looked up by cos(theta) (`incidence_index`), the rest
gathered at depth edges only, element-wise work through OpenCV in bands of rows that stay in
the cache (`in_bands`); the RGB noise from one byte a sample through a 256-entry table
(`rgb_noise`). The byte table changed every frame's RGB noise (not its distribution). Rounding
changed a noisy depth by a float32 step or two at a few pixels in 1000, twice: the fused
incidence arithmetic (~0.02 %), then the axial sigma by fused multiply-adds and |n| without
``cv2.magnitude`` (0.24 % of the pixels of 18 frames: the two bundled scenes and the plane at
six poses; no reading gained or lost, the same pixels jitter; `incidence_index` one step off at
0.17 %). ``python -m sim.benchmark`` prints the noise's ms per frame.
`rgb_noise` and `add_rgb_noise` split `apply_rgb_noise` so that `sim.world.World.render` draws
the RGB noise while the GL driver still rasterises the image.
"""

from __future__ import annotations

import functools
import math
import sys
from dataclasses import dataclass, replace

import numpy as np
from scipy.special import ndtri

from sim.camera import fovy_from_focal
from sim.errors import SceneError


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


def uniform_uint16(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` uniform uint16 from ``rng``: exactly ``np.frombuffer(rng.bytes(2 * n), np.uint16)``
    (the same numbers, the generator left in the same state) at ~8x its speed.

    ``Generator.bytes`` draws ceil(2n / 4) 32-bit words with the bit generator's ``next_uint32``,
    which splits each 64-bit output into its low then high half and keeps an unused high half
    for the next draw (``has_uint32``); this replays that from ``random_raw``.
    """
    if sys.byteorder != "little" or n == 0:
        return np.frombuffer(rng.bytes(2 * n), np.uint16)
    bits = rng.bit_generator
    state = bits.state
    words = (2 * n + 3) // 4
    head = [np.array([state["uinteger"]], np.uint32)] if state["has_uint32"] else []
    need = words - len(head)
    raw = bits.random_raw((need + 1) // 2).view(np.uint32)  # low, high halves in order
    if len(raw) or head:
        # next_uint32 keeps the last high half (``uinteger``), still unused when ``need`` is odd.
        state = bits.state
        state["has_uint32"] = int(need % 2)
        if len(raw):
            state["uinteger"] = int(raw[-1])
        bits.state = state
    if need % 2:
        raw = raw[:-1]
    return (np.concatenate(head + [raw]) if head else raw).view(np.uint16)[:n]


def axial_angle_term(theta: np.ndarray) -> np.ndarray:
    """theta^2 / (pi/2 - theta)^2 of the axial sigma, theta (rad) capped at 89 deg."""
    theta = np.minimum(theta, math.radians(89.0))
    return theta**2 / (np.pi / 2 - theta) ** 2


def axial_sigma(z: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Kinect v1 axial depth sigma (m) at depth ``z`` (m) and incidence angle ``theta`` (rad)."""
    return 0.0012 + 0.0019 * (z - 0.4) ** 2 + 0.0001 / np.sqrt(z) * axial_angle_term(theta)


def lateral_sigma_px(theta: np.ndarray) -> np.ndarray:
    """Kinect v1 lateral depth sigma (px) at incidence angle ``theta`` (rad)."""
    theta = np.minimum(theta, math.radians(89.0))
    return 0.8 + 0.035 * theta / (np.pi / 2 - theta)


@functools.lru_cache(maxsize=8)
def _ray_grids(h: int, w: int, fx: float, fy: float, cx: float, cy: float):
    """Per camera, over the interior pixels (h-2, w-2), float32: a = (u - cx) / fx, b = (v - cy) / fy
    and 2 COS_STEPS / (fx |r|) of their rays r = (a, b, 1), full size (OpenCV's element-wise ops do
    not broadcast)."""
    a = ((np.arange(1, w - 1, dtype=np.float64) - cx) / fx)[None, :]
    b = ((np.arange(1, h - 1, dtype=np.float64) - cy) / fy)[:, None]
    scale = 2.0 * COS_STEPS / fx / np.sqrt(a * a + b * b + 1.0)
    grids = [np.ascontiguousarray(np.broadcast_to(g, scale.shape), np.float32) for g in (a, b, scale)]
    for g in grids:
        g.flags.writeable = False
    return tuple(grids)


# The noise model's functions of the incidence angle are tabulated over cos(theta) at 65536
# equal steps: a pixel carries the index rint(65535 cos theta) (`incidence_index`) and looks up
# sigma_z's angle term and sigma_L, instead of an arccos and divisions per pixel. The step,
# 1.5e-5 in cos, changes sigma by < 0.01 % below 80 deg.
COS_STEPS = 65535
_THETA = np.arccos(np.linspace(0.0, 1.0, COS_STEPS + 1))
_AXIAL_ANGLE_TERM = (0.0001 * axial_angle_term(_THETA)).astype(np.float32)  # with its factor 0.0001 m
_LATERAL_SIGMA = lateral_sigma_px(_THETA).astype(np.float32)

# Implementation notes (issue 19): element-wise work goes through OpenCV (about half numpy's time
# on 640x480 float32, numpy being slowest on the strided interior views), fused where OpenCV has
# the operation (scaleAdd, accumulateProduct, a division straight into uint16 with rounding and
# saturation). Only operations whose rounding does not depend on where an element falls in memory:
# scaleAdd and accumulateProduct round once (a fused multiply-add) everywhere; magnitude rounds
# differently at some elements with the array's alignment (1 in 10^6 pixels of `incidence_index`
# then changed by one step from one process to the next: the heap's state chose the index),
# addWeighted in its tail, and compare's CMP_NE is false at NaN in its vector loop, true in its
# tail (tests/sim/test_sensor.py checks the ones used). So a seed gives the same frame in every
# process, bands change no bit, and the sparse and the dense path of `axial_noise` agree.
# Table look-ups use np.take(mode="wrap"): every index is in range by construction, so it is the
# plain gather, and numpy's wrap loop is its fastest (0.8x "clip", 0.6x the default "raise" for
# 640x480 uint16 indices into 65536 entries, CPU medians of 150 on a loaded machine). The lateral
# jitter's discontinuity test keeps its float32 numpy operations (OpenCV multiplies by a scalar
# through float64): the pixels it selects set how many samples are drawn before the axial noise's.


# Element-wise work on 640x480 float32 images runs in bands of rows whose temporaries stay in the
# core's cache and are recycled by the allocator. Alone, on a heap that does not page-fault
# (mallopt): `axial_noise` 1.46 ms a frame in one pass, 1.25 in 2 bands, 1.23 in 4, 1.23 in 8,
# 1.34 in 16 (CPU, medians of 200, single_object, a loaded machine); on a fresh heap one pass
# page-faults its 1.2 MB temporaries in every call (4.3 ms, 750 faults; none from 4 bands on).
# In a process that renders (as `sim.benchmark`'s), whose heap stays mapped, `apply_depth_noise`
# costs the same either way (5.99 against 6.08 ms, 5.89 against 5.79, medians of 60, load 15).
# Every operation used rounds an element the same wherever it falls (above): bands change no bit.
_BAND_ELEMENTS = 40_000  # ~60 rows of 640: 8 bands of 640x480 (the figures above)
# Tried and dropped (issue 19, item 4, 2026-12-18): the bands of the incidence index, the axial
# noise and the RGB noise's look-up and addition shared between OpenCV's 2 threads (the draws kept
# in the caller: every bit the serial one's). sim.benchmark --against the serial code, load 10-13
# on the 2 cores: single_object noise 1.07 / 1.07 / 1.24x the wall time and 1.25 / 1.13 / 1.19x the
# process's CPU (--frames 30, 30, 60), six_objects 1.13 / 0.97 / 1.70x wall and 1.30 / 1.14 /
# 1.40x CPU: the second thread's share and the hand-overs cost more than it saves on a busy
# machine (the calling thread's own CPU fell from 6.4-7.7 to 4.2-7.0 ms; an idle machine not measured).


def in_bands(fn, *arrays: np.ndarray) -> None:
    """``fn(*arrays)`` for an ``fn`` that works element by element in place: ``fn`` on successive
    bands along axis 0 of all the arrays (the same rows of each) of about `_BAND_ELEMENTS` elements."""
    rows = len(arrays[0])
    step = max(1, _BAND_ELEMENTS * rows // max(arrays[0].size, 1))
    for start in range(0, rows, step):
        fn(*(a[start:start + step] for a in arrays))


def neighbour_differences(depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """z(u+1) - z(u-1) and z(v+1) - z(v-1) per pixel of a depth image (H, W), float32 (H, W): twice
    the central-difference slopes; on the image border the pixel itself stands for its missing
    neighbour (one-sided differences). NaN next to a missing reading."""
    import cv2

    z = depth.astype(np.float32, copy=False)
    du, dv = np.empty_like(z), np.empty_like(z)
    cv2.subtract(z[:, 2:], z[:, :-2], dst=du[:, 1:-1])
    du[:, 0], du[:, -1] = z[:, 1] - z[:, 0], z[:, -1] - z[:, -2]
    cv2.subtract(z[2:], z[:-2], dst=dv[1:-1])
    dv[0], dv[-1] = z[1] - z[0], z[-1] - z[-2]
    return du, dv


def incidence_index(depth: np.ndarray, K: np.ndarray, differences: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """rint(65535 cos theta) (uint16, (H, W)) of the angle theta between the surface normal and the
    viewing ray, from a noise-free depth image (H, W) in metres (NaN = nothing); pixels on the
    image border or next to a missing reading get 0 (theta = 90 deg). ``differences``: the
    image's `neighbour_differences`, if the caller has them.

    With rays r = (a, b, 1), a = (u - cx) / f, b = (v - cy) / f, and central differences z_u,
    z_v (per pixel), the normal of the back-projected surface is n = (-z_u, -z_v, a z_u + b z_v
    + z / f) and n . r = z / f, so cos(theta) = (z / f) / (|n| |r|) (square pixels); computed
    with 2 z_u, 2 z_v and 2 z / f (the factor cancels).
    """
    h, w = depth.shape
    z = depth.astype(np.float32, copy=False)
    zu, zv = (d[1:-1, 1:-1] for d in (differences or neighbour_differences(z)))
    out = np.zeros((h, w), np.uint16)
    grids = _ray_grids(h, w, float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2]))
    in_bands(functools.partial(_cos_index_rows, 2.0 / K[0, 0]), out[1:-1, 1:-1], z[1:-1, 1:-1], zu, zv, *grids)
    return out


def _cos_index_rows(two_over_f: float, out, z, zu, zv, a, b, scale) -> None:
    """`incidence_index` into ``out`` (uint16) of the interior pixels with depth ``z``, doubled
    slopes ``zu``, ``zv`` and the `_ray_grids` ``a``, ``b``, ``scale`` (the same rows of each)."""
    import cv2

    nz = cv2.multiply(a, zu)
    cv2.accumulateProduct(b, zv, nz)
    cv2.scaleAdd(z, two_over_f, nz, dst=nz)
    norm = cv2.multiply(zu, zu)  # |n|^2 by fused multiply-adds, then |n|
    cv2.accumulateProduct(zv, zv, norm)
    cv2.accumulateProduct(nz, nz, norm)
    cv2.sqrt(norm, dst=norm)
    # rint(COS_STEPS cos theta), saturated to 0..COS_STEPS; NaN (no reading) -> 0
    cv2.divide(cv2.multiply(z, scale), norm, dst=out, dtype=cv2.CV_16U)


_NEAR_KERNEL = np.ones((9, 9), np.uint8)  # pixels up to 4 px from a discontinuity jitter


def lateral_jitter(depth: np.ndarray, cos_index: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Lateral noise: a pixel near a depth discontinuity reads the depth (and incidence,
    ``cos_index`` of `incidence_index`) of the pixel displaced by rint(N(0, sigma_L^2)) px in u
    and v when that pixel lies across the discontinuity, so edges jitter while smooth surfaces
    stay on themselves (their scatter is the axial term). Pixels more than 4 px from any
    discontinuity are left alone. A discontinuity: |z - z'| > 0.01 + 0.02 z' m between
    neighbours, or a reading next to none. Returns new arrays; the inputs are not changed."""
    depth, cos_index = depth.copy(), cos_index.copy()
    jitter_in_place(depth, cos_index, rng)
    return depth, cos_index


def jitter_in_place(depth: np.ndarray, cos_index: np.ndarray, rng: np.random.Generator,
                    differences: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """`lateral_jitter` writing into ``depth`` (H, W) float32 and ``cos_index`` (H, W) uint16;
    ``differences``: the `neighbour_differences` of ``depth`` as it comes in, if the caller has them."""
    at = near_discontinuities(depth)  # row-major, the order the draws below pair with
    if len(at) == 0:
        return
    h, w = depth.shape
    n, half = len(at), len(at) + len(at) % 2
    flat_depth, flat_cos = depth.reshape(-1), cos_index.reshape(-1)
    sigma = _LATERAL_SIGMA.take(flat_cos.take(at, mode="wrap"), mode="wrap")
    # (du, dv): N(0, 1) through `_NORMAL_TABLE` of two draws of n uniform uint16 each, made as one
    # (a draw of odd n leaves the second half of its last 32-bit word unused), times sigma_L
    normal = _NORMAL_TABLE.take(uniform_uint16(rng, 2 * half), mode="wrap").reshape(2, half)[:, :n]
    step = np.rint(normal * sigma).astype(np.int64)
    du, dv = step
    source_uv = np.empty((2, n), np.int64)  # (v, u) of the pixel, then of its source
    np.divmod(at, w, out=(source_uv[0], source_uv[1]))
    source_uv += step[::-1]
    np.clip(source_uv, 0, [[h - 1], [w - 1]], out=source_uv)
    source_at = source_uv[0] * w + source_uv[1]
    own, source = flat_depth.take(at, mode="wrap"), flat_depth.take(source_at, mode="wrap")
    # 2 dz/du, 2 dz/dv: central differences, one-sided at the image border
    diff_u, diff_v = (d.reshape(-1).take(at, mode="wrap") for d in (differences or neighbour_differences(depth)))
    expected = own + (diff_u * 0.5) * du + (diff_v * 0.5) * dv  # float64 (float32 times int64)
    with np.errstate(invalid="ignore"):
        take = ~(np.abs(source - expected) <= 0.01 + 0.02 * own)  # NaN: across
    take &= np.logical_or(du, dv)  # a pixel displaced by (0, 0) stays
    moved, moved_from = at[take], source_at[take]
    moved_cos = flat_cos.take(moved_from, mode="wrap")  # every read before the first write
    flat_depth[moved] = source[take]
    flat_cos[moved] = moved_cos


def near_discontinuities(depth: np.ndarray) -> np.ndarray:
    """Flat indices (row-major, int64) of the pixels of a depth image (H, W) float32 up to 4 px
    (Chebyshev) from a depth discontinuity of `lateral_jitter`: the pixels that jitter."""
    import cv2

    h, w = depth.shape
    threshold = depth * np.float32(0.02)
    threshold += np.float32(0.01)
    ju = cv2.compare(cv2.absdiff(depth[:, 1:], depth[:, :-1]), threshold[:, 1:], cv2.CMP_GT)  # NaN: no
    jv = cv2.compare(cv2.absdiff(depth[1:], depth[:-1]), threshold[1:], cv2.CMP_GT)
    # a jump between a reading and none, none between two missing ones (CMP_EQ: CMP_NE is false at
    # NaN in OpenCV's vector loop and true in its scalar tail)
    reading = cv2.compare(depth, depth, cv2.CMP_EQ)  # 255 but at NaN
    if cv2.countNonZero(reading) < depth.size:
        cv2.bitwise_or(ju, cv2.bitwise_xor(reading[:, 1:], reading[:, :-1]), dst=ju)
        cv2.bitwise_or(jv, cv2.bitwise_xor(reading[1:], reading[:-1]), dst=jv)
    jump = np.zeros((h, w), np.uint8)
    for both, pairs in ((jump[:, 1:], ju), (jump[:, :-1], ju), (jump[1:], jv), (jump[:-1], jv)):
        cv2.bitwise_or(both, pairs, dst=both)  # both pixels of a pair
    near = cv2.min(cv2.dilate(jump, _NEAR_KERNEL), 1)  # 0/1, so that numpy reads it as bool
    return np.flatnonzero(near.view(bool))


@functools.lru_cache(maxsize=8)
def _axial_angle_table(min_cos_index: int) -> np.ndarray:
    """`_AXIAL_ANGLE_TERM`, NaN below ``min_cos_index``: there sigma_z, so the reading, is NaN."""
    if min_cos_index <= 0:
        return _AXIAL_ANGLE_TERM
    table = _AXIAL_ANGLE_TERM.copy()
    table[:min_cos_index] = np.nan
    table.flags.writeable = False
    return table


def axial_noise(depth: np.ndarray, cos_index: np.ndarray, rng: np.random.Generator, min_cos_index: int = 0) -> np.ndarray:
    """``depth`` plus N(0, sigma_z^2) per pixel (`axial_sigma` at the incidence ``cos_index`` of
    `incidence_index`), in place; float32. One N(0, 1) sample is drawn for every pixel (the random
    stream does not depend on the scene) but only pixels with a reading are computed. Pixels whose
    ``cos_index`` is below ``min_cos_index`` (a grazing-incidence limit) lose their reading (NaN).
    Computed in bands of rows (`in_bands`)."""
    normal = uniform_uint16(rng, depth.size)
    finite = np.isfinite(depth)
    sparse = np.count_nonzero(finite) < 0.75 * depth.size  # else one pass over all pixels is cheaper
    table = _axial_angle_table(min_cos_index)
    if not sparse:
        in_bands(functools.partial(_add_axial_noise, table), depth, cos_index, normal.reshape(depth.shape))
        return depth
    valid = np.flatnonzero(finite)
    if len(valid) == 0:
        return depth
    z = depth.reshape(-1)[valid]
    in_bands(functools.partial(_add_axial_noise, table), z, cos_index.reshape(-1)[valid], normal[valid])
    depth.reshape(-1)[valid] = z
    return depth


def _add_axial_noise(table: np.ndarray, z: np.ndarray, cos_index: np.ndarray, normal: np.ndarray) -> None:
    """``z`` (float32, 1-D or 2-D) plus sigma_z times N(0, 1) of the uniform uint16 ``normal``
    (`_NORMAL_TABLE`), in place; the angle term looked up in ``table`` (`_axial_angle_table`)."""
    import cv2

    # sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2 (module
    # docstring), the angle term with its factor 0.0001 from the table; OpenCV gives a 1-D array
    # back as a column
    sigma = cv2.divide(table.take(cos_index, mode="wrap"), cv2.sqrt(z))
    sigma += np.float32(0.0012)
    quad = cv2.subtract(z, 0.4)
    cv2.multiply(quad, quad, dst=quad)
    cv2.scaleAdd(quad, 0.0019, sigma, dst=sigma)
    cv2.accumulateProduct(sigma, _NORMAL_TABLE.take(normal, mode="wrap"), z)  # z += sigma N


def apply_depth_noise(depth: np.ndarray, K: np.ndarray, profile: SensorProfile, rng: np.random.Generator) -> np.ndarray:
    """Noisy depth (H, W) float32 m, NaN = no reading, from a noise-free depth image.

    With ``profile.depth_noise``: lateral jitter of depth edges (`lateral_jitter`), then axial
    N(0, sigma_z^2) per pixel (`axial_noise`); then the optional disparity quantisation, the
    working range and the grazing-incidence limit.
    """
    grazing_limit = profile.max_incidence_deg < 90.0
    if not (profile.depth_noise or grazing_limit or profile.disparity_quantisation) and math.isinf(profile.max_depth_m):
        return np.where(depth >= profile.min_depth_m, depth, np.float32(np.nan)).astype(np.float32)
    import cv2

    if depth.ndim != 2 or min(depth.shape) < 3:
        raise SceneError(f"apply_depth_noise: a depth image (H, W) of at least 3 x 3 pixels, got shape {depth.shape}")
    depth = depth.astype(np.float32)  # the output; the caller's image is not changed
    differences = neighbour_differences(depth)
    cos_index = incidence_index(depth, K, differences)
    cos_limit = round(COS_STEPS * math.cos(math.radians(profile.max_incidence_deg))) if grazing_limit else 0
    if profile.depth_noise:
        jitter_in_place(depth, cos_index, rng, differences)
        axial_noise(depth, cos_index, rng, cos_limit)  # NaN beyond the grazing limit
    if profile.disparity_quantisation:
        fb = K[0, 0] * profile.baseline_m
        with np.errstate(divide="ignore", invalid="ignore"):
            disparity = np.round(fb / depth / profile.disparity_step_px) * profile.disparity_step_px
            depth = (fb / disparity).astype(np.float32)
    # a reading unless min <= depth <= max (in float32, as numpy compares float32 with a Python
    # float; NaN fails): NaN copied in from a NaN image
    lost = cv2.bitwise_not(cv2.inRange(depth, profile.min_depth_m, profile.max_depth_m))
    if grazing_limit and not profile.depth_noise:
        cv2.bitwise_or(lost, cv2.compare(cos_index, cos_limit, cv2.CMP_LT), dst=lost)
    return cv2.copyTo(_nan_image(depth.shape), lost, depth)


@functools.lru_cache(maxsize=4)
def _nan_image(shape: tuple[int, int]) -> np.ndarray:
    """A read-only float32 image of NaN."""
    image = np.full(shape, np.nan, np.float32)
    image.flags.writeable = False
    return image


# RGB noise: one uniform byte per sample indexes a table of rint(sigma z_i), z_i the standard
# normal quantiles at the centres of 256 equal-probability bins (the 65536 of `_NORMAL_TABLE`
# before, 2 bytes a sample and a numpy gather, ~2.5x the cost). Its distribution is rint(N(0,
# sigma^2)) to within 1/512 in the CDF at every intensity step for any sigma, its sd within 1 %
# from sigma 0.5 on (2.016 against 2.021 at sigma 2, tests/sim/test_sensor.py); the tails are cut at
# +-2.89 sigma (0.4 % of the samples lie beyond: at sigma 2, |noise| <= 6).
_BYTE_QUANTILES = ndtri((np.arange(256) + 0.5) / 256)


@functools.lru_cache(maxsize=64)
def _rgb_steps(sigma: float) -> np.ndarray:
    """rint(sigma z_i) over the 256 bins of `_BYTE_QUANTILES`, int8 while it fits (sigma < 44)."""
    steps = np.rint(sigma * _BYTE_QUANTILES)
    steps = steps.astype(np.int8 if np.abs(steps).max() <= 127 else np.int16)
    steps.flags.writeable = False
    return steps


def uniform_uint8(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` uniform uint8 from ``rng``: the bytes of ceil(n / 8) raw 64-bit outputs of its bit generator."""
    return rng.bit_generator.random_raw((n + 7) // 8).view(np.uint8)[:n]


def apply_rgb_noise(rgb: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """RGB (H, W, 3) uint8 plus rint(N(0, sigma^2)) intensity noise, clipped to 0-255 (``rgb``
    itself when ``sigma`` <= 0): `add_rgb_noise` of `rgb_noise`, which a caller can also use
    apart, to draw the noise before the image exists."""
    noise = rgb_noise(rgb.shape, sigma, rng)
    return rgb if noise is None else add_rgb_noise(rgb, noise)


def rgb_noise(shape: tuple[int, ...], sigma: float, rng: np.random.Generator) -> np.ndarray | None:
    """rint(N(0, sigma^2)) per element of ``shape`` (e.g. (H, W, 3)), int8 (int16 from sigma 44
    on), one byte drawn from ``rng`` per element (`_rgb_steps`); None when ``sigma`` <= 0 (no
    noise, nothing drawn)."""
    if sigma <= 0:
        return None
    import cv2

    steps = _rgb_steps(float(sigma))
    n = math.prod(shape)
    if n == 0:
        return np.zeros(shape, steps.dtype)
    draws = uniform_uint8(rng, n).reshape(shape[0], -1)  # 2-D for OpenCV
    return cv2.LUT(draws, steps).reshape(shape)


def add_rgb_noise(rgb: np.ndarray, noise: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """``rgb`` (H, W, 3) uint8 plus ``noise`` of `rgb_noise` (the same shape), saturating at 0 and
    255, into ``out`` (uint8, the same shape; may be ``rgb`` itself) or a new image."""
    import cv2

    if noise.shape != rgb.shape:
        raise SceneError(f"add_rgb_noise: noise of shape {noise.shape} for an image of shape {rgb.shape}")
    if noise.dtype != np.int8 or rgb.dtype != np.uint8 or not (out is None or out.flags.c_contiguous):
        return cv2.add(rgb, noise, dst=out, dtype=cv2.CV_8U)
    # x XOR 128 read as int8 is x - 128: one saturating int8 add gives clip(rgb + noise, 0, 255) - 128,
    # bit for bit the mixed-type cv2.add at ~0.4x its time (OpenCV widens mixed types per element).
    # Single-channel 2-D views, so that the scalar 128 applies to every element.
    rows = rgb.shape[0]
    shifted = cv2.bitwise_xor(rgb.reshape(rows, -1), 128, dst=None if out is None else out.reshape(rows, -1))
    signed = shifted.view(np.int8)
    cv2.add(signed, noise.reshape(rows, -1), dst=signed)
    cv2.bitwise_xor(shifted, 128, dst=shifted)
    return shifted.reshape(rgb.shape) if out is None else out


def resolve_profile(name: str, **overrides) -> SensorProfile:
    """The profile ``name`` with the non-None ``overrides`` (SensorProfile field names) applied."""
    return replace(PROFILES[name], **{k: v for k, v in overrides.items() if v is not None})
