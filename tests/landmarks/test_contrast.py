"""Contrast and exposure normalisation for the landmarkers' second look (`hri.landmarks.contrast`)."""

from __future__ import annotations

import numpy as np
import pytest

from hri.errors import InputError
from hri.landmarks.contrast import Enhancement, lift_shadows, local_contrast, second_look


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


def test_lift_shadows_brightens_dark_pixels_most_and_keeps_order():
    rgb, figure = dim_scene()
    out = lift_shadows(rgb, 0.5)
    assert out.shape == rgb.shape and out.dtype == np.uint8
    assert out[figure].astype(float).mean() > 2.0 * rgb[figure].astype(float).mean()
    grey = np.repeat(np.array([[[20], [100], [200], [255]]], np.uint8), 3, axis=2)
    lifted = lift_shadows(grey, 0.5)[0, :, 0].astype(int)
    assert list(lifted) == sorted(lifted) and lifted[-1] >= 254
    assert lifted[0] - 20 > lifted[2] - 200  # the dark pixel gains more than the bright one
    assert np.array_equal(lift_shadows(grey, 1.0), grey)


def test_enhancement_spec_parses_and_bad_specs_are_one_line_errors():
    e = Enhancement.parse("gamma:0.5")
    assert (e.kind, e.amount, str(e)) == ("gamma", 0.5, "gamma:0.5")
    rgb, _ = dim_scene()
    assert np.array_equal(e.apply(rgb), lift_shadows(rgb, 0.5))
    assert np.array_equal(Enhancement.parse("clahe:2").apply(rgb), local_contrast(rgb, 2.0))
    assert Enhancement.parse(None) is None and Enhancement.parse(e) is e
    for bad, match in (("gamma", "KIND:AMOUNT"), ("gamma:x", "KIND:AMOUNT"), ("sharpen:2", "expected one of"),
                       ("gamma:1.5", "gamma must be"), ("clahe:0", "clip_limit")):
        with pytest.raises(InputError, match=match):
            Enhancement.parse(bad)


def test_second_look_only_when_the_first_finds_nothing():
    rgb, _ = dim_scene()
    seen = []

    def search(img):
        seen.append(img)
        return ["someone"] if img.mean() > 60 else []

    bright = np.full_like(rgb, 120)
    assert second_look(search, bright, Enhancement.parse("gamma:0.5")) == (["someone"], False)
    assert len(seen) == 1 and seen[0] is bright  # found: the frame as given, nothing else ran
    seen.clear()
    assert second_look(search, rgb, Enhancement.parse("gamma:0.5")) == (["someone"], True)
    assert len(seen) == 2 and np.array_equal(seen[1], lift_shadows(rgb, 0.5))
    seen.clear()
    assert second_look(search, rgb, None) == ([], False) and len(seen) == 1
    assert second_look(lambda img: (None, "none"), rgb, Enhancement.parse("clahe:2"),
                       found=lambda r: r[0] is not None) == ((None, "none"), True)
