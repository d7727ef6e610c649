"""The rotation suite's limit search (``--set limit_search=true``): each descriptor's series stops at
its first failure, and the limits are exactly the full grid's, from fewer frames."""

from __future__ import annotations

import pytest
from pandas.testing import assert_frame_equal

from evaluation import runner
from evaluation.store import read_results
from evaluation.suite import SuiteOptions
from evaluation.suites.rotation import SUITE as ROTATION
from hri.errors import InputError

TIMES = ("time_ms", "cpu_ms", "paper_ms", "ippe_ms", "depth_plane_ms")


def test_limit_search_cases_are_the_grid_s_grouped_by_series_in_increasing_angle():
    extra = {"objects": 2, "angles": [0, 20, 40], "seeds": 2, "limit_scenes": []}
    full = ROTATION.cases(SuiteOptions(seed=3, extra=extra, descriptors=("sift", "orb")))
    limits = ROTATION.cases(SuiteOptions(seed=3, extra={**extra, "limit_search": True}, descriptors=("sift", "orb")))
    assert sorted((c["case_id"], c["seed"], c["frame"]) for c in full) == \
        sorted((c["case_id"], c["seed"], c["frame"]) for c in limits)
    groups: dict[str, list[dict]] = {}
    for c in limits:
        groups.setdefault(c["group"], []).append(c)
    assert len(groups) == 2 * 2 * 2 * 2  # objects x axes x signs x seeds
    for cases in groups.values():
        assert len({(c["object"], c["axis"], c["sign"], c["seed_index"]) for c in cases}) == 1
        assert [c["angle_deg"] for c in cases] == sorted(c["angle_deg"] for c in cases)
    assert len({c["group"] for c in full}) == len(full) // 2  # the full grid: one group per frame


@pytest.mark.parametrize("extra, message", [({"limit_search": "yes"}, "must be true, false or a list"),
                                            ({"limit_search": True, "bop_results": "x"}, "needs every frame")])
def test_limit_search_bad_option(extra, message):
    with pytest.raises(InputError, match=message):
        ROTATION.cases(SuiteOptions(extra=extra, descriptors=("sift",)))


@pytest.mark.slow
def test_limit_search_gives_the_full_grid_s_limits_and_rows_from_fewer_frames(tmp_path):
    def run(limits, name):
        extra = {"objects": 1, "angles": [0, 40, 55, 70, 85], "limit_search": limits}
        cfg = runner.EvalConfig(suites=("rotation",), descriptors=("sift", "brisk"), seed=4, quick=True, extra=extra)
        summary = runner.run_eval(cfg, tmp_path / name, jobs=1, progress=False).summary["rotation"]
        return summary, read_results(tmp_path / name, "rotation").sort_values("case_id").reset_index(drop=True)

    (full, full_rows), (lim, lim_rows) = run(False, "full"), run(True, "limits")
    for d in ("sift", "brisk"):
        for key in ("max_out_of_plane_deg", "max_out_of_plane_sd_deg", "by_object", "worst_object"):
            assert lim[d][key] == full[d][key]
        assert "recognition_rate" not in lim[d] and "paper" not in lim[d]
    ran = lim_rows[lim_rows["tested"]]
    assert 0 < len(ran) < len(full_rows)  # something stopped early (85 deg is never recognised)
    same = full_rows[full_rows["case_id"].isin(ran["case_id"])].reset_index(drop=True)
    # the same values (a column the untested rows lack is float there, int in the full grid)
    assert_frame_equal(ran.reset_index(drop=True).drop(columns=list(TIMES)), same.drop(columns=list(TIMES)),
                       check_dtype=False)
    # every series stops right after its first failure
    skipped = lim_rows[~lim_rows["tested"].astype(bool)]
    for _, r in skipped.iterrows():
        series = ran[(ran["descriptor"] == r["descriptor"]) & (ran["axis"] == r["axis"]) & (ran["sign"] == r["sign"])]
        assert (~series[series["angle_deg"] < r["angle_deg"]]["recognised"].astype(bool)).any()


def test_limit_scenes_add_a_limit_search_beside_the_grid_seeded_as_the_scene_alone():
    extra = {"objects": 1, "angles": [0, 30], "limit_scenes": ["hard_textures"]}
    cases = ROTATION.cases(SuiteOptions(seed=5, extra=extra, descriptors=("orb",)))
    grid = [c for c in cases if not c.get("limit_scene")]
    side = [c for c in cases if c.get("limit_scene")]
    assert {c["descriptor"] for c in grid} == {"orb"} and {c["descriptor"] for c in side} == {"sift", "asift"}
    assert all(c["stop_at_failure"] for c in side) and not any(c["stop_at_failure"] for c in grid)
    alone = ROTATION.cases(SuiteOptions(seed=5, extra={"objects": 1, "angles": [0, 30], "limit_search": True},
                                        scenes=(side[0]["scene"],), descriptors=("sift", "asift")))
    assert sorted((c["case_id"], c["seed"]) for c in alone) == sorted((c["case_id"][1:], c["seed"]) for c in side)
    assert not {c["case_id"] for c in grid} & {c["case_id"] for c in side}


