"""Any `hri.interfaces.FeatureExtractor` as the detector uses it: `Describer` (use `make_describer`).

A `Describer` wraps one extractor, built-in or a user's, and gives it what Algorithm 1 needs:

- ``describe(gray)``: a frame's `Features`.
- ``describe_template(gray)``: a template's `Features` in full-resolution template pixels.
  Templates larger than ``template_max_side`` px are described on a downscaled copy. Scale
  pyramid (``template_scales``): the size-limited template is described at each relative scale,
  e.g. (1, 0.5, 0.25), and all levels' features are pooled. A face much smaller in the frame than
  the template (a 512 px texture described at 384 px, seen 100-130 px wide) then meets a level
  described at about its own size: AKAZE's and KAZE's nonlinear scale spaces do not bridge a 3-4x
  gap from one level, and ORB and BRISK gain too (measured on MuJoCo renders of the bundled
  scenes; SIFT barely does). Default: the extractor's ``default_template_scales`` attribute, else
  (1,). Border (``template_pad_px``, default 32): each level is described inside a border of its
  mean grey. Detectors drop keypoints whose descriptor support leaves the image (ORB's
  edgeThreshold, AKAZE's and BRISK's pattern radius), which on a 100-150 px level loses most of
  the template, while in a frame the same face lies inside background and keeps them; only
  keypoints on the template itself are kept. An extractor with a ``template_views(gray, level)``
  method (asift) has each padded level described in each of the views it returns for that level
  (asift: all its simulated views on the full-size level, the identity view on smaller ones), and one with a
  ``detect_and_compute_template`` method describes templates with it (kaze: a deeper scale space
  than on frames, `hri.perception.features.Kaze`).

Every array an extractor returns is checked once per call (shapes, dtypes, one descriptor width):
a plugin that breaks the protocol gets one InputError line naming it and what is wrong.

Frames shared between describers (``frame_share``, a `FrameShare`): describers given the same
share describe a frame once per extractor configuration (the extractor's optional
``frame_key()``; e.g. ``sift`` and ``asift`` over the same SIFT, whose frames are plain SIFT), so
several detectors run on one frame, as in the rotation suite, pay for it once.
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

from hri.errors import InputError
from hri.interfaces import FEATURE_EXTRACTORS, FeatureExtractor
from hri.perception.asift import Asift
from hri.perception.features import SURF_MESSAGE, Akaze, Brisk, Features, Kaze, Orb, Rescaled, Sift, template_detector

DESCRIBER_PARAMS = ("template_max_side", "template_scales", "template_pad_px", "frame_share")
"""The `Describer`'s own parameters; every other one goes to the extractor."""


class FrameShare:
    """The extractor outputs of the latest frame, for every `Describer` given this share.

    Keyed by the extractor's ``frame_key()`` (a hashable naming exactly what its
    ``detect_and_compute`` computes; an extractor without one, or returning None, is never
    shared) and by the frame itself: a different image or mask, compared pixel for pixel, starts
    afresh, so the share holds one frame. Each describer gets its own copies of the arrays.
    ``reused_s()``: wall and CPU seconds the first computation of every output served again since
    the last call took (what the reusing calls would have cost), so a caller timing one detector
    can still report its whole cost."""

    def __init__(self) -> None:
        self._gray: np.ndarray | None = None
        self._mask: np.ndarray | None = None
        self._outputs: dict = {}
        self._reused = [0.0, 0.0]

    def get(self, key, gray: np.ndarray, mask: np.ndarray | None, compute):
        """``compute()``'s (points, descriptors) for ``gray`` and ``mask``, computed once per ``key``."""
        if self._gray is None or not (_same(gray, self._gray) and _same(mask, self._mask)):
            self._gray, self._mask, self._outputs = gray.copy(), None if mask is None else mask.copy(), {}
        if key in self._outputs:
            out, wall, cpu = self._outputs[key]
            self._reused[0] += wall
            self._reused[1] += cpu
        else:
            t0, c0 = time.perf_counter(), time.process_time()
            out = compute()
            self._outputs[key] = (out, time.perf_counter() - t0, time.process_time() - c0)
        return tuple(a.copy() for a in out)

    def reused_s(self) -> tuple[float, float]:
        """(wall, CPU) seconds of the outputs served again since the previous call (class docstring)."""
        out, self._reused = tuple(self._reused), [0.0, 0.0]
        return out


