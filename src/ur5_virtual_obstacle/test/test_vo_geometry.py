"""Ellipsoid formulas, orientation, degenerate cases, and the covering / excess of the spheres."""
import numpy as np
import pytest
from vo_testlib import distance_to_ellipsoid, sample_in_ellipsoid, sample_on_spheres

from bi_geometry import matrix_to_quaternion_xyzw as rotation_to_quaternion_xyzw
from bi_geometry import quaternion_xyzw_to_matrix as quaternion_xyzw_to_rotation
from ur5_virtual_obstacle.ellipsoid import Ellipsoid, ellipsoid_from_reach, semi_axes_for
from ur5_virtual_obstacle.spheres import MAX_SPHERES_DEFAULT, decompose, union_volume_mc


def random_pairs(seed, n):
    rng = np.random.default_rng(seed)
    # Wrists and targets over a 1.2 m table workspace; distances from ~0 to ~1.5 m.
    w = rng.uniform([-0.2, -0.6, 0.0], [1.0, 0.6, 0.6], size=(n, 3))
    t = rng.uniform([-0.2, -0.6, 0.0], [1.0, 0.6, 0.6], size=(n, 3))
    return w, t


def test_paper_formulas():
    w, t = np.array([0.8, 0.3, 0.35]), np.array([0.5, -0.2, 0.05])
    e = ellipsoid_from_reach(w, t)
    d = np.linalg.norm(w - t)
    np.testing.assert_allclose(e.center, (w + t) / 2)
    np.testing.assert_allclose(e.semi_axes, [d / 2, d / 4, d / 12])
    np.testing.assert_allclose(e.rotation[:, 0], (t - w) / d)
    e2 = ellipsoid_from_reach(w, t, r_b=0.8, r_c=0.25)
    np.testing.assert_allclose(e2.semi_axes, [d / 2, 0.8 * d / 2, 0.25 * 0.8 * d / 2])


def test_orientation_short_axes_horizontal_and_vertical_plane():
    w, t = random_pairs(1, 200)
    for wi, ti in zip(w, t):
        r = ellipsoid_from_reach(wi, ti).rotation
        np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
        assert np.linalg.det(r) == pytest.approx(1.0)
        assert abs(r[2, 1]) < 1e-12                    # b axis horizontal
        assert r[2, 2] >= -1e-12                       # c axis points up (or horizontal)
        # c lies in the vertical plane through w->T: orthogonal to the horizontal normal.
        assert abs(np.dot(r[:, 2], np.cross([0, 0, 1], r[:, 0]))) < 1e-9


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_vertical_reach(sign):
    w = np.array([0.5, 0.1, 0.3])
    e = ellipsoid_from_reach(w, w + [0, 0, sign * 0.5])
    r = e.rotation
    assert np.all(np.isfinite(r))
    np.testing.assert_allclose(r[:, 0], [0, 0, sign], atol=1e-12)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(e.semi_axes, [0.25, 0.125, 0.125 / 3])
    # nearly vertical stays well-defined too
    r2 = ellipsoid_from_reach(w, w + [1e-9, 0, 0.5]).rotation
    np.testing.assert_allclose(r2.T @ r2, np.eye(3), atol=1e-9)


def test_coincident_and_close_reach_keep_minimum_size_and_ratios():
    w = np.array([0.4, 0.0, 0.2])
    e = ellipsoid_from_reach(w, w)
    np.testing.assert_allclose(e.center, w)
    np.testing.assert_allclose(e.semi_axes, [0.12, 0.06, 0.02])
    np.testing.assert_allclose(e.rotation, np.eye(3), atol=1e-12)    # base x by default
    hinted = ellipsoid_from_reach(w, w, direction_hint=[0, 1, 0])
    np.testing.assert_allclose(hinted.rotation[:, 0], [0, 1, 0], atol=1e-12)
    close = ellipsoid_from_reach(w, w + [0.1, 0, 0])
    np.testing.assert_allclose(close.semi_axes, [0.12, 0.06, 0.02])
    np.testing.assert_allclose(semi_axes_for(0.3), [0.15, 0.075, 0.025])
    np.testing.assert_allclose(semi_axes_for(0.2, min_semi_major=0.05), [0.1, 0.05, 0.1 / 6])


@pytest.mark.parametrize("bad", [[np.nan, 0, 0], [0, np.inf, 0], [0, 0]])
def test_bad_points_raise_naming_the_argument(bad):
    with pytest.raises(ValueError, match="wrist"):
        ellipsoid_from_reach(bad, [1, 0, 0])


@pytest.mark.parametrize("kw", [{"r_b": 0.0}, {"r_c": 1.5}, {"r_b": np.nan},
                                {"min_semi_major": 0.0}])
