import numpy as np

from hri.perception.benchmark import searches
from hri.perception.features import Features
from hri.perception.matching import FeatureMatcher


def test_search_timing_runs_every_query_match_makes():
    """`searches`: the kNN queries of `FeatureMatcher.match`, per index (per_template: one per
    template; simulated views: the identity view's matcher's too), each the frame's rows by k."""
    rng = np.random.default_rng(0)
    desc = rng.normal(size=(30, 8)).astype(np.float32)
    views = Features(rng.uniform(0, 50, (60, 2)), np.vstack([desc, desc + 0.1]), False, view=np.repeat([0, 1], 30))
    plain = Features(rng.uniform(0, 50, (30, 2)), desc, False)
    frame = desc[:7] + 0.01
    for strategy, templates, n_queries in (("per_template", [plain, plain], 2), ("shared", [plain, plain], 1),
                                           ("shared", [views], 2), ("per_template", [views, plain], 4)):
        matcher = FeatureMatcher(strategy).fit(templates, views_per_point=2)
        out = searches(matcher, frame)()
        assert len(out) == n_queries
        assert all(idx.shape == dist.shape and idx.shape[0] == 7 for idx, dist in out)


def test_side_by_side_times_every_configuration_on_every_frame():
    """`side_by_side`: one summary per detector, in their order, each over ``repeats`` timed frames
    (rounds of `ROUND_FRAMES`, the last one shorter), the same frame detected by both."""
    from skimage import data

    from hri.perception.benchmark import ROUND_FRAMES, side_by_side
    from hri.perception.detector import ObjectDetector
    from hri.perception.synthetic import facing_pose, intrinsics, render_planes
    from hri.perception.template import Template

    template = Template("camera", data.camera(), 0.18)
    K = intrinsics(320, 240, 62.0)
    render = render_planes([(template, facing_pose(0.0, 0.0, 0.5, (0, 10, 0)))], K, (320, 240), background_depth_m=1.2)
    detectors = [ObjectDetector([template]), ObjectDetector([template], flann_checks=16, knn=8)]
    repeats = ROUND_FRAMES + 2
    out = side_by_side(detectors, render, K, repeats)
    assert [m["frames"] for m in out] == [repeats, repeats]
    assert [m["detected"] for m in out] == [1, 1]
    assert all(m["total_ms"] >= m["features_ms"] for m in out)
