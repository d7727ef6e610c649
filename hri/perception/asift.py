"""ASIFT on the template side only (Morel and Yu 2009's affine view simulation), extractor ``asift``.

The template is warped into simulated views: for each tilt t (a camera at latitude
arccos(1/t)), in-plane rotations phi in [0, 180) deg every ``rotation_step_deg / t``; each view
is rotated, blurred along x (sigma 0.8 sqrt(t^2 - 1)) and squeezed by 1/t, described with the
``base`` extractor, and its keypoints mapped back to template pixels (`template_views`, used by
`hri.perception.describe.Describer` on the full-size template level). Frames are described once
with the base extractor. The view set includes the identity view (t = 1), described exactly as the
base extractor describes the template, on each of the base's template levels too (sift: 1, 0.5,
0.25), so a face the base extractor recognises stays recognised.
Several views yield the same template point: the matcher's ratio test looks for the second
neighbour at a different template location, within the localisation of each view's tilt, and
keeps every match the identity view's own test passes (`hri.perception.matching`). Default
tilts (1, sqrt 2, 2, 2 sqrt 2) reach about 69 deg.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hri.errors import InputError
from hri.interfaces import FEATURE_EXTRACTORS
from hri.perception.features import template_detector


@dataclass
class AffineView:
    """One simulated view: ``image`` (h, w) uint8, ``mask`` (h, w) uint8 (255 = keypoints may lie
    here) or None for everywhere, ``A_inv`` (2, 3) view pixels -> input pixels, ``tilt`` t >= 1."""

    image: np.ndarray
    mask: np.ndarray | None
    A_inv: np.ndarray
    tilt: float


@FEATURE_EXTRACTORS.register("asift")
class Asift:
    """ASIFT over any registered ``base`` extractor (default sift; a name, ``module:attr`` or an
    instance); ``tilts`` (>= 1, must include 1), ``rotation_step_deg`` in (0, 180]; other
    parameters go to the base extractor."""

    name = "asift"

    def __init__(self, base="sift", tilts: tuple[float, ...] = (1.0, 2**0.5, 2.0, 2 * 2**0.5),
                 rotation_step_deg: float = 72.0, **base_params) -> None:
        if isinstance(base, str) and base.lower() == "asift":
            raise InputError("asift: base must be another extractor, not asift")
        try:
            tilts = tuple(float(t) for t in tilts)
        except (TypeError, ValueError):
            raise InputError(f"asift: tilts must be numbers >= 1, got {tilts!r}") from None
        if not tilts or any(not np.isfinite(t) or t < 1.0 for t in tilts):
            raise InputError(f"asift: tilts must be numbers >= 1, got {tilts}")
        if 1.0 not in tilts:
            raise InputError(f"asift: tilts must include 1 (the identity view), got {tilts}")
        if not 0 < rotation_step_deg <= 180:
            raise InputError(f"asift: rotation_step_deg must be in (0, 180], got {rotation_step_deg}")
        self.base = FEATURE_EXTRACTORS.create(base, **base_params)
        self.norm = self.base.norm
        # The base's template levels (sift: 1, 0.5, 0.25), the simulated views on the full-size one (`template_views`):
        # with one level asift fell below SIFT's three on the low-texture face (hard_textures, validation seed 1,
        # 27.5 / 32.5 against 35 / 40 deg). Limit search, max yaw / pitch one level -> these: hard_textures seed 1
        # 38.9 / 36.9 -> 40.8 / 37.8, seed 2 40.3 / 36.7 -> 40.3 / 36.4; six_objects 64.2 / 59.2 -> 62.9 / 59.2,
        # 62.9 / 59.2 -> 62.5 / 58.8 (coins yaw 65 -> 57.5 at seed 2); every object at least as far as SIFT.
        self.default_template_scales = tuple(getattr(self.base, "default_template_scales", (1.0,)))
        self.tilts = tuple(sorted(set(tilts)))
        self.rotation_step_deg = float(rotation_step_deg)

    def detect_and_compute(self, gray: np.ndarray, mask: np.ndarray | None = None):
        """Frames: the base extractor's keypoints (see `hri.interfaces.FeatureExtractor`)."""
        return self.base.detect_and_compute(gray, mask)

    def detect_and_compute_template(self, gray: np.ndarray, mask: np.ndarray | None = None):
        """Template views: the base extractor's template description
        (`hri.perception.features.template_detector`)."""
        return template_detector(self.base)(gray, mask)

    def frame_key(self) -> tuple | None:
        """A frame is described by the base extractor alone, so its key is the base's
        (`hri.perception.features.OpenCvExtractor.frame_key`; None if it has none)."""
        base = getattr(self.base, "frame_key", None)
        return base() if callable(base) else None

    def views(self) -> list[tuple[float, float]]:
        """The simulated (tilt, phi_deg) pairs, the identity view first."""
        out = []
        for t in self.tilts:
            phis = [0.0] if t == 1.0 else np.arange(0.0, 180.0, self.rotation_step_deg / t)
            out += [(t, float(phi)) for phi in phis]
        return out

    def template_views(self, gray: np.ndarray, level: float = 1.0) -> list[AffineView]:
        """Every simulated view of a template image (the identity view unmasked, as the base
        extractor would see the template); of a smaller pyramid level (``level`` < 1, the
        describer's `template_scales`), the identity view alone: that level is there for the base
        extractor's own matches (a face much smaller than the template), which asift keeps."""
        identity = AffineView(gray, None, np.eye(2, 3), 1.0)
        if level < 1.0:
            return [identity]
        return [identity if (t, phi) == (1.0, 0.0) else affine_view(gray, t, phi) for t, phi in self.views()]


