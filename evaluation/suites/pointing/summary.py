"""The pointing suite's figures: Table 5 per distance (MediaPipe and noisy keypoints) with the
shipped gesture rule and the paper's, the object of interest under four rules, timings, keypoint
errors, and per population group (`GROUP_METRICS` gated, `PAPER_GROUP_METRICS` beside them;
`evaluation.group_figures.group_summary_keys`)."""

from __future__ import annotations

import numpy as np

from evaluation import modules
from evaluation.group_figures import GroupMetric, group_summary_keys, rate_figure
from evaluation.suite import SuiteOptions
from evaluation.suites.pointing.cases import DISTANCES, HANDS, dkey
from evaluation.suites.pointing.scene import OOI_OBJECTS
from hri.pointing import SHIPPED_RULE

# Object-of-interest rules: (description, suffix of the summary key ooi_accuracy<suffix>).
OOI_RULES = (
    ("nearest object by angle, elbow -> index line (main)", ""),
    ("Algorithm 3, elbow -> wrist line, the paper's gesture rule (the paper's)", "_paper"),
    ("Algorithm 3, elbow -> index line", "_index"),
    ("nearest object by angle, elbow -> wrist line", "_angle_wrist"),
)


def summarize(rows: list[dict], options: SuiteOptions) -> dict:
    """The suite's summary (keys in the package docstring) from all its rows."""
    timing_rows = [r for r in rows if r["part"] == "timing"]
    rows = [r for r in rows if r["part"] != "timing"]
    t5 = [r for r in rows if r["part"] == "table5"]
    # "mediapipe": the chosen body landmarker's figures (the key the gates use), named in "modules"
    # the shipped gesture rule's figures at the top ("mediapipe", "keypoints"), the paper's under "paper"
    out: dict = {"rule": SHIPPED_RULE, "mediapipe": {}, "keypoints": {}, "table5": {},
                 "paper": {"mediapipe": {}, "keypoints": {}},
                 "modules": {"body_landmarker": modules.name(options, "body_landmarker")}}
    for d in DISTANCES:
        sel = [r for r in t5 if abs(r["distance_m"] - d) < 1e-6]
        for src, name in (("mp", "mediapipe"), ("kp", "keypoints")):
            stats, paper = _table5_stats(sel, src), _table5_stats(sel, "paper_" + src)
            out["table5"].setdefault(dkey(d), {}).update({name: stats, f"paper_{name}": paper})
            out[name][dkey(d)] = stats
            out["paper"][name][dkey(d)] = paper
    ooi = [r for r in rows if r["part"] == "ooi"]
    if ooi:
        out["ooi_frames"] = len(ooi)
        for _, suffix in OOI_RULES:
            out[f"ooi_accuracy{suffix}"] = _mean([r[f"mp_ooi{suffix}"] == r["target"] for r in ooi])
            out[f"ooi_accuracy{suffix}_keypoints"] = _mean([r[f"kp_ooi{suffix}"] == r["target"] for r in ooi])
            out[f"ooi_ambiguous_rate{suffix}"] = _mean([r[f"mp_ooi{suffix}"] is None for r in ooi])
        margins = [r.get("mp_ooi_margin_deg") for r in ooi]
        out["ooi_margin_deg_min"] = min((m for m in margins if m is not None), default=None)
        out["ooi_margin_deg_median"] = _pct(margins, 50)
        out["ooi_by_object"] = {
            name: {f"{label}{suffix}": _mean([r[f"{src}_ooi{suffix}"] == name for r in ooi if r["target"] == name])
                   for src, label in (("mp", "mediapipe"), ("kp", "keypoints")) for _, suffix in OOI_RULES}
            for name, *_ in OOI_OBJECTS}
    total = [r["render_ms"] + r["pose_ms"] for r in rows]
    out["timing"] = {
        "render_ms_median": _pct([r["render_ms"] for r in rows], 50),
        "pose_ms_median": _pct([r["pose_ms"] for r in rows], 50),
        "render_pose_ms_median": _pct(total, 50),
        "render_pose_ms_p95": _pct(total, 95),
        "classify_ms_median": _pct([r["classify_ms"] for r in rows], 50),
        "rgb_render_ms_median": _pct([r["rgb_render_ms"] for r in timing_rows], 50),
        "rgb_render_pose_ms_median": _pct([r["rgb_render_ms"] + r["pose_ms"] for r in timing_rows], 50),
        "rgb_render_pose_ms_p95": _pct([r["rgb_render_ms"] + r["pose_ms"] for r in timing_rows], 95),
    }
    det = [r for r in t5 if r["detected"]]
    out["keypoint_error_px_median"] = {
        dkey(d): _pct([r[f"err_{j}_px"] for r in det if abs(r["distance_m"] - d) < 1e-6
                       for j in ("left_elbow", "right_elbow", "left_wrist", "right_wrist")], 50)
        for d in DISTANCES}
    out["frames"] = len(t5)
    out.update(group_summary_keys(rows, options, GROUP_METRICS + PAPER_GROUP_METRICS))
    return out


