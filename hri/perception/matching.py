"""Descriptor matching with Lowe's ratio test (Algorithm 1, line 19), two strategies.

Float descriptors (sift, kaze, asift over sift) use FLANN's randomised kd-trees; binary ones
(akaze, brisk, orb) the Hamming distance, brute force (``binary_index="bf"``, exact) or FLANN's
LSH (``"lsh"``, approximate).

Strategies:
- ``per_template`` (the paper): one index per template; every frame descriptor is queried against
  each template in turn, so the cost grows with the number of objects.
- ``shared`` (find-object's inverted search): all templates' descriptors in ONE index, each
  labelled with its template; one kNN query per frame descriptor; the neighbours are grouped by
  template.

The ratio test, identical in both strategies: for a frame descriptor and a template, d1 is the
distance to its nearest neighbour in that template and d2 the distance to the nearest neighbour
*in the same template* lying more than ``same_point_px`` template pixels away from the first
(a different template location). The match is kept when d1 < ratio * d2. Comparing within one
template keeps a shared index from letting one object's features veto another's (a plain ratio
over the two nearest neighbours of a shared index would compare across objects, and two similar
templates would suppress each other); the location condition stops two descriptors of the same
template point (SIFT's extra orientations, asift's simulated views, template pyramid levels) from
failing the test against each other; for keypoints from template pyramid levels the distance is
``same_point_px / level`` of the coarser of the two (`Features.level`: a point found on a level
shrunk by ``level`` is localised to about 1 / level pixels). When the k returned neighbours hold
no valid second neighbour, d2 is bounded below by the k-th distance and that bound is used,
which can only reject, never admit, a match. A frame descriptor may match several templates.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hri.errors import InputError
from hri.perception.features import Features

STRATEGIES = ("per_template", "shared")


@dataclass
class Matches:
    """Good matches between a frame and one template: indices into each side's Features."""

    frame_idx: np.ndarray
    template_idx: np.ndarray
    distance: np.ndarray

    def __len__(self) -> int:
        return len(self.frame_idx)


class _KnnIndex:
    """kNN over one descriptor array: kd-tree (float), brute-force Hamming or LSH (binary)."""

    def __init__(self, descriptors: np.ndarray, binary: bool, binary_index: str, trees: int, checks: int, seed: int):
        self.data = descriptors
        self.binary = binary
        self.binary_index = binary_index
        self.checks = checks
        self._flann = None
        if len(descriptors) == 0:
            return
        if not binary:
            cv2.setRNGSeed(seed)  # FLANN's randomised trees draw from OpenCV's RNG
            self._flann = cv2.flann_Index(descriptors, {"algorithm": 1, "trees": trees})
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
        if self._flann is not None:
            i, d = self._flann.knnSearch(q, k_eff, params={"checks": self.checks})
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


def _ratio_select(idx, dist, labels, xy, level, label, ratio, same_point_px) -> Matches:
    """The ratio test of the module docstring for one template ``label`` over kNN results."""
    valid = idx >= 0
    if len(labels) == 0 or not valid.any():
        return Matches(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))
    safe = np.where(valid, idx, 0)
    mask = valid & (labels[safe] == label)
    rows = np.nonzero(mask.any(axis=1))[0]
    if len(rows) == 0:
        return Matches(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))
    mask, safe, dist_r = mask[rows], safe[rows], dist[rows]
    first = mask.argmax(axis=1)
    r = np.arange(len(rows))
    d1 = dist_r[r, first]
    p1 = xy[safe[r, first]]
    radius = same_point_px / np.minimum(level[safe], level[safe[r, first]][:, None])
    far = np.linalg.norm(xy[safe] - p1[:, None, :], axis=2) > radius
    later = np.arange(idx.shape[1])[None, :] > first[:, None]
    second_mask = mask & far & later
    has2 = second_mask.any(axis=1)
    d2 = np.where(has2, dist_r[r, second_mask.argmax(axis=1)], _last_finite(dist_r))
    keep = d1 < ratio * d2
    return Matches(rows[keep], safe[r, first][keep], d1[keep])


