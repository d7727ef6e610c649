"""The gaze suite's report section: variants calibrated and uncalibrated, the shipped method per
group with 95 % intervals (a table and one plot per headline metric), the photographs."""

from __future__ import annotations

import math
from pathlib import Path

from evaluation.suites.gaze.cases import DISTANCE_M, FAR_DISTANCE_M, OBJECTS
from evaluation.suites.gaze.run import N_FRAMES, THETA_D_DEG, THETA_D_M, VARIANTS
from evaluation.suites.gaze.summary import GROUP_METRICS


def _num(v, fmt: str = "{:.1f}", scale: float = 1.0) -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else fmt.format(scale * v)


def _ci(v, ci, fmt: str = "{:.1f}", scale: float = 1.0) -> str:
    if v is None or not ci or not all(isinstance(c, (int, float)) and math.isfinite(c) for c in ci):
        return _num(v, fmt, scale)
    return f"{_num(v, fmt, scale)} [{_num(ci[0], fmt, scale)}, {_num(ci[1], fmt, scale)}]"


def _groups(summary: dict) -> list[str]:
    pre, post = "by_group.", ".angular_error_deg_median"
    return [k[len(pre):-len(post)] for k in summary if k.startswith(pre) and k.endswith(post) and
            "." not in k[len(pre):-len(post)]]


