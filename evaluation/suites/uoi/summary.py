"""The uoi suite's figures: Table 4 per classifier, speaking (paper rule and the shipped lip motion,
`hri.uoi.SHIPPED_SPEAKING`), the Figure 23 scenes, the shipped facing model on fresh renders, and per
population group (`GROUP_METRICS`, `evaluation.group_figures.group_summary_keys`)."""

from __future__ import annotations

import numpy as np

from evaluation import modules
from evaluation.group_figures import GroupMetric, group_summary_keys, rate_figure
from evaluation.suite import SuiteOptions
from evaluation.suites.uoi.cases import RULE_PREFIX
from evaluation.suites.uoi.scene import PEOPLE

def _scene_speaking(rows: list[dict], rule: str = "paper"):
    """Speaking decisions of `rule` (`UserOfInterest` with `hri.uoi.make_speaking_detector(rule)`) of both
    people of the Figure 23 scenes, every frame from SPEAKING_SCORED_FROM on where the face was found and
    a decision made (none before the facing model has placed the mesh, nor while it cannot), right or
    wrong (frames of one scene are correlated). Rows without the rule's keys (a run before it) count nothing."""
    prefix = RULE_PREFIX[rule]
    right = sum(r.get(f"{n}_{prefix}speaking_right_frames", 0) for r in rows for n in PEOPLE)
    total = sum(r.get(f"{n}_{prefix}speaking_scored_frames", 0) for r in rows for n in PEOPLE)
    return rate_figure([True] * right + [False] * (total - right))


def _scene_undecided(rows: list[dict], rule: str) -> int:
    return int(sum(r.get(f"{n}_{RULE_PREFIX[rule]}speaking_undecided_frames", 0) for r in rows for n in PEOPLE))


def _rendered_facing(rows: list[dict]):
    """The shipped facing model on fresh renders, right or wrong: re-render sequences (faces found in
    every frame) and the Figure 23 scenes' people at the last frame where the model has scored the face
    (found, and tracked for its n frames: a face first found in the last frame has no facing decision,
    which is no error of the model; dev seed 1 spread, skin_V_backlit_glasses, a head in profile)."""
    flags = [r["correct"] for r in rows if r["kind"] == "rerender" and r["detected"]]
    flags += [r[f"{n}_facing"] == r[f"{n}_truth_facing"] for r in rows if r["kind"] == "scenario"
              for n in PEOPLE if r[f"{n}_detected"] and r[f"{n}_facing"] is not None]
    return rate_figure(flags)


def _scenes(rows: list[dict]) -> list[dict]:
    return [r for r in rows if r["kind"] == "scenario"]


# The headline figures scored per population group (summary `by_group.<g>.<key>`, `worst_group.<key>`):
# speaking both by the shipped lip motion ("speaking_motion") and by the paper's rule ("speaking", the
# issue-14 gate's key).
GROUP_METRICS = (
    GroupMetric("facing.rendered_accuracy", "facing (fresh renders)", "higher", _rendered_facing),
    GroupMetric("speaking_motion.scene_accuracy", "speaking, shipped lip motion (scenes)", "higher",
                lambda rows: _scene_speaking(_scenes(rows), "lip_motion")),
    GroupMetric("speaking.scene_accuracy", "speaking, paper rule (scenes)", "higher",
                lambda rows: _scene_speaking(_scenes(rows), "paper")),
    GroupMetric("scenario_accuracy", "Figure 23 scenes right", "higher",
                lambda rows: rate_figure(r["passed"] for r in rows if r["kind"] == "scenario")),
)
GROUP_GOALS = {"facing.rendered_accuracy": 0.987, "speaking_motion.scene_accuracy": 0.95, "speaking.scene_accuracy": 0.95,
               "scenario_accuracy": 1.0}  # issue 14


def summarize(rows: list[dict], options: SuiteOptions) -> dict:
    """The suite's summary from all its rows."""
    facing = {r["classifier"]: {"accuracy": r["accuracy"], "ms_per_sample": r["predict_per_sample_ms"],
                                "n_components": r["n_components"]} for r in rows if r["kind"] == "facing"}
    main = next((r for r in rows if r.get("sweep") == "main"), None)
    rer = [r for r in rows if r["kind"] == "rerender" and r["detected"]]
    scen = [r for r in rows if r["kind"] == "scenario"]
    from hri.uoi import SHIPPED_SPEAKING

    out = {"facing": facing, "speaking_shipped_method": SHIPPED_SPEAKING}
    if rer:
        facing["rerender_accuracy"] = float(np.mean([r["correct"] for r in rer]))
        facing["rerender_detected"] = len(rer)
    if main:
        out["speaking"] = {k: main[k] for k in ("accuracy", "theta_s", "n_frames", "calibrated_theta_s",
                                                  "accuracy_facing", "accuracy_not_facing", "frame_accuracy")}
        out["speaking_motion"] = {k: main[f"motion_{k}"] for k in ("accuracy", "accuracy_facing", "accuracy_not_facing",
                                                                   "theta_m", "calibrated_theta_m", "n_frames")}
        out["speaking_motion"]["theta_open"] = main.get("motion_theta_open")  # None in a run resumed from older rows
    out["scenarios_passed"] = int(sum(r["passed"] for r in scen))
    out["scenarios_total"] = len(scen)
    out["scenarios_failed"] = len(scen) - out["scenarios_passed"]
    out["scenario_accuracy"] = out["scenarios_passed"] / len(scen) if scen else None
    out["scenarios_passed_paper_rule"] = int(sum(r.get("paper_passed", r["passed"]) for r in scen))
    if scen:
        for rule, key in (("paper", "speaking"), ("lip_motion", "speaking_motion")):
            out.setdefault(key, {}).update(scene_accuracy=_scene_speaking(scen, rule).value,
                                           scene_undecided_frames=_scene_undecided(scen, rule))
    out["facing"]["rendered_accuracy"] = _rendered_facing(rows).value
    out.update(group_summary_keys(rows, options, GROUP_METRICS))
    out["modules"] = {"face_landmarker": modules.name(options, "face_landmarker")}
    return out
