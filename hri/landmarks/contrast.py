"""Local contrast normalisation of an image before a landmarker: `local_contrast(rgb, clip_limit)`.

CLAHE (contrast-limited adaptive histogram equalisation, Zuiderveld 1994; OpenCV's
`createCLAHE`) on the lightness channel of CIELAB, so a person dim against a bright window or in
a dark room gets the local contrast a landmarker was trained on, while hue is kept. Pixel
coordinates do not move, so landmarks found on the result are landmarks of the input.
"""

from __future__ import annotations

import numpy as np

from hri.errors import InputError

TILES = 8  # CLAHE tile grid (8 x 8 tiles over the image), OpenCV's default


def local_contrast(rgb: np.ndarray, clip_limit: float) -> np.ndarray:
    """(H, W, 3) uint8 RGB with its CIELAB lightness equalised by CLAHE at ``clip_limit`` (> 0,
    OpenCV's histogram clip relative to a uniform tile histogram; larger = stronger)."""
    import cv2

    img = np.asarray(rgb)
    if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
        raise InputError(f"local_contrast: expected an HxWx3 uint8 RGB image, got shape {img.shape} {img.dtype}")
    if not clip_limit > 0:
        raise InputError(f"local_contrast: clip_limit must be > 0, got {clip_limit}")
    lab = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2LAB)
    lab[..., 0] = cv2.createCLAHE(float(clip_limit), (TILES, TILES)).apply(np.ascontiguousarray(lab[..., 0]))
    return cv2.cvtColor(lab, cv2.COLOR_LAB2RGB)
