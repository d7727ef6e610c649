"""Shared fixtures: templates from real photos (skimage.data) and analytic renders of them."""

import cv2
import numpy as np
import pytest
from skimage import data

from hri.perception.synthetic import facing_pose, intrinsics, render_planes
from hri.perception.template import Template


@pytest.fixture(scope="session")
def K():
    return intrinsics(640, 480, 62.0)


@pytest.fixture(scope="session")
def photos():
    return {
        "astronaut": data.astronaut(),
        "chelsea": data.chelsea(),
        "coffee": data.coffee(),
        "camera": data.camera(),
        "ihc": data.immunohistochemistry(),
        "coins": data.coins(),
    }


@pytest.fixture(scope="session")
def background():
    bg = cv2.resize(cv2.GaussianBlur(data.brick(), (0, 0), 1.0), (640, 480))
    return np.dstack([bg] * 3)


@pytest.fixture(scope="session")
def astronaut(photos):
    return Template("astronaut", photos["astronaut"], 0.3)


@pytest.fixture(scope="session")
def mild_scene(astronaut, K, background):
    """One 0.3 m face at 0.6 m, tilted by a few degrees."""
    return render_planes([(astronaut, facing_pose(0.01, 0.0, 0.6, (8, -10, 5)))], K, background=background, background_depth_m=1.2)


@pytest.fixture(scope="session")
def six_templates(photos):
    return [Template(name, img, 0.18) for name, img in photos.items()]


@pytest.fixture(scope="session")
def six_scene(six_templates, K, background):
    positions = [(-0.21, -0.11), (0.0, -0.11), (0.21, -0.11), (-0.21, 0.1), (0.0, 0.1), (0.21, 0.1)]
    items = [
        (t, facing_pose(x, y, 0.72, (10 * (i % 3) - 10, 15 - 10 * (i % 2), 5 * i)))
        for i, (t, (x, y)) in enumerate(zip(six_templates, positions))
    ]
    return render_planes(items, K, background=background, background_depth_m=1.2)
