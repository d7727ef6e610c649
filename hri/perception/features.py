"""Feature detector/descriptor registry (Algorithm 1, lines 1-2 and 7-9 / 15-17).

Names: ``sift``, ``akaze``, ``brisk`` (OpenCV's BRISK: multi-scale AGAST (the FAST 9-16 variant)
detection with BRISK description, the pair the paper uses), ``orb``, ``kaze`` and ``asift``
(affine view simulation of the template only, see `AsiftFeatures`). ``surf`` raises InputError:
SURF is patented and absent from OpenCV's pip wheels.

Every extractor has OpenCV-named parameters with defaults (`DEFAULT_PARAMS`); unknown names raise
InputError. Templates larger than ``template_max_side`` pixels are described on a downscaled copy
and their keypoints mapped back to full-resolution template pixels.

Template scale pyramid (``template_scales``): the (size-limited) template is described at each
relative scale, e.g. (1, 0.5, 0.25), and all levels' features are pooled, positions in
full-resolution template pixels. A face much smaller in the frame than the template (a 512 px
texture described at 384 px, seen 100-130 px wide) then meets a template level described at
about its own size: AKAZE's and KAZE's nonlinear scale spaces do not bridge a 3-4x gap from one
level, and ORB and BRISK gain too (measured on MuJoCo renders of the bundled scenes; SIFT barely
does). Defaults per descriptor are in `DEFAULT_TEMPLATE_SCALES`; the matcher treats a point seen
at several levels as one point (`Features.level`, `hri.perception.matching`).

Template border (``template_pad_px``, default 32): each level is described inside a border of its
mean grey. Detectors drop keypoints whose descriptor support leaves the image (ORB's
edgeThreshold, AKAZE's and BRISK's pattern radius), which on a 100-150 px level loses most of the
template, while in a frame the same face lies inside background and keeps them; only keypoints
on the template itself are kept.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hri.errors import InputError

DESCRIPTORS = ("sift", "akaze", "brisk", "orb", "kaze", "asift")

SURF_MESSAGE = (
    "descriptor 'surf' is not available: SURF is patented and OpenCV's pip wheels do not include it "
    "(it needs an opencv-contrib build with OPENCV_ENABLE_NONFREE); use one of: " + ", ".join(DESCRIPTORS)
)

# OpenCV constructor arguments and their defaults, per descriptor.
DEFAULT_PARAMS: dict[str, dict] = {
    "sift": {"nfeatures": 0, "nOctaveLayers": 3, "contrastThreshold": 0.04, "edgeThreshold": 10.0, "sigma": 1.6},
    "akaze": {"threshold": 0.001, "nOctaves": 4, "nOctaveLayers": 4},
    "brisk": {"thresh": 30, "octaves": 3, "patternScale": 1.0},
    "orb": {"nfeatures": 2000, "scaleFactor": 1.2, "nlevels": 8, "edgeThreshold": 31, "fastThreshold": 20},
    "kaze": {"threshold": 0.001, "nOctaves": 4, "nOctaveLayers": 4, "extended": False, "upright": False},
}
_FACTORIES = {
    "sift": cv2.SIFT_create,
    "akaze": cv2.AKAZE_create,
    "brisk": cv2.BRISK_create,
    "orb": cv2.ORB_create,
    "kaze": cv2.KAZE_create,
}
_BINARY = {"akaze", "brisk", "orb"}
# Relative template scales described by default, chosen on the rotation suite (six_objects, faces
# ~100-130 px wide at 1 m, templates limited to 384 px; max yaw / pitch before -> after, deg):
# akaze 6.7/6.7 -> 40/37.5, kaze 7.5/7.9 -> 46.7/43.3, brisk 30.8/25 -> 45/47.5, orb 6.2/14.2 ->
# 45.8/44.2 ((1, 0.5, 0.25): ~2 deg farther, more CPU, 2.1 px corner error on a 300 px face),
# sift 49.6/46.7 -> 51.2/50 from the border alone ((1, 0.5, 0.25) added < 1 deg).
DEFAULT_TEMPLATE_SCALES: dict[str, tuple[float, ...]] = {
    "sift": (1.0,),
    "akaze": (1.0, 0.5, 0.25),
    "brisk": (1.0, 0.7, 0.5, 0.35, 0.25),
    "orb": (1.0, 0.5),
    "kaze": (1.0, 0.5, 0.25),
}


@dataclass
class Features:
    """Keypoints and descriptors of one image.

    ``xy``: (N, 2) float64 keypoint positions in that image's pixels (template pixels for a
    template, even for asift views). ``descriptors``: (N, D) float32, or uint8 bytes for binary
    descriptors (``binary`` True, compared with the Hamming distance). ``level``: (N,) relative
    scale of the template pyramid level each keypoint was detected at (1 = the size-limited
    template, 0.5 = half its size; all 1 for frames): its position is known to about 1 / level
    pixels of the size-limited template.
    """

    xy: np.ndarray
    descriptors: np.ndarray
    binary: bool
    level: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.level is None:
            self.level = np.ones(len(self.xy))

    def __len__(self) -> int:
        return len(self.xy)


def _to_features(keypoints, descriptors, dim: int, dtype, binary: bool) -> Features:
    if descriptors is None or len(keypoints) == 0:
        return Features(np.zeros((0, 2)), np.zeros((0, dim), dtype), binary)
    xy = np.array([kp.pt for kp in keypoints], dtype=float).reshape(-1, 2)
    return Features(xy, np.ascontiguousarray(descriptors, dtype=dtype), binary)


class FeatureExtractor:
    """One OpenCV detector/descriptor pair with its parameters.

    ``describe(gray)`` -> Features of a frame (uint8 (H, W)); ``describe_template(gray)`` -> Features
    of a template in full-resolution template pixels, pooled over the ``template_scales``
    pyramid (relative scales in (0, 1]; None = `DEFAULT_TEMPLATE_SCALES`; levels whose longer
    side would be below 32 px are skipped), each level padded by ``template_pad_px`` pixels.
    """

    def __init__(
        self,
        name: str,
        template_max_side: int = 384,
        template_scales: tuple[float, ...] | None = None,
        template_pad_px: int = 32,
        **params,
    ) -> None:
        unknown = set(params) - set(DEFAULT_PARAMS[name])
        if unknown:
            raise InputError(
                f"descriptor {name!r}: unknown parameter(s) {sorted(unknown)}; known: {sorted(DEFAULT_PARAMS[name])}"
            )
        if template_max_side < 32:
            raise InputError(f"template_max_side must be >= 32 pixels, got {template_max_side}")
        scales = DEFAULT_TEMPLATE_SCALES[name] if template_scales is None else template_scales
        try:
            scales = tuple(sorted({float(x) for x in scales}, reverse=True))
        except (TypeError, ValueError):
            raise InputError(f"template_scales must be a list of numbers in (0, 1], got {template_scales!r}") from None
        if not scales or not all(0 < x <= 1 for x in scales):
            raise InputError(f"template_scales must be a non-empty list of numbers in (0, 1], got {template_scales!r}")
        if isinstance(template_pad_px, bool) or not isinstance(template_pad_px, int) or template_pad_px < 0:
            raise InputError(f"template_pad_px must be an integer >= 0, got {template_pad_px!r}")
        self.name = name
        self.template_max_side = int(template_max_side)
        self.template_scales = scales
        self.template_pad_px = template_pad_px
        self.params = {**DEFAULT_PARAMS[name], **params}
        try:
            self._cv = _FACTORIES[name](**self.params)
        except (cv2.error, TypeError) as err:
            raise InputError(f"descriptor {name!r}: invalid parameters {params}: {err}") from None
        self.binary = name in _BINARY
        self._dim = int(self._cv.descriptorSize())
        self._dtype = np.uint8 if self.binary else np.float32

    def describe(self, gray: np.ndarray, mask: np.ndarray | None = None) -> Features:
        """Features of a grey uint8 image (H, W), optionally restricted to ``mask`` (uint8, 255 = use)."""
        keypoints, descriptors = self._cv.detectAndCompute(gray, mask)
        return _to_features(keypoints, descriptors, self._dim, self._dtype, self.binary)

    def describe_template(self, gray: np.ndarray) -> Features:
        """Features of a template over the scale pyramid, positions in full-size template pixels."""
        small, scale = _limit_size(gray, self.template_max_side)
        return _pool([self._describe_level(img, s * scale, s) for img, s in _pyramid(small, self.template_scales)],
                     self._dim, self._dtype, self.binary)

    def _describe_level(self, img: np.ndarray, scale: float, level: float) -> Features:
        """Features of one pyramid level ``img``, which is the template shrunk by ``scale``: described
        inside a ``template_pad_px`` border of its mean grey (so that keypoints near the template's edge
        survive the detectors' border margins), keypoints off the template dropped."""
        pad = self.template_pad_px
        feats = self.describe(cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=float(img.mean())))
        xy = feats.xy - pad
        h, w = img.shape[:2]
        keep = (xy[:, 0] >= -0.5) & (xy[:, 1] >= -0.5) & (xy[:, 0] <= w - 0.5) & (xy[:, 1] <= h - 0.5)
        return Features((xy[keep] + 0.5) / scale - 0.5, feats.descriptors[keep], self.binary,
                        np.full(int(keep.sum()), level))

    def views_per_point(self) -> int:
        """How many descriptors one template point may have (pyramid levels x simulated views)."""
        return len(self.template_scales)


