"""Table 5's framing (`evaluation.suites.pointing.aim_at_person`): the camera turns to the person so
that the tallest and the shortest person of either bundled population keep the whole head and the
pointing forearm in the image at every Table-5 distance, which the camera's aim as built did not;
`World.aim_camera` leaves the exposure metered as built."""

import itertools

import numpy as np
import pytest

from evaluation.populations import bundled_population, load_population
from evaluation.suites.pointing import CAMERA, DISTANCES, POINTING_PRESETS, build_world
from evaluation.suites.pointing.scene import CROWN_MARGIN_PX, TABLE5_LOOK_AT, aim_at_person
from sim.appearance import PersonAppearance
from sim.errors import SceneError

W, H = CAMERA["width_px"], CAMERA["height_px"]


def _heights() -> tuple[float, float]:
    heights = [g.appearance.height_m for name in ("development", "test")
               for g in load_population(bundled_population(name)).groups]
    return min(heights), max(heights)


def _pixels(world, person, height):
    """(u, v) of the top of the head, the nose and both elbows and wrists in the current pose."""
    T_cam_world = np.linalg.inv(world.T_world_cam())
    pts = dict(person.points_world())
    pts["crown"] = person.T_world_person()[:3, 3] + [0.0, 0.0, height]
    out = {}
    for name in ("crown", "nose", "left_elbow", "right_elbow", "left_wrist", "right_wrist"):
        p = T_cam_world[:3, :3] @ pts[name] + T_cam_world[:3, 3]
        uv = world.K @ p
        out[name] = uv[:2] / uv[2]
    return out


def _poses():
    """Every pointing preset and hand at the suite's extreme yaw (+-20 deg) and bearing (+-4 deg),
    three draws of its 12 deg direction jitter."""
    return itertools.product(POINTING_PRESETS, ("left", "right"), (-20.0, 20.0), (-4.0, 4.0), range(3))


@pytest.mark.parametrize("which", [0, 1], ids=["shortest", "tallest"])
def test_head_and_pointing_forearm_in_view_at_every_distance(which):
    height = _heights()[which]
    world, person = build_world(False, appearance=PersonAppearance(height_m=height))
    try:
        for d, (preset, hand, yaw, bearing, seed) in itertools.product(DISTANCES, list(_poses())):
            aim_at_person(world, person, d, bearing, yaw)
            person.set_arm_preset(preset, hand, jitter_deg=12.0, seed=seed)
            px = _pixels(world, person, height)
            where = f"{height} m person at {d} m, {preset} {hand}, yaw {yaw}, bearing {bearing}"
            assert CROWN_MARGIN_PX - 1 <= px["crown"][1] and 0 <= px["nose"][1] < H, where
            for joint in ("elbow", "wrist"):
                u, v = px[f"{hand}_{joint}"]
                assert 0 <= v < H, (where, joint, v)
                # sideways the webcam's 70.4 deg cannot hold a tall person's outstretched arm at 1.22 m
                # (scene.py, AIM_... comment): only that wrist may leave the image's sides
                if not (joint == "wrist" and preset == "extended_outward" and d == DISTANCES[0]):
                    assert 0 <= u < W, (where, joint, u)
    finally:
        world.close()


def test_the_aim_as_built_cut_the_head_or_the_forearm_at_1_22_m():
    """What the framing fixes: with the camera's aim as built, the tallest person's head top and the
    shortest person's bent pointing wrist fell outside the image at 1.22 m."""
    lost = set()
    for height in _heights():
        world, person = build_world(False, appearance=PersonAppearance(height_m=height))
        for preset, hand, yaw, bearing, seed in _poses():
            world.aim_camera(TABLE5_LOOK_AT)
            person.place(DISTANCES[0], bearing, yaw)
            person.set_arm_preset(preset, hand, jitter_deg=12.0, seed=seed)
            px = _pixels(world, person, height)
            if px["crown"][1] < 0:
                lost.add((height, "crown"))
            if preset.startswith("bent") and px[f"{hand}_wrist"][1] >= H:
                lost.add((height, "bent wrist"))
        world.close()
    shortest, tallest = _heights()
    assert {(tallest, "crown"), (shortest, "bent wrist")} <= lost, lost


def test_aim_camera_keeps_the_metered_exposure():
    world, person = build_world(False)
    try:
        gain = world.meter_exposure()
        aim_at_person(world, person, DISTANCES[0], 3.0, 0.0)
        before = world.T_world_cam()
        assert world.meter_exposure() == pytest.approx(gain)
        np.testing.assert_allclose(world.T_world_cam(), before)  # metering restores the aim
        # at 1.22 m it looks further down than the aim as built (2.3 deg), the head at the top edge
        assert before[2, 2] < -np.sin(np.radians(4.0))
    finally:
        world.close()


def test_aim_camera_needs_a_free_camera():
    from sim.scene import Scene
    from sim.world import World

    world = World(Scene())
    try:
        with pytest.raises(SceneError, match="free camera"):
            world.aim_camera((1.0, 0.0, 1.0))
    finally:
        world.close()
