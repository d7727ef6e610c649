"""Anti-aliased RGB (camera.antialias_samples): edges blend, geometry and ground truth stay exact."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from sim.camera import pose_matrix
from sim.errors import SceneError
from sim.scene import CameraConfig, CameraRelativePose, PlanarObjectConfig, RobotConfig, Scene, TableConfig
from sim.world import FACING_CAMERA, World
from tests.sim.test_projection import corners_from_mask


@pytest.fixture(scope="module")
def worlds(tmp_path_factory):
    """The same scene, exact and 4x multisampled: a black board (2 mm thin: its sides never show)
    in front of a large white one."""
    folder = tmp_path_factory.mktemp("aa")
    cv2.imwrite(str(folder / "black.png"), np.full((64, 64, 3), 10, np.uint8))
    cv2.imwrite(str(folder / "white.png"), np.full((64, 64, 3), 230, np.uint8))
    board = PlanarObjectConfig("board", 0.4, 0.3, 0.002, folder / "black.png", {}, CameraRelativePose(1.0))
    backing = PlanarObjectConfig("backing", 2.4, 1.8, 0.002, folder / "white.png", {}, CameraRelativePose(1.6))
    camera = CameraConfig(profile="ideal", mount="free", position_m=(0.0, 0.0, 1.5), look_at_m=(1.0, 0.0, 1.5))
    scene = Scene(objects=[board, backing], camera=camera, table=TableConfig(enabled=False), robot=RobotConfig(enabled=False))
    exact = World(scene)
    aa = World(dataclasses.replace(scene, camera=dataclasses.replace(camera, antialias_samples=4)))
    yield exact, aa
    exact.close()
    aa.close()


POSES = [(0.0, 0.0, 7.0), (30.0, -15.0, -11.0), (-40.0, 20.0, 23.0)]


def render_both(worlds, yaw, pitch, roll, seed=0, noise=False):
    frames = []
    for world in worlds:
        R = FACING_CAMERA @ Rotation.from_euler("YXZ", [yaw, pitch, roll], degrees=True).as_matrix()
        world.set_object_pose("board", world.T_world_cam() @ pose_matrix(R, [0.02, -0.01, 1.0]))
        frames.append(world.render(seed=seed, noise=noise))
    return frames


def boundary(mask: np.ndarray) -> np.ndarray:
    """Pixels of the mask with a 4-neighbour outside it, or outside with one inside."""
    inner = cv2.erode(mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    outer = cv2.dilate(mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    return outer & ~inner


@pytest.mark.parametrize("yaw, pitch, roll", POSES)
def test_edges_blend_and_masks_depth_truth_are_unchanged(worlds, yaw, pitch, roll):
    exact, aa = render_both(worlds, yaw, pitch, roll)
    assert np.array_equal(exact.masks["board"], aa.masks["board"])
    assert np.array_equal(exact.face_masks["board"], aa.face_masks["board"])
    assert np.array_equal(exact.depth, aa.depth, equal_nan=True)
    np.testing.assert_array_equal(exact.objects["board"].corners_px, aa.objects["board"].corners_px)
    mask = exact.face_masks["board"]
    grey_exact, grey_aa = (cv2.cvtColor(f.rgb, cv2.COLOR_RGB2GRAY).astype(float) for f in (exact, aa))
    ring = cv2.dilate(mask.astype(np.uint8), np.ones((9, 9))).astype(bool) & ~cv2.dilate(mask.astype(np.uint8), np.ones((3, 3))).astype(bool)
    fg, bg = np.median(grey_exact[mask]), np.median(grey_exact[ring])
    edge = boundary(mask) & (exact.masks["board"] == mask)  # not where a pixel shows the box's thin side
    lo, hi = fg + 0.1 * (bg - fg), bg - 0.1 * (bg - fg)
    between = lambda g: ((g > lo) & (g < hi))[edge].mean()  # noqa: E731
    assert between(grey_aa) > 0.2 and between(grey_exact) < 0.03
    # inside the board, away from its edges, the multisampled colour is the exact one
    inside = cv2.erode(mask.astype(np.uint8), np.ones((5, 5))).astype(bool)
    assert inside.sum() > 10000 and np.abs(grey_aa[inside] - grey_exact[inside]).max() <= 2


@pytest.mark.parametrize("yaw, pitch, roll", POSES)
def test_corners_from_antialiased_colour_match_ground_truth(worlds, yaw, pitch, roll):
    """The board's colour thresholded half way between board and wall gives corners within 0.5 px
    of the projected ground truth: multisampling blends edges but does not move them."""
    exact, aa = render_both(worlds, yaw, pitch, roll)
    grey = cv2.cvtColor(aa.rgb, cv2.COLOR_RGB2GRAY).astype(float)
    mask = aa.face_masks["board"]
    ring = cv2.dilate(mask.astype(np.uint8), np.ones((9, 9))).astype(bool) & ~cv2.dilate(mask.astype(np.uint8), np.ones((3, 3))).astype(bool)
    fg, bg = np.median(grey[mask]), np.median(grey[ring])
    dark = grey < 0.5 * (fg + bg)
    truth = aa.objects["board"].corners_px
    assert np.abs(corners_from_mask(dark, truth) - truth).max() < 0.5


def test_noise_is_the_same_draw_and_samples_are_validated(worlds):
    exact, aa = render_both(worlds, 0.0, 0.0, 7.0, seed=3, noise=True)
    assert np.array_equal(exact.depth, aa.depth, equal_nan=True)
    with pytest.raises(SceneError, match="camera.antialias_samples: must be one of"):
        CameraConfig(antialias_samples=3)


def test_colour_only_render_reads_the_multisampled_pass(worlds):
    """depth_and_masks=False renders only the anti-aliasing renderer's pass: the full render's RGB."""
    _, aa = worlds
    full = render_both(worlds, 30.0, -15.0, -11.0)[1]
    only = aa.render(seed=0, noise=False, depth_and_masks=False)
    assert np.array_equal(only.rgb, full.rgb) and only.depth is None and only.masks == {}
