import numpy as np
import pytest

from hri.perception.features import Features
from hri.perception.matching import FeatureMatcher
from hri.errors import InputError


def feats(xy, desc):
    return Features(np.asarray(xy, float), np.asarray(desc, np.float32), binary=False)


@pytest.fixture
def rng():
    return np.random.default_rng(0)


@pytest.mark.parametrize("strategy", ["per_template", "shared"])
def test_ratio_test_skips_copies_of_the_same_template_point(strategy, rng):
    """Two descriptors of one template point (asift views, SIFT orientations) do not veto each other."""
    base = rng.normal(size=(40, 16)).astype(np.float32)
    xy = rng.uniform(0, 300, size=(40, 2))
    # Every point appears twice, the copy slightly perturbed and 0.5 px away (another simulated view).
    template = feats(np.vstack([xy, xy + 0.5]), np.vstack([base, base + 0.01 * rng.normal(size=base.shape)]))
    frame = feats(np.zeros((40, 2)), base + 0.02 * rng.normal(size=base.shape))
    m = FeatureMatcher(strategy, knn=4).fit([template]).match(frame)[0]
    assert len(m) == 40
    # A plain Lowe ratio over the two nearest neighbours would reject every one of them.
    m_plain = FeatureMatcher(strategy, knn=4, same_point_px=-1.0).fit([template]).match(frame)[0]
    assert len(m_plain) <= 2


def test_shared_index_ratio_is_within_each_template(rng):
    """Two objects with the same texture: a shared index must not let them suppress each other."""
    desc = rng.normal(size=(50, 32)).astype(np.float32)
    xy = rng.uniform(0, 200, size=(50, 2))
    a, b = feats(xy, desc), feats(xy, desc + 0.001)
    frame = feats(np.zeros((50, 2)), desc + 0.01 * rng.normal(size=desc.shape))
    shared = FeatureMatcher("shared").fit([a, b]).match(frame)
    per = FeatureMatcher("per_template").fit([a, b]).match(frame)
    assert [len(m) for m in shared] == [len(m) for m in per] == [50, 50]
    for ms, mp in zip(shared, per):
        np.testing.assert_array_equal(ms.template_idx, mp.template_idx)
        np.testing.assert_array_equal(ms.frame_idx, mp.frame_idx)
        np.testing.assert_array_equal(ms.template_idx, np.arange(50))  # indices local to each template


def test_binary_hamming_bf_and_lsh(rng):
    desc = rng.integers(0, 256, size=(300, 32), dtype=np.uint8)
    template = Features(rng.uniform(0, 100, (300, 2)), desc, binary=True)
    noisy = desc.copy()
    noisy[:, 0] ^= 1  # one bit flipped: the true neighbour is 1 bit away, the next ~128
    frame = Features(np.zeros((300, 2)), noisy, binary=True)
    for index in ("bf", "lsh"):
        m = FeatureMatcher("shared", binary_index=index).fit([template]).match(frame)[0]
        assert len(m) >= (300 if index == "bf" else 250)
        np.testing.assert_array_equal(m.template_idx, m.frame_idx)


def test_empty_inputs_and_bad_parameters(rng):
    template = feats(rng.uniform(0, 10, (5, 2)), rng.normal(size=(5, 8)))
    empty = feats(np.zeros((0, 2)), np.zeros((0, 8)))
    for strategy in ("shared", "per_template"):
        assert len(FeatureMatcher(strategy).fit([template, empty]).match(empty)[0]) == 0
        assert len(FeatureMatcher(strategy).fit([empty]).match(template)[0]) == 0
    with pytest.raises(InputError):
        FeatureMatcher(ratio=1.5)
    with pytest.raises(InputError):
        FeatureMatcher(binary_index="kd")


def test_matching_is_deterministic(rng):
    desc = rng.normal(size=(2000, 64)).astype(np.float32)
    template = feats(rng.uniform(0, 500, (2000, 2)), desc)
    frame = feats(np.zeros((500, 2)), desc[:500] + 0.3 * rng.normal(size=(500, 64)))
    a = FeatureMatcher("shared", seed=3).fit([template]).match(frame)[0]
    b = FeatureMatcher("shared", seed=3).fit([template]).match(frame)[0]
    np.testing.assert_array_equal(a.template_idx, b.template_idx)
    np.testing.assert_array_equal(a.frame_idx, b.frame_idx)


