"""FK and Jacobians read from the URDF, against pybullet and the published UR5 DH table."""
import numpy as np
import pybullet as p
import pytest

from chomp_lite.kinematics import UR5_JOINTS, Kinematics
from chomp_lite.urdf_model import UrdfError, load_urdf

# published UR5 DH parameters (ur_kinematics UR5_PARAMS): an independent check of the URDF
DH_D = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]
DH_A = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0]
DH_ALPHA = [np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0]


def dh_fk(q):
    T = np.eye(4)
    for i in range(6):
        ct, st = np.cos(q[i]), np.sin(q[i])
        ca, sa = np.cos(DH_ALPHA[i]), np.sin(DH_ALPHA[i])
        T = T @ np.array([[ct, -st * ca, st * sa, DH_A[i] * ct], [st, ct * ca, -ct * sa, DH_A[i] * st],
                          [0, sa, ca, DH_D[i]], [0, 0, 0, 1]])
    return T


@pytest.fixture(scope="module")
def kin():
    return Kinematics()


@pytest.fixture(scope="module")
def bullet(kin):
    cid = p.connect(p.DIRECT)
    body = p.loadURDF(kin.model.path, useFixedBase=True, physicsClientId=cid)
    yield cid, body
    p.disconnect(cid)


def test_names_and_limits_follow_ur_description(kin):
    assert kin.joint_names == UR5_JOINTS
    for link in ("base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
                 "wrist_2_link", "wrist_3_link", "flange", "tool0", "tcp"):
        assert link in kin.link_body
    np.testing.assert_allclose(kin.upper, [2 * np.pi, 2 * np.pi, np.pi, 2 * np.pi, 2 * np.pi, 2 * np.pi])
    np.testing.assert_allclose(kin.lower, -kin.upper)
    np.testing.assert_allclose(kin.max_velocity, np.pi)


def test_fk_matches_pybullet_at_random_configurations(kin, bullet):
    cid, body = bullet
    joints = {p.getJointInfo(body, i, physicsClientId=cid)[1].decode(): i
              for i in range(p.getNumJoints(body, physicsClientId=cid))}
    links = {p.getJointInfo(body, i, physicsClientId=cid)[12].decode(): i
             for i in range(p.getNumJoints(body, physicsClientId=cid))}
    rng = np.random.default_rng(7)
    worst_p, worst_r = 0.0, 0.0
    for _ in range(25):
        q = rng.uniform(kin.lower, kin.upper)
        for n, v in zip(kin.joint_names, q):
            p.resetJointState(body, joints[n], v, physicsClientId=cid)
        for n, v in kin.fixed_joint_values.items():
            p.resetJointState(body, joints[n], v, physicsClientId=cid)
        for name, idx in links.items():
            st = p.getLinkState(body, idx, computeForwardKinematics=True, physicsClientId=cid)
            T = kin.link_pose(q, name)
            R = np.array(p.getMatrixFromQuaternion(st[5])).reshape(3, 3)
            worst_p = max(worst_p, np.abs(T[:3, 3] - st[4]).max())
            worst_r = max(worst_r, np.abs(T[:3, :3] - R).max())
    assert worst_p < 1e-6
    assert worst_r < 1e-6


def test_fk_matches_published_dh_table(kin):
    # ROS-Industrial 'base' (= DH base) is base_link turned by pi about z; tool0 is the DH flange
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 6)
        base = kin.link_pose(q, "base")
        tool = kin.link_pose(q, "tool0")
        np.testing.assert_allclose(np.linalg.inv(base) @ tool, dh_fk(q), atol=1e-9)


def test_point_jacobians_match_finite_differences(kin):
    rng = np.random.default_rng(5)
    q = rng.uniform(-2, 2, 6)
    eps = 1e-6
    T = kin.body_transforms(q)
    bodies = np.arange(kin.n_bodies)
    local = rng.normal(scale=0.1, size=(kin.n_bodies, 3))
    x = kin.points(T, bodies, local)
    J = kin.point_jacobians(T, bodies, x)
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = eps
        xp = kin.points(kin.body_transforms(q + dq), bodies, local)
        xm = kin.points(kin.body_transforms(q - dq), bodies, local)
        np.testing.assert_allclose(J[:, :, j], (xp - xm) / (2 * eps), atol=1e-7)
    assert np.all(J[0] == 0)     # the base does not move


def test_ik_reaches_pose(kin):
    q_true = np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.4])
    target = kin.link_pose(q_true, "tcp")
    q, ok = kin.ik(target, q_true + 0.2)
    assert ok
    np.testing.assert_allclose(kin.link_pose(q, "tcp"), target, atol=1e-5)


def test_urdf_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r"><link name="a"><collision><geometry><mesh filename="package://x.stl"/>'
                   '</geometry></collision></link></robot>')
    with pytest.raises(UrdfError, match="bad.urdf.*mesh"):
        load_urdf(bad)
    with pytest.raises(UrdfError, match="cannot read"):
        load_urdf(tmp_path / "missing.urdf")
