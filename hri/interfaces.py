"""The pluggable interfaces of the framework and their registries.

Each interface is a `typing.Protocol` (shapes, units and frames in its docstring) with one
`hri.registry.Registry`: the built-ins register through it exactly as third-party packages do
(decorator, or an entry point in the group named below). Build a module with
``REGISTRY.create(name_or_ref_or_instance, **params)``; `hri list` prints every registry.

| interface | registry | entry-point group | call it with |
| --- | --- | --- | --- |
| `FeatureExtractor` | `FEATURE_EXTRACTORS` | `hri.feature_extractors` | `call_feature_extractor` |
| `PoseEstimator` | `POSE_ESTIMATORS` | `hri.pose_estimators` | `call_pose_estimator` |
| `BodyLandmarker` | `BODY_LANDMARKERS` | `hri.body_landmarkers` | `call_body_landmarker` |
| `FaceLandmarker` | `FACE_LANDMARKERS` | `hri.face_landmarkers` | `call_face_landmarker` |
| `CommandParser` | `COMMAND_PARSERS` | `hri.command_parsers` | `call_parser` |
| `SpeechRecognizer` | `SPEECH_RECOGNIZERS` | `hri.speech_recognizers` | `call_recognizer` |

Conventions are the README's: images RGB uint8 (H, W, 3) or grey uint8 (H, W), pixels x right /
y down, OpenCV camera frame, metres, `T_a_b` poses.

The framework calls a module through the ``call_*`` functions below, which check what it
returns against the Protocol: a plugin that returns the wrong type, shape or dtype stops
with one `hri.errors.InputError` line naming the plugin (`Registry.label`) and what is wrong.
"""

from __future__ import annotations

import inspect
from collections.abc import Iterable
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from hri.errors import InputError
from hri.registry import Registry

if TYPE_CHECKING:
    from hri.landmarks.face import FaceLandmarks
    from hri.landmarks.types import BodyKeypoints
    from hri.perception.pose import PlanarPose
    from hri.perception.template import Template
    from hri.verbal.command import ParsedCommand


