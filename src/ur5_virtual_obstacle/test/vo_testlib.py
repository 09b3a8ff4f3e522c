"""Shared checks for the ur5_virtual_obstacle tests (independent of the library's own math)."""
import math

import numpy as np


def distance_to_ellipsoid(points, center, rotation, semi_axes, iters=80):
    """Euclidean distance of base-frame points to a solid ellipsoid (0 inside), by bisection on
    the Lagrange multiplier of the closest-point problem."""
    e = np.asarray(semi_axes, float)
    y = (np.asarray(points, float) - center) @ np.asarray(rotation, float)
    out = np.zeros(len(y))
    outside = np.linalg.norm(y / e, axis=1) > 1.0
    yo = y[outside]
    lo = np.zeros(len(yo))
    hi = e.max() * np.linalg.norm(yo, axis=1) + 1e-12
    for _ in range(iters):
        t = (lo + hi) / 2
        f = (((e * yo) / (t[:, None] + e * e)) ** 2).sum(axis=1)
        lo, hi = np.where(f > 1, t, lo), np.where(f > 1, hi, t)
    x = e * e * yo / (((lo + hi) / 2)[:, None] + e * e)
    out[outside] = np.linalg.norm(yo - x, axis=1)
    return out


def sample_in_ellipsoid(rng, n, center, rotation, semi_axes, shell_fraction=0.5):
    """n points in the solid ellipsoid; shell_fraction of them on its surface (the hard part)."""
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    r = rng.random(n) ** (1 / 3)
    r[: int(n * shell_fraction)] = 1.0
    local = d * r[:, None] * np.asarray(semi_axes)
    return center + local @ np.asarray(rotation).T


def sample_on_spheres(rng, centers, radii, per_sphere):
    d = rng.normal(size=(len(radii), per_sphere, 3))
    d /= np.linalg.norm(d, axis=2)[..., None]
    return (np.asarray(centers)[:, None, :] + d * np.asarray(radii)[:, None, None]).reshape(-1, 3)


def assert_marker_valid(m):
    """The checks rviz's marker_utils applies (floats, quaternion, scale, colour) plus frame id."""
    vals = [m.pose.position.x, m.pose.position.y, m.pose.position.z, m.pose.orientation.x,
            m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w, m.scale.x,
            m.scale.y, m.scale.z, m.color.r, m.color.g, m.color.b, m.color.a]
    assert all(math.isfinite(v) for v in vals), f"non-finite value in marker {m.ns}/{m.id}"
    assert m.header.frame_id, f"marker {m.ns}/{m.id} has no frame_id"
    if m.action == m.DELETEALL:
        return
    q = [m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w]
    assert abs(np.linalg.norm(q) - 1.0) < 1e-6, f"unnormalised quaternion in {m.ns}/{m.id}: {q}"
    if m.type != m.TEXT_VIEW_FACING:
        assert min(m.scale.x, m.scale.y, m.scale.z) > 0, f"zero scale in {m.ns}/{m.id}"
    else:
        assert m.scale.z > 0 and m.text
    assert 0 < m.color.a <= 1 and all(0 <= c <= 1 for c in (m.color.r, m.color.g, m.color.b))


def assert_clean_replacement(array):
    """First marker a DELETEALL with empty ns and a frame; (ns, id) unique after it."""
    assert array.markers, "empty MarkerArray"
    first = array.markers[0]
    assert first.action == first.DELETEALL and first.ns == "" and first.header.frame_id
    keys = [(m.ns, m.id) for m in array.markers[1:]]
    assert len(keys) == len(set(keys)), f"duplicate marker ids: {keys}"
    assert all(m.action == m.ADD for m in array.markers[1:])
    for m in array.markers:
        assert_marker_valid(m)