def _table5_stats(rows: list[dict], src: str) -> dict:
    tp = fp = tn = fn = 0
    kind_ok = kind_n = 0
    for r in rows:
        for h in HANDS:
            label = r["hand"] == h
            pred = r[f"{src}_{h}_pointing"]
            tp += label and pred
            fn += label and not pred
            fp += (not label) and pred
            tn += (not label) and not pred
        if r["hand"] is not None and r[f"{src}_hand"] == r["hand"]:
            kind_n += 1
            kind_ok += r[f"{src}_kind"] == _expected_kind(r["preset"])
    n = tp + fp + tn + fn
    return {
        "accuracy": (tp + tn) / n if n else None,
        "precision": tp / (tp + fp) if tp + fp else None,
        "recall": tp / (tp + fn) if tp + fn else None,
        "tp": tp, "fp": fp, "tn": tn, "fn": fn,
        "detection_rate": _mean([r["detected"] for r in rows]),
        "retry_rate": _mean([r["found_by"] not in ("full", "none") for r in rows]),
        "kind_accuracy": kind_ok / kind_n if kind_n else None,
    }


def _hand_samples(rows: list[dict], src: str = "mp") -> list[bool]:
    """Right or wrong of every hand sample (two per frame) of Table-5 rows, as `_table5_stats` counts
    them; src "mp" / "kp" (the shipped rule) or "paper_mp" / "paper_kp"."""
    return [(r["hand"] == h) == r[f"{src}_{h}_pointing"] for r in rows for h in HANDS]


def _at(rows: list[dict], d: float) -> list[dict]:
    return [r for r in rows if r["part"] == "table5" and abs(r["distance_m"] - d) < 1e-6]


# The headline figures scored per population group (summary `by_group.<g>.<key>`, `worst_group.<key>`).
GROUP_METRICS = tuple(
    GroupMetric(f"mediapipe.{dkey(d)}.accuracy", f"Table 5 accuracy {dkey(d)} m", "higher",
                lambda rows, d=d: rate_figure(_hand_samples(_at(rows, d)))) for d in DISTANCES
) + (GroupMetric("ooi_accuracy", "object of interest", "higher",
                 lambda rows: rate_figure(r["mp_ooi"] == r["target"] for r in rows if r["part"] == "ooi")),)
GROUP_GOALS = {**{f"mediapipe.{dkey(d)}.accuracy": 0.99 for d in DISTANCES}, "ooi_accuracy": 0.95}  # issue 14
# The paper's gesture rule per group, beside the shipped one (reported, not gated).
PAPER_GROUP_METRICS = tuple(
    GroupMetric(f"paper.mediapipe.{dkey(d)}.accuracy", f"paper rule, Table 5 accuracy {dkey(d)} m", "higher",
                lambda rows, d=d: rate_figure(_hand_samples(_at(rows, d), "paper_mp"))) for d in DISTANCES)


def _expected_kind(preset: str) -> str:
    return "straight" if preset == "straight" else preset.split("_")[1]


def _mean(values) -> float | None:
    values = list(values)
    return float(np.mean(values)) if values else None


def _pct(values, q) -> float | None:
    values = [v for v in values if v is not None]
    return float(np.percentile(values, q)) if values else None
