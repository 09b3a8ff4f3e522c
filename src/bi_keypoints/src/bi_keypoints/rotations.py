"""bi_keypoints' rotation helpers, kept under their names; the conversions live in bi_geometry
(the workspace's one home of quaternion order: ROS (x, y, z, w) here)."""
from bi_geometry import quaternion_xyzw_to_matrix, rotation_angle
from bi_geometry import matrix_to_quaternion_xyzw as _matrix_to_quaternion_xyzw
from bi_geometry import transform_points as _transform_points

__all__ = ["matrix_to_quaternion_xyzw", "quaternion_xyzw_to_matrix", "rotation_angle",
           "transform_points"]


def matrix_to_quaternion_xyzw(R):
    """3x3 rotation matrix -> unit quaternion (x, y, z, w) as a tuple of floats, w >= 0."""
    return tuple(float(v) for v in _matrix_to_quaternion_xyzw(R))


def transform_points(q_xyzw, translation, points):
    """Apply the transform (rotation q (x, y, z, w), translation) to points (N, 3) -> list of
    (x, y, z) tuples: p' = R p + t (tf2's lookup_transform(target, source) convention)."""
    return [tuple(p) for p in _transform_points(q_xyzw, translation, points)]
