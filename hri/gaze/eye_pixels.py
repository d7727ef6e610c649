"""Pixel classes of the eye, read against the person's own eye and skin: the white of the eye, the
iris, the dark pupil and lid line, and the opening they make together.

Fixed colour thresholds fail across people and light: dark skin is as dark as a pupil, light skin
as grey as the white of the eye, a green or grey iris neither white nor strongly coloured, and a
dim or backlit eye darker than any fixed white. So each eye gets an `EyeReference`: a brightness
gain that brings the eye's brightest part (the white of the eye, `SCLERA_PERCENTILE` inside the lid
contour) to `SCLERA_TARGET`, and the skin's brightness, chroma and log-chromaticity sampled in a
ring around the lids (`eye_reference`). The classes (`opening_mask`, `iris_mask`) compare gain-
normalised brightness and chroma with thresholds, each capped by the skin's own values, and the
colour's distance from the skin's. Works on any RGB uint8 image; nothing here knows the simulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

# Brightness (max of RGB) and chroma ((max - min) / max) classes, on gain-normalised brightness.
# Set on the default mannequin in frontal light (whose white of the eye renders at about
# SCLERA_TARGET), where the gain is about 1; the skin caps below make them adapt to other people.
# Every choice below was made offline on the development population (populations/development.toml,
# gaze suite headline band, validation seeds 1 and 2: 240 cases, 1200 frames, MediaPipe faces and
# eye crops stored once and refined again per setting), scored by the shipped method's median error
# pooled and in the worst groups, calibrated / uncalibrated. The fixed classes before: seed 1
# 10.2 / 10.9 deg, seed 2 11.8 / 11.8. Smoothing the image first (sensor noise) did worse: seed 1
# 9.9 / 10.7 at a Gaussian sigma of 0.7 px, 21.2 / 21.8 at 1.2, against 6.8 / 8.4 without.
WHITE_CHROMA = 0.16  # chroma below this, with brightness above WHITE_VALUE: the white of the eye
WHITE_VALUE = 110
DARK_VALUE = 70  # brightness below this: pupil, limbus, lash line (and a dark iris)
IRIS_CHROMA, IRIS_VALUE = 0.55, 150  # strongly coloured and not bright: the iris (skin's chroma is about 0.4)
# The gain: per channel (white balance and brightness), bringing the mean of the greyest
# WHITE_PERCENTILE % of the brighter half (SCLERA_PERCENTILE) of the pixels inside the lids to
# SCLERA_TARGET. Seed 1, pooled calibrated / uncalibrated: one brightness gain from the 95th
# percentile 8.1 / 9.2 deg (dim warm light 24.8 / 27.3); per channel from the brightest 5 % (often
# lit lid skin) 16.4 / 13.1; from the greyest of the brighter half 6.8 / 8.4 (dim warm 28.6, 7.7
# after the pupil rule of `hri.gaze.iris`).
SCLERA_TARGET = 230.0
SCLERA_PERCENTILE = 50
WHITE_PERCENTILE = 20
GAIN_RANGE = (0.5, 8.0)
# Caps by the skin: dark is also below DARK_OF_SKIN x the skin's brightness (dark skin is darker
# than DARK_VALUE), white also below WHITE_OF_SKIN x the skin's chroma (light skin is as grey as
# the white of the eye). A colour this far (log-chromaticity distance) from the skin's is not skin
# whatever its brightness and chroma (a green or hazel iris).
# Seeds 1 + 2 pooled, calibrated / uncalibrated median, worst group calibrated: 7.05 / 8.55, 21.8
# at (0.5, 0.6, 0.25); DARK_OF_SKIN 0.4: 6.94 / 8.80, 18.6; 0.6: 7.13 / 8.52, 22.5; WHITE_OF_SKIN
# 0.4: 7.05 / 8.60; 0.8: 7.13 / 8.51; SKIN_DISTANCE 0.15: 8.19 / 10.01, 25.5; 0.35: 6.41 / 8.20,
# 21.6; with MAX_CORNER_SHIFT 0.4 (`hri.gaze.opening`): 0.35: 6.17 / 7.67, 20.8; 0.45: 6.83 / 8.33, 27.3.
DARK_OF_SKIN = 0.5
WHITE_OF_SKIN = 0.6
SKIN_DISTANCE = 0.35
# The skin: pixels in the ring SKIN_RING eye widths outside the lid contour, between these
# brightness percentiles (brows, lid line, glasses rims and highlights left out).
SKIN_RING = (0.12, 0.35)
SKIN_PERCENTILES = (30, 90)


@dataclass(frozen=True)
class EyeReference:
    """gain: (3,) factors on R, G, B (white balance and brightness); skin_value (gain-normalised), skin_chroma: the skin's max-of-RGB
    and chroma; skin_log_chroma: (2,) its log R/G and log B/G."""

    gain: tuple[float, float, float]
    skin_value: float
    skin_chroma: float
    skin_log_chroma: tuple[float, float]


def _log_chroma(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = np.asarray(rgb, dtype=np.float32) + 1.0
    return np.log(c[..., 0] / c[..., 1]), np.log(c[..., 2] / c[..., 1])


def value_chroma(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(H, W) brightness (max of RGB, 0-255) and chroma (0-1) of an (H, W, 3) RGB image."""
    c = rgb.astype(np.float32)
    # channel by channel: the same values as c.max(axis=-1) / c.min(axis=-1), 20 times faster
    r, g, b = c[..., 0], c[..., 1], c[..., 2]
    mx, mn = np.maximum(np.maximum(r, g), b), np.minimum(np.minimum(r, g), b)
    return mx, (mx - mn) / np.maximum(mx, 1.0)


