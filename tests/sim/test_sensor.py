"""The noise functions of sim.sensor on their own, and World.render applying exactly them."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest
from scipy import ndimage

from sim import sensor
from sim.builders import robot
from sim.errors import SceneError
from sim.world import World
from tests.sim.conftest import plane_scene

KINECT = sensor.PROFILES["kinect_v1"]


def plane_depth(world: World, distance: float, yaw: float = 0.0) -> np.ndarray:
    world.place_in_front_of_camera("board", distance, yaw_deg=yaw)
    return world.render(noise=False).depth


def test_a_noisy_frame_is_the_clean_frame_through_the_noise_functions(kinect_plane_world):
    """Depth noise first, then RGB noise, on one generator seeded with the frame's seed."""
    world = kinect_plane_world
    world.place_in_front_of_camera("board", 1.4, yaw_deg=25.0)
    clean, noisy = world.render(noise=False), world.render(seed=6)
    rng = np.random.default_rng(6)
    depth = sensor.apply_depth_noise(clean.depth, world.K, world.sensor, rng)
    rgb = sensor.apply_rgb_noise(clean.rgb, world.sensor.rgb_noise_sigma, rng)
    np.testing.assert_array_equal(noisy.depth, depth)
    np.testing.assert_array_equal(noisy.rgb, rgb)
    assert not np.array_equal(noisy.rgb, clean.rgb)


def test_the_colour_pass_matches_mujocos_renderer(kinect_plane_world):
    """World.render starts the colour pass, works, then reads it: the pixels of Renderer.render()."""
    world = kinect_plane_world
    world.place_in_front_of_camera("board", 1.1, yaw_deg=-30.0)
    frame = world.render(noise=False)
    renderer = mujoco.Renderer(world.model, world.sensor.height_px, world.sensor.width_px)
    try:
        renderer.update_scene(world.data, camera=robot.CAMERA_NAME)
        expected = renderer.render()
    finally:
        renderer.close()
    np.testing.assert_array_equal(frame.rgb, expected)


@pytest.mark.parametrize("seed", [0, 9])
def test_depth_noise_is_deterministic_and_leaves_its_input(kinect_plane_world, seed):
    clean = plane_depth(kinect_plane_world, 1.3, 40.0)
    before = clean.copy()
    a = sensor.apply_depth_noise(clean, kinect_plane_world.K, KINECT, np.random.default_rng(seed))
    b = sensor.apply_depth_noise(clean, kinect_plane_world.K, KINECT, np.random.default_rng(seed))
    c = sensor.apply_depth_noise(clean, kinect_plane_world.K, KINECT, np.random.default_rng(seed + 1))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c, equal_nan=True)
    np.testing.assert_array_equal(clean, before)
    assert a.dtype == np.float32 and a.shape == clean.shape


@pytest.mark.parametrize("columns", [(100, 164), (0, 384)])  # 10 %: one pass over all pixels; 60 %: the sparse path
def test_missing_readings_stay_missing(kinect_plane_world, columns):
    clean = plane_depth(kinect_plane_world, 1.2)
    holes = np.zeros(clean.shape, bool)
    holes[:, columns[0]:columns[1]] = True
    holes[200:260, 450:470] = True
    holes[::37, ::41] = True
    clean[holes] = np.nan
    noisy = sensor.apply_depth_noise(clean, kinect_plane_world.K, KINECT, np.random.default_rng(0))
    # lateral jitter may move a reading up to a few px into a hole (edges jitter both ways), never
    # deeper than 4 px from a discontinuity
    deep = ndimage.binary_erosion(holes, np.ones((3, 3), bool), iterations=5)
    assert deep.sum() > 0.7 * holes[:, columns[0]:columns[1]].sum() and np.isnan(noisy[deep]).all()
    assert np.isfinite(noisy[holes]).mean() < 0.2
    # pixels 6 px or more from any hole, on the board (in range, facing the camera) keep a reading
    far = ~ndimage.binary_dilation(holes, np.ones((13, 13), bool))
    board = ndimage.binary_erosion(kinect_plane_world.render(noise=False).face_masks["board"], iterations=6)
    assert (far & board).sum() > 10_000 and np.isfinite(noisy[far & board]).all()


