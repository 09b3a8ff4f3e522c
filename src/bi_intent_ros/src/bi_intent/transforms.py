"""Rigid transforms of the bi_intent library under their historical names.

The conversions themselves live in bi_geometry, the workspace's one home of quaternion order
(ROS (x, y, z, w) here); this module only keeps the names that bi_intent, its tests and other
packages import (hrc_demo uses ``apply``). New code imports bi_geometry directly.
"""
from bi_geometry import apply_transform as apply
from bi_geometry import invert_transform, make_transform
from bi_geometry import matrix_to_quaternion_xyzw as matrix_to_quat_xyzw
from bi_geometry import quaternion_xyzw_to_matrix as quat_xyzw_to_matrix

__all__ = ["apply", "invert_transform", "make_transform", "matrix_to_quat_xyzw",
           "quat_xyzw_to_matrix"]
