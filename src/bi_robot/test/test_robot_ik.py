"""bi_robot.ik: top-down tcp IK on the URDF model, checked by forward kinematics, seeded-random;
the branch stays the seed's, and the free-yaw drop keeps the footprint at the least motion."""
import numpy as np
import pytest

import bi_tabletop as tt
from bi_geometry.quaternions import matrix_to_quaternion_xyzw, quaternion_xyzw_to_matrix, same_rotation
from bi_robot.ik import DOWN_XYZW, TopDownIK, same_branch

HOME = (0.0, -1.9, 1.9, -1.571, -1.571, 0.0)


@pytest.fixture(scope="module")
def ik():
    return TopDownIK(rest=HOME)


def test_random_reachable_positions_over_the_table_are_solved_exactly(ik):
    rng = np.random.default_rng(3)
    for _ in range(20):
        r, phi = rng.uniform(0.35, 0.7), rng.uniform(-2.5, 2.5)
        p = np.array([r * np.cos(phi), r * np.sin(phi), tt.TABLE_TOP_Z + rng.uniform(0.05, 0.35)])
        q = ik.solve(p)
        pos, quat = ik.fk(q)
        assert np.linalg.norm(pos - p) < 2e-3
        assert same_rotation(quat, DOWN_XYZW, atol=1e-3)
        assert same_branch(q, HOME)                                  # elbow up, wrist down
        assert np.all(np.abs(q - np.asarray(HOME)) <= np.pi + 1e-9)  # the turn nearest the rest


def test_a_seed_keeps_the_branch_and_the_turns(ik):
    pre = ik.solve((0.5, 0.0, tt.TABLE_TOP_Z + 0.25))
    low = ik.solve((0.5, 0.0, tt.TABLE_TOP_Z + 0.10), seed=pre)
    assert np.abs(low - pre).max() < 0.8          # a short descent, not another branch
    assert same_branch(low, pre)


def test_the_branch_test_tells_a_flipped_elbow_wrist_or_shoulder():
    q = np.array(HOME)
    assert same_branch(q, q)
    for k, v in ((2, -1.9), (4, 1.571), (1, -1.9 - 2.0)):
        flipped = q.copy()
        flipped[k] = v
        assert not same_branch(flipped, q)


def test_a_pose_only_reached_on_another_branch_is_refused(ik):
    # straight above the base: the seed's elbow-up branch cannot put the tcp at the axis
    # pointing down with the wrist under it, DLS ends elsewhere or off the pose
    with pytest.raises(ValueError, match="IK: "):
        ik.solve((0.0, 0.0, 0.95))


def test_out_of_reach_is_refused_naming_the_position(ik):
    with pytest.raises(ValueError, match=r"no top-down tcp pose at \[2.0, 0.0, 0.5\]"):
        ik.solve((2.0, 0.0, 0.5))


def yaw_of(ik, q):
    R = quaternion_xyzw_to_matrix(ik.fk(q)[1])
    return float(np.arctan2(R[1, 0], R[0, 0]))


def test_free_yaw_keeps_the_footprint_and_takes_the_half_turn_of_least_motion(ik):
    seed = ik.solve((0.55, 0.3, 0.3))
    grasp_xyzw = ik.fk(seed)[1]
    target = np.array([0.1, -0.42, 0.3])
    q = ik.solve_free_yaw(target, grasp_xyzw, seed=seed)
    assert np.linalg.norm(ik.fk(q)[0] - target) < 2e-3
    turn = (yaw_of(ik, q) - yaw_of(ik, seed)) % np.pi          # the footprint: yaw modulo pi
    assert min(turn, np.pi - turn) < 1e-3
    # the other half turn, solved directly, moves the joints more
    R = quaternion_xyzw_to_matrix(ik.fk(q)[1])
    flipped = np.diag([-1.0, -1.0, 1.0]) @ R                     # a half turn about the vertical
    other = ik.solve(target, matrix_to_quaternion_xyzw(flipped), seed=seed)
    assert np.abs(other - seed).max() >= np.abs(q - seed).max()
    assert np.abs(other - q).max() > 1.0                         # really the other one


def test_free_yaw_refuses_a_symmetry_that_does_not_divide_a_turn(ik):
    with pytest.raises(ValueError, match="symmetry"):
        ik.solve_free_yaw((0.5, 0.0, 0.2), DOWN_XYZW, seed=HOME, symmetry=1.0)
