"""Descriptor matching with Lowe's ratio test (Algorithm 1, line 19), two strategies.

Float descriptors (sift, kaze, asift over sift) use a FLANN index (``float_index``: randomised
kd-trees by default, or a hierarchical k-means tree) or exact search by one matrix product
(``"exact"``); binary ones (akaze, brisk, orb) the
Hamming distance, brute force (``binary_index="bf"``, exact) or FLANN's
LSH (``"lsh"``, approximate).

Strategies:
- ``per_template`` (the paper): one index per template; every frame descriptor is queried against
  each template in turn, so the cost grows with the number of objects.
- ``shared`` (find-object's inverted search): all templates' descriptors in ONE index, each
  labelled with its template; one kNN query per frame descriptor; the neighbours are grouped by
  template.

The ratio test, identical in both strategies: for a frame descriptor and a template, d1 is the
distance to its nearest neighbour in that template and d2 the distance to the nearest neighbour
*in the same template* lying more than ``same_point_px`` template pixels away from the first (a
different template location). The match is kept when d1 < ratio * d2. Comparing within one
template keeps a shared index from letting one object's features veto another's (a plain ratio
over the two nearest neighbours of a shared index would compare across objects, and two similar
templates would suppress each other); the location condition stops two descriptors of the same
template point (SIFT's extra orientations, asift's simulated views, template pyramid levels) from
failing the test against each other; the distance is ``same_point_px / level`` of the coarser of
the two (`Features.level`: a point found on a pyramid level shrunk by s, in an asift view tilted
by t, is localised to about t / s pixels). When the k returned neighbours hold no valid second
neighbour, d2 is bounded below by the k-th distance, a bound that can only reject, never admit,
a match. A frame descriptor may match several templates.

Simulated views (asift, `Features.view`): a match the identity view alone passes is kept (the
union with the test run on the identity view's descriptors only, exactly the base extractor's own
test). Pooled over all views, a true match's k neighbours can all be copies of its own point
from other views (d2 then only bounded), or its second neighbour another point seen from a steep
view, which on a low-texture face rejected the matches SIFT alone keeps (issue 19); so asift
keeps every match its base extractor makes. The identity view's smaller template levels (the
base's pyramid, `hri.perception.asift.Asift.template_views`) take part in the identity view's
test only: the pooled test is over the full-size level's views, as before those levels existed,
so asift is its one-level self plus its base's matches on the smaller levels. Rotation suite,
limit search, asift max yaw / pitch (deg) with SIFT's three levels, levels pooled too / out of the
pooled test (one level before): hard_textures seed 1 39.7 / 37.5, 40.8 / 37.8 (38.9 / 36.9),
seed 2 40.3 / 37.2, 40.3 / 36.4 (40.3 / 36.7); six_objects seed 1 63.8 / 58.8, 62.9 / 59.2 (64.2 /
59.2): alike, and either way every object at least as far as SIFT. Keeping both matches of a
frame descriptor that the two tests send to different points (41.9 / 38.9 at hard_textures seed
2, 42.2 / 38.1 at seed 1) fitted a wrong but consistent homography on the low-texture face (20
inliers, corners 31 px off at 30 deg pitch; SIFT 40 deg): rejected.
More matches are not a better fit, though: on a low-texture face one pooled match the 3 px RANSAC
threshold admits among 15 moves the corners 5.5 px (hard_textures, seed 0, face-on: SIFT 1.1 px).
So the detector fits a template's identity-view matches (`Matches.identity`) alone first, which is
its base extractor's own fit, and the union only when that fit is rejected: asift detects every
frame its base detects, the same way (`hri.perception.detector.ObjectDetector`).
"""

from __future__ import annotations

import functools
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import cv2
import numpy as np

from hri.errors import InputError
from hri.perception.features import Features