def _pool(parts: list[Features], dim: int, dtype, binary: bool) -> Features:
    parts = [p for p in parts if len(p)]
    if not parts:
        return Features(np.zeros((0, 2)), np.zeros((0, dim), dtype), binary)
    return Features(np.vstack([p.xy for p in parts]), np.vstack([p.descriptors for p in parts]), binary,
                    np.concatenate([p.level for p in parts]))


def _limit_size(gray: np.ndarray, max_side: int) -> tuple[np.ndarray, float]:
    scale = min(1.0, max_side / max(gray.shape[:2]))
    if scale == 1.0:
        return gray, 1.0
    size = (max(1, round(gray.shape[1] * scale)), max(1, round(gray.shape[0] * scale)))
    # The scale actually applied along x (rounding); y differs by < 1 px over the image.
    return cv2.resize(gray, size, interpolation=cv2.INTER_AREA), size[0] / gray.shape[1]


def _pyramid(gray: np.ndarray, scales: tuple[float, ...], min_side: int = 32) -> list[tuple[np.ndarray, float]]:
    """(level image, its actual scale along x after rounding) per relative scale; levels whose
    longer side would be below ``min_side`` px are skipped."""
    out = []
    for s in scales:
        if s == 1.0:
            out.append((gray, 1.0))
        elif max(gray.shape[:2]) * s >= min_side:
            out.append(_limit_size(gray, max(1, round(max(gray.shape[:2]) * s))))
    return out


