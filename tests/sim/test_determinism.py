"""Same seed, same frame; different seeds, different noise; rebuilding changes nothing."""

from __future__ import annotations

import numpy as np

from sim.world import World
from tests.sim.conftest import plane_scene


def same(a, b) -> bool:
    return np.array_equal(a.rgb, b.rgb) and np.array_equal(a.depth, b.depth, equal_nan=True) and all(
        np.array_equal(a.masks[k], b.masks[k]) for k in a.masks)


def test_same_seed_same_frame_other_seed_other_noise(kinect_plane_world):
    world = kinect_plane_world
    world.place_in_front_of_camera("board", 1.3, yaw_deg=20.0)
    a, b, c = world.render(seed=7), world.render(seed=7), world.render(seed=8)
    assert same(a, b)
    assert not np.array_equal(a.depth, c.depth, equal_nan=True)
    assert not np.array_equal(a.rgb, c.rgb)
    assert np.array_equal(a.masks["board"], c.masks["board"])  # masks are ground truth, never noisy
    clean1, clean2 = world.render(seed=1, noise=False), world.render(seed=2, noise=False)
    assert same(clean1, clean2)


def test_a_rebuilt_world_renders_the_same_frame(kinect_plane_world):
    kinect_plane_world.place_in_front_of_camera("board", 1.0)
    first = kinect_plane_world.render(seed=4)
    other = World(plane_scene("kinect_v1"))
    second = other.render(seed=4)
    other.close()
    assert same(first, second)


def test_rgb_noise_level(kinect_plane_world):
    world = kinect_plane_world
    world.place_in_front_of_camera("board", 1.0)
    clean, noisy = world.render(noise=False), world.render(seed=9)
    diff = noisy.rgb.astype(float) - clean.rgb.astype(float)
    unclipped = (clean.rgb > 10) & (clean.rgb < 245)
    assert 1.8 < np.std(diff[unclipped]) < 2.2  # kinect_v1: sigma = 2 intensity levels
