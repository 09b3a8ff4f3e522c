"""Seeded random property tests of bi_geometry.quaternions: round trips, orthonormality,
agreement with independent references (Rodrigues' formula, the matrix product, python-fcl's own
(w, x, y, z) handling), and the edge cases of Shepperd's method (half turns, tiny angles)."""
import math

import fcl
import numpy as np
import pytest

from bi_geometry import (matrix_to_quaternion_xyzw, normalize_quaternion_xyzw, quaternion_xyzw_z_onto,
                         quaternion_multiply_xyzw, quaternion_xyzw_to_matrix, rotation_angle,
                         same_rotation, wxyz_to_xyzw, xyzw_to_wxyz)

N = 500


def random_quaternions(rng, n=N):
    """Uniform random unit quaternions (x, y, z, w): normalised 4-D Gaussians."""
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def random_axes(rng, n=N):
    a = rng.normal(size=(n, 3))
    return a / np.linalg.norm(a, axis=1, keepdims=True)


def rodrigues(axis, angle):
    """Reference rotation matrix: R = I + sin a K + (1 - cos a) K^2 (no quaternion involved)."""
    x, y, z = axis
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * K @ K


def axis_angle_xyzw(axis, angle):
    return np.r_[math.sin(angle / 2) * np.asarray(axis), math.cos(angle / 2)]


def test_matrices_are_proper_rotations():
    rng = np.random.default_rng(1)
    for q in random_quaternions(rng):
        R = quaternion_xyzw_to_matrix(q)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
        assert abs(np.linalg.det(R) - 1.0) < 1e-14


def test_quaternion_matrix_quaternion_round_trip_up_to_sign():
    rng = np.random.default_rng(2)
    for q in random_quaternions(rng):
        back = matrix_to_quaternion_xyzw(quaternion_xyzw_to_matrix(q))
        assert abs(np.linalg.norm(back) - 1.0) < 1e-15
        assert back[3] >= 0.0
        np.testing.assert_allclose(back, q if q[3] >= 0 else -q, atol=1e-14)


def test_matrix_quaternion_matrix_round_trip():
    rng = np.random.default_rng(3)
    for axis, angle in zip(random_axes(rng), rng.uniform(-math.pi, math.pi, N)):
        R = rodrigues(axis, angle)
        np.testing.assert_allclose(quaternion_xyzw_to_matrix(matrix_to_quaternion_xyzw(R)), R,
                                   atol=1e-14)


def test_agrees_with_rodrigues_formula():
    rng = np.random.default_rng(4)
    for axis, angle in zip(random_axes(rng), rng.uniform(-2 * math.pi, 2 * math.pi, N)):
        q = axis_angle_xyzw(axis, angle)
        np.testing.assert_allclose(quaternion_xyzw_to_matrix(q), rodrigues(axis, angle), atol=1e-14)
        assert abs(rotation_angle(np.eye(3), rodrigues(axis, angle))
                   - abs(math.remainder(angle, 2 * math.pi))) < 1e-12


def test_product_composes_like_the_matrices():
    rng = np.random.default_rng(5)
    qs = random_quaternions(rng, 2 * N)
    for a, b in zip(qs[:N], qs[N:]):
        ab = quaternion_multiply_xyzw(a, b)
        np.testing.assert_allclose(quaternion_xyzw_to_matrix(ab),
                                   quaternion_xyzw_to_matrix(a) @ quaternion_xyzw_to_matrix(b),
                                   atol=1e-14)
    # rotation b then a, with a and b about z: angles add (order is the Hamilton one)
    a, b = axis_angle_xyzw([0, 0, 1], 0.3), axis_angle_xyzw([0, 0, 1], 0.5)
    np.testing.assert_allclose(quaternion_multiply_xyzw(a, b), axis_angle_xyzw([0, 0, 1], 0.8),
                               atol=1e-15)
    # x then y differs from y then x: y * x takes the x axis to -z
    qx, qy = axis_angle_xyzw([1, 0, 0], math.pi / 2), axis_angle_xyzw([0, 1, 0], math.pi / 2)
    R = quaternion_xyzw_to_matrix(quaternion_multiply_xyzw(qy, qx))
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 0, -1], atol=1e-15)


