"""The uoi suite's figures: Table 4 per classifier, speaking (paper rule and lip motion), the
Figure 23 scenes, the shipped facing model on fresh renders, and per population group
(`GROUP_METRICS`, `evaluation.group_figures.group_summary_keys`)."""

from __future__ import annotations

import numpy as np

from evaluation import modules
from evaluation.group_figures import GroupMetric, group_summary_keys, rate_figure
from evaluation.suite import SuiteOptions
from evaluation.suites.uoi.scene import PEOPLE

def _scene_speaking(rows: list[dict]):
    """Speaking decisions (paper rule, `UserOfInterest`) of both people of the Figure 23 scenes, every
    frame from SPEAKING_SCORED_FROM on where the face was found and a decision made (none before the facing
    model has placed the mesh, nor while it cannot), right or wrong (frames of one scene are correlated)."""
    right = sum(r[f"{n}_speaking_right_frames"] for r in rows for n in PEOPLE)
    total = sum(r[f"{n}_speaking_scored_frames"] for r in rows for n in PEOPLE)
    return rate_figure([True] * right + [False] * (total - right))


def _rendered_facing(rows: list[dict]):
    """The shipped facing model on fresh renders, right or wrong: re-render sequences (faces found in
    every frame) and the Figure 23 scenes' people at the last frame (face found)."""
    flags = [r["correct"] for r in rows if r["kind"] == "rerender" and r["detected"]]
    flags += [r[f"{n}_facing"] == r[f"{n}_truth_facing"] for r in rows if r["kind"] == "scenario"
              for n in PEOPLE if r[f"{n}_detected"]]
    return rate_figure(flags)


# The headline figures scored per population group (summary `by_group.<g>.<key>`, `worst_group.<key>`).
GROUP_METRICS = (
    GroupMetric("facing.rendered_accuracy", "facing (fresh renders)", "higher", _rendered_facing),
    GroupMetric("speaking.scene_accuracy", "speaking, paper rule (scenes)", "higher",
                lambda rows: _scene_speaking([r for r in rows if r["kind"] == "scenario"])),
    GroupMetric("scenario_accuracy", "Figure 23 scenes right", "higher",
                lambda rows: rate_figure(r["passed"] for r in rows if r["kind"] == "scenario")),
)
GROUP_GOALS = {"facing.rendered_accuracy": 0.987, "speaking.scene_accuracy": 0.95, "scenario_accuracy": 1.0}  # issue 14


def summarize(rows: list[dict], options: SuiteOptions) -> dict:
    """The suite's summary from all its rows."""
    facing = {r["classifier"]: {"accuracy": r["accuracy"], "ms_per_sample": r["predict_per_sample_ms"],
                                "n_components": r["n_components"]} for r in rows if r["kind"] == "facing"}
    main = next((r for r in rows if r.get("sweep") == "main"), None)
    rer = [r for r in rows if r["kind"] == "rerender" and r["detected"]]
    scen = [r for r in rows if r["kind"] == "scenario"]
    out = {"facing": facing}
    if rer:
        facing["rerender_accuracy"] = float(np.mean([r["correct"] for r in rer]))
        facing["rerender_detected"] = len(rer)
    if main:
        out["speaking"] = {k: main[k] for k in ("accuracy", "theta_s", "n_frames", "calibrated_theta_s",
                                                  "accuracy_facing", "accuracy_not_facing", "frame_accuracy")}
        out["speaking_motion"] = {k: main[f"motion_{k}"] for k in ("accuracy", "accuracy_facing", "accuracy_not_facing",
                                                                   "theta_m", "calibrated_theta_m", "n_frames")}
    out["scenarios_passed"] = int(sum(r["passed"] for r in scen))
    out["scenarios_total"] = len(scen)
    out["scenarios_failed"] = len(scen) - out["scenarios_passed"]
    out["scenario_accuracy"] = out["scenarios_passed"] / len(scen) if scen else None
    if scen and main:
        out["speaking"]["scene_accuracy"] = _scene_speaking(scen).value
        out["speaking"]["scene_undecided_frames"] = int(sum(r.get(f"{n}_speaking_undecided_frames", 0)
                                                            for r in scen for n in PEOPLE))
    out["facing"]["rendered_accuracy"] = _rendered_facing(rows).value
    out.update(group_summary_keys(rows, options, GROUP_METRICS))
    out["modules"] = {"face_landmarker": modules.name(options, "face_landmarker")}
    return out
