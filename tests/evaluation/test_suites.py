"""The rotation and multi_object suites: summaries from synthetic rows, and a real mini run whose
numbers do not depend on --jobs."""

from __future__ import annotations

import json
import math

import pytest

from evaluation import runner
from evaluation.store import read_results
from evaluation.suite import SuiteOptions
from evaluation.suites.rotation import SUITE as ROTATION
from hri.errors import InputError


def synthetic_row(obj, axis, sign, angle, recognised, rot_err=1.0, descriptor="sift"):
    row = {"case_id": f"{obj}|{axis}|{sign}|{angle:02d}|{descriptor}", "scene": "s", "object": obj, "axis": axis,
           "sign": sign, "angle_deg": angle, "seed_index": 0, "descriptor": descriptor, "recognised": recognised,
           "false_detections": 0, "time_ms": 10.0, "cpu_ms": 9.0, "epsilon": 0.01 if recognised else math.nan}
    for m in ("paper", "ippe", "depth_plane"):
        for k in ("rot_err_deg", "trans_err_mm", "mssd_mm", "mspd_px"):
            row[f"{m}_{k}"] = rot_err if recognised else math.nan
        row[f"{m}_ms"] = 1.0
    return row


def test_rotation_summary_max_angle_mean_sd_and_45_deg_filter():
    rows = []
    # yaw: object a recognised up to 50 (+) and up to 30 with a gap at 35 (-); object b up to 40 / 40.
    limits = {("a", 1): 50, ("a", -1): 30, ("b", 1): 40, ("b", -1): 40}
    for (obj, sign), lim in limits.items():
        for angle in range(0, 90, 5):
            ok = angle <= lim or (obj == "a" and sign == -1 and 40 <= angle <= 60)  # recognised again after the gap
            # rotation error 1 deg up to 45 deg, 100 deg beyond: the median must ignore > 45 deg.
            rows.append(synthetic_row(obj, "yaw", sign, angle, ok, rot_err=1.0 if angle <= 45 else 100.0))
            rows.append(synthetic_row(obj, "pitch", sign, angle, angle == 0))
    s = ROTATION.summarize(rows, SuiteOptions())["sift"]
    assert s["max_out_of_plane_deg"]["yaw"] == pytest.approx(40.0)
    assert s["max_out_of_plane_sd_deg"]["yaw"] == pytest.approx(math.sqrt(200 / 3))
    assert s["max_out_of_plane_deg"]["pitch"] == 0.0
    assert s["paper"]["rot_err_deg_median"] == pytest.approx(1.0)
    assert s["depth_plane"]["trans_err_mm_median"] == pytest.approx(1.0)
    assert s["epsilon_median"] == pytest.approx(0.01)
    # per object (issue 14): a's series 50 and 30 -> 40, b's 40 and 40; pitch 0 for both
    assert {o: v["max_out_of_plane_deg"]["yaw"] for o, v in s["by_object"].items()} == {"a": 40.0, "b": 40.0}
    assert s["worst_object"]["max_out_of_plane_deg"] == {"yaw": 40.0, "pitch": 0.0}
    assert s["worst_object_name"]["max_out_of_plane_deg"] == {"yaw": "a", "pitch": "a"}


def test_rotation_summary_margin_over_sift_names_the_object_another_descriptor_loses():
    rows = []
    limits = {("sift", "a"): 40, ("sift", "b"): 30, ("asift", "a"): 35, ("asift", "b"): 50}
    for (d, obj), lim in limits.items():
        for sign in (1, -1):
            for angle in range(0, 90, 5):
                rows.append(synthetic_row(obj, "yaw", sign, angle, angle <= lim, descriptor=d))
                rows.append(synthetic_row(obj, "pitch", sign, angle, angle <= 20, descriptor=d))
    s = ROTATION.summarize(rows, SuiteOptions())
    assert "margin_over_sift_deg" not in s["sift"]["worst_object"]
    assert s["asift"]["worst_object"]["margin_over_sift_deg"] == {"yaw": -5.0, "pitch": 0.0}
    assert s["asift"]["worst_object_name"]["margin_over_sift_deg"] == {"yaw": "a", "pitch": "a"}


