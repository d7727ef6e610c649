"""Each sweep factor changes what it names and nothing else."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from evaluation.factors import FACTORS, Conditions, camera, factor, lighting, with_value
from evaluation.suites.sweep.run import render
from hri.errors import InputError
from scenes import bundled_scene
from sim.scene import TableConfig
from sim.scene_file import load_scene
from sim.world import World

NAME = "astronaut"


@pytest.fixture(scope="module")
def scene():
    s = load_scene(bundled_scene("single_object"))
    return dataclasses.replace(s, camera=dataclasses.replace(s.camera, profile="ideal"), table=TableConfig(enabled=False))


@pytest.fixture(scope="module")
def world(scene):
    w = World(scene)
    yield w
    w.close()


@pytest.fixture(scope="module")
def base(world):
    return render(world, NAME, Conditions(), seed=0)


def test_every_factor_sets_only_its_own_field():
    factor("distance_m")  # loads the kind modules
    for name, f in FACTORS.items():
        value = (f.choices[-1] if f.choices else "skin_VI" if f.named else (f.lo + f.hi) // 2 if f.integer
                 else (f.lo + f.hi) / 2 + 0.01)
        changed = with_value(Conditions(), name, value)
        diff = {k for k, v in dataclasses.asdict(changed).items() if v != getattr(Conditions(), k)}
        assert diff == {name}


def test_distance_moves_the_object_along_the_optical_axis_only(world, base):
    far = render(world, NAME, Conditions(distance_m=1.5), seed=0)
    T0, T1 = base.objects[NAME].T_cam_obj, far.objects[NAME].T_cam_obj
    np.testing.assert_allclose(T1[:3, 3], [0.0, 0.0, 1.5], atol=1e-9)
    np.testing.assert_allclose(T1[:3, :3], T0[:3, :3], atol=1e-12)
    assert far.masks[NAME].sum() < base.masks[NAME].sum()


def test_yaw_roll_and_lateral_change_only_their_part_of_the_pose(world, base):
    T0 = base.objects[NAME].T_cam_obj
    for c, angle, axis in ((Conditions(yaw_deg=30), 30, 1), (Conditions(roll_deg=20), 20, 2)):
        T = render(world, NAME, c, seed=0).objects[NAME].T_cam_obj
        R = T0[:3, :3].T @ T[:3, :3]  # the turn in the object frame
        assert np.degrees(np.arccos((np.trace(R) - 1) / 2)) == pytest.approx(angle)
        assert abs(R[axis, axis]) == pytest.approx(1.0)  # about the object's y (yaw) or z (roll)
        np.testing.assert_allclose(T[:3, 3], T0[:3, 3], atol=1e-9)
    T = render(world, NAME, Conditions(lateral_m=0.2), seed=0).objects[NAME].T_cam_obj
    np.testing.assert_allclose(T[:3, 3] - T0[:3, 3], [0.2, 0.0, 0.0], atol=1e-9)


def test_lighting_changes_the_image_only(world, base):
    rig = render(world, NAME, Conditions(), seed=0, varied_lighting=True)
    dim = render(world, NAME, Conditions(light_intensity=0.3), seed=0, varied_lighting=True)
    warm = render(world, NAME, Conditions(colour_temperature_k=2700), seed=0, varied_lighting=True)
    side = render(world, NAME, Conditions(light_azimuth_deg=90, light_elevation_deg=10), seed=0, varied_lighting=True)
    face = base.face_masks[NAME]
    assert dim.rgb[face].mean() < 0.7 * rig.rgb[face].mean()
    ratio = lambda f: f.rgb[face][:, 0].mean() / f.rgb[face][:, 2].mean()  # noqa: E731
    assert ratio(warm) > 1.3 * ratio(rig)
    assert np.abs(side.rgb[face].astype(int) - rig.rgb[face]).mean() > 2
    for f in (rig, dim, warm, side):
        np.testing.assert_array_equal(f.objects[NAME].T_cam_obj, base.objects[NAME].T_cam_obj)
        np.testing.assert_array_equal(f.masks[NAME], base.masks[NAME])
        np.testing.assert_array_equal(np.isnan(f.depth), np.isnan(base.depth))
    again = render(world, NAME, Conditions(), seed=0)  # a sweep without lighting factors: the scene's lights
    np.testing.assert_array_equal(again.rgb, base.rgb)


@pytest.mark.parametrize("c", [Conditions(exposure=1.5), Conditions(defocus_px=3), Conditions(motion_blur_px=8),
                               Conditions(jpeg_quality=20)])
def test_image_factors_leave_depth_masks_and_truth_unchanged(world, base, c):
    f = render(world, NAME, c, seed=0)
    assert not np.array_equal(f.rgb, base.rgb)
    np.testing.assert_array_equal(f.depth, base.depth)
    np.testing.assert_array_equal(f.masks[NAME], base.masks[NAME])
    np.testing.assert_array_equal(f.objects[NAME].T_cam_obj, base.objects[NAME].T_cam_obj)
    np.testing.assert_array_equal(f.objects[NAME].corners_px, base.objects[NAME].corners_px)
    assert f.objects[NAME].visible_fraction == base.objects[NAME].visible_fraction


def test_motion_blur_does_not_move_the_image():
    img = np.zeros((20, 41, 3), np.uint8)
    img[:, 20] = 255
    for length in (4, 7, 10):
        col = camera.apply_image(img, Conditions(motion_blur_px=length))[10, :, 0].astype(float)
        assert (col * np.arange(41)).sum() / col.sum() == pytest.approx(20.0, abs=0.05)
        assert (col > 0).sum() >= length - 1


def test_width_px_scales_the_camera_and_nothing_else(scene):
    w = World(camera.sensor_scene(scene, Conditions(width_px=320)))
    f = render(w, NAME, Conditions(), seed=0)
    w.close()
    assert f.rgb.shape == (240, 320, 3)
    assert f.K[0, 0] == pytest.approx(525.0 / 2)
    np.testing.assert_allclose(f.objects[NAME].T_cam_obj[:3, 3], [0, 0, 1.0], atol=1e-9)


def test_occluded_fraction_covers_that_share_of_the_face_from_the_left(world, base):
    f = render(world, NAME, Conditions(occluded_fraction=0.3), seed=0)
    face0, face1 = base.face_masks[NAME], f.face_masks[NAME]
    assert face1.sum() / face0.sum() == pytest.approx(0.7, abs=0.01)
    assert f.objects[NAME].visible_fraction == pytest.approx(0.7 * base.objects[NAME].visible_fraction, abs=0.01)
    covered = face0 & ~face1
    assert np.nonzero(covered)[1].max() < np.nonzero(face1)[1].min() + 1  # all left of what is still seen
    assert np.nanmax(f.depth[covered]) < np.nanmin(base.depth[face0])  # the board is in front
    np.testing.assert_array_equal(f.objects[NAME].T_cam_obj, base.objects[NAME].T_cam_obj)
    np.testing.assert_array_equal(f.rgb[~covered & base.masks[NAME]], base.rgb[~covered & base.masks[NAME]])


def test_factor_look_up_errors_are_one_line():
    with pytest.raises(InputError, match="unknown factor"):
        factor("brightness")
    with pytest.raises(InputError, match="does not apply to --module object"):
        factor("person_bearing_deg", "object")
    with pytest.raises(InputError, match="does not apply to --module pointing"):
        factor("yaw_deg", "pointing")
    with pytest.raises(InputError, match="outside"):
        with_value(Conditions(), "occluded_fraction", 1.5)


def test_the_lighting_rig_of_the_factors():
    from sim.appearance import Lighting

    r = lighting.rig(Lighting(), Conditions(light_intensity=0.5, light_azimuth_deg=45, colour_temperature_k=3000))
    base = Lighting()
    assert (r.intensity, r.ambient, r.fill) == (base.intensity * 0.5, base.ambient * 0.5, base.fill * 0.5)
    assert (r.azimuth_deg, r.elevation_deg, r.colour_temperature_k) == (45, base.elevation_deg, 3000)


def test_person_factors_move_the_person_only():
    from evaluation.suites.pointing import build_world
    from evaluation.suites.sweep.person_run import place_person

    world, person = build_world(False)
    try:
        place_person(person, Conditions())
        arms = world.data.qpos.copy()
        place_person(person, Conditions(person_distance_m=3.5, person_bearing_deg=20.0))
        cam, axis = world.T_world_cam()[:3, 3], world.T_world_cam()[:3, 2]
        root = person.T_world_person()[:3, 3]
        d = root[:2] - cam[:2]
        assert np.linalg.norm(d) == pytest.approx(3.5)
        bearing = np.degrees(np.arctan2(axis[1], axis[0]) - np.arctan2(d[1], d[0]))
        assert bearing == pytest.approx(20.0)  # to the camera's right
        np.testing.assert_array_equal(world.data.qpos, arms)  # the arms and head did not move
    finally:
        world.close()


def test_a_population_groups_lighting_is_the_base_of_the_lighting_factors(world):
    from sim.appearance import Lighting

    group = Lighting(intensity=0.4, ambient=0.2, fill=0.1)
    lighting.apply(world, Conditions(), False, group)
    assert world.lighting == group  # no lighting factor varied: the group's light as it is
    lighting.apply(world, Conditions(light_intensity=0.5), True, group)
    assert world.lighting == lighting.rig(group, Conditions(light_intensity=0.5))
    lighting.apply(world, Conditions(), False)
    assert world.lighting == world.scene.lighting
