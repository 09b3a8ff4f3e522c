"""The topic interface of ros_control's joint_trajectory_controller, as the simulator follows it.

A real UR5 under ur_robot_driver takes trajectory_msgs/JointTrajectory on
`scaled_pos_joint_traj_controller/command` with these rules, and the simulator takes the same
messages with the same rules (this class), so that what the executive does in simulation is
what the driver will do:

- the trajectory starts at header.stamp; a zero stamp means now;
- a new trajectory replaces the current one from its start time: before it (a start in the
  future) the current one goes on (or the arm holds), and so does a trajectory still waiting
  for an earlier start; one waiting for a later start than the new one's is superseded;
- points whose time (start + time_from_start) is already past when the trajectory becomes
  active are dropped; when every point is past the message is rejected and the current
  trajectory goes on;
- the arm moves from where it is at the start time to the first point kept (a spline from the
  current state: bi_robot.trajectory.TrajectoryFollower);
- an empty trajectory (no points) stops: the pending one is dropped and the arm holds where it is.

Times are in seconds on the command clock (ROS time). `command()` decides what a message does
at `now`; `due(now)` returns a pending trajectory once its start time has come. The path handed
to the follower is timed from the moment it is activated (times relative to `now`).
"""
from dataclasses import dataclass
from typing import Optional

import numpy as np

from bi_robot.trajectory import JointPath

HOLD, START, PENDING, REJECTED = "hold", "start", "pending", "rejected"


@dataclass
class Activation:
    """A trajectory to follow from now: `path` timed from now; `start` its start time (s) and
    `tag` what the caller gave with the command (the sim node: the message's header stamp)."""
    path: JointPath
    start: float
    tag: object = None


class TrajectoryController:
    def __init__(self):
        self.pending = []            # [(start, path, tag)] waiting, by start time

    def command(self, path: Optional[JointPath], stamp: float, now: float, tag=None):
        """A JointTrajectory message (`path` None: it had no points) stamped `stamp` (0: now)
        received at `now`. Returns (what, Activation or None, note): what is HOLD (stop where
        the arm is), START (follow the activation's path at once), PENDING (kept until its
        start time: `due`) or REJECTED (every point in the past; note says so)."""
        if path is None:
            self.pending = []
            return HOLD, None, ""
        start = float(now) if stamp == 0 else float(stamp)
        if start > now:
            self.pending = [w for w in self.pending if w[0] < start] + [(start, path, tag)]
            return PENDING, None, ""
        act = self._activate(start, path, tag, now)
        if act is None:
            return REJECTED, None, (f"every point is in the past (start {start:.3f} + last "
                                    f"time_from_start {path.duration:.3f} s < now {now:.3f}): "
                                    "ignored, the current trajectory goes on")
        self.pending = []            # replaced from now: a later-starting one is superseded too
        return START, act, ""

    def clear(self):
        """Nothing waiting any more (the arm was reset)."""
        self.pending = []

    def due(self, now: float) -> Optional[Activation]:
        """The waiting trajectory whose start time has come, the latest of them if several
        have (each replaces the one before from its start); None before, or if all of its
        points passed while it waited."""
        ready = [w for w in self.pending if w[0] <= now]
        if not ready:
            return None
        self.pending = self.pending[len(ready):]
        return self._activate(*ready[-1], now)

    @staticmethod
    def _activate(start, path, tag, now):
        t_abs = start + path.times
        keep = t_abs > now + 1e-9 if now > start else np.ones(len(t_abs), bool)
        if not keep.any():
            return None
        times = t_abs[keep] - max(now, start)
        vel = None if path.velocities is None else path.velocities[keep]
        return Activation(JointPath(times, path.positions[keep], vel), start, tag)