def _last_finite(dist: np.ndarray) -> np.ndarray:
    finite = np.where(np.isfinite(dist), dist, -np.inf)
    return finite.max(axis=1)


class FeatureMatcher:
    """Matches a frame's features against templates' features (see the module docstring).

    ``ratio``: Lowe's ratio. ``knn``: neighbours per query (default 3 per template for plain
    descriptors, 8 for asift or a template pyramid, shared: + 1 per further template).
    ``same_point_px``: template pixels within which two neighbours count as the same point
    (divided by the pyramid level, see the module docstring). ``flann_trees``/``flann_checks``:
    kd-tree / LSH search effort. ``seed`` makes the randomised trees reproducible.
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
    ) -> None:
        if strategy not in STRATEGIES:
            raise InputError(f"unknown matcher {strategy!r}; choose one of: {', '.join(STRATEGIES)}")
        if not 0 < ratio <= 1:
            raise InputError(f"ratio must be in (0, 1], got {ratio}")
        if knn is not None and knn < 2:
            raise InputError(f"knn must be >= 2, got {knn}")
        if binary_index not in ("bf", "lsh"):
            raise InputError(f"binary_index must be 'bf' or 'lsh', got {binary_index!r}")
        self.strategy = strategy
        self.ratio = float(ratio)
        self.knn = knn
        self.same_point_px = float(same_point_px)
        self.flann_trees = int(flann_trees)
        self.flann_checks = int(flann_checks)
        self.binary_index = binary_index
        self.seed = int(seed)

    def fit(self, templates: list[Features], views_per_point: int = 1) -> "FeatureMatcher":
        """Builds the index(es) once. ``views_per_point`` > 1 (asift views, pyramid levels) raises the default k."""
        self.n_templates_ = len(templates)
        self.binary_ = templates[0].binary if templates else False
        per_k = self.knn or (8 if views_per_point > 1 else 3)
        self.k_ = per_k if self.strategy == "per_template" else (self.knn or per_k + len(templates) - 1)
        if self.strategy == "per_template":
            self.indexes_ = [self._index(t.descriptors) for t in templates]
            self.labels_ = [np.zeros(len(t), np.int64) for t in templates]
            self.xy_ = [t.xy for t in templates]
            self.level_ = [t.level for t in templates]
        else:
            self.offsets_ = np.cumsum([0] + [len(t) for t in templates])
            desc = np.vstack([t.descriptors for t in templates]) if templates else np.zeros((0, 1))
            self.indexes_ = [self._index(np.ascontiguousarray(desc))]
            self.labels_ = [np.repeat(np.arange(len(templates)), [len(t) for t in templates])]
            self.xy_ = [np.vstack([t.xy for t in templates]) if templates else np.zeros((0, 2))]
            self.level_ = [np.concatenate([t.level for t in templates]) if templates else np.ones(0)]
        return self

    def _index(self, descriptors: np.ndarray) -> _KnnIndex:
        return _KnnIndex(descriptors, self.binary_, self.binary_index, self.flann_trees, self.flann_checks, self.seed)

    def match(self, frame: Features) -> list[Matches]:
        """Good matches per template, in the order given to `fit`."""
        if frame.binary != self.binary_:
            raise ValueError("frame and template descriptors differ in kind (binary vs float)")
        out = []
        if self.strategy == "per_template":
            for index, labels, xy, level in zip(self.indexes_, self.labels_, self.xy_, self.level_):
                idx, dist = index.query(frame.descriptors, self.k_)
                out.append(_ratio_select(idx, dist, labels, xy, level, 0, self.ratio, self.same_point_px))
            return out
        idx, dist = self.indexes_[0].query(frame.descriptors, self.k_)
        for t in range(self.n_templates_):
            m = _ratio_select(idx, dist, self.labels_[0], self.xy_[0], self.level_[0], t, self.ratio,
                              self.same_point_px)
            m.template_idx = m.template_idx - self.offsets_[t]
            out.append(m)
        return out
