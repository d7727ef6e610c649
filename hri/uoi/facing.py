"""Facing state from sequences of face landmarks (Algorithm 2, lines 7-13; Section 4.3.1, Table 4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from sklearn.decomposition import PCA
from sklearn.pipeline import Pipeline

from hri.errors import InputError
from hri.landmarks.face import N_MESH
from hri.uoi.features import normalize_landmarks

# The six classifiers of Table 4, configured as in scikit-learn's "classifier comparison" example,
# whose names Table 4 uses.
CLASSIFIERS = ("nearest_neighbors", "gaussian_process", "decision_tree", "random_forest", "adaboost", "naive_bayes")

DEFAULT_MODEL = Path(__file__).parent / "data" / "facing_model.skops"

# The facing decision of `FacingClassifier.decide` (and so of `UserOfInterest`): the probability of
# facing at least this. Not 0.5: the shipped Gaussian process answers ~0.5 for a mesh unlike its
# training data, and face mesh fits a frontal-looking mesh over the cheek and ear of a head in full
# profile (90 deg, the Figure 23 scenes' people looking at each other): on the development
# population (uoi suite, seeds 1 and 2) those meshes scored 0.48-0.55 and three of them were called
# facing. Chosen in the gap between them and the stored development facing dataset's facing samples
# (lowest 0.77; not-facing samples at most 0.48 but one error at 0.85). In the seed-1 run with it, a
# re-render turned 26 deg at 0.37 m (glasses_low_bald_heavy) scored 0.62: right, but near the line.
# The model retrained on the dataset re-rendered with the suite's face finder (`fill_windows`, seed
# 101, 2026-12-18): facing samples lowest 0.80 (training split) / 0.81 (test split), not-facing at
# most 0.40 / 0.41; the threshold still in the gap (not re-chosen).
FACING_THRESHOLD = 0.65
# Below FACING_THRESHOLD and at least this, the model cannot place the mesh, facing or turned away
# (`FacingClassifier.unplaced`): `UserOfInterest` then makes no speaking decision, as the mouth it
# would read is not the person's. On the development population (uoi suite, seeds 1 and 2) six
# meshes scored 0.48-0.55 (five heads in full profile, one 57 deg head whose mesh flipped to -108 deg)
# and all six read a closed mouth on a speaker; turned heads read right scored 0.20-0.35 in the
# frames printed, and the stored development facing dataset's not-facing samples at most 0.36
# (training split; 0.40 and 0.48 in the test split; with the model retrained on the re-rendered
# dataset, 2026-12-18: 0.40 / 0.41). Checked after: over every Figure 23 person
# given an undecided frame with it (dev seed 1 spread and per_group=full on the seven hardest
# groups and quick; seed 2 spread), the speaking rule had been right in 3 of those people's 85
# scored frames without it (the 3: a 51 deg head scoring 0.45, skin_VI_side).
UNPLACED_FROM = 0.4

# Every type the shipped model file may contain; loading refuses anything else.
_TRUSTED_PREFIXES = ("sklearn.", "numpy.")


def make_classifier(name: str, seed: int = 0):
    """A fresh scikit-learn classifier for one of `CLASSIFIERS`."""
    from sklearn.ensemble import AdaBoostClassifier, RandomForestClassifier
    from sklearn.gaussian_process import GaussianProcessClassifier
    from sklearn.gaussian_process.kernels import RBF
    from sklearn.naive_bayes import GaussianNB
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.tree import DecisionTreeClassifier

    makers = {
        "nearest_neighbors": lambda: KNeighborsClassifier(3),
        "gaussian_process": lambda: GaussianProcessClassifier(1.0 * RBF(1.0), random_state=seed),
        "decision_tree": lambda: DecisionTreeClassifier(max_depth=5, random_state=seed),
        "random_forest": lambda: RandomForestClassifier(max_depth=5, n_estimators=10, max_features=1, random_state=seed),
        "adaboost": lambda: AdaBoostClassifier(random_state=seed),
        "naive_bayes": lambda: GaussianNB(),
    }
    if name not in makers:
        raise InputError(f"unknown facing classifier {name!r}; choose one of {', '.join(CLASSIFIERS)}")
    return makers[name]()


def sequence_features(sequences: np.ndarray) -> np.ndarray:
    """(N, n, >=468, 3) landmark sequences -> (N, n * 468 * 3) normalised, flattened features."""
    seq = np.asarray(sequences, dtype=np.float64)
    if seq.ndim != 4 or seq.shape[-1] != 3 or seq.shape[-2] < N_MESH:
        raise InputError(f"landmark sequences must have shape (N, n, {N_MESH}, 3), got {seq.shape}")
    return normalize_landmarks(seq).reshape(seq.shape[0], -1)


class FacingClassifier:
    """Is the face turned toward the camera? Normalise, flatten n frames, PCA, classify.

    n_frames: frames per sequence (the newest last). classifier: one of `CLASSIFIERS`.
    variance: fraction of variance PCA keeps (0.95 in the paper). fit/predict take landmark
    sequences (N, n_frames, 468 or 478, 3) in pixels; labels are booleans (True = facing).
    """

    def __init__(self, n_frames: int = 4, classifier: str = "gaussian_process", variance: float = 0.95, seed: int = 0):
        if classifier not in CLASSIFIERS:
            raise InputError(f"unknown facing classifier {classifier!r}; choose one of {', '.join(CLASSIFIERS)}")
        self.n_frames = n_frames
        self.classifier = classifier
        self.variance = variance
        self.seed = seed
        self.pipeline_: Pipeline | None = None

    def _check(self, sequences: np.ndarray) -> np.ndarray:
        seq = np.asarray(sequences, dtype=np.float64)
        if seq.ndim == 3:
            seq = seq[None]
        if seq.ndim != 4 or seq.shape[1] != self.n_frames:
            raise InputError(f"facing classifier expects (N, {self.n_frames}, 468, 3) landmark sequences, got {seq.shape}")
        return sequence_features(seq)

    def fit(self, sequences: np.ndarray, labels: np.ndarray) -> FacingClassifier:
        x = self._check(sequences)
        y = np.asarray(labels).astype(bool)
        if len(np.unique(y)) < 2:
            raise InputError("facing training data needs both facing and not-facing sequences")
        self.pipeline_ = Pipeline(
            [
                ("pca", PCA(n_components=self.variance, svd_solver="full", random_state=self.seed)),
                ("clf", make_classifier(self.classifier, self.seed)),
            ]
        ).fit(x, y)
        return self

    def _fitted(self) -> Pipeline:
        if self.pipeline_ is None:
            raise InputError("the facing classifier is not fitted; call fit() or FacingClassifier.load()")
        return self.pipeline_

    def predict(self, sequences: np.ndarray) -> np.ndarray:
        """(N,) bool, True = facing the camera, for (N, n_frames, 468, 3) or one (n_frames, 468, 3)."""
        return self._fitted().predict(self._check(sequences)).astype(bool)

    def decide(self, sequences: np.ndarray, threshold: float = FACING_THRESHOLD) -> np.ndarray:
        """(N,) bool: facing when `predict_proba` >= `threshold` (`FACING_THRESHOLD`); what a user
        of the model should call (`predict` is the classifier's own 0.5 vote, as Table 4 scores it)."""
        return self.predict_proba(sequences) >= threshold

    @staticmethod
    def unplaced(score: float, threshold: float = FACING_THRESHOLD) -> bool:
        """Is a `predict_proba` score one the model cannot place (`UNPLACED_FROM` <= score < the facing `threshold`)?"""
        return UNPLACED_FROM <= score < threshold

    def predict_proba(self, sequences: np.ndarray) -> np.ndarray:
        """(N,) probability of facing the camera."""
        pipe = self._fitted()
        proba = pipe.predict_proba(self._check(sequences))
        return proba[:, list(pipe.classes_).index(True)]

    @property
    def n_components(self) -> int:
        """Number of PCA components kept."""
        return int(self._fitted().named_steps["pca"].n_components_)

    def save(self, path: str | Path) -> None:
        """Write the fitted model as a skops file (no pickle)."""
        import skops.io as sio

        sio.dump({"n_frames": self.n_frames, "classifier": self.classifier, "variance": self.variance,
                  "seed": self.seed, "pipeline": self._fitted()}, Path(path))

    @classmethod
    def load(cls, path: str | Path | None = None) -> FacingClassifier:
        """Read a skops model file (the shipped one by default); refuses non-scikit-learn types."""
        import skops.io as sio

        path = Path(path) if path is not None else DEFAULT_MODEL
        if not path.is_file():
            raise InputError(f"facing model file {path} does not exist")
        try:
            untrusted = sio.get_untrusted_types(file=path)
        except Exception as err:  # skops raises assorted errors on a corrupt file
            raise InputError(f"facing model file {path} is not a skops file: {err}") from err
        bad = [t for t in untrusted if not t.startswith(_TRUSTED_PREFIXES)]
        if bad:
            raise InputError(f"facing model file {path} contains untrusted types: {', '.join(bad)}")
        state = sio.load(path, trusted=untrusted)
        model = cls(state["n_frames"], state["classifier"], state["variance"], state["seed"])
        model.pipeline_ = state["pipeline"]
        return model