def test_incidence_index_is_the_rounded_cosine_between_normal_and_ray(kinect_plane_world):
    """Against float64 arithmetic on the same central differences: within one step (rounding),
    0 on the border and next to a missing reading."""
    depth = plane_depth(kinect_plane_world, 1.3, 40.0)
    depth[200:230, 300:340] = np.nan
    K = kinect_plane_world.K
    index = sensor.incidence_index(depth, K)
    z = depth.astype(float)
    h, w = z.shape
    a = (np.arange(w) - K[0, 2]) / K[0, 0]
    b = ((np.arange(h) - K[1, 2]) / K[1, 1])[:, None]
    zu, zv = np.zeros_like(z), np.zeros_like(z)
    zu[:, 1:-1], zv[1:-1] = (z[:, 2:] - z[:, :-2]) / 2, (z[2:] - z[:-2]) / 2
    normal = np.stack([-zu, -zv, a * zu + b * zv + z / K[0, 0]])
    ray = np.stack(np.broadcast_arrays(a, b, 1.0))
    cos = (z / K[0, 0]) / (np.linalg.norm(normal, axis=0) * np.linalg.norm(ray, axis=0))
    expected = np.nan_to_num(np.rint(sensor.COS_STEPS * cos), nan=0.0)
    expected[[0, -1]], expected[:, [0, -1]] = 0, 0
    assert np.abs(index - expected).max() <= 1 and np.mean(index != expected) < 0.01
    assert (index[expected == 0] == 0).all() and (expected == 0).sum() > 30 * 40
    assert np.mean(index > 0) > 0.95


def test_an_image_without_readings_stays_without_and_draws_as_many_samples(kinect_plane_world):
    clean = plane_depth(kinect_plane_world, 1.0)
    empty = np.full_like(clean, np.nan)
    a, b = np.random.default_rng(1), np.random.default_rng(1)
    assert np.isnan(sensor.apply_depth_noise(empty, kinect_plane_world.K, KINECT, a)).all()
    # no reading, no edge: nothing jitters, and the axial noise draws its one sample per pixel
    sensor.axial_noise(clean.copy(), sensor.incidence_index(clean, kinect_plane_world.K), b)
    assert a.bit_generator.state == b.bit_generator.state


@pytest.mark.parametrize("shape", [(2, 5), (480, 640, 1)])
def test_depth_noise_refuses_what_is_not_a_depth_image(kinect_plane_world, shape):
    with pytest.raises(SceneError, match=r"at least 3 x 3 pixels, got shape"):
        sensor.apply_depth_noise(np.ones(shape, np.float32), kinect_plane_world.K, KINECT, np.random.default_rng(0))


def test_axial_noise_skips_missing_pixels_without_changing_the_others(kinect_plane_world):
    """Most of the image missing (the sparse path) or none: a pixel with a reading gets the same
    noise, the stream drawing one sample per pixel either way."""
    clean = plane_depth(kinect_plane_world, 2.0)
    cos_index = sensor.incidence_index(clean, kinect_plane_world.K)
    holed = clean.copy()
    holed[:, 100:600] = np.nan  # 78 % missing
    full_rng, holed_rng = np.random.default_rng(5), np.random.default_rng(5)
    full = sensor.axial_noise(clean.copy(), cos_index, full_rng)
    sparse = sensor.axial_noise(holed.copy(), cos_index, holed_rng)
    assert np.isnan(sparse[:, 100:600]).all()
    np.testing.assert_array_equal(sparse[:, :100], full[:, :100])
    np.testing.assert_array_equal(sparse[:, 600:], full[:, 600:])
    assert full_rng.bit_generator.state == holed_rng.bit_generator.state


def test_axial_noise_has_the_model_sigma(kinect_plane_world):
    """On a flat, squarely facing plane: residuals N(0, sigma_z^2) with sigma_z of `axial_sigma`."""
    clean = plane_depth(kinect_plane_world, 2.5)
    cos_index = sensor.incidence_index(clean, kinect_plane_world.K)
    region = np.zeros(clean.shape, bool)
    region[140:340, 220:420] = True
    residual = (sensor.axial_noise(clean.copy(), cos_index, np.random.default_rng(2)) - clean)[region]
    theta = np.arccos(cos_index[region] / sensor.COS_STEPS)
    sigma = sensor.axial_sigma(clean[region].astype(float), theta)
    z_scores = residual / sigma
    assert np.std(z_scores) == pytest.approx(1.0, abs=0.01)  # 40 000 samples: sd of the sd 0.004
    assert abs(np.mean(z_scores)) < 0.02
    assert np.mean(np.abs(z_scores) > 2) == pytest.approx(0.0455, abs=0.005)  # Gaussian tails


