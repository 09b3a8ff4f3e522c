"""bi_robot.ik: top-down tcp IK on the URDF model, checked by forward kinematics, seeded-random."""
import numpy as np
import pytest

from bi_geometry.quaternions import same_rotation
from bi_robot.ik import DOWN_XYZW, TopDownIK
from chomp_lite import tabletop as tt


@pytest.fixture(scope="module")
def ik():
    return TopDownIK(rest=tt.HOME_Q)


def test_random_reachable_positions_over_the_table_are_solved_exactly(ik):
    rng = np.random.default_rng(3)
    for _ in range(20):
        r, phi = rng.uniform(0.35, 0.7), rng.uniform(-2.5, 2.5)
        p = np.array([r * np.cos(phi), r * np.sin(phi), tt.TABLE_TOP_Z + rng.uniform(0.05, 0.35)])
        q = ik.solve(p)
        pos, quat = ik.fk(q)
        assert np.linalg.norm(pos - p) < 2e-3
        assert same_rotation(quat, DOWN_XYZW, atol=1e-3)
        assert np.all(np.abs(q - np.asarray(tt.HOME_Q)) <= np.pi + 1e-9)   # the turn nearest the rest


def test_a_seed_keeps_the_branch_and_the_turns(ik):
    pre = ik.solve((0.5, 0.0, tt.TABLE_TOP_Z + 0.25))
    low = ik.solve((0.5, 0.0, tt.TABLE_TOP_Z + 0.10), seed=pre)
    assert np.abs(low - pre).max() < 0.8          # a short descent, not another branch
    assert np.all(np.abs(low - pre) < np.pi)


def test_out_of_reach_is_refused_naming_the_position(ik):
    with pytest.raises(ValueError, match=r"no top-down tcp pose at \[2.0, 0.0, 0.5\]"):
        ik.solve((2.0, 0.0, 0.5))
