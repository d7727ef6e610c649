"""Eye corners refined on the image: the ends of the eye opening (white of the eye and iris).

MediaPipe's eye corners drift on turned eyes and on faces unlike its training data, and the
"corners" gaze method reads the iris against them. The opening between the lids is what is
not skin: the white of the eye (bright, nearly grey), the iris (coloured) and the pupil and lash
line (dark), each read against that eye's own white and skin (`hri.gaze.eye_pixels`), so dark
and light skin, dim, coloured and back light are classed alike. From each refined iris centre the
opening is followed outward to both ends along the eye's axis (MediaPipe's corner-to-corner
direction); its ends are the corners. Works on any RGB image.
"""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np

from hri.errors import InputError
from hri.gaze.corners import EYES
from hri.gaze.eye_pixels import EyeReference, opening_mask
from hri.gaze.iris import eye_references, refine_iris
from hri.landmarks.face import FaceLandmarks

MAX_RUN = 0.6  # an opening run across the axis wider than this many eye widths is not the eye
# A corner found further than this many eye widths from MediaPipe's is not believed (MediaPipe's is
# kept): on skin as light as the white of the eye, in backlight or with a grey iris the opening's
# colours leak onto the lids and the walk ends far off. Chosen on the development population
# (populations/development.toml, near band, 40 cases each of validation seeds 1 and 2, shipped
# method calibrated), median / 90th percentile error, seed 1 and seed 2: 9.5 / 33.4 and 9.0 / 34.9
# deg without the limit; 8.4 / 25.2 and 7.7 / 29.9 at 0.3 and at 0.4; seed 1 at 0.2: 8.6 / 24.2;
# seed 2 at 0.15: 11.6 / 28.2, at 0.5: 9.0 / 30.0. Re-chosen with the skin-relative classes
# (`hri.gaze.eye_pixels`; seeds 1 + 2, 240 headline cases, calibrated / uncalibrated median): 0.2
# 9.17 / 9.76 deg, 0.3 7.05 / 8.55, 0.4 6.89 / 8.34.
MAX_CORNER_SHIFT = 0.4
# The refined corners of an eye are kept only when their distance is within this range of
# MediaPipe's (else both stay MediaPipe's): the true / MediaPipe width on the development
# population (seed 1, 1200 eyes) is 0.85-1.37 (5th-95th percentile), 0.82-1.91 (1st-99th). Set
# after the astronaut photograph read 19.9 deg off the camera (its outer corner leaked 0.35 eye
# widths, the eye grew to 1.6 times MediaPipe's width), so that photograph no longer checks it
# independently. Development seeds 1 + 2, calibrated / uncalibrated median: no limit 6.17 / 7.67
# deg; (0.6, 1.55) 6.17 / 7.74; (0.8, 1.5) or (0.8, 1.8) 8.10 / 9.07 (refined eyes are often
# narrower than MediaPipe's, whose corners land on the lids).
WIDTH_RATIO = (0.6, 1.55)


