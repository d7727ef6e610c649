"""Shared worlds for the simulation tests (each World holds one GL renderer; build few)."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest  # noqa: E402

from scenes import SCENES_DIR, bundled_scene  # noqa: E402
from sim.scene import (CameraConfig, CameraRelativePose, PlanarObjectConfig, RobotConfig, Scene,  # noqa: E402
                       TableConfig)
from sim.scene_file import load_scene  # noqa: E402
from sim.world import World  # noqa: E402

TEXTURES = SCENES_DIR / "textures"


def plane_scene(profile: str) -> Scene:
    """A large flat board (1.6 x 1.2 m) in front of a free camera, nothing else near it."""
    board = PlanarObjectConfig("board", 1.6, 1.2, 0.01, TEXTURES / "coffee.png", {}, CameraRelativePose(1.0))
    # at the fixed nominal exposure: the sensor model's own noise (auto-exposure: test_exposure.py)
    camera = CameraConfig(profile=profile, mount="free", position_m=(0.0, 0.0, 1.5), look_at_m=(1.0, 0.0, 1.5),
                          auto_exposure=False)
    return Scene(objects=[board], camera=camera, table=TableConfig(enabled=False), robot=RobotConfig(enabled=False))


@pytest.fixture(scope="session")
def single_world():
    """The bundled one-object scene with the noise-free profile and no table (nothing occludes)."""
    scene = load_scene(bundled_scene("single_object"))
    world = World(dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, profile="ideal"),
                                      table=TableConfig(enabled=False)))
    yield world
    world.close()


@pytest.fixture(scope="session")
def kinect_plane_world():
    world = World(plane_scene("kinect_v1"))
    yield world
    world.close()


@pytest.fixture(scope="session")
def ideal_plane_world():
    world = World(plane_scene("ideal"))
    yield world
    world.close()


@pytest.fixture()
def texture_dir() -> Path:
    return TEXTURES