def _same(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    if a is None or b is None:
        return a is b
    return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a, b)


class Describer:
    """``extractor`` (an object following `hri.interfaces.FeatureExtractor`) with the template
    pyramid and output checks of the module docstring. ``binary``: Hamming-compared descriptors.
    ``frame_share``: a `FrameShare` to describe frames through, or None."""

    def __init__(self, extractor, template_max_side: int = 384, template_scales: tuple[float, ...] | None = None,
                 template_pad_px: int = 32, frame_share: FrameShare | None = None) -> None:
        self.label = _label(extractor)
        if not isinstance(extractor, FeatureExtractor):
            missing = [a for a in ("name", "norm", "detect_and_compute") if not hasattr(extractor, a)]
            raise InputError(f"{self.label}: not a FeatureExtractor (lacks {', '.join(missing)})")
        if extractor.norm not in ("l2", "hamming"):
            raise InputError(f"{self.label}: norm must be 'l2' or 'hamming', got {extractor.norm!r}")
        if isinstance(template_max_side, bool) or not isinstance(template_max_side, (int, float)) or not template_max_side >= 32:
            raise InputError(f"template_max_side must be >= 32 pixels, got {template_max_side!r}")
        if template_scales is None:
            template_scales = getattr(extractor, "default_template_scales", (1.0,))
        try:
            scales = tuple(sorted({float(x) for x in template_scales}, reverse=True))
        except (TypeError, ValueError):
            raise InputError(f"template_scales must be a list of numbers in (0, 1], got {template_scales!r}") from None
        if not scales or not all(0 < x <= 1 for x in scales):
            raise InputError(f"template_scales must be a non-empty list of numbers in (0, 1], got {template_scales!r}")
        if isinstance(template_pad_px, bool) or not isinstance(template_pad_px, int) or template_pad_px < 0:
            raise InputError(f"template_pad_px must be an integer >= 0, got {template_pad_px!r}")
        if frame_share is not None and not isinstance(frame_share, FrameShare):
            raise InputError(f"frame_share must be a FrameShare or None, got {type(frame_share).__name__}")
        self.extractor = extractor
        self.name = extractor.name
        self.binary = extractor.norm == "hamming"
        self.template_max_side = int(template_max_side)
        self.template_scales = scales
        self.template_pad_px = template_pad_px
        self._dtype = np.uint8 if self.binary else np.float32
        self._dim: int | None = None  # descriptor width, fixed by the first non-empty result
        frame_key = getattr(extractor, "frame_key", None)
        self._frame_key = frame_key() if frame_share is not None and callable(frame_key) else None
        self.frame_share = frame_share if self._frame_key is not None else None

    def describe(self, gray: np.ndarray, mask: np.ndarray | None = None) -> Features:
        """Features of a grey uint8 image (H, W), optionally restricted to ``mask`` (uint8, non-zero = use)."""
        if self.frame_share is None:
            points, descriptors = self._detect(gray, mask)
        else:
            points, descriptors = self.frame_share.get(self._frame_key, gray, mask, lambda: self._detect(gray, mask))
        return Features(points.astype(np.float64), descriptors, self.binary)

    def describe_template(self, gray: np.ndarray) -> Features:
        """Features of a template over the scale pyramid (and views), positions in full-size template
        pixels; for a built-in extractor kept in the on-disk cache (`TemplateCache`)."""
        return _TEMPLATE_CACHE.features(self, gray, self._describe_template)

    def _describe_template(self, gray: np.ndarray) -> Features:
        small, scale = _limit_size(gray, self.template_max_side)
        parts = []
        for img, s in _pyramid(small, self.template_scales):
            parts += self._describe_level(img, s * scale, s)
        parts = [p for p in parts if len(p)] or parts[:1]  # (an empty part keeps the descriptor width)
        return Features(np.vstack([p.xy for p in parts]), np.vstack([p.descriptors for p in parts]), self.binary,
                        np.concatenate([p.level for p in parts]), np.concatenate([p.view for p in parts]))

    def views_per_point(self) -> int:
        """How many descriptors one template point may have (pyramid levels x simulated views)."""
        views = getattr(self.extractor, "views", None)  # asift's: all on the full-size level, the identity on others
        return len(self.template_scales) - 1 + (len(views()) if callable(views) else 1)

    def _describe_level(self, img: np.ndarray, scale: float, level: float) -> list[Features]:
        """Features of one pyramid level ``img`` (the template shrunk by ``scale``), one part per view."""
        pad = self.template_pad_px
        padded = img if pad == 0 else cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_CONSTANT,
                                                         value=float(img.mean()))
        template_views = getattr(self.extractor, "template_views", None)
        views = template_views(padded, level) if callable(template_views) else None
        h, w = img.shape[:2]
        parts = []
        for v, view in enumerate(views or [None]):
            if view is None:
                points, descriptors = self._detect(padded, None, template=True)
                xy, tilt = points.astype(np.float64), 1.0
            else:
                points, descriptors = self._detect(view.image, view.mask, template=True)
                xy, tilt = points.astype(np.float64) @ view.A_inv[:, :2].T + view.A_inv[:, 2], view.tilt
            xy -= pad
            keep = (xy[:, 0] >= -0.5) & (xy[:, 1] >= -0.5) & (xy[:, 0] <= w - 0.5) & (xy[:, 1] <= h - 0.5)
            parts.append(Features((xy[keep] + 0.5) / scale - 0.5, descriptors[keep], self.binary,
                                  np.full(int(keep.sum()), level / tilt), np.full(int(keep.sum()), v)))
        return parts

    def _detect(self, gray: np.ndarray, mask: np.ndarray | None, template: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(points (N, 2) float32, descriptors (N, D)) from the extractor, checked; ``template``:
        with its template description (`hri.perception.features.template_detector`)."""
        out = (template_detector(self.extractor) if template else self.extractor.detect_and_compute)(gray, mask)
        if not isinstance(out, tuple) or len(out) != 3:
            raise InputError(f"{self.label}: detect_and_compute must return a tuple (points, sizes, descriptors), "
                             f"got {type(out).__name__}")
        points, sizes, descriptors = out
        for what, arr in (("points", points), ("sizes", sizes), ("descriptors", descriptors)):
            if not isinstance(arr, np.ndarray):
                raise InputError(f"{self.label}: detect_and_compute returned {what} as {type(arr).__name__}, "
                                 "expected a numpy array")
        if points.ndim != 2 or points.shape[1] != 2 or points.dtype != np.float32:
            raise InputError(f"{self.label}: points must be (N, 2) float32, got {points.shape} {points.dtype}")
        n = len(points)
        if sizes.shape != (n,) or sizes.dtype != np.float32:
            raise InputError(f"{self.label}: sizes must be ({n},) float32 for {n} points, got {sizes.shape} {sizes.dtype}")
        if descriptors.ndim != 2 or len(descriptors) != n or descriptors.dtype != self._dtype:
            raise InputError(f"{self.label}: descriptors must be ({n}, D) {np.dtype(self._dtype).name} for {n} points "
                             f"and norm {self.extractor.norm!r}, got {descriptors.shape} {descriptors.dtype}")
        if n:
            if self._dim is None:
                self._dim = descriptors.shape[1]
            elif descriptors.shape[1] != self._dim:
                raise InputError(f"{self.label}: descriptors are {descriptors.shape[1]} wide, earlier ones {self._dim}")
        return points, np.ascontiguousarray(descriptors)


class TemplateCache:
    """Template `Features` on disk (``<cache dir>/template-features/<key>.npz``, the directory and
    ``HRI_CACHE_DIR=off`` of `hri.verbal.cache`): every worker of every suite describes the same
    templates, asift's six in 3-4 s. Only for the built-in extractors, exactly their classes
    (`_configuration`: their parameters, asift's views and a rescale name the configuration
    completely); the key is the sha256 of that configuration, the describer's own parameters, the template's pixels, the OpenCV and
    numpy versions and the bytes of the code that describes (features.py, asift.py, describe.py),
    so an edited extractor never reads an old entry. Arrays only (``allow_pickle=False``), written
    atomically; an unreadable entry is described again and replaced. A cold and a warm cache give
    the same arrays."""

    def features(self, describer: Describer, gray: np.ndarray, describe) -> Features:
        path = self._path(describer, gray)
        if path is None:
            return describe(gray)
        try:
            with np.load(path, allow_pickle=False) as z:
                return Features(z["xy"], z["descriptors"], describer.binary, z["level"], z["view"])
        except (OSError, ValueError, KeyError):
            pass
        out = describe(gray)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".npz")
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez(f, xy=out.xy, descriptors=out.descriptors, level=out.level, view=out.view)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return out

    @staticmethod
    def _path(describer: Describer, gray: np.ndarray) -> Path | None:
        from hri.verbal import cache

        root = cache.directory()
        config = None if root is None else _configuration(describer.extractor)
        if config is None:  # no cache, or not (only) built-in extractors
            return None
        gray = np.ascontiguousarray(gray)
        inputs = {"extractor": repr(config), "max_side": describer.template_max_side,
                  "scales": describer.template_scales, "pad": describer.template_pad_px,
                  "image": [list(gray.shape), str(gray.dtype), hashlib.sha256(gray.tobytes()).hexdigest()],
                  "cv2": cv2.__version__, "numpy": np.__version__, "code": _code_digest()}
        return root / "template-features" / f"{cache.key('template-features', inputs)}.npz"


def _configuration(extractor):
    """Everything a built-in extractor's template description depends on, or None (any other
    extractor, a subclass or a built-in wrapper over a user's base)."""
    if type(extractor) in (Sift, Akaze, Brisk, Orb, Kaze):
        return type(extractor).__name__, tuple(sorted(extractor.params.items()))
    if type(extractor) in (Rescaled, Asift):
        base = _configuration(extractor.base)
        extra = extractor.scale if isinstance(extractor, Rescaled) else tuple(extractor.views())
        return None if base is None else (type(extractor).__name__, extra, base)
    return None


_TEMPLATE_CACHE = TemplateCache()


@functools.lru_cache(maxsize=1)
def _code_digest() -> str:
    from hri.verbal import cache

    here = Path(__file__).parent
    return cache.file_digest(here / "features.py", here / "asift.py", here / "describe.py")


def make_describer(spec="sift", **params) -> Describer:
    """A `Describer` of ``spec``: a registered name (`hri list`), a ``module:attr`` reference or an
    extractor instance. ``params``: `DESCRIBER_PARAMS` for the `Describer`, the rest for the extractor."""
    own = {k: params.pop(k) for k in DESCRIBER_PARAMS if k in params}
    if isinstance(spec, str) and spec.lower() == "surf" and "surf" not in FEATURE_EXTRACTORS.names():
        raise InputError(SURF_MESSAGE)
    return Describer(FEATURE_EXTRACTORS.create(spec, **params), **own)


def _label(extractor) -> str:
    cls = type(extractor)
    return f"feature extractor {getattr(extractor, 'name', '?')!r} ({cls.__module__}:{cls.__qualname__})"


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
