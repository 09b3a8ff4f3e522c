"""Seeded random property tests of bi_geometry.rigid: inverses, composition against the
quaternion product, the homogeneous-coordinate reference, and tf's p' = R p + t convention."""
import math

import numpy as np
import pytest

from bi_geometry import (apply_transform, invert_transform, make_transform,
                         quaternion_multiply_xyzw, quaternion_xyzw_to_matrix, transform_points)

N = 200


def random_pose(rng):
    q = rng.normal(size=4)
    return rng.normal(scale=2.0, size=3), q / np.linalg.norm(q)


def test_inverse_undoes_the_transform():
    rng = np.random.default_rng(20)
    for _ in range(N):
        T = make_transform(*random_pose(rng))
        np.testing.assert_allclose(T @ invert_transform(T), np.eye(4), atol=1e-13)
        np.testing.assert_allclose(invert_transform(T), np.linalg.inv(T), atol=1e-12)
        np.testing.assert_array_equal(T[3], [0, 0, 0, 1])


def test_composition_matches_the_quaternion_product():
    """T(t1, q1) T(t2, q2) = T(t1 + R1 t2, q1 q2): the reference composition of two frames."""
    rng = np.random.default_rng(21)
    for _ in range(N):
        (t1, q1), (t2, q2) = random_pose(rng), random_pose(rng)
        expected = make_transform(t1 + quaternion_xyzw_to_matrix(q1) @ t2,
                                  quaternion_multiply_xyzw(q1, q2))
        np.testing.assert_allclose(make_transform(t1, q1) @ make_transform(t2, q2), expected,
                                   atol=1e-13)


def test_apply_matches_homogeneous_coordinates_for_any_batch_shape():
    rng = np.random.default_rng(22)
    T = make_transform(*random_pose(rng))
    pts = rng.normal(size=(4, 5, 3))
    homog = np.concatenate([pts, np.ones((4, 5, 1))], axis=-1) @ T.T
    np.testing.assert_allclose(apply_transform(T, pts), homog[..., :3], atol=1e-13)
    one = apply_transform(T, pts[0, 0])
    assert one.shape == (3,)
    np.testing.assert_allclose(one, homog[0, 0, :3], atol=1e-13)


def test_transform_points_is_tfs_convention():
    """Child-frame points into the parent: the child origin lands on t, the child x axis on
    R's first column (here: +90 deg about z, so child x = parent y)."""
    q = [0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)]
    out = transform_points(q, (1.0, 2.0, 3.0), [[0, 0, 0], [1, 0, 0]])
    np.testing.assert_allclose(out, [[1, 2, 3], [1, 3, 3]], atol=1e-15)
    rng = np.random.default_rng(23)
    for _ in range(50):
        t, q = random_pose(rng)
        pts = rng.normal(size=(7, 3))
        np.testing.assert_allclose(transform_points(q, t, pts),
                                   apply_transform(make_transform(t, q), pts), atol=1e-13)
    assert transform_points([0, 0, 0, 1], [0, 0, 0], [1, 2, 3]).shape == (1, 3)


def test_bad_shapes_are_clear_errors():
    with pytest.raises(ValueError, match="translation"):
        make_transform([1, 2], [0, 0, 0, 1])
    with pytest.raises(ValueError, match="quaternion"):
        make_transform([1, 2, 3], [0, 0, 0, 0])
    with pytest.raises(ValueError, match="4x4"):
        invert_transform(np.eye(3))
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        apply_transform(np.eye(4), np.zeros((5, 2)))
