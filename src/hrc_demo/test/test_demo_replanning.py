"""Motions that replace another: a replan made while the arm moves keeps the arm's speed
(hrc_demo.retiming) on the same verified waypoints, within the planner's limits, and the
executive uses it on the simulator; a subtask abandoned with the fingers at its object first
backs straight up (the next plan would start against the object's box)."""
import numpy as np

from chomp_lite.timing import time_parameterize
from bi_robot.trajectory import JointPath, TrajectoryFollower
from hrc_demo.episode import SimRobot
from hrc_demo.executive import APPROACH, DESCEND, LIFT, Executive
from hrc_demo.retiming import retime_from_velocity
from demo_testlib import world  # noqa: F401 (pytest fixture)

VMAX = np.full(6, 1.5)
AMAX = 2.0


def _path():
    s = np.linspace(0.0, 1.0, 30)[:, None]
    return np.hstack([0.8 * s, -0.5 * s, 0.3 * np.sin(np.pi * s), 0 * s, 0.2 * s, 0 * s])


def test_starts_at_the_projected_velocity_within_limits_and_ends_at_rest():
    Q = _path()
    t_rest, _ = time_parameterize(Q, VMAX, AMAX)
    g0 = (Q[1] - Q[0]) / np.linalg.norm(Q[1] - Q[0])
    dq0 = 0.6 * g0
    times, vel = retime_from_velocity(Q, dq0, VMAX, AMAX, t_rest[-1])
    assert np.all(np.diff(times) > 0) and times[0] == 0.0
    assert np.allclose(vel[0], dq0, atol=0.05)          # no braking at the start
    assert np.allclose(vel[-1], 0.0, atol=1e-6)         # at rest at the goal
    assert times[-1] < t_rest[-1]                       # a moving start arrives sooner
    f = TrajectoryFollower(6)
    f.start(JointPath.from_arrays(times, Q, vel), 0.0, Q[0])
    for t in np.linspace(0.0, times[-1], 200):
        q, dq = f.setpoint(t)
        assert np.all(np.abs(dq) <= VMAX * 1.05)
    assert np.allclose(f.setpoint(times[-1] + 0.1)[0], Q[-1])


def test_does_not_apply_at_rest_or_moving_away_from_the_path():
    Q = _path()
    t_rest = time_parameterize(Q, VMAX, AMAX)[0][-1]
    assert retime_from_velocity(Q, np.zeros(6), VMAX, AMAX, t_rest) is None
    back = -(Q[1] - Q[0]) / np.linalg.norm(Q[1] - Q[0])
    assert retime_from_velocity(Q, 0.5 * back, VMAX, AMAX, t_rest) is None


def test_an_obstacle_replan_in_motion_keeps_the_arm_moving(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    exe = Executive(planner, SimRobot(sim), poses)
    t = 0.0
    exe.tick(t, "milk")
    assert exe.phase == APPROACH
    while sim.time < 0.3 * exe.path.duration:
        sim.step(8)
    t = sim.time
    speed_before = float(np.linalg.norm(sim.joint_velocities()))
    assert speed_before > 0.3
    # a small sphere on the rest of the motion (at the tcp of a waypoint ahead): it cuts the
    # motion, a way around it exists
    q_ahead = exe.path.positions[int(0.6 * (len(exe.path.positions) - 1))]
    sphere = (planner.planner.kin.link_pose(q_ahead, "tcp")[:3, 3], 0.04)
    assert not planner.valid(exe.path, sim.time - sim.follower._t0, [sphere],
                             sim.joint_positions())
    exe.set_obstacles([sphere], cause=t, now=t)
    replans = [e for e in exe.events if e.kind == "replan"]
    assert replans and replans[-1].detail["trigger"] == "obstacle"
    sim.step(12)                                         # 50 ms after the replan
    speed_after = float(np.linalg.norm(sim.joint_velocities()))
    assert speed_after > 0.6 * speed_before
    for _ in range(100):                         # and the new motion stays clear of the sphere
        sim.step(8)
        d = planner.planner.build_scene([sphere]).check(sim.joint_positions()).person_distance
        assert d > 0.0


def test_abandoning_at_the_object_backs_up_before_the_next_subtask(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    exe = Executive(planner, SimRobot(sim), poses)
    t = 0.0
    for _ in range(400):
        exe.tick(t, "milk")
        if exe.phase == DESCEND and not exe.robot.motion_done():
            break
        sim.step(8)
        t = sim.time
    assert exe.phase == DESCEND
    while not exe.robot.motion_done():            # the fingers at the milk
        sim.step(8)
    t = sim.time
    exe.tick(t, "banana")                         # the person took the milk
    kinds = [e.kind for e in exe.events]
    assert kinds[-2:] == ["abandoned", "replan"]
    assert exe.events[-1].detail["phase"] == LIFT and exe.events[-1].detail["trigger"] == "abandon"
    assert np.allclose(exe.goal, poses.grasp["milk"][0])
    for _ in range(400):                          # then on to the banana, never holding
        sim.step(8)
        t = sim.time
        exe.tick(t, "banana")
        if exe.subtask == "banana" and exe.phase == APPROACH:
            break
    assert exe.subtask == "banana" and exe.phase == APPROACH
    assert not any(e.kind == "plan_failed" for e in exe.events)
    assert sim.gripper_object == ""
