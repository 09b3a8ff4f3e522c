"""bi_geometry: the workspace's one home of rotation and quaternion conversions (plain numpy).

quaternions: rotation matrix <-> quaternion in ROS order (x, y, z, w), the Hamilton product,
the explicit (w, x, y, z) converters for python-fcl / pytransform3d. rigid: 4x4 transforms from
a translation and a quaternion, their inverse, applying them to points. Conventions are in the
quaternions module's docstring and README.md.
"""
from .quaternions import (matrix_to_quaternion_xyzw, normalize_quaternion_xyzw,
                          quaternion_multiply_xyzw, quaternion_xyzw_to_matrix, quaternion_xyzw_z_onto,
                          rotation_angle,
                          same_rotation, wxyz_to_xyzw, xyzw_to_wxyz)
from .rigid import apply_transform, invert_transform, make_transform, transform_points

__all__ = [
    "apply_transform", "invert_transform", "make_transform", "matrix_to_quaternion_xyzw",
    "normalize_quaternion_xyzw", "quaternion_multiply_xyzw", "quaternion_xyzw_to_matrix",
    "quaternion_xyzw_z_onto",
    "rotation_angle", "same_rotation", "transform_points", "wxyz_to_xyzw", "xyzw_to_wxyz",
]
