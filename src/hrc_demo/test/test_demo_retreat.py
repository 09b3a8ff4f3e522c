"""Retreats from the person (faster timing of the same verified waypoints), the bench's
person-start rule for an object that left its place, and the redundant / interrupted count."""
import numpy as np

import bi_tabletop as tt
from hrc_demo.episode import person_may_start, redundant_and_interrupted
from hrc_demo.executive import DESCEND, LIFT, Executive, State
from hrc_demo.planning import RETREAT_ACCELERATION, RETREAT_VELOCITY_SCALING
from demo_testlib import Recorder, world  # noqa: F401 (pytest fixture)


def test_retreat_keeps_the_waypoints_and_stays_within_its_limits(world):
    sim, planner, poses = world
    q_pre, q_grasp = poses.grasp["milk"]
    plan = planner.plan(q_grasp, q_pre, [], ["milk"], [], None)
    assert plan.success
    fast = planner.retreat(plan.path)
    np.testing.assert_allclose(fast.positions, plan.path.positions)   # same verified geometry
    assert fast.duration < 0.75 * plan.path.duration
    vmax = RETREAT_VELOCITY_SCALING * planner.planner.kin.max_velocity
    assert np.all(np.abs(fast.velocities) <= vmax * 1.01)
    # the acceleration between samples stays near the limit (finite differences are coarse)
    acc = np.diff(fast.velocities, axis=0) / np.diff(fast.times)[:, None]
    assert np.abs(acc).max() <= 1.5 * RETREAT_ACCELERATION


def descending_on_the_milk(world, into=0.5):
    """(executive, recording robot, time) with the robot `into` s into its descent to the milk."""
    sim, planner, poses = world
    sim.reset(poses.home)
    robot = Recorder(sim)
    exe = Executive(planner, robot, poses)
    t = 0.0
    for _ in range(600):
        exe.tick(t, "milk")
        sim.step(8)
        t = sim.time
        if exe.phase == DESCEND and robot.elapsed() > into:
            break
    assert exe.phase == DESCEND
    return exe, robot, t


def test_an_abandoned_descent_backs_up_at_the_retreat_pace(world):
    sim, planner, poses = world
    exe, robot, t = descending_on_the_milk(world, 0.5)
    n = len(robot.followed)
    exe.tick(t, "banana")                      # the person claimed the milk: abandon it
    assert exe.phase == LIFT and len(robot.followed) == n + 1
    lift = robot.followed[-1]
    normal = planner.plan(sim.joint_positions(), poses.grasp["milk"][0], [], ["milk"], [], None)
    assert normal.success
    assert lift.duration < 0.75 * normal.path.duration
    np.testing.assert_allclose(lift.positions[-1], poses.grasp["milk"][0], atol=1e-6)