def opening_corners(rgb: np.ndarray, iris_px: np.ndarray, axis: np.ndarray, width_px: float, ref: EyeReference) -> np.ndarray | None:
    """(2, 2) pixel corners (the -axis end, the +axis end) of the eye opening holding `iris_px`;
    None where it cannot be followed.

    The opening is followed from the iris outward along the unit `axis` (2,) in half-pixel steps:
    at each step the run of opening pixels across the axis that overlaps the previous run is kept;
    the corner is where no run is left, at the last run's middle. A run that widens past
    `MAX_RUN` eye widths has left the eye (a shadow or the background): that end is not found.
    """
    n = np.array([-axis[1], axis[0]])
    half = 0.45 * width_px
    s = np.arange(-half, half + 0.25, 0.5)
    t_max = 1.3 * width_px
    # the mask of the region the walk can reach (its corner x0, y0 in the image)
    reach = t_max + half + 2.0
    x0, y0 = (max(int(np.floor(c - reach)), 0) for c in iris_px)
    x1, y1 = min(int(np.ceil(iris_px[0] + reach)) + 1, rgb.shape[1]), min(int(np.ceil(iris_px[1] + reach)) + 1, rgb.shape[0])
    if x1 - x0 < 3 or y1 - y0 < 3:
        return None
    mask = opening_mask(rgb[y0:y1, x0:x1], ref).astype(np.float32)
    ends = []
    for sign in (-1.0, 1.0):
        t = np.arange(0.0, t_max, 0.5) * sign
        pts = iris_px[None, None, :] - (x0, y0) + t[:, None, None] * axis + s[None, :, None] * n  # (T, S, 2), in the mask
        m = cv2.remap(mask, pts[..., 0].astype(np.float32), pts[..., 1].astype(np.float32), cv2.INTER_LINEAR,
                      borderValue=0.0) > 0.5
        lo, hi = np.searchsorted(s, -2.0), np.searchsorted(s, 2.0)  # start: the iris, +-2 px across
        end = None
        for i in range(len(t)):
            row = m[i]
            run = np.flatnonzero(row[lo:hi + 1])
            if run.size == 0:
                end = (i - 1, 0.5 * (s[lo] + s[hi])) if i > 0 else None
                break
            # grow the overlapping run to its full extent across
            j0, j1 = lo + run[0], lo + run[-1]
            while j0 > 0 and row[j0 - 1]:
                j0 -= 1
            while j1 < len(s) - 1 and row[j1 + 1]:
                j1 += 1
            if s[j1] - s[j0] > MAX_RUN * width_px:
                break
            lo, hi = j0, j1
        if end is None:
            return None
        i, mid = end
        ends.append(iris_px + t[i] * axis + mid * n)
    return np.array(ends)


def refine_corners(face: FaceLandmarks, rgb: np.ndarray,
                   refs: tuple[EyeReference, EyeReference] | None = None) -> FaceLandmarks:
    """A copy of `face` whose four eye corners sit at the ends of each eye opening in `rgb`
    (H, W, 3) uint8; a corner stays MediaPipe's where no opening is found around the iris or
    where the end found lies more than MAX_CORNER_SHIFT eye widths from MediaPipe's corner; both
    stay MediaPipe's where the refined eye's width is off WIDTH_RATIO times MediaPipe's.
    Refine the iris first (`hri.gaze.refine_iris`): the opening is searched from it. refs: the
    eyes' `hri.gaze.iris.eye_references` (computed here when None)."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8 or rgb.size == 0:
        raise InputError(f"refine_corners needs an RGB uint8 image (H, W, 3), got {rgb.dtype} {rgb.shape}")
    pts = np.array(face.points_px, dtype=np.float64)
    refs = eye_references(face, rgb) if refs is None else refs
    for (a, b, iris), ref in zip(EYES, refs):
        axis = pts[b, :2] - pts[a, :2]
        width = float(np.linalg.norm(axis))
        if width < 2.0:
            continue
        ends = opening_corners(rgb, pts[iris, :2], axis / width, width, ref)
        if ends is None:
            continue
        found = pts[[a, b], :2].copy()
        for k, end in enumerate(ends):
            if np.linalg.norm(end - found[k]) <= MAX_CORNER_SHIFT * width:
                found[k] = end
        if WIDTH_RATIO[0] <= np.linalg.norm(found[1] - found[0]) / width <= WIDTH_RATIO[1]:
            pts[[a, b], :2] = found
    return dataclasses.replace(face, points_px=pts)


def refine_eyes(face: FaceLandmarks, rgb: np.ndarray) -> FaceLandmarks:
    """`face` with its iris centres (`hri.gaze.refine_iris`) and then its eye corners
    (`refine_corners`) refined on `rgb`, the image the landmarks came from."""
    refs = eye_references(face, rgb)
    return refine_corners(refine_iris(face, rgb, refs=refs), rgb, refs=refs)
