"""`ObjectDetector`: Algorithm 1 end to end on one RGB(-D) frame.

Templates are described once at construction (and the matching index built once); each call
describes the frame once for all objects, matches, fits a homography per template, checks it and
estimates the pose. The detector keeps no state between calls: reuse one across frames.

``second_look="clahe:2"`` (a `Look`: an `hri.landmarks.contrast.Enhancement`, optionally with an
enlargement, ``"clahe:2@1.5"``; or several tried in turn): when a template is not found, the frame
is contrast-normalised (and enlarged) and described, matched and fitted again for the templates
not found (`ObjectDetector.run`); a frame where every template was found costs nothing more, and
its detections are exactly the first look's. `hri.perception.search.SECOND_LOOK` is the looks chosen
on the fusion suite's development frames (mode ``sift_look``).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from hri.errors import InputError
from hri.interfaces import POSE_ESTIMATORS, PoseEstimator
from hri.landmarks.contrast import Enhancement
from hri.perception.depth_regions import DepthRegions
from hri.perception.describe import make_describer
from hri.perception.homography import HomographyEstimator
from hri.perception.matching import FeatureMatcher, parallel_map
from hri.perception.memory import keep_heap
from hri.perception.pose import PlanarPose
from hri.perception.search import SEARCHES, CoarseToFine, describe_regions
from hri.perception.template import Template, as_rgb_image

_MATCHER_PARAMS = {"ratio", "knn", "same_point_px", "flann_trees", "flann_checks", "binary_index", "seed", "float_index",
                   "flann_branching"}
_HOMOGRAPHY_PARAMS = {
    "homography_method": "method",
    "reproj_threshold_px": "reproj_threshold_px",
    "min_matches": "min_matches",
    "min_inliers": "min_inliers",
    "min_inlier_ratio": "min_inlier_ratio",
    "min_area_px": "min_area_px",
    "max_iters": "max_iters",
    "confidence": "confidence",
    "refine": "refine",
    "ecc_iterations": "ecc_iterations",
    "ecc_max_shift_px": "ecc_max_shift_px",
}


@dataclass(frozen=True)
class Look:
    """One more look at a frame: ``enhancement`` (`hri.landmarks.contrast.Enhancement`) applied,
    then the frame enlarged ``scale`` times (bicubic; 1 = as is) before it is described; the
    keypoints are mapped back to frame pixels. An enlarged look describes the whole frame (not the
    detector's search regions): small, dim objects give SIFT too few keypoints at their own size."""

    enhancement: Enhancement
    scale: float = 1.0

    def __post_init__(self):
        if not (isinstance(self.scale, (int, float)) and 1.0 <= self.scale <= MAX_LOOK_SCALE):
            raise InputError(f"second look scale must be in [1, {MAX_LOOK_SCALE:g}], got {self.scale!r}")

    @classmethod
    def parse(cls, spec) -> Look:
        """``"clahe:2"``, ``"clahe:2@1.5"`` (enhancement @ scale), an Enhancement or a Look."""
        if isinstance(spec, (Look, Enhancement)):
            return spec if isinstance(spec, Look) else cls(spec)
        if not isinstance(spec, str):
            raise InputError(f"second look {spec!r}: expected KIND:AMOUNT[@SCALE], e.g. clahe:2 or clahe:2@1.5")
        enhancement, sep, scale = spec.partition("@")
        try:
            value = float(scale) if sep else 1.0
        except ValueError:
            raise InputError(f"second look {spec!r}: the scale after @ must be a number") from None
        return cls(Enhancement.parse(enhancement), value)

    def apply(self, rgb: np.ndarray) -> np.ndarray:
        """The enhanced grey frame at its own size (uint8 (H, W))."""
        return cv2.cvtColor(self.enhancement.apply(rgb), cv2.COLOR_RGB2GRAY)

    def __str__(self) -> str:
        return str(self.enhancement) + (f"@{self.scale:g}" if self.scale != 1 else "")


MAX_LOOK_SCALE = 3.0  # a bound on the cost (9x the pixels to describe), not tuned


@dataclass
class Detection:
    """One detected template. ``corners_px`` (4, 2) TL, TR, BR, BL in frame pixels; ``inliers``
    and ``matches`` (good matches after the ratio test); ``homography`` (3, 3) template px ->
    frame px; ``pose`` or None with ``pose_reason``; ``second_look``: found only on the
    contrast-normalised frame (``ObjectDetector(second_look=...)``)."""

    name: str
    corners_px: np.ndarray
    inliers: int
    matches: int
    homography: np.ndarray
    pose: PlanarPose | None
    pose_reason: str | None
    second_look: bool = False


@dataclass
class Rejection:
    """A template that was not detected, and why."""

    name: str
    reason: str


@dataclass
class DetectionResult:
    """Detections, rejections and wall-clock milliseconds per stage (features, matching,
    homography, pose, total; second_look when it ran: enhancing, describing, matching and fitting
    the frame again)."""

    detections: list[Detection] = field(default_factory=list)
    rejected: list[Rejection] = field(default_factory=list)
    timings_ms: dict[str, float] = field(default_factory=dict)


def validate_K(K) -> np.ndarray:
    """K as a float (3, 3) array; InputError unless it is a finite pinhole matrix."""
    try:
        K = np.asarray(K, dtype=float)
    except (TypeError, ValueError):
        raise InputError("K must be a 3x3 matrix of numbers") from None
    if K.shape != (3, 3) or not np.all(np.isfinite(K)):
        raise InputError(f"K must be a finite 3x3 matrix, got shape {K.shape}")
    if K[0, 0] <= 0 or K[1, 1] <= 0 or not np.allclose(K[2], [0, 0, 1]) or K[1, 0] != 0:
        raise InputError("K must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0")
    return K


def validate_depth(depth, shape: tuple[int, int]) -> np.ndarray:
    """Depth as float32 (H, W) metres matching the RGB size; non-positive values become NaN."""
    depth = np.asarray(depth)
    if depth.ndim != 2 or not np.issubdtype(depth.dtype, np.floating):
        raise InputError(
            f"depth must be a float (H, W) array in metres, got shape {depth.shape} dtype {depth.dtype} "
            "(convert uint16 millimetres with depth / 1000)"
        )
    if depth.shape != tuple(shape):
        raise InputError(f"depth size {depth.shape[1]}x{depth.shape[0]} does not match the RGB size {shape[1]}x{shape[0]}")
    if depth.dtype == np.float32 and not (depth <= 0).any():  # NaN compares false: a hole, not a bad value
        return depth  # already metres with NaN holes: no copy
    bad = ~(depth > 0)
    depth = depth.astype(np.float32, copy=True)
    depth[bad] = np.nan
    return depth


class ObjectDetector:
    """Detects planar templates in RGB(-D) frames and estimates their poses.

    ``descriptor``: a registered feature extractor (sift, akaze, brisk, orb, kaze, asift or a
    plugin's; `hri list`), a ``module:attr`` reference or an instance following
    `hri.interfaces.FeatureExtractor`. ``matcher``: shared or per_template
    (`hri.perception.matching`). ``pose``: a registered pose estimator (paper, ippe, depth_plane
    or a plugin's, `hri.perception.pose`), a ``module:attr`` reference, an instance following
    `hri.interfaces.PoseEstimator`, or None for detection only.
    ``feature_params``: the extractor's parameters (OpenCV's for the built-ins; asift: ``base``,
    ``tilts``, ``rotation_step_deg``) plus the template pyramid's ``template_max_side``,
    ``template_scales`` and ``template_pad_px`` (`hri.perception.describe`); ``pose_params``:
    the estimator's parameters. ``search``: ``"full"`` (describe the whole frame),
    ``"coarse_to_fine"`` (find the templates at reduced resolution first, then describe the frame
    only around what was found; `hri.perception.search`) or ``"depth_roi"`` (describe only the
    depth patches of a template's size; `hri.perception.depth_regions`); their parameters in
    ``search_params``. ``second_look``: None (default), a `Look` (``"clahe:2"``, ``"gamma:0.5"``,
    ``"clahe:2@1.5"`` enlarged 1.5 times, an `hri.landmarks.contrast.Enhancement`) or a sequence of
    them, with each of which in turn the frame is looked at once more for the templates not found
    yet (module docstring).
    Other keyword parameters: matcher (ratio, knn, same_point_px, flann_trees, flann_checks,
    binary_index, float_index, flann_branching, seed; `hri.perception.matching`) and homography
    (homography_method, reproj_threshold_px, min_matches, min_inliers, min_inlier_ratio,
    min_area_px, max_iters, confidence, refine=None|"ecc", ecc_iterations, ecc_max_shift_px;
    see `hri.perception.homography`).
    """

    def __init__(
        self,
        templates: list[Template],
        descriptor="sift",
        matcher: str = "shared",
        pose="paper",
        *,
        feature_params: dict | None = None,
        pose_params: dict | None = None,
        search: str = "full",
        search_params: dict | None = None,
        second_look: str | Look | Enhancement | Sequence[str | Look | Enhancement] | None = None,
        **params,
    ) -> None:
        templates = list(templates)
        if not templates:
            raise InputError("ObjectDetector needs at least one template")
        names = [t.name for t in templates]
        if len(set(names)) != len(names):
            raise InputError(f"template names must be unique, got {names}")
        unknown = set(params) - _MATCHER_PARAMS - set(_HOMOGRAPHY_PARAMS)
        if unknown:
            known = sorted(_MATCHER_PARAMS | set(_HOMOGRAPHY_PARAMS))
            raise InputError(f"unknown detector parameter(s) {sorted(unknown)}; known: {known}")
        keep_heap()  # frames' temporaries reused, not page-faulted in afresh (`hri.perception.memory`)
        self.templates = templates
        looks = [] if second_look is None else [second_look] if isinstance(second_look, (str, Look, Enhancement)) else second_look
        try:
            self.second_look = tuple(Look.parse(look) for look in looks)
        except TypeError:
            raise InputError(f"second_look must be a look such as 'clahe:2' or 'clahe:2@1.5', or a list of them, got {second_look!r}") from None
        self.features = make_describer(descriptor, **(feature_params or {}))
        self.descriptor = self.features.name
        self.matcher = FeatureMatcher(matcher, **{k: v for k, v in params.items() if k in _MATCHER_PARAMS})
        self.homography = HomographyEstimator(**{_HOMOGRAPHY_PARAMS[k]: v for k, v in params.items() if k in _HOMOGRAPHY_PARAMS})
        self.pose_estimator = None if pose is None else _pose_estimator(pose, pose_params or {})
        self.template_features = [self.features.describe_template(t.gray) for t in templates]
        self.matcher.fit(self.template_features, views_per_point=self.features.views_per_point())
        if search not in SEARCHES:
            raise InputError(f"unknown search {search!r}; choose one of: {', '.join(SEARCHES)}")
        if search == "full" and search_params:
            raise InputError("search_params need search='coarse_to_fine' or 'depth_roi'")
        self.search = search
        if search == "coarse_to_fine":
            self.regions = CoarseToFine(ObjectDetector, templates, self.features.extractor, matcher, **(search_params or {}))
        else:
            self.regions = DepthRegions(templates, **(search_params or {})) if search == "depth_roi" else None

    def run(self, rgb: np.ndarray, depth: np.ndarray | None = None, K: np.ndarray | None = None) -> DetectionResult:
        """Detections in one frame: RGB uint8 (H, W, 3), depth float32 (H, W) metres (NaN = none),
        K (3, 3). Templates found with an implausible or unsupported homography go to
        ``rejected``; a detection whose pose cannot be computed has ``pose`` None and a reason.
        With ``second_look``, the templates the first look rejected are searched once more in the
        enhanced frame; those still not found keep the first look's reason and the second's."""
        t0 = time.perf_counter()
        rgb = as_rgb_image(rgb, "rgb frame")
        K = None if K is None else validate_K(K)
        depth = None if depth is None else validate_depth(depth, rgb.shape[:2])
        result = DetectionResult()
        found, rejected, timings = self._look(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY), depth, K, range(len(self.templates)), t0)
        t = time.perf_counter()
        for look in self.second_look:
            if not rejected:
                break
            again, still, _ = self._look(look.apply(rgb), depth, K, sorted(rejected), t, look.scale)
            found.update({i: (hom, True) for i, (hom, _) in again.items()})
            rejected = {i: f"{rejected[i]}; second look ({look}): {still[i]}" for i in still}
            timings["second_look"] = 1000 * (time.perf_counter() - t)
        t3 = time.perf_counter()
        for i in range(len(self.templates)):
            template = self.templates[i]
            if i in rejected:
                result.rejected.append(Rejection(template.name, rejected[i]))
            if i not in found:
                continue
            hom, second = found[i]
            if self.pose_estimator is None:
                pose, reason = None, "pose estimation disabled"
            else:
                pose, reason = _checked_pose(self.pose_estimator,
                                             self.pose_estimator.estimate(hom.H, template, K, depth, hom.corners_px))
            result.detections.append(Detection(template.name, hom.corners_px, hom.inliers, hom.matches, hom.H, pose, reason,
                                               second))
        t4 = time.perf_counter()
        result.timings_ms = {**timings, "pose": 1000 * (t4 - t3), "total": 1000 * (t4 - t0)}
        return result

    def _look(self, gray: np.ndarray, depth, K, indices, t0: float, scale: float = 1.0
              ) -> tuple[dict, dict[int, str], dict[str, float]]:
        """One look at a grey frame for the templates at ``indices``: describe (the search's
        regions; the whole frame enlarged ``scale`` times when it is not 1), match, fit and check a
        homography each. Returns ({index: (homography, False)} found, {index: reason} rejected,
        milliseconds of features (since ``t0``, a `time.perf_counter` reading), matching and
        homography)."""
        boxes = None if self.regions is None or scale != 1 else self.regions.boxes(gray, depth, K)  # None: the whole frame
        if scale != 1:
            big = self.features.describe(cv2.resize(gray, None, fx=scale, fy=scale, interpolation=cv2.INTER_CUBIC))
            frame = dataclasses.replace(big, xy=big.xy / scale)
        elif boxes is None or (not boxes and self.regions.params["fallback"]):
            frame = self.features.describe(gray)
        else:
            frame = describe_regions(self.features, gray, boxes, self.template_features[0].descriptors.shape[1])
        t1 = time.perf_counter()
        all_matches = self.matcher.match(frame)
        t2 = time.perf_counter()
        indices = list(indices)

        def fit(i):
            template, feats, m = self.templates[i], self.template_features[i], all_matches[i]

            def estimate(sel):
                return self.homography.estimate(feats.xy[m.template_idx[sel]], frame.xy[m.frame_idx[sel]],
                                                template.corners_px, template.gray, gray)

            # asift: the base extractor's own matches first, all views' when that fit is rejected
            # (`hri.perception.matching`, simulated views), so it detects whatever its base detects
            if m.identity is not None and not m.identity.all():
                own = estimate(m.identity)
                if own.reason is None:
                    return own
            return estimate(slice(None))

        # One RANSAC per template, in parallel threads (OpenCV releases the GIL; the same results).
        homs = parallel_map(fit, indices)
        found = {i: (hom, False) for i, hom in zip(indices, homs) if hom.reason is None}
        rejected = {i: hom.reason for i, hom in zip(indices, homs) if hom.reason is not None}
        t3 = time.perf_counter()
        return found, rejected, {"features": 1000 * (t1 - t0), "matching": 1000 * (t2 - t1), "homography": 1000 * (t3 - t2)}

    def detect(self, rgb: np.ndarray, depth: np.ndarray | None = None, K: np.ndarray | None = None) -> list[Detection]:
        """``run(rgb, depth, K).detections``."""
        return self.run(rgb, depth, K).detections


