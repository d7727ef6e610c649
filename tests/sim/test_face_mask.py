"""The face surface around the eyes (`sim.face_mask`): meets the head without a step, two openings."""

import numpy as np

from sim.face_mask import FaceMaskShape, _cranium_x, face_mask, fissure_margins, surface_x
from sim.builders.person import EYE_RADIUS, EYE_X, EYE_Y, EYE_Z

SHAPE = FaceMaskShape(cranium_centre=(0.0, 0.0, 0.12), cranium_axes=(0.095, 0.08, 0.105),
                      eye=(EYE_X, EYE_Y, EYE_Z), eye_radius=EYE_RADIUS)


def test_the_surface_meets_the_cranium_at_its_border_and_stands_in_front_of_it_inside():
    z0, z1 = SHAPE.z_range
    for y, z in ((SHAPE.y_extent, EYE_Z), (-SHAPE.y_extent, EYE_Z), (0.0, z0), (0.0, z1), (0.0, 0.2)):
        assert surface_x(SHAPE, y, z) == _cranium_x(SHAPE, np.asarray(y), np.asarray(z))
    ys, zs = np.meshgrid(np.linspace(-0.07, 0.07, 41), np.linspace(z0, z1, 41))
    assert np.all(surface_x(SHAPE, ys, zs) >= _cranium_x(SHAPE, ys, zs) - 1e-12)
    # over the eye band the face is raised to about the eyeballs' front
    assert surface_x(SHAPE, 0.0, EYE_Z) > EYE_X + EYE_RADIUS


def test_openings_are_almonds_with_their_corners_where_the_shape_says():
    u = np.array([-SHAPE.inner_corner - 1e-4, -SHAPE.inner_corner, 0.0, SHAPE.outer_corner, SHAPE.outer_corner + 1e-4])
    upper, lower = fissure_margins(SHAPE, u)
    assert np.isnan(upper[[0, -1]]).all() and np.isnan(lower[[0, -1]]).all()
    np.testing.assert_allclose(upper[[1, 3]], lower[[1, 3]])  # the margins meet at the corners
    assert upper[2] == SHAPE.upper_margin and lower[2] == -SHAPE.lower_margin
    assert SHAPE.inner_corner + SHAPE.outer_corner > 0.028  # an adult's opening, about 30 mm


def test_the_mesh_has_no_faces_inside_the_openings_and_faces_out_of_the_head():
    verts, tris = face_mask(SHAPE)
    assert np.isfinite(verts).all() and tris.min() == 0 and tris.max() == len(verts) - 1
    centroids = verts[tris].mean(axis=1)
    for side in (1.0, -1.0):
        u = side * (centroids[:, 1] - side * EYE_Y)
        upper, lower = fissure_margins(SHAPE, u)
        dz = centroids[:, 2] - EYE_Z
        deep_inside = (dz < upper - SHAPE.step) & (dz > lower + SHAPE.step)
        assert not deep_inside.any()
    n = np.cross(verts[tris[:, 1]] - verts[tris[:, 0]], verts[tris[:, 2]] - verts[tris[:, 0]])
    assert (n[:, 0] >= 0).all()
