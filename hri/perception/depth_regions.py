"""Depth-guided regions of interest (`ObjectDetector(search="depth_roi")`, issue 19, item 2).

A planar object standing free of what is behind it is a patch of smooth depth bounded by depth
jumps. `DepthRegions.boxes` cuts the RGB-D frame's depth map (subsampled by ``step``, a 5x5
median against the sensor's speckle) wherever two neighbouring pixels differ by more than
``jump`` of the nearer depth, labels the remaining 4-connected patches, and keeps the patches of
at least ``min_area_px`` frame pixels whose metric extent (the larger side of the bounding box,
``pixels * mean depth / f``) is between ``min_extent`` times the smallest template's longer side
and ``max_extent`` times the largest template's diagonal: the wall, floor and table are metres
wide, a face turned by 80 deg is still as tall as the template. Each kept box, widened by
``margin`` of its size, is a region whose keypoints are kept (`hri.perception.search.Crop`); the
crop described around it is ``context_px`` pixels wider on every side (SIFT's blur, extremum
and descriptor support), its top-left corner moved to a multiple of `ALIGN_PX` pixels, clipped;
overlapping crops are merged. So the keypoints the region path returns are the whole frame's
own, not a crop's edge effects (`CONTEXT_PX`). Matching, homography and pose are the full
search's. The whole frame is described when the frame has no depth or K, when no patch fits
(``fallback``), or when the crops cover more than ``max_region_fraction`` of it.

Limits: an object touching something at its own depth (standing on a table with its lower edge
on it, or against another object) merges with it, and a merged patch too large for any template
is dropped; when nothing else fits, the whole frame is described. The whole frame's matches
outside the kept boxes (background keypoints, nearly all outliers) are not there, so RANSAC draws
other samples and may settle on another of two equally supported fits; and keypoints of octave 2
and up (0.7 % of SIFT's inliers, `CONTEXT_PX`) may differ slightly from the whole frame's.
"""

from __future__ import annotations

import cv2
import numpy as np

from hri.errors import InputError
from hri.perception.search import Crop, merge_boxes

# Set from the scenes' sizes before any run, then checked on the rotation suite's validation seeds
# 1 and 2 (no change needed): every object placed alone at 1 m is one patch from 0 to 85 deg of
# yaw or pitch (one box holding the true corners on all 540 frames of both scenes, one sign), the
# wall, floor and table patches are >= 1 m wide; jump 0.03 is 3 cm at 1 m, well above kinect_v1's
# noise there (a few mm) and below the face's step of 0.2 m or more to what is behind it. The kept
# box's margin 0.1: the patch's own box held the object's true box within 2.1 px up to 55 deg
# (six_objects, validation seed 1; up to 10 px short at 60-85 deg, past SIFT's limits).
# A box's top-left corner is moved up and left to a multiple of ALIGN_PX frame pixels: each SIFT
# octave keeps every second pixel of the one before, so a crop starting at an odd pixel samples
# other pixels than the whole frame's pyramid from the second octave on, and finds other coarse
# keypoints. On validation seed 2, hard_textures, two low-texture frames kept 9 of the whole
# frame's 10 inliers from unaligned crops (whatever the margin and pad: 24-64 px, 0.1-0.25) and
# all 10 from aligned ones (32 keeps the first six octaves on the frame's grid).
ALIGN_PX = 32
# SIFT (OpenCV's, octaves -1 (the frame doubled) up) keypoints of octave o need about 32 * 2^o
# frame pixels of image around them to be the whole frame's (Gaussian blurs of 4 sigma chained over
# the octaves, then the extremum, orientation and descriptor windows). Measured on the rotation
# suite's six_objects, validation seed 1 (camera, coffee, coins, both axes and signs, 0/30/50 deg,
# 36 frames): whole-frame keypoints within 8 px of the object's true box reproduced exactly
# (position and descriptor) by a crop of that box plus C pixels, octave -1 / 0 / 1 / 2 of
# 1577 / 1060 / 439 / 54: C 16: all / 1047 / 318 / 1; 32: all / all / 407 / 8; 48: all / all /
# 436 / 20; 64: all / all / all / 26; 96: all / all / all / 54 (crop 0.22 of the frame at 64,
# 0.34 at 96). SIFT's inliers on its recognised frames at 40-55 deg of the same seed (62 frames,
# five objects): octave -1 1227, 0 638, 1 119, 2 13, 3 none, all inside the object's true box.
# 64 makes every keypoint of octaves -1 to 1 (99.3 % of the inliers) the whole frame's. Rotation
# suite, full grid, sift beside sift_depth in one run, validation seeds 1-5 (six_objects) and 1-2
# (hard_textures, limit search), before (a 24 px pad, every keypoint of the crop kept, its edge's
# too) -> after: frames with other inlier counts than SIFT's 53 / 52 / 53 / 49 / 51 and 34 / 32 ->
# 2 / 1 / 0 / 1 / 1 and 0 / 1; at seed 3 the camera at -50 deg pitch was found 6.0 px off (SIFT
# 2.6; the whole frame's keypoints inside the box 2.6), its pitch limit 2.5 deg under SIFT's ->
# every object's limits SIFT's but at seed 1 the camera's pitch 2.5 deg over (one frame: 16
# inliers either way, RANSAC's other fit; module docstring). Median CPU per frame against SIFT's,
# same runs (load average 9-14): 0.25-0.28x and 0.28-0.30x -> 0.33-0.37x and 0.36x (wall
# 0.19-0.26x -> 0.27-0.33x).
CONTEXT_PX = 64
DEPTH_DEFAULTS = {"step": 2, "jump": 0.03, "min_area_px": 400, "min_extent": 0.25, "max_extent": 1.5,
                  "margin": 0.1, "context_px": CONTEXT_PX, "fallback": True, "max_region_fraction": 0.5}