@pytest.mark.parametrize("strategy", ["per_template", "shared"])
def test_same_point_distance_grows_on_coarse_pyramid_levels(strategy, rng):
    """A point also described on a level shrunk 4x is localised to ~4 px: its copy 6 px away is the same point."""
    base = rng.normal(size=(40, 16)).astype(np.float32)
    xy = rng.uniform(0, 300, size=(40, 2))
    desc = np.vstack([base, base + 0.01 * rng.normal(size=base.shape)]).astype(np.float32)
    frame = feats(np.zeros((40, 2)), base + 0.02 * rng.normal(size=base.shape))
    levels = np.r_[np.ones(40), np.full(40, 0.25)]
    pyramid = Features(np.vstack([xy, xy + [6.0, 0.0]]), desc, False, levels)
    assert len(FeatureMatcher(strategy, knn=4).fit([pyramid]).match(frame)[0]) == 40
    flat = Features(np.vstack([xy, xy + [6.0, 0.0]]), desc, False)  # level 1: 6 px > same_point_px = 3
    assert len(FeatureMatcher(strategy, knn=4).fit([flat]).match(frame)[0]) <= 2


@pytest.mark.parametrize("strategy", ["per_template", "shared"])
def test_identity_view_matches_survive_distractors_from_other_views(strategy, rng):
    """A steep view's copy of ANOTHER point nearer to a frame descriptor than its true point must
    not take the match the identity view alone makes (asift never below its base extractor)."""
    base = rng.normal(size=(40, 16)).astype(np.float32)
    xy = rng.uniform(0, 300, size=(40, 2))
    frame_desc = base + 0.01 * rng.normal(size=base.shape).astype(np.float32)
    distractor = frame_desc + 0.004 * rng.normal(size=base.shape).astype(np.float32)  # another point, seen steeply
    template = Features(np.vstack([xy, np.roll(xy, 1, axis=0)]), np.vstack([base, distractor]), binary=False,
                        level=np.r_[np.ones(40), np.full(40, 0.5)], view=np.r_[np.zeros(40), np.ones(40)].astype(int))
    frame = feats(np.zeros((40, 2)), frame_desc)
    m = FeatureMatcher(strategy).fit([template], views_per_point=2).match(frame)[0]
    assert len(m) == 40 and np.array_equal(m.template_idx, np.arange(40))
    # Pooled over the views alone, the distractors win: every match lands on the wrong point.
    pooled = FeatureMatcher(strategy).fit([Features(template.xy, template.descriptors, False, template.level)],
                                          views_per_point=2).match(frame)[0]
    assert np.all(pooled.template_idx >= 40)


@pytest.mark.parametrize("float_index", ["kdtree", "kmeans", "exact"])
def test_float_indexes_find_near_copies_and_are_reproducible(float_index, rng):
    """The float indexes (FLANN's two, exact search) find a frame of noisy copies of a template's
    descriptors (each copy's true neighbour far nearer than any other), and give the same matches
    for one seed."""
    desc = (rng.random((1500, 128)) * 100).astype(np.float32)
    template = feats(rng.uniform(0, 500, (1500, 2)), desc)
    frame = feats(np.zeros((400, 2)), desc[:400] + rng.normal(scale=1.0, size=(400, 128)).astype(np.float32))
    a = FeatureMatcher("shared", float_index=float_index, seed=5).fit([template]).match(frame)[0]
    b = FeatureMatcher("shared", float_index=float_index, seed=5).fit([template]).match(frame)[0]
    assert len(a) >= 390
    np.testing.assert_array_equal(a.template_idx, a.frame_idx)
    np.testing.assert_array_equal(a.template_idx, b.template_idx)
    with pytest.raises(InputError, match="float_index"):
        FeatureMatcher(float_index="hnsw")
    with pytest.raises(InputError, match="flann_branching"):
        FeatureMatcher(flann_branching=1)


def test_rows_split_over_threads_give_one_call_s_result():
    """`_parallel_rows` with 2 threads (several pieces per thread) returns the rows in order, as one call."""
    import cv2

    from hri.perception.matching import MIN_ROWS_PER_PIECE, _parallel_rows

    q = np.arange(3000 * 4, dtype=np.float32).reshape(3000, 4)
    calls = []

    def search(part):
        calls.append(len(part))
        return part[:, :2].astype(np.int64), part[:, 2:] * 2

    threads = cv2.getNumThreads()
    cv2.setNumThreads(2)
    try:
        idx, dist = _parallel_rows(search, q)
    finally:
        cv2.setNumThreads(threads)
    assert len(calls) > 2 and sum(calls) == 3000 and min(calls) >= MIN_ROWS_PER_PIECE
    assert np.array_equal(idx, q[:, :2].astype(np.int64)) and np.array_equal(dist, q[:, 2:] * 2)