class AsiftFeatures(FeatureExtractor):
    """ASIFT on the template side only (Morel and Yu's affine view simulation).

    The template is warped into simulated views: for each tilt t (a camera at latitude
    arccos(1/t)), in-plane rotations phi in [0, 180) deg every ``rotation_step_deg / t``; each view
    is rotated, blurred along x (sigma 0.8 sqrt(t^2 - 1)) and squeezed by 1/t, described with the
    ``base`` extractor, and its keypoints mapped back to template pixels. Frames are described once
    with the base extractor. Several views can yield the same template point: the matcher's ratio
    test therefore looks for its second neighbour at a different template location
    (`hri.perception.matching`). Default tilts (1, sqrt 2, 2, 2 sqrt 2) reach about 69 deg.
    ``template_scales`` (default (1,)) repeats the views at each pyramid level; views are masked,
    not padded (no ``template_pad_px``). Other parameters go to the base extractor.
    """

    def __init__(
        self,
        base: str = "sift",
        tilts: tuple[float, ...] = (1.0, 2**0.5, 2.0, 2 * 2**0.5),
        rotation_step_deg: float = 72.0,
        template_max_side: int = 384,
        template_scales: tuple[float, ...] = (1.0,),
        **base_params,
    ) -> None:
        if base not in _FACTORIES:
            raise InputError(f"asift: base descriptor must be one of {sorted(_FACTORIES)}, got {base!r}")
        if not tilts or any(not np.isfinite(t) or t < 1.0 for t in tilts):
            raise InputError(f"asift: tilts must be numbers >= 1, got {tilts}")
        if not 0 < rotation_step_deg <= 180:
            raise InputError(f"asift: rotation_step_deg must be in (0, 180], got {rotation_step_deg}")
        if "template_pad_px" in base_params:
            raise InputError("asift: template_pad_px does not apply (the simulated views are masked, not padded)")
        super().__init__(base, template_max_side=template_max_side, template_scales=template_scales,
                         template_pad_px=0, **base_params)
        self.name = "asift"
        self.base = base
        self.tilts = tuple(float(t) for t in tilts)
        self.rotation_step_deg = float(rotation_step_deg)

    def views(self) -> list[tuple[float, float]]:
        """The simulated (tilt, phi_deg) pairs."""
        out = []
        for t in self.tilts:
            phis = [0.0] if t == 1.0 else np.arange(0.0, 180.0, self.rotation_step_deg / t)
            out += [(t, float(phi)) for phi in phis]
        return out

    def views_per_point(self) -> int:
        return len(self.template_scales) * len(self.views())

    def _describe_level(self, img: np.ndarray, scale: float, level: float) -> Features:
        parts = []
        for tilt, phi in self.views():
            view, mask, A_inv = _affine_view(img, tilt, phi)
            feats = self.describe(view, mask)
            feats.xy = (feats.xy @ A_inv[:, :2].T + A_inv[:, 2] + 0.5) / scale - 0.5
            feats.level = np.full(len(feats), level)
            parts.append(feats)
        return _pool(parts, self._dim, self._dtype, self.binary)


def _affine_view(gray: np.ndarray, tilt: float, phi_deg: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A simulated view (image, mask, A_inv (2, 3) mapping view pixels to template pixels)."""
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
    return img, mask, cv2.invertAffineTransform(A)


def make_features(name: str, **params) -> FeatureExtractor:
    """The extractor registered under ``name`` with ``params`` overriding its defaults."""
    key = name.lower() if isinstance(name, str) else name
    if key == "surf":
        raise InputError(SURF_MESSAGE)
    if key == "asift":
        return AsiftFeatures(**params)
    if key not in _FACTORIES:
        raise InputError(f"unknown descriptor {name!r}; choose one of: {', '.join(DESCRIPTORS)}")
    return FeatureExtractor(key, **params)
