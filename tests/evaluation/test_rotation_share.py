"""The rotation suite describes a frame once for sift and asift (`FrameShare`): the asift rows are
those of asift run alone, and still report the time of the frame features they reused."""

from __future__ import annotations

import math

import pytest

from evaluation import runner
from evaluation.store import read_results

TIMES = ("time_ms", "cpu_ms", "paper_ms", "ippe_ms", "depth_plane_ms")


@pytest.mark.slow
def test_asift_rows_with_sift_beside_them_are_those_of_asift_alone(tmp_path):
    def rows(descriptors, name):
        cfg = runner.EvalConfig(suites=("rotation",), descriptors=descriptors, seed=4, quick=True,
                                extra={"objects": 1, "angles": [0]})
        runner.run_eval(cfg, tmp_path / name, jobs=1, progress=False)
        df = read_results(tmp_path / name, "rotation")
        return df[df["descriptor"] == "asift"].sort_values("case_id").reset_index(drop=True)

    both, alone = rows(("sift", "asift"), "both"), rows(("asift",), "alone")
    assert len(both) == 4 and both["recognised"].all()
    assert both.drop(columns=list(TIMES)).equals(alone.drop(columns=list(TIMES)))
    # The reused SIFT description is counted in asift's time: not the matching alone.
    sift = read_results(tmp_path / "both", "rotation")
    sift = sift[sift["descriptor"] == "sift"]
    assert all(math.isfinite(t) for t in both["cpu_ms"])
    assert both["cpu_ms"].median() > 0.5 * sift["cpu_ms"].median()
