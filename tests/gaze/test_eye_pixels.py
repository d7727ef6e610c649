"""Eye pixel classes: brightness and chroma of an RGB image."""

import numpy as np

from hri.gaze.eye_pixels import value_chroma


def test_value_chroma_is_max_of_rgb_and_max_less_min_over_max():
    rgb = np.random.default_rng(4).integers(0, 256, (37, 53, 3), dtype=np.uint8)
    rgb[0, 0] = 0  # black: chroma 0, not a division by zero
    value, chroma = value_chroma(rgb)
    c = rgb.astype(np.float32)
    assert np.array_equal(value, c.max(axis=-1))
    assert np.array_equal(chroma, (c.max(axis=-1) - c.min(axis=-1)) / np.maximum(c.max(axis=-1), 1.0))
    assert value[0, 0] == 0 and chroma[0, 0] == 0
