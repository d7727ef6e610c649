"""The mannequin: presets classified right from ground-truth keypoints, point_at geometry, left/right."""

import numpy as np
import pytest

from evaluation.suites.pointing import build_world
from hri.landmarks import BodyKeypoints
from hri.pointing import PointingClassifier
from sim.errors import SceneError
from sim.camera import project
from sim.human import ARM_PRESETS
from sim.scene import PersonConfig


@pytest.fixture(scope="module")
def scene():
    world, person = build_world(False)
    person.place(2.44)
    frame = world.render(seed=0, noise=False)  # the camera never moves: its K and pose serve every pose below
    yield world, person, frame
    world.close()


@pytest.mark.parametrize("hand", ["left", "right"])
@pytest.mark.parametrize("preset", [p for p in ARM_PRESETS if p != "not_pointing"])
@pytest.mark.parametrize("distance", [1.22, 4.88])
def test_presets_classified_from_ground_truth(scene, preset, hand, distance):
    world, person, frame = scene
    person.place(distance, yaw_deg=10.0)
    person.set_arm_preset(preset, hand)
    truth = person.truth(frame)
    r = PointingClassifier().classify(BodyKeypoints.from_dict(truth.points_px))
    expected_kind = "straight" if preset == "straight" else preset.split("_")[1]
    assert (r.pointing, r.hand, r.kind) == (True, hand, expected_kind)
    assert truth.pointing_hand == hand and truth.preset == preset
    assert truth.bent == preset.startswith("bent")


def test_not_pointing_preset(scene):
    world, person, frame = scene
    person.place(2.44)
    person.set_arm_preset("not_pointing", jitter_deg=12.0, seed=3)
    truth = person.truth(frame)
    assert truth.pointing_hand is None
    assert not PointingClassifier().classify(BodyKeypoints.from_dict(truth.points_px)).pointing


@pytest.mark.parametrize("bent", [False, True])
def test_point_at_puts_the_target_on_the_forearm_line(scene, bent):
    world, person, frame = scene
    person.place(2.44, bearing_deg=3.0, yaw_deg=-15.0)
    T = person.T_world_person()
    target = T[:3, 3] + T[:3, :3] @ np.array([1.2, -0.9, 0.8])
    person.point_at(target, "right", bent=bent, target="thing")
    p = person.points_world()
    d = p["right_wrist"] - p["right_elbow"]
    r = target - p["right_elbow"]
    assert r @ d > 0
    assert np.linalg.norm(np.cross(d / np.linalg.norm(d), r)) < 1e-9
    # in the image the Eq. 12 line passes through the target's projection
    t = person.truth(frame)
    tgt_px = project(frame.K, (np.linalg.inv(frame.T_world_cam) @ np.append(target, 1.0))[:3])
    e, w = t.points_px["right_elbow"], t.points_px["right_wrist"]
    b = w - e
    assert abs(b[0] * (tgt_px - e)[1] - b[1] * (tgt_px - e)[0]) / np.linalg.norm(b) < 1e-6
    assert t.pointed_object == "thing" and t.bent is bent


def test_left_and_right_are_the_persons_own(scene):
    world, person, frame = scene
    person.place(2.44)  # facing the camera: the person's right appears on the image's left
    person.set_arm_preset("extended_outward", "right")
    t = person.truth(frame)
    assert t.points_px["right_shoulder"][0] < t.points_px["nose"][0] < t.points_px["left_shoulder"][0]
    assert t.points_px["right_wrist"][0] < t.points_px["right_shoulder"][0] - 100
    person.place(2.44, yaw_deg=180.0)  # back to the camera: sides swap in the image
    t = person.truth(frame)
    assert t.points_px["right_shoulder"][0] > t.points_px["left_shoulder"][0]


