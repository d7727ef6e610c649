"""Scene files: bundled scenes load and look right; each bad file stops with a clear message."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from scenes import BUNDLED, SCENES_DIR, bundled_scene
from sim.errors import SceneError
from sim.scene import CameraRelativePose, TablePose
from sim.scene_file import load_scene
from sim.world import World

GOOD_OBJECT = """
[[object]]
name = "box"
texture = "{texture}"
width_m = 0.2
height_m = 0.15
pose = { kind = "in_front_of_camera", distance_m = 1.0 }
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad_scene.toml"
    path.write_text(text.replace("{texture}", str(SCENES_DIR / "textures" / "coffee.png")))
    return path


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_scenes_load(name):
    scene = load_scene(bundled_scene(name))
    assert scene.objects and all(o.texture.is_file() for o in scene.objects)


def test_at_least_six_distinct_photographs():
    textures = {o.texture for name in BUNDLED for o in load_scene(bundled_scene(name)).objects}
    assert len(textures) >= 6


def test_single_object_is_one_metre_in_front():
    scene = load_scene(bundled_scene("single_object"))
    assert len(scene.objects) == 1 and scene.objects[0].pose == CameraRelativePose(1.0)


def test_six_objects_all_visible_and_apart():
    scene = load_scene(bundled_scene("six_objects"))
    assert len(scene.objects) == 6 and all(isinstance(o.pose, TablePose) for o in scene.objects)
    world = World(scene)
    frame = world.render(noise=False)
    world.close()
    boxes = []
    for name, truth in frame.objects.items():
        assert truth.visible_fraction > 0.98, name
        (x0, y0), (x1, y1) = truth.corners_px.min(axis=0), truth.corners_px.max(axis=0)
        assert 0 <= x0 and x1 < 640 and 0 <= y0 and y1 < 480
        boxes.append((x0, y0, x1, y1))
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert a[2] < b[0] or b[2] < a[0] or a[3] < b[1] or b[3] < a[1], "faces overlap in the image"


def test_height_defaults_to_the_texture_aspect(tmp_path):
    text = GOOD_OBJECT.replace("height_m = 0.15\n", "")
    scene = load_scene(write(tmp_path, text))
    assert scene.objects[0].height_m == pytest.approx(0.2 * 341 / 512)


@pytest.mark.parametrize("text, key, problem", [
    ("[camera\nprofile = 'ideal'\n", "", "malformed TOML"),
    ("[camera]\nprofil = 'ideal'\n", "camera.profil", "unknown key"),
    ("colour = 'red'\n", "colour", "unknown key"),
    (GOOD_OBJECT.replace("width_m", "widht_m"), "object[0].widht_m", "unknown key"),
    (GOOD_OBJECT.replace("{texture}", "no_such_texture.png"), "object[0].texture", "texture file not found"),
    (GOOD_OBJECT.replace("width_m = 0.2", "width_m = 0"), "object[0].width_m", "must be > 0"),
    (GOOD_OBJECT.replace("height_m = 0.15", "height_m = -0.1"), "object[0].height_m", "must be > 0"),
    ("[camera]\nprofile = 'kinect_v9'\n", "camera.profile", "unknown camera profile 'kinect_v9'"),
    (GOOD_OBJECT.replace("in_front_of_camera", "floating"), "object[0].pose.kind", "must be"),
    (GOOD_OBJECT.replace("distance_m = 1.0", "distance_m = 'far'"), "object[0].pose.distance_m", "must be a number"),
    (GOOD_OBJECT.replace("{texture}", __file__), "object[0].texture", "not a readable image"),
    (GOOD_OBJECT.replace("pose = {", "pose = { yaw_deg = 3, lateral_m = 1,"), "lateral_m", "unknown key"),
])
def test_bad_scene_names_file_key_and_problem(tmp_path, text, key, problem):
    path = write(tmp_path, text)
    with pytest.raises(SceneError) as err:
        load_scene(path)
    message = str(err.value)
    assert message.startswith(str(path))
    assert key in message and problem in message
    assert "\n" not in message


def test_cli_prints_one_line_and_exits_2(tmp_path):
    path = write(tmp_path, GOOD_OBJECT.replace("width_m = 0.2", "width_m = 0"))
    result = subprocess.run([sys.executable, "-m", "evaluation.cli", "render", str(path), "--out", str(tmp_path / "out")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "object[0].width_m" in lines[0] and "Traceback" not in result.stderr


def test_user_scene_with_own_jpeg_texture(tmp_path):
    rng = np.random.default_rng(0)
    import cv2

    cv2.imwrite(str(tmp_path / "mine.jpg"), rng.integers(0, 255, (120, 200, 3), dtype=np.uint8))
    (tmp_path / "mine.toml").write_text(
        '[camera]\nprofile = "ideal"\n[table]\nenabled = false\n'
        '[[object]]\nname = "mine"\ntexture = "mine.jpg"\nwidth_m = 0.25\n'
        'attributes = { color = "noisy" }\npose = { kind = "in_front_of_camera", distance_m = 0.9, yaw_deg = 20 }\n')
    scene = load_scene(tmp_path / "mine.toml")
    world = World(scene)
    frame = world.render()
    world.close()
    assert frame.objects["mine"].visible_fraction > 0.99
    assert frame.objects["mine"].attributes == {"color": "noisy"}


def test_hard_textures_scene_faces_are_what_they_claim():
    """Nine faces, all in view; the dark one dark, the low-texture one nearly flat, brick and fabric
    repetitive (a strong second autocorrelation peak), beside rich photographs."""
    import cv2

    scene = load_scene(bundled_scene("hard_textures"))
    kinds = {o.name: o.attributes["texture"] for o in scene.objects}
    assert len(kinds) == 9 and set(kinds.values()) == {"low", "rich", "repetitive", "text", "dark", "glossy"}
    world = World(scene)
    frame = world.render(noise=False)
    world.close()
    assert all(t.visible_fraction > 0.98 for t in frame.objects.values())

    def grey(name):
        return cv2.cvtColor(cv2.imread(str(scene.object(name).texture)), cv2.COLOR_BGR2GRAY).astype(float)

    assert grey("dark").mean() < 30 < 80 < min(grey(n).mean() for n, k in kinds.items() if k == "rich")
    edges = {n: np.hypot(*np.gradient(cv2.GaussianBlur(grey(n), (5, 5), 1.5))).mean() for n in kinds}
    assert edges["low_texture"] < 0.25 * min(edges[n] for n, k in kinds.items() if k == "rich")
    def repeat(name):  # strongest autocorrelation of the high-passed face 12 px or more from zero shift
        g = grey(name)
        g -= cv2.GaussianBlur(g, (0, 0), 6)
        ac = np.fft.ifft2(np.abs(np.fft.fft2(g)) ** 2).real
        ac /= ac[0, 0]
        (h, w), (yy, xx) = ac.shape, np.mgrid[0:ac.shape[0], 0:ac.shape[1]]
        ac[np.hypot(np.minimum(yy, h - yy), np.minimum(xx, w - xx)) < 12] = 0
        return ac.max()

    rich = max(repeat(n) for n, k in kinds.items() if k == "rich")
    assert min(repeat("brick"), repeat("fabric")) > 0.4 > 2 * rich
