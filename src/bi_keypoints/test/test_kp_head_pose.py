"""Head pose: exact recovery on a synthetic projection of the face model, quaternions."""
import math

import numpy as np

from bi_keypoints.camera import Intrinsics
from bi_keypoints.head_pose import (FACE_MODEL_M, FRONTAL_R, estimate_head_pose, scale_to_depth)
from bi_geometry import matrix_to_quaternion_xyzw, quaternion_xyzw_to_matrix, rotation_angle

INTR = Intrinsics(600, 600, 320, 240, 640, 480)


def rot(axis, deg):
    import cv2
    return cv2.Rodrigues(np.asarray(axis, float) * math.radians(deg))[0]


def project(R, t):
    px = {}
    for n, m in FACE_MODEL_M.items():
        x, y, z = R @ np.asarray(m) + t
        px[n] = (INTR.fx * x / z + INTR.cx, INTR.fy * y / z + INTR.cy)
    return px


def test_recovers_a_known_pose_exactly():
    # head turned 25 deg to its left (about head z, up) and pitched 10 deg down
    R_true = FRONTAL_R @ rot([0, 0, 1], 25) @ rot([0, 1, 0], 10)
    t_true = np.array([0.12, -0.05, 0.85])
    pose = estimate_head_pose(project(R_true, t_true), INTR)
    assert pose is not None
    assert math.degrees(rotation_angle(pose.R, R_true)) < 1e-4
    np.testing.assert_allclose(pose.t, t_true, atol=1e-6)
    assert pose.reprojection_error_px < 1e-6


def test_frontal_face_axes_and_missing_points():
    pose = estimate_head_pose(project(FRONTAL_R, np.array([0, 0, 1.0])), INTR)
    np.testing.assert_allclose(pose.facing(), [0, 0, -1], atol=1e-6)  # x out of the face
    px = project(FRONTAL_R, np.array([0, 0, 1.0]))
    del px["chin"]
    assert estimate_head_pose(px, INTR) is None
    assert estimate_head_pose(None, INTR) is None


def test_scale_to_depth_puts_the_nose_at_the_measured_depth():
    pose = estimate_head_pose(project(FRONTAL_R, np.array([0.05, 0, 1.0])), INTR)
    scaled = scale_to_depth(pose, "nose", 1.10)
    assert math.isclose(scaled.transform(FACE_MODEL_M["nose"])[2], 1.10, abs_tol=1e-9)
    np.testing.assert_allclose(scaled.t / np.linalg.norm(scaled.t), pose.t / np.linalg.norm(pose.t))
    assert scale_to_depth(pose, "nose", float("nan")) is pose


def test_quaternion_round_trip_ros_order():
    rng = np.random.default_rng(1)
    for _ in range(50):
        R = rot(rng.normal(size=3), rng.uniform(0, 179))
        q = matrix_to_quaternion_xyzw(R)
        assert q[3] >= 0 and math.isclose(np.linalg.norm(q), 1.0)
        np.testing.assert_allclose(quaternion_xyzw_to_matrix(q), R, atol=1e-12)
    # 90 deg about z: (x, y, z, w) = (0, 0, sin 45, cos 45)
    np.testing.assert_allclose(matrix_to_quaternion_xyzw(rot([0, 0, 1], 90)),
                               [0, 0, math.sqrt(0.5), math.sqrt(0.5)], atol=1e-12)


def test_transform_points_matches_matrix_form():
    from bi_geometry import transform_points
    q = matrix_to_quaternion_xyzw(rot([1, 2, 3], 70))
    pts = [(0.1, 0.2, 0.3), (-1, 0, 2)]
    got = transform_points(q, (0.5, -0.2, 1.0), pts)
    want = [tuple(rot([1, 2, 3], 70) @ np.array(p) + [0.5, -0.2, 1.0]) for p in pts]
    np.testing.assert_allclose(got, want, atol=1e-12)
