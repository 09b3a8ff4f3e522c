"""Rigid 4x4 homogeneous transforms built from a translation and a ROS (x, y, z, w) quaternion.

``T = make_transform(t, q)`` maps points of the child frame into the parent frame,
p_parent = R(q) p_child + t: the transform tf2's ``lookup_transform(parent, child, ...)``
returns and a ``TransformStamped`` with header.frame_id = parent, child_frame_id = child holds.
"""
import numpy as np

from .quaternions import quaternion_xyzw_to_matrix


def _vector3(value, what):
    v = np.asarray(value, dtype=float).reshape(-1)
    if v.shape != (3,):
        raise ValueError(f"{what} must be 3 numbers, got {v.shape[0]}: {v.tolist()}")
    return v


def _transform4(T):
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4):
        raise ValueError(f"rigid transform must be 4x4, got shape {T.shape}")
    return T


def make_transform(translation, quat_xyzw):
    """4x4 homogeneous transform of a translation (3,) and an (x, y, z, w) quaternion."""
    T = np.eye(4)
    T[:3, :3] = quaternion_xyzw_to_matrix(quat_xyzw)
    T[:3, 3] = _vector3(translation, "translation")
    return T


def invert_transform(T):
    """Inverse of a rigid 4x4 transform (transpose of the rotation, not a general inverse)."""
    T = _transform4(T)
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def apply_transform(T, points):
    """Points (..., 3) moved by the 4x4 transform T: R p + t, same shape out."""
    T = _transform4(T)
    p = np.asarray(points, dtype=float)
    if p.shape[-1:] != (3,):
        raise ValueError(f"points must have shape (..., 3), got {p.shape}")
    return p @ T[:3, :3].T + T[:3, 3]


def transform_points(quat_xyzw, translation, points):
    """tf-style: points (N, 3) (or one point) of the child frame into the parent frame of the
    transform (rotation (x, y, z, w), translation): p' = R p + t. Returns an (N, 3) array."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    return pts @ quaternion_xyzw_to_matrix(quat_xyzw).T + _vector3(translation, "translation")
