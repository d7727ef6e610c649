"""Rendered frames written as files, as a user would have them: the fusion suite's table scenes
(`evaluation.suites.fusion.e2e_scene`) with the mannequin behind the table."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import pytest

from tests.plugins.conftest import toy_distribution  # noqa: F401 (the toy plugin distribution fixture)


@dataclass
class Files:
    """PNG frames (and depth .npy, K.json) of one layout, and the template arguments of its objects."""

    dir: Path
    frames: list[Path]
    depths: list[Path]
    calibration: Path
    K: Path
    templates: list[str]  # NAME=IMAGE:WIDTH_M


def _render(out: Path, layout: str, target: str, n: int, seed: int) -> Files:
    from evaluation.suites.fusion import E2E_OBJECTS, E2E_PERSON_M, E2E_SCALE, e2e_scene, object_textures
    from sim.builders.person import person_builder
    from sim.human import Person
    from sim.scene import PersonConfig
    from sim.world import World

    out.mkdir()
    world = World(e2e_scene(layout), extra_builders=[person_builder(PersonConfig("user", distance_m=E2E_PERSON_M[layout]))])
    try:
        person = Person(world, "user")
        person.set_arm_preset("not_pointing")
        T_world_cam, truth = world.T_world_cam(), world.object_truths()[target]
        cam = T_world_cam[:3, 3]
        person.look_at(cam)
        calibration = world.render(seed=seed + 1).rgb
        T = T_world_cam @ truth.T_cam_obj
        if layout == "gaze":
            person.look_at(cam + 0.6 * (T[:3, 3] - cam), head=True)
            person.look_at(T[:3, 3])
        else:
            right_of_image = truth.corners_px[:, 0].mean() > calibration.shape[1] / 2
            person.point_at(T[:3, 3], hand="left" if right_of_image else "right", target=target)
        frames = [world.render(seed=seed + 2 + i) for i in range(n)]
    finally:
        world.close()
    files = Files(out, [], [], out / "calibration.png", out / "K.json", [])
    cv2.imwrite(str(files.calibration), cv2.cvtColor(calibration, cv2.COLOR_RGB2BGR))
    for i, f in enumerate(frames):
        files.frames.append(out / f"frame{i}.png")
        cv2.imwrite(str(files.frames[-1]), cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR))
        files.depths.append(out / f"depth{i}.npy")
        np.save(files.depths[-1], f.depth)
    files.K.write_text(json.dumps({"K": frames[0].K.tolist()}))
    textures = object_textures()
    files.templates = [f"{o.name}={textures[o.name]}:{E2E_SCALE[layout] * o.width_m}" for o in E2E_OBJECTS]
    return files


@pytest.fixture(scope="session")
def gaze_files(tmp_path_factory) -> Files:
    """The person close behind the tall table, looking at the red book (two frames), plus a frame
    looking into the camera (calibration)."""
    return _render(tmp_path_factory.mktemp("frames") / "gaze", "gaze", "red_book", 2, seed=40)


@pytest.fixture(scope="session")
def pointing_files(tmp_path_factory) -> Files:
    """The person behind the long table pointing at the tea box (one RGB-D frame)."""
    return _render(tmp_path_factory.mktemp("frames") / "pointing", "pointing", "tea_box", 1, seed=50)
