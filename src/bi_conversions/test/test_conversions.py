"""bi_conversions: every conversion both ways where there are two, and bad messages refused
with the field named."""
import numpy as np
import pytest
from bi_msgs.msg import Keypoint, PersonKeypoints, VirtualObstacle
from geometry_msgs.msg import Quaternion, Transform, TransformStamped, Vector3
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

import bi_conversions as conv
from bi_robot.joints import UR5_JOINT_NAMES
from bi_robot.trajectory import JointPath, TrajectoryError


def kp(name, xyz, valid=True):
    k = Keypoint(name=name, valid=valid)
    k.position.x, k.position.y, k.position.z = xyz
    return k


def test_keypoints_with_and_without_a_name_list():
    msg = PersonKeypoints(points=[kp("wrist", (1.0, 2.0, 3.0)), kp("nose", (0, 0, 0), False),
                                  kp("elbow", (float("nan"), 0, 0)), kp("tail", (1, 1, 1))])
    pts, problems = conv.keypoints_from_msg(msg, ("wrist", "nose", "elbow", "chin"))
    assert pts == {"wrist": (1.0, 2.0, 3.0), "nose": None, "elbow": None, "chin": None}
    assert any("tail" in p for p in problems) and any("elbow" in p for p in problems)
    own, problems = conv.keypoints_from_msg(msg)
    assert set(own) == {"wrist", "nose", "elbow", "tail"} and own["tail"] == (1.0, 1.0, 1.0)
    assert len(problems) == 1


def test_one_keypoint_and_why_it_is_missing():
    msg = PersonKeypoints(points=[kp("wrist", (float("nan"), 0, 0)), kp("nose", (0, 0, 0), False),
                                  kp("chin", (0.1, 0.2, 0.3))])
    assert conv.keypoint(msg, "wrist")[0] is None and "not finite" in conv.keypoint(msg, "wrist")[1]
    assert "not valid" in conv.keypoint(msg, "nose")[1]
    assert conv.keypoint(msg, "elbow")[1] == "no 'elbow' among the keypoints"
    np.testing.assert_allclose(conv.keypoint(msg, "chin")[0], (0.1, 0.2, 0.3))


def test_transform_to_matrix_and_points():
    s = np.sqrt(0.5)                           # 90 degrees about z
    tf = Transform(translation=Vector3(1.0, 2.0, 3.0), rotation=Quaternion(0.0, 0.0, s, s))
    T = conv.transform_to_matrix(tf)
    np.testing.assert_allclose(T @ [1.0, 0.0, 0.0, 1.0], [1.0, 3.0, 3.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(conv.transform_to_matrix(TransformStamped(transform=tf)), T)
    moved = conv.transform_points({"a": (1.0, 0.0, 0.0), "b": None}, T)
    assert moved["b"] is None
    np.testing.assert_allclose(moved["a"], [1.0, 3.0, 3.0], atol=1e-12)


def test_joint_trajectory_both_ways_in_any_joint_order():
    times = [0.0, 0.5, 1.25]
    q = np.arange(18, dtype=float).reshape(3, 6) / 10
    path = JointPath.from_arrays(times, q, q * 2)
    msg = conv.joint_trajectory_msg(path, UR5_JOINT_NAMES)
    assert list(msg.joint_names) == list(UR5_JOINT_NAMES)
    back = conv.path_from_joint_trajectory(msg, UR5_JOINT_NAMES)
    np.testing.assert_allclose(back.times, times)
    np.testing.assert_allclose(back.positions, q)
    np.testing.assert_allclose(back.velocities, q * 2)
    # the same trajectory with its joints listed backwards
    rev = JointTrajectory(joint_names=list(UR5_JOINT_NAMES)[::-1])
    rev.points = [JointTrajectoryPoint(positions=list(p.positions)[::-1],
                                       time_from_start=p.time_from_start) for p in msg.points]
    again = conv.path_from_joint_trajectory(rev, UR5_JOINT_NAMES)
    np.testing.assert_allclose(again.positions, q)
    assert again.velocities is None            # none given: none kept


@pytest.mark.parametrize("edit, field", [
    (lambda m: m.points.clear(), "points is empty"),
    (lambda m: m.joint_names.pop(), "joint_names lacks"),
    (lambda m: m.points[1].positions.pop(), "points[1].positions"),
])
def test_a_bad_joint_trajectory_names_the_field(edit, field):
    path = JointPath.from_arrays([0.0, 1.0], np.zeros((2, 6)))
    msg = conv.joint_trajectory_msg(path, UR5_JOINT_NAMES)
    edit(msg)
    with pytest.raises(TrajectoryError, match=field.replace("[", r"\[").replace("]", r"\]")):
        conv.path_from_joint_trajectory(msg, UR5_JOINT_NAMES, "sim/command")


def test_spheres_both_ways_and_bad_ones_refused():
    spheres = [((0.1, 0.2, 0.3), 0.05), (np.array([1.0, 0.0, 0.5]), 0.2)]
    msg = VirtualObstacle(kind=VirtualObstacle.KIND_ELLIPSOID, spheres=conv.sphere_msgs(spheres))
    back = conv.spheres_from_obstacle(msg)
    assert len(back) == 2 and back[1][1] == 0.2
    np.testing.assert_allclose(back[0][0], (0.1, 0.2, 0.3))
    msg.spheres[1].radius = -1.0
    with pytest.raises(ValueError, match=r"/virtual_obstacle: spheres\[1\]"):
        conv.spheres_from_obstacle(msg, "/virtual_obstacle")
    msg.spheres[1].radius, msg.spheres[0].center.x = 0.2, float("inf")
    with pytest.raises(ValueError, match=r"spheres\[0\]"):
        conv.spheres_from_obstacle(msg)