def test_the_grazing_limit_drawn_into_the_axial_noise_is_the_limit_after_it(kinect_plane_world):
    """apply_depth_noise = jitter, axial noise, then NaN outside the range and beyond 80 deg."""
    clean = plane_depth(kinect_plane_world, 1.5, 80.0)  # about half the board beyond 80 deg
    K = kinect_plane_world.K
    out = sensor.apply_depth_noise(clean, K, KINECT, np.random.default_rng(4))
    rng = np.random.default_rng(4)
    depth = clean.copy()
    cos_index = sensor.incidence_index(depth, K)
    sensor.jitter_in_place(depth, cos_index, rng)
    sensor.axial_noise(depth, cos_index, rng)
    steep = cos_index < round(sensor.COS_STEPS * np.cos(np.radians(KINECT.max_incidence_deg)))
    keep = (depth >= KINECT.min_depth_m) & (depth <= KINECT.max_depth_m) & ~steep
    np.testing.assert_array_equal(out, np.where(keep, depth, np.float32(np.nan)))
    assert (steep & np.isfinite(depth)).sum() > 10_000 and keep.sum() > 10_000


def test_working_range_bounds_are_inclusive(kinect_plane_world):
    """Without noise, the range test alone: readings at the bounds stay, beyond them go."""
    profile = dataclasses.replace(KINECT, depth_noise=False, max_incidence_deg=90.0)
    depth = np.full((60, 80), 2.0, np.float32)
    depth[10, 10], depth[10, 20] = profile.min_depth_m, profile.max_depth_m
    depth[20, 10], depth[20, 20] = np.nextafter(np.float32(0.5), 0), np.nextafter(np.float32(4.0), 9)
    depth[30, 30] = np.inf
    out = sensor.apply_depth_noise(depth, kinect_plane_world.K, profile, np.random.default_rng(0))
    assert out[10, 10] == np.float32(0.5) and out[10, 20] == np.float32(4.0) and out[40, 40] == np.float32(2.0)
    assert np.isnan([out[20, 10], out[20, 20], out[30, 30]]).all()
    assert np.isfinite(out).sum() == out.size - 3


def test_grazing_limit_alone_removes_steep_readings(kinect_plane_world):
    profile = dataclasses.replace(KINECT, depth_noise=False)
    clean = plane_depth(kinect_plane_world, 1.5, 86.0)  # steeper than 80 deg nearly everywhere
    out = sensor.apply_depth_noise(clean, kinect_plane_world.K, profile, np.random.default_rng(0))
    board = kinect_plane_world.render(noise=False).face_masks["board"]
    assert np.isnan(out[board]).mean() > 0.9
    kept = np.isfinite(out)
    np.testing.assert_array_equal(out[kept], clean[kept])  # no noise: a reading kept is unchanged


def test_rgb_noise_apart_is_apply_rgb_noise():
    rgb = np.random.default_rng(1).integers(0, 256, (48, 64, 3)).astype(np.uint8)
    a, b = np.random.default_rng(4), np.random.default_rng(4)
    noise = sensor.rgb_noise(rgb.shape, 2.0, a)
    assert noise.dtype == np.int8 and noise.shape == rgb.shape
    out = rgb.copy()
    assert sensor.add_rgb_noise(out, noise, out=out) is out
    np.testing.assert_array_equal(out, sensor.apply_rgb_noise(rgb, 2.0, b))
    np.testing.assert_array_equal(out, np.clip(rgb.astype(int) + noise, 0, 255))
    assert a.bit_generator.state == b.bit_generator.state


@pytest.mark.parametrize("into", ["new", "rgb", "other", "view"])
def test_adding_rgb_noise_saturates_every_intensity_and_noise_value(into):
    """Every uint8 intensity with every int8 noise value: clip(rgb + noise, 0, 255), into a new
    image, the image itself, another one or a view into a larger one."""
    rgb = np.repeat(np.arange(256, dtype=np.uint8), 256).reshape(256, 256, 1).repeat(3, axis=2)
    noise = np.tile(np.arange(-128, 128), 256).reshape(256, 256, 1).repeat(3, axis=2).astype(np.int8)
    expected = np.clip(rgb.astype(int) + noise, 0, 255)
    out = {"new": None, "rgb": rgb.copy(), "other": np.empty_like(rgb), "view": np.zeros((256, 300, 3), np.uint8)[:, 20:276]}[into]
    source = out if into == "rgb" else rgb
    result = sensor.add_rgb_noise(source, noise, out=out)
    assert result.dtype == np.uint8 and result.shape == rgb.shape and (out is None or result is out)
    np.testing.assert_array_equal(result, expected)