class DepthRegions:
    """Regions of the frame to describe, from its depth (module docstring). ``templates``: the
    detector's (their metric sizes bound a patch's); parameters as `DEPTH_DEFAULTS`."""

    def __init__(self, templates, **params) -> None:
        unknown = set(params) - set(DEPTH_DEFAULTS)
        if unknown:
            raise InputError(f"depth_roi: unknown parameter(s) {sorted(unknown)}; known: {sorted(DEPTH_DEFAULTS)}")
        p = {**DEPTH_DEFAULTS, **params}
        if isinstance(p["step"], bool) or not isinstance(p["step"], int) or p["step"] < 1:
            raise InputError(f"depth_roi: step must be an integer >= 1, got {p['step']!r}")
        if not p["jump"] > 0 or not 0 <= p["min_extent"] < p["max_extent"]:
            raise InputError(f"depth_roi: need jump > 0 and 0 <= min_extent < max_extent, got {p['jump']}, "
                             f"{p['min_extent']}, {p['max_extent']}")
        if p["margin"] < 0 or p["context_px"] < 0:
            raise InputError(f"depth_roi: margin and context_px must be >= 0, got {p['margin']}, {p['context_px']}")
        self.params = p
        self.extent_m = (p["min_extent"] * min(max(t.width_m, t.height_m) for t in templates),
                         p["max_extent"] * max(float(np.hypot(t.width_m, t.height_m)) for t in templates))

    def boxes(self, gray: np.ndarray, depth: np.ndarray | None, K: np.ndarray | None) -> list[Crop] | None:
        """Crops of the frame to describe (`hri.perception.search.Crop`: pixel bounds [x0, x1) x
        [y0, y1) and the regions inside whose keypoints are kept), around every depth patch of a
        template's size; None (the whole frame) without depth or K, or when they cover more than
        ``max_region_fraction`` of the frame."""
        if depth is None or K is None:
            return None
        p, s = self.params, self.params["step"]
        h, w = gray.shape[:2]
        stats, z_mean = patches(depth[::s, ::s], p["jump"])
        crops = []
        for (x, y, bw, bh, area), z in zip(stats, z_mean):
            size_m = max(bw * s * z / K[0, 0], bh * s * z / K[1, 1])
            if area * s * s < p["min_area_px"] or not self.extent_m[0] <= size_m <= self.extent_m[1]:
                continue
            lo, hi = np.array([x, y]) * s, np.array([x + bw, y + bh]) * s
            grow = p["margin"] * (hi - lo)
            k0 = np.floor(np.clip(lo - grow, 0, [w, h])).astype(int)  # the kept box
            k1 = np.ceil(np.clip(hi + grow, 0, [w, h])).astype(int)
            x0, y0 = (np.clip(k0 - p["context_px"], 0, [w, h]) // ALIGN_PX) * ALIGN_PX  # the crop around it
            x1, y1 = np.clip(k1 + p["context_px"], 0, [w, h])
            crops.append(Crop(int(x0), int(y0), int(x1), int(y1), ((*map(int, k0), *map(int, k1)),)))
        crops = merge_boxes(crops)
        return None if sum((c.x1 - c.x0) * (c.y1 - c.y0) for c in crops) > p["max_region_fraction"] * w * h else crops


def patches(depth: np.ndarray, jump: float) -> tuple[np.ndarray, np.ndarray]:
    """The smooth-depth patches of a depth map (H, W) metres (NaN or <= 0: none): per patch its
    bounding box and pixel count (M, 5) int (x, y, w, h, area, as OpenCV's component stats) and
    mean depth (M,) metres. Neighbours (4-connected) more than ``jump`` x the nearer depth apart
    belong to different patches: the farther pixel of each such pair is left out of every patch,
    so a patch in front of its surroundings keeps all its pixels."""
    z = cv2.medianBlur(np.where(depth > 0, depth, 0).astype(np.float32), 5)
    keep = z > 0
    for a, b in ((np.s_[:, :-1], np.s_[:, 1:]), (np.s_[:-1], np.s_[1:])):  # right and lower neighbours
        za, zb = z[a], z[b]
        cut = np.abs(za - zb) > jump * np.minimum(za, zb)
        keep[a] &= ~(cut & (za > zb))
        keep[b] &= ~(cut & (zb > za))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(keep.view(np.uint8), connectivity=4)
    area = np.maximum(stats[:, 4], 1)
    z_mean = np.bincount(labels.ravel(), weights=z.ravel(), minlength=n) / area
    return stats[1:], z_mean[1:]
