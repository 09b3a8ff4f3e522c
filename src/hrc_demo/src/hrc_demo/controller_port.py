"""The executive's robot through ros_control's joint_trajectory_controller, without ROS.

`TrajectoryControllerRobot` is a `hrc_demo.executive.RobotPort` for an arm driven the way
ur_robot_driver drives a UR5: each motion is one trajectory_msgs/JointTrajectory on the
controller's `command` topic, stamped with the time it starts (the controller replaces the
running trajectory from that time: hrc_sim.trajectory_controller has the rules, the simulator
follows them too), and the arm's state comes from /joint_states only. No echo from the
controller is needed: the motion's time is the stamp it was sent with, and it is done once that
time plus its duration has passed and the arm has stopped at the path's end (within
`goal_tolerance`, as the controller's goal constraints would check), or `settle_timeout` after
that at the latest (a note says so).

The gripper sits behind its own port (`GripperPort`: the simulator's grasp services today, a
real gripper's action later), handed in.

The node supplies three callables: `send(path, start)` publishes `path` (a bi_robot JointPath,
None for an empty trajectory: the controller stops and holds) stamped `start`; `now()` the ROS
time in seconds; `state()` the newest (positions, velocities) from /joint_states.
"""
from typing import Protocol

import numpy as np


class GripperPort(Protocol):
    """The executive's gripper: grasp an object, release it, and what it holds."""

    def grasp(self, name) -> str:
        """The object now in the gripper, or ""."""

    def release(self) -> str: ...

    def holding(self) -> str: ...


class TrajectoryControllerRobot:
    def __init__(self, send, now, state, gripper: GripperPort, goal_tolerance=0.05,
                 settle_speed=0.05, settle_timeout=2.0):
        self.send, self.now, self.state, self.gripper = send, now, state, gripper
        self.goal_tolerance = float(goal_tolerance)
        self.settle_speed = float(settle_speed)
        self.settle_timeout = float(settle_timeout)
        self.t0 = None              # start time of the motion being followed
        self.path = None
        self.notes = []             # motions that ended by settle_timeout, not at their goal

    def joint_positions(self):
        return np.asarray(self.state()[0], dtype=float).copy()

    def joint_velocities(self):
        return np.asarray(self.state()[1], dtype=float).copy()

    def follow(self, path):
        t = self.now()
        self.send(path, t)
        self.t0, self.path = t, path
        return t

    def hold(self):
        self.send(None, self.now())      # an empty trajectory: stop where the arm is
        self.t0 = self.path = None

    def forget(self):
        """No motion in progress any more (the arm was reset elsewhere: the simulator's reset)."""
        self.t0 = self.path = None

    def elapsed(self):
        return 0.0 if self.t0 is None else max(0.0, self.now() - self.t0)

    def motion_done(self):
        if self.t0 is None:
            return True
        late = self.now() - (self.t0 + self.path.duration)
        if late < 0:
            return False
        q, dq = self.state()
        error = float(np.abs(np.asarray(q) - self.path.positions[-1]).max())
        if error <= self.goal_tolerance and float(np.abs(np.asarray(dq)).max()) < self.settle_speed:
            return True
        if late > self.settle_timeout:
            self.notes.append(f"motion ended {late:.1f} s after its time {error:.3f} rad "
                              "from its goal")
            return True
        return False

    def grasp(self, name):
        return self.gripper.grasp(name)

    def release(self):
        return self.gripper.release()

    def holding(self):
        return self.gripper.holding()