def test_ros_order_and_active_convention():
    """(x, y, z, w) = (0, 0, sin 45, cos 45) is +90 deg about z: base x goes to base y."""
    R = quaternion_xyzw_to_matrix([0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)])
    np.testing.assert_allclose(R @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(matrix_to_quaternion_xyzw([[0, -1, 0], [1, 0, 0], [0, 0, 1]]),
                               [0, 0, math.sqrt(0.5), math.sqrt(0.5)], atol=1e-15)
    np.testing.assert_allclose(quaternion_xyzw_to_matrix([0, 0, 0, 1]), np.eye(3), atol=0)


def test_wxyz_converters_agree_with_python_fcl():
    """python-fcl takes (w, x, y, z): the same rotation must come out of fcl.Transform."""
    rng = np.random.default_rng(6)
    for q in random_quaternions(rng, 100):
        wxyz = xyzw_to_wxyz(q)
        np.testing.assert_array_equal(wxyz, [q[3], q[0], q[1], q[2]])
        tf = fcl.Transform(wxyz, np.zeros(3))
        np.testing.assert_allclose(tf.getRotation(), quaternion_xyzw_to_matrix(q), atol=1e-12)
        assert same_rotation(wxyz_to_xyzw(tf.getQuatRotation()), q, atol=1e-12)
        np.testing.assert_array_equal(wxyz_to_xyzw(wxyz), q)
    # feeding the ROS order to fcl unconverted is a different rotation (the bug this guards)
    q = axis_angle_xyzw([0, 0, 1], 1.0)
    assert not np.allclose(fcl.Transform(q, np.zeros(3)).getRotation(), quaternion_xyzw_to_matrix(q))


@pytest.mark.parametrize("k", range(0, 16))
def test_near_half_turns(k):
    """Angles pi - 10^-k (k = 15: w at the rounding level) about random axes, and exact pi."""
    rng = np.random.default_rng(100 + k)
    angle = math.pi - (10.0 ** -k if k < 15 else 0.0)
    for axis in random_axes(rng, 50):
        R = rodrigues(axis, angle)
        q = matrix_to_quaternion_xyzw(R)
        assert q[3] >= 0.0 and abs(np.linalg.norm(q) - 1.0) < 1e-15
        np.testing.assert_allclose(quaternion_xyzw_to_matrix(q), R, atol=2e-15 * 8)
        # the axis survives (up to the sign that q and -q share)
        v = q[:3] / np.linalg.norm(q[:3])
        assert min(np.abs(v - axis).max(), np.abs(v + axis).max()) < 1e-14
        assert same_rotation(q, axis_angle_xyzw(axis, angle), atol=1e-14)


def test_exact_half_turns_have_a_deterministic_sign():
    """w == 0: the first non-zero of x, y, z is positive, whichever Shepperd branch ran."""
    cases = {
        (1, 0, 0): np.diag([1.0, -1.0, -1.0]),
        (0, 1, 0): np.diag([-1.0, 1.0, -1.0]),
        (0, 0, 1): np.diag([-1.0, -1.0, 1.0]),
    }
    for axis, R in cases.items():
        np.testing.assert_array_equal(matrix_to_quaternion_xyzw(R), [*axis, 0.0])
    s = math.sqrt(0.5)   # half turn about (1, -1, 0) / sqrt 2: R = 2 a a^T - I, exact entries
    R = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    np.testing.assert_allclose(matrix_to_quaternion_xyzw(R), [s, -s, 0.0, 0.0], atol=1e-15)
    np.testing.assert_array_equal(normalize_quaternion_xyzw([0, -2, 0, 0]), [0, 1, 0, 0])
    np.testing.assert_array_equal(normalize_quaternion_xyzw([0, 0, -3, -0.0]), [0, 0, 1, 0])


def test_every_shepperd_branch_is_accurate():
    """Rotations where tr, R00, R11 and R22 are each the largest diagonal candidate."""
    rng = np.random.default_rng(7)
    seen = set()
    for axis, angle in zip(random_axes(rng, 2000), rng.uniform(0, math.pi, 2000)):
        R = rodrigues(axis, angle)
        d = [np.trace(R), R[0, 0], R[1, 1], R[2, 2]]
        seen.add(int(np.argmax(d)))
        q = matrix_to_quaternion_xyzw(R)
        np.testing.assert_allclose(q, axis_angle_xyzw(axis, angle), atol=1e-14)
    assert seen == {0, 1, 2, 3}


def test_tiny_angles_keep_their_digits():
    """Near the identity x, y, z are ~angle/2: their relative error stays small."""
    rng = np.random.default_rng(8)
    for axis in random_axes(rng, 100):
        for angle in (1e-4, 1e-8, 1e-12):
            q = matrix_to_quaternion_xyzw(rodrigues(axis, angle))
            np.testing.assert_allclose(q[:3], axis * math.sin(angle / 2), rtol=1e-6, atol=0)
            assert abs(rotation_angle(np.eye(3), rodrigues(axis, angle)) - angle) < 1e-6 * angle


def test_non_unit_input_is_normalised():
    rng = np.random.default_rng(9)
    for q, scale in zip(random_quaternions(rng, 100), rng.uniform(1e-6, 1e6, 100)):
        np.testing.assert_allclose(quaternion_xyzw_to_matrix(scale * q), quaternion_xyzw_to_matrix(q),
                                   atol=1e-14)
        np.testing.assert_allclose(normalize_quaternion_xyzw(-scale * q), q if q[3] >= 0 else -q,
                                   atol=1e-15)


def test_nearly_orthonormal_matrix_gives_a_unit_quaternion_close_to_it():
    rng = np.random.default_rng(10)
    for q in random_quaternions(rng, 200):
        R = quaternion_xyzw_to_matrix(q) + rng.normal(scale=1e-6, size=(3, 3))
        back = matrix_to_quaternion_xyzw(R)
        assert abs(np.linalg.norm(back) - 1.0) < 1e-15
        assert np.abs(quaternion_xyzw_to_matrix(back) - R).max() < 1e-5


@pytest.mark.parametrize("bad", [[0, 0, 0, 0], [0, 0, math.nan, 1], [0, math.inf, 0, 1],
                                 [0, 0, 1], [0, 0, 0, 1, 0], "abcd", None])
def test_bad_quaternions_are_clear_errors(bad):
    with pytest.raises(ValueError, match="quaternion"):
        quaternion_xyzw_to_matrix(bad)
    with pytest.raises(ValueError, match="quaternion"):
        normalize_quaternion_xyzw(bad)


def test_bad_matrices_are_clear_errors():
    with pytest.raises(ValueError, match="3x3"):
        matrix_to_quaternion_xyzw(np.eye(4))
    with pytest.raises(ValueError, match="not finite"):
        matrix_to_quaternion_xyzw(np.full((3, 3), math.nan))
    with pytest.raises(ValueError, match=r"\(w, x, y, z\)"):
        wxyz_to_xyzw([1, 0, 0])


@pytest.mark.parametrize("seed", range(5))
def test_z_onto_takes_z_to_the_direction(seed):
    rng = np.random.default_rng(seed)
    for v in list(rng.normal(size=(50, 3))) + [np.array([0, 0, 2.0]), np.array([0, 0, -3.0]),
                                                np.array([1e-9, 0, -1.0])]:
        R = quaternion_xyzw_to_matrix(quaternion_xyzw_z_onto(v))
        np.testing.assert_allclose(R @ [0.0, 0.0, 1.0], v / np.linalg.norm(v), atol=1e-9)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert quaternion_xyzw_z_onto([0.0, 0.0, 0.0]) == (0.0, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="direction"):
        quaternion_xyzw_z_onto([1.0, float("nan"), 0.0])