def test_head_eyes_jaw_and_gaze_truth(scene):
    world, person, frame = scene
    person.place(1.5)
    person.set_head(20.0, -5.0)
    t = person.truth(frame)
    assert (t.head_yaw_deg, t.head_pitch_deg) == pytest.approx((20.0, -5.0))
    cam = world.T_world_cam()[:3, 3]
    person.look_at(cam, head=True)
    t = person.truth(frame)
    to_cam = -t.gaze_origin_cam / np.linalg.norm(t.gaze_origin_cam)
    assert np.degrees(np.arccos(np.clip(t.gaze_dir_cam @ to_cam, -1, 1))) < 0.5
    assert abs(t.head_yaw_deg) < 1.0  # facing the camera needs no yaw
    person.set_head(0.0, 0.0)
    person.look_at(cam + np.array([0.0, 0.5, 0.0]))  # 0.5 m to the camera's left = the person's right
    t = person.truth(frame)
    assert t.eye_dirs_cam["left"][0] < -0.1 and t.eye_dirs_cam["right"][0] < -0.1
    person.set_jaw(1.0)
    t1 = person.truth(frame)
    person.set_jaw(0.0)
    t0 = person.truth(frame)
    assert t1.jaw_open == pytest.approx(1.0) and t0.jaw_open == pytest.approx(0.0)
    assert t1.points_px["chin"][1] > t0.points_px["chin"][1] + 2  # the chin drops in the image
    for name in ("nose_tip", "chin", "left_eye_outer", "right_eye_outer", "left_mouth_corner", "right_mouth_corner"):
        assert t0.in_view[name]
    assert t0.points_px["left_eye_outer"][0] > t0.points_px["right_eye_outer"][0]


def test_bad_person_input_raises_scene_error(scene):
    world, person, frame = scene
    with pytest.raises(SceneError, match="name"):
        PersonConfig("a/b")
    with pytest.raises(SceneError, match="preset"):
        person.set_arm_preset("wave")
    with pytest.raises(SceneError, match="hand"):
        person.point_at([3, 0, 1], "both")
    with pytest.raises(SceneError, match="open_fraction"):
        person.set_jaw(1.5)


def test_two_people_have_their_own_prefixed_elements():
    import mujoco

    from evaluation.suites.pointing import pointing_scene
    from sim.builders.person import add_person, person_builder
    from sim.human import Person
    from sim.world import World

    def twice(spec):
        add_person(spec, PersonConfig("ann"))
        with pytest.raises(SceneError, match="already"):
            add_person(spec, PersonConfig("ann"))

    world = World(pointing_scene(False), extra_builders=[twice, person_builder(PersonConfig("ben", yaw_deg=90.0))])
    try:
        for name in ("ann/head_yaw", "ben/head_yaw", "ann/r_elbow", "ben/jaw"):
            assert mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_JOINT, name) >= 0
        ann, ben = Person(world, "ann"), Person(world, "ben")
        ben.set_head(30.0, 0.0)
        assert world.data.joint("ann/head_yaw").qpos[0] == 0.0
        assert world.data.joint("ben/head_yaw").qpos[0] == pytest.approx(np.radians(30.0))
        with pytest.raises(SceneError, match="no person named"):
            Person(world, "cat")
    finally:
        world.close()


def test_head_angles_outside_the_joint_range_raise(scene):
    world, person, frame = scene
    with pytest.raises(SceneError, match="head_pitch"):
        person.set_head(0.0, 80.0)


def _first_geom_hit(world, point):
    """Name of the first geom on the ray from the camera to world `point`."""
    import mujoco

    cam = world.T_world_cam()[:3, 3]
    geomid = np.array([-1], dtype=np.int32)
    mujoco.mj_ray(world.model, world.data, cam, point - cam, None, 1, -1, geomid)
    return mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_GEOM, int(geomid[0]))


@pytest.mark.parametrize("eye_yaw,eye_pitch", [(0, 0), (25, 0), (-25, 0), (0, 20), (0, -15), (15, 15)])
def test_lids_cover_the_top_of_the_iris_and_the_pupil_shows(scene, eye_yaw, eye_pitch):
    from sim.builders.person import PUPIL_X

    world, person, frame = scene
    person.place(0.9)
    person.set_head(0.0, -10.0)  # the face turned up a little toward the lower camera
    person.set_eyes(eye_yaw, eye_pitch)
    for side in ("left", "right"):
        c = person.points_world()[f"{side}_eye"]
        R = world.data.xmat[person._body(f"{side}_eye")].reshape(3, 3)
        s = person.scale
        assert _first_geom_hit(world, c + R @ np.array([PUPIL_X, 0, 0]) * s) == f"user/{side}_pupil"
        iris_top = c + R @ np.array([0.0115, 0, 0.0054]) * s  # 0.5 mm inside the iris's upper rim
        # the upper lid, its lash line, or the face surface above the opening
        assert _first_geom_hit(world, iris_top) in (f"user/{side}_upper_lid", f"user/{side}_lid_line", "user/face")
        temporal = 1.0 if side == "left" else -1.0  # the iris rim toward the ear (+y = the person's left)
        iris_side = c + R @ np.array([0.0115, temporal * 0.0045, 0]) * s
        assert _first_geom_hit(world, iris_side) == f"user/{side}_iris"  # shows in the opening
