"""World API: posing, joints, the robot, extra builders."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from scenes import bundled_scene
from sim.errors import SceneError
from sim.scene_file import load_scene
from sim.world import World


def test_head_pan_turns_the_camera(single_world):
    world = single_world
    world.set_joint("head_pan", 0.0)
    before = world.T_world_cam()
    world.set_joint("head_pan", 0.5)
    after = world.T_world_cam()
    world.set_joint("head_pan", 0.0)
    # the optical axis (camera z) turned by 0.5 rad about the world vertical
    a, b = before[:3, 2], after[:3, 2]
    heading = math.atan2(b[1], b[0]) - math.atan2(a[1], a[0])
    assert heading == pytest.approx(0.5, abs=1e-6)


def test_joint_limits_are_baxters(single_world):
    model = single_world.model
    for side in ("left", "right"):
        for joint, (lo, hi) in {"s0": (-1.7016, 1.7016), "s1": (-2.147, 1.047), "e0": (-3.0541, 3.0541),
                                "e1": (-0.05, 2.618), "w0": (-3.059, 3.059), "w1": (-1.5707, 2.094),
                                "w2": (-3.059, 3.059)}.items():
            np.testing.assert_allclose(model.joint(f"{side}_{joint}").range, [lo, hi])
    with pytest.raises(SceneError, match="outside its range"):
        single_world.set_joint("left_e1", -1.0)
    with pytest.raises(SceneError, match="no joint"):
        single_world.set_joint("elbow", 0.0)
    with pytest.raises(SceneError, match="no object"):
        single_world.place_in_front_of_camera("teapot", 1.0)


def test_camera_looks_along_its_z_axis(single_world):
    world = single_world
    world.place_in_front_of_camera("astronaut", 1.0)
    frame = world.render(noise=False)
    T_world_obj = world.T_world_obj("astronaut")
    centre_cam = np.linalg.inv(frame.T_world_cam) @ T_world_obj[:, 3]
    np.testing.assert_allclose(centre_cam[:3], [0, 0, 1.0], atol=1e-9)
    # the face centre is at the principal point and the image's y axis points down in the world
    ys, xs = np.nonzero(frame.face_masks["astronaut"])
    assert abs(xs.mean() - frame.K[0, 2]) < 0.6 and abs(ys.mean() - frame.K[1, 2]) < 0.6
    assert frame.T_world_cam[2, 1] < 0  # camera +y (image down) has a downward world component


def test_extra_builders_add_bodies_outside_masks_and_truth():
    def add_pillar(spec: mujoco.MjSpec) -> None:
        spec.worldbody.add_geom(name="pillar", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.05, 0.4],
                                pos=[0.9, 0.0, 1.2], rgba=[0, 0, 1, 1], contype=0, conaffinity=0)

    world = World(load_scene(bundled_scene("single_object")), extra_builders=[add_pillar])
    frame = world.render(noise=False)
    world.close()
    assert set(frame.masks) == set(frame.objects) == {"astronaut"}
    # the pillar stands between the camera and the object and hides part of it
    assert 0.05 < frame.objects["astronaut"].visible_fraction < 0.95
    blue = (frame.rgb[..., 2] > 120) & (frame.rgb[..., 0] < 60)
    assert blue.sum() > 1000 and not (blue & frame.masks["astronaut"]).any()


def test_kinect_intrinsics_from_fovy(kinect_plane_world):
    np.testing.assert_allclose(kinect_plane_world.K, [[525.0, 0, 319.5], [0, 525.0, 239.5], [0, 0, 1]], atol=1e-9)
    frame = kinect_plane_world.render(seed=0)
    assert frame.rgb.shape == (480, 640, 3) and frame.rgb.dtype == np.uint8
    assert frame.depth.shape == (480, 640) and frame.profile == "kinect_v1" and frame.seed == 0


def test_single_pass_depth_and_ids_equal_mujoco_renderers_modes(single_world):
    """World reads depth and segmentation from one pass; mujoco.Renderer's own modes agree."""
    world = single_world
    world.place_in_front_of_camera("astronaut", 0.9, yaw_deg=20.0)
    frame = world.render(noise=False)
    r = world._renderer
    r.update_scene(world.data, camera="head_camera")
    r.enable_depth_rendering()
    depth = r.render()
    r.enable_segmentation_rendering()
    seg = r.render()
    r.disable_segmentation_rendering()
    hit = seg[..., 0] >= 0
    assert np.array_equal(np.isfinite(frame.depth), hit)
    np.testing.assert_allclose(frame.depth[hit], depth[hit], rtol=1e-6)
    face_id = world.model.geom("object/astronaut/face").id
    assert np.array_equal(frame.face_masks["astronaut"], (seg[..., 0] == face_id) & (seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)))


@pytest.fixture(scope="module")
def noisy_exposed_world():
    """A board before a free camera with RGB noise and auto-exposure (gain != 1), no depth noise."""
    from tests.sim.conftest import plane_scene

    scene = plane_scene("ideal")
    scene = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, rgb_noise_sigma=3.0, auto_exposure=True))
    world = World(scene)
    yield world
    world.close()


@pytest.mark.parametrize("noise", [False, True])
def test_colour_only_render_is_the_full_renders_rgb(noisy_exposed_world, noise):
    """depth_and_masks=False skips the segmentation pass: same RGB (noise included) and poses, no
    depth, no masks, visible fractions NaN; in either order."""
    world = noisy_exposed_world
    world.place_in_front_of_camera("board", 1.2, yaw_deg=25.0, offset_m=(0.1, 0.0))
    only = world.render(seed=5, noise=noise, depth_and_masks=False)
    full = world.render(seed=5, noise=noise)
    again = world.render(seed=5, noise=noise, depth_and_masks=False)
    assert world.exposure_gain != 1.0
    assert np.array_equal(only.rgb, full.rgb) and np.array_equal(again.rgb, full.rgb)
    assert only.depth is None and only.masks == {} and only.face_masks == {}
    assert math.isnan(only.objects["board"].visible_fraction) and full.objects["board"].visible_fraction > 0.5
    np.testing.assert_array_equal(only.objects["board"].corners_px, full.objects["board"].corners_px)
    np.testing.assert_array_equal(only.objects["board"].T_cam_obj, full.objects["board"].T_cam_obj)
    np.testing.assert_array_equal(only.T_world_cam, full.T_world_cam)
    assert (only.seed, only.profile) == (full.seed, full.profile)


def test_object_truths_are_a_renders_without_rendering(noisy_exposed_world):
    world = noisy_exposed_world
    world.place_in_front_of_camera("board", 0.9, yaw_deg=-30.0, pitch_deg=10.0, offset_m=(-0.1, 0.05))
    truths = world.object_truths()
    frame = world.render(seed=1, noise=False, depth_and_masks=False)
    assert truths.keys() == frame.objects.keys()
    for name, truth in truths.items():
        np.testing.assert_array_equal(truth.T_cam_obj, frame.objects[name].T_cam_obj)
        np.testing.assert_array_equal(truth.corners_px, frame.objects[name].corners_px)
        assert math.isnan(truth.visible_fraction)
    np.testing.assert_array_equal(world.T_world_cam(), frame.T_world_cam)


def test_colour_only_render_refuses_noise_after_depth_noise(kinect_plane_world):
    with pytest.raises(SceneError, match="depth_and_masks=False with noise"):
        kinect_plane_world.render(seed=0, depth_and_masks=False)
    frame = kinect_plane_world.render(seed=0, noise=False, depth_and_masks=False)
    assert np.array_equal(frame.rgb, kinect_plane_world.render(seed=0, noise=False).rgb)
