"""Iris centres refined on the image: the darkest pupil-sized disc inside each eye opening.

MediaPipe's iris landmarks lag behind the true iris when the eye turns (they stay near the eye's
middle). The pupil is the darkest disc of its size between the lids, so each centre is moved to the
minimum of the image's mean brightness over a disc of `disc_scale` times MediaPipe's iris radius
(a pupil is about 0.3 of the iris), searched inside that eye's lid contour (16 MediaPipe landmarks)
widened by the disc radius; the centre is the centroid of the plateau of near-minimal
positions. Works on any RGB image; nothing here knows about the simulation.
"""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np

from hri.errors import InputError
from hri.landmarks.face import LEFT_IRIS_CENTER, RIGHT_IRIS_CENTER, FaceLandmarks

# Lid contours (MediaPipe face-mesh indices, in order around the opening) of the person's left and right eye.
LEFT_EYE_CONTOUR = (263, 249, 390, 373, 374, 380, 381, 382, 362, 398, 384, 385, 386, 387, 388, 466)
RIGHT_EYE_CONTOUR = (33, 7, 163, 144, 145, 153, 154, 155, 133, 173, 157, 158, 159, 160, 161, 246)
# disc radius / MediaPipe iris radius. On the gaze suite's validation seed 1, median error to the
# true pupil: 0.9 px at 0.3, 2.9 px at 0.8 (an iris-sized disc, which the lids cut).
DISC_SCALE = 0.3
NEAR_MINIMUM = 0.05  # plateau: within this fraction of (median - minimum) of the darkest disc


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


def refine_iris(face: FaceLandmarks, rgb: np.ndarray, disc_scale: float = DISC_SCALE) -> FaceLandmarks:
    """A copy of `face` whose two iris centres (landmarks 468 and 473) sit on the darkest iris-sized
    disc of each eye opening in `rgb` (H, W, 3) uint8, the image the landmarks came from."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8 or rgb.size == 0:
        raise InputError(f"refine_iris needs an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
    if tuple(face.image_size) != (rgb.shape[1], rgb.shape[0]):
        raise InputError(f"refine_iris: landmarks are of a {face.image_size} image, got {rgb.shape[1]}x{rgb.shape[0]}")
    gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    pts = np.array(face.points_px, dtype=np.float64)
    for centre, contour in ((LEFT_IRIS_CENTER, LEFT_EYE_CONTOUR), (RIGHT_IRIS_CENTER, RIGHT_EYE_CONTOUR)):
        radius = np.linalg.norm(pts[centre + 1 : centre + 5, :2] - pts[centre, :2], axis=1).mean()
        pts[centre, :2] = darkest_disc(gray, pts[list(contour), :2], disc_scale * radius)
    return dataclasses.replace(face, points_px=pts)