def _pose_estimator(spec, params: dict):
    """A pose estimator from a registered name, a ``module:attr`` reference or an instance."""
    estimator = POSE_ESTIMATORS.create(spec, **params)
    if not isinstance(estimator, PoseEstimator):
        missing = [a for a in ("name", "needs_depth", "estimate") if not hasattr(estimator, a)]
        raise InputError(f"{_label(estimator)}: not a PoseEstimator (lacks {', '.join(missing)})")
    return estimator


def _checked_pose(estimator, out) -> tuple[PlanarPose | None, str | None]:
    """``estimate``'s (pose, reason), or InputError naming the estimator when it breaks the protocol."""
    if not isinstance(out, tuple) or len(out) != 2:
        raise InputError(f"{_label(estimator)}: estimate must return (pose, reason), got {type(out).__name__}")
    pose, reason = out
    if (pose is None) == (reason is None):
        raise InputError(f"{_label(estimator)}: estimate must return exactly one of pose and reason, got "
                         f"({type(pose).__name__}, {type(reason).__name__})")
    if pose is not None:
        T = getattr(pose, "T_cam_obj", None)
        if not isinstance(T, np.ndarray) or T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise InputError(f"{_label(estimator)}: pose.T_cam_obj must be a finite (4, 4) array, got "
                             f"{getattr(T, 'shape', type(T).__name__)}")
    return pose, reason


def _label(estimator) -> str:
    cls = type(estimator)
    return f"pose estimator {getattr(estimator, 'name', '?')!r} ({cls.__module__}:{cls.__qualname__})"
