"""Where in a frame the detector describes features: the whole frame, or coarse-to-fine regions.

`ObjectDetector(search="full")` (default) describes the whole frame. ``search="coarse_to_fine"``
(issue 19, item 2) first finds the templates at a reduced resolution (`CoarseToFine`: the same
extractor on the frame and templates shrunk by ``scale``, `hri.perception.features.Rescaled`, with
relaxed acceptance thresholds, detection only), then describes the frame at full resolution only
inside the bounding boxes of what it found, widened by ``margin`` of their size and ``pad_px``
pixels (descriptor support), clipped to the frame and merged where they overlap
(`describe_regions`); matching, homography and pose then run on those features as usual. The
coarse pass only localises: the reported corners, inliers and pose come from the full-resolution
features. When the coarse pass finds no region at all, the whole frame is described
(``fallback``, default True): fine textures (brick, small print) give the half-resolution pass no
matches at all. A frame where the coarse pass finds one object but misses another still misses it.
``search="depth_roi"`` takes the regions from the RGB-D frame's depth instead
(`hri.perception.depth_regions`).
"""

from __future__ import annotations

from typing import NamedTuple

import cv2
import numpy as np

from hri.errors import InputError
from hri.perception.features import Features, Rescaled

SEARCHES = ("full", "coarse_to_fine", "depth_roi")

# Chosen on the rotation suite, validation seed 1 (frames recognised, beside SIFT's count; CPU per
# frame against SIFT's). six_objects, 45-55 deg (72 frames, SIFT 45): the coarse homography alone
# (6 matches and inliers, 6 px, ratio 0.2) 38 at 0.25x; 4 / 4 px: 41; 5, 8 px, ratio 0.1: 40;
# scale 0.6: 39 at 0.35x; with the similarity fallback of 3 inliers: 44 at 0.30x (4: 41; 6 px: 43;
# margin 0.4: 44); of 2 inliers, 45-60 deg (96 frames, SIFT 45): 45 at 0.32x (3: 44 at 0.25x).
# hard_textures, 0-50 deg (180 frames, SIFT 106): without the whole-frame fallback 92 (brick and
# text give the half-resolution pass no match at all), with it 106 at 0.35x. The two fractions
# are not tuned: they bound the cost (a 6-face frame filling the image is described whole).
# (These runs matched with float_index="kmeans", then the default.) Reported on the test seed 0,
# full grid, kd forest: six_objects max yaw / pitch 50.4 / 50.0 deg against SIFT's 51.2 / 50.0 at
# 0.60x SIFT's wall and 0.64x its CPU per frame; hard_textures 30.3 / 29.7 against 31.4 / 30.0
# (text yaw 15 vs 25) at 0.66x CPU: short of issue 19's 0.5x and "no worse on hard textures".
COARSE_DEFAULTS = {"scale": 0.5, "min_matches": 6, "min_inliers": 6, "min_inlier_ratio": 0.2,
                   "reproj_threshold_px": 6.0, "min_similarity_inliers": 2, "similarity_threshold_px": 10.0,
                   "margin": 0.25, "pad_px": 16, "fallback": True,
                   "max_similarity_fraction": 0.25, "max_region_fraction": 0.5}

# The detector's looks for templates not found (`ObjectDetector(second_look=SECOND_LOOK)`; the fusion
# suite's end-to-end pipeline, the mode sift_look): CLAHE at clip 2 on lightness, then CLAHE at 4 on
# the frame enlarged 1.5 times. Chosen on the fusion suite's frames of the development population,
# seeds 1 and 2 (138 frames, 552 objects, the four always in view; backlit and side-lit frames left
# the small boxes with 4-8 inliers): objects found 511 without; one look: clahe:2 529, clahe:3 530,
# clahe:4 526 (seed 1 only, 263 vs clahe:2's 266), clahe:2@1.5 539; after clahe:2: gamma:0.5 532,
# clahe:8 533, clahe:2@1.5 540, clahe:4@1.5 542, clahe:8@1.5 539, clahe:4@2 535. No found corner lay
# more than 15 px from the truth (seed 2's frames, whose truth was kept).
# Not the detector's default: on the rotation suite (validation seed 1, --set seeds=1, 432 frames),
# where many templates are truly absent or turned away, sift_look against sift: recognition 0.625 vs
# 0.609, max out-of-plane yaw / pitch 51.7 / 50.8 vs 50.4 / 49.2 deg, but 1 false detection vs 0 and
# a median CPU per frame of 649 vs 107 ms (the enlarged look on most frames).
SECOND_LOOK = ("clahe:2", "clahe:4@1.5")

