"""Rotation matrix <-> unit quaternion: the workspace's one place where quaternion order matters.

Conventions (every function here follows them):
- Order: ROS's (x, y, z, w) (geometry_msgs/Quaternion, tf2, pybullet) unless the name says
  ``wxyz``. python-fcl (``fcl.Transform(q, t)``) and pytransform3d take (w, x, y, z): cross that
  boundary only through ``xyzw_to_wxyz`` / ``wxyz_to_xyzw``.
- Hamilton quaternions, active rotations: ``quaternion_xyzw_to_matrix(q) @ p`` rotates the
  vector p, as tf2 and Eigen do; ``quaternion_multiply_xyzw(a, b)`` is the rotation b followed
  by a (its matrix is R(a) @ R(b)).
- Sign: q and -q are the same rotation. ``matrix_to_quaternion_xyzw`` returns the one with
  w > 0; for an exact half turn (w == 0) the first non-zero of x, y, z is made positive. Near a
  half turn w is at the rounding level, so either sign may come out: compare quaternions with
  ``same_rotation`` (or through their matrices), never component by component.
- Inputs are normalised here; a quaternion of zero or non-finite norm, a wrong length or a
  non-finite matrix is a ValueError that says what it got.
"""
import math

import numpy as np

_MIN_NORM2 = 1e-24   # |q|^2 below this: no direction left to normalise


def _quaternion4(q, what="quaternion (x, y, z, w)"):
    """Four python floats of q, or a ValueError naming what was expected."""
    try:
        values = [float(v) for v in np.asarray(q, dtype=float).reshape(-1)]
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be 4 numbers, got {q!r}") from None
    if len(values) != 4:
        raise ValueError(f"{what} must be 4 numbers, got {len(values)}: {values}")
    return values


def _canonical(x, y, z, w):
    """Normalised (x, y, z, w) with the sign convention of the module docstring."""
    n2 = x * x + y * y + z * z + w * w
    if not (math.isfinite(n2) and n2 > _MIN_NORM2):
        raise ValueError(f"quaternion (x, y, z, w) has zero or non-finite norm: {[x, y, z, w]}")
    n = math.sqrt(n2)
    if w < 0.0 or (w == 0.0 and next((c for c in (x, y, z) if c != 0.0), 0.0) < 0.0):
        n = -n
    return np.array([x / n, y / n, z / n, w / n])


def normalize_quaternion_xyzw(q):
    """Unit (x, y, z, w) quaternion of q, canonical sign (w >= 0); ValueError for zero / NaN."""
    return _canonical(*_quaternion4(q))


def quaternion_xyzw_to_matrix(q):
    """3x3 rotation matrix of a quaternion (x, y, z, w); q need not be unit length.

    Uses s = 2 / |q|^2 in place of normalising first (Shoemake), so a non-unit q gives exactly
    the rotation of q / |q|."""
    x, y, z, w = _quaternion4(q)
    n2 = x * x + y * y + z * z + w * w
    if not (math.isfinite(n2) and n2 > _MIN_NORM2):
        raise ValueError(f"quaternion (x, y, z, w) has zero or non-finite norm: {[x, y, z, w]}")
    s = 2.0 / n2
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    return np.array([
        [1.0 - (yy + zz), xy - wz, xz + wy],
        [xy + wz, 1.0 - (xx + zz), yz - wx],
        [xz - wy, yz + wx, 1.0 - (xx + yy)],
    ])


def matrix_to_quaternion_xyzw(R):
    """Unit quaternion (x, y, z, w), w >= 0, of a 3x3 rotation matrix (Shepperd's method).

    Shepperd: of 4w^2 = 1 + tr and 4x^2 = 1 + 2 R00 - tr (and y, z alike) the largest is taken
    under the square root and the other three components come from the off-diagonal sums and
    differences divided by it, so nothing is ever divided by a small number, half turns
    included. The four candidates add up to 4, so the largest is >= 1 even for a matrix that is
    not quite orthonormal; the result is normalised either way (for such a matrix it is close
    to, not exactly, the nearest rotation)."""
    m = np.asarray(R, dtype=float)
    if m.shape != (3, 3):
        raise ValueError(f"rotation matrix must be 3x3, got shape {m.shape}")
    if not np.all(np.isfinite(m)):
        raise ValueError(f"rotation matrix is not finite: {m.tolist()}")
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = m.tolist()
    tr = m00 + m11 + m22
    if tr >= m00 and tr >= m11 and tr >= m22:
        s = 2.0 * math.sqrt(1.0 + tr)            # 4 w
        q = ((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s)
    elif m00 >= m11 and m00 >= m22:
        s = 2.0 * math.sqrt(1.0 + 2.0 * m00 - tr)  # 4 x
        q = (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    elif m11 >= m22:
        s = 2.0 * math.sqrt(1.0 + 2.0 * m11 - tr)  # 4 y
        q = ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + 2.0 * m22 - tr)  # 4 z
        q = ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)
    return _canonical(*q)


def quaternion_multiply_xyzw(a, b):
    """Hamilton product a * b of two (x, y, z, w) quaternions: rotation b, then a."""
    ax, ay, az, aw = _quaternion4(a)
    bx, by, bz, bw = _quaternion4(b)
    return np.array([
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ])


def same_rotation(qa, qb, atol=1e-9):
    """True when two (x, y, z, w) quaternions are the same rotation (q and -q are)."""
    a = normalize_quaternion_xyzw(qa)
    b = normalize_quaternion_xyzw(qb)
    return bool(min(np.abs(a - b).max(), np.abs(a + b).max()) <= atol)


def rotation_angle(Ra, Rb):
    """Angle in [0, pi] (rad) of the rotation taking Ra to Rb.

    atan2(|sin|, cos) from the relative matrix, not acos of the trace: acos loses half the
    digits near 0 (an angle of 1e-8 rad reads as 0) and near pi."""
    M = np.asarray(Ra, dtype=float).T @ np.asarray(Rb, dtype=float)
    sin2 = math.hypot(M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1])   # 2 sin
    return math.atan2(sin2, float(np.trace(M)) - 1.0)                              # 2 cos


# --- the (w, x, y, z) boundary: python-fcl, pytransform3d ------------------------------------

def xyzw_to_wxyz(q):
    """ROS (x, y, z, w) -> (w, x, y, z) for python-fcl / pytransform3d (reordered, not scaled)."""
    x, y, z, w = _quaternion4(q, "quaternion (x, y, z, w)")
    return np.array([w, x, y, z])


def wxyz_to_xyzw(q):
    """(w, x, y, z) of python-fcl / pytransform3d -> ROS (x, y, z, w) (reordered, not scaled)."""
    w, x, y, z = _quaternion4(q, "quaternion (w, x, y, z)")
    return np.array([x, y, z, w])


def quaternion_xyzw_z_onto(v):
    """The shortest rotation taking the +z axis onto the direction of v, as (x, y, z, w) (a
    pybullet capsule or a cylinder marker lies along its z). v = 0 gives the identity; v along
    -z the half turn about x."""
    v = np.asarray(v, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"direction must be 3 finite numbers, got {v!r}")
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        return (0.0, 0.0, 0.0, 1.0)
    v = v / n
    axis = np.array([-v[1], v[0], 0.0])          # z x v
    s = float(np.linalg.norm(axis))
    if s < 1e-12:
        return (0.0, 0.0, 0.0, 1.0) if v[2] > 0 else (1.0, 0.0, 0.0, 0.0)
    half = 0.5 * math.atan2(s, float(v[2]))
    x, y, z = axis / s * math.sin(half)
    return (float(x), float(y), float(z), math.cos(half))