@pytest.mark.parametrize("sigma", [0.5, 1.0, 2.0, 2.83, 8.0, 40.0, 64.0])
def test_rgb_noise_is_rint_of_a_normal_to_within_a_512th_in_its_cdf(sigma):
    """The byte table against the exact distribution of rint(N(0, sigma^2)): its CDF at every
    intensity step within 1/512 (+ rounding), its sd within 1 %; and a frame's worth of draws."""
    from scipy.stats import norm

    steps = sensor._rgb_steps(sigma).astype(int)
    k = np.arange(-4 * int(sigma) - 8, 4 * int(sigma) + 9)
    exact_cdf = norm.cdf((k + 0.5) / sigma)
    table_cdf = (steps[None, :] <= k[:, None]).mean(axis=1)
    assert np.abs(table_cdf - exact_cdf).max() <= 1 / 512 + 1e-9
    pmf = np.diff(np.concatenate([[0.0], exact_cdf]))
    assert np.std(steps) == pytest.approx(np.sqrt(np.sum(pmf * k**2)), rel=0.01)
    noise = sensor.rgb_noise((480, 640, 3), sigma, np.random.default_rng(3))
    assert noise.dtype == (np.int8 if sigma < 44 else np.int16)
    assert np.std(noise) == pytest.approx(np.std(steps), rel=0.01) and abs(np.mean(noise)) < 0.01 * sigma
    again = sensor.rgb_noise((480, 640, 3), sigma, np.random.default_rng(3))
    np.testing.assert_array_equal(noise, again)


def test_no_rgb_noise_draws_nothing():
    rng = np.random.default_rng(2)
    state = rng.bit_generator.state
    assert sensor.rgb_noise((4, 4, 3), 0.0, rng) is None
    rgb = np.zeros((4, 4, 3), np.uint8)
    assert sensor.apply_rgb_noise(rgb, 0.0, rng) is rgb
    assert rng.bit_generator.state == state


def test_rgb_noise_of_another_shape_is_refused():
    noise = sensor.rgb_noise((4, 5, 3), 2.0, np.random.default_rng(0))
    with pytest.raises(SceneError, match=r"noise of shape \(4, 5, 3\) for an image of shape \(5, 4, 3\)"):
        sensor.add_rgb_noise(np.zeros((5, 4, 3), np.uint8), noise)


def test_a_world_without_depth_still_draws_its_rgb_noise():
    world = World(plane_scene("c920"))
    try:
        clean, noisy = world.render(noise=False), world.render(seed=3)
    finally:
        world.close()
    rng = np.random.default_rng(3)
    sensor.apply_depth_noise(np.full(clean.rgb.shape[:2], np.nan, np.float32), world.K, world.sensor, rng)
    np.testing.assert_array_equal(noisy.rgb, sensor.apply_rgb_noise(clean.rgb, 2.0, rng))
    assert np.isnan(noisy.depth).all()


def holed_board_depth(world: World) -> np.ndarray:
    """The board at 1.3 m, 40 deg, with a hole, a missing column and missing pixels on the border."""
    depth = plane_depth(world, 1.3, 40.0)
    depth[200:230, 300:340] = np.nan
    depth[:, 500] = np.nan
    depth[0, 10:20] = depth[-1, 600:] = depth[50:60, 0] = np.nan
    return depth


def test_neighbour_differences_are_central_and_one_sided_on_the_border(kinect_plane_world):
    z = holed_board_depth(kinect_plane_world)
    du, dv = sensor.neighbour_differences(z)
    right, left = np.concatenate([z[:, 1:], z[:, -1:]], axis=1), np.concatenate([z[:, :1], z[:, :-1]], axis=1)
    down, up = np.concatenate([z[1:], z[-1:]]), np.concatenate([z[:1], z[:-1]])
    np.testing.assert_array_equal(du, right - left)  # float32, NaN where a neighbour is missing
    np.testing.assert_array_equal(dv, down - up)
    assert du.dtype == dv.dtype == np.float32 and np.isnan(du[:, 499]).all() and np.isfinite(du[100:180, 100:180]).all()


