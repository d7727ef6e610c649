"""The modules the suites score, chosen with ``hri eval --set KEY=NAME`` from `hri.interfaces`' registries.

| key | interface | default | suites |
| --- | --- | --- | --- |
| ``body_landmarker`` | `BodyLandmarker` | mediapipe | pointing, fusion |
| ``face_landmarker`` | `FaceLandmarker` | mediapipe_shipped | gaze, uoi, fusion |
| ``parser`` | `CommandParser` | bilstm | verbal, fusion |
| ``speech`` | `SpeechRecognizer` | pocketsphinx | verbal, fusion |
| ``pose`` | `PoseEstimator` | paper | rotation (scored beside paper, ippe, depth_plane), multi_object |

NAME is a registered name (`hri list`: built-ins and plugins' entry points) or ``module:attr``.
The default module is built with the suite's own parameters (e.g. the shipped face mesh,
`hri.landmarks.shipped`, for the people in view); another module is built without parameters
(``--set face_landmarker=mediapipe``: face mesh in image mode, without the shipped second looks).
``--set KEY_params='{...}'`` (JSON) adds keyword parameters either way. Use `module` for a module
held by the worker's context, `build` for a fresh one, `check_choices` (the runner, before any case)
to stop a bad choice with one line before a row is written.
"""

from __future__ import annotations

import json
from typing import Any

from evaluation.context import Context
from evaluation.suite import SuiteOptions
from hri.errors import InputError
from hri.interfaces import BODY_LANDMARKERS, COMMAND_PARSERS, FACE_LANDMARKERS, POSE_ESTIMATORS, SPEECH_RECOGNIZERS

REGISTRIES = {"body_landmarker": BODY_LANDMARKERS, "face_landmarker": FACE_LANDMARKERS,
              "parser": COMMAND_PARSERS, "speech": SPEECH_RECOGNIZERS, "pose": POSE_ESTIMATORS}
DEFAULTS = {"body_landmarker": "mediapipe", "face_landmarker": "mediapipe_shipped", "parser": "bilstm", "speech": "pocketsphinx",
            "pose": "paper"}


def chosen(options: SuiteOptions, key: str) -> str:
    """The module name ``--set key=NAME`` chose, else the default."""
    name = options.extra.get(key, DEFAULTS[key])
    if not isinstance(name, str) or not name:
        raise InputError(f"--set {key}={name!r}: expected a {REGISTRIES[key].kind} name (`hri list`) or module:attr")
    return name


def _params(options: SuiteOptions, key: str, builtin: dict[str, Any]) -> dict[str, Any]:
    extra = options.extra.get(f"{key}_params", {})
    if not isinstance(extra, dict):
        raise InputError(f"--set {key}_params={extra!r}: expected a JSON object of keyword parameters")
    return {**(builtin if chosen(options, key) == DEFAULTS[key] else {}), **extra}


def build(options: SuiteOptions, key: str, **builtin_params) -> Any:
    """A new instance of the chosen ``key`` module (the caller closes it, `close`)."""
    return REGISTRIES[key].create(chosen(options, key), **_params(options, key, builtin_params))


def module(ctx: Context, key: str, **builtin_params) -> Any:
    """The chosen ``key`` module, built once per worker context (keyed on name and parameters)."""
    name, params = chosen(ctx.options, key), _params(ctx.options, key, builtin_params)
    return ctx.memo(("module", key, name, json.dumps(params, sort_keys=True, default=str)),
                    lambda: REGISTRIES[key].create(name, **params))


def name(options: SuiteOptions, key: str) -> str:
    """The chosen module's name as rows and summaries record it."""
    return chosen(options, key)


def close(module_: Any) -> None:
    """``module_.close()`` when it has one (MediaPipe graphs do; a plugin need not)."""
    fn = getattr(module_, "close", None)
    if callable(fn):
        fn()


def check_choices(options: SuiteOptions) -> None:
    """Every ``--set`` module choice names a module that imports (InputError, one line, otherwise)."""
    for key, registry in REGISTRIES.items():
        if key in options.extra or f"{key}_params" in options.extra:
            _params(options, key, {})
            registry.factory(chosen(options, key))


def parse_all(parser: Any, texts: list[str]) -> list:
    """Parsed commands of ``texts``: batched by the built-in parsers' ``parse_many``, else one
    `hri.interfaces.call_parser` each (which checks a plugin's output)."""
    from hri.interfaces import call_parser

    if type(parser).__module__.split(".")[0] == "hri" and hasattr(parser, "parse_many"):
        return parser.parse_many(texts)
    return [call_parser(parser, t) for t in texts]