@pytest.mark.parametrize("n_data, k", [(1, 1), (15, 3), (16, 16), (17, 8), (1000, 3), (1203, 9)])
def test_exact_search_returns_the_true_nearest_neighbours(n_data, k, rng):
    """`_ExactKnn` (through `_KnnIndex`) against brute-force float64 distances on SIFT-like integer
    descriptors: the k nearest, their exact distances, in order, equal ones by index (a duplicate
    template descriptor ties at every query); sizes that are and are not a multiple of
    `EXACT_BLOCK`, k from 1 to every descriptor, in several row pieces."""
    import cv2

    from hri.perception.matching import _KnnIndex

    data = rng.integers(0, 40, (n_data, 128)).astype(np.float32)
    data[n_data // 2:n_data // 2 + 1] = data[:1]  # a duplicate: a tie at every query
    q = np.vstack([data[: min(n_data, 300)] + rng.integers(-2, 3, (min(n_data, 300), 128)),
                   rng.integers(0, 40, (600, 128))]).astype(np.float32)
    threads = cv2.getNumThreads()
    cv2.setNumThreads(2)  # 900 rows: three pieces of the exact search over two threads
    try:
        idx, dist = _KnnIndex(data, False, "bf", "exact", 4, 32, 32, 0).query(q, k)
    finally:
        cv2.setNumThreads(threads)
    full = np.sqrt(((q[:, None, :].astype(float) - data[None].astype(float)) ** 2).sum(-1))
    np.testing.assert_array_equal(dist, np.sort(full, axis=1)[:, :k])  # the k smallest, exactly, in order
    np.testing.assert_array_equal(np.take_along_axis(full, idx, axis=1), dist)  # each index at its distance
    assert all(len(set(row)) == k for row in idx.tolist())
    tied = dist[:, 1:] == dist[:, :-1]
    assert np.all(idx[:, 1:][tied] > idx[:, :-1][tied]) and (tied.any() or k == 1)  # equal distances by index


def _ratio_select_reference(idx, dist, pool, n_labels, ratio, same_point_px):
    """The module docstring's ratio test, row by row and label by label in plain Python."""
    rows = [[] for _ in range(n_labels)]
    for r in range(len(idx)):
        finite = [d for d in dist[r] if np.isfinite(d)]
        for t in range(n_labels):
            cols = [j for j in range(idx.shape[1]) if idx[r, j] >= 0 and pool.labels[idx[r, j]] == t]
            if not cols:
                continue
            f, p1 = cols[0], idx[r, cols[0]]
            d2 = max(finite)  # no second neighbour: the k-th distance bounds it
            for j in cols[1:]:
                pj = idx[r, j]
                if np.linalg.norm(pool.xy[pj] - pool.xy[p1]) > same_point_px / min(pool.level[pj], pool.level[p1]):
                    d2 = dist[r, j]
                    break
            rows[t].append((r, p1, dist[r, f], dist[r, f] < ratio * d2))
    return rows


@pytest.mark.parametrize("n_labels, k", [(1, 3), (3, 6), (6, 13)])
def test_vectorised_ratio_test_equals_the_row_by_row_rule(n_labels, k, rng):
    """`_ratio_select` (all rows and neighbours at once) keeps exactly the reference loop's nearest
    points, distances and verdicts: neighbours of several labels interleaved, missing ones (-1),
    copies of one template point within and just beyond the same-point radius on pyramid levels."""
    from hri.perception.matching import _Pool, _ratio_select

    n_points, n = 60, 400
    xy = rng.uniform(0, 40, (n_points, 2))
    xy[1::4] = xy[::4][: len(xy[1::4])] + rng.choice([0.5, 2.9, 3.1, 5.9, 6.1], len(xy[1::4]))[:, None] * [0.6, 0.8]
    pool = _Pool(rng.integers(0, n_labels, n_points), xy, rng.choice([1.0, 0.5, 0.25], n_points),
                 np.zeros(n_points, np.int64))
    idx = np.array([rng.permutation(n_points)[:k] for _ in range(n)])
    dist = np.sort(rng.uniform(1, 10, (n, k)), axis=1)
    dist[:, 1] = np.where(rng.random(n) < 0.2, dist[:, 0], dist[:, 1])  # ties
    missing = rng.random((n, k)) < 0.1
    idx[missing], dist[missing] = -1, np.inf
    got = _ratio_select(idx, dist, pool, n_labels, 0.75, 3.0)
    want = _ratio_select_reference(idx, dist, pool, n_labels, 0.75, 3.0)
    assert sum(len(w) for w in want) >= 0.9 * n and len({keep for w in want for *_, keep in w}) == 2
    for s, w in zip(got, want):
        assert [tuple(x) for x in zip(s.rows.tolist(), s.first.tolist(), s.d1.tolist(), s.keep.tolist())] == \
            [(r, int(p), float(d), bool(keep)) for r, p, d, keep in w]
