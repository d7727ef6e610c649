"""The person modules' sweep: head_yaw_deg's geometry, population_group's cases, the gaze figures,
and a rendered gaze sweep whose head turns as the factor says."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from evaluation.populations import bundled_population, load_population
from evaluation.suite import SuiteOptions
from evaluation.suites.gaze.run import look_script
from evaluation.suites.sweep.cases import sweep_cases
from evaluation.suites.sweep.summary import summarize
from hri.errors import InputError
from hri.gaze import SHIPPED_METHOD

REPO = Path(__file__).resolve().parents[3]


def _angle(a, b) -> float:
    return float(np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))))


@pytest.mark.parametrize("yaw", [0.0, 15.0, 40.0, 70.0])
def test_head_yaw_turns_the_head_that_far_from_the_camera_toward_the_target(yaw):
    eyes, cam, target = np.array([1.0, 0.2, 1.6]), np.array([0.0, 0.0, 1.3]), np.array([0.72, 0.5, 1.38])
    script = look_script({"head_yaw_deg": yaw, "target": "coffee"}, eyes, cam, target)
    head = script.point - eyes
    assert _angle(head, cam - eyes) == pytest.approx(yaw, abs=1e-6)
    normal = np.cross(cam - eyes, target - eyes)
    assert head @ normal == pytest.approx(0.0, abs=1e-9)  # in the plane of camera and target
    full = _angle(cam - eyes, target - eyes)
    assert _angle(head, target - eyes) == pytest.approx(abs(full - yaw), abs=1e-6)  # toward the target
    np.testing.assert_array_equal(script.gaze, target)


def test_the_gaze_suite_cases_keep_their_head_fraction():
    cam, target = np.array([0.0, 0.0, 1.3]), np.array([0.72, 0.5, 1.38])
    script = look_script({"head_fraction": 0.6, "target": "coffee"}, np.array([1.0, 0.2, 1.6]), cam, target)
    np.testing.assert_allclose(script.point, cam + 0.6 * (target - cam))


@pytest.mark.parametrize("module", ["pointing", "gaze"])
def test_population_group_cases_carry_the_groups_appearance_and_lighting(module):
    options = SuiteOptions(extra={"vary": ["population_group=skin_VI,light_dim", "person_distance_m=0.8,1"],
                                  "module": module, "seeds": 2})
    cases = sweep_cases(options)
    population = load_population(bundled_population("test"))
    assert len(cases) == 2 * 2 * 2
    for c in cases:
        fields = population.group(c["values"]["population_group"]).case_fields()
        assert {k: c[k] for k in fields} == fields
    assert any(c["lighting"] is not None for c in cases) and any(c["lighting"] is None for c in cases)
    plain = sweep_cases(SuiteOptions(extra={"vary": ["person_distance_m=0.8"], "module": module}))
    assert "appearance" not in plain[0]  # no group factor: the default mannequin


def test_population_group_names_a_group_of_the_given_population(tmp_path):
    other = tmp_path / "pop.toml"
    other.write_text('[[group]]\nname = "tall"\nheight_m = 1.95\n')
    load_population(other)
    with pytest.raises(InputError, match="no group named 'skin_I'"):
        sweep_cases(SuiteOptions(extra={"vary": ["population_group=skin_I"], "module": "gaze",
                                        "population": str(other)}))
    (case,) = sweep_cases(SuiteOptions(extra={"vary": ["population_group=tall"], "module": "gaze",
                                              "population": str(other)}))
    assert case["appearance"]["height_m"] == 1.95


def test_gaze_figures_per_point_and_group():
    rows = [{"point": p, "seed_index": s, "descriptor": "corners_refined", "person_distance_m": d, "population_group": g,
             "recognised": err is not None and err <= 10, "error_deg": err, "ooi_right": ooi, "time_ms": 1.0}
            for p, (d, g, errs) in enumerate([(0.65, "a", [4.0, 12.0, None]), (1.0, "b", [20.0, 30.0, 8.0])])
            for s, (err, ooi) in enumerate(zip(errs, [True, False, False]))]
    s = summarize(rows, ["person_distance_m", "population_group"], False)["corners_refined"]
    assert s["error_deg_median"] == pytest.approx(12.0)  # over the 5 looks with an estimate
    assert s["ooi_accuracy"] == pytest.approx(2 / 6)
    assert s["by_point"] == [{"person_distance_m": 0.65, "population_group": "a", "error_deg_median": 8.0,
                              "ooi_accuracy": pytest.approx(1 / 3)},
                             {"person_distance_m": 1.0, "population_group": "b", "error_deg_median": 20.0,
                              "ooi_accuracy": pytest.approx(1 / 3)}]
    assert s["by_group"] == {"a": {"recognition_rate": pytest.approx(1 / 3)}, "b": {"recognition_rate": pytest.approx(1 / 3)}}


@pytest.mark.slow
def test_a_rendered_gaze_sweep_turns_the_head_by_head_yaw(tmp_path):
    """Two looks at one object, head turned 0 and 30 deg: the rendered head's turn from the camera is
    that (the head's 0.7 deg jitter aside), the eyes are left less to do, and the summary holds the
    gaze figures and envelope keys."""
    from evaluation.store import read_results

    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "evaluation.cli", "sweep", "--module", "gaze", "--vary",
                           "person_distance_m=0.8", "--vary", "head_yaw_deg=0,30", "--jobs", "1", "--out", str(out)],
                          cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)}, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    rows = {r["head_yaw_deg"]: r for r in read_results(out).to_dict("records")}
    assert rows[0.0]["target"] == rows[30.0]["target"] == "coffee"
    assert rows[0.0]["head_turn_deg"] == pytest.approx(0.0, abs=2.5)
    assert rows[30.0]["head_turn_deg"] == pytest.approx(30.0, abs=2.5)
    assert rows[0.0]["eye_in_head_deg"] - rows[30.0]["eye_in_head_deg"] > 20.0
    s = json.loads((out / "summary.json").read_text())["sweep"][SHIPPED_METHOD]
    assert set(s["max_head_yaw_deg_by_person_distance"]) == {"0.8"}
    assert [p["head_yaw_deg"] for p in s["by_point"]] == [0.0, 30.0]
    assert all(r["error_deg"] is not None for r in rows.values())