@runtime_checkable
class FeatureExtractor(Protocol):
    """Keypoints and descriptors of a grey image.

    ``name``: the registered name. ``norm``: ``"l2"`` (float descriptors) or ``"hamming"``
    (binary descriptors packed in uint8 bytes), the distance the matcher uses.
    """

    name: str
    norm: str

    def detect_and_compute(self, gray: np.ndarray, mask: np.ndarray | None = None
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``gray`` (H, W) uint8; ``mask`` (H, W) uint8, non-zero where keypoints may lie.

        Returns ``points`` (N, 2) float32 pixel x, y; ``sizes`` (N,) float32 keypoint diameters in
        pixels; ``descriptors`` (N, D) float32 (norm "l2") or uint8 (norm "hamming").
        """
        ...


@runtime_checkable
class PoseEstimator(Protocol):
    """Planar pose from a homography: ``T_cam_obj`` in the paper's object frame (see README)."""

    name: str
    needs_depth: bool

    def estimate(self, H: np.ndarray, template: "Template", K: np.ndarray | None,
                 depth: np.ndarray | None = None, corners_px: np.ndarray | None = None
                 ) -> tuple["PlanarPose | None", str | None]:
        """``H`` (3, 3) template px -> frame px; ``K`` (3, 3); ``depth`` (H, W) float32 metres, NaN =
        no reading; ``corners_px`` (4, 2) detected corners. Exactly one of (pose, reason) is None."""
        ...


@runtime_checkable
class BodyLandmarker(Protocol):
    """Body joints of every person in an RGB image."""

    def detect(self, rgb: np.ndarray) -> list["BodyKeypoints"]:
        """``rgb`` (H, W, 3) uint8 -> one `BodyKeypoints` (pixels) per person found, possibly none."""
        ...


@runtime_checkable
class FaceLandmarker(Protocol):
    """Face-mesh landmarks (MediaPipe's 478-point topology, iris included) of every face.

    One that tracks faces from frame to frame may also have ``reset()``, forgetting them (a new
    stream); `hri.Pipeline.reset` calls it when there is one."""

    def detect(self, rgb: np.ndarray) -> list["FaceLandmarks"]:
        """``rgb`` (H, W, 3) uint8 -> `FaceLandmarks` (points (478, 3) px) sorted left to right."""
        ...


@runtime_checkable
class CommandParser(Protocol):
    """Command text -> task parameters."""

    def parse(self, text: str) -> "ParsedCommand":
        """Any text (empty gives every slot None) -> `ParsedCommand`."""
        ...


@runtime_checkable
class SpeechRecognizer(Protocol):
    """Audio -> text."""

    def transcribe(self, samples: np.ndarray, rate_hz: int) -> str:
        """``samples`` (N,) float32 mono in [-1, 1] at ``rate_hz`` -> lower-case text ("" if none).

        A recogniser may also take a keyword ``context_words`` (a frozenset of lower-case words the
        speaker is likely to say: the nouns of the objects in view) and favour them where it hesitates
        between hypotheses; `call_recognizer` passes it only to a ``transcribe`` that names it."""
        ...


FEATURE_EXTRACTORS = Registry("feature extractor", "hri.feature_extractors", ("hri.perception.features", "hri.perception.asift"), FeatureExtractor)
POSE_ESTIMATORS = Registry("pose estimator", "hri.pose_estimators", ("hri.perception.pose",), PoseEstimator)
BODY_LANDMARKERS = Registry("body landmarker", "hri.body_landmarkers", ("hri.landmarks.pose",), BodyLandmarker)
FACE_LANDMARKERS = Registry("face landmarker", "hri.face_landmarkers", ("hri.landmarks.face", "hri.landmarks.shipped"),
                            FaceLandmarker)
COMMAND_PARSERS = Registry("command parser", "hri.command_parsers", ("hri.verbal.parser", "hri.verbal.rules"), CommandParser)
SPEECH_RECOGNIZERS = Registry("speech recognizer", "hri.speech_recognizers", ("hri.verbal.speech",), SpeechRecognizer)

REGISTRIES: dict[str, Registry] = {
    "feature_extractors": FEATURE_EXTRACTORS,
    "pose_estimators": POSE_ESTIMATORS,
    "body_landmarkers": BODY_LANDMARKERS,
    "face_landmarkers": FACE_LANDMARKERS,
    "command_parsers": COMMAND_PARSERS,
    "speech_recognizers": SPEECH_RECOGNIZERS,
}


# ---- output checks at the point where the framework calls a module ------------------------------


def call_feature_extractor(extractor, gray: np.ndarray, mask: np.ndarray | None = None,
                           registry: Registry = FEATURE_EXTRACTORS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``extractor.detect_and_compute(gray, mask)`` as (points, sizes, descriptors), checked against
    `FeatureExtractor` (shapes, dtypes, the dtype its ``norm`` needs)."""
    out = _call(registry, extractor, "detect_and_compute", gray, mask)
    who = registry.label(extractor)
    norm = getattr(extractor, "norm", None)
    if norm not in ("l2", "hamming"):
        raise InputError(f"{who}: norm is {norm!r}, expected 'l2' or 'hamming'")
    if not isinstance(out, tuple) or len(out) != 3:
        raise InputError(f"{who}: detect_and_compute returned {_what(out)}, expected (points, sizes, descriptors)")
    points, sizes, desc = out
    for label, arr in (("points", points), ("sizes", sizes), ("descriptors", desc)):
        if not isinstance(arr, np.ndarray):
            raise InputError(f"{who}: detect_and_compute returned {label} as {_what(arr)}, expected a numpy array")
    n = len(points)
    if points.shape != (n, 2) or points.dtype != np.float32:
        raise InputError(f"{who}: points must be (N, 2) float32, got {points.shape} {points.dtype}")
    if sizes.shape != (n,) or sizes.dtype != np.float32:
        raise InputError(f"{who}: sizes must be ({n},) float32 like points, got {sizes.shape} {sizes.dtype}")
    want = np.float32 if norm == "l2" else np.uint8
    if desc.ndim != 2 or desc.shape[0] != n or desc.dtype != want:
        raise InputError(f"{who}: descriptors must be ({n}, D) {np.dtype(want)} for norm {norm!r}, "
                         f"got {desc.shape} {desc.dtype}")
    if not np.all(np.isfinite(points)):
        raise InputError(f"{who}: points are not all finite")
    return points, sizes, desc


def call_pose_estimator(estimator, H: np.ndarray, template: "Template", K: np.ndarray | None,
                        depth: np.ndarray | None = None, corners_px: np.ndarray | None = None,
                        registry: Registry = POSE_ESTIMATORS) -> tuple["PlanarPose | None", str | None]:
    """``estimator.estimate(...)`` as (pose, reason), checked: exactly one is None, the pose a
    `PlanarPose` with a finite rigid 4x4 ``T_cam_obj``, the reason a string."""
    from hri.perception.pose import PlanarPose

    out = _call(registry, estimator, "estimate", H, template, K, depth, corners_px)
    who = registry.label(estimator)
    if not isinstance(out, tuple) or len(out) != 2:
        raise InputError(f"{who}: estimate returned {_what(out)}, expected (pose, reason)")
    pose, reason = out
    if (pose is None) == (reason is None):
        raise InputError(f"{who}: estimate must return exactly one of pose and reason, got ({_what(pose)}, {_what(reason)})")
    if reason is not None and not isinstance(reason, str):
        raise InputError(f"{who}: the reason must be a string, got {_what(reason)}")
    if pose is not None:
        T = getattr(pose, "T_cam_obj", None)
        if not isinstance(pose, PlanarPose) or not isinstance(T, np.ndarray) or T.shape != (4, 4):
            raise InputError(f"{who}: estimate returned {_what(pose)}, expected a PlanarPose with a (4, 4) T_cam_obj")
        R = T[:3, :3]
        if not np.all(np.isfinite(T)) or not np.allclose(R @ R.T, np.eye(3), atol=1e-6) or not np.allclose(T[3], [0, 0, 0, 1]):
            raise InputError(f"{who}: T_cam_obj is not a finite rigid transform")
    return pose, reason


def call_body_landmarker(landmarker, rgb: np.ndarray, registry: Registry = BODY_LANDMARKERS) -> list["BodyKeypoints"]:
    """``landmarker.detect(rgb)``, checked to be a list of `BodyKeypoints` with finite pixels and
    visibilities in [0, 1]."""
    from hri.landmarks.types import BodyKeypoints, Keypoint

    out = _call(registry, landmarker, "detect", rgb)
    who = registry.label(landmarker)
    if not isinstance(out, (list, tuple)):
        raise InputError(f"{who}: detect returned {_what(out)}, expected a list of BodyKeypoints")
    for i, body in enumerate(out):
        if not isinstance(body, BodyKeypoints):
            raise InputError(f"{who}: detect returned {_what(body)} at [{i}], expected hri.landmarks.BodyKeypoints")
        for name in body.names() + ("left_index", "right_index"):
            kp = getattr(body, name)
            if kp is None and name.endswith("_index"):
                continue
            if not isinstance(kp, Keypoint):
                raise InputError(f"{who}: body [{i}] {name} is {_what(kp)}, expected a Keypoint")
            if not (np.isfinite(kp.x_px) and np.isfinite(kp.y_px) and 0.0 <= kp.visibility <= 1.0):
                raise InputError(f"{who}: body [{i}] {name} is {kp}: pixels must be finite, visibility in [0, 1]")
    return list(out)


def call_face_landmarker(landmarker, rgb: np.ndarray, registry: Registry = FACE_LANDMARKERS) -> list["FaceLandmarks"]:
    """``landmarker.detect(rgb)``, checked to be `FaceLandmarks` with (478, 3) float points, and
    sorted left to right."""
    from hri.landmarks.face import N_WITH_IRIS, FaceLandmarks

    out = _call(registry, landmarker, "detect", rgb)
    who = registry.label(landmarker)
    if not isinstance(out, (list, tuple)):
        raise InputError(f"{who}: detect returned {_what(out)}, expected a list of FaceLandmarks")
    for i, face in enumerate(out):
        if not isinstance(face, FaceLandmarks):
            raise InputError(f"{who}: detect returned {_what(face)} at [{i}], expected hri.landmarks.face.FaceLandmarks")
        pts = face.points_px
        if (not isinstance(pts, np.ndarray) or pts.shape != (N_WITH_IRIS, 3)
                or not np.issubdtype(pts.dtype, np.floating)):
            got = f"{pts.shape} {pts.dtype}" if isinstance(pts, np.ndarray) else _what(pts)
            raise InputError(f"{who}: face [{i}] points_px must be ({N_WITH_IRIS}, 3) float, got {got}")
        if not np.all(np.isfinite(pts[:, :2])):
            raise InputError(f"{who}: face [{i}] points_px are not all finite")
    return sorted(out, key=lambda f: f.center_px[0])


def call_parser(parser, text: str, registry: Registry = COMMAND_PARSERS) -> "ParsedCommand":
    """``parser.parse(text)``, checked to be a `ParsedCommand` whose slots are strings or None."""
    from dataclasses import fields

    from hri.verbal.command import ParsedCommand

    out = _call(registry, parser, "parse", text)
    who = registry.label(parser)
    if not isinstance(out, ParsedCommand):
        raise InputError(f"{who}: parse returned {_what(out)}, expected hri.verbal.command.ParsedCommand")
    for f in fields(out):
        value = getattr(out, f.name)
        if value is not None and not isinstance(value, str):
            raise InputError(f"{who}: parse returned {f.name}={value!r}, expected a string or None")
    return out


def call_recognizer(recognizer, samples: np.ndarray, rate_hz: int, context_words: Iterable[str] = (),
                    registry: Registry = SPEECH_RECOGNIZERS) -> str:
    """``recognizer.transcribe(samples, rate_hz)``, checked to be a string; with ``context_words``
    (`SpeechRecognizer`) as the keyword of that name when given and ``transcribe`` takes it."""
    words = frozenset(w.lower() for w in context_words)
    extra = {"context_words": words} if words and _takes(getattr(recognizer, "transcribe", None), "context_words") else {}
    out = _call(registry, recognizer, "transcribe", samples, rate_hz, **extra)
    if not isinstance(out, str):
        raise InputError(f"{registry.label(recognizer)}: transcribe returned {_what(out)}, expected a string")
    return out


def _call(registry: Registry, module, method: str, *args, **kwargs):
    """``module.method(*args, **kwargs)``; a missing method, or an exception raised by a module from
    outside `hri`, becomes one InputError line naming the module."""
    fn = getattr(module, method, None)
    if not callable(fn):
        raise InputError(f"{registry.label(module)}: {_what(module)} has no method {method}() "
                         f"(not a {registry.kind})")
    if type(module).__module__.split(".")[0] == "hri":
        return fn(*args, **kwargs)
    try:
        return fn(*args, **kwargs)
    except InputError as err:
        raise InputError(f"{registry.label(module)}: {err}") from None
    except Exception as err:  # third-party code: one line naming the plugin
        raise InputError(f"{registry.label(module)}: {method} raised {type(err).__name__}: {err}") from None


def _takes(fn, keyword: str) -> bool:
    """Whether the callable ``fn`` has a parameter named ``keyword`` (False for no callable or no signature)."""
    try:
        return callable(fn) and keyword in inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return False


def _what(value) -> str:
    """A short description of a wrong value: its type, and shape and dtype for arrays."""
    if isinstance(value, np.ndarray):
        return f"an array {value.shape} {value.dtype}"
    return f"a {type(value).__module__}.{type(value).__qualname__}".replace("builtins.", "")