STRATEGIES = ("per_template", "shared")
FLOAT_INDEXES = ("kdtree", "kmeans", "exact")
# Default float index "kdtree" (4 trees, 32 checks). "kmeans" (32 branches, 32 checks; issue 19,
# item 1) searches the benchmark's 6-in-6 frame (1633 queries into 5443 SIFT descriptors, one
# thread) in about 15-25 % less CPU (matching stage 24-27 vs 29-30 ms) and keeps 96-98 % of the
# ratio-test matches exact search keeps (kd forest 94-99 %); on the rotation suite, validation seed
# 1, six_objects, angles 0,20,30..70, SIFT max yaw / pitch 49.6 / 49.2 deg either way (kdtree of 1
# tree: 49.6 / 47.9; kmeans of 16 branches: 49.6 / 48.8). It is not the default: on the full grid
# of validation seed 1 (below) it loses SIFT's yaw and ASIFT's limits. (An earlier session also
# looked at the test seed 0 here, 49.6 / 49.2 against 51.2 / 50.0; that figure chose nothing, the
# seed-1 figures below decide.) For asift it also fits slowly (52522 descriptors of six templates:
# 2.4 s against 0.4 s).
# Cheaper searches measured again on the full rotation grid, validation seed 1 (sift and asift, issue 19
# item 1, 2026-12-18), max out-of-plane yaw / pitch against the default's sift 50.4 / 49.2 and asift
# 64.2 / 59.2 deg: a kd forest of 2 trees (a quarter less search CPU on the 6-in-6 frame) sift
# 50.8 / 48.8, asift 62.1 / 57.9; "kmeans" (32 branches, 32 checks) sift 49.2 / 49.2, asift
# 62.1 / 57.5. Both lose matches that matter, so the default stays. PCA-reduced descriptors for the
# kd search (16-48 of 128 dimensions, the 128-D distances re-ranked) and the full 128-D PCA rotation
# kept no more of the exact search's matches per unit of search time on that frame (FLANN's cost
# follows the checks, hardly the dimension), so they were not built.
# "exact" (`_ExactKnn`, issue 19 item 1, 2026-12-18) is faster than the kd forest only for small
# indexes: the benchmark's frames (972 and 1633 SIFT queries) against its first 1..6 templates,
# matching-stage CPU exact / kd forest, interleaved, load ~8: 871 descriptors 0.64-0.66x, 1324
# 0.83-0.87x, 1633 1.03-1.06x, 2151 1.33x, 5443 1.97-2.10x (the GEMM grows with the descriptors,
# FLANN's 32 checks hardly). It is not the default, not even for small indexes: it keeps FEWER
# ratio-test matches (1-in-1 frame: 159 against the forest's 172, 158 in common; the forest misses
# true second neighbours, and the k-th distance bound is then looser, which lets weaker matches
# pass), and that costs limits. Validation seed 1, full grids, against the kd forest: rotation
# suite, six_objects, exact everywhere: sift 47.9 / 49.2 deg yaw / pitch against 50.4 / 49.2, asift
# 62.9 / 57.5 against 64.2 / 59.2; scenes/single_object.toml: sift 52.5 / 55.0 and asift 65.0 /
# 65.0 both ways; with exact up to 1500 descriptors (one or two templates) and the forest above:
# sweep suite (development population) sift max yaw at 0.5 m 60 -> 50 deg, recognition 0.630 ->
# 0.593, kaze 50 -> 40 deg; multi_object the same detections. (Exact search with a looser ratio
# might recover them; not tried.)
# Where the 6-in-6 overhead goes (issue 19 item 1, 2026-12-18, load average 14-16 on the 2 cores):
# the kd forest's search. The benchmark's new search / features column (the search alone after
# each frame) is 0.20-0.28 of total / features 1.26-1.35; the ratio test is 2 ms of CPU, the six
# homographies and poses together 0.03-0.06 of the feature stage. Fewer checks loosen the test
# rather than keep its matches: 6-in-6 frame, one thread, checks 32 / 24 / 16: search 38 / 27 / 25
# ms CPU, 819 / 865 / 1114 ratio-test matches of which 819 / 785 / 749 are the 32-check ones, RANSAC
# inliers the same within 1-4 per object (on validation data: below).
# On validation data (issue 19 item 1, 2026-12-18; rotation suite, sift, seeds 1 and 2, per-object
# max yaw and pitch, 2.5 deg grid) the limits move with the forest's random trees alone: this
# default with FLANN seed 1 / 2 instead of 0, six_objects' mean per-object limit 51.35 -> 51.04 /
# 51.04 deg, coins' pitch at seed 2 45 -> 42.5 / 42.5 (the loss once put on 16 checks), hard_textures
# sift 33.40 -> 33.13 / 33.47, asift 38.82 -> 39.03 / 38.75; of the 96 (seed, object, axis) limits 12 /
# 13 fall and 12 / 12 rise, single ones by up to 7.5 deg (low_texture's sift pitch, seed 1, 40 -> 32.5).
# A cheaper search is so judged by its mean over forest seeds against the default's (51.15 / 33.33 /
# 38.87 over seeds 0-2), not one draw against seed 0 (the best of the three on six_objects).
# Search CPU, one thread (`python -m hri.perception.benchmark --params ...` times them side by side):
#   checks, k (`knn`)  6-in-6 ms  its ratio-test matches within 3 px of   1-in-1 ms  mean limits six_objects /
#                      (1633 queries,  the fitted homography / farther     (972 into   hard_textures sift / asift
#                      7797 indexed)                                      1374)        (forest seeds)
#   32, 13 (default)   21.6           652 / 167                           10.0         51.15 / 33.33 / 38.87 (0-2)
#   24, 13             17.0           654 / 211                            7.9         51.21 / 33.38 / 39.01 (0-2)
#   24, 8              15.9           650 / 122                            7.9         50.83 / 33.19 / 38.82 (0)
#   16, 13             12.6           646 / 468                            5.8         (coins' pitch 42.5 at both seeds)
#   16, 8              11.7           643 / 175                            5.8         50.89 / 32.81 / 38.85 (0, 1)
# (k: neighbours per query; the default's shared k is 8 + 1 per further template, 1-in-1 8.) With k
# 13 few checks fill the result with whatever they visited and the k-th distance, the test's bound
# when no second neighbour is found, admits outliers; k 8 keeps them out, but both k-8 rows lose
# about 0.3 deg of six_objects' mean (every forest seed of the default is above them), 16 checks half
# a degree of hard_textures' too. 24 checks with k 13 keep the means over forest seeds 0-2 (51.35 /
# 50.73 / 51.56 on six_objects; coins at least the default's at each seed; of the 96 seed-averaged
# limits 12 lower, 17 higher), but at seed 0 against seed 0 6 of the 96 fall (5 rise), as any
# reseed's do, and asift and kaze on six_objects and the other suites were not run with it: not made
# the default (a one-line change, ``flann_checks=24``, for whoever judges by the mean over seeds).
# multi_object recall 1.0 in all of these.
# What they buy, `--params '{}' --params '{"flann_checks": 24}' --params '{"flann_checks": 16, "knn": 8}'`,
# --repeats 15, three runs at load average 6.7-8.5, medians, total / features 1 in 1, 1 in 6, 6 in 6:
# default 1.17, 1.22, 1.37; 24 checks 1.16, 1.16, 1.32; 16 checks k 8 1.11, 1.13, 1.26 (features /
# OpenCV 0.94-1.09 throughout). Even the rejected 16 checks leave 6 in 6 above 1.15: its search is
# 0.14-0.18 of the feature stage and the six homographies and poses another 6-7 ms.
# Not paying either, on the 6-in-6 frame: PCA of the templates' descriptors to 24 / 32 / 48 dims
# for the kd search (4 trees), k 13 or 19 retrieved, re-ranked by the 128-D distances: 26-31 ms CPU
# at 32 checks, 17-24 at 16 (the re-ranking gather costs what the shorter distances save), keeping
# 646-692 of the 819 default matches against 749 by 16 checks in 128-D; fewer template keypoints: the
# forest's cost hardly follows the index (1374 indexed: 16.6 ms, 7797: 21.6, the same queries), so
# halving the templates' keypoints saves a few percent at most; a ratio test without the (N,
# templates, k) masks (a column loop): 1.72 -> 1.44 ms at 6 templates, 0.38 -> 0.49 at one.
KMEANS_ITERATIONS = 5  # Lloyd iterations per k-means tree node (FLANN's default 11, slower to build; matches not compared)


