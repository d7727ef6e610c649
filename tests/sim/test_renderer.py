"""The World's renderer reuses the process's idle GL contexts; the pixels do not depend on it."""

from __future__ import annotations

import dataclasses

import numpy as np

from scenes import bundled_scene
from sim.scene_file import load_scene
from sim.world import World
from tests.sim.conftest import plane_scene


def _frame(scene):
    world = World(scene)
    try:
        world.place_in_front_of_camera(scene.objects[0].name, 0.9, yaw_deg=20.0)
        frame = world.render(seed=2)
        return frame, {r._gl_context for r in (world._renderer, world._rgb_renderer) if r is not None}
    finally:
        world.close()


def test_a_closed_worlds_gl_context_renders_the_next_world_alike():
    scene = load_scene(bundled_scene("single_object"))
    first, contexts = _frame(scene)
    # another world (its own scene, anti-aliased: a multisampled buffer) renders in between
    other = plane_scene("kinect_v1")
    _, used = _frame(dataclasses.replace(other, camera=dataclasses.replace(other.camera, antialias_samples=4)))
    again, reused = _frame(scene)
    assert contexts <= used and reused <= used  # the idle contexts were taken again
    assert np.array_equal(first.rgb, again.rgb)
    assert np.array_equal(first.depth, again.depth, equal_nan=True)
    assert all(np.array_equal(first.masks[n], again.masks[n]) for n in first.masks)