def _polygon_masks(shape, contour_px: np.ndarray, radii: tuple[int, ...]) -> list[np.ndarray]:
    """(H, W) bool masks of the polygon `contour_px` (N, 2) grown by each of `radii` (px; 0: itself)."""
    poly = np.zeros(shape, np.uint8)
    cv2.fillPoly(poly, [np.round(contour_px).astype(np.int32)], 1)
    dist = cv2.distanceTransform(1 - poly, cv2.DIST_L2, 3)
    return [dist <= r for r in radii]


def eye_reference(rgb: np.ndarray, contour_px: np.ndarray, width_px: float) -> EyeReference:
    """The `EyeReference` of one eye: rgb (H, W, 3) uint8, its lid polygon `contour_px` (N, 2)
    pixels, `width_px` its corner-to-corner width. An eye outside the image gets gain 1 and the
    whole image's median as skin."""
    h, w = rgb.shape[:2]
    outer = int(np.ceil(SKIN_RING[1] * width_px)) + 1
    inner = max(1, int(round(SKIN_RING[0] * width_px)))
    x0, y0 = np.maximum(np.floor(contour_px.min(axis=0)).astype(int) - outer, 0)
    x1, y1 = np.minimum(np.ceil(contour_px.max(axis=0)).astype(int) + outer + 1, (w, h))
    if x1 - x0 < 3 or y1 - y0 < 3:
        return _reference(np.median(rgb.reshape(-1, 3), axis=0), np.ones(3))
    roi = rgb[y0:y1, x0:x1].astype(np.float32)
    inside, near, far = _polygon_masks(roi.shape[:2], contour_px - (x0, y0), (0, inner, outer))
    value, chroma = value_chroma(roi)
    gain = np.ones(3)
    if inside.sum() >= 5:
        bright = inside & (value >= np.percentile(value[inside], SCLERA_PERCENTILE))
        grey = bright & (chroma <= np.percentile(chroma[bright], WHITE_PERCENTILE))
        gain = np.clip(SCLERA_TARGET / np.maximum(roi[grey].mean(axis=0), 1.0), *GAIN_RANGE)
    roi = roi * gain.astype(np.float32)
    ring = roi[far & ~near]
    if len(ring) < 10:
        return _reference(np.median(roi.reshape(-1, 3), axis=0), gain)
    v = ring.mean(axis=1)
    lo, hi = np.percentile(v, SKIN_PERCENTILES)
    keep = ring[(v >= lo) & (v <= hi)]
    return _reference(np.median(keep if len(keep) else ring, axis=0), gain)


def _reference(skin_rgb: np.ndarray, gain: np.ndarray) -> EyeReference:
    """The reference of gain-applied skin colour `skin_rgb` (3,) and `gain` (3,)."""
    value, chroma = value_chroma(np.asarray(skin_rgb, np.float32)[None])
    rg, bg = _log_chroma(np.asarray(skin_rgb, np.float32))
    return EyeReference(tuple(float(g) for g in gain), float(value[0]), float(chroma[0]), (float(rg), float(bg)))


def classes(rgb: np.ndarray, ref: EyeReference) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(H, W) bool white, dark, coloured (iris-coloured or far from the skin's colour) and (H, W)
    float gain-normalised brightness of (H, W, 3) RGB against `ref`."""
    c = rgb.astype(np.float32) * np.asarray(ref.gain, np.float32)
    value, chroma = value_chroma(c)
    rg, bg = _log_chroma(c)
    far = np.hypot(rg - ref.skin_log_chroma[0], bg - ref.skin_log_chroma[1]) > SKIN_DISTANCE
    white = (chroma < min(WHITE_CHROMA, WHITE_OF_SKIN * ref.skin_chroma)) & (value > WHITE_VALUE)
    dark = value < min(DARK_VALUE, DARK_OF_SKIN * ref.skin_value)
    coloured = ((chroma > IRIS_CHROMA) & (value < IRIS_VALUE)) | (far & ~white & ~dark)
    return white, dark, coloured, value


def opening_mask(rgb: np.ndarray, ref: EyeReference) -> np.ndarray:
    """(H, W) bool: pixels of (H, W, 3) RGB uint8 that look like the eye opening (white of the
    eye, iris, or dark) against the eye's `ref`."""
    white, dark, coloured, _ = classes(rgb, ref)
    return white | dark | coloured


def iris_mask(rgb: np.ndarray, ref: EyeReference) -> tuple[np.ndarray, np.ndarray]:
    """(H, W) bool iris (coloured, or white but darker than IRIS_VALUE: a grey iris) and (H, W)
    gain-normalised brightness of (H, W, 3) RGB uint8 against `ref`."""
    white, _, coloured, value = classes(rgb, ref)
    return coloured | (white & (value < IRIS_VALUE)), value
