"""The built-in feature extractors (Algorithm 1, lines 1-2 and 7-9 / 15-17) and `Features`.

Each extractor is one class registered in `hri.interfaces.FEATURE_EXTRACTORS` and implements the
`hri.interfaces.FeatureExtractor` protocol (``detect_and_compute(gray, mask)`` -> points, sizes,
descriptors); users' extractors register the same way (decorator or entry point). Names:
``sift``, ``akaze``, ``brisk`` (OpenCV's BRISK: multi-scale AGAST (the FAST 9-16 variant)
detection with BRISK description, the pair the paper uses), ``orb``, ``kaze``, and ``asift``
(`hri.perception.asift`). ``surf`` is not available: SURF is patented and absent from OpenCV's
pip wheels (`SURF_MESSAGE`).

Every OpenCV extractor takes OpenCV-named constructor parameters with defaults (its
``defaults``); unknown names raise InputError. How templates are described (size limit, scale
pyramid, border) is the same for every extractor, built-in or not: `hri.perception.describe`.
Use `hri.perception.describe.make_describer` to build what the detector uses.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hri.errors import InputError
from hri.interfaces import FEATURE_EXTRACTORS

DESCRIPTORS = ("sift", "akaze", "brisk", "orb", "kaze", "asift", "sift_half")
"""The built-in extractors, in the order reports list them."""

SURF_MESSAGE = (
    "descriptor 'surf' is not available: SURF is patented and OpenCV's pip wheels do not include it "
    "(it needs an opencv-contrib build with OPENCV_ENABLE_NONFREE); use one of: " + ", ".join(DESCRIPTORS)
)


@dataclass
class Features:
    """Keypoints and descriptors of one image, as the matcher uses them.

    ``xy``: (N, 2) float64 keypoint positions in that image's pixels (full-size template pixels
    for a template, whatever pyramid level or simulated view they were found in).
    ``descriptors``: (N, D) float32, or uint8 bytes for binary descriptors (``binary`` True,
    compared with the Hamming distance). ``level``: (N,) the resolution, relative to the
    size-limited template, at which each keypoint was localised: the pyramid level's scale (1 =
    the size-limited template, 0.5 = half its size), divided by the tilt of an asift view (a view
    squeezed by 1/t along one axis localises to t pixels along it); all 1 for frames. A keypoint
    is known to about 1 / level pixels of the size-limited template (`hri.perception.matching`).
    ``view``: (N,) int index of the simulated view (asift, `hri.perception.asift.Asift.views`;
    0 = the identity view, all 0 for other extractors and frames): the matcher also runs the
    ratio test on the identity view alone and keeps its matches.
    """

    xy: np.ndarray
    descriptors: np.ndarray
    binary: bool
    level: np.ndarray | None = None
    view: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.level is None:
            self.level = np.ones(len(self.xy))
        if self.view is None:
            self.view = np.zeros(len(self.xy), np.int64)

    def __len__(self) -> int:
        return len(self.xy)


class OpenCvExtractor:
    """One OpenCV Feature2D detector/descriptor pair; subclasses set ``name``, ``norm``,
    ``defaults`` (constructor parameters), ``factory`` and ``default_template_scales``, and may set
    ``frame_defaults``: OpenCV parameters that frames take a value of their own for, given as
    ``frame_<name>`` (None: the template's value; kaze's ``frame_nOctaves``).

    ``opencv`` is the OpenCV object that describes frames (`detect_and_compute`; its
    ``detectAndCompute`` is what the benchmark compares with), ``opencv_template`` the one that
    describes templates (`detect_and_compute_template`; the same object unless a frame parameter
    differs).
    """

    name: str
    norm: str
    defaults: dict
    frame_defaults: dict = {}
    factory = None
    default_template_scales: tuple[float, ...] = (1.0,)

    def __init__(self, **params) -> None:
        own = {f"frame_{k}": v for k, v in self.frame_defaults.items()}
        unknown = set(params) - set(self.defaults) - set(own)
        if unknown:
            raise InputError(f"descriptor {self.name!r}: unknown parameter(s) {sorted(unknown)}; "
                             f"known: {sorted({*self.defaults, *own})}")
        self.params = {**self.defaults, **own, **params}
        template = {k: self.params[k] for k in self.defaults}
        self._frame_params = {**template, **{k: self.params[f"frame_{k}"] for k in self.frame_defaults
                                              if self.params[f"frame_{k}"] is not None}}
        try:
            self.opencv = type(self).factory(**self._frame_params)
            self.opencv_template = self.opencv if self._frame_params == template else type(self).factory(**template)
        except (cv2.error, TypeError) as err:
            raise InputError(f"descriptor {self.name!r}: invalid parameters {params}: {err}") from None
        self._empty = np.zeros((0, int(self.opencv.descriptorSize())), np.uint8 if self.norm == "hamming" else np.float32)

    def frame_key(self) -> tuple | None:
        """What `detect_and_compute` computes, as a hashable key: the OpenCV factory and the frame's
        parameters (two extractors with equal keys return the same arrays for the same image;
        `hri.perception.describe.FrameShare`); None for a subclass with its own ``detect_and_compute``."""
        if type(self).detect_and_compute is not OpenCvExtractor.detect_and_compute:
            return None
        factory = type(self).factory
        return ("opencv", factory.__module__, factory.__qualname__, tuple(sorted(self._frame_params.items())))

    def detect_and_compute(self, gray: np.ndarray, mask: np.ndarray | None = None
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A frame's keypoints (``opencv``); see `hri.interfaces.FeatureExtractor`."""
        return self._detect(self.opencv, gray, mask)

    def detect_and_compute_template(self, gray: np.ndarray, mask: np.ndarray | None = None
                                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A template's (its pyramid levels' and views') keypoints (``opencv_template``), as `detect_and_compute`."""
        return self._detect(self.opencv_template, gray, mask)

    def _detect(self, opencv, gray: np.ndarray, mask: np.ndarray | None):
        keypoints, descriptors = opencv.detectAndCompute(gray, mask)
        if descriptors is None or len(keypoints) == 0:
            return np.zeros((0, 2), np.float32), np.zeros(0, np.float32), self._empty
        points = cv2.KeyPoint_convert(keypoints).reshape(-1, 2)
        sizes = np.fromiter((kp.size for kp in keypoints), np.float32, len(keypoints))
        return points, sizes, descriptors


# Default relative template scales per extractor, chosen on the rotation suite (six_objects, faces
# ~100-130 px wide at 1 m, templates limited to 384 px; max yaw / pitch before -> after, deg):
# akaze 6.7/6.7 -> 40/37.5, kaze 7.5/7.9 -> 46.7/43.3, brisk 30.8/25 -> 45/47.5, orb 6.2/14.2 ->
# 45.8/44.2 ((1, 0.5, 0.25): ~2 deg farther, more CPU, 2.1 px corner error on a 300 px face),
# sift 49.6/46.7 -> 51.2/50 from the border alone ((1, 0.5, 0.25) added < 1 deg then; on validation
# seeds 1 and 2 since, +1.7 and +2.5 deg yaw and every object at least as far: `Sift`).


@FEATURE_EXTRACTORS.register("sift")
class Sift(OpenCvExtractor):
    """SIFT (Lowe 2004), OpenCV's implementation.

    Templates at three levels (1, 0.5, 0.25) (issue 14, SIFT's worst rich-photo object): a 0.2 m
    face at 1 m is 105 px wide, 75 px at 45 deg, against the 384 px template; most of one level's
    keypoints lie at scales the small face does not have, and of the ~85 face keypoints within 3 px
    of a template point's true place only ~25 had it as nearest neighbour (coins, 45 deg yaw,
    validation seeds 1 and 2; ~32 with the levels), leaving RANSAC 9-14 inliers for min_inliers 10.
    Chosen on the rotation suite, validation seeds 1 and 2, one level -> three, max yaw / pitch
    (deg): six_objects 50.4 / 49.2 -> 52.1 / 50.0 and 50.0 / 49.6 -> 52.5 / 50.8 (coins yaw
    42.5 -> 45 and 45 -> 45; no object lower, no false detection; recognition 0.609 -> 0.623 and
    0.630); hard_textures (limit search) 29.7 / 30.8 -> 34.4 / 33.3 (low_texture 22.5 / 30 -> 35 / 40,
    text 15 / 22.5 -> 35 / 25; no object lower) and 32.2 / 31.9 -> 33.1 / 32.8 (low_texture yaw
    40 -> 37.5, one series one step; every other object at least as far). Lowe's ratio 0.8
    instead of 0.75 (six_objects 51.2 / 49.6 and 52.5 / 49.6, camera pitch 50 -> 45 at seed 2),
    min_inliers 8 (51.7 / 49.2; 51.2 / 49.6) and a 512 px template (seed 1 50.8 / 48.8, astronaut
    yaw 55 -> 50) did less. Median CPU per frame, same runs: 87 -> 92 ms at both seeds. Elsewhere
    (development population, seed 1): fusion the same figures but every object found on 0.957 ->
    1.0 of the frames; multi_object the same; sweep light_blur SIFT recognition 0.5 -> 0.69 (max
    motion blur 4 -> 8 px), the sweep's other limits and rates the same."""

    name, norm = "sift", "l2"
    defaults = {"nfeatures": 0, "nOctaveLayers": 3, "contrastThreshold": 0.04, "edgeThreshold": 10.0, "sigma": 1.6}
    factory = staticmethod(cv2.SIFT_create)
    default_template_scales = (1.0, 0.5, 0.25)


@FEATURE_EXTRACTORS.register("akaze")
class Akaze(OpenCvExtractor):
    """AKAZE (Alcantarilla et al. 2013): nonlinear scale space, binary M-LDB descriptors."""

    name, norm = "akaze", "hamming"
    defaults = {"threshold": 0.001, "nOctaves": 4, "nOctaveLayers": 4}
    factory = staticmethod(cv2.AKAZE_create)
    default_template_scales = (1.0, 0.5, 0.25)


@FEATURE_EXTRACTORS.register("brisk")
class Brisk(OpenCvExtractor):
    """BRISK (Leutenegger et al. 2011): multi-scale AGAST detection, binary BRISK descriptors."""

    name, norm = "brisk", "hamming"
    defaults = {"thresh": 30, "octaves": 3, "patternScale": 1.0}
    factory = staticmethod(cv2.BRISK_create)
    default_template_scales = (1.0, 0.7, 0.5, 0.35, 0.25)


@FEATURE_EXTRACTORS.register("orb")
class Orb(OpenCvExtractor):
    """ORB (Rublee et al. 2011): oriented FAST and rotated BRIEF."""

    name, norm = "orb", "hamming"
    defaults = {"nfeatures": 2000, "scaleFactor": 1.2, "nlevels": 8, "edgeThreshold": 31, "fastThreshold": 20}
    factory = staticmethod(cv2.ORB_create)
    default_template_scales = (1.0, 0.5)


@FEATURE_EXTRACTORS.register("kaze")
class Kaze(OpenCvExtractor):
    """KAZE (Alcantarilla et al. 2012): nonlinear scale space, float descriptors.

    OpenCV builds every level of KAZE's scale space at full resolution, and the coarsest octave
    costs most (its diffusion steps grow with the scale), so frames use ``frame_nOctaves`` (3) and
    templates ``nOctaves`` (4): the coarse scales a template needs come from its own 4th octave and
    pyramid levels, while a face 100-130 px wide in the frame gains nothing from a 4th frame octave.
    Chosen on the rotation suite, validation seeds 1 and 2 (six_objects, full grid; max yaw / pitch
    in deg at seed 1; seed 2; median CPU per frame in jobs-1 runs on the loaded shared machine):
    4 octaves on both 46.2 / 43.3; 45.8 / 42.9; 301 ms. 3 on frames, 4 on templates (this)
    45.8 / 44.2; 46.7 / 42.9; 192 ms. 3 on both 45.8 / 41.7; 46.2 / 41.7; 196 ms (coffee pitch 35 ->
    27.5 at seed 1). 3 octaves of 3 layers on both 40.8 / 40.0; 44.6 / 34.2; 149 ms."""

    name, norm = "kaze", "l2"
    defaults = {"threshold": 0.001, "nOctaves": 4, "nOctaveLayers": 4, "extended": False, "upright": False}
    frame_defaults = {"nOctaves": 3}
    factory = staticmethod(cv2.KAZE_create)
    default_template_scales = (1.0, 0.5, 0.25)


def template_detector(extractor):
    """The function that describes templates with ``extractor``: its ``detect_and_compute_template``
    when it has one (built-ins whose frames and templates differ, `OpenCvExtractor`), else its
    ``detect_and_compute``."""
    fn = getattr(extractor, "detect_and_compute_template", None)
    return fn if callable(fn) else extractor.detect_and_compute


class Rescaled:
    """Any extractor run on the image resized by ``scale`` (INTER_AREA), its keypoints mapped
    back to the input's pixels (x = (x' + 0.5) / scale - 0.5, sizes / scale): at 0.5 about a
    quarter of the pixels to describe, for frames and templates alike."""

    def __init__(self, base, scale: float) -> None:
        if not 0 < scale <= 1:
            raise InputError(f"scale must be in (0, 1], got {scale}")
        self.base, self.scale = base, float(scale)
        self.name, self.norm = f"{base.name}_x{scale:g}", base.norm
        self.default_template_scales = getattr(base, "default_template_scales", (1.0,))

    def frame_key(self) -> tuple | None:
        """See `OpenCvExtractor.frame_key`: the scale and the base extractor's key (None if it has none)."""
        base = getattr(self.base, "frame_key", None)
        key = base() if callable(base) else None
        return None if key is None else ("rescaled", self.scale, key)

    def detect_and_compute(self, gray: np.ndarray, mask: np.ndarray | None = None):
        """See `hri.interfaces.FeatureExtractor`."""
        return self._rescaled(self.base.detect_and_compute, gray, mask)

    def detect_and_compute_template(self, gray: np.ndarray, mask: np.ndarray | None = None):
        """Templates: the base extractor's template description (if it has one) on the resized image."""
        return self._rescaled(template_detector(self.base), gray, mask)

    def _rescaled(self, detect, gray: np.ndarray, mask: np.ndarray | None):
        h, w = gray.shape[:2]
        size = (max(1, round(w * self.scale)), max(1, round(h * self.scale)))
        small = cv2.resize(gray, size, interpolation=cv2.INTER_AREA)
        small_mask = None if mask is None else cv2.resize(mask, size, interpolation=cv2.INTER_NEAREST)
        points, sizes, descriptors = detect(small, small_mask)
        sx, sy = size[0] / w, size[1] / h
        points = ((points + np.float32(0.5)) / np.array([sx, sy], np.float32) - np.float32(0.5)).astype(np.float32)
        return points, (sizes / np.float32(sx)).astype(np.float32), descriptors


@FEATURE_EXTRACTORS.register("sift_half")
def sift_half(**params) -> Rescaled:
    """SIFT on frames and templates at half resolution (issue 19, item 2): OpenCV's SIFT doubles
    its input before the first octave, so this keeps SIFT's scales from the input's own
    resolution up and drops the finer ones, at about 0.2-0.4x SIFT's CPU time per frame
    (`python -m hri.perception.benchmark --descriptors sift,sift_half`). It does not keep SIFT's
    envelope: rotation suite, validation seed 1, six_objects, max yaw / pitch 39 / 42 deg
    against SIFT's 50 / 49. The detection mode ``sift_coarse`` (`hri.perception.search`) uses it
    to localise, then SIFT at full resolution around what it found."""
    ext = Rescaled(Sift(**params), 0.5)
    ext.name = "sift_half"
    ext.default_template_scales = (1.0,)  # the figures above are with one level (SIFT's levels not measured here)
    return ext
