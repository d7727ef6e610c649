"""The eye net's training augmentation (`evaluation.suites.gaze.eye_data.augment`): side-light
shading and glasses rims where they belong, and the same crops for the same seed."""

import numpy as np

from evaluation.suites.gaze import eye_data
from hri.gaze.eye_net import CROP_SIZE


def test_shading_falls_from_one_to_at_most_the_shade_depth():
    for seed in range(20):
        s = eye_data._shading(np.random.default_rng(seed))
        assert s.shape == (CROP_SIZE[1], CROP_SIZE[0])
        assert s.max() == 1.0 and s.min() >= 1.0 - eye_data.SHADE_DEPTH - 1e-6


def test_an_upper_rim_covers_the_brow_band_and_leaves_the_eye_centre_alone():
    w, h = CROP_SIZE
    changed_rows = set()
    for seed in range(30):
        x = np.full((h, w, 3), 128.0, np.float32)
        eye_data._draw_rim(x, eye_data.RIM_BANDS[0], np.random.default_rng(seed))
        diff = np.abs(x - 128.0).max(axis=2) > 0
        assert diff.any(), seed
        assert not diff[h // 2 - 1:, w // 2 - 2: w // 2 + 3].any(), seed  # the eye's centre and below: untouched
        changed_rows |= set(np.flatnonzero(diff[:, w // 2]))
    assert min(changed_rows) < h // 4  # it reaches the brow


def test_augmented_crops_repeat_for_a_seed_and_differ_between_seeds():
    rng = np.random.default_rng(0)
    _, size = eye_data._patch_geometry()
    patch = rng.integers(0, 256, size=(size[1], size[0], 3), dtype=np.uint8)
    pts = np.array([[size[0] / 2, size[1] / 2], [size[0] * 0.4, size[1] / 2], [size[0] * 0.6, size[1] / 2]])
    a, pa = eye_data.augment(patch, pts, np.random.default_rng(5))
    b, pb = eye_data.augment(patch, pts, np.random.default_rng(5))
    c, _ = eye_data.augment(patch, pts, np.random.default_rng(6))
    assert a.dtype == np.uint8 and a.shape == (CROP_SIZE[1], CROP_SIZE[0], 3)
    assert np.array_equal(a, b) and np.array_equal(pa, pb)
    assert not np.array_equal(a, c)
    plain, centred = eye_data.augment(patch, pts, rng, train=False)
    np.testing.assert_allclose(centred[0], np.array(CROP_SIZE) / 2.0, atol=1e-9)  # the patch centre is the crop's


def test_seed_lists_take_ranges_and_single_seeds():
    assert eye_data._seeds("100-102,104") == [100, 101, 102, 104]
    assert eye_data._seeds("103") == [103]


def test_a_wide_look_turns_the_head_by_a_seeded_angle_and_leaves_a_look_at_the_camera_alone():
    case = {"target": "coffee", "seed": 7, "head_fraction": 0.7}
    a, b = eye_data.wide_look(case), eye_data.wide_look(dict(case))
    assert a["head_yaw_deg"] == b["head_yaw_deg"]
    assert eye_data.WIDE_HEAD_YAW_DEG[0] <= a["head_yaw_deg"] <= eye_data.WIDE_HEAD_YAW_DEG[1]
    assert eye_data.wide_look({**case, "seed": 8})["head_yaw_deg"] != a["head_yaw_deg"]
    camera = {**case, "target": "camera"}
    assert eye_data.wide_look(camera) == camera
