"""Appearance and lighting: each key changes the pixels it should and no others; presets light as named."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from sim.appearance import (LIGHTING_PRESETS, Glasses, Lighting, PersonAppearance, colour_temperature_rgb)
from sim.errors import SceneError
from sim.human import Person
from sim.scene import BackdropConfig, CameraConfig, PersonConfig, Scene, TableConfig
from sim.scene_file import load_scene
from sim.world import World


def face_scene(look: PersonAppearance | None = None, lighting: Lighting | None = None) -> Scene:
    """The gaze suite's stage: a person 1 m from a C920 in front of a backdrop, at the fixed nominal
    exposure (auto-exposure would re-meter every change and move every pixel; tests/sim/test_exposure.py)."""
    return Scene(camera=CameraConfig(profile="c920", tilt_deg=15.0, auto_exposure=False), table=TableConfig(enabled=False),
                 backdrop=BackdropConfig(enabled=True, distance_m=2.6, bottom_m=0.0, height_m=2.6),
                 people=[PersonConfig("user", distance_m=1.0, appearance=look or PersonAppearance())],
                 lighting=lighting)


def shot(look: PersonAppearance | None = None, lighting: Lighting | None = None):
    """(rgb, geom-part name per pixel) of the person looking into the camera."""
    world = World(face_scene(look, lighting))
    try:
        person = Person(world, "user")
        person.look_at(world.T_world_cam()[:3, 3])
        rgb = world.render(noise=False).rgb
        ids = world.geom_ids()
        names = np.array([""] + [world.model.geom(i).name for i in range(world.model.ngeom)])
        return rgb, names[ids]
    finally:
        world.close()


@pytest.fixture(scope="module")
def default_shot():
    return shot()


def parts(names: np.ndarray, *suffixes: str) -> np.ndarray:
    return np.isin(names, [f"user/{s}" for s in suffixes])


SKIN_PARTS = ("face", "cranium", "nose", "jaw", "neck", "left_ear", "right_ear", "left_upper_lid", "right_upper_lid")


def changed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.any(a != b, axis=-1)


def test_skin_changes_skin_pixels_only(default_shot):
    rgb0, names0 = default_shot
    rgb1, names1 = shot(PersonAppearance(skin_rgba=(0.30, 0.19, 0.13, 1.0)))
    assert np.array_equal(names0, names1)
    skin = parts(names0, *SKIN_PARTS)
    assert changed(rgb0, rgb1)[skin].mean() > 0.95
    shirt = parts(names0, "chest", "shoulders", "left_shoulder", "right_shoulder")
    assert shirt.sum() > 1000 and not changed(rgb0, rgb1)[shirt].any()
    eyes = parts(names0, "left_iris", "right_iris", "left_sclera", "right_sclera", "left_pupil", "right_pupil")
    assert eyes.sum() > 50 and not changed(rgb0, rgb1)[eyes].any()
    assert not changed(rgb0, rgb1)[names0 == ""].any()


@pytest.mark.parametrize("key, value, where", [
    ("iris_rgba", (0.35, 0.50, 0.70, 1.0), ("left_iris", "right_iris", "left_limbus", "right_limbus")),
    ("sclera_rgba", (0.95, 0.88, 0.75, 1.0), ("left_sclera", "right_sclera", "left_canthus", "right_canthus")),
    ("lips_rgba", (0.45, 0.22, 0.20, 1.0), ("upper_lip", "lower_lip")),
    ("brow_rgba", (0.60, 0.45, 0.25, 1.0), ("left_brow", "right_brow")),
    ("hair_rgba", (0.80, 0.70, 0.40, 1.0), ("hair",)),
    ("shirt_rgba", (0.80, 0.10, 0.10, 1.0), ("chest", "abdomen", "shoulders", "left_shoulder", "right_shoulder",
                                             "left_sleeve", "right_sleeve")),
])
def test_each_colour_changes_its_parts_only(default_shot, key, value, where):
    rgb0, names0 = default_shot
    rgb1, names1 = shot(PersonAppearance(**{key: value}))
    assert np.array_equal(names0, names1)
    own = parts(names0, *where)
    diff = changed(rgb0, rgb1)
    assert own.sum() > 20 and diff[own].mean() > 0.9
    assert not diff[~own].any()


def brightness(rgb: np.ndarray, mask: np.ndarray) -> float:
    return float(rgb[mask].astype(float).mean())


@pytest.fixture(scope="module")
def preset_shots():
    return {name: shot(lighting=Lighting.preset(name)) for name in LIGHTING_PRESETS}


def test_lighting_presets_change_brightness_as_named(default_shot, preset_shots):
    _, names = default_shot
    face = parts(names, "face", "cranium", "jaw", "nose")
    background = np.isin(names, ["backdrop/board", "room/back_wall"])
    lum = {n: (brightness(rgb, face), brightness(rgb, background)) for n, (rgb, _) in preset_shots.items()}
    assert lum["dim"][0] < 0.5 * lum["frontal"][0] and lum["dim"][1] < 0.5 * lum["frontal"][1]
    assert lum["backlit"][0] < 0.6 * lum["frontal"][0] and lum["backlit"][1] > lum["frontal"][1] + 20
    # side light: one half of the face far brighter than the other, unlike frontal light
    cols = np.nonzero(face.any(axis=0))[0]
    mid = (cols.min() + cols.max()) // 2
    halves = {}
    for n, (rgb, _) in preset_shots.items():
        left, right = face.copy(), face.copy()
        left[:, mid:], right[:, :mid] = False, False
        halves[n] = brightness(rgb, left) / brightness(rgb, right)
    assert abs(np.log(halves["side"])) > 0.3 > abs(np.log(halves["frontal"]))


def test_lighting_switches_at_run_time_and_back(default_shot):
    rgb0, _ = default_shot
    world = World(face_scene())
    try:
        person = Person(world, "user")
        person.look_at(world.T_world_cam()[:3, 3])
        world.set_lighting(Lighting.preset("dim"))
        dim = world.render(noise=False).rgb
        world.set_lighting(None)
        back = world.render(noise=False).rgb
    finally:
        world.close()
    assert dim.mean() < 0.6 * rgb0.mean()
    assert np.array_equal(back, rgb0)


def test_colour_temperature():
    warm, day, cold = (np.array(colour_temperature_rgb(t)) for t in (2700, 6500, 12000))
    assert warm[0] == 1.0 and warm[2] < 0.5  # tungsten: orange
    assert np.all(np.abs(day - 1.0) < 0.05)  # near D65: near white
    assert cold[2] == 1.0 and cold[0] < 0.85  # overcast sky: blue
    with pytest.raises(SceneError, match="colour_temperature_k"):
        Lighting(colour_temperature_k=1000)


def test_round_trip_and_validation():
    look = PersonAppearance(skin_rgba=(0.3, 0.2, 0.1), hair_style="long", build="heavy",
                            glasses=Glasses(rim_mm=5.0, offset_mm=-8.0))
    assert PersonAppearance.from_dict(look.to_dict()) == look
    assert look.skin_rgba == (0.3, 0.2, 0.1, 1.0)
    assert PersonAppearance().limbus == (0.10, 0.06, 0.03, 1.0)  # the mannequin's ring before appearances
    light = Lighting.from_dict({"preset": "side", "intensity": 0.5})
    assert light == dataclasses.replace(LIGHTING_PRESETS["side"], intensity=0.5)
    assert Lighting.from_dict(light.to_dict()) == light
    with pytest.raises(SceneError, match=r"^p\.skin_rgba: every component must be in 0-1"):
        PersonAppearance.from_dict({"skin_rgba": [1.2, 0.5, 0.5]}, where="p")
    with pytest.raises(SceneError, match=r"^p\.skin_colour: unknown key"):
        PersonAppearance.from_dict({"skin_colour": [1, 0.5, 0.5]}, where="p")
    with pytest.raises(SceneError, match=r"^p\.glasses\.rim_mm: must be within"):
        PersonAppearance.from_dict({"glasses": {"rim_mm": 50}}, where="p")
    with pytest.raises(SceneError, match=r"hair_style: must be one of short, long, none"):
        PersonAppearance(hair_style="mohawk")
    with pytest.raises(SceneError, match=r"^lighting\.preset: must be one of"):
        Lighting.from_dict({"preset": "disco"})


def test_scene_file_person_and_lighting(tmp_path):
    path = tmp_path / "person.toml"
    path.write_text('lighting = { preset = "dim", colour_temperature_k = 3000 }\n'
                    '[camera]\nprofile = "c920"\ntilt_deg = 15\n[table]\nenabled = false\n'
                    '[[person]]\nname = "ann"\ndistance_m = 1.2\nskin_rgba = [0.3, 0.19, 0.13, 1]\n'
                    'iris_rgba = [0.4, 0.5, 0.6]\nhair_style = "none"\nglasses = { rim_mm = 4 }\n')
    scene = load_scene(path)
    assert scene.lighting == dataclasses.replace(LIGHTING_PRESETS["dim"], colour_temperature_k=3000.0)
    (ann,) = scene.people
    assert ann.distance_m == 1.2 and ann.appearance.hair_style == "none" and ann.appearance.glasses.rim_mm == 4.0
    world = World(scene)  # places the scene's people
    try:
        truth = world.people["ann"].truth(world.render(noise=False))
        names = {world.model.geom(i).name for i in np.unique(world.geom_ids()) - 1 if i >= 0}
    finally:
        world.close()
    assert truth.in_view["nose"] and truth.points_cam["nose"][2] == pytest.approx(1.2, abs=0.15)
    assert "ann/face" in names and "ann/hair" not in names and "ann/left_glasses_rim" in names
    path.write_text('[[person]]\nname = "ann"\nskin = [0.3, 0.2, 0.1]\n')
    with pytest.raises(SceneError, match=r"person\.toml: person\[0\]\.skin: unknown key"):
        load_scene(path)
    path.write_text('lighting = "noon"\n')
    with pytest.raises(SceneError, match=r"person\.toml: lighting: must be one of frontal, side, dim, backlit"):
        load_scene(path)


def test_hair_styles(default_shot):
    rgb0, names0 = default_shot
    _, bald = shot(PersonAppearance(hair_style="none"))
    _, long = shot(PersonAppearance(hair_style="long"))
    hair0 = parts(names0, "hair")
    assert hair0.sum() > 2000 and not parts(bald, "hair", "hair_long").any()
    scalp_or_behind = parts(bald, *SKIN_PARTS) | ~np.char.startswith(bald, "user/")
    assert scalp_or_behind[hair0].all() and parts(bald, "cranium")[hair0].mean() > 0.25
    assert parts(long, "hair", "hair_long").sum() > 1.3 * hair0.sum()
    eyes = parts(names0, "left_iris", "right_iris")
    assert np.array_equal(parts(long, "left_iris", "right_iris"), eyes)


def test_glasses_rims_occlude_part_of_the_eye(default_shot):
    rgb0, names0 = default_shot
    rgb1, names1 = shot(PersonAppearance(glasses=Glasses(rim_mm=4.0, lens_height_mm=24.0, offset_mm=-8.0)))
    eye = parts(names0, "left_iris", "right_iris", "left_sclera", "right_sclera", "left_limbus", "right_limbus",
                "left_pupil", "right_pupil", "left_canthus", "right_canthus")
    rims = parts(names1, "left_glasses_rim", "right_glasses_rim")
    assert rims.sum() > 1000
    hidden = (eye & rims).sum() / eye.sum()
    assert 0.05 < hidden < 0.7  # the top rim crosses the eye, the rest shows through the opening
    assert np.all(np.abs(rims.mean(axis=0).nonzero()[0].mean() - np.nonzero(eye.any(axis=0))[0].mean()) < 20)
    _, plain = shot(PersonAppearance(glasses=Glasses()))  # default frames sit round the eye opening
    assert (eye & parts(plain, "left_glasses_rim", "right_glasses_rim")).sum() < 0.05 * eye.sum()


def test_build_and_height():
    slim, heavy = (World(face_scene(PersonAppearance(build=b))) for b in ("slim", "heavy"))
    try:
        counts = []
        for world in (slim, heavy):
            Person(world, "user")
            names = np.array([""] + [world.model.geom(i).name for i in range(world.model.ngeom)])[world.geom_ids()]
            counts.append((parts(names, "chest", "abdomen").sum(), parts(names, "left_iris", "right_iris").sum()))
    finally:
        slim.close()
        heavy.close()
    (chest_slim, iris_slim), (chest_heavy, iris_heavy) = counts
    assert chest_heavy > 1.2 * chest_slim and iris_heavy == iris_slim
    eyes = {}
    for h in (1.6, 1.9):
        world = World(face_scene(PersonAppearance(height_m=h)))
        try:
            eyes[h] = Person(world, "user").points_world()["left_eye"][2]
        finally:
            world.close()
    assert eyes[1.9] / eyes[1.6] == pytest.approx(1.9 / 1.6, rel=0.01)


def test_set_appearance_recolours_without_rebuilding(default_shot):
    rgb0, _ = default_shot
    dark = PersonAppearance(skin_rgba=(0.30, 0.19, 0.13, 1.0), iris_rgba=(0.35, 0.50, 0.70, 1.0))
    rgb_built, _ = shot(dark)
    world = World(face_scene())
    try:
        person = Person(world, "user")
        person.look_at(world.T_world_cam()[:3, 3])
        assert person.appearance == PersonAppearance()
        person.set_appearance(dark)
        recoloured = world.render(noise=False).rgb
        assert person.appearance == dark
        person.set_appearance(PersonAppearance())
        back = world.render(noise=False).rgb
        assert dark.shape_key() == PersonAppearance().shape_key() != PersonAppearance(build="slim").shape_key()
        with pytest.raises(SceneError, match="hair_style, glasses change the shape"):
            person.set_appearance(PersonAppearance(hair_style="long", glasses=Glasses()))
    finally:
        world.close()
    assert np.array_equal(recoloured, rgb_built) and np.array_equal(back, rgb0)
