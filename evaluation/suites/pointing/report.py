"""The pointing suite's report section: Table 5 beside the paper's, the object-of-interest rules,
timings, the accuracy plot, and the per-group figures."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from evaluation.group_figures import group_section
from evaluation.suites.pointing.cases import DISTANCES, dkey
from evaluation.suites.pointing.run import KEYPOINT_NOISE_PX
from evaluation.suites.pointing.scene import CAMERA, OOI_OBJECTS, OOI_PERSON_M, OOI_TABLE_M
from evaluation.suites.pointing.summary import GROUP_GOALS, GROUP_METRICS, OOI_RULES, PAPER_GROUP_METRICS

# The paper's Table 5: distance -> (accuracy, precision, recall).
PAPER_TABLE5 = {"4.88": (1.0, 1.0, 1.0), "3.66": (0.995, 1.0, 0.99), "2.44": (0.995, 1.0, 0.99), "1.22": (0.995, 1.0, 0.99)}


def report(rows: list[dict], summary: dict, out_dir: Path) -> str:
    """The Markdown section; writes its plots into `out_dir`."""
    from hri.landmarks.pose import MIRROR_CHECK_VISIBILITY, POSE_FALLBACK, POSE_FALLBACK_BELOW, POSE_FALLBACK_FACE_BELOW
    from hri.pointing import RULES

    shipped = summary["rule"]

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    plot = _plot(summary, out_dir)
    lines = [
        "## Pointing gestures (paper Section 4.4, Table 5)",
        "",
        f"Mannequin rendered by MuJoCo with a webcam-like camera ({CAMERA['width_px']}x{CAMERA['height_px']}, "
        f"vertical FOV {CAMERA['fovy_deg']} deg, {CAMERA['position_m'][2]} m high, turned to the person); two samples "
        "per frame (one per "
        "hand), TP/FP/TN/FN as in Section 4.4. *MediaPipe*: real MediaPipe pose (full model, static "
        "image mode, mirror and zoom retries when nobody is found, a mirrored second opinion when an elbow or "
        f"wrist has visibility < {MIRROR_CHECK_VISIBILITY:g}, and a second look on the shadow-lifted image "
        f"(`{POSE_FALLBACK}`) when one is < {POSE_FALLBACK_BELOW:g} on a face darker than CIELAB L "
        f"{POSE_FALLBACK_FACE_BELOW:g} / 255) on the render. A raised forearm lying on the "
        "other raised forearm is MediaPipe explaining one forearm twice and does not point "
        "(`PointingClassifier.duplicated_forearm`). "
        "*Keypoints*: projected "
        f"ground-truth joints with N(0, {KEYPOINT_NOISE_PX:g} px) noise. "
        f"Gesture rules: the shipped `{shipped}` (`hri.pointing.SHIPPED_RULE`, chosen on the development "
        f"population: {_rule(RULES[shipped])}; the headline and the gates) and the paper's ({_rule(RULES['paper'])}). "
        "A MediaPipe joint outside the image is not observed (visibility 0): a hand whose elbow or wrist is "
        "outside never points. The camera turns to each Table-5 person, head at the top edge when they do "
        "not fit (at 1.22 m a tall person's hanging wrists fall below the image).",
        "",
        f"| Distance (m) | Paper acc | Paper prec | Paper rec | MediaPipe `{shipped}` acc | prec | rec | "
        f"MediaPipe paper rule acc | detected | median joint err (px) | Keypoints `{shipped}` acc | prec | rec | "
        "Keypoints paper rule acc |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for d in DISTANCES:
        k = dkey(d)
        pa = PAPER_TABLE5[k]
        t = summary["table5"][k]
        m, g = t["mediapipe"], t["keypoints"]
        lines.append(f"| {k} | {pa[0]:g} | {pa[1]:g} | {pa[2]:g} | {_f(m['accuracy'])} | {_f(m['precision'])} | "
                     f"{_f(m['recall'])} | {_f(t['paper_mediapipe']['accuracy'])} | {_f(m['detection_rate'])} | "
                     f"{_f(summary['keypoint_error_px_median'][k], 1)} | "
                     f"{_f(g['accuracy'])} | {_f(g['precision'])} | {_f(g['recall'])} | "
                     f"{_f(t['paper_keypoints']['accuracy'])} |")
    lines += ["", "Frames whose landmarks came from the mirrored image (nobody found otherwise, or kept by the mirror "
              "check) or a zoomed window (`PoseLandmarker.search`): "
              + ", ".join(f"{dkey(d)} m {_f(summary['table5'][dkey(d)]['mediapipe']['retry_rate'])}" for d in DISTANCES)
              + "."]
    lines += ["", f"Frames: {summary['frames']} (x2 hand samples). Counts per distance (MediaPipe): " + "; ".join(
        f"{dkey(d)}: TP {summary['table5'][dkey(d)]['mediapipe']['tp']} FP {summary['table5'][dkey(d)]['mediapipe']['fp']} "
        f"TN {summary['table5'][dkey(d)]['mediapipe']['tn']} FN {summary['table5'][dkey(d)]['mediapipe']['fn']}"
        for d in DISTANCES) + "."]
    if "ooi_accuracy" in summary:
        lines += ["", "### Object of interest", "",
                  f"Two books and a box on a table at {OOI_TABLE_M} m, 0.45 m apart; the person behind it at "
                  f"{OOI_PERSON_M} m points at one of them ({summary['ooi_frames']} frames). The objects are given "
                  "(ground-truth face quadrilaterals). A missed gesture or no object found counts as wrong. The main "
                  "rule (`nearest_object`, not the paper's) takes the object whose centre is at the smallest angle "
                  "from the ray elbow -> index fingertip; it was chosen on validation cases (other seeds), not on "
                  "these.", "",
                  "| rule | MediaPipe | no object found | GT keypoints + noise | " + " | ".join(
                      f"MediaPipe, {n} pointed" for n, *_ in OOI_OBJECTS) + " |",
                  "|---|---|---|---|" + "---|" * len(OOI_OBJECTS)]
        for rule, suffix in OOI_RULES:
            lines.append(f"| {rule} | {_f(summary['ooi_accuracy' + suffix])} | "
                         f"{_f(summary['ooi_ambiguous_rate' + suffix])} | "
                         f"{_f(summary['ooi_accuracy' + suffix + '_keypoints'])} | " + " | ".join(
                             _f(summary["ooi_by_object"][n]["mediapipe" + suffix]) for n, *_ in OOI_OBJECTS) + " |")
        lines += ["", "The middle object is straight in front of the person: the forearm points toward the camera "
                  "and down, so it is short in the image and its direction (Eq. 12) carries the keypoints' pixel "
                  "error over a short baseline. The paper's Algorithm 3 needs the line to cross the object's "
                  "quadrilateral and mostly finds nothing there; the object nearest the ray's direction is still "
                  "the pointed one, and the index fingertip lengthens the baseline. Main rule's margin (angle of "
                  "the nearest other object minus the pointed object's, MediaPipe): smallest "
                  f"{_f(summary['ooi_margin_deg_min'], 1)} deg, median {_f(summary['ooi_margin_deg_median'], 1)} deg."]
    t = summary["timing"]
    lines += ["", f"Timing (shared 2-core machine, noisy), medians: an RGB-only {CAMERA['width_px']}x"
              f"{CAMERA['height_px']} render + MediaPipe search {_f(t['rgb_render_pose_ms_median'], 1)} ms (p95 "
              f"{_f(t['rgb_render_pose_ms_p95'], 1)} ms; render alone {_f(t['rgb_render_ms_median'], 1)} ms); "
              "the suite's colour-only `World.render` (RGB + noise + ground truth, no segmentation pass) "
              f"{_f(t['render_ms_median'], 1)} ms "
              f"+ MediaPipe {_f(t['pose_ms_median'], 1)} ms; classification {_f(t['classify_ms_median'], 3)} ms.",
              "", f"![pointing accuracy by distance]({plot})", ""]
    lines += ["### Per population group", "",
              "Table 5 accuracy (MediaPipe, both hand samples of a frame) per distance and the pointed object "
              "(main rule) for each group's person and light; the gates hold the worst group."]
    lines += [""] + group_section(summary, GROUP_METRICS, out_dir, "pointing", GROUP_GOALS)
    lines += ["", "The paper's gesture rule, worst group per distance: " + "; ".join(
        f"{_f(summary.get(f'worst_group.{m.key}'))} ({summary.get(f'worst_group_name.{m.key}')})"
        for m in PAPER_GROUP_METRICS) + " (`paper.mediapipe.<d>.accuracy` under `by_group` / `worst_group`)."]
    return "\n".join(lines)


def _rule(params: dict) -> str:
    """A gesture rule's thresholds in words."""
    text = f"theta_t = {params['theta_t_deg']:g} deg"
    if params["margin_px"]:
        text += f" with the wrist {params['margin_px']:g} px outside that cone"
    text += f", rho_t = {params['rho_t']:g}, one hand by "
    if params["foreshortened_ratio"]:
        text += (f"the arm foreshortened toward the camera (forearm and upper arm both under "
                 f"{params['foreshortened_ratio']:g} times the other's, points straight), else by ")
    text += "the larger theta_a" if params["one_hand_by"] == "theta" else "the larger sideways reach"
    if params["occluded_ratio"]:
        text += f", straight also when a forearm is under {params['occluded_ratio']:g} times as visible as the other"
    if params["facing_camera"]:
        text += ", the person facing the camera (a body read as seen from behind has its sides swapped back)"
    return text