MODES = {"sift_coarse": {"descriptor": "sift", "search": "coarse_to_fine"},
         "sift_depth": {"descriptor": "sift", "search": "depth_roi"},
         "sift_look": {"descriptor": "sift", "second_look": list(SECOND_LOOK)}}
"""Named detection modes: `ObjectDetector` keyword arguments under a name that suites accept
beside the descriptors (``hri eval --suite rotation --descriptor sift --descriptor sift_coarse``)."""


def detector_options(name: str) -> dict:
    """`ObjectDetector` keyword arguments of a mode of `MODES`, else ``{"descriptor": name}``."""
    return dict(MODES.get(name, {"descriptor": name}))


class CoarseToFine:
    """The coarse pass of ``search="coarse_to_fine"`` (module docstring).

    ``detector_cls``: the `ObjectDetector` class (to build the coarse detector). ``templates``,
    ``extractor`` (the fine describer's extractor), ``matcher`` (strategy name) as the detector's.
    ``scale`` (0, 1): resolution of the coarse pass. ``min_matches``, ``min_inliers``,
    ``min_inlier_ratio``, ``reproj_threshold_px`` (full-frame pixels): the coarse homography's
    acceptance (`hri.perception.homography`). ``min_similarity_inliers``,
    ``similarity_threshold_px`` (full-frame pixels): the fallback when no homography is accepted
    (`CoarseToFine.boxes`). ``margin``: fraction of a found quadrilateral's
    bounding-box width and height added on each side; ``pad_px``: pixels added on each side.
    ``fallback``: describe the whole frame when no region is found (module docstring).
    ``max_similarity_fraction``: a similarity-mapped template covering more than this share of
    the frame is dropped (two chance matches can imply any scale); ``max_region_fraction``: when
    the regions cover more than this share of the frame, the whole frame is described instead
    (`boxes` returns None: describing the crops would cost more).
    """

    def __init__(self, detector_cls, templates, extractor, matcher: str, **params) -> None:
        unknown = set(params) - set(COARSE_DEFAULTS)
        if unknown:
            raise InputError(f"coarse_to_fine: unknown parameter(s) {sorted(unknown)}; known: {sorted(COARSE_DEFAULTS)}")
        p = {**COARSE_DEFAULTS, **params}
        if not 0 < p["scale"] < 1:
            raise InputError(f"coarse_to_fine: scale must be in (0, 1), got {p['scale']}")
        if p["margin"] < 0 or p["pad_px"] < 0:
            raise InputError(f"coarse_to_fine: margin and pad_px must be >= 0, got {p['margin']}, {p['pad_px']}")
        self.params = p
        coarse = Rescaled(extractor, p["scale"])
        self.detector = detector_cls(templates, coarse, matcher, pose=None, min_matches=p["min_matches"],
                                     min_inliers=p["min_inliers"], min_inlier_ratio=p["min_inlier_ratio"],
                                     reproj_threshold_px=p["reproj_threshold_px"])

    def boxes(self, gray: np.ndarray, depth=None, K=None) -> list[tuple[int, int, int, int]] | None:
        """Regions (x0, y0, x1, y1), pixel bounds [x0, x1) x [y0, y1) of the grey frame (uint8
        (H, W)), where the coarse pass found a template: its accepted homography's quadrilateral,
        else, with at least ``min_similarity_inliers`` matches agreeing on one similarity
        transform (RANSAC, ``similarity_threshold_px``), the template's corners mapped by it;
        widened, clipped to the frame and merged where they overlap; None when they cover more
        than ``max_region_fraction`` of the frame. ``depth`` and ``K`` are not used (the
        signature of `hri.perception.depth_regions.DepthRegions.boxes`)."""
        h, w = gray.shape[:2]
        det, p = self.detector, self.params
        frame = det.features.describe(gray)
        boxes = []
        for template, feats, m in zip(det.templates, det.template_features, det.matcher.match(frame)):
            t_xy, f_xy = feats.xy[m.template_idx], frame.xy[m.frame_idx]
            hom = det.homography.estimate(t_xy, f_xy, template.corners_px)
            quad = hom.corners_px if hom.reason is None else _similar_quad(t_xy, f_xy, template.corners_px, p)
            if quad is None or (hom.reason is not None and _area(quad) > p["max_similarity_fraction"] * w * h):
                continue
            lo, hi = quad.min(axis=0), quad.max(axis=0)
            grow = p["margin"] * (hi - lo) + p["pad_px"]
            x0, y0 = np.floor(np.clip(lo - grow, 0, [w, h])).astype(int)
            x1, y1 = np.ceil(np.clip(hi + grow, 0, [w, h])).astype(int)
            if x1 - x0 >= 16 and y1 - y0 >= 16:
                boxes.append((int(x0), int(y0), int(x1), int(y1)))
        boxes = merge_boxes(boxes)
        return None if sum((x1 - x0) * (y1 - y0) for x0, y0, x1, y1 in boxes) > p["max_region_fraction"] * w * h else boxes


