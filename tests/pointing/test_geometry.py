"""Equations 10-13 and Algorithm 3 against hand-computed cases."""

import math

import numpy as np
import pytest

from hri.errors import InputError
from hri.pointing import (
    forearm_angle_deg,
    minimum_object_distance,
    object_distances,
    object_of_interest,
    pointing_line,
    quad_segments,
    segment_parameters,
)

SQUARE = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])  # centre (5, 5)


@pytest.mark.parametrize(
    "wrist, expected",
    [((0, 10), 0.0), ((10, 0), 90.0), ((10, 10), 45.0), ((-10, 10), 45.0), ((0, -10), 180.0), ((3, -3 * math.sqrt(3)), 150.0)],
)
def test_eq10_forearm_angle_against_image_down(wrist, expected):
    assert forearm_angle_deg((0, 0), wrist) == pytest.approx(expected, abs=1e-9)


def test_eq10_zero_length_forearm_is_nan():
    assert math.isnan(forearm_angle_deg((4, 4), (4, 4)))


def test_eq12_line_is_elbow_plus_t_times_wrist_minus_elbow():
    a, b = pointing_line((1, 2), (4, 6))
    np.testing.assert_allclose(a, [1, 2])
    np.testing.assert_allclose(b, [3, 4])


def test_eq11_segments_close_the_quadrilateral():
    a, b = quad_segments(SQUARE)
    np.testing.assert_allclose(a, SQUARE)
    np.testing.assert_allclose(b, [[10, 0], [0, 10], [-10, 0], [0, -10]])
    np.testing.assert_allclose(a + b, np.roll(SQUARE, -1, axis=0))  # t = 1 is the next vertex


def test_eq13_parameters_and_parallel_edges():
    # vertical line x = 5: (a_p - a_1) x b_p = (5, -5) x (0, 1) = 5; b_1 x b_p = (10, 0) x (0, 1) = 10 -> t = 0.5
    a, b = quad_segments(SQUARE)
    t = segment_parameters((np.array([5.0, -5.0]), np.array([0.0, 1.0])), a, b)
    assert t[0] == pytest.approx(0.5)
    assert t[2] == pytest.approx(0.5)
    assert math.isnan(t[1]) and math.isnan(t[3])  # edges parallel to the line


def test_algorithm3_line_parallel_to_two_edges():
    # x = 8 crosses the bottom and top edges at (8, 0) and (8, 10): delta = |(8, 0) - (5, 5)| = sqrt(34)
    assert minimum_object_distance(((8, 30), (0, -1)), SQUARE) == pytest.approx(math.sqrt(34))
    assert minimum_object_distance(((5, 30), (0, -1)), SQUARE) == pytest.approx(5.0)


def test_algorithm3_line_through_a_corner_only():
    # y = -x touches the square only at (0, 0): t = 0 on edge 1 and t = 1 on edge 4
    assert minimum_object_distance(((-3, 3), (1, -1)), SQUARE) == pytest.approx(math.sqrt(50))


def test_algorithm3_diagonal_through_two_corners():
    assert minimum_object_distance(((-1, -1), (2, 2)), SQUARE) == pytest.approx(math.sqrt(50))


def test_algorithm3_line_along_an_edge_uses_its_point_nearest_the_centre():
    assert minimum_object_distance(((-4, 0), (1, 0)), SQUARE) == pytest.approx(5.0)


def test_algorithm3_slanted_line_hand_computed():
    # line through (0, 2) with slope 1/2 (y = 2 + x/2) crosses edge 4 at (0, 2) and edge 2 at (10, 7)
    # distances to (5, 5): sqrt(25 + 9) = 5.831 and sqrt(25 + 4) = 5.385
    assert minimum_object_distance(((0, 2), (2, 1)), SQUARE) == pytest.approx(math.sqrt(29))


def test_algorithm3_miss_and_forward_only():
    assert minimum_object_distance(((12, 0), (0, 1)), SQUARE) is None
    assert minimum_object_distance(((5, 20), (0, 1)), SQUARE) == pytest.approx(5.0)  # the paper's infinite line
    assert minimum_object_distance(((5, 20), (0, 1)), SQUARE, forward_only=True) is None
    assert minimum_object_distance(((5, 20), (0, -1)), SQUARE, forward_only=True) == pytest.approx(5.0)


def test_object_of_interest_smallest_delta_or_none():
    quads = {"small": SQUARE, "big": SQUARE * 2 + np.array([30.0, -5.0])}  # big: centre (40, 5), half side 10
    line = (np.array([-10.0, 5.0]), np.array([1.0, 0.0]))  # y = 5 through both centres
    d = object_distances(line, quads)
    assert d["small"] == pytest.approx(5.0) and d["big"] == pytest.approx(10.0)
    assert object_of_interest(line, quads) == "small"
    assert object_of_interest((np.array([0.0, 12.0]), np.array([1.0, 0.0])), quads) == "big"
    assert object_of_interest((np.array([0.0, -40.0]), np.array([1.0, 0.0])), quads) is None
    assert object_of_interest(None, quads) is None


def test_object_distances_rejects_bad_quads():
    with pytest.raises(InputError, match="quad 'x'"):
        object_distances(((0, 0), (1, 0)), {"x": np.zeros((3, 2))})