def _f(x, nd: int = 3) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def _plot(summary: dict, out_dir: Path) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [dkey(d) for d in DISTANCES]
    x = np.arange(len(keys))
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
    series = (
        ("paper (AlphaPose)", [PAPER_TABLE5[k][0] for k in keys]),
        ("MediaPipe", [summary["table5"][k]["mediapipe"]["accuracy"] or 0 for k in keys]),
        ("GT keypoints + noise", [summary["table5"][k]["keypoints"]["accuracy"] or 0 for k in keys]),
    )
    for i, (label, vals) in enumerate(series):
        ax.bar(x + (i - 1) * 0.27, vals, 0.27, label=label)
    ax.set_xticks(x, keys)
    ax.set_xlabel("distance (m)")
    ax.set_ylabel("accuracy")
    ax.set_ylim(min(0.9, min(min(v) for _, v in series) - 0.02), 1.005)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("Table 5 accuracy")
    ax2.plot(keys, [summary["keypoint_error_px_median"][k] or np.nan for k in keys], "o-")
    ax2.set_xlabel("distance (m)")
    ax2.set_ylabel("median elbow/wrist error (px)")
    ax2.set_title("MediaPipe joint error")
    fig.tight_layout()
    name = "pointing_accuracy.png"
    fig.savefig(out_dir / name, dpi=110)
    plt.close(fig)
    return name
