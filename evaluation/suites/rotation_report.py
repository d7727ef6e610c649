"""The rotation suite's report section: Table 1 beside the paper's, pose accuracy, plots, overlays."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from evaluation import scoring
from evaluation.suites.rotation import PAPER_TABLE1, POSE_MAX_ANGLE, POSE_METHODS, place
from evaluation.suites.rotation_limits import AXES, tested

OVERLAY_ANGLES = (0, 30, 60)


def _fmt(v, spec=".1f") -> str:
    return "n/a" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, spec)


def _rate(v) -> str:
    """A rate as a percentage, "n/a" when missing (a limit search) or NaN."""
    return "n/a" if v is None or not math.isfinite(v) else f"{100 * v:.0f}%"


def _by_angle(rows, descriptor, axis, value):
    """(angles, per-angle values) for one descriptor and axis; `value(rows_at_angle)` -> float."""
    angles = sorted({r["angle_deg"] for r in rows})
    sel = [r for r in rows if r["descriptor"] == descriptor and r["axis"] == axis]
    return angles, [value([r for r in sel if r["angle_deg"] == a]) for a in angles]


def _plots(rows: list[dict], descriptors: list[str], out_dir: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []

    def rate(rs):
        return float(np.mean([r["recognised"] for r in rs])) if rs else math.nan

    def eps(rs):
        vals = scoring.finite(r["epsilon"] for r in rs if r["recognised"])
        return float(vals.mean()) if vals.size else math.nan  # Eq. 18: the mean over frames

    for fname, fn, ylabel, title in (
        ("rotation_recognition.png", rate, "recognition rate", "Recognition vs out-of-plane rotation"),
        ("rotation_epsilon.png", eps, "epsilon (Eq. 18)", "Out-of-plane rotation vs epsilon (cf. paper Fig. 14)"),
    ):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
        for ax, axis in zip(axes, AXES):
            for d in descriptors:
                x, y = _by_angle(rows, d, axis, fn)
                ax.plot(x, y, marker="o", ms=3, label=d)
            ax.set_title(f"{axis}")
            ax.set_xlabel("out-of-plane rotation (deg, both signs pooled)")
            ax.grid(alpha=0.3)
        axes[0].set_ylabel(ylabel)
        axes[1].legend(fontsize=8)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(out_dir / fname, dpi=90)
        plt.close(fig)
        files.append(fname)

    d0 = descriptors[0]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for col, axis in enumerate(AXES):
        for row, (metric, label) in enumerate((("rot_err_deg", "rotation error (deg)"),
                                               ("trans_err_mm", "translation error (mm)"))):
            ax = axes[row, col]
            for m in POSE_METHODS:
                x, y = _by_angle(rows, d0, axis, lambda rs, m=m, metric=metric: scoring.median(
                    r[f"{m}_{metric}"] for r in rs if r["recognised"]))
                ax.plot(x, y, marker="o", ms=3, label=m)
            ax.set_yscale("log")
            ax.grid(alpha=0.3, which="both")
            ax.set_ylabel(label)
            if row == 0:
                ax.set_title(f"{axis} ({d0}, median over recognised frames)")
            else:
                ax.set_xlabel("out-of-plane rotation (deg)")
    axes[0, 1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "rotation_pose_error.png", dpi=90)
    plt.close(fig)
    files.append("rotation_pose_error.png")
    return files


def _overlays(rows: list[dict], descriptor: str, out_dir: Path) -> list[str]:
    """Render a few yaw poses of the first object again and draw the detection and its axes."""
    import cv2

    from hri.perception.overlay import draw_detections
    from evaluation.suites.rotation import detector_for
    from sim.world import World

    first = sorted(rows, key=lambda r: r["case_id"])[0]
    scene_path = Path(first["scene"])
    scene = scoring.load(scene_path)
    detector, templates, _ = detector_for(str(scene_path), descriptor)
    files = []
    world = World(scene)
    try:
        for angle in OVERLAY_ANGLES:
            place(world, scene, first["object"], "yaw", angle)
            frame = world.render(seed=0, noise=True)
            image = draw_detections(frame.rgb, detector.detect(frame.rgb, frame.depth, frame.K), templates, frame.K)
            name = f"rotation_overlay_{descriptor}_{first['object']}_yaw{angle:02d}.png"
            cv2.imwrite(str(out_dir / name), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
            files.append(name)
    finally:
        world.close()
    return files


def _per_object_table(summary: dict, descriptors: list[str]) -> list[str]:
    """Max out-of-plane yaw / pitch of every descriptor per object, the worst object last."""
    objects = list(summary[descriptors[0]].get("by_object", {})) if descriptors else []
    if not objects:
        return []
    lines = ["", "### Limit per object (max yaw / pitch, deg; mean over signs and seeds)", "",
             "| object | " + " | ".join(d.upper() for d in descriptors) + " |", "|---|" + "---|" * len(descriptors)]
    for o in objects:
        cells = [summary[d]["by_object"].get(o, {}).get("max_out_of_plane_deg", {}) for d in descriptors]
        lines.append(f"| {o} | " + " | ".join(f"{_fmt(c.get('yaw'))} / {_fmt(c.get('pitch'))}" for c in cells) + " |")
    worst = [(summary[d]["worst_object"]["max_out_of_plane_deg"], summary[d]["worst_object_name"]["max_out_of_plane_deg"])
             for d in descriptors]
    lines.append("| **worst object** | " + " | ".join(
        f"{_fmt(w['yaw'])} ({n['yaw']}) / {_fmt(w['pitch'])} ({n['pitch']})" for w, n in worst) + " |")
    margins = [(summary[d]["worst_object"].get("margin_over_sift_deg"), summary[d]["worst_object_name"].get("margin_over_sift_deg"))
               for d in descriptors]
    if any(m for m, _ in margins):
        lines.append("| **smallest margin over SIFT** | " + " | ".join(
            "" if not m else f"{_fmt(m['yaw'])} ({n['yaw']}) / {_fmt(m['pitch'])} ({n['pitch']})" for m, n in margins) + " |")
    return lines


def report(rows: list[dict], summary: dict, out_dir: Path) -> str:
    """Markdown for report.md; writes the plots and overlays into `out_dir`. A limit search's report
    (``grid.limit_search``) has the limits and times only (`evaluation.suites.rotation`)."""
    rows = tested(rows)
    if not rows:
        return "## Rotation\n\nNo cases ran.\n"
    descriptors = [d for d in summary if isinstance(summary[d], dict) and "max_out_of_plane_deg" in summary[d]]
    grid = summary["grid"]
    limited = grid.get("limit_search") or []
    limited = set(descriptors) if limited is True else set(limited)  # a list since the descriptors' own choice
    lines = [
        "## Rotation: out-of-plane limit, pose accuracy (paper Table 1, Fig. 14)", "",
        f"Objects {', '.join(grid['objects'])} alone at {grid['distance_m']:g} m on the head camera's axis, "
        f"turned about yaw and pitch, both signs, angles {', '.join(map(str, grid['angles_deg']))} deg, "
        f"{grid['seeds']} noise seed(s) per pose (every frame has its own seed). Recognised = right object with mean "
        f"corner error <= {scoring.RECOGNISED_CORNER_PX:g} px. Max out-of-plane = largest angle with every tested angle "
        "from 0 up to it recognised, mean +- sd over objects x signs x seeds. Times are the detector's wall time per "
        "frame (features, matching, homography, `paper` pose), in one worker process, as wall time (noisy and inflated "
        "on a shared machine) and as the process's CPU time during the call (much less sensitive to other load)." + (
            f" Limit search ({', '.join(sorted(limited))}): each series stopped at its first failure, so the limits are "
            "the full grid's; times are over the frames tested, recognition and pose need the full grid (not measured)."
            if limited else ""), "",
        "### Table 1: ours beside the paper's", "",
        "| descriptor | max yaw (deg) | max pitch (deg) | paper max (deg) | time wall (s) | time CPU (s) | paper time (s) "
        "| recognised | false det. |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for d in descriptors + [d for d in PAPER_TABLE1 if d not in descriptors]:
        paper = PAPER_TABLE1.get(d)
        paper_max = f"{paper[0]} +- {paper[1]}" if paper else "-"
        paper_t = f"{paper[2]:.2f}" if paper else "-"
        if d not in summary:
            why = "SURF is patented and in no OpenCV pip wheel: not run" if d == "surf" else "not run"
            lines.append(f"| {d.upper()} | {why} | | {paper_max} | | | {paper_t} | | |")
            continue
        s = summary[d]
        mx, sd = s["max_out_of_plane_deg"], s["max_out_of_plane_sd_deg"]
        lines.append(
            f"| {d.upper()} | {_fmt(mx['yaw'])} +- {_fmt(sd['yaw'])} | {_fmt(mx['pitch'])} +- {_fmt(sd['pitch'])} | "
            f"{paper_max} | {_fmt(s['time_ms_median'] / 1000, '.3f')} | {_fmt(s['cpu_ms_median'] / 1000, '.3f')} | {paper_t} | {_rate(s.get('recognition_rate'))} "
            f"| {s['false_detections']} |")
    lines += _per_object_table(summary, descriptors)
    for scene, block in summary.get("limits", {}).items():
        frames = ", ".join(f"{d} {block[d]['frames_tested']}" for d in block)
        lines += ["", f"### Limits on `{scene}` (limit search: each series stopped at its first failure; frames "
                  f"tested: {frames}; max yaw / pitch, deg)"] + _per_object_table(block, list(block))[2:]
    if not set(descriptors) - limited:  # limits only
        overlays = _overlays(rows, descriptors[0], out_dir)
        return "\n".join(lines + ["", "Detections, " + descriptors[0] + ":", "", " ".join(f"![{f}]({f})" for f in overlays), ""])
    rows = [r for r in rows if r["descriptor"] not in limited]  # pose and plots: the full grid's descriptors
    descriptors = [d for d in descriptors if d not in limited]
    lines += [
        "", f"### Pose accuracy (recognised frames up to {POSE_MAX_ANGLE} deg, medians)", "",
        "| descriptor | pose | rot err (deg) | trans err (mm) | MSSD (mm) | MSPD (px) | pose found | epsilon median |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for d in descriptors:
        for m in summary["grid"].get("pose_methods", POSE_METHODS):
            p = summary[d][m]
            lines.append(
                f"| {d} | {m} | {_fmt(p['rot_err_deg_median'], '.2f')} | {_fmt(p['trans_err_mm_median'], '.1f')} | "
                f"{_fmt(p['mssd_mm_median'], '.1f')} | {_fmt(p['mspd_px_median'], '.1f')} | "
                f"{_fmt(100 * p['pose_rate'], '.0f')}% | {_fmt(summary[d]['epsilon_median'], '.4f') if m == 'paper' else ''} |")
    lines += ["", "MSSD / MSPD: BOP 2020 definitions on the box's 8 corners, symmetry set = identity only "
              "(the texture makes every box asymmetric). epsilon: the paper's Eq. 18 quantity per frame "
              "(||x'/|x'| - x/|x|||, unit vectors), `paper` estimator only.", ""]
    for f in _plots(rows, descriptors, out_dir):
        lines += [f"![{f}]({f})", ""]
    overlays = _overlays(rows, descriptors[0], out_dir)
    lines += ["Detections with projected axes (x red, y green, z blue), " + descriptors[0] + ":", ""]
    lines += [" ".join(f"![{f}]({f})" for f in overlays), ""]
    return "\n".join(lines)
