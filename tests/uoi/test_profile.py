"""A head in full profile: face mesh fits a frontal-looking mesh over its cheek and ear, which the
facing model scores near 0.5; `FACING_THRESHOLD` keeps it from being called facing, and its
mouth (a closed one guessed on a speaker) gives no speaking decision (`FacingClassifier.unplaced`)."""

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
pytest.importorskip("mediapipe")

from hri.uoi import FacingClassifier  # noqa: E402
from hri.uoi.facing import FACING_THRESHOLD  # noqa: E402


def test_a_full_profile_mesh_is_not_facing_and_its_mouth_is_not_read():
    from contextlib import closing

    from evaluation.context import Context
    from evaluation.populations import bundled_population, load_population
    from evaluation.suite import SuiteOptions
    from evaluation.suites.uoi.run import run_case

    # development.toml's light_dim_warm, Figure 23 scene (b) at the suite's seed-1 draw: the left
    # person looks at the right one (90 deg from the camera) and face mesh finds a mesh there
    group = next(g for g in load_population(bundled_population("development")).groups if g.name == "light_dim_warm")
    case = {"case_id": "scenario:b:test", "kind": "scenario", "scenario": "b_right_faces_robot_and_speaks",
            "seed": 533, **group.case_fields()}
    with closing(Context(SuiteOptions(seed=1))) as ctx:
        row = run_case(case, ctx)
    assert row["left_truth_facing"] is False and row["left_facing_angle_deg"] > 85
    assert row["left_detected"], "face mesh no longer finds the profile: the test lost its subject"
    # near the 0.5 a Gaussian process answers for a mesh unlike its training data (the model of
    # before 2026-12-18 >= 0.5, the one retrained on the re-rendered dataset 0.495): a coin toss for the 0.5 vote
    assert abs(row["left_facing_score"] - 0.5) < 0.1 and row["left_facing_score"] < FACING_THRESHOLD
    assert row["left_facing"] is False
    assert row["left_speaking"] is None and row["left_speaking_undecided_frames"] > 0  # the left person speaks
    assert row["right_speaking"] is True and row["right_speaking_undecided_frames"] == 0
    assert row["passed"] and row["got"] == "right"


def test_threshold_keeps_the_stored_development_faces():
    from evaluation.suites.uoi.data import load_facing_dataset, split_70_30

    X, y, _ = load_facing_dataset()
    _, test = split_70_30(len(y), 0)  # the shipped model's held-out 30 %
    model = FacingClassifier.load()
    decided, voted = model.decide(X[test]), model.predict(X[test])
    assert decided[y[test]].all()  # every facing sequence still facing
    assert (decided == voted).mean() >= 0.98  # the threshold moves almost nothing the vote decided
    assert np.array_equal(model.decide(X[test], threshold=0.5), model.predict_proba(X[test]) >= 0.5)
    scores = model.predict_proba(X[test])
    assert not any(model.unplaced(p) for p in scores[y[test]])  # a facing sequence is always placed