def _plots(summary: dict, groups: list[str], out_dir: Path) -> list[str]:
    """One PNG per headline metric: the groups' values with their 95 % intervals; Markdown links."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    links = []
    for metric in GROUP_METRICS:
        vals = [summary.get(f"by_group.{g}.{metric}", math.nan) for g in groups]
        cis = [summary.get(f"by_group.{g}.{metric}_ci", [math.nan, math.nan]) for g in groups]
        if not any(isinstance(v, float) and math.isfinite(v) for v in vals):
            continue
        lo = [max(v - c[0], 0.0) if math.isfinite(v) and math.isfinite(c[0]) else 0.0 for v, c in zip(vals, cis)]
        hi = [max(c[1] - v, 0.0) if math.isfinite(v) and math.isfinite(c[1]) else 0.0 for v, c in zip(vals, cis)]
        fig, ax = plt.subplots(figsize=(9, 3.2))
        ax.errorbar(range(len(groups)), vals, yerr=[lo, hi], fmt="o", capsize=3)
        ax.set_xticks(range(len(groups)), groups, rotation=70, fontsize=7)
        ax.set_ylabel(metric.replace(".", " "), fontsize=8)
        ax.set_title(f"gaze {metric} per group (95 % interval)", fontsize=9)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        name = f"gaze_group_{metric.replace('.', '_')}.png"
        fig.savefig(out_dir / name, dpi=90)
        plt.close(fig)
        links.append(f"![{metric}]({name})")
    return links


def report(rows: list[dict], summary: dict, out_dir: Path) -> str:
    from hri.gaze import GAZE_CONE_DEG, MUTUAL_GAZE_DEG

    shipped = summary.get("method", "-")
    lines = ["## Gaze (`gaze`)", "",
             f"Mannequins of the population's groups {DISTANCE_M[0]}-{DISTANCE_M[1]} m from the robot's C920 webcam (1920x1080) look at one of "
             f"{len(OBJECTS)} objects in a row in front of and below the face, at the camera, or away; the head turns 50-90 % of the way, the "
             f"eyes finish (median eye-in-head angle {_num(summary.get('median_eye_in_head_deg'))} deg). Gaze voted over {N_FRAMES} frames (Eq. 17). "
             f"OOI: nearest object centre within {THETA_D_DEG} deg of the image gaze line (the paper's theta_d), within {GAZE_CONE_DEG:.0f} deg "
             f"(our cone, the headline `gaze.ooi_accuracy`), or within {THETA_D_M} m of the 3D ray; none within {MUTUAL_GAZE_DEG:.0f} deg of the "
             "camera (mutual gaze). Looks at the camera and away expect no object; angular errors are over the looks at objects and the camera. "
             f"The headline is the shipped method `{shipped}` (`hri.gaze.SHIPPED_METHOD`, chosen on the development population); "
             "'uncalibrated' is the same without the user's look at the camera (generic face, `hri.gaze.uncalibrated_eyes`); "
             "a calibrated corners variant leans each frame's direction on that reading (`hri.gaze.calibrate_user`'s "
             "`uncalibrated_weight`).", "",
             f"**Shipped `{shipped}`:** median {_ci(summary.get('angular_error_deg_median'), summary.get('angular_error_deg_median_ci'))} deg, "
             f"gazed object {_ci(summary.get('ooi_accuracy'), summary.get('ooi_accuracy_ci'), '{:.0f}', 100)} %; uncalibrated "
             f"{_ci(summary.get('uncalibrated', {}).get('angular_error_deg_median'), summary.get('uncalibrated', {}).get('angular_error_deg_median_ci'))} deg, "
             f"{_num(summary.get('uncalibrated', {}).get('ooi_accuracy'), '{:.0f}', 100)} %. Worst group: "
             + ", ".join(f"{m} {_num(summary.get(f'worst_group.{m}'), '{:.2f}')} ({summary.get(f'worst_group_name.{m}', '-')}, gap "
                         f"{_num(summary.get(f'gap.{m}'), '{:.2f}')})" for m in GROUP_METRICS if f"worst_group.{m}" in summary) + ".", "",
             "| variant | median err (deg) | mean | median, looks away | OOI paper | OOI cone | OOI 3D | uncal. median | uncal. OOI cone | cases |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for v in VARIANTS:
        s, u = summary.get(v, {}), summary.get("uncalibrated", {}).get(v, {})
        lines.append(f"| {v}{' (shipped)' if v == shipped else ''} | {_num(s.get('angular_error_deg_median'))} | "
                     f"{_num(s.get('angular_error_deg_mean'))} | {_num(s.get('angular_error_deg_median_away'))} | "
                     f"{_num(s.get('ooi_accuracy_2d'), '{:.0f} %', 100)} | {_num(s.get('ooi_accuracy_cone'), '{:.0f} %', 100)} | "
                     f"{_num(s.get('ooi_accuracy_3d'), '{:.0f} %', 100)} | {_num(u.get('angular_error_deg_median'))} | "
                     f"{_num(u.get('ooi_accuracy_cone'), '{:.0f} %', 100)} | {s.get('cases', '-')} |")
    far = summary.get("far")
    if far and far.get("angular_error_deg_median") is not None:
        lines += ["", f"Far band, {FAR_DISTANCE_M[0]}-{FAR_DISTANCE_M[1]} m (not in the rows above), {far['method']}: median "
                  f"{_ci(far['angular_error_deg_median'], far.get('angular_error_deg_median_ci'))} deg, gazed object "
                  f"{_ci(far['ooi_accuracy'], far.get('ooi_accuracy_ci'), '{:.0f}', 100)} % ({_num(far.get('ooi_accuracy_paper'), '{:.0f}', 100)} % "
                  f"with theta_d), uncalibrated {_num(far.get('uncalibrated', {}).get('angular_error_deg_median'))} deg; {far['cases']} cases."]
    d = summary.get("diagnostics", {})
    lines += ["", f"Diagnostics (headline band, medians): refined pupils {_num(d.get('pupil_error_px'))} px and corners "
              f"{_num(d.get('corner_error_px'))} px from the true ones (worst of each case's eyes); the shipped method with the true pupils "
              f"{_num(d.get('diag_true_pupils_error_deg'))} deg, true corners {_num(d.get('diag_true_corners_error_deg'))} deg, both "
              f"{_num(d.get('diag_true_both_error_deg'))} deg; learned pupils (`hri.gaze.learned_eyes`) "
              f"{_num(d.get('learned_pupil_error_px'))} px, corners {_num(d.get('learned_corner_error_px'))} px; the shipped "
              f"(hybrid) pupils {_num(d.get('hybrid_pupil_error_px'))} px, corners {_num(d.get('hybrid_corner_error_px'))} px."]
    for v, c in summary.get("candidates", {}).items():
        lines += ["", f"Worst group, `{v}` (not shipped): " + ", ".join(
            f"{m} {_num(c.get(f'worst_group.{m}'), '{:.2f}')} ({c.get(f'worst_group_name.{m}', '-')})"
            for m in GROUP_METRICS if f"worst_group.{m}" in c) + "."]
    groups = _groups(summary)
    if groups:
        lines += ["", f"Per group, shipped `{shipped}` (95 % intervals: bootstrap for medians, Wilson for rates):", "",
                  "| group | cases | median err (deg) | OOI cone (%) | far median (deg) | far OOI (%) | uncal. median (deg) | uncal. OOI (%) | pupil px | corner px |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for g in groups:
            b = lambda m: summary.get(f"by_group.{g}.{m}")  # noqa: E731
            lines.append(f"| {g} | {_num(b('cases'), '{:.0f}')} | {_ci(b('angular_error_deg_median'), b('angular_error_deg_median_ci'))} | "
                         f"{_ci(b('ooi_accuracy'), b('ooi_accuracy_ci'), '{:.0f}', 100)} | "
                         f"{_ci(b('far.angular_error_deg_median'), b('far.angular_error_deg_median_ci'))} | "
                         f"{_ci(b('far.ooi_accuracy'), b('far.ooi_accuracy_ci'), '{:.0f}', 100)} | "
                         f"{_ci(b('uncalibrated.angular_error_deg_median'), b('uncalibrated.angular_error_deg_median_ci'))} | "
                         f"{_ci(b('uncalibrated.ooi_accuracy'), b('uncalibrated.ooi_accuracy_ci'), '{:.0f}', 100)} | "
                         f"{_num(b('pupil_error_px'))} | {_num(b('corner_error_px'))} |")
        lines += [""] + _plots(summary, groups, out_dir)
    photos = summary.get("photos")
    if photos:
        lines += ["", "Real photographs (both people look into the camera; shipped method uncalibrated, K of an assumed "
                  "40 deg horizontal field of view):", "", "| photo | face found | facing | gaze to camera (deg) | mutual gaze | refined eyes: gaze to camera (deg) | mutual gaze | learned eyes: gaze to camera (deg) | mutual gaze |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for name, p in photos.items():
            lines.append(f"| {name} | {p['face_found']} | {p['facing']} | {_num(p['camera_angle_deg'])} | {p['mutual_gaze']} | "
                         f"{_num(p.get('refined_camera_angle_deg'))} | {p.get('refined_mutual_gaze')} | "
                         f"{_num(p.get('learned_camera_angle_deg'))} | {p.get('learned_mutual_gaze')} |")
    return "\n".join(lines) + "\n"
