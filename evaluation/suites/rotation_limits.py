"""The rotation suite's limits (paper Table 1): the maximum out-of-plane angle per series, per
object and its worst object, the margin over SIFT, and the limit search that finds them from fewer
frames (`evaluation.suites.rotation`'s docstring says what ``--set limit_search`` and ``--set
limit_scenes`` do). Use `limit_block` for one descriptor's block of the summary."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from evaluation import metrics, scoring
from evaluation.context import Context
from evaluation.suite import SuiteOptions
from hri.errors import InputError

AXES = ("yaw", "pitch")
LIMIT_DESCRIPTORS = ("sift", "asift")  # a limit scene's (`--set limit_scenes`), unless `--set limit_descriptors`
# A full run of the default scene also runs these limit scenes (issue 14's planar goals, gated;
# ~60 CPU s in make run); a quick run, a run of --scene files or a BOP export none, unless --set limit_scenes
DEFAULT_LIMIT_SCENES = ("hard_textures",)


def limit_scenes(options: SuiteOptions) -> list[Path]:
    """``--set limit_scenes=[...]``: bundled scene names or scene files (default
    `DEFAULT_LIMIT_SCENES` in a full run of the default scene without ``--bop-results``, else
    none; ``[]``: none)."""
    from scenes import BUNDLED, bundled_scene

    own = options.quick or options.scenes or options.extra.get("bop_results")  # a BOP export is of one scene
    value = options.extra.get("limit_scenes", [] if own else list(DEFAULT_LIMIT_SCENES))
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        raise InputError(f"--set limit_scenes={value!r}: must be a list of bundled scene names or scene files")
    paths = [bundled_scene(v) if v in BUNDLED else Path(v) for v in value]
    for v, p in zip(value, paths):
        if not p.is_file():
            raise InputError(f"--set limit_scenes: {v!r} is neither a bundled scene ({', '.join(BUNDLED)}) nor a file")
    return paths


def limit_search(options: SuiteOptions, descriptors: tuple[str, ...]) -> set[str]:
    """The run's descriptors under a limit search: ``--set limit_search=true`` all, ``false``
    (default) none, or a list of them (module docstring)."""
    value = options.extra.get("limit_search", False)
    if isinstance(value, bool):
        chosen = set(descriptors) if value else set()
    elif isinstance(value, list) and value and all(isinstance(d, str) for d in value):
        unknown = [d for d in value if d not in descriptors]
        if unknown:
            raise InputError(f"--set limit_search: {unknown} not among the run's descriptors {list(descriptors)}")
        chosen = set(value)
    else:
        raise InputError(f"--set limit_search={value!r}: must be true, false or a list of the run's descriptors")
    if chosen and options.extra.get("bop_results"):
        raise InputError("--set limit_search: --bop-results needs every frame of the grid")
    return chosen


def failed_series(case: dict, ctx: Context) -> set[str] | None:
    """The descriptors whose series (the case's group) has already failed, under a limit search;
    None on the full grid. One group's set at a time: a group runs whole, in order, in one worker."""
    if not case.get("stop_at_failure"):
        return None
    key = ("stopped", case["group"])
    if key not in ctx:
        ctx.forget("stopped")
    return ctx.memo(key, set)


def tested(rows: list[dict]) -> list[dict]:
    """The rows of cases that ran (a limit search's rows after a series' first failure did not)."""
    return [r for r in rows if r.get("tested", True)]


def limit_block(rows: list[dict], labels: dict, sift: dict | None) -> dict:
    """One descriptor's limits over its tested rows: ``max_out_of_plane_deg`` and its sd, the
    per-object figures (`per_object`), the margin over ``sift`` (SIFT's block, when given and not
    SIFT's own rows), false detections, median times and ``frames_tested``."""
    s: dict = {"max_out_of_plane_deg": {}, "max_out_of_plane_sd_deg": {}}
    for axis in AXES:
        vals = max_angles(rows, axis)
        s["max_out_of_plane_deg"][axis] = float(np.mean(vals)) if vals else math.nan
        s["max_out_of_plane_sd_deg"][axis] = float(np.std(vals, ddof=1)) if len(vals) > 1 else 0.0
    s.update(per_object(rows, labels))
    if sift is not None and rows and rows[0]["descriptor"] != "sift":
        s["worst_object"]["margin_over_sift_deg"], s["worst_object_name"]["margin_over_sift_deg"] = \
            margin_over(s["by_object"], sift["by_object"])
    s["false_detections"] = int(sum(r["false_detections"] for r in rows))
    s["time_ms_median"] = scoring.median(r["time_ms"] for r in rows)
    s["cpu_ms_median"] = scoring.median(r["cpu_ms"] for r in rows)
    s["frames_tested"] = len(rows)
    return s


def max_angles(rows: list[dict], axis: str) -> list[float]:
    """Max out-of-plane angle of every (scene, object, sign, seed) series of one axis."""
    series: dict[tuple, dict[int, bool]] = {}
    for r in rows:
        if r["axis"] == axis:
            series.setdefault((r["scene"], r["object"], r["sign"], r["seed_index"]), {})[r["angle_deg"]] = r["recognised"]
    return [metrics.max_out_of_plane_deg(table) for _, table in sorted(series.items()) if 0 in table]


def object_labels(rows: list[dict]) -> dict[tuple[str, str], str]:
    """(scene, object) -> its summary label: the object's name, or `<scene file stem>:<name>` when
    two scenes of the run have an object of that name."""
    pairs = sorted({(r["scene"], r["object"]) for r in rows})
    names = [o for _, o in pairs]
    return {(sc, o): o if names.count(o) == 1 else f"{Path(sc).stem}:{o}" for sc, o in pairs}


def per_object(rows: list[dict], labels: dict[tuple[str, str], str]) -> dict:
    """One descriptor's `by_object.<object>.max_out_of_plane_deg.<axis>` (mean over that object's
    signs and seeds) and `worst_object` / `worst_object_name` `.max_out_of_plane_deg.<axis>` (the
    smallest limit; ties: the object listed first)."""
    by_object = {}
    for (scene, obj), label in labels.items():
        mine = [r for r in rows if r["scene"] == scene and r["object"] == obj]
        limits = {axis: max_angles(mine, axis) for axis in AXES}
        by_object[label] = {"max_out_of_plane_deg": {a: float(np.mean(v)) if v else math.nan for a, v in limits.items()}}
    worst, worst_name = {}, {}
    for axis in AXES:
        values = {n: o["max_out_of_plane_deg"][axis] for n, o in by_object.items()}
        name = min(values, key=lambda n: -math.inf if math.isnan(values[n]) else values[n], default=None)
        worst[axis], worst_name[axis] = (values[name], name) if name is not None else (math.nan, None)
    return {"by_object": by_object, "worst_object": {"max_out_of_plane_deg": worst},
            "worst_object_name": {"max_out_of_plane_deg": worst_name}}


def margin_over(by_object: dict, base: dict) -> tuple[dict, dict]:
    """({axis: smallest limit minus the base descriptor's over the objects both have}, {axis: that
    object}) from two `by_object` tables: below 0, some object is recognised less far than by the
    base (asift over sift must never be; issue 14). NaN and None when no object has both limits."""
    margin, name = {}, {}
    for axis in AXES:
        gaps = {o: v["max_out_of_plane_deg"][axis] - base[o]["max_out_of_plane_deg"][axis]
                for o, v in by_object.items() if o in base}
        gaps = {o: g for o, g in gaps.items() if math.isfinite(g)}
        o = min(gaps, key=gaps.get, default=None)
        margin[axis], name[axis] = (gaps[o], o) if o is not None else (math.nan, None)
    return margin, name