def test_unknown_or_patented_descriptor_is_an_input_error():
    with pytest.raises(InputError, match="patented"):
        ROTATION.cases(SuiteOptions(descriptors=("surf",)))
    with pytest.raises(InputError, match="unknown feature extractor 'sitf'"):
        ROTATION.cases(SuiteOptions(descriptors=("sitf",)))


def strip_timing(obj):
    if isinstance(obj, dict):
        return {k: strip_timing(v) for k, v in obj.items() if "_ms" not in k and not k.startswith("time")}
    return obj


@pytest.mark.slow
def test_real_mini_run_keys_plots_and_jobs_equality(tmp_path):
    cfg = runner.EvalConfig(suites=("rotation", "multi_object"), descriptors=("sift",), seed=0,
                            extra={"angles": [0, 40], "objects": 1, "seeds": 1, "counts": [1, 2], "repeats": 1,
                                   "limit_scenes": []})
    one = runner.run_eval(cfg, tmp_path / "j1", jobs=1, progress=False).summary
    two = runner.run_eval(cfg, tmp_path / "j2", jobs=2, progress=False).summary
    assert strip_timing(one) == strip_timing(two)
    rot = one["rotation"]["sift"]
    for axis in ("yaw", "pitch"):  # the mean over the two signs' series, each 0 or 40
        assert rot["max_out_of_plane_deg"][axis] in (0.0, 20.0, 40.0)
    # SIFT recognises a box squarely facing the camera at 1 m, and its depth-plane pose is accurate.
    rows = read_results(tmp_path / "j1", "rotation")
    assert len(rows) == 8 and rows[rows["angle_deg"] == 0]["recognised"].all()
    assert rows["corner_err_px"].min() < 2.0
    for m in ("paper", "ippe", "depth_plane"):
        assert {"rot_err_deg_median", "trans_err_mm_median"} <= set(rot[m])
    assert rot["depth_plane"]["rot_err_deg_median"] < 2.0
    assert rot["depth_plane"]["trans_err_mm_median"] < 10.0
    assert {"epsilon_median", "time_ms_median"} <= set(rot)
    for m in ("per_template", "shared"):
        assert set(one["multi_object"][m]["time_ms"]) == {"1", "2"}
    assert {"passed", "failed"} <= set(one["gates"])
    written = {p.name for p in (tmp_path / "j1").iterdir()}
    assert {"summary.json", "report.md", "results.sqlite", "rotation_recognition.png", "rotation_epsilon.png",
            "rotation_pose_error.png", "multi_object_time.png"} <= written
    assert any(n.startswith("rotation_overlay_") for n in written)
    report = (tmp_path / "j1" / "report.md").read_text()
    assert "48 +- 2" in report and "SURF is patented" in report and "| 2 | " in report and "0.11" in report
    assert json.loads((tmp_path / "j2" / "summary.json").read_text()) == two


def test_a_real_suite_run_twice_in_one_process_gives_each_seed_its_own_numbers(tmp_path):
    """No state survives between runs in one process: the rotation suite at seed 0, then 1, then 0
    again (jobs=1, so all in this process) gives seed 0's rows twice and other rows for seed 1 (its
    frame cache once keyed on the scene and group only, so seed 1 reused seed 0's frames)."""
    def rows(seed, name):
        cfg = runner.EvalConfig(suites=("rotation",), descriptors=("sift",), seed=seed, quick=True,
                                extra={"objects": 1, "angles": [0, 40]})
        runner.run_eval(cfg, tmp_path / name, jobs=1, progress=False)
        df = read_results(tmp_path / name, "rotation")
        return df[["case_id", "corner_err_px", "inliers"]].reset_index(drop=True)

    first, other, again = rows(0, "a"), rows(1, "b"), rows(0, "c")
    assert first.equals(again)
    assert not first["corner_err_px"].equals(other["corner_err_px"])
