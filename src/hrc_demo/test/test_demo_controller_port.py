"""hrc_demo.controller_port.TrajectoryControllerRobot against the simulator's controller rules
(hrc_sim.trajectory_controller) and a follower that the arm tracks exactly: what the executive
sends is what a joint_trajectory_controller does with it."""
import numpy as np
import pytest

from bi_robot.trajectory import JointPath, TrajectoryFollower
from hrc_demo.controller_port import TrajectoryControllerRobot
from hrc_sim.trajectory_controller import HOLD, START, TrajectoryController


class Arm:
    """A controller with an ideal arm: the state is the follower's setpoint at the clock."""

    def __init__(self):
        self.t = 0.0
        self.ctl, self.follower = TrajectoryController(), TrajectoryFollower(6)
        self.follower.hold(np.zeros(6))
        self.sent = []

    def send(self, path, start):
        self.sent.append((path, start))
        q, dq = self.state()
        what, act, _ = self.ctl.command(path, start, self.t)
        if what == START:
            self.follower.start(act.path, self.t, q, dq)
        elif what == HOLD:
            self.follower.hold(q)

    def state(self):
        return self.follower.setpoint(self.t)


class Gripper:
    def __init__(self):
        self.obj = ""

    def grasp(self, name):
        self.obj = name
        return name

    def release(self):
        got, self.obj = self.obj, ""
        return got

    def holding(self):
        return self.obj


def line(q_end, duration=1.0):
    return JointPath.from_arrays([0.0, duration], [np.zeros(6), np.full(6, q_end)])


@pytest.fixture
def arm_robot():
    arm = Arm()
    return arm, TrajectoryControllerRobot(arm.send, lambda: arm.t, arm.state, Gripper())


def test_motion_is_done_at_its_time_and_goal(arm_robot):
    arm, robot = arm_robot
    assert robot.motion_done()                       # nothing commanded
    token = robot.follow(line(0.5))
    assert token == 0.0 and arm.sent[-1][1] == 0.0   # stamped with its start
    arm.t = 0.6
    assert not robot.motion_done() and robot.elapsed() == pytest.approx(0.6)
    arm.t = 1.0
    assert robot.motion_done()
    assert robot.joint_positions() == pytest.approx(np.full(6, 0.5))


def test_a_new_motion_replaces_the_running_one_without_a_jump(arm_robot):
    arm, robot = arm_robot
    robot.follow(line(1.0))
    arm.t = 0.5
    q_mid = robot.joint_positions()
    # the executive's replan starts where the arm is (its first point = the current position)
    replan = JointPath.from_arrays([0.0, 1.0], [q_mid, np.full(6, -0.5)])
    robot.follow(replan)
    assert robot.elapsed() == 0.0
    arm.t = 0.5 + 1e-3
    assert robot.joint_positions() == pytest.approx(q_mid, abs=1e-2)
    arm.t = 1.2
    assert not robot.motion_done()                   # the old one would be done, the new not
    arm.t = 1.5
    assert robot.motion_done()
    assert robot.joint_positions() == pytest.approx(np.full(6, -0.5))


def test_hold_sends_an_empty_trajectory_and_the_arm_stops(arm_robot):
    arm, robot = arm_robot
    robot.follow(line(1.0))
    arm.t = 0.4
    q_stop = robot.joint_positions()
    robot.hold()
    assert arm.sent[-1][0] is None and robot.motion_done()
    arm.t = 2.0
    assert robot.joint_positions() == pytest.approx(q_stop)


def test_an_arm_that_never_reaches_the_goal_ends_the_motion_with_a_note():
    q = np.zeros(6)
    robot = TrajectoryControllerRobot(lambda p, s: None, lambda: t[0], lambda: (q, np.zeros(6)),
                                      Gripper(), settle_timeout=1.0)
    t = [0.0]
    robot.follow(line(1.0))
    t[0] = 1.5
    assert not robot.motion_done()                   # late, but still waiting
    t[0] = 2.5
    assert robot.motion_done() and "from its goal" in robot.notes[-1]


def test_gripper_is_its_own_port(arm_robot):
    _, robot = arm_robot
    assert robot.grasp("milk") == "milk" and robot.holding() == "milk"
    assert robot.release() == "milk" and robot.holding() == ""
