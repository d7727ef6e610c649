"""The gaze suite's figures: every variant calibrated and uncalibrated, the shipped method's
headline (`hri.gaze.SHIPPED_METHOD`, fixed in advance, never the best variant on the scored
rows), the far band, per-group figures with 95 % intervals and the worst group of each headline
metric (`evaluation.populations.group_summary`), the same for the other CANDIDATES under
`candidates.<variant>`, and the photographs' mutual gaze."""

from __future__ import annotations

import numpy as np

from evaluation.populations import bootstrap_median_interval, group_summary, wilson_interval
from evaluation.seeds import stable_seed
from evaluation.suites.gaze.run import VARIANTS

# Headline metrics scored per group (and which way is better): the shipped method's.
GROUP_METRICS = {
    "angular_error_deg_median": "lower", "ooi_accuracy": "higher",
    "far.angular_error_deg_median": "lower", "far.ooi_accuracy": "higher",
    "uncalibrated.angular_error_deg_median": "lower", "uncalibrated.ooi_accuracy": "higher",
}
# Variants also given the per-group figures (under "candidates.<variant>"), beside the shipped method.
CANDIDATES = ("corners_refined", "corners_learned", "corners_hybrid")
# The row keys' prefix of each own-eyes variant's pixel errors (the refined eyes' carry none).
EYE_ERRORS = {"corners_learned": "learned_", "corners_hybrid": "hybrid_"}


def score(rows: list[dict], prefix: str) -> dict:
    """The figures of the variant whose row keys start with `prefix` (e.g. "corners_refined_").

    The angular error is over the looks at objects and the camera (the looks away have their
    own median); the gazed object is over every look with a gaze (looks at the camera and away
    expect none)."""
    errs = [r[prefix + "error_deg"] for r in rows if r.get(prefix + "error_deg") is not None and r["target"] != "away"]
    away = [r[prefix + "error_deg"] for r in rows if r.get(prefix + "error_deg") is not None and r["target"] == "away"]
    scored = [r for r in rows if r.get(prefix + "ooi_3d") is not None]
    hits = {k: sum(r[prefix + k] == r["expected"] for r in scored) for k in ("ooi_2d", "ooi_cone", "ooi_3d")}
    n = len(scored)
    return {
        "angular_error_deg_median": float(np.median(errs)) if errs else None,
        "angular_error_deg_mean": float(np.mean(errs)) if errs else None,
        "angular_error_deg_median_away": float(np.median(away)) if away else None,
        "ooi_accuracy_2d": hits["ooi_2d"] / n if n else None,
        "ooi_accuracy_cone": hits["ooi_cone"] / n if n else None,
        "ooi_accuracy_3d": hits["ooi_3d"] / n if n else None,
        "cases": n,
        "_errors": errs, "_hits": hits["ooi_cone"],
    }


def _public(s: dict) -> dict:
    return {k: v for k, v in s.items() if not k.startswith("_")}


def _headline(rows: list[dict], prefix: str, where: str) -> dict:
    """The shipped method's median error and gazed object (our cone) on rows, with 95 % intervals."""
    s = score(rows, prefix)
    err_ci = bootstrap_median_interval(s["_errors"], stable_seed("gaze", where, prefix))
    ooi_ci = wilson_interval(s["_hits"], s["cases"])
    return {"angular_error_deg_median": s["angular_error_deg_median"], "angular_error_deg_median_ci": list(err_ci),
            "ooi_accuracy": s["ooi_accuracy_cone"], "ooi_accuracy_ci": list(ooi_ci),
            "ooi_accuracy_paper": s["ooi_accuracy_2d"], "cases": s["cases"]}


def _flat(h: dict, pre: str = "") -> dict:
    return {pre + k: (np.nan if v is None else v) for k, v in h.items()}