def test_near_discontinuities_are_the_pixels_within_4_px_of_a_jump(kinect_plane_world):
    """Against the rule with missing readings as 1e6 m: a jump |z - z'| > 0.01 + 0.02 z' (float32)
    between neighbours, both pixels of the pair, dilated by 4 px."""
    z = holed_board_depth(kinect_plane_world)
    z[300:310, 100:110] = np.nan  # next to the board's edge or not, two missing neighbours are no jump
    patched = np.nan_to_num(z, nan=1e6)
    threshold = patched * np.float32(0.02) + np.float32(0.01)
    jump = np.zeros(z.shape, bool)
    pairs_u = np.abs(patched[:, 1:] - patched[:, :-1]) > threshold[:, 1:]
    pairs_v = np.abs(patched[1:] - patched[:-1]) > threshold[1:]
    jump[:, 1:] |= pairs_u
    jump[:, :-1] |= pairs_u
    jump[1:] |= pairs_v
    jump[:-1] |= pairs_v
    expected = np.flatnonzero(ndimage.binary_dilation(jump, np.ones((9, 9), bool)))
    at = sensor.near_discontinuities(z)
    np.testing.assert_array_equal(at, expected)
    assert 10_000 < len(at) < z.size / 2
    assert len(sensor.near_discontinuities(np.full((40, 50), 2.0, np.float32))) == 0


def _placed(values: np.ndarray, offset: int) -> np.ndarray:
    """A copy of 1-D ``values`` starting ``offset`` elements into a fresh buffer (another alignment)."""
    buffer = np.empty(values.size + 16, values.dtype)
    buffer[offset:offset + values.size] = values
    return buffer[offset:offset + values.size]


@pytest.mark.parametrize("name", ["multiply", "divide", "subtract", "sqrt", "scaleAdd", "accumulateProduct", "absdiff",
                                  "compare EQ", "compare GT", "divide to uint16"])
def test_the_opencv_operations_round_an_element_the_same_anywhere(name):
    """The noise's determinism (a seed, the same frame in every process) and its bands rest on
    this: an element's result does not depend on its place in the array or the array's alignment
    (not so for cv2.magnitude, nor for compare CMP_NE at NaN)."""
    import cv2

    rng = np.random.default_rng(0)
    a, b, c = ((rng.random(5000) + 0.5) * 3).astype(np.float32), rng.standard_normal(5000).astype(np.float32), \
        rng.random(5000).astype(np.float32)
    a[::97] = np.nan

    def accumulate(x, y, z):
        z = z.copy()
        cv2.accumulateProduct(x, y, z)
        return z

    op = {"multiply": lambda x, y, z: cv2.multiply(x, y), "divide": lambda x, y, z: cv2.divide(y, x),
          "subtract": lambda x, y, z: cv2.subtract(x, 0.4), "sqrt": lambda x, y, z: cv2.sqrt(x),
          "scaleAdd": lambda x, y, z: cv2.scaleAdd(x, 0.0019, z), "accumulateProduct": accumulate,
          "absdiff": lambda x, y, z: cv2.absdiff(x, z), "compare EQ": lambda x, y, z: cv2.compare(x, x, cv2.CMP_EQ),
          "compare GT": lambda x, y, z: cv2.compare(x, z, cv2.CMP_GT),
          "divide to uint16": lambda x, y, z: cv2.divide(z * np.float32(60000), x, dtype=cv2.CV_16U)}[name]
    whole = op(a, b, c).reshape(-1)
    for start, length in [(0, 5000), (1, 4999), (3, 40), (7, 13), (11, 3000)]:
        for offset in (0, 1, 2, 3, 5):
            part = op(*(_placed(x[start:start + length], offset) for x in (a, b, c))).reshape(-1)
            np.testing.assert_array_equal(part, whole[start:start + length])


