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


def test_an_oversampled_group_is_drawn_its_factor_times_per_epoch_and_the_rest_once():
    groups = np.array(["dark"] * 10 + ["light"] * 30)
    order = eye_data.balanced_order(groups, {"dark": 2.5}, np.random.default_rng(0))
    counts = np.bincount(order, minlength=len(groups))
    assert counts[10:].tolist() == [1] * 30  # every other eye exactly once
    assert counts[:10].sum() == 25 and counts[:10].min() >= 2 and counts[:10].max() <= 3
    again = eye_data.balanced_order(groups, {"dark": 2.5}, np.random.default_rng(0))
    assert np.array_equal(order, again)  # the same epoch for the same seed
    assert np.array_equal(np.sort(eye_data.balanced_order(groups, {}, np.random.default_rng(1))), np.arange(40))


def test_oversampling_a_group_not_in_the_data_or_below_once_is_refused():
    groups = np.array(["dark", "light"])
    for bad in ({"nobody": 2.0}, {"dark": 0.5}):
        try:
            eye_data.balanced_order(groups, bad, np.random.default_rng(0))
        except SystemExit as e:
            assert "oversample" in str(e)
        else:
            raise AssertionError(f"{bad} was accepted")
    assert eye_data._oversample("skin_VI_side=4,skin_VI=2") == {"skin_VI_side": 4.0, "skin_VI": 2.0}


def test_fine_tuning_starts_from_the_given_weights(tmp_path):
    import torch

    from hri.gaze.eye_net import WEIGHTS

    _, size = eye_data._patch_geometry()
    rng = np.random.default_rng(0)
    n = eye_data.BATCH
    patches = rng.integers(0, 256, size=(n, size[1], size[0], 3), dtype=np.uint8)
    truth = np.tile(np.array([[size[0] / 2, size[1] / 2], [size[0] * 0.4, size[1] / 2], [size[0] * 0.6, size[1] / 2]],
                             np.float32), (n, 1, 1))
    np.savez_compressed(tmp_path / "seed_100.npz", patches=patches, truth=truth, groups=np.array(["a", "b"] * (n // 2)))
    tuned, fresh = tmp_path / "tuned.pt", tmp_path / "fresh.pt"
    eye_data.train(tmp_path, tuned, [100], [], epochs=1, init=WEIGHTS, lr=1e-9, oversample={"a": 1.5})
    eye_data.train(tmp_path, fresh, [100], [], epochs=1, lr=1e-9)
    start = torch.load(WEIGHTS, weights_only=True)
    a, b = torch.load(tuned, weights_only=True), torch.load(fresh, weights_only=True)
    conv = "features.0.weight"
    assert torch.allclose(a[conv], start[conv], atol=1e-6)  # a vanishing step leaves the shipped filters
    assert not torch.allclose(b[conv], start[conv], atol=1e-3)  # a fresh net's are its own


def test_training_data_loads_from_several_directories_and_never_from_the_test_population(tmp_path):
    _, size = eye_data._patch_geometry()
    for name, n, group in (("dev", 3, "skin_I"), ("subset", 2, "skin_VI_dim_warm")):
        (tmp_path / name).mkdir()
        np.savez_compressed(tmp_path / name / "seed_100.npz", patches=np.zeros((n, size[1], size[0], 3), np.uint8),
                            truth=np.zeros((n, 3, 2), np.float32), groups=np.array([group] * n))
    patches, truth, groups = eye_data.load([tmp_path / "dev", tmp_path / "subset"], [100])
    assert len(patches) == len(truth) == 5 and groups.tolist() == ["skin_I"] * 3 + ["skin_VI_dim_warm"] * 2
    assert len(eye_data.load(tmp_path / "dev")[0]) == 3
    try:
        eye_data.make([100], tmp_path / "out", population=eye_data.POPULATION.with_name("test.toml"))
    except SystemExit as e:
        assert "test population" in str(e)
    else:
        raise AssertionError("make rendered the test population")
