"""Iris centres refined on the image: the pupil inside each eye opening.

MediaPipe's iris landmarks lag behind the true iris when the eye turns (they stay near the eye's
middle). Each centre is moved to the pupil: the black blob that iris colour encloses on the left
and the right of every row it covers (`pupil_blob`; iris pixels are read against the eye's own
white and skin, `hri.gaze.eye_pixels.eye_reference`). The lash line and the limbus are as dark but
run on past the iris, so they are not enclosed. Where no such blob is found (a pupil the lid
hides, or one that merges with the lash line), the centre is the darkest pupil-sized disc
(`darkest_disc`, `disc_scale` times MediaPipe's iris radius; a pupil is about 0.3 of the iris).
A blob far from that disc (noise in a dim image, a grey iris as light as the white) is kept only
when it is darker against its surroundings than the disc (`pupil_contrast`).
Both are searched inside that eye's lid contour (16 MediaPipe landmarks), widened. Works on any
RGB image; nothing here knows about the simulation.
"""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np

from hri.errors import InputError
from hri.gaze.eye_pixels import EyeReference, eye_reference, iris_mask
from hri.landmarks.face import LEFT_IRIS_CENTER, RIGHT_IRIS_CENTER, FaceLandmarks

# Lid contours (MediaPipe face-mesh indices, in order around the opening) of the person's left and right eye.
LEFT_EYE_CONTOUR = (263, 249, 390, 373, 374, 380, 381, 382, 362, 398, 384, 385, 386, 387, 388, 466)
RIGHT_EYE_CONTOUR = (33, 7, 163, 144, 145, 153, 154, 155, 133, 173, 157, 158, 159, 160, 161, 246)
# disc radius / MediaPipe iris radius. On the gaze suite's validation seed 1, median error to the
# true pupil: 0.9 px at 0.3, 2.9 px at 0.8 (an iris-sized disc, which the lids cut).
DISC_SCALE = 0.3
NEAR_MINIMUM = 0.05  # plateau: within this fraction of (median - minimum) of the darkest disc
# The pupil blob: pixels darker than the region's darkest + this fraction of (iris - darkest)
# brightness, searched within the lid contour widened by PUPIL_REACH iris radii. On the gaze
# suite's validation seeds 1 and 2 (480 eyes each), median error to the true pupil and eyes off
# by more than 4 px: 0.98 / 0.82 px and 12.7 / 14.2 % with the darkest disc alone; with the blob,
# 0.73 / 0.68 px and 7.1 / 5.2 % at 0.3, 5.2 / 4.0 % at 0.45 and at 0.6. Gaze error, median:
# 3.3 / 4.0 deg at 0.3, 3.3 / 3.3 at 0.45, 3.4 / 3.3 at 0.6.
BLACK_FRACTION = 0.45
PUPIL_REACH = 0.5
BLOB_AGREEMENT = 0.5
RING_SCALE = (1.5, 2.5)
# Below this MediaPipe iris radius (px) the pupil (DISC_SCALE of it, under 1.5 px) is not resolved
# and lid shadow or lashes are as dark: MediaPipe's iris centre is kept. In the gaze suite's headline
# band the radius is 4.8-14 px (5th percentile 7.0, development population, seed 1); set after the
# astronaut photograph (radius 3.7 px) read 24 deg off the camera with its pupils refined, 4.6 deg
# without, so that photograph no longer checks this rule independently.
MIN_IRIS_RADIUS_PX = 5.0


