import numpy as np
import pytest

from hri.errors import InputError
from hri.uoi import CLASSIFIERS, FacingClassifier, sequence_features

from .synth import face_model_points, head_pose, landmarks


def _dataset(n_seq, n_frames, seed):
    """Facing: yaw within 5 deg; not facing: head turned 35-80 deg either way."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for i in range(n_seq):
        facing = i % 2 == 0
        yaw = rng.uniform(-5, 5) if facing else rng.choice([-1, 1]) * rng.uniform(35, 80)
        pitch, dist = rng.uniform(-8, 8), rng.uniform(0.3, 1.2)
        off = rng.uniform(-0.2, 0.2, 2) * dist
        seq = []
        for j in range(n_frames):
            T = head_pose(yaw + rng.normal(0, 1), pitch, distance_m=dist, offset_m=off)
            seq.append(landmarks(T, face_model_points(rng.uniform(0, 0.01)), noise_px=0.5, seed=seed * 1000 + i * 10 + j).mesh)
        X.append(seq)
        y.append(facing)
    return np.array(X), np.array(y)


@pytest.fixture(scope="module")
def data():
    return _dataset(80, 3, seed=1), _dataset(40, 3, seed=2)


def test_features_are_invariant_to_image_shift_and_scale():
    a = landmarks(head_pose(10, distance_m=0.6), face_model_points()).mesh
    b = a * 2.5 + np.array([120.0, -40.0, 7.0])  # the same face, nearer and elsewhere in the image
    np.testing.assert_allclose(sequence_features(a[None, None]), sequence_features(b[None, None]), atol=1e-12)
    turned = landmarks(head_pose(40, distance_m=0.6), face_model_points()).mesh
    assert np.abs(sequence_features(turned[None, None]) - sequence_features(a[None, None])).max() > 0.05


@pytest.mark.parametrize("name", CLASSIFIERS)
def test_every_table4_classifier_fits_and_predicts(data, name):
    (Xtr, ytr), (Xte, yte) = data
    clf = FacingClassifier(n_frames=3, classifier=name).fit(Xtr, ytr)
    acc = (clf.predict(Xte) == yte).mean()
    assert 1 <= clf.n_components < Xtr.shape[0]
    # naive Bayes and the shallow random forest are weak in the paper too; the rest separate easily
    assert acc >= (0.7 if name in ("naive_bayes", "random_forest") else 0.9), acc


def test_gaussian_process_probabilities_point_the_right_way(data):
    (Xtr, ytr), (Xte, yte) = data
    clf = FacingClassifier(n_frames=3).fit(Xtr, ytr)
    p = clf.predict_proba(Xte)
    assert p[yte].mean() > 0.6 > p[~yte].mean()


def test_save_and_load_round_trip_without_pickle(data, tmp_path):
    (Xtr, ytr), (Xte, _) = data
    clf = FacingClassifier(n_frames=3, classifier="nearest_neighbors").fit(Xtr, ytr)
    path = tmp_path / "facing.skops"
    clf.save(path)
    assert path.read_bytes()[:2] == b"PK"  # a zip of JSON schema + numpy arrays, not a pickle stream
    back = FacingClassifier.load(path)
    assert (back.n_frames, back.classifier) == (3, "nearest_neighbors")
    np.testing.assert_array_equal(back.predict(Xte), clf.predict(Xte))


class NotAModel:
    pass


def test_load_refuses_untrusted_types(tmp_path):
    import skops.io as sio

    path = tmp_path / "evil.skops"
    sio.dump({"n_frames": 3, "classifier": "naive_bayes", "variance": 0.95, "seed": 0, "pipeline": NotAModel()}, path)
    with pytest.raises(InputError, match="untrusted types.*NotAModel"):
        FacingClassifier.load(path)


def test_bad_input_is_reported():
    with pytest.raises(InputError, match="unknown facing classifier 'svm'"):
        FacingClassifier(classifier="svm")
    with pytest.raises(InputError, match="not fitted"):
        FacingClassifier(n_frames=2).predict(np.zeros((1, 2, 468, 3)))
    with pytest.raises(InputError, match=r"expects \(N, 4, 468, 3\)"):
        FacingClassifier(n_frames=4).fit(np.zeros((2, 3, 468, 3)), [True, False])
