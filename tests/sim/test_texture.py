"""The texture appears once on the front face, upright and not mirrored."""

from __future__ import annotations

import cv2
import numpy as np
import pytest


def ncc(a: np.ndarray, b: np.ndarray) -> float:
    a = a.astype(float) - a.mean()
    b = b.astype(float) - b.mean()
    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))


def face_in_template_space(frame, name: str, size: tuple[int, int]) -> np.ndarray:
    """The rendered face warped back to a (w, h) grey template with the ground-truth corners."""
    w, h = size
    template_corners = np.array([[-0.5, -0.5], [w - 0.5, -0.5], [w - 0.5, h - 0.5], [-0.5, h - 0.5]], np.float32)
    H = cv2.getPerspectiveTransform(frame.objects[name].corners_px.astype(np.float32), template_corners)
    grey = cv2.cvtColor(frame.rgb, cv2.COLOR_RGB2GRAY)
    return cv2.warpPerspective(grey, H, (w, h), flags=cv2.INTER_LINEAR)


@pytest.mark.parametrize("yaw, pitch", [(0.0, 0.0), (30.0, -20.0)])
def test_warped_face_matches_texture_not_its_mirror(single_world, yaw, pitch):
    world = single_world
    world.place_in_front_of_camera("astronaut", 0.6, yaw_deg=yaw, pitch_deg=pitch)
    frame = world.render(noise=False)
    texture = cv2.cvtColor(cv2.imread(str(frame.objects["astronaut"].texture_path)), cv2.COLOR_BGR2GRAY)
    size = (120, int(round(120 * texture.shape[0] / texture.shape[1])))
    template = cv2.resize(texture, size, interpolation=cv2.INTER_AREA)
    face = face_in_template_space(frame, "astronaut", size)
    inner = (slice(6, -6), slice(6, -6))  # ignore the antialiasing-free border pixels
    blur = lambda img: cv2.GaussianBlur(img, (0, 0), 1.0)[inner]  # noqa: E731
    score = ncc(blur(face), blur(template))
    mirrored = ncc(blur(face), blur(np.fliplr(template)))
    upside_down = ncc(blur(face), blur(np.flipud(template)))
    assert score >= 0.9
    assert mirrored < score - 0.3
    assert upside_down < score - 0.3


def test_texture_is_shown_once(single_world):
    """The face shows the whole texture: its left and right halves differ like the texture's do."""
    world = single_world
    world.place_in_front_of_camera("astronaut", 0.6)
    frame = world.render(noise=False)
    texture = cv2.cvtColor(cv2.imread(str(frame.objects["astronaut"].texture_path)), cv2.COLOR_BGR2GRAY)
    size = (120, int(round(120 * texture.shape[0] / texture.shape[1])))
    face = face_in_template_space(frame, "astronaut", size).astype(float)
    template = cv2.resize(texture, size, interpolation=cv2.INTER_AREA).astype(float)
    # a tiled texture would make the top-left quarter of the face look like the whole texture
    quarter = cv2.resize(face[: size[1] // 2, : size[0] // 2], size)
    assert ncc(quarter, template) < 0.5


def test_read_rgb_decodes_a_file_once_and_again_when_it_changes(tmp_path):
    import os

    from sim.builders.planar_object import read_rgb
    from sim.errors import SceneError

    path = tmp_path / "tex.png"
    first = np.zeros((4, 6, 3), np.uint8)
    first[..., 2] = 200  # BGR: red
    cv2.imwrite(str(path), first)
    rgb = read_rgb(path)
    assert rgb.shape == (4, 6, 3) and (rgb[..., 0] == 200).all() and not rgb.flags.writeable
    assert read_rgb(path) is rgb  # decoded once
    cv2.imwrite(str(path), np.full((5, 6, 3), 7, np.uint8))
    os.utime(path, ns=(os.stat(path).st_atime_ns, os.stat(path).st_mtime_ns + 10**9))
    assert read_rgb(path).shape == (5, 6, 3)  # a new version of the file is read again
    (tmp_path / "bad.png").write_bytes(b"not an image")
    with pytest.raises(SceneError, match="not a readable image"):
        read_rgb(tmp_path / "bad.png")
    with pytest.raises(SceneError, match="not a readable image"):
        read_rgb(tmp_path / "missing.png")