def test_bad_ratios_raise(kw):
    with pytest.raises(ValueError):
        ellipsoid_from_reach([0, 0, 0], [1, 0, 0], **kw)


def test_quaternion_round_trip_ros_order():
    rng = np.random.default_rng(3)
    for _ in range(100):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        r = quaternion_xyzw_to_rotation(q)
        q2 = rotation_to_quaternion_xyzw(r)
        np.testing.assert_allclose(quaternion_xyzw_to_rotation(q2), r, atol=1e-12)
    # 90 degrees about z in (x, y, z, w) order
    np.testing.assert_allclose(rotation_to_quaternion_xyzw([[0, -1, 0], [1, 0, 0], [0, 0, 1]]),
                               [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-12)


def test_spheres_cover_the_ellipsoid_on_random_reaches():
    w, t = random_pairs(7, 150)
    rng = np.random.default_rng(11)
    for wi, ti in zip(w, t):
        e = ellipsoid_from_reach(wi, ti)
        s = decompose(e)
        assert len(s) <= MAX_SPHERES_DEFAULT
        pts = sample_in_ellipsoid(rng, 1500, e.center, e.rotation, e.semi_axes)
        assert e.contains(pts, tol=1e-9).all()
        missed = ~s.contains(pts)
        assert not missed.any(), f"{missed.sum()} ellipsoid points outside the spheres, w={wi} T={ti}"


def test_sphere_excess_within_the_semi_minor_axis_on_random_reaches():
    w, t = random_pairs(8, 150)
    rng = np.random.default_rng(12)
    worst = 0.0
    for wi, ti in zip(w, t):
        e = ellipsoid_from_reach(wi, ti)
        s = decompose(e)
        pts = sample_on_spheres(rng, s.centers, s.radii, 200)
        d = distance_to_ellipsoid(pts, e.center, e.rotation, e.semi_axes)
        c = e.semi_axes.min()
        assert d.max() <= c * (1 + 1e-9), f"sphere point {d.max():.4f} m from ellipsoid > c={c:.4f}"
        assert d.max() <= s.excess_bound * (1 + 1e-9)     # the certificate is an upper bound
        worst = max(worst, d.max() / c)
    assert worst > 0.3            # the test samples really reach outside the ellipsoid


@pytest.mark.parametrize("r_b,r_c,budget", [(1.0, 1.0, 4), (0.8, 0.5, 30), (0.3, 0.3, 60)])
def test_other_ratios_and_budgets_cover_and_bound(r_b, r_c, budget):
    rng = np.random.default_rng(5)
    e = ellipsoid_from_reach([0.1, 0.2, 0.3], [0.7, -0.1, 0.1], r_b=r_b, r_c=r_c)
    s = decompose(e, budget)
    assert 1 <= len(s) <= budget
    pts = sample_in_ellipsoid(rng, 20000, e.center, e.rotation, e.semi_axes)
    assert s.contains(pts).all()
    d = distance_to_ellipsoid(sample_on_spheres(rng, s.centers, s.radii, 400),
                              e.center, e.rotation, e.semi_axes)
    assert d.max() <= e.semi_axes.min() * (1 + 1e-9)


def test_sphere_decomposition_of_an_unsorted_axis_ellipsoid():
    rng = np.random.default_rng(9)
    rot = quaternion_xyzw_to_rotation([0.2, -0.4, 0.1, 0.9])
    e = Ellipsoid(center=np.array([0.3, 0.0, 0.2]), semi_axes=np.array([0.05, 0.3, 0.15]),
                  rotation=rot)
    s = decompose(e)
    pts = sample_in_ellipsoid(rng, 20000, e.center, e.rotation, e.semi_axes)
    assert s.contains(pts).all()
    d = distance_to_ellipsoid(sample_on_spheres(rng, s.centers, s.radii, 400), e.center,
                              e.rotation, e.semi_axes)
    assert d.max() <= 0.05 * (1 + 1e-9)


def test_too_small_budget_is_a_clear_error():
    e = ellipsoid_from_reach([0, 0, 0], [0.6, 0, 0])
    with pytest.raises(ValueError, match="max_spheres=3 is too few.*at least"):
        decompose(e, 3)


def test_union_volume_is_bounded_and_seeded():
    e = ellipsoid_from_reach([0, 0, 0], [0.6, 0, 0])
    s = decompose(e)
    v1, err = union_volume_mc(s, 100_000, seed=4)
    v2, _ = union_volume_mc(s, 100_000, seed=4)
    assert v1 == v2
    assert e.volume < v1 < 3.0 * e.volume       # covers it, and not wildly more
    assert err < 0.02 * v1