def darkest_disc(gray: np.ndarray, contour_px: np.ndarray, radius_px: float) -> np.ndarray:
    """(2,) pixel centre of the darkest disc of `radius_px` whose centre lies in the polygon
    `contour_px` (N, 2) widened by the radius. gray: (H, W) uint8 or float image."""
    r = max(2, int(round(radius_px)))
    h, w = gray.shape
    x0, y0 = np.maximum(np.floor(contour_px.min(axis=0)).astype(int) - 2 * r, 0)
    x1, y1 = np.minimum(np.ceil(contour_px.max(axis=0)).astype(int) + 2 * r + 1, (w, h))
    if x1 - x0 < 3 or y1 - y0 < 3:
        raise InputError("iris refinement: the eye region lies outside the image")
    roi = gray[y0:y1, x0:x1].astype(np.float32)
    kernel = np.zeros((2 * r + 1, 2 * r + 1), np.float32)
    cv2.circle(kernel, (r, r), r, 1.0, -1)
    mean = cv2.filter2D(roi, -1, kernel / kernel.sum(), borderType=cv2.BORDER_REPLICATE)
    mask = np.zeros(roi.shape, np.uint8)
    cv2.fillPoly(mask, [np.round(contour_px - (x0, y0)).astype(np.int32)], 1)
    mask = cv2.dilate(mask, np.ones((2 * r + 1, 2 * r + 1), np.uint8))
    inside = mask > 0
    y, x = np.unravel_index(np.argmin(np.where(inside, mean, np.inf)), mean.shape)
    lowest = float(mean[y, x])
    # the disc may be smaller than the iris: every position within a small fraction of the
    # brightness range of the lowest one is on the iris; take the centroid of that plateau
    tolerance = NEAR_MINIMUM * (float(np.median(mean[inside])) - lowest)
    _, labels = cv2.connectedComponents((inside & (mean <= lowest + tolerance)).astype(np.uint8))
    ys, xs = np.nonzero(labels == labels[y, x])
    return np.array([x0 + xs.mean(), y0 + ys.mean()])


def pupil_blob(rgb: np.ndarray, contour_px: np.ndarray, near_px: np.ndarray, reach_px: float,
               ref: EyeReference) -> np.ndarray | None:
    """(2,) pixel centroid of the pupil, or None when there is none: of the black blobs enclosed on
    each of their rows, left and right, by iris pixels (`hri.gaze.eye_pixels.iris_mask` against
    the eye's `ref`), inside the polygon `contour_px` (N, 2) widened by
    `reach_px`, the one whose area (px) less half its distance (px) to `near_px` (2,) is
    largest. rgb: (H, W, 3) uint8."""
    h, w = rgb.shape[:2]
    grow = int(np.ceil(reach_px))
    x0, y0 = np.maximum(np.floor(contour_px.min(axis=0)).astype(int) - grow - 2, 0)
    x1, y1 = np.minimum(np.ceil(contour_px.max(axis=0)).astype(int) + grow + 3, (w, h))
    if x1 - x0 < 3 or y1 - y0 < 3:
        return None
    roi = rgb[y0:y1, x0:x1]
    region = np.zeros(roi.shape[:2], np.uint8)
    cv2.fillPoly(region, [np.round(contour_px - (x0, y0)).astype(np.int32)], 1)
    region = cv2.dilate(region, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * grow + 1, 2 * grow + 1))) > 0
    iris, value = iris_mask(roi, ref)
    iris &= region
    if iris.sum() < 5:
        return None
    darkest = float(np.percentile(value[region], 1))
    black = value < darkest + BLACK_FRACTION * (float(np.median(value[iris])) - darkest)
    iris &= ~black
    # the nearest pixel that is not black, left and right of every pixel in its row
    cols = np.arange(roi.shape[1])
    left = np.maximum.accumulate(np.where(black, -1, cols), axis=1)
    right = np.minimum.accumulate(np.where(black, roi.shape[1], cols)[:, ::-1], axis=1)[:, ::-1]
    rows = np.arange(roi.shape[0])[:, None]
    enclosed = (black & region & (left >= 0) & (right < roi.shape[1])
                & iris[rows, np.clip(left, 0, None)] & iris[rows, np.clip(right, None, roi.shape[1] - 1)])
    n, labels, stats, centroids = cv2.connectedComponentsWithStats(enclosed.astype(np.uint8), connectivity=8)
    if n < 2:
        return None
    near = np.asarray(near_px, dtype=np.float64) - (x0, y0)
    best = max(range(1, n), key=lambda i: stats[i, cv2.CC_STAT_AREA] - 0.5 * np.linalg.norm(centroids[i] - near))
    return centroids[best] + (x0, y0)