def _area(quad: np.ndarray) -> float:
    """Shoelace area of a quadrilateral (4, 2), pixels squared."""
    x, y = quad[:, 0], quad[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def _similar_quad(t_xy: np.ndarray, f_xy: np.ndarray, corners: np.ndarray, p: dict) -> np.ndarray | None:
    """The template corners (4, 2) mapped by the similarity transform most matches agree on, or None."""
    if len(t_xy) < max(2, p["min_similarity_inliers"]):
        return None
    A, inliers = cv2.estimateAffinePartial2D(t_xy.astype(np.float32), f_xy.astype(np.float32), method=cv2.RANSAC,
                                             ransacReprojThreshold=p["similarity_threshold_px"])
    if A is None or inliers is None or int(inliers.sum()) < p["min_similarity_inliers"] or not np.all(np.isfinite(A)):
        return None
    return corners @ A[:, :2].T + A[:, 2]


class Crop(NamedTuple):
    """A crop of the frame to describe, [x0, x1) x [y0, y1) pixels, of which only the keypoints
    inside one of the ``keep`` boxes (x0, y0, x1, y1, frame pixels) are used: the rest of the crop
    is context for them (`hri.perception.depth_regions`). A plain (x0, y0, x1, y1) box keeps all."""

    x0: int
    y0: int
    x1: int
    y1: int
    keep: tuple[tuple[int, int, int, int], ...]


def merge_boxes(boxes: list) -> list:
    """Boxes (x0, y0, x1, y1) or `Crop`s with every overlapping pair replaced by their union (a
    crop's with both crops' ``keep`` boxes), until none overlap."""
    boxes = list(boxes)
    merged = True
    while merged:
        merged = False
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                a, b = boxes[i], boxes[j]
                if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
                    union = (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))
                    boxes[i] = Crop(*union, a.keep + b.keep) if isinstance(a, Crop) else union
                    del boxes[j]
                    merged = True
                    break
            if merged:
                break
    return sorted(boxes)


def describe_regions(describer, gray: np.ndarray, boxes: list, dim: int) -> Features:
    """The frame's `Features` from ``describer.describe`` run on each box's crop of ``gray``
    (uint8 (H, W)), keypoints in frame pixels, of a `Crop` only those inside its ``keep`` boxes;
    no keypoints (descriptors (0, ``dim``)) without a box."""
    xy, desc = [np.zeros((0, 2))], [np.zeros((0, dim), np.uint8 if describer.binary else np.float32)]
    for box in boxes:
        x0, y0, x1, y1 = box[:4]
        part = describer.describe(np.ascontiguousarray(gray[y0:y1, x0:x1]))
        at, descriptors = part.xy + (x0, y0), part.descriptors
        if isinstance(box, Crop):
            inside = np.zeros(len(at), bool)
            for k0, l0, k1, l1 in box.keep:
                inside |= (at[:, 0] >= k0) & (at[:, 0] < k1) & (at[:, 1] >= l0) & (at[:, 1] < l1)
            at, descriptors = at[inside], descriptors[inside]
        if len(at):
            xy.append(at)
            desc.append(descriptors)
    return Features(np.vstack(xy), np.vstack(desc), describer.binary)
