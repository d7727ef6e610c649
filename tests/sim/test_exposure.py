"""Camera auto-exposure: the gain scales scene radiance before clipping, is metered once per
lighting on the initial state, leaves depth and segmentation alone, and grows the RGB noise."""

from __future__ import annotations


import numpy as np
import pytest

from scenes import bundled_scene
from sim.appearance import Lighting
from sim.camera import AUTO_EXPOSURE, MID_GREY_LEVEL, metered_level
from sim.errors import SceneError
from sim.scene import CameraConfig, PersonConfig, RobotConfig, Scene, TableConfig
from sim.scene_file import load_scene
from sim.world import World


def wall_scene(auto: bool | None = True, profile: str = "kinect_v1") -> Scene:
    """A free camera looking at the back wall with a person in front of it."""
    camera = CameraConfig(profile=profile, mount="free", position_m=(0.0, 0.0, 1.5), look_at_m=(3.0, 0.0, 1.4),
                          auto_exposure=auto)
    return Scene(objects=[], camera=camera, table=TableConfig(enabled=False), robot=RobotConfig(enabled=False),
                 people=[PersonConfig("p", distance_m=2.0)])


@pytest.fixture(scope="module")
def worlds():
    auto, fixed = World(wall_scene(True)), World(wall_scene(False))
    yield auto, fixed
    auto.close()
    fixed.close()


def test_profiles_default_as_the_real_cameras():
    assert AUTO_EXPOSURE["kinect_v1"] is not None and AUTO_EXPOSURE["c920"] is not None
    assert AUTO_EXPOSURE["ideal"] is None
    world = World(wall_scene(None, "ideal"))
    assert world.exposure is None
    world.close()


def test_dim_room_is_raised_to_mid_grey_with_depth_and_ids_unchanged(worlds):
    auto, fixed = worlds
    for w in worlds:
        w.set_lighting(Lighting.preset("dim"))
    a, f = auto.render(noise=False), fixed.render(noise=False)
    assert auto.exposure_gain > 2.0 and fixed.exposure_gain == 1.0
    assert metered_level(f.rgb) < 60
    assert abs(metered_level(a.rgb) - MID_GREY_LEVEL) < 12
    np.testing.assert_array_equal(auto.geom_ids(), fixed.geom_ids())
    np.testing.assert_array_equal(np.isnan(a.depth), np.isnan(f.depth))
    np.testing.assert_array_equal(a.depth[np.isfinite(a.depth)], f.depth[np.isfinite(f.depth)])


def test_bright_window_recovers_clipped_detail(worlds):
    """Lowering the exposure scales radiance before clipping: pixels clipped at 255 at the nominal
    exposure come back above 255 x gain (impossible by scaling the clipped pixels)."""
    auto, fixed = worlds
    window = Lighting(intensity=1.5, background=2.0, ambient=0.6, fill=0.6)
    for w in worlds:
        w.set_lighting(window)
    a, f = auto.render(noise=False), fixed.render(noise=False)
    gain = auto.exposure_gain
    assert gain < 0.7
    clipped = f.rgb.max(axis=-1) == 255
    assert clipped.mean() > 0.2
    assert (a.rgb[clipped].max(axis=-1) > 255 * gain + 5).any()
    assert np.mean(a.rgb.max(axis=-1) == 255) < clipped.mean()


def test_gain_is_metered_on_the_initial_state_not_the_pose(worlds):
    auto, _ = worlds
    person = auto.people["p"]
    auto.set_lighting(Lighting.preset("side"))
    person.place(2.0)
    first = auto.render(seed=3)
    gain = auto.exposure_gain
    person.place(0.8, bearing_deg=10.0)  # a different previous case, then the lighting comes back
    auto.render(seed=3)
    auto.set_lighting(Lighting.preset("dim"))
    auto.set_lighting(Lighting.preset("side"))
    person.place(2.0)
    again = auto.render(seed=3)
    assert auto.exposure_gain == gain
    np.testing.assert_array_equal(first.rgb, again.rgb)


def test_rgb_noise_grows_with_the_gain(worlds):
    auto, fixed = worlds
    for w in worlds:
        w.set_lighting(Lighting.preset("dim"))
    spread = {}
    for name, w in (("auto", auto), ("fixed", fixed)):
        clean, noisy = w.render(noise=False).rgb.astype(int), w.render(seed=1).rgb.astype(int)
        inner = (clean > 20) & (clean < 235)
        spread[name] = np.std((noisy - clean)[inner])
    expected = np.sqrt(auto.exposure_gain)
    assert spread["auto"] / spread["fixed"] == pytest.approx(expected, rel=0.1)


def test_bundled_default_scenes_keep_the_nominal_exposure():
    for name in ("single_object", "six_objects", "level_object", "cluttered"):
        world = World(load_scene(bundled_scene(name)))
        try:
            world.render(noise=False)
            assert world.exposure_gain == 1.0, name
        finally:
            world.close()


def test_scene_key_is_parsed_and_checked(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[camera]\nprofile = "ideal"\nauto_exposure = true\n')
    assert load_scene(path).camera.auto_exposure is True
    path.write_text('[camera]\nauto_exposure = "yes"\n')
    with pytest.raises(SceneError, match="camera.auto_exposure"):
        load_scene(path)
    with pytest.raises(SceneError, match="auto_exposure"):
        CameraConfig(auto_exposure=1)