def test_the_person_does_not_reach_for_an_object_that_left_its_place(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    far = np.array([1.1, 0.0, 0.2])            # first wrist position well away from the robot
    assert person_may_start(sim, "banana", far)
    import pybullet as pb                      # lift the banana off the table, as if carried
    lifted = np.array(tt.OBJECT_POSITIONS["banana"]) + [0.0, 0.0, 0.2]
    pb.resetBasePositionAndOrientation(sim.objects["banana"], lifted.tolist(), [0, 0, 0, 1],
                                       physicsClientId=sim.cid)
    assert not person_may_start(sim, "banana", far)
    assert person_may_start(sim, "milk", far)


def test_redundant_counts_reaches_made_after_the_person_started():
    person_took, robot_moved = ["milk"], ["banana", "cereal"]
    # a descent onto the milk before the person set off, then abandoned: interrupted only
    assert redundant_and_interrupted([("milk", 1.9)], [], 2.5, person_took, robot_moved) == (0, 1)
    # the same descent once the person was on the way: redundant
    assert redundant_and_interrupted([("milk", 2.6)], [], 2.5, person_took, robot_moved) == (1, 0)
    # a grasp that found the milk gone is redundant whenever the reach began
    assert redundant_and_interrupted([("milk", 1.9)], ["milk"], 2.5, person_took,
                                     robot_moved) == (1, 0)
    # reaches for what the robot itself moved, or a person who never started: nothing
    assert redundant_and_interrupted([("banana", 3.0)], [], 2.5, person_took,
                                     robot_moved) == (0, 0)
    assert redundant_and_interrupted([("milk", 3.0)], [], None, [], ["milk"]) == (0, 0)


def test_the_robot_waits_at_the_pre_grasp_while_the_reach_may_be_for_it(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    robot = Recorder(sim)
    exe = Executive(planner, robot, poses)
    exe.tick(0.0, "milk")                      # sets off for the milk, nobody in view
    assert exe.phase == "approach"
    t = 0.0
    for _ in range(600):                       # a person appears, their intent open
        exe.tick(t, "milk", contested=["milk", "banana"])
        sim.step(8)
        t = sim.time
        if any(e.kind == "yield" for e in exe.events):
            break
    n = len(robot.followed)
    for _ in range(30):                        # a second of an undecided reach: it stays put
        exe.tick(t, "milk", contested=["milk", "banana"])
        sim.step(8)
        t = sim.time
    assert exe.phase == "approach" and len(robot.followed) == n
    assert [e.kind for e in exe.events].count("yield") == 1
    np.testing.assert_allclose(sim.joint_positions(), poses.grasp["milk"][0], atol=0.02)
    exe.tick(t, "milk", contested=["banana"])  # the intent settled elsewhere: grasp the milk
    assert exe.phase == DESCEND and len(robot.followed) == n + 1


def test_a_contested_next_subtask_is_awaited_at_home(world):
    sim, planner, poses = world
    sim.reset(poses.home)
    robot = Recorder(sim)
    exe = Executive(planner, robot, poses)
    exe.tick(0.0, "milk", contested=["milk"])  # at home, the reach may be for the milk: stay
    assert exe.phase == "idle" and robot.followed == []
    assert not exe.events                      # already home: nothing to do, nothing said
    t = 0.0
    for _ in range(20):                        # on the way to the milk
        exe.tick(t, "milk")
        sim.step(8)
        t = sim.time
    assert exe.phase == "approach"
    exe.tick(t, "banana", contested=["banana"])   # milk claimed, the banana contested
    kinds = [e.kind for e in exe.events]
    assert kinds[-3:] == ["abandoned", "yield", "replan"] and exe.phase == "wait"
    back = robot.followed[-1]
    np.testing.assert_allclose(back.positions[-1][:5], poses.home[:5], atol=1e-6)
    for _ in range(400):                       # goes home and waits there
        exe.tick(t, "banana", contested=["banana"])
        sim.step(8)
        t = sim.time
    assert exe.phase == "idle" and exe.subtask == ""
    assert np.abs(sim.joint_positions()[:5] - poses.home[:5]).max() < 0.05
    exe.tick(t, "banana")                      # the intent settled: the banana goes on
    assert exe.phase == "approach" and exe.subtask == "banana"


def test_a_descent_whose_grasp_the_person_s_obstacle_takes_backs_up(world):
    sim, planner, poses = world
    exe, robot, t = descending_on_the_milk(world, 0.3)
    # the person's hand heads for the milk: a sphere over the grasp, short of the pre-grasp
    grasp_point = np.array(tt.OBJECT_POSITIONS["milk"]) + [0.0, 0.0, 0.10]
    exe.set_obstacles([(grasp_point, 0.08)], cause=t, now=t)
    back = [e for e in exe.events if e.kind == "replan"][-1]
    assert "backing up" in back.detail["note"] and back.detail["cause"] == t
    assert exe.phase == "approach" and exe.state is State.BACK_UP
    np.testing.assert_allclose(robot.followed[-1].positions[-1], poses.grasp["milk"][0], atol=1e-6)
    assert robot.held == 0
