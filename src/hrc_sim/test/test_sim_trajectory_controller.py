"""hrc_sim.trajectory_controller: joint_trajectory_controller's topic semantics (start time,
replacement, past points, empty = stop), checked against a follower that tracks perfectly."""
import numpy as np
import pytest

from bi_robot.trajectory import JointPath, TrajectoryFollower
from hrc_sim.trajectory_controller import (HOLD, PENDING, REJECTED, START,
                                           TrajectoryController)


def path(times, q_end, q_start=0.0):
    times = np.asarray(times, float)
    pos = np.linspace(q_start, q_end, len(times))[:, None] * np.ones((1, 6))
    return JointPath.from_arrays(times, pos)


def test_zero_stamp_starts_now_with_every_point():
    c = TrajectoryController()
    what, act, _ = c.command(path([0.5, 1.0], 1.0), stamp=0.0, now=10.0, tag="t")
    assert what == START and act.start == 10.0 and act.tag == "t"
    assert act.path.times.tolist() == [0.5, 1.0]


def test_a_future_start_waits_and_the_running_one_goes_on():
    c = TrajectoryController()
    what, act, _ = c.command(path([0.5, 1.0], 1.0), stamp=12.0, now=10.0)
    assert what == PENDING and act is None
    assert c.due(11.9) is None
    act = c.due(12.0)
    assert act is not None and act.path.times.tolist() == [0.5, 1.0]
    assert c.due(12.5) is None                       # started once


def test_a_past_start_drops_the_points_already_past_and_keeps_absolute_times():
    c = TrajectoryController()
    # stamped 1.2 s ago: the points at 0.5 and 1.0 s are past, 1.5 and 2.0 s are kept, due in
    # 0.3 and 0.8 s from now
    what, act, _ = c.command(path([0.5, 1.0, 1.5, 2.0], 2.0), stamp=8.8, now=10.0)
    assert what == START
    assert act.path.times == pytest.approx([0.3, 0.8])
    assert act.path.positions[:, 0] == pytest.approx([2.0 * 2 / 3, 2.0])


def test_every_point_past_is_rejected_and_the_pending_one_is_kept():
    c = TrajectoryController()
    c.command(path([1.0], 1.0), stamp=20.0, now=10.0)
    what, act, note = c.command(path([0.5, 1.0], 1.0), stamp=5.0, now=10.0)
    assert what == REJECTED and act is None and "in the past" in note
    assert c.due(20.0) is not None


def test_empty_trajectory_stops_and_drops_the_pending_one():
    c = TrajectoryController()
    c.command(path([1.0], 1.0), stamp=20.0, now=10.0)
    assert c.command(None, stamp=0.0, now=10.0)[0] == HOLD
    assert c.due(30.0) is None


def test_replacement_mid_motion_continues_from_where_the_arm_is():
    """A second trajectory at t = 0.5 s of a 1 s one: the arm (tracking the follower exactly)
    goes on from its position then, without a jump, and ends at the new goal."""
    c, f = TrajectoryController(), TrajectoryFollower(6)
    _, act, _ = c.command(path([1.0], 1.0), stamp=0.0, now=0.0)
    f.start(act.path, 0.0, np.zeros(6))
    q_mid, dq_mid = f.setpoint(0.5)
    _, act, _ = c.command(path([1.0], -1.0, q_start=-1.0), stamp=0.0, now=0.5)
    f.start(act.path, 0.5, q_mid, dq_mid)
    q_after, _ = f.setpoint(0.5 + 1e-6)
    assert q_after == pytest.approx(q_mid, abs=1e-4)        # no jump at the replacement
    assert f.setpoint(1.5)[0] == pytest.approx(np.full(6, -1.0))
    assert f.done(1.5) and not f.done(1.4)


def test_a_later_start_keeps_the_earlier_waiting_one_until_then():
    """Two trajectories waiting (starts 12 s and 14 s): the first runs from 12 s, the second
    replaces it from 14 s; a third starting at 13 s supersedes the 14 s one, not the 12 s one."""
    c = TrajectoryController()
    c.command(path([1.0], 1.0), stamp=12.0, now=10.0, tag="a")
    c.command(path([1.0], 2.0), stamp=14.0, now=10.0, tag="b")
    assert c.due(12.0).tag == "a"
    assert c.due(13.9) is None and c.due(14.0).tag == "b"
    c = TrajectoryController()
    c.command(path([1.0], 1.0), stamp=12.0, now=10.0, tag="a")
    c.command(path([1.0], 2.0), stamp=14.0, now=10.0, tag="b")
    c.command(path([1.0], 3.0), stamp=13.0, now=10.0, tag="c")
    assert c.due(12.0).tag == "a" and c.due(13.0).tag == "c" and c.due(20.0) is None
    # both start times passed before anyone looked: the later one is followed
    c.command(path([5.0], 1.0), stamp=21.0, now=20.0, tag="d")
    c.command(path([5.0], 2.0), stamp=22.0, now=20.0, tag="e")
    assert c.due(23.0).tag == "e"
