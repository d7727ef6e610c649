import numpy as np
import pytest

from hri.errors import InputError
from hri.uoi import recency_weights


def test_eq9_weights_match_hand_values_for_n3():
    # K = (0.1, 0.4, 0.7); A = 2**K = (1.071773, 1.319508, 1.624505); sum = 4.015786
    np.testing.assert_allclose(recency_weights(3), [0.266890, 0.328580, 0.404530], atol=2e-6)


def test_eq9_weights_are_normalised_and_grow_toward_the_newest_frame():
    w = recency_weights(10)
    assert w.sum() == pytest.approx(1.0)
    assert np.all(np.diff(w) > 0)
    # newest / oldest = 2 ** ((n - 1) * (1 - alpha) / n)
    assert w[-1] / w[0] == pytest.approx(2 ** (9 * 0.9 / 10))


def test_single_frame_weight_is_one_and_bad_n_is_rejected():
    assert recency_weights(1).tolist() == [1.0]
    with pytest.raises(InputError, match="n must be >= 1"):
        recency_weights(0)
