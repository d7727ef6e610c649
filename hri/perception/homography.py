"""Robust homography from matched keypoints, with plausibility checks (Algorithm 1, lines 22-26).

The homography H maps template pixels to frame pixels (Eq. 1-2). A result is rejected, with the
reason in ``HomographyResult.reason``, when: fewer than ``min_matches`` good matches (the paper's
10), no model found, the template maps through infinity, the corner quadrilateral is
self-intersecting, non-convex or mirrored (the texture seen from behind), its area is tiny, or
there are too few RANSAC inliers or too low an inlier ratio.

Optional ``refine="ecc"``: after the checks, the homography is refined photometrically by
OpenCV's ECC maximisation (Evangelidis and Psarakis) between the template, scaled to about its
size in the frame, and the frame. Keypoint detectors that work on image pyramids (ORB, BRISK,
AKAZE) place keypoints with per-octave offsets of up to about a pixel, which the corners, lying
outside the matched points, amplify; ECC removes that. It is off by default (the paper uses the
RANSAC homography) and costs some milliseconds per object; a refinement that fails to converge or
moves a corner by more than ``ecc_max_shift_px`` is discarded.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hri.errors import InputError
from hri.geometry.transforms import apply_homography

# Default "ransac". OpenCV's USAC_FAST fits the benchmark's six 6-in-6 homographies in a third of
# RANSAC's CPU (0.6 vs 1.9 ms) with the same inlier counts, but on the rotation suite, validation
# seed 1 (issue 19, item 1) SIFT's max yaw fell from 50.4 to 50.0 deg and the median rotation errors
# rose (paper 0.789 -> 0.795 deg, ippe 0.517 -> 0.544): not offered.
METHODS = {"ransac": cv2.RANSAC, "magsac": cv2.USAC_MAGSAC}


@dataclass
class HomographyResult:
    """``H`` (3, 3) template px -> frame px and ``corners_px`` (4, 2) TL, TR, BR, BL, or None when
    no model was fitted; ``inlier_mask`` (M,) bool over the matches; ``reason`` None if accepted."""

    H: np.ndarray | None
    corners_px: np.ndarray | None
    inliers: int
    matches: int
    inlier_mask: np.ndarray | None
    reason: str | None


def _orient(p, q, r) -> int:
    """Sign of the cross product (q - p) x (r - p) of three 2D points (tuples of floats)."""
    cross = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    return (cross > 0) - (cross < 0)


def _segments_cross(a, b, c, d) -> bool:
    """Whether segments ab and cd properly intersect (2D)."""
    return _orient(a, b, c) * _orient(a, b, d) < 0 and _orient(c, d, a) * _orient(c, d, b) < 0


def quad_problem(corners: np.ndarray, min_area_px: float) -> str | None:
    """Why the quadrilateral (4, 2) TL, TR, BR, BL (y down) is implausible, or None.

    A front-facing texture has its corners clockwise on screen (positive shoelace area with y down).
    Plain Python floats: a tenth of numpy's per-call cost on 4 points, the same verdicts (200000
    random quadrilaterals; the shoelace sum may round differently from np.dot in the last bit).
    """
    q = [tuple(p) for p in np.asarray(corners, dtype=float).tolist()]
    if _segments_cross(q[0], q[1], q[2], q[3]) or _segments_cross(q[1], q[2], q[3], q[0]):
        return "self-intersecting quadrilateral"
    edges = [(q[(i + 1) % 4][0] - q[i][0], q[(i + 1) % 4][1] - q[i][1]) for i in range(4)]
    cross = [edges[i][0] * edges[(i + 1) % 4][1] - edges[i][1] * edges[(i + 1) % 4][0] for i in range(4)]
    if not (all(c > 0 for c in cross) or all(c < 0 for c in cross)):
        return "non-convex quadrilateral"
    area = 0.5 * (sum(q[i][0] * q[(i + 1) % 4][1] for i in range(4)) - sum(q[i][1] * q[(i + 1) % 4][0] for i in range(4)))
    if area < 0:
        return "mirrored quadrilateral (texture seen from behind)"
    if area < min_area_px:
        return f"quadrilateral area {area:.0f} px^2 < min_area_px {min_area_px:g}"
    return None


class HomographyEstimator:
    """RANSAC (``method="ransac"``) or USAC MAGSAC++ (``"magsac"``) homography with checks.

    ``reproj_threshold_px``: inlier threshold in frame pixels. ``min_matches``: good matches
    needed to try (paper: 10). ``min_inliers`` / ``min_inlier_ratio``: inlier support needed.
    ``min_area_px``: smallest accepted quadrilateral area in frame pixels squared.
    """

    def __init__(
        self,
        method: str = "ransac",
        reproj_threshold_px: float = 3.0,
        min_matches: int = 10,
        min_inliers: int = 10,
        min_inlier_ratio: float = 0.2,
        min_area_px: float = 100.0,
        max_iters: int = 2000,
        confidence: float = 0.995,
        refine: str | None = None,
        ecc_iterations: int = 50,
        ecc_max_shift_px: float = 8.0,
    ) -> None:
        if refine not in (None, "none", "ecc"):
            raise InputError(f"refine must be None or 'ecc', got {refine!r}")
        if method not in METHODS:
            raise InputError(f"unknown homography method {method!r}; choose one of: {', '.join(METHODS)}")
        if min_matches < 4:
            raise InputError(f"min_matches must be >= 4 (a homography needs 4 points), got {min_matches}")
        self.method = method
        self.reproj_threshold_px = float(reproj_threshold_px)
        self.min_matches = int(min_matches)
        self.min_inliers = int(min_inliers)
        self.min_inlier_ratio = float(min_inlier_ratio)
        self.min_area_px = float(min_area_px)
        self.max_iters = int(max_iters)
        self.confidence = float(confidence)
        self.refine = None if refine == "none" else refine
        self.ecc_iterations = int(ecc_iterations)
        self.ecc_max_shift_px = float(ecc_max_shift_px)

    def estimate(
        self,
        template_xy: np.ndarray,
        frame_xy: np.ndarray,
        template_corners: np.ndarray,
        template_gray: np.ndarray | None = None,
        frame_gray: np.ndarray | None = None,
    ) -> HomographyResult:
        """Fits H to matched points (M, 2) template px -> (M, 2) frame px and checks it.

        ``template_gray`` and ``frame_gray`` (uint8) are needed by ``refine="ecc"``."""
        m = len(template_xy)
        if m < self.min_matches:
            return HomographyResult(None, None, 0, m, None, f"{m} good matches < min_matches {self.min_matches}")
        try:
            H, mask = cv2.findHomography(
                np.asarray(template_xy, np.float64).reshape(-1, 1, 2),
                np.asarray(frame_xy, np.float64).reshape(-1, 1, 2),
                METHODS[self.method],
                self.reproj_threshold_px,
                maxIters=self.max_iters,
                confidence=self.confidence,
            )
        except cv2.error as err:
            return HomographyResult(None, None, 0, m, None, f"homography estimation failed: {str(err).strip()[-80:]}")
        if H is None or mask is None or not np.all(np.isfinite(H)) or abs(np.linalg.det(H)) < 1e-12:
            return HomographyResult(None, None, 0, m, None, "no homography found")
        inlier_mask = mask.ravel().astype(bool)
        n_in = int(inlier_mask.sum())
        abc = np.column_stack([np.asarray(template_corners, dtype=float).reshape(-1, 2), np.ones(4)]) @ H.T
        w = abc[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            corners = abc[:, :2] / abc[:, 2:3]  # apply_homography's arithmetic, sharing w
        result = HomographyResult(H, corners, n_in, m, inlier_mask, None)
        if n_in < self.min_inliers:
            result.reason = f"{n_in} inliers < min_inliers {self.min_inliers}"
        elif n_in / m < self.min_inlier_ratio:
            result.reason = f"inlier ratio {n_in / m:.2f} < min_inlier_ratio {self.min_inlier_ratio:g}"
        elif not (np.all(w > 0) or np.all(w < 0)) or not np.all(np.isfinite(corners)):
            result.reason = "homography maps part of the template through infinity"
        else:
            result.reason = quad_problem(corners, self.min_area_px)
        if result.reason is None and self.refine == "ecc" and template_gray is not None and frame_gray is not None:
            H_ref = refine_ecc(H, template_gray, frame_gray, self.ecc_iterations)
            if H_ref is not None:
                c_ref = apply_homography(H_ref, template_corners)
                if np.all(np.isfinite(c_ref)) and np.abs(c_ref - corners).max() <= self.ecc_max_shift_px:
                    if quad_problem(c_ref, self.min_area_px) is None:
                        result.H, result.corners_px = H_ref, c_ref
        return result


def refine_ecc(H: np.ndarray, template_gray: np.ndarray, frame_gray: np.ndarray, iterations: int = 50) -> np.ndarray | None:
    """ECC-refined homography (template px -> frame px), or None when ECC fails.

    The template is resampled to about its on-screen size (never enlarged) so that the
    correlation compares like with like and stays cheap.
    """
    h, w = template_gray.shape[:2]
    quad = apply_homography(H, np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]))
    scale = float(np.clip(np.sqrt(abs(cv2.contourArea(quad.astype(np.float32))) / (w * h)), 0.05, 1.0))
    size = (max(8, round(w * scale)), max(8, round(h * scale)))
    small = cv2.resize(template_gray, size, interpolation=cv2.INTER_AREA)
    sx, sy = size[0] / w, size[1] / h
    S = np.array([[sx, 0.0, 0.5 * sx - 0.5], [0.0, sy, 0.5 * sy - 0.5], [0.0, 0.0, 1.0]])
    warp = (H @ np.linalg.inv(S)).astype(np.float32)
    warp /= warp[2, 2]
    criteria = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, iterations, 1e-5)
    try:
        _, warp = cv2.findTransformECC(small, frame_gray, warp, cv2.MOTION_HOMOGRAPHY, criteria, None, 3)
    except cv2.error:
        return None
    H_ref = warp.astype(float) @ S
    return H_ref / H_ref[2, 2] if np.all(np.isfinite(H_ref)) else None