def pupil_contrast(gray: np.ndarray, centre_px: np.ndarray, radius_px: float) -> float:
    """How much darker the disc of `radius_px` at `centre_px` (2,) is than the ring around it
    (RING_SCALE radii): mean brightness of the ring less that of the disc. gray: (H, W)."""
    h, w = gray.shape
    outer = RING_SCALE[1] * radius_px
    if not (np.all(np.isfinite(centre_px)) and np.isfinite(outer)):
        return -np.inf
    # only the box around the outer circle (every pixel within `outer` of the centre, in the same order)
    x0, y0 = (max(0, min(n, int(np.floor(c - outer)) - 1)) for c, n in zip(centre_px, (w, h)))
    x1, y1 = (max(0, min(n, int(np.ceil(c + outer)) + 2)) for c, n in zip(centre_px, (w, h)))
    gray = gray[y0:y1, x0:x1]
    x, y = np.meshgrid(np.arange(x0, x1), np.arange(y0, y1), sparse=True)
    d = np.hypot(x - centre_px[0], y - centre_px[1])
    disc, ring = d <= radius_px, (d >= RING_SCALE[0] * radius_px) & (d <= outer)
    if not disc.any() or not ring.any():
        return -np.inf
    return float(gray[ring].mean() - gray[disc].mean())


def eye_references(face: FaceLandmarks, rgb: np.ndarray) -> tuple[EyeReference, EyeReference]:
    """The (person's left, right) eyes' `hri.gaze.eye_pixels.EyeReference` in `rgb` (H, W, 3) uint8,
    from their lid contours."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8 or rgb.size == 0:
        raise InputError(f"eye refinement needs an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
    pts = np.asarray(face.points_px, dtype=np.float64)[:, :2]
    return tuple(eye_reference(rgb, pts[list(c)], float(np.linalg.norm(pts[c[0]] - pts[c[8]])))
                 for c in (LEFT_EYE_CONTOUR, RIGHT_EYE_CONTOUR))


def iris_radii_px(face: FaceLandmarks) -> np.ndarray:
    """(2,) MediaPipe's iris radius (px) of the (person's left, right) eye: the mean distance of each
    iris's four ring landmarks from its centre landmark."""
    pts = np.asarray(face.points_px, dtype=np.float64)[:, :2]
    return np.array([np.linalg.norm(pts[c + 1 : c + 5] - pts[c], axis=1).mean() for c in (LEFT_IRIS_CENTER, RIGHT_IRIS_CENTER)])


def refine_iris(face: FaceLandmarks, rgb: np.ndarray, disc_scale: float = DISC_SCALE,
                refs: tuple[EyeReference, EyeReference] | None = None) -> FaceLandmarks:
    """A copy of `face` whose two iris centres (landmarks 468 and 473) sit on the pupil of each eye
    opening in `rgb` (H, W, 3) uint8, the image the landmarks came from: `pupil_blob`, else the
    darkest pupil-sized disc. An eye whose MediaPipe iris radius is under MIN_IRIS_RADIUS_PX keeps
    MediaPipe's centre. refs: the eyes' `eye_references` (computed here when None)."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8 or rgb.size == 0:
        raise InputError(f"refine_iris needs an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
    if tuple(face.image_size) != (rgb.shape[1], rgb.shape[0]):
        raise InputError(f"refine_iris: landmarks are of a {face.image_size} image, got {rgb.shape[1]}x{rgb.shape[0]}")
    gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    pts = np.array(face.points_px, dtype=np.float64)
    refs = eye_references(face, rgb) if refs is None else refs
    radii = iris_radii_px(face)
    for (centre, contour), ref, radius in zip(((LEFT_IRIS_CENTER, LEFT_EYE_CONTOUR), (RIGHT_IRIS_CENTER, RIGHT_EYE_CONTOUR)), refs, radii):
        if radius < MIN_IRIS_RADIUS_PX:
            continue
        lids = pts[list(contour), :2]
        disc = darkest_disc(gray, lids, disc_scale * radius)
        blob = pupil_blob(rgb, lids, disc, PUPIL_REACH * radius, ref)
        if blob is not None and np.linalg.norm(blob - disc) > BLOB_AGREEMENT * radius:
            r = disc_scale * radius
            blob = blob if pupil_contrast(gray, blob, r) >= pupil_contrast(gray, disc, r) else None
        pts[centre, :2] = disc if blob is None else blob
    return dataclasses.replace(face, points_px=pts)
