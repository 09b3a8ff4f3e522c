"""hrc_sim's pure parts: the trajectory follower and the person's body model."""
import numpy as np
import pytest

from hrc_sim.person import FOREARM, UPPER_ARM, PersonModel, elbow_position
from hrc_sim.trajectory import JointPath, TrajectoryError, TrajectoryFollower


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


def test_elbow_keeps_the_segment_lengths_and_bends_down():
    rng = np.random.default_rng(0)
    shoulder = np.array([1.2, 0.2, 0.2])
    for _ in range(50):
        wrist = shoulder + rng.uniform(-0.5, 0.5, 3)
        if np.linalg.norm(wrist - shoulder) < 0.1:
            continue
        e = elbow_position(shoulder, wrist, np.array([0.0, 1.0, 0.0]))
        assert abs(np.linalg.norm(e - shoulder) - UPPER_ARM) < 1e-6
        if np.linalg.norm(wrist - shoulder) < UPPER_ARM + FOREARM:
            assert abs(np.linalg.norm(wrist - e) - FOREARM) < 1e-6
            axis = (wrist - shoulder) / np.linalg.norm(wrist - shoulder)
            foot = shoulder + axis * np.dot(e - shoulder, axis)
            assert e[2] <= foot[2] + 1e-6       # the elbow hangs below the shoulder-wrist line


def test_person_model_needs_face_and_wrist_and_keeps_last_points():
    pm = PersonModel("right")
    assert pm.update({"nose": np.array([1.0, 0.0, 0.4])}) is None
    caps = pm.update({"wrist": np.array([0.7, 0.1, 0.1]), "nose": None})
    names = [c.name for c in caps]
    assert names == ["head", "upper_arm", "forearm", "hand"]
    forearm = caps[2]
    assert np.allclose(forearm.b, [0.7, 0.1, 0.1])     # the forearm ends at the wrist
    # the right shoulder of a person facing -x is on their right: +y
    assert caps[1].a[1] > 0.1