def affine_view(gray: np.ndarray, tilt: float, phi_deg: float) -> AffineView:
    """The view of ``gray`` rotated by ``phi_deg`` and tilted by ``tilt`` (module docstring)."""
    h, w = gray.shape[:2]
    A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    img = gray
    mask = np.full((h, w), 255, np.uint8)
    if phi_deg != 0.0:
        c, s = np.cos(np.radians(phi_deg)), np.sin(np.radians(phi_deg))
        rot = np.array([[c, -s], [s, c]])
        corners = np.array([[0, 0], [w, 0], [w, h], [0, h]], float) @ rot.T
        x0, y0 = np.floor(corners.min(axis=0))
        x1, y1 = np.ceil(corners.max(axis=0))
        A = np.hstack([rot, [[-x0], [-y0]]])
        size = (int(x1 - x0), int(y1 - y0))
        img = cv2.warpAffine(gray, A, size, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        mask = cv2.warpAffine(mask, A, size, flags=cv2.INTER_NEAREST)
    if tilt != 1.0:
        img = cv2.GaussianBlur(img, (0, 0), sigmaX=0.8 * np.sqrt(tilt * tilt - 1.0), sigmaY=0.01)
        new_w = max(1, round(img.shape[1] / tilt))
        sx = new_w / img.shape[1]
        img = cv2.resize(img, (new_w, img.shape[0]), interpolation=cv2.INTER_LINEAR)
        mask = cv2.resize(mask, (new_w, mask.shape[0]), interpolation=cv2.INTER_NEAREST)
        # cv2.resize keeps pixel centres aligned: x_new = (x + 0.5) sx - 0.5.
        A = np.array([[sx, 0.0, 0.5 * sx - 0.5], [0.0, 1.0, 0.0]]) @ np.vstack([A, [0.0, 0.0, 1.0]])
    # Keep keypoints away from the view's border (the replicated margin is not the template).
    mask = cv2.erode(mask, np.ones((5, 5), np.uint8))
    return AffineView(img, mask, cv2.invertAffineTransform(A), float(tilt))