def test_axial_noise_is_the_model_sigma_times_the_tabled_normal(kinect_plane_world):
    """Each pixel: z + sigma_z(z, theta) N in float64 (`axial_sigma`, theta of the pixel's index, N
    the `_NORMAL_TABLE` entry of its uniform draw) to within float32 rounding; NaN exactly below
    the grazing limit."""
    clean = holed_board_depth(kinect_plane_world)
    cos_index = sensor.incidence_index(clean, kinect_plane_world.K)
    limit = 30_000  # 63 deg: some of the board beyond
    noisy = sensor.axial_noise(clean.copy(), cos_index, np.random.default_rng(7), limit)
    normal = sensor._NORMAL_TABLE[sensor.uniform_uint16(np.random.default_rng(7), clean.size)].reshape(clean.shape)
    z = clean.astype(float)
    expected = z + sensor.axial_sigma(z, np.arccos(cos_index / sensor.COS_STEPS)) * normal
    steep = cos_index < limit
    kept = np.isfinite(clean) & ~steep
    assert kept.sum() > 100_000 and (steep & np.isfinite(clean)).sum() > 1000
    np.testing.assert_array_equal(np.isnan(noisy), ~kept)
    # the output's rounding (half a float32 step) plus sigma's own in float32 (measured: 1.4e-7 of sigma N)
    error = np.abs(noisy[kept] - expected[kept])
    assert np.all(error <= 0.5 * np.spacing(noisy[kept]) + 1e-6 * np.abs(expected[kept] - z[kept]))


def test_bands_change_no_bit(kinect_plane_world, monkeypatch):
    """The noise in bands of rows (`in_bands`) equals it in one pass, dense and sparse."""
    K = kinect_plane_world.K
    dense = plane_depth(kinect_plane_world, 1.3, 40.0)
    sparse = dense.copy()
    sparse[:, 100:600] = np.nan  # 78 % missing: the sparse path of the axial noise
    banded = [sensor.apply_depth_noise(d, K, KINECT, np.random.default_rng(3)) for d in (dense, sparse)]
    monkeypatch.setattr(sensor, "_BAND_ELEMENTS", 10**9)
    whole = [sensor.apply_depth_noise(d, K, KINECT, np.random.default_rng(3)) for d in (dense, sparse)]
    for a, b in zip(banded, whole):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("shape", [(480, 640), (100_003,), (3, 3), (0, 4)])
def test_in_bands_visits_every_element_once_in_bands_of_rows(shape):
    visits, index = np.zeros(shape, np.int32), np.arange(math.prod(shape)).reshape(shape)
    bands = []

    def visit(v, i):
        v += 1
        bands.append(i.reshape(-1))

    sensor.in_bands(visit, visits, index)
    assert (visits == 1).all()
    assert np.array_equal(np.concatenate(bands) if bands else [], index.reshape(-1))  # the same rows, in order
    row = math.prod(shape[1:])
    assert all(len(b) <= max(sensor._BAND_ELEMENTS, row) for b in bands)
    if index.size <= sensor._BAND_ELEMENTS:
        assert len(bands) == min(1, shape[0])  # one call, none for no rows
    else:
        assert len(bands) >= index.size // sensor._BAND_ELEMENTS


# A depth image with edges, holes and a steep slope (every stage of the noise works), its noise
# hashed: run in a fresh process with the OpenCV thread count of argv[1].
_NOISE_HASH = """
import hashlib, sys
import cv2
import numpy as np
from sim import sensor

cv2.setNumThreads(int(sys.argv[1]))
v, u = np.mgrid[0:480, 0:640].astype(np.float32)
depth = (1.0 + 0.004 * u).astype(np.float32)  # a plane turned ~65 deg at its far side
depth[150:300, 200:400] -= 0.3  # a box in front: discontinuities that jitter
depth[:, 600:] = np.nan
depth[400:, :100] = np.nan
K = np.array([[525.0, 0.0, 319.5], [0.0, 525.0, 239.5], [0.0, 0.0, 1.0]])
rng = np.random.default_rng(11)
noisy = sensor.apply_depth_noise(depth, K, sensor.PROFILES["kinect_v1"], rng)
rgb = sensor.apply_rgb_noise(np.full((480, 640, 3), 128, np.uint8), 2.0, rng)
print(hashlib.sha256(noisy.tobytes() + rgb.tobytes()).hexdigest())
"""


def test_the_noise_is_the_same_in_every_process_and_at_any_thread_count():
    """A seed's noisy depth and RGB bit for bit in fresh processes (their heaps, so their arrays'
    alignments, differ), with OpenCV's 2 threads and with 1."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    hashes = [subprocess.run([sys.executable, "-c", _NOISE_HASH, str(threads)], cwd=root, capture_output=True, text=True,
                             check=True, env={"PYTHONPATH": str(root), "PATH": ""}).stdout.strip()
              for threads in (2, 2, 1)]
    assert len(hashes[0]) == 64 and hashes == [hashes[0]] * 3
