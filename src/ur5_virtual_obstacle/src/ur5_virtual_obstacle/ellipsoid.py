"""The paper's virtual ellipsoid (section III-C) between the working wrist w and the target T.

    centre  c = (w + T) / 2
    a = |w - T| / 2   along w -> T   (local x)
    b = r_b * a                      (local y)
    c = r_c * b                      (local z)

Orientation of the two short axes (the paper leaves it open). The ellipsoid stands for the space
the hand and forearm sweep on the way to the object, and a forearm reaching over a table moves
in a roughly horizontal layer: the path bows sideways (elbow abduction, the hand curving around
other objects) more than up and down, a palm turned flat for a top grasp (flexion) is wide
sideways and thin vertically, and the table bounds the arm from below. So the intermediate
axis b is horizontal, perpendicular to w->T (y = z_base x x / |..|), and the minor axis c lies
in the vertical plane through w->T (z = x cross y, pointing upwards). A reach parallel to the table
gives an ellipsoid lying flat on it, with its thin side facing a robot that passes above.

Degenerate cases:
- w->T vertical (the horizontal direction perpendicular to it is undefined): when
  |z_base x x| < VERTICAL_EPS, y is taken as the base y axis. Any choice is as good here: the two
  short axes then only differ by a rotation about the reach direction.
- w and T nearly coincident (the hand at the object, or a noisy wrist next to it): the semi-major
  axis is floored at ``min_semi_major`` (default 0.12 m) and b, c follow from it with the same
  ratios, so the obstacle never collapses and keeps its shape: at the floor it is a 0.24 x 0.12 x
  0.04 m ellipsoid about the hand, roughly a hand's size, along the last reach direction. The
  paper's formulas hold exactly whenever |w - T| >= 2 min_semi_major (0.24 m by default). Keeping
  the ratios fixed also means one sphere layout serves every reach (spheres.py caches it). When
  |w - T| < 1e-9 m the direction is undefined: ``direction_hint`` (the node passes the previous
  obstacle's axis) or else base x is used.

Plain numpy, no ROS. Quaternions leave this module in ROS order (x, y, z, w) only; the
conversions are bi_geometry's.
"""

from dataclasses import dataclass

import numpy as np
from bi_geometry import matrix_to_quaternion_xyzw

R_B_DEFAULT = 0.5
R_C_DEFAULT = 1.0 / 3.0
MIN_SEMI_MAJOR_DEFAULT = 0.12  # m
VERTICAL_EPS = 1e-6             # |z x u| below this: w->T treated as vertical
COINCIDENT_EPS = 1e-9           # m: |w - T| below this: direction undefined, base x used


@dataclass(frozen=True)
class Ellipsoid:
    """A solid ellipsoid: points p with |diag(1/a,1/b,1/c) R^T (p - center)| <= 1."""

    center: np.ndarray        # (3,) base frame, m
    semi_axes: np.ndarray     # (3,) a >= b >= c (with the default ratios), m
    rotation: np.ndarray      # (3, 3) columns = local x, y, z axes in the base frame

    def to_local(self, points):
        """Base-frame points (N, 3) into the ellipsoid's standard-position frame."""
        return (np.asarray(points, float) - self.center) @ self.rotation

    def level(self, points):
        """sqrt(x'^2/a^2 + y'^2/b^2 + z'^2/c^2) per point: <= 1 inside, 1 on the surface."""
        return np.linalg.norm(self.to_local(points) / self.semi_axes, axis=-1)

    def contains(self, points, tol=0.0):
        return self.level(points) <= 1.0 + tol

    @property
    def volume(self):
        return 4.0 / 3.0 * np.pi * float(np.prod(self.semi_axes))

    def quaternion_xyzw(self):
        return matrix_to_quaternion_xyzw(self.rotation)


def _as_point(value, name):
    p = np.asarray(value, dtype=float).reshape(-1)
    if p.shape != (3,):
        raise ValueError(f"{name} must have 3 coordinates, got {p.shape[0]}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{name} is not finite: {p.tolist()}")
    return p


def _check_ratio(value, name):
    if not (np.isfinite(value) and 0.0 < value <= 1.0):
        raise ValueError(f"{name} must be in (0, 1], got {value}")
    return float(value)


def reach_frame(wrist, target, direction_hint=None):
    """Rotation whose columns are the ellipsoid's axes: x along w->T, y horizontal, z up-ish."""
    w = _as_point(wrist, "wrist")
    t = _as_point(target, "target")
    d = t - w
    n = np.linalg.norm(d)
    if n >= COINCIDENT_EPS:
        x = d / n
    else:
        x = np.array([1.0, 0.0, 0.0])
        if direction_hint is not None:
            hint = _as_point(direction_hint, "direction_hint")
            if np.linalg.norm(hint) > COINCIDENT_EPS:
                x = hint / np.linalg.norm(hint)
    y = np.cross([0.0, 0.0, 1.0], x)
    ny = np.linalg.norm(y)
    if ny < VERTICAL_EPS:
        # Vertical reach: pick base y, made exactly orthogonal to x.
        y = np.array([0.0, 1.0, 0.0]) - x * x[1]
        ny = np.linalg.norm(y)
    y = y / ny
    z = np.cross(x, y)
    return np.column_stack([x, y, z])


def semi_axes_for(distance, r_b=R_B_DEFAULT, r_c=R_C_DEFAULT,
                  min_semi_major=MIN_SEMI_MAJOR_DEFAULT):
    """(a, b, c) for a wrist-target distance: a = max(d/2, min_semi_major), b = r_b a, c = r_c b."""
    r_b = _check_ratio(r_b, "r_b")
    r_c = _check_ratio(r_c, "r_c")
    if not (np.isfinite(min_semi_major) and min_semi_major > 0.0):
        raise ValueError(f"min_semi_major must be > 0, got {min_semi_major}")
    if not (np.isfinite(distance) and distance >= 0.0):
        raise ValueError(f"distance must be finite and >= 0, got {distance}")
    a = max(distance / 2.0, float(min_semi_major))
    return np.array([a, r_b * a, r_c * r_b * a])


def ellipsoid_from_reach(wrist, target, r_b=R_B_DEFAULT, r_c=R_C_DEFAULT,
                         min_semi_major=MIN_SEMI_MAJOR_DEFAULT, direction_hint=None):
    """The virtual obstacle for a wrist and target position (both base frame, metres)."""
    w = _as_point(wrist, "wrist")
    t = _as_point(target, "target")
    axes = semi_axes_for(float(np.linalg.norm(t - w)), r_b, r_c, min_semi_major)
    return Ellipsoid(center=(w + t) / 2.0, semi_axes=axes,
                     rotation=reach_frame(w, t, direction_hint))
