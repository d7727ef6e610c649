"""Local contrast normalisation before the landmarkers (`hri.landmarks.contrast`)."""

from __future__ import annotations

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks.contrast import local_contrast


def dim_scene() -> np.ndarray:
    """A dim frame: a smooth texture of levels 5-50 over a figure striped 2 levels brighter/darker."""
    yy, xx = np.mgrid[0:120, 0:160]
    level = 27.5 + 22.5 * np.sin(xx / 9.0) * np.cos(yy / 7.0)
    figure = (np.abs(xx - 80) < 25) & (yy > 20)
    level[figure] += np.where((xx[figure] // 4) % 2 == 1, 2.0, -2.0)
    rgb = np.repeat(np.rint(level)[..., None], 3, axis=2).astype(np.uint8)
    return rgb, figure


def test_dark_detail_is_stretched_and_nothing_moves():
    rgb, figure = dim_scene()
    out = local_contrast(rgb, 2.0)
    assert out.shape == rgb.shape and out.dtype == np.uint8
    before = rgb[figure].astype(float).std()
    after = out[figure].astype(float).std()
    assert after > 1.5 * before
    # the stripes stay where they were: bright stripes of the input are the bright ones of the output
    yy, xx = np.mgrid[0:120, 0:160]
    stripe = (xx // 4) % 2 == 1
    assert out[figure & stripe, 0].astype(float).mean() > out[figure & ~stripe, 0].astype(float).mean()


def test_bad_input_is_an_input_error():
    rgb, _ = dim_scene()
    with pytest.raises(InputError, match="uint8"):
        local_contrast(rgb.astype(np.float32), 2.0)
    with pytest.raises(InputError, match="clip_limit"):
        local_contrast(rgb, 0.0)
