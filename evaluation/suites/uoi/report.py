"""The uoi suite's report section: Table 4 beside the paper's, speaking and Figure 21's plots, the
Figure 23 scenes, and the per-group figures."""

from __future__ import annotations

from pathlib import Path

from evaluation.group_figures import group_section
from evaluation.suites.uoi.cases import SPEAKING_SCORED_FROM
from evaluation.suites.uoi.data import N_FACING_FRAMES, SPEAKING_WARMUP
from evaluation.suites.uoi.scene import PEOPLE
from evaluation.suites.uoi.summary import GROUP_GOALS, GROUP_METRICS

PAPER_TABLE4 = {  # accuracy %, ms per sample
    "nearest_neighbors": (93.88, 0.012904),
    "gaussian_process": (98.70, 0.064134),
    "decision_tree": (84.73, 0.000025),
    "random_forest": (82.29, 0.000111),
    "adaboost": (91.69, 0.002113),
    "naive_bayes": (70.82, 0.000272),
}


def _pct(value) -> str:
    return "n/a" if value is None or value != value else f"{100 * value:.1f} %"


def report(rows: list[dict], summary: dict, out_dir: Path) -> str:
    """The Markdown section; writes its plots into `out_dir`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lines = ["## Users of interest (`uoi`)", "",
             "Rendered mannequins (0.3-1.2 m, across the view, facing / turned 20-65 deg / looking 20-40 deg down "
             "or up, speaking or silent) read by MediaPipe face mesh; facing samples are "
             f"{N_FACING_FRAMES} consecutive frames of 468 landmarks, PCA to 95 % variance, 70/30 split.", "",
             "| classifier | paper accuracy % | ours accuracy % | paper ms/sample | ours ms/sample | PCA comps |",
             "|---|---|---|---|---|---|"]
    for name, (pa, pt) in PAPER_TABLE4.items():
        r = summary.get("facing", {}).get(name)
        if r:
            lines.append(f"| {name} | {pa:.2f} | {100 * r['accuracy']:.2f} | {pt:.6f} | {r['ms_per_sample']:.6f} | {r['n_components']} |")
    lines += ["", "ms/sample (ours): one batched predict (normalise, PCA, classifier) of the test set divided by its size, "
              "on whatever machine ran the suite; the paper's timing method is not stated. The labels have a margin: "
              "facing = within 6 deg of the camera, not facing = 20 deg or more away."]
    f = summary.get("facing", {})
    if "rerender_accuracy" in f:
        lines += ["", f"Shipped facing model on freshly rendered sequences: {100 * f['rerender_accuracy']:.1f} % "
                  f"of {f['rerender_detected']} (sequences where the face was found in every frame)."]
    sp = summary.get("speaking")
    if sp:
        lines += ["", "Lip distance per frame: the inner-lip gaps summed along the head's own vertical axis in 3D "
                  "(MediaPipe's z is scaled like x), over the face mesh's RMS radius, so a rigid turn of the head does not change it.",
                  "", f"Speaking (test half of the sequences, decision at every frame from frame {SPEAKING_WARMUP}): "
                  f"{100 * sp['accuracy']:.1f} % with n = {sp['n_frames']}, theta_s = {sp['theta_s']} "
                  f"(calibration half picks {sp['calibrated_theta_s']}; the paper used ~0.009 on its own scaling); "
                  f"facing {100 * sp['accuracy_facing']:.1f} %, not facing {100 * sp['accuracy_not_facing']:.1f} %, "
                  f"single frame {100 * sp['frame_accuracy']:.1f} %."]
        sm = summary["speaking_motion"]
        lines += ["", f"Beside it the rule the framework ships, lip motion (`LipMotionDetector`, `hri.uoi.SHIPPED_SPEAKING`: speaking when the lip distance varies by >= "
                  f"theta_m = {sm['theta_m']} over the last {sm['n_frames']} frames or its median is >= theta_open = "
                  f"{sm.get('theta_open')}; calibration half picks theta_m "
                  f"{sm['calibrated_theta_m']}): {100 * sm['accuracy']:.1f} %; facing {100 * sm['accuracy_facing']:.1f} %, "
                  f"not facing {100 * sm['accuracy_not_facing']:.1f} %."]
    length = sorted((r for r in rows if r.get("sweep") == "length"), key=lambda r: r["n_frames"])
    theta = sorted((r for r in rows if r.get("sweep") == "theta"), key=lambda r: r["theta_s"])
    if length and theta:
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.2))
        ax[0].plot([r["n_frames"] for r in length], [100 * r["accuracy"] for r in length], "o-")
        ax[0].set(xlabel="sequence length n", ylabel="speaking accuracy %", title="(a) vs sequence length")
        ax[1].plot([r["theta_s"] for r in theta], [100 * r["accuracy"] for r in theta], "o-")
        ax[1].set(xlabel="theta_s", ylabel="speaking accuracy %", title="(b) vs theta_s")
        fig.tight_layout()
        fig.savefig(out_dir / "uoi_speaking.png", dpi=100)
        plt.close(fig)
        lines += ["", "![speaking accuracy (Figure 21)](uoi_speaking.png)"]
    scen = [r for r in rows if r["kind"] == "scenario"]
    if scen:
        shipped = summary.get("speaking_shipped_method", "lip_motion")
        motion, paper = summary.get("speaking_motion", {}), summary.get("speaking", {})
        lines += ["", f"Figure 23 scenarios: {summary['scenarios_passed']} / {summary['scenarios_total']} right with the "
                  f"shipped speaking rule (`{shipped}`, `hri.uoi.SHIPPED_SPEAKING`), "
                  f"{summary.get('scenarios_passed_paper_rule', 'n/a')} with the paper's. Speaking, every decided frame from "
                  f"{SPEAKING_SCORED_FROM} on: shipped {_pct(motion.get('scene_accuracy'))}, paper rule "
                  f"{_pct(paper.get('scene_accuracy'))}. Undecided (a found face the facing model has not placed yet or "
                  f"cannot place, `FacingClassifier.unplaced`; not scored): {motion.get('scene_undecided_frames', 0)} / "
                  f"{paper.get('scene_undecided_frames', 0)} person-frames.", "",
                  "| case | expected UOI | got | left: angle, facing, speaking (paper rule) | right: angle, facing, speaking (paper rule) |",
                  "|---|---|---|---|---|"]
        for r in scen:
            cells = [f"{r[f'{n}_facing_angle_deg']:.0f} deg, " + (
                f"{r[f'{n}_facing']}, {r[f'{n}_speaking']} ({r.get(f'{n}_paper_speaking')})" if r[f"{n}_detected"] else "no face")
                for n in PEOPLE]
            lines.append(f"| {r['case_id']} ({r.get('population_group') or '-'}) | {r['expected'] or 'none'} | "
                         f"{r['got'] or 'none'} {'ok' if r['passed'] else 'WRONG'} | {cells[0]} | {cells[1]} |")
    if summary.get("population"):
        lines += ["", "### Per population group", "",
                  "Freshly rendered people of each group (its looks and light): the shipped facing model on "
                  f"{N_FACING_FRAMES}-frame re-renders (faces found in every frame) and on the scenes' people at "
                  "their last frame (face found), the shipped speaking rule and the paper's "
                  f"(`UserOfInterest`) on both people of the Figure 23 scenes at every frame from "
                  f"{SPEAKING_SCORED_FROM} on where face mesh found the face and the rule decided (as a tracker would; frames of one "
                  "scene are correlated, so the intervals are optimistic), and the scenes' users of interest. The stored "
                  "datasets (Table 4, Figure 21 above) are renders of the development population.", ""]
        lines += group_section(summary, GROUP_METRICS, out_dir, "uoi", GROUP_GOALS)
    return "\n".join(lines) + "\n"