@pytest.mark.parametrize("extra, message", [({"limit_scenes": "hard_textures"}, "must be a list"),
                                            ({"limit_scenes": ["no_such_scene"]}, "neither a bundled scene"),
                                            ({"limit_scenes": ["hard_textures"], "limit_descriptors": "sift"},
                                             "non-empty list")])
def test_limit_scenes_bad_option(extra, message):
    with pytest.raises(InputError, match=message):
        ROTATION.cases(SuiteOptions(extra=extra, descriptors=("sift",)))


@pytest.mark.slow
def test_limit_scene_summary_is_the_scene_s_own_limit_search(tmp_path):
    def run(extra, name, **kw):
        cfg = runner.EvalConfig(suites=("rotation",), seed=6, quick=True, extra={"objects": 1, "angles": [0, 45, 85],
                                                                                 **extra}, **kw)
        return runner.run_eval(cfg, tmp_path / name, jobs=1, progress=False).summary["rotation"]

    both = run({"limit_scenes": ["hard_textures"], "limit_descriptors": ["sift", "brisk"]}, "both", descriptors=("orb",))
    alone = run({"limit_search": True}, "alone", descriptors=("sift", "brisk"),
                scenes=(str(ROTATION.cases(SuiteOptions(extra={"limit_scenes": ["hard_textures"]}))[-1]["scene"]),))
    block = both["limits"]["hard_textures"]
    for d in ("sift", "brisk"):
        for key in ("max_out_of_plane_deg", "by_object", "worst_object", "worst_object_name", "frames_tested"):
            assert block[d][key] == alone[d][key]
    assert "margin_over_sift_deg" in block["brisk"]["worst_object"]
    assert set(both) - {"limits", "grid"} == {"orb"} and both["grid"]["objects"] == ["coffee"]  # six_objects' first


def test_limit_search_of_some_descriptors_keeps_the_others_on_every_angle():
    options = SuiteOptions(extra={"objects": 1, "angles": [0, 30], "limit_search": ["orb"], "limit_scenes": []}, descriptors=("sift", "orb"))
    cases = ROTATION.cases(options)
    assert {c["descriptor"] for c in cases if c["stop_at_failure"]} == {"orb"}
    assert len({c["group"] for c in cases}) == 4  # one per series (axes x signs)
    rows = [{"case_id": c["case_id"], "scene": c["scene"], "object": c["object"], "axis": c["axis"], "sign": c["sign"],
             "angle_deg": c["angle_deg"], "seed_index": 0, "descriptor": c["descriptor"], "tested": True,
             "recognised": c["angle_deg"] == 0, "false_detections": 0, "time_ms": 1.0, "cpu_ms": 1.0, "epsilon": 0.01,
             **{f"{m}_{k}": 1.0 for m in ("paper", "ippe", "depth_plane")
                for k in ("rot_err_deg", "trans_err_mm", "mssd_mm", "mspd_px", "ms")}} for c in cases]
    summary = ROTATION.summarize(rows, options)
    assert summary["grid"]["limit_search"] == ["orb"]
    assert "recognition_rate" in summary["sift"] and "recognition_rate" not in summary["orb"]
    assert summary["orb"]["max_out_of_plane_deg"] == summary["sift"]["max_out_of_plane_deg"] == {"yaw": 0.0, "pitch": 0.0}
    with pytest.raises(InputError, match="not among the run's descriptors"):
        ROTATION.cases(SuiteOptions(extra={"limit_search": ["kaze"]}, descriptors=("sift",)))


def test_a_full_run_of_the_default_scene_takes_the_default_limit_scenes_and_nothing_else_does():
    from evaluation.suite import SuiteOptions
    from evaluation.suites.rotation_limits import DEFAULT_LIMIT_SCENES, limit_scenes
    from scenes import bundled_scene

    assert limit_scenes(SuiteOptions()) == [bundled_scene(n) for n in DEFAULT_LIMIT_SCENES]
    assert limit_scenes(SuiteOptions(quick=True)) == []
    assert limit_scenes(SuiteOptions(scenes=(bundled_scene("single_object"),))) == []
    assert limit_scenes(SuiteOptions(extra={"limit_scenes": []})) == []
    assert limit_scenes(SuiteOptions(extra={"bop_results": "out"})) == []
