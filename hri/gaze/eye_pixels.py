"""Pixel classes of the eye: the white of the eye, the coloured iris and the dark pupil, lids' lash
line and limbus, by brightness (max of RGB) and chroma ((max - min) / max) of RGB uint8 pixels.

Set on the rendered mannequin and the synthetic test eyes; a real camera's white balance and
lighting may need others.
"""

from __future__ import annotations

import numpy as np

WHITE_CHROMA = 0.16  # chroma below this, with brightness above WHITE_VALUE: the white of the eye
WHITE_VALUE = 110
DARK_VALUE = 70  # brightness below this: pupil, limbus, lash line (and a dark iris)
IRIS_CHROMA, IRIS_VALUE = 0.55, 150  # strongly coloured and not bright: the iris (skin's chroma is about 0.4)


def value_chroma(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(H, W) brightness (max of RGB, 0-255) and chroma (0-1) of an (H, W, 3) RGB image."""
    c = rgb.astype(np.float32)
    mx, mn = c.max(axis=2), c.min(axis=2)
    return mx, (mx - mn) / np.maximum(mx, 1.0)


def iris_coloured(value: np.ndarray, chroma: np.ndarray) -> np.ndarray:
    """(H, W) bool: strongly coloured pixels that are not bright (an iris), from `value_chroma`."""
    return (chroma > IRIS_CHROMA) & (value < IRIS_VALUE)


def opening_mask(rgb: np.ndarray) -> np.ndarray:
    """(H, W) bool: pixels that look like the eye opening (white of the eye, iris, or dark), RGB uint8 in."""
    value, chroma = value_chroma(rgb)
    return ((chroma < WHITE_CHROMA) & (value > WHITE_VALUE)) | (value < DARK_VALUE) | iris_coloured(value, chroma)