@dataclass
class Matches:
    """Good matches between a frame and one template: indices into each side's Features."""

    frame_idx: np.ndarray
    template_idx: np.ndarray
    distance: np.ndarray
    # asift: True at the matches of the identity view's own test (its base extractor's matches,
    # in their order), None without simulated views; the detector fits those alone first
    identity: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.frame_idx)


@functools.lru_cache(maxsize=1)
def _thread_pool(threads: int) -> ThreadPoolExecutor:
    """The process's one pool of `threads` threads for `parallel_map` (a new count replaces it)."""
    return ThreadPoolExecutor(max_workers=threads, thread_name_prefix="hri-perception")


def parallel_map(fn, items: list) -> list:
    """``[fn(x) for x in items]``, spread over cv2.getNumThreads() threads of one shared pool when
    there are several threads and items; for calls into OpenCV, which releases the GIL. The
    order of the results is that of ``items``, whatever thread ran each."""
    threads = max(1, cv2.getNumThreads())
    if threads == 1 or len(items) < 2:
        return [fn(x) for x in items]
    return list(_thread_pool(threads).map(fn, items))


# Pieces of rows per thread in `_parallel_rows`: with one piece per thread, a thread the OS
# deschedules (a busy machine) keeps the other waiting; with three, the idle one takes the next
# piece. Benchmark 6-in-6 frame (1633 queries), matching stage median at load average ~20 on
# 2 cores, interleaved: 82 ms with 2 pieces, 75 with 4, 70 with 6 (the same matches).
# Running each piece's ratio test in its worker too (to overlap the other thread's search) gave the
# same matches but was slower, the numpy of one worker holding the GIL the other needs: 6-in-6
# matching, 200 interleaved calls at load average ~8, median 68 against 53 ms (issue 19, item 1).
PIECES_PER_THREAD = 3
# Rows per piece at least: 128 splits the benchmark's 1-in-1 frame (972 queries) into 6 pieces, 3
# per thread (256 gave 3, two on one thread and one on the other: on a free machine 2/3 of the
# search on one thread instead of 1/2); the 6-in-6 frame (1633 queries) gets 6 pieces either way.
# The same matches. Interleaved at load 12-13 the wall figures contradict each other: matching
# stage 33.4 against 40.3 ms (80 calls each), 37.0 against 32.3 (30 detector runs each); idle not measured.
MIN_ROWS_PER_PIECE = 128


