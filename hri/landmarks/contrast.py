"""Contrast and exposure normalisation of an image for a landmarker's second look.

`local_contrast(rgb, clip_limit)`: CLAHE (contrast-limited adaptive histogram equalisation,
Zuiderveld 1994; OpenCV's `createCLAHE`) on the lightness channel of CIELAB, so a person dim
against a bright window or in a dark room gets the local contrast a landmarker was trained on.
`lift_shadows(rgb, gamma)`: a power curve (gamma < 1) on CIELAB lightness, which brightens dark
skin in a dim room or in front of a window while bright pixels barely move.
Both keep hue, and pixel coordinates do not move, so landmarks found on the result are landmarks
of the input.

`Enhancement.parse("clahe:2")` / `Enhancement.parse("gamma:0.5")` names one of them with its
parameter (the form a landmarker's ``fallback=`` option takes, e.g. from
``hri eval --set body_landmarker_params='{"fallback": "gamma:0.5"}'``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hri.errors import InputError

TILES = 8  # CLAHE tile grid (8 x 8 tiles over the image), OpenCV's default


def _check(rgb, name: str) -> np.ndarray:
    img = np.asarray(rgb)
    if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
        raise InputError(f"{name}: expected an HxWx3 uint8 RGB image, got shape {img.shape} {img.dtype}")
    return np.ascontiguousarray(img)


def local_contrast(rgb: np.ndarray, clip_limit: float) -> np.ndarray:
    """(H, W, 3) uint8 RGB with its CIELAB lightness equalised by CLAHE at ``clip_limit`` (> 0,
    OpenCV's histogram clip relative to a uniform tile histogram; larger = stronger)."""
    import cv2

    img = _check(rgb, "local_contrast")
    if not clip_limit > 0:
        raise InputError(f"local_contrast: clip_limit must be > 0, got {clip_limit}")
    lab = cv2.cvtColor(img, cv2.COLOR_RGB2LAB)
    lab[..., 0] = cv2.createCLAHE(float(clip_limit), (TILES, TILES)).apply(np.ascontiguousarray(lab[..., 0]))
    return cv2.cvtColor(lab, cv2.COLOR_LAB2RGB)


def lift_shadows(rgb: np.ndarray, gamma: float) -> np.ndarray:
    """(H, W, 3) uint8 RGB with its CIELAB lightness L mapped to 255 (L / 255) ** gamma
    (0 < gamma <= 1: L* 20 -> 72 at gamma 0.5, L* 200 -> 226)."""
    import cv2

    img = _check(rgb, "lift_shadows")
    if not 0 < gamma <= 1:
        raise InputError(f"lift_shadows: gamma must be in (0, 1], got {gamma}")
    lut = np.rint(255.0 * (np.arange(256) / 255.0) ** float(gamma)).astype(np.uint8)
    lab = cv2.cvtColor(img, cv2.COLOR_RGB2LAB)
    lab[..., 0] = lut[lab[..., 0]]
    return cv2.cvtColor(lab, cv2.COLOR_LAB2RGB)


KINDS = {"clahe": local_contrast, "gamma": lift_shadows}


@dataclass(frozen=True)
class Enhancement:
    """One normalisation and its parameter: kind "clahe" (`local_contrast`, clip limit) or
    "gamma" (`lift_shadows`, exponent)."""

    kind: str
    amount: float

    def __post_init__(self):
        if self.kind not in KINDS:
            raise InputError(f"enhancement {self.kind!r}: expected one of {', '.join(KINDS)}")

    @classmethod
    def parse(cls, spec: str | Enhancement | None) -> Enhancement | None:
        """``"clahe:2"`` / ``"gamma:0.5"`` (or an Enhancement, or None) -> Enhancement or None."""
        if spec is None or isinstance(spec, Enhancement):
            return spec
        kind, sep, amount = str(spec).partition(":")
        try:
            value = float(amount)
        except ValueError:
            value = None
        if not sep or value is None:
            raise InputError(f"enhancement {spec!r}: expected KIND:AMOUNT, e.g. clahe:2 or gamma:0.5")
        out = cls(kind, value)
        out.apply(np.zeros((1, 1, 3), np.uint8))  # checks the amount with the function's own message
        return out

    def apply(self, rgb: np.ndarray) -> np.ndarray:
        """The enhanced (H, W, 3) uint8 RGB image."""
        return KINDS[self.kind](rgb, self.amount)

    def __str__(self) -> str:
        return f"{self.kind}:{self.amount:g}"


def second_look(search, rgb: np.ndarray, fallback: Enhancement | None, found=bool):
    """``(search(rgb), False)`` when ``found`` of that result is true or there is no fallback,
    else ``(search(fallback.apply(rgb)), True)``: a landmarker's retry on the enhanced image that
    leaves every frame with a first-look result exactly as it was."""
    result = search(rgb)
    if found(result) or fallback is None:
        return result, False
    return search(fallback.apply(rgb)), True
