"""Scoring planar detections against rendered ground truth, shared by the rotation and
multi_object suites: templates from scene objects, per-detection scores.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from evaluation import metrics
from hri.errors import InputError

RECOGNISED_CORNER_PX = 5.0  # issue 4: recognised = right object, mean corner error <= 5 px

def scene_paths(options_scenes: tuple[Path, ...], default: str) -> list[Path]:
    """The user's scene files, or the bundled scene `default`."""
    if options_scenes:
        return [Path(p) for p in options_scenes]
    from scenes import bundled_scene

    return [Path(bundled_scene(default))]


def load(path: Path):
    """The Scene in `path` (SceneError on a bad file), parsed once per process for each version of
    the file (the cache key holds its modification time and size, so an edited file is re-read)."""
    path = Path(path)
    try:
        stat = path.stat()
    except OSError:
        stat = None
    return _load(str(path), None if stat is None else (stat.st_mtime_ns, stat.st_size))


@lru_cache(maxsize=64)
def _load(path: str, version: tuple | None):
    from sim.scene_file import load_scene

    return load_scene(Path(path))


def park_pose(world, index: int) -> np.ndarray:
    """T_world_obj far behind the camera (out of view) for the scene's object number `index`."""
    T = world.T_world_cam() @ np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -20.0], [0, 0, 0, 1]], float)
    T[:3, 3] += T[:3, 0] * 2.0 * index
    return T


def templates_for(scene_objects) -> list:
    """hri.perception Templates of scene objects (their texture and physical face size)."""
    from hri.perception import Template

    return [Template.from_file(o.name, o.texture, o.width_m, o.height_m) for o in scene_objects]


def pose_scores(T_est: np.ndarray | None, truth, K: np.ndarray, thickness_m: float) -> dict:
    """Rotation (deg), translation (mm), MSSD (mm) and MSPD (px) of an estimated T_cam_obj against
    an ObjectTruth; NaN everywhere when there is no estimate. The model is the box's 8 corners."""
    if T_est is None:
        return {"rot_err_deg": math.nan, "trans_err_mm": math.nan, "mssd_mm": math.nan, "mspd_px": math.nan}
    T_gt = np.asarray(truth.T_cam_obj, dtype=float)
    model = metrics.box_model_points(truth.width_m, truth.height_m, thickness_m)
    return {
        "rot_err_deg": metrics.rotation_error_deg(T_est, T_gt),
        "trans_err_mm": metrics.translation_error_mm(T_est, T_gt),
        "mssd_mm": metrics.mssd_mm(T_est, T_gt, model),
        "mspd_px": metrics.mspd_px(T_est, T_gt, model, K),
    }


def corner_error(detection, truth) -> float:
    """Mean corner error (px) of a detection against the object's ground-truth corners."""
    return metrics.mean_corner_error_px(detection.corners_px, truth.corners_px)


def finite(values) -> np.ndarray:
    """The finite floats among `values` (None and NaN dropped)."""
    arr = np.array([np.nan if v is None else float(v) for v in values], dtype=float)
    return arr[np.isfinite(arr)]


def median(values) -> float:
    """Median of the finite values, NaN when there are none."""
    arr = finite(values)
    return float(np.median(arr)) if arr.size else math.nan


def int_option(extra: dict, key: str, default, minimum: int = 1) -> int | None:
    """An integer suite option from --set (InputError if not an integer >= minimum)."""
    value = extra.get(key, default)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise InputError(f"--set {key}={value!r}: must be an integer >= {minimum}")
    return value


def int_list_option(extra: dict, key: str, default, minimum: int = 0, maximum: int | None = None) -> tuple[int, ...]:
    """A list-of-integers suite option from --set, sorted and deduplicated (InputError if malformed)."""
    value = extra.get(key, default)
    ok = isinstance(value, (list, tuple)) and value and all(
        isinstance(v, int) and not isinstance(v, bool) and v >= minimum and (maximum is None or v <= maximum)
        for v in value)
    if not ok:
        bounds = f">= {minimum}" + ("" if maximum is None else f" and <= {maximum}")
        raise InputError(f"--set {key}={value!r}: must be a non-empty list of integers {bounds}")
    return tuple(sorted(set(value)))
