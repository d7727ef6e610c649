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
