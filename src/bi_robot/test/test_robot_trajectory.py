"""The timed joint path and its follower (bi_robot.trajectory): blending from the current
state, Hermite interpolation on the points' velocities, refused trajectories name the field."""
import numpy as np
import pytest

from bi_robot.trajectory import JointPath, TrajectoryError, TrajectoryFollower


def test_follower_blends_from_the_current_state_and_holds_the_end():
    f = TrajectoryFollower(2)
    path = JointPath.from_arrays([1.0, 2.0], [[1.0, 0.0], [1.0, 1.0]])
    f.start(path, t_now=10.0, q_now=[0.0, 0.0])
    q, _ = f.setpoint(10.0)
    assert np.allclose(q, [0.0, 0.0])         # no jump to the first point
    q, dq = f.setpoint(10.5)
    assert np.allclose(q, [0.5, 0.0]) and np.allclose(dq, [1.0, 0.0])
    q, dq = f.setpoint(20.0)
    assert np.allclose(q, [1.0, 1.0]) and np.allclose(dq, 0.0) and f.done(20.0)


def test_follower_hermite_meets_the_points_with_their_velocities():
    f = TrajectoryFollower(1)
    path = JointPath.from_arrays([0.0, 1.0], [[0.0], [1.0]], [[0.0], [0.0]])
    f.start(path, 0.0, [0.0])
    assert np.allclose(f.setpoint(0.5)[0], [0.5])
    assert np.allclose(f.setpoint(1e-6)[1], [0.0], atol=1e-4)


@pytest.mark.parametrize("times,positions,what", [
    ([], np.zeros((0, 6)), "points"), ([1.0, 0.5], np.zeros((2, 6)), "strictly increasing"),
    ([1.0], [[np.nan] * 6], "NaN"), ([1.0], [[0.0] * 5], "6 joints")])
def test_bad_trajectories_are_refused_with_the_field_named(times, positions, what):
    with pytest.raises(TrajectoryError, match=what):
        JointPath.from_arrays(times, positions, n_joints=6)