def _by_group(rows: list[dict], near: list[dict], far: list[dict], method: str) -> dict:
    """`group_summary` of `method`'s headline metrics (GROUP_METRICS) and its eyes' pixel errors per group,
    with each metric's 95 % interval and count also as `group_interval.<g>.<m>` = [lo, hi, n], the key
    the other person suites give (`evaluation.group_figures`) and a failed gate quotes."""
    eyes = EYE_ERRORS.get(method, "")  # the rows' eye errors: learned_*, hybrid_* or the refined ones
    per_group, intervals = {}, {}
    for g in dict.fromkeys(r.get("population_group", "default") for r in rows):
        gn = [r for r in near if r.get("population_group", "default") == g]
        gf = [r for r in far if r.get("population_group", "default") == g]
        heads = {"": _headline(gn, f"{method}_", g), "uncalibrated.": _headline(gn, f"uncal_{method}_", g)}
        if far:
            heads["far."] = _headline(gf, f"{method}_", f"far/{g}")
        m = {}
        for pre, h in heads.items():
            m.update(_flat(h, pre))
            for metric in ("angular_error_deg_median", "ooi_accuracy"):
                intervals[f"group_interval.{g}.{pre}{metric}"] = [*h[f"{metric}_ci"], h["cases"]]
        for k, key in {"pupil_error_px": eyes + "pupil_error_px", "corner_error_px": eyes + "corner_error_px",
                       "diag_true_pupils_error_deg": "diag_true_pupils_error_deg",
                       "diag_true_corners_error_deg": "diag_true_corners_error_deg"}.items():
            v = [r[key] for r in gn if r.get(key) is not None]
            m[k] = float(np.median(v)) if v else np.nan
        per_group[g] = m
    return group_summary(per_group, {k: d for k, d in GROUP_METRICS.items() if far or not k.startswith("far.")}) | intervals


def summarize(rows: list[dict], shipped: str) -> dict:
    """The summary dict stored under summary["gaze"] (see the module docstring)."""
    photos = [r for r in rows if r.get("band") == "photo"]
    rows = [r for r in rows if r.get("band") != "photo"]
    near = [r for r in rows if r.get("band", "near") == "near"]
    far = [r for r in rows if r.get("band") == "far"]
    out: dict = {v: _public(score(near, f"{v}_")) for v in VARIANTS}
    head = _headline(near, f"{shipped}_", "all")
    out.update(method=shipped, **head)
    out["uncalibrated"] = {v: _public(score(near, f"uncal_{v}_")) for v in VARIANTS}
    out["uncalibrated"].update(method=shipped, **_headline(near, f"uncal_{shipped}_", "all"))
    if far:
        out["far"] = {"method": shipped, **_headline(far, f"{shipped}_", "far")}
        out["far"]["uncalibrated"] = _headline(far, f"uncal_{shipped}_", "far")
    out["cases"] = len(near)
    out["median_eye_in_head_deg"] = float(np.median([r["eye_in_head_deg"] for r in near])) if near else None
    out["diagnostics"] = {k: (float(np.median(v)) if (v := [r[k] for r in near if r.get(k) is not None]) else None)
                          for k in ("pupil_error_px", "corner_error_px", "diag_true_pupils_error_deg",
                                    "diag_true_corners_error_deg", "diag_true_both_error_deg",
                                    "learned_pupil_error_px", "learned_corner_error_px",
                                    "hybrid_pupil_error_px", "hybrid_corner_error_px")}
    out.update(_by_group(rows, near, far, shipped))
    out["candidates"] = {v: _by_group(rows, near, far, v) for v in CANDIDATES if v != shipped}
    if photos:
        out["photos"] = {r["photo"]: {k: r.get(k) for k in ("face_found", "facing", "camera_angle_deg", "mutual_gaze",
                                                            *(f"{e}_{k}" for e in ("refined", "learned")
                                                              for k in ("camera_angle_deg", "mutual_gaze")))}
                         for r in photos}
        out["photos_mutual_gaze"] = float(np.mean([bool(r["mutual_gaze"]) for r in photos]))
        for e in ("refined", "learned"):
            out[f"photos_mutual_gaze_{e}"] = float(np.mean([bool(r.get(f"{e}_mutual_gaze")) for r in photos]))
    return out