def _parallel_rows(search, q: np.ndarray, min_rows: int = MIN_ROWS_PER_PIECE):
    """``search(q)`` -> (indices, distances), with the rows split into up to `PIECES_PER_THREAD`
    pieces of at least ``min_rows`` rows per cv2.getNumThreads() thread (`parallel_map`; each
    row's search is independent of the others, so the result is the same as one call's)."""
    threads = max(1, cv2.getNumThreads())
    if threads == 1 or len(q) < min_rows * 2:
        return search(q)
    parts = parallel_map(search, np.array_split(q, min(PIECES_PER_THREAD * threads, len(q) // min_rows)))
    return np.vstack([p[0] for p in parts]), np.vstack([p[1] for p in parts])


# Columns per block of `_ExactKnn`'s two-stage selection (16 of 16, 32, 64: the fastest on the
# benchmark's 1-in-1 and 6-in-6 frames, the same neighbours; issue 19, item 1).
EXACT_BLOCK = 16


@functools.lru_cache(maxsize=1)
def _blas():
    """numpy's (and OpenCV's) BLAS libraries, for `_ExactKnn`'s one-thread limit (threadpoolctl)."""
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController().select(user_api="blas")


class _ExactKnn:
    """Exact float kNN: squared L2 distances of a block of queries to every indexed descriptor from
    one float32 GEMM (``q.(-2 t) + ||t||^2``; ``||q||^2``, the same for a row, added to the k kept),
    then per row the k smallest in two stages: the minimum of each block of `EXACT_BLOCK` columns
    (column c in block c mod the number of blocks), the k blocks of smallest minima (they hold the
    k nearest: a column outside them has k smaller minima below it), the k smallest of those
    blocks' columns. Equal distances are ordered by index (which of several equal to the k-th
    is returned is fixed by the data, not chosen). SIFT's descriptors are integers up to 255 (OpenCV
    rounds them), so every float32 sum is an exact integer below 2^24 and the distances are
    exact; other float descriptors are ranked to float32 rounding, as FLANN's."""

    def __init__(self, descriptors: np.ndarray):
        t = np.ascontiguousarray(descriptors, np.float32)
        self.blocks = -(-len(t) // EXACT_BLOCK)
        padded = self.blocks * EXACT_BLOCK
        self.t_T = np.zeros((t.shape[1], padded), np.float32)  # -2 t, transposed (exact: a power of two)
        self.t_T[:, :len(t)] = -2.0 * t.T
        self.t_sq = np.full(padded, np.inf, np.float32)  # padding columns: never nearer than a real one
        self.t_sq[:len(t)] = np.einsum("ij,ij->i", t, t)

    def search(self, q: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(indices (N, k), squared distances (N, k) float32), each row sorted by distance; k at
        most the number of indexed descriptors."""
        q = np.ascontiguousarray(q, np.float32)
        n, nb = len(q), self.blocks
        d = q @ self.t_T
        d += self.t_sq
        kb = min(k, nb)
        if kb < nb:
            best = np.argpartition(d.reshape(n, EXACT_BLOCK, nb).min(axis=1), kb - 1, axis=1)[:, :kb]
        else:
            best = np.broadcast_to(np.arange(nb), (n, nb))
        cols = (best[:, :, None] + nb * np.arange(EXACT_BLOCK)).reshape(n, -1)
        v = np.take_along_axis(d, cols, axis=1)
        top = np.argpartition(v, k - 1, axis=1)[:, :k]
        idx, v = np.take_along_axis(cols, top, axis=1), np.take_along_axis(v, top, axis=1)
        order = np.lexsort((idx, v), axis=1)
        v = np.take_along_axis(v, order, axis=1) + np.einsum("ij,ij->i", q, q)[:, None]
        return np.take_along_axis(idx, order, axis=1), v


class _KnnIndex:
    """kNN over one descriptor array: exact by GEMM, kd-trees or a k-means tree (float),
    brute-force Hamming or LSH (binary)."""

    def __init__(self, descriptors: np.ndarray, binary: bool, binary_index: str, float_index: str, trees: int,
                 branching: int, checks: int, seed: int):
        self.data = descriptors
        self.binary = binary
        self.binary_index = binary_index
        self.checks = checks
        self._flann = self._exact = None
        if len(descriptors) == 0:
            return
        if not binary and float_index == "exact":
            self._exact = _ExactKnn(descriptors)
        elif not binary:
            cv2.setRNGSeed(seed)  # FLANN's randomised trees and k-means centres draw from OpenCV's RNG
            params = ({"algorithm": 1, "trees": trees} if float_index == "kdtree" else
                      {"algorithm": 2, "branching": branching, "iterations": KMEANS_ITERATIONS})
            self._flann = cv2.flann_Index(descriptors, params)
        elif binary_index == "lsh":
            cv2.setRNGSeed(seed)
            self._flann = cv2.flann_Index(
                descriptors, {"algorithm": 6, "table_number": 6, "key_size": 12, "multi_probe_level": 1}
            )

    def query(self, q: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """(indices (N, k) int, -1 = none; distances (N, k) float, inf = none), sorted by distance."""
        n = len(q)
        k_eff = min(k, len(self.data))
        idx = np.full((n, k), -1, np.int64)
        dist = np.full((n, k), np.inf)
        if n == 0 or k_eff == 0:
            return idx, dist
        if self._exact is not None:
            with _blas().limit(limits=1):  # one BLAS thread per piece: OpenBLAS's own threads would spin on the other's core
                i, d = _parallel_rows(lambda part: self._exact.search(part, k_eff), q)
            d = np.sqrt(np.maximum(d.astype(float), 0.0))
        elif self._flann is not None:
            i, d = _parallel_rows(lambda part: self._flann.knnSearch(part, k_eff, params={"checks": max(self.checks, k_eff)}), q)
            d = d.astype(float)
            if not self.binary:
                d = np.sqrt(np.maximum(d, 0.0))  # FLANN's L2 is squared
        else:
            d, i = cv2.batchDistance(q, self.data, cv2.CV_32S, normType=cv2.NORM_HAMMING, K=k_eff)
            d = d.astype(float)
        i = i.astype(np.int64)
        bad = (i < 0) | (i >= len(self.data))
        d[bad] = np.inf
        i[bad] = -1
        idx[:, :k_eff], dist[:, :k_eff] = i, d
        return idx, dist


@dataclass
class _Selection:
    """The ratio test's outcome for the frame ``rows`` whose neighbours include the template:
    nearest template point ``first``, its distance ``d1``, ``keep`` (passed)."""

    rows: np.ndarray
    first: np.ndarray
    d1: np.ndarray
    keep: np.ndarray


@dataclass
class _Pool:
    """Per indexed descriptor: template ``labels``, template ``xy``, ``level`` and ``view`` (`Features`)."""

    labels: np.ndarray
    xy: np.ndarray
    level: np.ndarray
    view: np.ndarray


def _ratio_select(idx, dist, pool: _Pool, n_labels: int, ratio, same_point_px) -> list[_Selection]:
    """The ratio test of the module docstring for every template label 0..n_labels-1 over kNN
    results (N, k), all neighbours at once: per row and label, the first column of that label
    (the nearest neighbour) and the first later column of that label lying farther than
    ``same_point_px / level`` from it (the second)."""
    n, k = idx.shape
    if not len(pool.labels):  # an empty index: no neighbours
        return [_Selection(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0, bool))] * n_labels
    valid = idx >= 0
    safe = np.where(valid, idx, 0)
    lab = np.where(valid, pool.labels[safe], -1)
    of_label = lab[:, None, :] == np.arange(n_labels)[:, None]  # (N, labels, k)
    first = _first_true(of_label, k)  # (N, labels) column of the nearest neighbour, k: none
    fc = np.take_along_axis(first, np.maximum(lab, 0), axis=1)  # (N, k) the nearest's column of each entry's label
    p1 = np.take_along_axis(safe, np.minimum(fc, k - 1), axis=1)
    radius = same_point_px / np.minimum(pool.level[safe], pool.level[p1])
    x, y = pool.xy[:, 0], pool.xy[:, 1]
    dx, dy = x[safe] - x[p1], y[safe] - y[p1]
    other = valid & (np.arange(k) > fc) & (np.sqrt(dx * dx + dy * dy) > radius)  # np.linalg.norm's arithmetic
    second = _first_true(of_label & other[:, None, :], k)  # column of the nearest other location
    bound = _last_finite(dist) if n else np.zeros(0)
    out = []
    for t in range(n_labels):
        r = np.nonzero(first[:, t] < k)[0]
        f, s2 = first[r, t], second[r, t]
        d1 = dist[r, f]
        d2 = np.where(s2 < k, dist[r, np.minimum(s2, k - 1)], bound[r])
        out.append(_Selection(r, safe[r, f], d1, d1 < ratio * d2))
    return out


def _first_true(mask: np.ndarray, none: int) -> np.ndarray:
    """Index of the first True along the last axis of ``mask``, ``none`` where there is none."""
    i = mask.argmax(axis=-1)
    return np.where(np.take_along_axis(mask, i[..., None], axis=-1)[..., 0], i, none)


def _last_finite(dist: np.ndarray) -> np.ndarray:
    finite = np.where(np.isfinite(dist), dist, -np.inf)
    return finite.max(axis=1)


def _select(index: "_KnnIndex", q: np.ndarray, k: int, pool: _Pool, n_labels: int, ratio, same_point_px) -> list[Matches]:
    """Ratio-test matches of frame descriptors ``q`` per template label."""
    idx, dist = index.query(q, k)
    return [Matches(s.rows[s.keep], s.first[s.keep], s.d1[s.keep])
            for s in _ratio_select(idx, dist, pool, n_labels, ratio, same_point_px)]


class FeatureMatcher:
    """Matches a frame's features against templates' features (see the module docstring).

    ``ratio``: Lowe's ratio. ``knn``: neighbours per query (default 3 per template for plain
    descriptors, 8 for asift or a template pyramid, shared: + 1 per further template).
    ``same_point_px``: template pixels within which two neighbours count as the same point
    (divided by the pyramid level, see the module docstring). ``flann_trees``/``flann_checks``:
    search effort: trees of the kd forest / descriptors compared per query (kd forest, k-means tree, LSH).
    ``float_index``: the index for float descriptors, ``"kdtree"`` (FLANN's randomised kd forest of
    ``flann_trees`` trees), ``"kmeans"`` (FLANN's hierarchical k-means tree, ``flann_branching``
    children per node) or ``"exact"`` (`_ExactKnn`); None (default): kdtree (`FLOAT_INDEXES` says why).
    ``seed`` makes the randomised trees and k-means centres reproducible.
    """

    def __init__(
        self,
        strategy: str = "shared",
        ratio: float = 0.75,
        knn: int | None = None,
        same_point_px: float = 3.0,
        flann_trees: int = 4,
        flann_checks: int = 32,
        binary_index: str = "bf",
        seed: int = 0,
        float_index: str | None = None,
        flann_branching: int = 32,
    ) -> None:
        if strategy not in STRATEGIES:
            raise InputError(f"unknown matcher {strategy!r}; choose one of: {', '.join(STRATEGIES)}")
        if not 0 < ratio <= 1:
            raise InputError(f"ratio must be in (0, 1], got {ratio}")
        if knn is not None and knn < 2:
            raise InputError(f"knn must be >= 2, got {knn}")
        if binary_index not in ("bf", "lsh"):
            raise InputError(f"binary_index must be 'bf' or 'lsh', got {binary_index!r}")
        if float_index is not None and float_index not in FLOAT_INDEXES:
            raise InputError(f"float_index must be one of {', '.join(FLOAT_INDEXES)}, got {float_index!r}")
        if isinstance(flann_branching, bool) or not isinstance(flann_branching, int) or flann_branching < 2:
            raise InputError(f"flann_branching must be an integer >= 2, got {flann_branching!r}")
        self.strategy = strategy
        self.ratio = float(ratio)
        self.knn = knn
        self.same_point_px = float(same_point_px)
        self.flann_trees = int(flann_trees)
        self.flann_checks = int(flann_checks)
        self.binary_index = binary_index
        self.seed = int(seed)
        self.float_index = float_index
        self.flann_branching = flann_branching

    def fit(self, templates: list[Features], views_per_point: int = 1) -> "FeatureMatcher":
        """Builds the index(es) once. ``views_per_point`` > 1 (asift views, pyramid levels) raises the default k."""
        self.n_templates_ = len(templates)
        self.binary_ = templates[0].binary if templates else False
        views = any(len(t) and t.view.max() > 0 for t in templates)  # simulated views (module docstring)
        self.pooled_idx_ = [np.flatnonzero((t.view != 0) | (t.level >= 1.0)) for t in templates] if views else None
        everything, templates = templates, templates if not views else [
            Features(t.xy[i], t.descriptors[i], t.binary, t.level[i], t.view[i]) for t, i in zip(templates, self.pooled_idx_)]
        self.float_index_ = self.float_index or "kdtree"
        per_k = self.knn or (8 if views_per_point > 1 else 3)
        self.k_ = per_k if self.strategy == "per_template" else (self.knn or per_k + len(templates) - 1)
        if self.strategy == "per_template":
            self.indexes_ = [self._index(t.descriptors) for t in templates]
            self.pools_ = [_Pool(np.zeros(len(t), np.int64), t.xy, t.level, t.view) for t in templates]
        else:
            self.offsets_ = np.cumsum([0] + [len(t) for t in templates])
            desc = np.vstack([t.descriptors for t in templates]) if templates else np.zeros((0, 1))
            self.indexes_ = [self._index(np.ascontiguousarray(desc))]
            labels = np.repeat(np.arange(len(templates)), [len(t) for t in templates])
            if templates:
                self.pools_ = [_Pool(labels, *(np.concatenate([getattr(t, f) for t in templates])
                                               for f in ("xy", "level", "view")))]
            else:
                self.pools_ = [_Pool(labels, np.zeros((0, 2)), np.ones(0), np.zeros(0, np.int64))]
        self.identity_ = None
        if views:  # simulated views: the identity view's own test too
            self.identity_idx_ = [np.flatnonzero(t.view == 0) for t in everything]
            subsets = [Features(t.xy[i], t.descriptors[i], t.binary, t.level[i]) for t, i in zip(everything, self.identity_idx_)]
            self.identity_ = FeatureMatcher(self.strategy, self.ratio, self.knn, self.same_point_px, self.flann_trees,
                                            self.flann_checks, self.binary_index, self.seed, self.float_index_,
                                            self.flann_branching)
            self.identity_.fit(subsets, views_per_point=max(len(set(t.level.tolist())) for t in subsets))
        return self

    def _index(self, descriptors: np.ndarray) -> _KnnIndex:
        return _KnnIndex(descriptors, self.binary_, self.binary_index, self.float_index_, self.flann_trees,
                         self.flann_branching, self.flann_checks, self.seed)

    def match(self, frame: Features) -> list[Matches]:
        """Good matches per template, in the order given to `fit`."""
        if frame.binary != self.binary_:
            raise ValueError("frame and template descriptors differ in kind (binary vs float)")
        if self.strategy == "per_template":
            out = [_select(index, frame.descriptors, self.k_, pool, 1, self.ratio, self.same_point_px)[0]
                   for index, pool in zip(self.indexes_, self.pools_)]
        else:
            out = _select(self.indexes_[0], frame.descriptors, self.k_, self.pools_[0], self.n_templates_,
                          self.ratio, self.same_point_px)
            for t, m in enumerate(out):
                m.template_idx = m.template_idx - self.offsets_[t]
        if self.pooled_idx_ is not None:
            for m, idx in zip(out, self.pooled_idx_):
                m.template_idx = idx[m.template_idx]
        if self.identity_ is not None:
            out = [_union(own, first, idx) for own, first, idx in zip(self.identity_.match(frame), out, self.identity_idx_)]
        return out


def _union(identity: Matches, pooled: Matches, identity_idx: np.ndarray) -> Matches:
    """The identity view's matches (indices mapped to all views') plus the pooled test's matches
    of the other frame descriptors, ordered by frame descriptor."""
    rest = ~np.isin(pooled.frame_idx, identity.frame_idx)
    frame_idx = np.concatenate([identity.frame_idx, pooled.frame_idx[rest]])
    order = np.argsort(frame_idx, kind="stable")
    own = np.concatenate([np.ones(len(identity), bool), np.zeros(int(rest.sum()), bool)])
    return Matches(frame_idx[order], np.concatenate([identity_idx[identity.template_idx], pooled.template_idx[rest]])[order],
                   np.concatenate([identity.distance, pooled.distance[rest]])[order], own[order])
